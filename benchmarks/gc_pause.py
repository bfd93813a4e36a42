"""What pausing Python's garbage collector buys a search: expansions in a fixed time.

``sgkit.search.search`` runs every strategy inside
``sgkit.grounding.ground.without_garbage_collector``. This script measures why: it grounds
one problem, then runs the same search for the same wall-clock time twice in this process, once
as ``search()`` does (collector paused) and once calling the strategy directly with the
collector running, and prints the expansions each reached.

    .venv/bin/python benchmarks/gc_pause.py [--search lama] [--seconds 30] [DOMAIN PROBLEM]

The default problem is PDDLGym's manylogistics test problem 40 (64,700 ground operators).
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
from pathlib import Path

from sgkit.bench.runner import load_average, machine
from sgkit.grounding import ground
from sgkit.heuristics import make_heuristic
from sgkit.pddl import load
from sgkit.planner import solve_task
from sgkit.search import SEARCHES, TAKES_HEURISTIC
from sgkit.search.result import Budget

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path,
                        default=[PDDLGYM / "manylogistics.pddl",
                                 PDDLGYM / "manylogistics_test" / "problem40.pddl"])
    parser.add_argument("--search", default="lama", choices=sorted(SEARCHES))
    parser.add_argument("--seconds", type=float, default=30.0)
    args = parser.parse_args()
    if len(args.files) != 2:
        parser.error("give a DOMAIN and a PROBLEM file, or neither")
    task = ground(*load(*args.files))
    print(f"{machine()}, load average {load_average()}; {len(task.operators)} operators; "
          f"{args.search}, {args.seconds:g} s each")
    paused = solve_task(task, args.search, timeout=args.seconds)      # search(): paused
    assert gc.isenabled()
    strategy = SEARCHES[args.search]
    budget = Budget(args.seconds, None)
    if args.search in TAKES_HEURISTIC:
        running = strategy(task, make_heuristic("ff", task), budget)
    else:
        running = strategy(task, budget)
    for name, result in (("collector paused", paused), ("collector running", running)):
        print(f"{name:18} {result.reason:8} {result.expanded:7} expansions")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    sys.exit(main())
