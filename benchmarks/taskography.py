"""Planning in real buildings: the Taskography benchmark (Gibson 3D scene graphs) in sgkit.

The thesis ends (section 5) with its next step, a benchmark on Gibson's 3D scene graphs;
Taskography (Agia et al., CoRL 2021) is that benchmark, and ``data/taskography/`` holds the
train splits of eight of its domains (``scripts/import_taskography.py``). This script

* with ``--train``, trains one PLOI checkpoint per domain, ``data/models/ploi-<domain>.pt``
  (:func:`sgkit.bench.taskography_models.train_domain`: the first 30 train problems, labelled
  with the objects of a plan found on the SCRUB-pruned problem one goal fact at a time and
  checked on the full one), and writes what each cost to
  ``benchmarks/results/taskography_training.csv``;
* runs, on the other 10 problems of each domain (which no model has seen), sgkit's default
  planner (``lama``), lazy greedy h_FF (``classic``), Fast Downward lama-first, PLOI with a goal agenda (one goal fact at a time, each
  on the objects PLOI keeps for it: on Rearrangement(10) a plan names about half of the
  building, so PLOI's incremental planner keeps too much to plan the whole goal at once;
  LAMA plans the steps, since lazy greedy h_FF stalls on the lifted goals) and
  hierarchical PLOI (rooms first), each
  as a whole process under one wall-clock limit (default 30 s), through the benchmark
  harness (:mod:`sgkit.bench`: every plan validated on the full problem, a resumable store);
* writes ``benchmarks/taskography.md`` (``sgkit bench report``'s Taskography page: ours
  beside Taskography's published numbers, the machine, load and limits) and the figure.

The runs are ``sgkit bench run --suite taskography --unseen ...``, the store
``benchmarks/out/taskography.jsonl`` (it resumes after an interruption; delete it to start
over), copied to ``benchmarks/results/taskography.jsonl`` for the report. Run
``python benchmarks/taskography.py [--train] [--problems N] [--jobs N]``.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from pathlib import Path

from sgkit.bench.taskography_models import train_domain
from sgkit.cli import main as sgkit
from sgkit.domains.taskography import DOMAINS
from sgkit.paths import models_dir

ROOT = Path(__file__).resolve().parent.parent
PLANNERS = ("lama", "classic", "fd-lama-first", "ploi-agenda", "ploi-hierarchical")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--train", action="store_true", help="retrain the eight checkpoints")
    parser.add_argument("--domains", default=",".join(DOMAINS))
    parser.add_argument("--planners", default=",".join(PLANNERS))
    parser.add_argument("--problems", type=int, default=None,
                        help="test problems per domain (default: all 10 unseen ones)")
    parser.add_argument("--timeout", type=float, default=None, help="default: 30 s")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--store", type=Path, default=ROOT / "benchmarks/out/taskography.jsonl")
    args = parser.parse_args(argv)
    if args.train:
        rows = []
        for name in args.domains.split(","):
            model, row = train_domain(name)
            model.save(models_dir() / row["checkpoint"])
            rows.append(row)
        with open(ROOT / "benchmarks/results/taskography_training.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        for row in rows:
            print(row)
    run = ["--suite", "taskography", "--unseen", "--domains", args.domains,
           "--planners", args.planners, "--jobs", str(args.jobs), "--out", str(args.store)]
    run += ["--limit", str(args.problems)] if args.problems is not None else []
    run += ["--timeout", str(args.timeout)] if args.timeout is not None else []
    code = sgkit(["bench", "run", *run])
    if code != 0:
        return code
    results = ROOT / "benchmarks/results/taskography.jsonl"
    shutil.copyfile(args.store, results)
    return sgkit(["bench", "report", "--store", str(results), "--out", str(ROOT / "benchmarks")])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
