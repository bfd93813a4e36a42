"""sgkit's ``lama`` against Fast Downward's ``lama-first``, and sgkit's ``lazy-gbfs``.

(``lazy-gbfs`` was sgkit's default search before ``lama``.) Does sgkit's LAMA
(:mod:`sgkit.search.lama`) do what Fast Downward's ``--alias lama-first``
does? Expansions say more than times here: the two evaluate a state at similar speed on
the Taskography tasks, so a large gap in expansions means the search or its heuristics
differ. Each planner runs as a whole process under the benchmark harness's limits
(:func:`sgkit.bench.runner.ask`), on:

* Taskography: ``train/problem30`` and the next ones (``--per-domain``) of each of the
  eight domains in ``data/taskography``;
* the eight IPC problems of ``tests/data/ipc``;
* Blocks with 20, 50 and 100 blocks (:func:`sgkit.domains.blocks.generate`, seed 0).

Every plan is replayed by :func:`sgkit.validate.validate_plan`; a rejected plan is
reported as ``INVALID``, not solved. Times are each planner's own report (Fast Downward's
"Planner time", sgkit's ``time``: grounding and search), then the whole process's wall
clock. Writes ``benchmarks/lama_fidelity.md``:

    .venv/bin/python benchmarks/lama_fidelity.py [--timeout 60] [--per-domain 2]
        [--planners fd-lama-first,sgkit-lama,classic] [--only NAME]
        [--out benchmarks/lama_fidelity.md]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from sgkit.bench.planners import PLANNERS, Answer, Planner, Sgkit
from sgkit.bench.runner import ask, load_average, machine
from sgkit.bench.speed import loaded
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.errors import PDDLError
from sgkit.pddl import load
from sgkit.pddl.writer import write_domain, write_problem
from sgkit.validate import parse_plan, validate_plan

ROOT = Path(__file__).resolve().parent.parent
TASKOGRAPHY = ROOT / "data" / "taskography"
IPC = ROOT / "tests" / "data" / "ipc"
BLOCKS = (20, 50, 100)
PLANNERS_COMPARED: list[Planner] = [
    PLANNERS["fd-lama-first"],
    Sgkit("sgkit-lama", "sgkit: LAMA's first search", "lama", "ff"),
    PLANNERS["classic"],                                 # sgkit lazy-gbfs, the old default
]


def problems(blocks_folder: Path, per_domain: int) -> list[tuple[str, Path, Path]]:
    """(name, domain file, problem file) of every problem compared, Blocks written into
    ``blocks_folder``."""
    cases = []
    for folder in sorted(p for p in TASKOGRAPHY.iterdir() if p.is_dir()):
        for number in range(30, 30 + per_domain):
            problem = folder / "train" / f"problem{number}.pddl"
            if problem.is_file():
                cases.append((f"{folder.name} {problem.stem}", folder / "domain.pddl",
                              problem))
    for folder in sorted(p for p in IPC.iterdir() if p.is_dir()):
        problem = next(p for p in sorted(folder.glob("*.pddl")) if p.name != "domain.pddl")
        cases.append((f"{folder.name} {problem.stem}", folder / "domain.pddl", problem))
    domain = blocks_folder / "blocks.pddl"
    domain.write_text(write_domain(blocks_domain()))
    for n in BLOCKS:
        problem = blocks_folder / f"blocks{n}.pddl"
        problem.write_text(write_problem(generate(n, n, 0)))
        cases.append((f"blocks {n} (seed 0)", domain, problem))
    return cases


def verdict(answer: Answer, domain: Path, problem: Path) -> str:
    """``solved`` only for a plan the validator accepts; else the planner's reason."""
    if answer.plan is None:
        return answer.reason
    try:
        steps = parse_plan(answer.plan)
    except PDDLError:
        return "INVALID"
    return answer.reason if validate_plan(*load(domain, problem), steps).valid else "INVALID"


def measure(planner: Planner, domain: Path, problem: Path, timeout: float) -> str:
    """One table cell: expansions, own time and wall time, or why there is no plan."""
    with tempfile.TemporaryDirectory(prefix="sgkit-lama-") as folder:
        answer, wall = ask(planner, domain, problem, Path(folder), timeout, 4096)
    reason = verdict(answer, domain, problem)
    if reason != "solved":
        return f"{reason} ({wall:.1f})"
    own = "?" if answer.time is None else f"{answer.time:.2f}"
    return f"{answer.expansions} / {own} / {wall:.1f}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--per-domain", type=int, default=2,
                        help="Taskography problems per domain, from problem30 on")
    parser.add_argument("--planners", default=",".join(p.name for p in PLANNERS_COMPARED),
                        help="comma-separated, of those above (default: all three)")
    parser.add_argument("--only", default="",
                        help="run only the problems whose name contains this (e.g. blocks)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "lama_fidelity.md")
    args = parser.parse_args()
    compared = [p for p in PLANNERS_COMPARED if p.name in args.planners.split(",")]
    load_before = load_average()
    rows = []
    with tempfile.TemporaryDirectory(prefix="sgkit-blocks-") as blocks_folder:
        for name, domain, problem in problems(Path(blocks_folder), args.per_domain):
            if args.only not in name:
                continue
            rows.append([name] + [measure(planner, domain, problem, args.timeout)
                                  for planner in compared])
            print(" | ".join(rows[-1]), flush=True)
    load_after = load_average()
    lines = [
        "# sgkit's LAMA against Fast Downward's lama-first",
        "",
        f"`python benchmarks/lama_fidelity.py --timeout {args.timeout:g} --per-domain "
        f"{args.per_domain} --planners {args.planners}"
        f"{f' --only {args.only}' if args.only else ''}`, "
        f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {machine()}, "
        f"load average {load_before} before and {load_after} after"
        f"{loaded((load_before, load_after))}; expansions do not depend on the load.",
        "",
        "Each cell: expansions / the planner's own time (s) / the whole process's wall "
        "time (s), for a plan that sgkit.validate accepts; otherwise why there is none "
        "(wall time). FD: `fast-downward.py --alias lama-first`; sgkit: `sgkit plan "
        "--search lama` (the default) and `--search lazy-gbfs` (`classic`).",
        "",
        "| problem | " + " | ".join(p.name for p in compared) + " |",
        "|" + "---|" * (1 + len(compared)),
        *("| " + " | ".join(row) + " |" for row in rows),
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
