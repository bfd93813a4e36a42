"""``sgkit bench run`` and ``sgkit bench report``: the benchmark from the command line.

Each command parses its own arguments, so ``sgkit.cli`` only has to hand them over::

    sgkit bench run --out runs.jsonl --sample 50 --seed 0 --jobs 2
    sgkit bench report --store runs.jsonl --out benchmarks

Exit codes follow ``sgkit``'s: 0 done, 2 bad input (one line on stderr), 130 interrupted
(what was finished is in the store; run the same command again to resume).
"""

from __future__ import annotations

import argparse
import sys
from functools import partial
from pathlib import Path

from .planners import PLANNERS, planners
from .store import Store, StoreError
from ..learning.suites import TASKOGRAPHY_TRAIN
from .tasks import load_tasks, select, stratified_sample, taskography_tasks

EXIT_OK, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 2, 130
# Wall-clock seconds per run by suite: the thesis's 10 s on SGPlan; 30 s on Taskography,
# whose problems are 10-50 times larger (the limit its own benchmark uses for PLOI).
SUITE_TIMEOUTS = {"sgplan": 10.0, "taskography": 30.0}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def _names(text: str) -> list[str]:
    return [name.strip() for name in text.split(",") if name.strip()]


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
    return value


def run_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sgkit bench run",
                     description="Run planners on SGPlan or Taskography tasks into a "
                                 "resumable store.")
    parser.add_argument("--suite", choices=tuple(SUITE_TIMEOUTS), default="sgplan",
                        help="sgplan (thesis 4.1) or taskography (the imported Gibson "
                             "problems, data/taskography/; default: sgplan)")
    parser.add_argument("--domains", type=_names, default=None,
                        help="with --suite taskography: comma-separated domains "
                             "(default: all eight)")
    parser.add_argument("--unseen", action="store_true",
                        help="with --suite taskography: only the train-split problems the "
                             "shipped PLOI checkpoints did not train on (the last 10 of 40)")
    parser.add_argument("--out", required=True, type=Path,
                        help="the results store (JSON lines; reruns resume it)")
    parser.add_argument("--tasks", type=Path, default=None,
                        help="task folder with tasks.csv (default: SGPlan seed 0, "
                             "generated on first use)")
    parser.add_argument("--planners", type=_names, default=None,
                        help=f"comma-separated, from {','.join(PLANNERS)} (default: all)")
    parser.add_argument("--split", type=_names, default=None, help="comma-separated splits")
    parser.add_argument("--task-type", type=_names, default=None,
                        help="comma-separated task types (LoiL, PaP, ...)")
    parser.add_argument("--limit", type=_positive, default=None,
                        help="at most this many tasks of each split and task type")
    parser.add_argument("--sample", type=_positive, default=None,
                        help="N tasks of each task type, spread evenly over the splits")
    parser.add_argument("--seed", type=int, default=0, help="seed of --sample")
    parser.add_argument("--jobs", type=_positive, default=1, help="runs at a time")
    parser.add_argument("--timeout", type=float, default=None,
                        help="wall-clock seconds per run (default 10 on sgplan, as in the "
                             "thesis; 30 on taskography)")
    parser.add_argument("--memory", type=_positive, default=2048,
                        help="address-space limit per run in MB (default 2048)")
    parser.add_argument("--dask", action="store_true",
                        help="dispatch through a Dask LocalCluster of --jobs workers")
    parser.add_argument("--scheduler", default=None,
                        help="dispatch through the Dask scheduler at this address")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def bench_run_command(argv: list[str]) -> int:
    """``sgkit bench run``: plan, run what the store lacks, print a summary line."""
    from .cluster import ClusterUnavailable, dask_results
    from .runner import local_results, plan_runs, run_benchmark

    parser = run_parser()
    args = parser.parse_args(argv)
    try:
        chosen = planners(args.planners)
        missing = [why for p in chosen if (why := p.missing())]
        if missing:
            raise ValueError(missing[0])
        timeout = args.timeout if args.timeout is not None else SUITE_TIMEOUTS[args.suite]
        if args.suite == "taskography":
            if args.tasks is not None:
                raise ValueError("--tasks names an SGPlan task folder; --suite taskography "
                                 "reads data/taskography/ (--domains, --split)")
            splits = args.split or ["train"]
            skip = TASKOGRAPHY_TRAIN if args.unseen else 0
            tasks = [t for split in splits
                     for t in taskography_tasks(args.domains, split, skip)]
            tasks = select(tasks, None, None, args.limit)
        elif args.domains is not None or args.unseen:
            raise ValueError("--domains and --unseen go with --suite taskography")
        else:
            tasks = select(load_tasks(args.tasks), args.split, args.task_type, args.limit)
        if args.sample is not None:
            tasks = stratified_sample(tasks, args.sample, args.seed)
        runs, notes = plan_runs(tasks, chosen, timeout, args.memory)
        store = Store(args.out)
        store.done()
    except (ValueError, FileNotFoundError, StoreError) as error:
        print(f"sgkit bench run: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for note in notes:
        print(f"sgkit bench run: {note}", file=sys.stderr)
    if args.dask or args.scheduler:
        dispatch = partial(dask_results, scheduler=args.scheduler, workers=args.jobs)
        how = args.scheduler or "dask LocalCluster"
    else:
        dispatch = partial(local_results, jobs=args.jobs)
        how = "local"
    settings = {"jobs": args.jobs, "dispatch": how, "timeout": timeout, "suite": args.suite,
                "memory_mb": args.memory, "tasks": len(tasks)}
    try:
        summary = run_benchmark(runs, store, dispatch, argv, not args.quiet, settings)
    except ClusterUnavailable as error:
        print(f"sgkit bench run: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"sgkit bench run: interrupted; finished runs are in {store.path}, "
              "rerun the same command to resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"{summary['ran']} runs done, {summary['skipped']} already in {store.path}; "
          f"{summary['solved']} of {summary['runs']} solved")
    return EXIT_OK


def report_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sgkit bench report",
                     description="Tables (Markdown) and figures (PNG) from a results store.")
    parser.add_argument("--store", required=True, type=Path, help="the results store")
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for STORE-NAME.md and figures/ (default: the store's)")
    parser.add_argument("--ablate", default=None,
                        help="planner of the Table 6 ablation (default: fd-dijkstra)")
    return parser


def bench_report_command(argv: list[str]) -> int:
    """``sgkit bench report``: write the Markdown page and its PNG figures."""
    from .page import write_report

    args = report_parser().parse_args(argv)
    if not args.store.is_file():
        print(f"sgkit bench report: no store at {args.store}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        page = write_report(args.store, args.out, args.ablate)
    except (ValueError, StoreError) as error:
        print(f"sgkit bench report: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"wrote {page}")
    return EXIT_OK


if __name__ == "__main__":
    command = {"run": bench_run_command, "report": bench_report_command}
    if len(sys.argv) < 2 or sys.argv[1] not in command:
        print("usage: python -m sgkit.bench.cli {run,report} ...", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    sys.exit(command[sys.argv[1]](sys.argv[2:]))
