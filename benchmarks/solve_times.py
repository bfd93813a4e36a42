"""Whole ``sgkit plan`` processes on search-heavy problems, for a before/after table (issue 12).

For each problem and search, runs ``python -m sgkit.cli plan --json --timeout T`` as a child
process with ``PYTHONPATH`` set to each ``--tree`` given (a checkout: main's, say, and a
branch's), and reports solved or not, the plan length, expansions, the search time sgkit
reports, and the child's wall clock and CPU time (user + system, from ``getrusage``). The
problems default to PDDLGym's ``manylogistics`` test problems 40-42, the ones issue 12 says
the default planner did not solve within 30 s; ``--problems demo`` is make demo's 12-block
problem, where start-up dominates. Prints a Markdown table.

Run: ``python benchmarks/solve_times.py --tree /path/to/main --tree . [--timeout 30]
[--searches lazy-gbfs,lama] [--problems demo,40,41,42] [--runs N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from relaxation_equivalence import header  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
PROBLEMS = {"demo": (ROOT / "sgkit" / "data" / "blocks" / "domain.pddl",
                     ROOT / "sgkit" / "data" / "blocks" / "demo.pddl"),
            **{str(n): (PDDLGYM / "manylogistics.pddl",
                        PDDLGYM / "manylogistics_test" / f"problem{n}.pddl")
               for n in (40, 41, 42)}}


def run(tree: Path, domain: Path, problem: Path, search: str, timeout: float) -> dict:
    """One ``sgkit plan`` process: its JSON answer with its wall and CPU seconds."""
    env = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "sgkit.cli", "plan", "--json", "--timeout",
                           str(timeout), "--search", search, str(domain), str(problem)],
                          env=env, cwd=tree, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    answer = json.loads(done.stdout) if done.stdout.startswith("{") else {"reason": "error"}
    return {**answer, "wall": wall, "cpu": cpu}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tree", type=lambda text: Path(text).resolve(), action="append",
                        required=True, help="a checkout to run sgkit from (repeatable)")
    parser.add_argument("--timeout", type=float, default=30.0)
    parser.add_argument("--searches", default="lazy-gbfs,lama")
    parser.add_argument("--problems", default="40,41,42",
                        help="of demo (make demo's) and 40, 41, 42 (manylogistics test)")
    parser.add_argument("--runs", type=int, default=1, help="runs per cell (medians)")
    args = parser.parse_args(argv)
    problems = [PROBLEMS[name] for name in args.problems.split(",")]
    print(header("solve_times.py", argv))
    print("| problem | search | tree | result | length | expanded | search s | wall s | "
          "CPU s |\n|---|---|---|---|---|---|---|---|---|")
    for domain, problem in problems:
        for search in args.searches.split(","):
            for tree in args.tree:
                runs = [run(tree, domain, problem, search, args.timeout)
                        for _ in range(args.runs)]
                last = runs[-1]
                median = {key: statistics.median(r.get(key) or 0.0 for r in runs)
                          for key in ("search_time", "wall", "cpu")}
                print(f"| {problem.stem} | {search} | {tree.name} | {last['reason']} | "
                      f"{last.get('length', '')} | {last.get('expanded', '')} | "
                      f"{median['search_time']:.2f} | {median['wall']:.2f} | "
                      f"{median['cpu']:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
