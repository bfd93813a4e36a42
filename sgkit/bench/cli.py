"""``sgkit bench run`` and ``sgkit bench report``: the benchmark from the command line.

Both are subcommands of ``sgkit``'s one parser: :func:`add_bench_commands` declares them
(with the parser helpers of :mod:`sgkit.options`), ``sgkit.cli`` runs them within their
limits and turns a :class:`~sgkit.errors.UsageError` into one line and exit code 2::

    sgkit bench run --out runs.jsonl --sample 50 --seed 0 --jobs 2
    sgkit bench report --store runs.jsonl --out benchmarks

Exit codes are ``sgkit``'s (:mod:`sgkit.options`): 0 done, 1 stopped at
``--total-timeout``, 2 bad input (one line on stderr), 130 interrupted (what was finished
is in the store; run the same command again to resume). Each run has its own limits
(``--timeout``, ``--memory``, enforced in its own process). The command itself has a
memory bound too (``--total-memory``, the default of every command), but no wall-clock
limit unless ``--total-timeout`` is given, since a benchmark legitimately runs for hours.
"""

from __future__ import annotations

import argparse
import sys
from contextlib import ExitStack
from functools import partial
from pathlib import Path

from ..errors import UsageError
from ..options import (EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, add_limits, output_file,
                       output_folder, positive_float, positive_int)
from .planners import PLANNERS, planners

# Wall-clock seconds per run by suite: the thesis's 10 s on SGPlan; 30 s on Taskography,
# whose problems are 10-50 times larger (the limit its own benchmark uses for PLOI).
SUITE_TIMEOUTS = {"sgplan": 10.0, "taskography": 30.0}


def _names(text: str) -> list[str]:
    return [name.strip() for name in text.split(",") if name.strip()]


def add_bench_commands(bench_commands: argparse._SubParsersAction) -> None:
    """Declare ``run`` and ``report`` in ``sgkit bench``'s subcommands."""
    run = bench_commands.add_parser(
        "run", help="run planners on SGPlan tasks into a resumable store",
        description="Run planners on SGPlan or Taskography tasks into a resumable store.")
    _add_run_options(run)
    run.set_defaults(run=bench_run_command)
    report = bench_commands.add_parser(
        "report", help="tables and figures from a results store",
        description="Tables (Markdown) and figures (PNG) from a results store.")
    _add_report_options(report)
    report.set_defaults(run=bench_report_command)


def _add_run_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--suite", choices=tuple(SUITE_TIMEOUTS), default="sgplan",
                        help="sgplan (thesis 4.1) or taskography (the imported Gibson "
                             "problems, data/taskography/; default: sgplan)")
    parser.add_argument("--domains", type=_names, default=None,
                        help="with --suite taskography: comma-separated domains "
                             "(default: all eight)")
    parser.add_argument("--unseen", action="store_true",
                        help="with --suite taskography: only the train-split problems the "
                             "shipped PLOI checkpoints did not train on (the last 10 of 40)")
    parser.add_argument("--out", required=True, type=output_file,
                        help="the results store (JSON lines; reruns resume it)")
    parser.add_argument("--tasks", type=Path, default=None,
                        help="task folder with tasks.csv, e.g. one written by `sgkit sgplan "
                             "generate --out DIR` (default: SGPlan seed 0 in "
                             "data/sgplan/tasks/seed-0, generated there on first use)")
    parser.add_argument("--planners", type=_names, default=None,
                        help=f"comma-separated, from {','.join(PLANNERS)} (default: all)")
    parser.add_argument("--split", type=_names, default=None, help="comma-separated splits")
    parser.add_argument("--task-type", type=_names, default=None,
                        help="comma-separated task types (LoiL, PaP, ...)")
    parser.add_argument("--limit", type=positive_int, default=None,
                        help="at most this many tasks of each split and task type")
    parser.add_argument("--sample", type=positive_int, default=None,
                        help="N tasks of each task type, spread evenly over the splits")
    parser.add_argument("--seed", type=int, default=0, help="seed of --sample")
    parser.add_argument("--jobs", type=positive_int, default=1, help="runs at a time")
    parser.add_argument("--timeout", type=positive_float, default=None,
                        help="wall-clock seconds per run (default 10 on sgplan, as in the "
                             "thesis; 30 on taskography)")
    parser.add_argument("--memory", type=positive_int, default=2048,
                        help="address-space limit per run in MB (default 2048)")
    parser.add_argument("--dask", action="store_true",
                        help="dispatch through a Dask LocalCluster of --jobs workers")
    parser.add_argument("--scheduler", default=None,
                        help="dispatch through the Dask scheduler at this address")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_limits(parser, None, flag="--total-timeout", memory_flag="--total-memory")


def bench_run_command(args: argparse.Namespace) -> int:
    """``sgkit bench run``: plan, say what will run, run what the store lacks, summarise.
    The options after ``bench run`` in ``args.command_line`` go into the store's session
    line."""
    from ..learning.suites import TASKOGRAPHY_TRAIN
    from .cluster import ClusterUnavailable, dask_results
    from .runner import local_results, plan_runs, run_benchmark
    from .store import Store, StoreError
    from .tasks import load_tasks, select, stratified_sample, taskography_tasks

    if args.suite == "taskography" and args.tasks is not None:
        raise UsageError("argument --tasks: names an SGPlan task folder; --suite taskography "
                         "reads data/taskography/ (--domains, --split)")
    if args.suite != "taskography" and (args.domains is not None or args.unseen):
        raise UsageError("argument --domains/--unseen: --domains and --unseen go with "
                         "--suite taskography")
    hold = ExitStack()
    try:
        chosen = planners(args.planners)
        missing = [why for p in chosen if (why := p.missing())]
        if missing:
            raise ValueError(missing[0])
        store = Store(args.out)
        hold.enter_context(store.locked())
        timeout = args.timeout if args.timeout is not None else SUITE_TIMEOUTS[args.suite]
        if args.suite == "taskography":
            splits = args.split or ["train"]
            skip = TASKOGRAPHY_TRAIN if args.unseen else 0
            tasks = [t for split in splits
                     for t in taskography_tasks(args.domains, split, skip)]
            tasks = select(tasks, None, None, args.limit)
        else:
            if args.tasks is None:
                print(f"sgkit bench run: no --tasks: using {DEFAULT_TASKS_NOTE}",
                      file=sys.stderr)
            tasks = select(load_tasks(args.tasks), args.split, args.task_type, args.limit)
        if args.sample is not None:
            tasks = stratified_sample(tasks, args.sample, args.seed)
        runs, notes = plan_runs(tasks, chosen, timeout, args.memory)
        done = store.done()
    except (ValueError, FileNotFoundError, StoreError) as error:
        hold.close()
        print(f"sgkit bench run: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if store.incomplete_line is not None:
        notes.append(f"{store.path}:{store.incomplete_line}: an incomplete last line (a "
                     "write was interrupted) is cut off; its run is done again")
    for note in notes:
        print(f"sgkit bench run: {note}", file=sys.stderr)
    print(work_plan(runs, done, len(tasks), args.jobs, store), file=sys.stderr)
    if args.dask or args.scheduler:
        dispatch = partial(dask_results, scheduler=args.scheduler, workers=args.jobs)
        how = args.scheduler or "dask LocalCluster"
    else:
        dispatch = partial(local_results, jobs=args.jobs)
        how = "local"
    settings = {"jobs": args.jobs, "dispatch": how, "timeout": timeout, "suite": args.suite,
                "memory_mb": args.memory, "tasks": len(tasks)}
    with hold:
        try:
            summary = run_benchmark(runs, store, dispatch, args.command_line[2:],
                                    not args.quiet, settings)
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


#: Where the default tasks come from, said before they are read or generated.
DEFAULT_TASKS_NOTE = ("the SGPlan tasks of seed 0 in data/sgplan/tasks/seed-0 (generated "
                      "there on first use: 7080 tasks, about 110 MB, a minute or two); "
                      "--tasks DIR reads a folder written by `sgkit sgplan generate --out DIR`")


def work_plan(runs: list, done: set, tasks: int, jobs: int, store: "Store") -> str:
    """The plan of work, said before starting: how many runs, of what, and how long.

    The bound is every run to do taking its whole limit; the estimate uses the mean wall
    time of each planner's runs already in the store, or, for planners it has none of, in
    the committed sample (``benchmarks/results/sgplan_sample.jsonl``), when there is one.
    """
    from .store import Store

    todo = [run for run in runs if run.key not in done]
    names = list(dict.fromkeys(run.planner.name for run in runs))
    limit = max((run.timeout for run in runs), default=0.0)
    bound = sum(run.timeout for run in todo) / jobs
    text = (f"sgkit bench run: {len(runs)} runs ({tasks} tasks x {len(names)} planners: "
            f"{', '.join(names)}), {len(runs) - len(todo)} already in {store.path}; "
            f"{len(todo)} to do, {jobs} at a time, {limit:g} s limit each: at most "
            f"{_duration(bound)}")
    means = _mean_wall_times(store.results())
    sample = SAMPLE_STORE if SAMPLE_STORE.is_file() else None
    if sample is not None and any(run.planner.name not in means for run in todo):
        means = _mean_wall_times(Store(sample).results()) | means
    if todo and all(run.planner.name in means for run in todo):
        estimate = sum(means[run.planner.name] for run in todo) / jobs
        text += f", about {_duration(estimate)} at the planners' mean times so far"
    return text


SAMPLE_STORE = (Path(__file__).resolve().parents[2] / "benchmarks" / "results"
                / "sgplan_sample.jsonl")


def _mean_wall_times(records: list[dict]) -> dict[str, float]:
    times: dict[str, list[float]] = {}
    for record in records:
        if isinstance(record.get("wall_time"), (int, float)):
            times.setdefault(record["planner"], []).append(record["wall_time"])
    return {name: sum(values) / len(values) for name, values in times.items()}


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _add_report_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--store", required=True, type=Path, help="the results store")
    parser.add_argument("--out", type=output_folder, default=None,
                        help="folder for STORE-NAME.md and figures/ (default: the store's)")
    parser.add_argument("--ablate", default=None,
                        help="planner of the Table 6 ablation (default: fd-dijkstra)")
    add_limits(parser, None)


def bench_report_command(args: argparse.Namespace) -> int:
    """``sgkit bench report``: write the Markdown page and its PNG figures."""
    from .page import write_report
    from .store import Store, StoreError

    if not args.store.is_file():
        print(f"sgkit bench report: no store at {args.store}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        page = write_report(args.store, args.out, args.ablate)
    except (ValueError, StoreError) as error:
        print(f"sgkit bench report: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    store = Store(args.store)
    store.lines()
    if store.incomplete_line is not None:
        print(f"sgkit bench report: {store.path}:{store.incomplete_line}: an incomplete last "
              "line (a write was interrupted) is left out", file=sys.stderr)
    print(f"wrote {page}")
    return EXIT_OK

