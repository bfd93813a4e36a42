"""Planner speed: sgkit, pyperplan and Fast Downward on the same PDDL files, whole processes.

Issue 2 asks that sgkit be fast enough to be the planner the rest of the toolkit calls in a
loop (PLOI plans many reduced problems, thesis 2.4.2a and 3.2), and issue 12 that it reach
Fast Downward's speed where search dominates; both ask that the claim be measured, not
asserted. This module is that measurement (``benchmarks/planner_speed.py`` runs it), with
the metrics thesis 3.1.1 uses to compare planners (problems solved, wall-clock planning
time, plan length), on Blocks with many irrelevant objects (the situation of thesis
Figure 12), on PDDLGym's gripper, logistics and ferry, and on Taskography. It follows the
usual rules of a planner comparison:

* **Same input.** Every problem is written once as plain PDDL (PDDLGym's action predicates
  removed, by :func:`sgkit.pddl.load`) and all planners read those files.
* **Same algorithm where it is claimed.** pyperplan runs greedy best-first search with h_FF
  (``-s gbf -H hff``), as does ``sgkit --search gbfs``; sgkit's default (lazy greedy search
  with h_FF and preferred operators) is compared with Fast Downward's ``lazy_greedy`` with
  ``ff()`` and preferred operators, and with ``lama-first``.
* **Whole processes.** The clock runs around the planner's process (:func:`.runner.ask`,
  without the memory-limit wrapper, whose own start-up would be timed too): interpreter
  start-up, parsing, grounding (FD's translator) and search, which is what a user waits for.
* **Trust nothing.** Every plan is replayed by :mod:`sgkit.validate`; an invalid plan counts
  as a failure and is reported.

The planners are those of the benchmark registry (:mod:`.planners`), under the names the
speed report has always used; :mod:`.start_up` adds the compiled heuristics' cold and
warm start.
"""

from __future__ import annotations

import compileall
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Callable

import pandas as pd

import sgkit

from ..domains import blocks, pddlgym
from ..errors import PDDLError
from ..pddl import Domain, Problem, load, write_domain, write_problem
from ..validate import parse_plan, validate_plan
from .planners import PLANNERS, Pyperplan, Planner, Sgkit, sgkit_program
from .reports import markdown
from .runner import ask, load_average, machine

BLOCK_SIZES = (20, 50, 100, 150)
GOAL_BLOCKS = 20
# PDDLGym's gripper and logistics domains (declared gripper-strips and logistics-strips):
# group, domain file, problem folders. Logistics' test problems (20 cities, 50 planes, 21
# packages) are far larger than its training ones (2-3 cities), so they form a group apart.
EXTERNAL = (("gripper", "gripper", ("gripper", "gripper_test")),
            ("logistics", "manylogistics", ("manylogistics",)),
            ("logistics-large", "manylogistics", ("manylogistics_test",)))
# Issue 12's search-heavy groups, run on request (--groups): with logistics-large, PDDLGym's
# test problems 40-49 of manygripper and manyferry (10^5 ground operators, long plans) ...
SEARCH_HEAVY = (("gripper-large", "manygripper", ("manygripper_test",)),
                ("ferry-large", "manyferry", ("manyferry_test",)))
# ... and the train problems of Taskography's Rearrangement(10) and Courier(10, 10), tiny and
# medium buildings (Agia et al., CoRL 2021).
TASKOGRAPHY = ("taskographyv2tiny10", "taskographyv2medium10",
               "taskographyv3tiny10bagslots10", "taskographyv3medium10bagslots10")
BLOCKS_GROUPS = tuple(f"blocks-{n}" for n in BLOCK_SIZES)
DEFAULT_GROUPS = (*BLOCKS_GROUPS, *(group for group, _, _ in EXTERNAL))
# The groups with issue 12's per-problem target against lama-first (lama_first_row).
SEARCH_HEAVY_GROUPS = ("logistics-large", *(group for group, _, _ in SEARCH_HEAVY),
                       *TASKOGRAPHY)
GROUPS = (*DEFAULT_GROUPS, *(group for group, _, _ in SEARCH_HEAVY), *TASKOGRAPHY)
FAMILIES = {"blocks": BLOCKS_GROUPS, "taskography": TASKOGRAPHY}   # shorthands for groups

# The report's planner names, and the registry's planners they are.
SPEED_PLANNERS: dict[str, Planner] = {
    "sgkit": Sgkit("sgkit", "sgkit: lazy greedy best-first, h_FF (--search lazy-gbfs)"),
    "sgkit-gbfs": Sgkit("sgkit-gbfs", "sgkit: eager greedy best-first, h_FF", search="gbfs"),
    "sgkit-lama": Sgkit("sgkit-lama", "sgkit: LAMA-first's search", search="lama"),
    "pyperplan": PLANNERS["pyperplan-gbf-hff"],
    "fd-ff": PLANNERS["fd-classic"],
    "fd-lama-first": PLANNERS["fd-lama-first"],
}
DEFAULT_PLANNERS = ("sgkit", "sgkit-gbfs", "pyperplan", "fd-ff", "fd-lama-first")
OPTIONAL_PLANNERS = ("sgkit-lama",)       # run only when asked for
EAGER = {"sgkit-gbfs", "pyperplan"}        # the eager-GBFS runs, which get --eager-timeout
# How a planner's answer reads as a speed run's status; any other reason (proven
# unsolvable, a search that gave up, sgkit's own limits) is "unsolved".
STATUS = {"solved": "solved", "timeout": "timeout", "memory": "error", "crash": "error"}


class SetupError(Exception):
    """Something the benchmark needs is missing; the message says how to get it."""


@dataclass(frozen=True)
class Benchmark:
    """One problem, as the plain PDDL files every planner reads."""

    group: str          # the row of the table: "blocks-50", "gripper", ...
    name: str
    domain: Path
    problem: Path


@dataclass
class SpeedRun:
    """One planner process on one problem, and what its output says it did.

    ``time`` is wall-clock around the whole process. ``prep_time`` is grounding (sgkit's
    ``ground_time``), the translator (Fast Downward: parsing, grounding, translation to
    SAS+) or everything before search (pyperplan); ``search_time`` is the search alone, as
    the planner reports it.
    """

    planner: str
    group: str
    problem: str
    status: str         # solved | timeout | unsolved | invalid | error
    time: float
    plan_length: int | None = None
    expanded: int | None = None
    evaluated: int | None = None
    prep_time: float | None = None
    search_time: float | None = None
    ground_operators: int | None = None
    note: str = ""


# --- problems ------------------------------------------------------------------------------

def write_pddl(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def blocks_benchmarks(out: Path, sizes: tuple[int, ...], seeds: int) -> list[Benchmark]:
    """Blocks problems: ``n`` blocks in small piles, a goal over 20 of them."""
    domain = write_pddl(out / "blocks" / "domain.pddl", write_domain(blocks.blocks_domain()))
    return [Benchmark(f"blocks-{n}", f"blocks-{n}-{seed}", domain,
                      write_pddl(out / "blocks" / f"blocks-{n}-{seed}.pddl",
                                 write_problem(blocks.generate(n, GOAL_BLOCKS, seed))))
            for n in sizes for seed in range(seeds)]


def pddlgym_benchmarks(out: Path, pddl: Path, group: str, stem: str, folders: tuple[str, ...],
                       limit: int | None = None) -> list[Benchmark]:
    """PDDLGym problems (from its ``pddl`` folder) in ``folders`` of domain ``stem``,
    rewritten as plain PDDL."""
    source = pddl / f"{stem}.pddl"
    if not source.is_file():
        raise SetupError(f"PDDLGym files missing ({source}): run `make venv` "
                         "(it fetches the test data)")
    files = [file for folder in folders for file in pddlgym.problem_files(pddl / folder)]
    return plain_benchmarks(out, group, source, files, limit)


def taskography_benchmarks(out: Path, root: Path, domains: tuple[str, ...] = TASKOGRAPHY,
                           limit: int | None = None) -> list[Benchmark]:
    """The Taskography train problems, from either layout of ``root``: sgkit's data
    folder (``<domain>/domain.pddl``, ``<domain>/train/*.pddl``) or the published PDDLGym
    one (``<domain>.pddl``, ``<domain>/problem*.pddl``)."""
    benchmarks = []
    for name in domains:
        if (root / name / "domain.pddl").is_file():
            source, folder = root / name / "domain.pddl", root / name / "train"
        elif (root / f"{name}.pddl").is_file():
            source, folder = root / f"{name}.pddl", root / name
        else:
            raise SetupError(f"Taskography domain {name} not found in {root} (give its "
                             "folder with --taskography)")
        benchmarks += plain_benchmarks(out, name, source, pddlgym.problem_files(folder), limit)
    return benchmarks


def plain_benchmarks(out: Path, group: str, source: Path, files: list[Path],
                     limit: int | None) -> list[Benchmark]:
    """The first ``limit`` (default all) PDDLGym-style ``files`` of domain ``source``."""
    benchmarks = []
    for problem_file in files[:limit]:
        domain, problem = load(source, problem_file)
        benchmarks.append(Benchmark(
            group, problem_file.stem,
            write_pddl(out / group / "domain.pddl", write_domain(domain)),
            write_pddl(out / group / problem_file.name, write_problem(problem))))
    return benchmarks


def benchmarks_of(groups: list[str], out: Path, pddl: Path, taskography: Path,
                  seeds: int = 3, limit: int | None = None) -> list[Benchmark]:
    """The problems of ``groups``, in the order of :data:`GROUPS`: ``seeds`` per Blocks
    size, at most ``limit`` per PDDLGym or Taskography group."""
    sizes = tuple(n for n in BLOCK_SIZES if f"blocks-{n}" in groups)
    benchmarks = blocks_benchmarks(out, sizes, seeds) if sizes else []
    for group in EXTERNAL + SEARCH_HEAVY:
        if group[0] in groups:
            benchmarks += pddlgym_benchmarks(out, pddl, *group, limit=limit)
    domains = tuple(name for name in TASKOGRAPHY if name in groups)
    if domains:
        benchmarks += taskography_benchmarks(out, taskography, domains, limit)
    return benchmarks


def check_setup(planners: list[str]) -> None:
    """A SetupError if a planner asked for cannot run on this machine."""
    for name in planners:
        if reason := SPEED_PLANNERS[name].missing():
            raise SetupError(reason)


# --- running and checking ------------------------------------------------------------------

def compile_sgkit() -> None:
    """Cache sgkit's bytecode before timing it, as pip does for pyperplan and FD at install.

    pip never byte-compiles an editable install, and where PYTHONDONTWRITEBYTECODE is set
    every ``sgkit plan`` would compile sgkit from source again: start-up the other planners
    do not pay and a user, whose first run leaves the cache behind, does not see.
    """
    compileall.compile_dir(Path(sgkit.__file__).parent, quiet=1)


@cache
def sgkit_ground_operators(domain: Path, problem: Path) -> int | None:
    """How many operators sgkit grounds, from ``sgkit check --json`` (run once, untimed)."""
    done = subprocess.run([*sgkit_program(), "check", str(domain), str(problem), "--json"],
                          capture_output=True, text=True)
    return json.loads(done.stdout)["ground_operators"] if done.returncode == 0 else None


@cache
def parsed(domain: Path, problem: Path) -> tuple[Domain, Problem]:
    return load(domain, problem)


def check_plan(run: SpeedRun, bench: Benchmark, plan_text: str) -> SpeedRun:
    """Replay a solved run's plan with sgkit's validator; an invalid plan fails the run."""
    try:
        steps = parse_plan(plan_text, f"{run.planner}'s plan for {bench.name}")
    except PDDLError as error:
        run.status, run.note = "invalid", str(error)
        return run
    report = validate_plan(*parsed(bench.domain, bench.problem), steps)
    run.plan_length = len(steps)
    if not report.valid:
        run.status, run.note = "invalid", report.failure or "invalid plan"
    return run


def measure(bench: Benchmark, planner: str, timeout: float) -> SpeedRun:
    """One planner process on one problem, in a fresh folder, its plan validated."""
    chosen = SPEED_PLANNERS[planner]
    with tempfile.TemporaryDirectory(prefix=f"{planner}-") as folder:
        answer, wall = ask(chosen, bench.domain.resolve(), bench.problem.resolve(),
                           Path(folder), timeout, memory_mb=None)
    operators = answer.ground_operators
    if isinstance(chosen, Sgkit):
        operators = sgkit_ground_operators(bench.domain, bench.problem)
    status = STATUS.get(answer.reason, "unsolved")
    run = SpeedRun(planner, bench.group, bench.name, status, wall,
                   expanded=answer.expansions, evaluated=answer.evaluated,
                   prep_time=answer.prep_time, search_time=answer.search_time,
                   ground_operators=operators,
                   note=answer.note or (answer.reason if status == "unsolved" else ""))
    if answer.reason == "solved" and answer.plan is not None:
        return check_plan(run, bench, answer.plan)
    return run


def measure_all(benchmarks: list[Benchmark], planners: list[str],
                limits: dict[str, float]) -> list[SpeedRun]:
    """Every planner on every problem, one line of progress each on stderr."""
    compile_sgkit()
    runs = []
    for bench in benchmarks:
        for planner in planners:
            run = measure(bench, planner, limits[planner])
            runs.append(run)
            print(f"{bench.name:>16} {planner:>14}: {run.status:8} {run.time:7.2f} s "
                  f"{run.note}", file=sys.stderr)
    return runs


# --- the tables ----------------------------------------------------------------------------

def median_time(runs: list[SpeedRun]) -> float:
    """Median wall-clock time; a run that did not solve its problem counts as infinite."""
    return statistics.median(r.time if r.status == "solved" else math.inf for r in runs)


def seconds(value: float, limit: float) -> str:
    return f"> {limit:g} s" if value == math.inf else f"{value:.2f} s"


def optional(values: list[float], show: Callable[[float], str],
             combine: Callable[[list[float]], float] = statistics.median) -> str:
    return show(combine(values)) if values else "–"


def rate(runs: list[SpeedRun]) -> str:
    """Evaluations per second of search, over all runs that report both numbers."""
    rated = [r for r in runs if r.evaluated and r.search_time]
    if not rated:
        return "–"
    return f"{sum(r.evaluated for r in rated) / sum(r.search_time for r in rated):.0f}"


def summary_row(group: str, planner: str, runs: list[SpeedRun], limit: float) -> dict[str, str]:
    """One line of the main table: a planner's results on a group of problems."""
    solved = [r for r in runs if r.status == "solved"]

    def known(name: str, among: list[SpeedRun] = solved) -> list[float]:
        return [getattr(r, name) for r in among if getattr(r, name) is not None]

    failures = ", ".join(f"{sum(r.status == s for r in runs)} {s}"
                         for s in ("timeout", "unsolved", "invalid", "error")
                         if any(r.status == s for r in runs))
    return {
        "group": group,
        "planner": planner,
        "median time": seconds(median_time(runs), limit),
        "solved": f"{len(solved)}/{len(runs)}",
        "ground operators": optional(known("ground_operators", runs), lambda v: f"{v:.0f}"),
        "prep (median)": optional(known("prep_time"), lambda v: f"{v:.3f} s"),
        "search (median)": optional(known("search_time"), lambda v: f"{v:.3f} s"),
        "evaluations/s": rate(solved),
        "mean plan length": optional(known("plan_length"), lambda v: f"{v:.1f}", statistics.mean),
        "not solved": failures,
    }


def ratio(slow: float, fast: float, slow_limit: float, fast_limit: float) -> str:
    """``slow / fast`` as "12.3x"; with a timeout on one side, the bound it implies."""
    if slow < math.inf and fast < math.inf:
        return f"{slow / fast:.1f}x"
    if fast < math.inf:
        return f"> {slow_limit / fast:.1f}x"
    if slow < math.inf:
        return f"< {slow / fast_limit:.2f}x"
    return "both time out"


RATIOS = (("pyperplan", "sgkit"), ("fd-ff", "sgkit"), ("fd-lama-first", "sgkit"),
          ("pyperplan", "sgkit-gbfs"), ("fd-lama-first", "sgkit-lama"))
TARGET = "target: no slower than FD, >= 10x pyperplan from 50 blocks"   # a table column


def ratio_row(group: str, times: dict[str, float], limits: dict[str, float]) -> dict[str, str]:
    """Times of other planners over sgkit's, per group: above 1x means sgkit is faster."""
    row = {"group": group}
    for slow, fast in RATIOS:
        if slow in times and fast in times:
            row[f"{slow} / {fast}"] = ratio(times[slow], times[fast], limits[slow], limits[fast])
    if group.startswith("blocks") and set(DEFAULT_PLANNERS) - {"sgkit-gbfs"} <= times.keys():
        row[TARGET] = target(group, times, limits["pyperplan"])
    return row


def target(group: str, times: dict[str, float], pyperplan_limit: float) -> str:
    """Issue 2: no slower than FD on any Blocks size, and 10x pyperplan from 50 blocks up.

    A pyperplan timeout proves only ``limit / sgkit``, so a short limit can leave the 10x
    target unproven even when pyperplan never finishes.
    """
    sgkit_time, fd = times["sgkit"], min(times["fd-ff"], times["fd-lama-first"])
    goals = {"<= FD": sgkit_time <= fd}
    if group != "blocks-20":
        goals["10x pyperplan"] = min(times["pyperplan"], pyperplan_limit) >= 10 * sgkit_time
    return ", ".join(f"{name}: {'met' if met else 'missed'}" for name, met in goals.items())


def lama_first_row(group: str, planner: str, runs: list[SpeedRun]) -> dict[str, str] | None:
    """Issue 12's target for one sgkit planner on a group, against FD's lama-first: at least
    as many problems solved, and no slower on the problems both solve (per problem)."""
    mine = {r.problem: r for r in runs if r.group == group and r.planner == planner}
    theirs = {r.problem: r for r in runs if r.group == group and r.planner == "fd-lama-first"}
    if not mine or not theirs:
        return None
    solved = {p for p, r in mine.items() if r.status == "solved"}
    fd_solved = {p for p, r in theirs.items() if r.status == "solved"}
    both = sorted(solved & fd_solved)
    slower = [p for p in both if mine[p].time > theirs[p].time]
    ratios = [theirs[p].time / mine[p].time for p in both]
    met = len(solved) >= len(fd_solved) and not slower
    return {"group": group, "planner": planner, "solved": f"{len(solved)}/{len(mine)}",
            "lama-first solved": f"{len(fd_solved)}/{len(theirs)}",
            "both solved": str(len(both)),
            "lama-first / sgkit (median, both solved)":
                f"{statistics.median(ratios):.2f}x" if ratios else "–",
            "slower than lama-first on": str(len(slower)),
            "target": "met" if met else "missed"}


def markdown_rows(rows: list[dict[str, str]]) -> str:
    """Rows of strings as a Markdown table (:func:`.reports.markdown`), blank where a row
    lacks a column."""
    table = pd.DataFrame(rows).fillna("")
    return markdown(table.set_index(table.columns[0]), corner=table.columns[0])


# --- the report ----------------------------------------------------------------------------

def versions(planners: list[str]) -> str:
    """Each program's version: sgkit's, pyperplan's, up-fast-downward's."""
    shown = {"sgkit-planning": sgkit.__version__}
    for name in planners:
        program = SPEED_PLANNERS[name]
        if not isinstance(program, Sgkit):
            dist = "pyperplan" if isinstance(program, Pyperplan) else "up-fast-downward"
            shown[dist] = program.version()
    return ", ".join(f"{dist} {version}" for dist, version in shown.items())


def planner_commands(planners: list[str], root: Path) -> list[str]:
    """Each planner's command line on the placeholders DOMAIN and PROBLEM, paths below
    ``root`` (the repository) shown relative to it."""
    return [f"- {p}: `{shlex.join(SPEED_PLANNERS[p].command(Path('DOMAIN'), Path('PROBLEM')))}`"
            .replace(str(root) + "/", "") for p in planners]


def report(runs: list[SpeedRun], planners: list[str], limits: dict[str, float], command: str,
           started: str, loads: tuple[list[float], list[float]], root: Path,
           extra: tuple[str, ...] | list[str] = ()) -> tuple[str, list[dict[str, str]]]:
    """The Markdown page and the summary rows; ``loads`` at the start and at the end,
    ``extra`` more lines for the end of the page (the cold and warm start)."""
    groups = list(dict.fromkeys(r.group for r in runs))
    rows, ratios = [], []
    for group in groups:
        times = {}
        for planner in planners:
            mine = [r for r in runs if r.group == group and r.planner == planner]
            if mine:
                rows.append(summary_row(group, planner, mine, limits[planner]))
                times[planner] = median_time(mine)
        ratios.append(ratio_row(group, times, limits))
    versus = [row for group in groups if group in SEARCH_HEAVY_GROUPS
              for planner in planners if planner in ("sgkit", "sgkit-lama")
              if (row := lama_first_row(group, planner, runs)) is not None]
    problems = {g: len({r.problem for r in runs if r.group == g}) for g in groups}
    page = "\n".join([
        "# Planner speed: sgkit vs pyperplan vs Fast Downward",
        "",
        f"Written by `benchmarks/planner_speed.py` on {started}.",
        "",
        f"- Command: `{command}`",
        f"- Machine: {machine()}, {platform.system()} {platform.release()}; load average "
        f"{load_text(loads[0])} at the start, {load_text(loads[1])} at the end"
        + loaded(loads),
        f"- Versions: {versions(planners)}",
        "- Time limits (wall-clock, whole process): " + ", ".join(
            f"{p} {limits[p]:g} s" for p in planners),
        "- Problems: " + ", ".join(f"{g} ({n})" for g, n in problems.items()) +
        f"; Blocks goals are towers over {GOAL_BLOCKS} blocks "
        "(`sgkit.domains.blocks.generate(n, goal_blocks=20, seed)`).",
        "- Planner commands:",
        *[f"  {line}" for line in planner_commands(planners, root)],
        "",
        "Time is the median wall-clock of the whole process over a group's problems (a "
        "problem not solved counts as infinitely slow, so a median `> T s` means at least "
        "half timed out or failed). *prep* is grounding (sgkit's `ground_time`), the "
        "translator (FD: parsing, grounding, translation to SAS+) or everything before "
        "search (pyperplan); *search* is the planner's own search time; both are medians "
        "over solved problems. The rest of the time is start-up and parsing. Ground "
        "operators are each planner's own count (median; sgkit's from `sgkit check`, "
        "untimed; a run stopped at the time limit reports none). Evaluations/s is "
        "evaluations over search time, summed over solved problems (pyperplan does not "
        "report evaluations). Plan length is averaged over the problems each planner "
        "solved. Every plan was checked with `sgkit.validate`. sgkit's bytecode is "
        "compiled before timing, as pip compiles pyperplan's and FD's at install.",
        "",
        markdown_rows(rows),
        "",
        "## Ratios of median times (above 1x: sgkit is faster)",
        "",
        "`> X` means the other planner timed out, so the true ratio is larger. "
        "Targets: sgkit no slower than Fast Downward on every Blocks size, and "
        "at least 10x faster than pyperplan from 50 blocks up (FD here is the faster of its "
        "two configurations).",
        "",
        markdown_rows(ratios),
        "",
        *(["## Against Fast Downward lama-first, problem by problem",
           "",
           "Issue 12's target: at least as many problems solved as lama-first within the "
           "time limit, and no slower on any problem both solve.",
           "",
           markdown_rows(versus),
           ""] if versus else []),
        *extra,
    ])
    return page, rows


def loaded(loads: tuple[list[float], list[float]]) -> str:
    """A warning when a load average passed the CPU count: other programs shared the CPUs,
    and every wall-clock time is longer than on a quiet machine."""
    values = [x for at in loads for x in at]
    if values and max(values) > (os.cpu_count() or 1):
        return (" (**loaded**: other programs shared the CPUs, so wall-clock times are "
                "longer than on a quiet machine)")
    return ""


def load_text(loads: list[float]) -> str:
    """The 1, 5 and 15 minute load averages as the report prints them ("?": unknown)."""
    return ", ".join(f"{x:.2f}" for x in loads) or "?"
