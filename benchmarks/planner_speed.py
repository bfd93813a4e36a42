"""Planner speed: sgkit, pyperplan and Fast Downward on the same PDDL files, whole processes.

The measurement, its rules and its tables are :mod:`sgkit.bench.speed`'s (issues 2 and 12);
the cold and warm start of the compiled heuristics are :mod:`sgkit.bench.start_up`'s. This
script reads the options and writes the results.

Run ``python benchmarks/planner_speed.py`` (``make bench``); ``--help`` lists the options.
It writes ``benchmarks/planner_speed.md`` and, in the work folder (``benchmarks/out/``),
the PDDL files, ``runs.csv`` (one line per run) and ``planner_speed.csv`` (the summary).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from dataclasses import asdict
from datetime import datetime
from pathlib import Path

import pandas as pd

from sgkit.bench import speed, start_up
from sgkit.bench.runner import load_average

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
EXIT_SETUP = 2


def parse_arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="one seed, blocks-20 and the first gripper problem only")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="seconds per planner run (default 60)")
    parser.add_argument("--eager-timeout", type=float, default=None,
                        help="seconds for the eager-GBFS runs (pyperplan, sgkit-gbfs), which "
                             "time out on large Blocks (default: --timeout)")
    parser.add_argument("--seeds", type=int, default=3, help="Blocks problems per size")
    parser.add_argument("--planners", default=",".join(speed.DEFAULT_PLANNERS),
                        help="comma-separated subset of "
                             f"{','.join(speed.DEFAULT_PLANNERS + speed.OPTIONAL_PLANNERS)}")
    parser.add_argument("--groups", default=",".join(speed.DEFAULT_GROUPS),
                        help=f"comma-separated problem groups among {','.join(speed.GROUPS)}, "
                             "or 'blocks' and 'taskography' for all of theirs (default: "
                             "the Blocks sizes, gripper, logistics, logistics-large)")
    parser.add_argument("--taskography", type=lambda text: Path(text).resolve(),
                        default=ROOT / "data" / "taskography",
                        help="folder of the Taskography domains (default data/taskography)")
    parser.add_argument("--limit", type=int, default=None,
                        help="at most this many problems per PDDLGym or Taskography group")
    parser.add_argument("--start-up", action="store_true",
                        help="also time the first plans with an empty numba cache and again "
                             "with it filled (cold and warm start)")
    # Absolute: every planner runs in a fresh folder of its own, not in this one.
    parser.add_argument("--out", type=lambda text: Path(text).resolve(),
                        default=ROOT / "benchmarks" / "out",
                        help="work folder for the PDDL files and CSVs")
    parser.add_argument("--table", type=Path, default=None,
                        help="Markdown output (default benchmarks/planner_speed.md; with "
                             "--quick, planner_speed.md in the work folder)")
    args = parser.parse_args(argv)
    args.planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    unknown = set(args.planners) - set(speed.SPEED_PLANNERS)
    if unknown:
        parser.error(f"unknown planner(s) {', '.join(sorted(unknown))}")
    args.groups = [name for g in args.groups.split(",") if g.strip()
                   for name in speed.FAMILIES.get(g.strip(), (g.strip(),))]
    unknown = set(args.groups) - set(speed.GROUPS)
    if unknown:
        parser.error(f"unknown group(s) {', '.join(sorted(unknown))}")
    return args


def chosen_benchmarks(args: argparse.Namespace) -> list[speed.Benchmark]:
    """The problems of the groups asked for (with --quick: one Blocks and one gripper)."""
    if args.quick:
        return (speed.blocks_benchmarks(args.out, (20,), 1)
                + speed.pddlgym_benchmarks(args.out, PDDLGYM, *speed.EXTERNAL[0], limit=1))
    return speed.benchmarks_of(args.groups, args.out, PDDLGYM, args.taskography, args.seeds,
                               args.limit)


def large_tasks(out: Path) -> list[tuple[str, Path, Path]]:
    """A task that compiles the relaxed heuristics under the default tiers (more than
    20,000 relaxed actions), for the cold and warm start: the first of blocks-150."""
    return [(f"{b.group} {b.name}", b.domain, b.problem)
            for b in speed.blocks_benchmarks(out, (150,), 1)]


def main(argv: list[str] | None = None) -> int:
    args = parse_arguments(argv)
    started = datetime.now().strftime("%Y-%m-%d %H:%M")
    load_at_start = load_average()
    try:
        speed.check_setup(args.planners)
        benchmarks = chosen_benchmarks(args)
    except speed.SetupError as error:
        print(f"planner_speed: {error}", file=sys.stderr)
        return EXIT_SETUP
    eager_timeout = args.eager_timeout or args.timeout
    limits = {p: eager_timeout if p in speed.EAGER else args.timeout for p in args.planners}
    extra = start_up.section(start_up.measure(large_tasks(args.out))) if args.start_up else []
    runs = speed.measure_all(benchmarks, args.planners, limits)
    options = sys.argv[1:] if argv is None else argv
    command = shlex.join(["python", "benchmarks/planner_speed.py", *options])
    loads = (load_at_start, load_average())
    page, rows = speed.report(runs, args.planners, limits, command, started, loads, ROOT, extra)
    pd.DataFrame([asdict(r) for r in runs]).convert_dtypes().to_csv(args.out / "runs.csv", index=False)
    pd.DataFrame(rows).to_csv(args.out / "planner_speed.csv", index=False)
    table = args.table or (args.out / "planner_speed.md" if args.quick
                           else ROOT / "benchmarks" / "planner_speed.md")
    table.write_text(page)
    print(page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
