"""Start-up of guided planning: ``sgkit plan --guidance gnn`` as a whole process, without torch.

Issue 14 asks for a whole ``sgkit plan ... --guidance gnn --model ...`` process under 1 s on
Taskography problems. ``import torch`` alone costs seconds of CPU, so scoring runs on numpy
(:mod:`sgkit.learning.inference`). This script measures what a user waits for:

* the wall-clock and CPU time (user + system, of the child) of whole ``sgkit plan``
  processes with shipped models, and whether the process imported torch;
* beside them, a process that does nothing but ``import torch``: what every guided plan
  paid before;
* the numpy scorer's time in this process on Taskography problems (~250 objects). No
  Taskography model ships yet, so a seeded *untrained* network in each domain's vocabulary
  stands in for one: a forward pass costs the same whatever the weights.

Run ``python benchmarks/plan_startup.py [--repeats N]``; it writes
``benchmarks/plan_startup.md`` with the load average before and after. Run it on a quiet
machine: on a busy one every row grows with the load.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

from sgkit.bench.experiments import children_cpu_seconds
from sgkit.bench.runner import load_average, machine
from sgkit.domains import taskography
from sgkit.learning.inference import load_scorer
from sgkit.learning.suites import blocks_suite, write_suite
from sgkit.paths import models_dir

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks" / "plan_startup.md"
BLOCKS = ROOT / "sgkit" / "data" / "blocks"
#: Runs the CLI and says whether torch was imported, on the last line of stdout.
PLAN = ("import sys; from sgkit.cli import main; code = main(sys.argv[1:]); "
        "print('torch' in sys.modules)")


def timed(command: list[str]) -> tuple[float, float, str]:
    """(wall s, CPU s of the child, stdout) of one whole process."""
    before = children_cpu_seconds()
    start = time.perf_counter()
    run = subprocess.run(command, capture_output=True, text=True, check=True, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall = time.perf_counter() - start
    cpu = children_cpu_seconds() - before
    return wall, cpu, run.stdout


def process_rows(folder: Path, repeats: int) -> list[str]:
    """One table row per case: median and best wall time, median CPU time, torch or not."""
    write_suite(blocks_suite("a"), folder / "suite-a")
    cases = [("Blocks demo, ploi-blocks-b", BLOCKS / "domain.pddl", BLOCKS / "demo.pddl",
              "ploi-blocks-b"),
             ("Blocks suite a test 00 (125 blocks), ploi-blocks-a", folder / "suite-a" /
              "domain.pddl", folder / "suite-a" / "test" / "problem00.pddl", "ploi-blocks-a"),
             ("Blocks demo, gat-blocks-b (--guidance gat)", BLOCKS / "domain.pddl",
              BLOCKS / "demo.pddl", "gat-blocks-b")]
    rows = []
    for label, domain, problem, model in cases:
        guidance = "gat" if model.startswith("gat") else "gnn"
        command = [sys.executable, "-c", PLAN, "plan", str(domain), str(problem),
                   "--guidance", guidance, "--model", str(models_dir() / f"{model}.pt"),
                   "--json"]
        runs = [timed(command) for _ in range(repeats)]
        torch = runs[-1][2].splitlines()[-1]
        rows.append(row(f"`sgkit plan` {label}", runs, torch))
    runs = [timed([sys.executable, "-c", "import torch"]) for _ in range(repeats)]
    rows.append(row("`python -c \"import torch\"` (what every guided plan paid before)",
                    runs, "True"))
    return rows


def row(label: str, runs: list[tuple[float, float, str]], torch: str) -> str:
    walls, cpus = [r[0] for r in runs], [r[1] for r in runs]
    return (f"| {label} | {statistics.median(walls):.2f} | {min(walls):.2f} | "
            f"{statistics.median(cpus):.2f} | {'yes' if torch == 'True' else 'no'} |")


def scoring_rows(folder: Path) -> list[str]:
    """The numpy scorer's time on the first train problem of every Taskography domain."""
    from sgkit.learning.graphs import Vocabulary
    from sgkit.learning.threads import reproducible
    from sgkit.learning.training import TrainConfig, TrainedModel, _network

    rows = []
    for name in taskography.DOMAINS:
        domain, problem = taskography.load(name, taskography.problem_paths(name)[0])
        config = TrainConfig()
        vocabulary = Vocabulary.from_domain(domain, variables=True)
        with reproducible(config.seed):
            model = TrainedModel(config, vocabulary, _network(config, vocabulary))
        path = folder / f"{name}.pt"
        model.save(path)
        start = time.perf_counter()
        scorer = load_scorer(path)
        loaded = time.perf_counter()
        scores = scorer.scores(domain, problem)
        scored = time.perf_counter()
        rows.append(f"| {name} | {len(scores)} | {loaded - start:.3f} | {scored - loaded:.3f} |")
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per case (default 5)")
    parser.add_argument("--out", type=Path, default=OUT, help=f"the table (default {OUT})")
    args = parser.parse_args(argv)
    load_before = load_average()
    with tempfile.TemporaryDirectory() as folder:
        processes = process_rows(Path(folder), args.repeats)
        scoring = scoring_rows(Path(folder))
    lines = [
        "# Start-up of guided planning (`sgkit plan --guidance gnn|gat`)", "",
        f"Written by `python benchmarks/plan_startup.py --repeats {args.repeats}` on "
        f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {machine()}; load average "
        f"(1, 5, 15 min) {load_before} before, {load_average()} after.", "",
        "Whole processes, each run "
        f"{args.repeats} times: wall-clock seconds (median, best), CPU seconds (user + "
        "system, median), and whether the process imported torch.", "",
        "| process | wall median | wall best | CPU median | torch |",
        "|---|---|---|---|---|", *processes, "",
        "The numpy scorer in this process on the first train problem of each Taskography "
        "domain, with a seeded untrained network (no Taskography model ships yet; a forward "
        "pass costs the same whatever the weights): seconds to read the checkpoint and to "
        "build the graph and score it.", "",
        "| domain | objects scored | load s | score s |", "|---|---|---|---|", *scoring, ""]
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
