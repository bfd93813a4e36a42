"""The ``sgkit`` command line: ``plan``, ``validate``, ``check``, and the commands of the
later packages (``sgplan generate``, ``house generate``, ``prune``, ``train``, ``bench``).

Exit codes are a contract other tools rely on: 0 when the command succeeded (a plan was
found, a plan is valid and harms nothing, a file parses), 1 when the answer is "no" (no
plan within the limits, an invalid or harmful plan), 2 on bad input, with one line on
stderr naming file:line:col. No Python traceback reaches the user.

Every command runs inside :func:`sgkit.limits.bounded`: a wall-clock limit (``--timeout``,
counted from the start of the process, reading and parsing included) and a memory bound
(``--memory``), stated by :func:`sgkit.options.add_limits` the same way for every command.
Reaching either is exit 1 with one line that says which and in what phase.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Callable, NoReturn, Sequence

# Start-up is part of every plan's time. sgkit searches in one thread and its numpy code
# (sgkit.heuristics.relaxation) never calls BLAS, yet numpy's OpenBLAS starts a worker
# thread per core when imported: on a busy 2-core machine that alone adds ~0.05-0.1 s to
# `sgkit plan` (benchmarks/planner_speed.py). Set before numpy is first imported (the
# registries below import sgkit.search, which imports numpy); a value the user chose wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .bench.cli import add_bench_commands
from .errors import GroundingLimit, PDDLError, UsageError
from .heuristics import HEURISTICS
from .learning.names import (ACTION_GUIDANCE, DEFAULT_GAMMA, DEFAULT_K, DEFAULT_MODE, GUIDANCE,
                             MODES)
from .limits import LimitReached, bounded, process_age
from .options import (EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_NO, EXIT_OK, Parser,
                      add_limits, os_error_line, output_file, output_folder, positive_int)
from .planner import DEFAULT_HEURISTIC, DEFAULT_SEARCH, GUIDED_SEARCH, solve_files
from .search import SEARCHES, PlanResult

EXIT_BROKEN_PIPE = 128 + 13          # what a Unix tool killed by SIGPIPE reports
#: The options of guided planning and their values when ``--guidance`` is given: without
#: ``--guidance`` they would be silently ignored, so giving one is a usage error.
GUIDED_DEFAULTS = {"model": None, "mode": DEFAULT_MODE, "gamma": DEFAULT_GAMMA, "k": DEFAULT_K,
                   "seed": 0}
#: Default wall-clock limits of the commands that read PDDL. A search may legitimately run
#: long, so `plan` gets ten minutes; reading and checking a file should take seconds. The
#: long commands (sgplan generate, bench run, train) have no default limit.
PLAN_TIMEOUT = 600.0
CHECK_TIMEOUT = 60.0


def _print_json(data: dict) -> None:
    print(json.dumps(data, indent=None))


# --- sgkit plan --------------------------------------------------------------------------

def plan_command(args: argparse.Namespace) -> int:
    """Plan within the limits. The library's own deadlines count from when it starts, a
    little after the process does, so in practice the command's limit (counted from the
    start of the process) is the one reached; its reason is reported like a result's."""
    start = time.perf_counter()
    args.report_limit = lambda reason: _report_plan(
        args, PlanResult(False, reason=reason), {}, time.perf_counter() - start)
    extra: dict = {}
    _guided_options(args)
    args.search = args.search or (DEFAULT_SEARCH if args.guidance is None else GUIDED_SEARCH)
    if args.guidance is None:
        result = solve_files(args.domain, args.problem, strategy=args.search,
                             heuristic=args.heuristic, timeout=args.time_limit,
                             node_limit=args.node_limit)
    else:                                  # guided planning (issue 5)
        from .pddl import load

        domain, problem = load(args.domain, args.problem)
        if args.guidance in ("ag", "policy"):      # Table 9's action baselines
            from .learning.actions import action_plan

            result = action_plan(domain, problem, args.guidance, args.model, args.gamma,
                                 args.time_limit, args.search, args.heuristic)
            extra = {"operators_used": result.operators_used,
                     "operators_total": result.operators_total}
        else:                              # PLOI-style planning over object scores
            from .learning.planners import GuideOptions, guided_plan

            options = GuideOptions(gamma=args.gamma, threshold=args.gamma, k=args.k,  # --gamma
                                   timeout=args.time_limit, strategy=args.search,
                                   heuristic=args.heuristic, node_limit=args.node_limit)
            result = guided_plan(domain, problem, args.guidance, args.model, args.mode,
                                 args.seed, options=options)
        extra |= {"objects_used": result.objects_used, "objects_total": result.objects_total,
                  "iterations": result.iterations, "inference_time": result.inference_time}
    return _report_plan(args, result, extra, time.perf_counter() - start)


def _report_plan(args: argparse.Namespace, result: PlanResult, extra: dict, total: float) -> int:
    """Print a plan result (a plan, or why there is none) and return its exit code."""
    if args.json:
        _print_json({"solved": result.solved, "plan": result.actions, "length": result.length,
                     "cost": result.cost, "expanded": result.expanded,
                     "generated": result.generated, "evaluated": result.evaluated,
                     "time": total, "ground_time": result.ground_time,
                     "search_time": result.search_time, "reason": result.reason, **extra})
    elif result.solved:
        print("\n".join(result.actions))
        print(f"; cost = {result.cost:g} (length {result.length})")
    else:
        print(f"sgkit: no plan found ({result.reason})", file=sys.stderr)
    return EXIT_OK if result.solved else EXIT_NO


def _guided_options(args: argparse.Namespace) -> None:
    """Refuse guided-planning options that the chosen guidance would ignore, then fill in
    the defaults of the rest (one usage line naming the option, as argparse's)."""
    given = [name for name, value in vars(args).items()
             if name in GUIDED_DEFAULTS and value is not None]
    unused = {None: given, "random": ["model"], "knn": ["model"],
              "ag": ["mode", "k", "seed"], "policy": ["mode", "k", "seed"]}
    for name in given:
        if name in unused.get(args.guidance, []):
            needs = "needs --guidance" if args.guidance is None else \
                f"is not used by --guidance {args.guidance}"
            args.usage_error(f"argument --{name}: {needs}")
    for name, default in GUIDED_DEFAULTS.items():
        if getattr(args, name) is None:
            setattr(args, name, default)


# --- sgkit validate ------------------------------------------------------------------------

def validate_command(args: argparse.Namespace) -> int:
    from .pddl import load
    from .pddl.parser import read_text
    from .validate import parse_constraint, parse_plan, validate_plan

    domain, problem = load(args.domain, args.problem)
    plan = parse_plan(read_text(args.plan), args.plan)
    constraints = [parse_constraint(*_named_formula(text), domain, problem, when)
                   for when, texts in (("final", args.final), ("always", args.always))
                   for text in texts]
    report = validate_plan(domain, problem, plan, constraints)
    if args.json:
        _print_json({"valid": report.valid, "goal_reached": report.goal_reached,
                     "steps_applied": report.steps_applied, "failed_step": report.failed_step,
                     "failure": report.failure, "cost": report.cost,
                     "partial_completion": report.partial_completion,
                     "harmful": report.harmful, "harms": report.harms,
                     "preexisting": report.preexisting})
    elif report.valid:
        print(f"plan valid: {len(plan)} steps, cost {report.cost:g}")
    else:
        print(f"plan invalid: {report.failure} "
              f"(partial completion {report.partial_completion:.2f})")
    if not args.json:
        for name in report.harms:
            print(f"harm: the plan violates '{name}'")
        for name in report.preexisting:
            print(f"preexisting: '{name}' is already violated in the initial state "
                  "(not judged as harm)")
    return EXIT_OK if report.valid and not report.harmful else EXIT_NO


def _named_formula(text: str) -> tuple[str, str]:
    """``"fridge-closed=(not (opened fridge1))"`` as its name and formula."""
    name, separator, formula = text.partition("=")
    if not separator or not name.strip() or not formula.strip():
        raise UsageError(f"argument --final/--always: a constraint is written NAME=FORMULA, "
                         f"not '{text}'")
    return name.strip(), formula.strip()


# --- sgkit check ---------------------------------------------------------------------------

def check_command(args: argparse.Namespace) -> int:
    """Parse, ground and summarise; exit 1 at a limit, with what was found before it."""
    from .pddl import load
    from .grounding import ground
    from .pddl import typecheck
    from .pddl.lexer import read_sexpr
    from .pddl.parser import Parser, read_text

    summary: dict = {}
    warnings: list[str] = []
    args.report_limit = lambda reason: _report_check(args, summary, warnings, reason)
    parser = Parser(args.domain)
    domain = parser.domain(read_sexpr(read_text(args.domain), args.domain))
    typecheck.check(domain)
    summary.update(domain=domain.name, requirements=list(domain.requirements),
                   types=[t.name for t in domain.types],
                   predicates=[p.name for p in domain.predicates],
                   derived_predicates=sorted(domain.derived_predicates),
                   actions=[a.name for a in domain.actions])
    warnings += parser.warnings
    if args.problem:
        domain, problem = load(args.domain, args.problem)
        summary.update(problem=problem.name, objects=len(problem.objects),
                       init_facts=len(problem.init))
        try:
            task = ground(domain, problem)
        except GroundingLimit as reached:        # memory while grounding
            raise LimitReached(reached.reason) from reached
        summary.update(ground_facts=len(task.facts), ground_operators=len(task.operators),
                       derived_facts=len(task.derived), axioms=len(task.axioms),
                       grounding_time=round(task.statistics["ground_time"], 4))
    return _report_check(args, summary, warnings, None)


def _report_check(args: argparse.Namespace, summary: dict, warnings: list[str],
                  limit: str | None) -> int:
    """Print what ``check`` found (and the limit that stopped it); the exit code."""
    if limit is not None:
        summary["limit"] = limit
    if args.json:
        _print_json({**summary, "warnings": warnings})
    else:
        for key, value in summary.items():
            text = ", ".join(value) if isinstance(value, list) else value
            print(f"{key:>18}: {text}")
        for warning in warnings:
            print(warning, file=sys.stderr)
        if limit is not None:
            print(f"sgkit: {limit}", file=sys.stderr)
    return EXIT_OK if limit is None else EXIT_NO


# --- sgkit sgplan generate -------------------------------------------------------------------

def sgplan_generate_command(args: argparse.Namespace) -> int:
    from .domains.sgplan import check_tasks, write_tasks
    from .domains.sgplan.generate import CACHE_DIR

    out = args.out if args.out is not None else CACHE_DIR / f"seed-{args.seed}"
    start = time.perf_counter()
    specs = write_tasks(out, args.seed, args.limit, args.jobs, progress=True)
    print(f"wrote {len(specs)} tasks to {out} in {time.perf_counter() - start:.1f} s")
    if not args.check:
        return EXIT_OK
    checks = check_tasks(specs, args.jobs, progress=True)
    failed = [c for c in checks if not c.ok]
    for code in dict.fromkeys(c.task_type for c in checks):
        mine = [c for c in checks if c.task_type == code]
        times = [c.ground_time + c.search_time for c in mine]
        print(f"{code:>5}: {len(mine)} tasks, plan time {sum(times) / len(times):.3f} s "
              f"on average, {max(times):.3f} s at most")
    for check in failed:
        print(f"sgkit: {check.id}: {'; '.join(check.issues)}", file=sys.stderr)
    print(f"{len(checks) - len(failed)} of {len(checks)} tasks solved with valid plans")
    return EXIT_NO if failed else EXIT_OK


# --- sgkit house generate, prune, train, bench: thin wrappers over the packages ----------

def house_generate_command(args: argparse.Namespace) -> int:
    from .domains.house.generate import house_generate_command as generate

    return generate(args.out, args.seed, args.limit)


def blocks_generate_command(args: argparse.Namespace) -> int:
    from .learning.suites import blocks_suite, write_suite

    suite = blocks_suite(args.suite)
    write_suite(suite, args.out)
    print(f"wrote Blocks suite {args.suite} to {args.out}: domain.pddl, "
          f"{len(suite.train)} problems in train/, {len(suite.test)} in test/")
    return EXIT_OK


def prune_command(args: argparse.Namespace) -> int:
    from .scenegraph.prune import prune_command as prune

    return prune(Path(args.domain), Path(args.problem), args.out)


# --- sgkit train ----------------------------------------------------------------------------

LABELS = ("plan", "sufficient", "regression", "pruned-plan")   # labels.LABELERS keys


def problem_paths(spec: str, domain_file: str | Path) -> list[Path]:
    """A folder's or a glob's problem files in numeric order (problem2 before problem10),
    leaving out the domain file."""
    from .domains.pddlgym import problem_files

    def natural(path: Path) -> list:
        return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", str(path))]

    folder = Path(spec)
    paths = problem_files(folder) if folder.is_dir() else sorted(map(Path, glob.glob(spec)),
                                                                 key=natural)
    domain = Path(domain_file).resolve()
    return [p for p in paths if p.resolve() != domain and p.name != "domain.pddl"]


def train_parser() -> argparse.ArgumentParser:
    """``sgkit train``'s own parser (torch is imported for its defaults, so only when the
    command runs)."""
    from .learning.models import MODELS
    from .learning.scorer import TrainConfig

    parser = Parser(
        prog="sgkit train", description="Train an object scorer (PLOI's GNN or the GAT).")
    parser.add_argument("--domain", required=True, help="domain PDDL file")
    parser.add_argument("--problems", required=True, help="folder of problem files, or a glob")
    parser.add_argument("--labels", default="plan", choices=LABELS)
    parser.add_argument("--model", default=TrainConfig.model, choices=sorted(MODELS))
    parser.add_argument("--spatial", action="store_true", help="pile/height attributes (Blocks)")
    parser.add_argument("--epochs", type=positive_int, default=TrainConfig.epochs)
    parser.add_argument("--seed", type=int, default=TrainConfig.seed)
    parser.add_argument("--out", required=True, type=output_file, help="checkpoint file to write")
    return parser


def train_command(args: argparse.Namespace) -> int:
    """``sgkit train``: label the problems, train, write the checkpoint. Exit code 0 or 2."""
    return train(args.arguments)


def train(argv: list[str]) -> int:
    """``sgkit train`` on its own arguments (see :func:`train_command`)."""
    try:
        args = train_parser().parse_args(argv)
    except SystemExit as stop:                        # argparse already printed why
        return EXIT_OK if stop.code == 0 else EXIT_BAD_INPUT
    try:
        model, examples, label_time, train_time = _train(args)
    except (PDDLError, ValueError) as error:
        print(f"sgkit: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as error:
        print(f"sgkit: {os_error_line(error)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    config = model.config
    best = min(model.history, key=lambda h: h["val_loss"] if h["val_loss"] is not None
               else h["train_loss"])
    stopped = (f", stopped early: no better loss in {config.patience} epochs"
               if len(model.history) < config.epochs else "")
    print(f"labelled {examples} problems in {label_time:.1f} s; trained {args.model} for "
          f"{len(model.history)} of {config.epochs} epochs in {train_time:.1f} s "
          f"(best epoch {best['epoch']}{stopped}); wrote {args.out}")
    return EXIT_OK


def _train(args: argparse.Namespace):
    """Label, train and save: (the model, how many problems, labelling and training time)."""
    from .learning.scorer import TrainConfig
    from .learning.training import train as fit_scorer
    from .pddl import load
    from .progress import progress as progress_bar

    labeler = _labeler(args.labels)
    paths = problem_paths(args.problems, args.domain)
    if not paths:
        raise ValueError(f"no problem files match {args.problems}")
    start = time.perf_counter()
    examples = []
    for path in progress_bar(paths, desc=f"{args.labels} labels", unit="problem"):
        domain, problem = load(args.domain, path)
        examples.append((domain, problem, set(labeler(domain, problem))))
    label_time = time.perf_counter() - start
    config = TrainConfig(model=args.model, spatial=args.spatial, epochs=args.epochs,
                         seed=args.seed)
    start = time.perf_counter()
    model = fit_scorer(examples, config)
    model.save(args.out)
    return model, len(examples), label_time, time.perf_counter() - start


def _labeler(name: str):
    """The labeller ``name`` of sgkit.learning.labels, imported only when needed."""
    try:
        from .learning.labels import LABELERS
    except ImportError as error:
        raise ValueError(f"--labels {name} needs sgkit.learning.labels, which could not be "
                         f"imported ({error})") from None
    if name not in LABELERS:
        raise ValueError(f"sgkit.learning.labels has no '{name}' labeller")
    return LABELERS[name]


# --- entry point ---------------------------------------------------------------------------

def command_group(commands: argparse._SubParsersAction, name: str,
                  text: str) -> argparse._SubParsersAction:
    """The subcommands of a command that is a group of them (``sgkit sgplan generate``)."""
    group = commands.add_parser(name, help=text)
    return group.add_subparsers(dest=f"{name}_command", metavar="COMMAND", required=True,
                                parser_class=Parser)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="sgkit", description="Task planning over PDDL and 3D scene graphs.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    plan = commands.add_parser("plan", help="find a plan for a PDDL problem")
    plan.add_argument("domain")
    plan.add_argument("problem")
    plan.add_argument("--search", default=None, choices=SEARCHES,
                      help=f"search strategy (default {DEFAULT_SEARCH}; with --guidance, "
                           f"{GUIDED_SEARCH} on each reduced problem)")
    plan.add_argument("--heuristic", default=DEFAULT_HEURISTIC, choices=HEURISTICS,
                      help=f"heuristic (default {DEFAULT_HEURISTIC}; lama uses its own pair)")
    add_limits(plan, PLAN_TIMEOUT)
    plan.add_argument("--node-limit", type=positive_int, default=None, help="maximum expansions")
    plan.add_argument("--json", action="store_true", help="print one JSON object")
    guided = plan.add_argument_group("planning with object importance (PLOI, thesis 2.4.2a)")
    guided.add_argument("--guidance", choices=(*GUIDANCE, *ACTION_GUIDANCE), default=None)
    guided.add_argument("--model", default=None,
                        help="checkpoint for gnn/gat (object) or ag/policy (action) guidance")
    guided.add_argument("--mode", choices=MODES, default=None,
                        help=f"default: {DEFAULT_MODE}")
    guided.add_argument("--gamma", type=float, default=None,
                        help="threshold decay (incremental, ag) or threshold (one-shot); "
                             f"default {DEFAULT_GAMMA:g}")
    guided.add_argument("--k", type=positive_int, default=None,
                        help=f"objects kept by top-k (default {DEFAULT_K})")
    guided.add_argument("--seed", type=int, default=None, help="seed of random guidance")
    plan.set_defaults(run=plan_command, usage_error=plan.error)

    validate = commands.add_parser("validate", help="check a plan against a problem")
    validate.add_argument("domain")
    validate.add_argument("problem")
    validate.add_argument("plan")
    validate.add_argument("--final", action="append", default=[], metavar="NAME=FORMULA",
                          help="do-no-harm constraint that must hold where the plan ends")
    validate.add_argument("--always", action="append", default=[], metavar="NAME=FORMULA",
                          help="do-no-harm constraint that must hold in every state")
    validate.add_argument("--json", action="store_true")
    add_limits(validate, CHECK_TIMEOUT)
    validate.set_defaults(run=validate_command)

    check = commands.add_parser("check", help="parse (and ground) PDDL and summarise it")
    check.add_argument("domain")
    check.add_argument("problem", nargs="?")
    add_limits(check, CHECK_TIMEOUT)
    check.add_argument("--json", action="store_true")
    check.set_defaults(run=check_command)

    sgplan_commands = command_group(commands, "sgplan", "the SGPlan benchmark of AI2-THOR rooms")
    generate = sgplan_commands.add_parser(
        "generate", help="write the SGPlan tasks as PDDL (domain, problems, tasks.csv)")
    generate.add_argument("--out", type=output_folder, default=None,
                          help="output folder (default: data/sgplan/tasks/seed-N)")
    generate.add_argument("--seed", type=int, default=0)
    generate.add_argument("--limit", type=positive_int, default=None,
                          help="at most this many tasks of each split and task type")
    generate.add_argument("--jobs", type=positive_int, default=1, help="worker processes")
    generate.add_argument("--check", action="store_true",
                          help="also plan every task and validate the plan")
    add_limits(generate, None)
    generate.set_defaults(run=sgplan_generate_command)

    house_commands = command_group(commands, "house", "building-scale houses of several real rooms")
    house_generate = house_commands.add_parser("generate", help="write the house task set")
    house_generate.add_argument("--out", type=output_folder, required=True,
                                help="output folder")
    house_generate.add_argument("--seed", type=int, default=0)
    house_generate.add_argument("--limit", type=positive_int, default=None)
    add_limits(house_generate, None)
    house_generate.set_defaults(run=house_generate_command)

    blocks_commands = command_group(commands, "blocks",
                                    "the Blocks suites of the learning experiments")
    blocks_generate = blocks_commands.add_parser(
        "generate", help="write a suite's domain and train/test problems (for sgkit train)")
    blocks_generate.add_argument("--suite", choices=["a", "b"], default="b",
                                 help="a: 17-25 blocks to train, 110-155 to test; "
                                      "b: 10-15 and 15-55 (default b)")
    blocks_generate.add_argument("--out", type=output_folder, required=True,
                                 help="output folder")
    add_limits(blocks_generate, None)
    blocks_generate.set_defaults(run=blocks_generate_command)

    prune = commands.add_parser("prune", help="SCRUB-style rule-based pruning of a problem")
    prune.add_argument("domain")
    prune.add_argument("problem")
    prune.add_argument("--out", type=output_file, required=True,
                       help="file for the pruned problem")
    add_limits(prune, CHECK_TIMEOUT)
    prune.set_defaults(run=prune_command)

    train = commands.add_parser(
        "train", add_help=False,
        help="train an object-importance model (PLOI, GAT); limits: --timeout SECONDS "
             "(default: none), --memory MB (default 4096)")
    add_limits(train, None)
    train.set_defaults(run=train_command, passthrough=True)     # `sgkit train --help`

    add_bench_commands(command_group(commands, "bench", "run and report the SGPlan benchmark"))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command within its limits. ``argv=None`` means this process's own command
    line (the ``sgkit`` script): then the limit counts from the start of the process, and
    a command stopped at a limit exits at once, since freeing what it had built can take
    seconds (a second for a 400-block grounding)."""
    started = time.perf_counter() - (process_age() if argv is None else 0.0)
    parser = build_parser()
    args, rest = parser.parse_known_args(argv)
    if getattr(args, "passthrough", False):     # train parses its own options
        args.arguments = rest
    elif rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    else:                               # as given: `bench run` records it in its store
        args.command_line = list(sys.argv[1:] if argv is None else argv)
    run: Callable[[argparse.Namespace], int] = args.run
    stop = (lambda limit: _exit_now(_report_limit(args, limit))) if argv is None else None
    try:
        with bounded(getattr(args, "time_limit", None), getattr(args, "memory_limit", None),
                     started, stop):
            code = run(args)
        sys.stdout.flush()           # a closed pipe shows here, not at interpreter exit
        return code
    except LimitReached as limit:
        code = _report_limit(args, limit)
        if argv is None:
            _exit_now(code)
        return code
    except (PDDLError, UsageError) as error:
        print(f"sgkit: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("sgkit: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:          # `sgkit check ... | head`: the reader has gone
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except RecursionError:
        print("sgkit: input nested too deeply to process", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as error:      # an unknown name, a bad checkpoint
        print(f"sgkit: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as error:         # a path that cannot be read or written
        print(f"sgkit: {os_error_line(error)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as error:  # a bug in sgkit: still one line, and a distinct code
        print(f"sgkit: internal error: {type(error).__name__}: {error}", file=sys.stderr)
        return EXIT_INTERNAL


def _report_limit(args: argparse.Namespace, limit: LimitReached) -> int:
    """Report a command stopped at a limit (as the command's result, for ``plan`` and
    ``check``; else one line with the limit) and return its exit code, 1."""
    report = getattr(args, "report_limit", None)
    if report is not None:
        return report(limit.reason)
    bound = f" (the limit is {limit.bound})" if limit.bound else ""
    print(f"sgkit: stopped: {limit.reason}{bound}", file=sys.stderr)
    return EXIT_NO


def _exit_now(code: int) -> NoReturn:
    """End the process without freeing its objects (the limit holds to the very end);
    worker processes it started (``--jobs``) are killed first, not left behind."""
    if "multiprocessing" in sys.modules:
        for child in sys.modules["multiprocessing"].active_children():
            child.kill()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    sys.exit(main())
