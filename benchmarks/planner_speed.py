"""Planner speed: sgkit, pyperplan and Fast Downward on the same PDDL files, whole processes.

Issue 2 asks that sgkit be fast enough to be the planner the rest of the toolkit calls in a
loop (PLOI plans many reduced problems, thesis 2.4.2a and 3.2), and that the claim be
measured, not asserted. This script is that measurement, with the metrics thesis 3.1.1 uses
to compare planners (problems solved, wall-clock planning time, plan length), on Blocks with
many irrelevant objects (the situation of thesis Figure 12) and on PDDLGym's gripper and
logistics. It follows the usual rules of a planner comparison:

* **Same input.** Every problem is written once as plain PDDL (PDDLGym's action predicates
  removed, by :func:`sgkit.pddl.load`) and all planners read those files.
* **Same algorithm where it is claimed.** pyperplan runs greedy best-first search with h_FF
  (``-s gbf -H hff``), as does ``sgkit --search gbfs``; sgkit's default (lazy greedy search
  with h_FF and preferred operators) is compared with Fast Downward's ``lazy_greedy`` with
  ``ff()`` and preferred operators, and with ``lama-first``.
* **Whole processes.** The clock runs around the planner's process: interpreter start-up,
  parsing, grounding (FD's translator) and search, which is what a user waits for.
* **Trust nothing.** Every plan is replayed by :mod:`sgkit.validate`; an invalid plan counts
  as a failure and is reported.

Run ``python benchmarks/planner_speed.py`` (``make bench``); ``--help`` lists the options.
It writes ``benchmarks/planner_speed.md`` and, in the work folder (``benchmarks/out/``),
the PDDL files, ``runs.csv`` (one line per run) and ``planner_speed.csv`` (the summary).
"""

from __future__ import annotations

import argparse
import compileall
import csv
import importlib.metadata
import importlib.util
import json
import math
import os
import platform
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from datetime import datetime
from functools import cache
from pathlib import Path
from typing import Callable

import sgkit
from sgkit.bench.runner import load_average as load_averages, machine as bench_machine
from sgkit.domains import blocks, pddlgym
from sgkit.errors import PDDLError
from sgkit.pddl import Domain, Problem, load, write_domain, write_problem
from sgkit.validate import parse_plan, validate_plan

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
BIN = Path(sys.executable).parent          # the venv's console scripts: sgkit, pyperplan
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
# medium buildings (Agia et al., CoRL 2021), read from --taskography DIR.
TASKOGRAPHY = ("taskographyv2tiny10", "taskographyv2medium10",
               "taskographyv3tiny10bagslots10", "taskographyv3medium10bagslots10")
BLOCKS_GROUPS = tuple(f"blocks-{n}" for n in BLOCK_SIZES)
DEFAULT_GROUPS = (*BLOCKS_GROUPS, *(group for group, _, _ in EXTERNAL))
# The groups with issue 12's per-problem target against lama-first (lama_first_row).
SEARCH_HEAVY_GROUPS = ("logistics-large", *(group for group, _, _ in SEARCH_HEAVY),
                       *TASKOGRAPHY)
GROUPS = (*DEFAULT_GROUPS, *(group for group, _, _ in SEARCH_HEAVY), *TASKOGRAPHY)
FAMILIES = {"blocks": BLOCKS_GROUPS, "taskography": TASKOGRAPHY}   # shorthands in --groups
FD_CONFIGS = {   # name: (driver options, before the files; search options, after them)
    "fd-ff": ([], ["--evaluator", "h=ff()", "--search", "lazy_greedy([h], preferred=[h])"]),
    "fd-lama-first": (["--alias", "lama-first"], []),
}
PLANNERS = ("sgkit", "sgkit-gbfs", "pyperplan", "fd-ff", "fd-lama-first")
OPTIONAL_PLANNERS = ("sgkit-lama",)       # run only when named in --planners
EAGER = {"sgkit-gbfs", "pyperplan"}        # the eager-GBFS runs, which get --eager-timeout
EXIT_SETUP = 2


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
class Run:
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


@dataclass
class Finished:
    """A process that ran to its end or was stopped at the time limit (``code`` None)."""

    seconds: float
    code: int | None
    stdout: str
    stderr: str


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


def pddlgym_benchmarks(out: Path, group: str, stem: str, folders: tuple[str, ...],
                       limit: int | None = None) -> list[Benchmark]:
    """PDDLGym problems from ``folders`` of domain ``stem``, rewritten as plain PDDL."""
    source = PDDLGYM / f"{stem}.pddl"
    if not source.is_file():
        raise SetupError(f"PDDLGym files missing ({source}): run `make venv` "
                         "(it fetches the test data)")
    files = [file for folder in folders for file in pddlgym.problem_files(PDDLGYM / folder)]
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


# --- running a process ---------------------------------------------------------------------

def compile_sgkit() -> None:
    """Cache sgkit's bytecode before timing it, as pip does for pyperplan and FD at install.

    pip never byte-compiles an editable install, and where PYTHONDONTWRITEBYTECODE is set
    every ``sgkit plan`` would compile sgkit from source again: start-up the other planners
    do not pay and a user, whose first run leaves the cache behind, does not see.
    """
    compileall.compile_dir(Path(sgkit.__file__).parent, quiet=1)


def run_process(command: list[str], cwd: Path, timeout: float) -> Finished:
    """Run ``command`` in its own process group and time it from start to exit.

    A planner may start children (Fast Downward's driver runs the translator and the search
    as two more processes), so on timeout the whole group is killed, not just the parent.
    """
    start = time.perf_counter()
    with subprocess.Popen(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, start_new_session=True) as process:
        try:
            stdout, stderr = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            stdout, stderr = process.communicate()
            return Finished(time.perf_counter() - start, None, stdout, stderr)
    return Finished(time.perf_counter() - start, process.returncode, stdout, stderr)


def last_line(text: str) -> str:
    lines = text.strip().splitlines()
    return lines[-1][:200] if lines else ""


def number(pattern: str, text: str, kind: type = int) -> int | float | None:
    """The first number ``pattern``'s group captures in a planner's log, or None."""
    match = re.search(pattern, text)
    return kind(match.group(1)) if match else None


def unfinished(planner: str, bench: Benchmark, done: Finished, output: str,
               ground_operators: int | None) -> Run | None:
    """The Run for a process that timed out or failed; None if it exited normally.

    A planner stopped during search has already logged how many operators it grounded.
    """
    if done.code is None:
        return Run(planner, bench.group, bench.name, "timeout", done.seconds,
                   ground_operators=ground_operators)
    if done.code != 0:
        return Run(planner, bench.group, bench.name, "error", done.seconds,
                   ground_operators=ground_operators,
                   note=f"exit {done.code}: {last_line(output)}")
    return None


# --- the planners --------------------------------------------------------------------------

def sgkit_command(bench: Benchmark, search: str | None) -> list[str]:
    options = ["--search", search] if search else []
    return [str(BIN / "sgkit"), "plan", str(bench.domain), str(bench.problem), "--json", *options]


def run_sgkit(bench: Benchmark, timeout: float, search: str | None = None,
              name: str = "sgkit") -> tuple[Run, str | None]:
    """``sgkit plan --json``: the JSON carries the plan and the search statistics."""
    done = run_process(sgkit_command(bench, search), bench.problem.parent, timeout)
    operators = sgkit_ground_operators(bench.domain, bench.problem)
    if done.code is None:
        return Run(name, bench.group, bench.name, "timeout", done.seconds,
                   ground_operators=operators), None
    try:
        result = json.loads(done.stdout)
    except json.JSONDecodeError:
        return Run(name, bench.group, bench.name, "error", done.seconds,
                   note=f"exit {done.code}: {last_line(done.stderr)}"), None
    run = Run(name, bench.group, bench.name, "solved" if result["solved"] else "unsolved",
              done.seconds, expanded=result["expanded"], evaluated=result["evaluated"],
              prep_time=result["ground_time"], search_time=result["search_time"],
              ground_operators=operators,
              note="" if result["solved"] else str(result.get("reason")))
    return run, "\n".join(result["plan"]) if result["solved"] else None


@cache
def sgkit_ground_operators(domain: Path, problem: Path) -> int | None:
    """How many operators sgkit grounds, from ``sgkit check --json`` (run once, untimed)."""
    done = subprocess.run([str(BIN / "sgkit"), "check", str(domain), str(problem), "--json"],
                          capture_output=True, text=True)
    return json.loads(done.stdout)["ground_operators"] if done.returncode == 0 else None


def run_sgkit_gbfs(bench: Benchmark, timeout: float) -> tuple[Run, str | None]:
    """``sgkit plan --search gbfs``: eager greedy search with h_FF, pyperplan's algorithm."""
    return run_sgkit(bench, timeout, search="gbfs", name="sgkit-gbfs")


def run_sgkit_lama(bench: Benchmark, timeout: float) -> tuple[Run, str | None]:
    """``sgkit plan --search lama``: LAMA's first search, h_FF and the landmark count."""
    return run_sgkit(bench, timeout, search="lama", name="sgkit-lama")


def pyperplan_command(domain: Path, problem: Path) -> list[str]:
    return [str(BIN / "pyperplan"), "-H", "hff", "-s", "gbf", str(domain), str(problem)]


def log_seconds(event: str, log: str) -> float | None:
    """The time of day of a pyperplan log line ``... INFO <event>``, in seconds."""
    match = re.search(r"(\d\d):(\d\d):(\d\d),(\d{3}) INFO\s+" + event, log)
    if match is None:
        return None
    h, m, s, ms = map(int, match.groups())
    return 3600 * h + 60 * m + s + ms / 1000


def run_pyperplan(bench: Benchmark, timeout: float) -> tuple[Run, str | None]:
    """pyperplan, in a temporary copy: it writes PROBLEM.soln next to the problem.

    pyperplan logs only expansions (not evaluations), and times with two significant
    digits, so its phases are read from the log's millisecond time stamps instead.
    """
    with tempfile.TemporaryDirectory(prefix="pyperplan-") as folder:
        domain = Path(shutil.copy(bench.domain, Path(folder) / "domain.pddl"))
        problem = Path(shutil.copy(bench.problem, Path(folder) / "problem.pddl"))
        done = run_process(pyperplan_command(domain, problem), Path(folder), timeout)
        solution = problem.with_name(problem.name + ".soln")
        plan = solution.read_text() if solution.is_file() else None
    log = done.stderr + done.stdout
    operators = number(r"(\d+) Operators created", log)
    if run := unfinished("pyperplan", bench, done, log, operators):
        return run, None
    started, searching, ended = (log_seconds(e, log) for e in
                                 ("using search", "Search start", "Search end"))
    run = Run("pyperplan", bench.group, bench.name, "solved" if plan is not None else "unsolved",
              done.seconds, expanded=number(r"(\d+) Nodes expanded", log),
              ground_operators=operators,
              prep_time=searching - started if started and searching else None,
              search_time=ended - searching if searching and ended else None)
    return run, plan


def fast_downward_driver() -> Path:
    """``fast-downward.py`` inside the installed up-fast-downward package."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise SetupError("up-fast-downward is not installed: run `make venv`")
    driver = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not driver.is_file():
        raise SetupError(f"Fast Downward's driver is missing at {driver}")
    return driver


def fast_downward_command(config: str, domain: Path, problem: Path) -> list[str]:
    before, after = FD_CONFIGS[config]
    return [sys.executable, str(fast_downward_driver()), *before, str(domain), str(problem),
            *after]


def run_fast_downward(bench: Benchmark, timeout: float, config: str) -> tuple[Run, str | None]:
    """Fast Downward in a temporary folder (it writes output.sas and sas_plan there).

    Its log gives the translator's operator count and wall-clock time, and the search's
    expansions, evaluations and time. Exit code 0 means a plan was found; 10-12 mean none
    was (proven unsolvable, or search incomplete).
    """
    with tempfile.TemporaryDirectory(prefix="downward-") as folder:
        command = fast_downward_command(config, bench.domain.resolve(), bench.problem.resolve())
        done = run_process(command, Path(folder), timeout)
        plan_file = Path(folder) / "sas_plan"
        plan = plan_file.read_text() if plan_file.is_file() else None
    log = done.stdout + done.stderr
    operators = number(r"Translator operators: (\d+)", log)
    if done.code in (10, 11, 12):
        return Run(config, bench.group, bench.name, "unsolved", done.seconds,
                   ground_operators=operators, note=f"exit {done.code}"), None
    if run := unfinished(config, bench, done, log, operators):
        return run, None
    run = Run(config, bench.group, bench.name, "solved" if plan is not None else "unsolved",
              done.seconds, expanded=number(r"Expanded (\d+) state", log),
              evaluated=number(r"Evaluated (\d+) state", log),
              prep_time=number(r"Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]", log, float),
              search_time=number(r"Search time: ([\d.]+)s", log, float),
              ground_operators=operators)
    return run, plan


RUNNERS: dict[str, Callable[[Benchmark, float], tuple[Run, str | None]]] = {
    "sgkit": run_sgkit,
    "sgkit-gbfs": run_sgkit_gbfs,
    "sgkit-lama": run_sgkit_lama,
    "pyperplan": run_pyperplan,
    "fd-ff": lambda bench, timeout: run_fast_downward(bench, timeout, "fd-ff"),
    "fd-lama-first": lambda bench, timeout: run_fast_downward(bench, timeout, "fd-lama-first"),
}


# --- checking plans ------------------------------------------------------------------------

@cache
def parsed(domain: Path, problem: Path) -> tuple[Domain, Problem]:
    return load(domain, problem)


def check_plan(run: Run, bench: Benchmark, plan_text: str) -> Run:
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


def measure(bench: Benchmark, planner: str, timeout: float) -> Run:
    run, plan = RUNNERS[planner](bench, timeout)
    return check_plan(run, bench, plan) if run.status == "solved" and plan is not None else run


# --- the tables ----------------------------------------------------------------------------

def median_time(runs: list[Run]) -> float:
    """Median wall-clock time; a run that did not solve its problem counts as infinite."""
    return statistics.median(r.time if r.status == "solved" else math.inf for r in runs)


def seconds(value: float, limit: float) -> str:
    return f"> {limit:g} s" if value == math.inf else f"{value:.2f} s"


def optional(values: list[float], show: Callable[[float], str],
             combine: Callable[[list[float]], float] = statistics.median) -> str:
    return show(combine(values)) if values else "–"


def rate(runs: list[Run]) -> str:
    """Evaluations per second of search, over all runs that report both numbers."""
    rated = [r for r in runs if r.evaluated and r.search_time]
    if not rated:
        return "–"
    return f"{sum(r.evaluated for r in rated) / sum(r.search_time for r in rated):.0f}"


def summary_row(group: str, planner: str, runs: list[Run], limit: float) -> dict[str, str]:
    """One line of the main table: a planner's results on a group of problems."""
    solved = [r for r in runs if r.status == "solved"]

    def known(name: str, among: list[Run] = solved) -> list[float]:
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
    if group.startswith("blocks") and set(PLANNERS) - {"sgkit-gbfs"} <= times.keys():
        row[TARGET] = target(group, times, limits["pyperplan"])
    return row


def target(group: str, times: dict[str, float], pyperplan_limit: float) -> str:
    """Issue 2: no slower than FD on any Blocks size, and 10x pyperplan from 50 blocks up.

    A pyperplan timeout proves only ``limit / sgkit``, so a short limit can leave the 10x
    target unproven even when pyperplan never finishes.
    """
    sgkit, fd = times["sgkit"], min(times["fd-ff"], times["fd-lama-first"])
    goals = {"<= FD": sgkit <= fd}
    if group != "blocks-20":
        goals["10x pyperplan"] = min(times["pyperplan"], pyperplan_limit) >= 10 * sgkit
    return ", ".join(f"{name}: {'met' if met else 'missed'}" for name, met in goals.items())


def lama_first_row(group: str, planner: str, runs: list[Run]) -> dict[str, str] | None:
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


def markdown_table(rows: list[dict[str, str]]) -> str:
    columns = list(dict.fromkeys(key for row in rows for key in row))
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(row.get(c, "") for c in columns) + " |" for row in rows]
    return "\n".join(lines)


def write_csv(path: Path, rows: list[dict]) -> None:
    columns = list(dict.fromkeys(key for row in rows for key in row))
    with path.open("w", newline="") as stream:
        writer = csv.DictWriter(stream, columns)
        writer.writeheader()
        writer.writerows(rows)


# --- the report ----------------------------------------------------------------------------

def load_average() -> str:
    """The 1, 5 and 15 minute load averages: above the CPU count, planners shared the CPUs."""
    return ", ".join(f"{x:.2f}" for x in load_averages()) or "?"


def machine() -> str:
    """The harness's description of the machine, with the operating system."""
    return f"{bench_machine()}, {platform.system()} {platform.release()}"


def versions() -> str:
    found = []
    for dist in ("sgkit-planning", "pyperplan", "up-fast-downward"):
        try:
            found.append(f"{dist} {importlib.metadata.version(dist)}")
        except importlib.metadata.PackageNotFoundError:
            found.append(f"{dist} (not installed)")
    return ", ".join(found)


def planner_commands(planners: list[str]) -> list[str]:
    domain, problem = Path("DOMAIN"), Path("PROBLEM")
    fake = Benchmark("", "", domain, problem)
    shown = {"sgkit": sgkit_command(fake, None), "sgkit-gbfs": sgkit_command(fake, "gbfs"),
             "sgkit-lama": sgkit_command(fake, "lama"),
             "pyperplan": pyperplan_command(domain, problem)}
    shown |= {c: fast_downward_command(c, domain, problem) for c in FD_CONFIGS}
    return [f"- {p}: `{shlex.join(shown[p])}`".replace(str(ROOT) + "/", "")
            for p in planners]


def report(runs: list[Run], planners: list[str], limits: dict[str, float], command: str,
           started: str, loads: tuple[str, str]) -> tuple[str, list[dict[str, str]]]:
    """The Markdown page and the summary rows; ``loads`` at the start and at the end."""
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
        f"- Machine: {machine()}; load average {loads[0]} at the start, {loads[1]} at the "
        "end",
        f"- Versions: {versions()}",
        "- Time limits (wall-clock, whole process): " + ", ".join(
            f"{p} {limits[p]:g} s" for p in planners),
        "- Problems: " + ", ".join(f"{g} ({n})" for g, n in problems.items()) +
        f"; Blocks goals are towers over {GOAL_BLOCKS} blocks "
        "(`sgkit.domains.blocks.generate(n, goal_blocks=20, seed)`).",
        "- Planner commands:",
        *[f"  {line}" for line in planner_commands(planners)],
        "",
        "Time is the median wall-clock of the whole process over a group's problems (a "
        "problem not solved counts as infinitely slow, so a median `> T s` means at least "
        "half timed out or failed). *prep* is grounding (sgkit's `ground_time`), the "
        "translator (FD: parsing, grounding, translation to SAS+) or everything before "
        "search (pyperplan); *search* is the planner's own search time; both are medians "
        "over solved problems. The rest of the time is start-up and parsing. Ground operators are each planner's "
        "own count (median; sgkit's from `sgkit check`, untimed). Evaluations/s is "
        "evaluations over search time, summed over solved problems (pyperplan does not "
        "report evaluations). Plan length is averaged over the problems each planner "
        "solved. Every plan was checked with `sgkit.validate`. sgkit's bytecode is "
        "compiled before timing, as pip compiles pyperplan's and FD's at install.",
        "",
        markdown_table(rows),
        "",
        "## Ratios of median times (above 1x: sgkit is faster)",
        "",
        "`> X` means the other planner timed out, so the true ratio is larger. "
        "Targets: sgkit no slower than Fast Downward on every Blocks size, and "
        "at least 10x faster than pyperplan from 50 blocks up (FD here is the faster of its "
        "two configurations).",
        "",
        markdown_table(ratios),
        "",
        *(["## Against Fast Downward lama-first, problem by problem",
           "",
           "Issue 12's target: at least as many problems solved as lama-first within the "
           "time limit, and no slower on any problem both solve.",
           "",
           markdown_table(versus),
           ""] if versus else []),
    ])
    return page, rows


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
    parser.add_argument("--planners", default=",".join(PLANNERS),
                        help=f"comma-separated subset of "
                             f"{','.join(PLANNERS + OPTIONAL_PLANNERS)}")
    parser.add_argument("--groups", default=",".join(DEFAULT_GROUPS),
                        help=f"comma-separated problem groups among {','.join(GROUPS)}, "
                             "or 'blocks' and 'taskography' for all of theirs (default: "
                             "the Blocks sizes, gripper, logistics, logistics-large)")
    parser.add_argument("--taskography", type=lambda text: Path(text).resolve(),
                        default=ROOT / "data" / "taskography",
                        help="folder of the Taskography domains (default data/taskography)")
    parser.add_argument("--limit", type=int, default=None,
                        help="at most this many problems per PDDLGym or Taskography group")
    # Absolute: every planner runs in a fresh folder of its own, not in this one.
    parser.add_argument("--out", type=lambda text: Path(text).resolve(),
                        default=ROOT / "benchmarks" / "out",
                        help="work folder for the PDDL files and CSVs")
    parser.add_argument("--table", type=Path, default=None,
                        help="Markdown output (default benchmarks/planner_speed.md; with "
                             "--quick, planner_speed.md in the work folder)")
    args = parser.parse_args(argv)
    args.planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    unknown = set(args.planners) - set(PLANNERS + OPTIONAL_PLANNERS)
    if unknown:
        parser.error(f"unknown planner(s) {', '.join(sorted(unknown))}")
    args.groups = [name for g in args.groups.split(",") if g.strip()
                   for name in FAMILIES.get(g.strip(), (g.strip(),))]
    unknown = set(args.groups) - set(GROUPS)
    if unknown:
        parser.error(f"unknown group(s) {', '.join(sorted(unknown))}")
    return args


def chosen_benchmarks(args: argparse.Namespace) -> list[Benchmark]:
    """The problems of the groups asked for, in the order of :data:`GROUPS`."""
    sizes = tuple(n for n in BLOCK_SIZES if f"blocks-{n}" in args.groups)
    benchmarks = blocks_benchmarks(args.out, sizes, args.seeds) if sizes else []
    for group in EXTERNAL + SEARCH_HEAVY:
        if group[0] in args.groups:
            benchmarks += pddlgym_benchmarks(args.out, *group, limit=args.limit)
    domains = tuple(name for name in TASKOGRAPHY if name in args.groups)
    if domains:
        benchmarks += taskography_benchmarks(args.out, args.taskography, domains, args.limit)
    return benchmarks


def check_setup(planners: list[str]) -> None:
    for tool in ("sgkit", "pyperplan"):
        if any(p.startswith(tool) for p in planners) and not (BIN / tool).exists():
            raise SetupError(f"{BIN / tool} not found: run `make venv`")
    if any(p.startswith("fd-") for p in planners):
        fast_downward_driver()


def main(argv: list[str] | None = None) -> int:
    args = parse_arguments(argv)
    started = datetime.now().strftime("%Y-%m-%d %H:%M")
    load_at_start = load_average()
    try:
        check_setup(args.planners)
        if args.quick:
            benchmarks = (blocks_benchmarks(args.out, (20,), 1)
                          + pddlgym_benchmarks(args.out, *EXTERNAL[0], limit=1))
        else:
            benchmarks = chosen_benchmarks(args)
    except SetupError as error:
        print(f"planner_speed: {error}", file=sys.stderr)
        return EXIT_SETUP
    compile_sgkit()
    eager_timeout = args.eager_timeout or args.timeout
    limits = {p: eager_timeout if p in EAGER else args.timeout for p in args.planners}
    runs = []
    for bench in benchmarks:
        for planner in args.planners:
            run = measure(bench, planner, limits[planner])
            runs.append(run)
            print(f"{bench.name:>16} {planner:>14}: {run.status:8} {run.time:7.2f} s "
                  f"{run.note}", file=sys.stderr)
    options = sys.argv[1:] if argv is None else argv
    command = shlex.join(["python", "benchmarks/planner_speed.py", *options])
    loads = (load_at_start, load_average())
    page, rows = report(runs, args.planners, limits, command, started, loads)
    write_csv(args.out / "runs.csv", [asdict(r) for r in runs])
    write_csv(args.out / "planner_speed.csv", rows)
    table = args.table or (args.out / "planner_speed.md" if args.quick
                           else ROOT / "benchmarks" / "planner_speed.md")
    table.write_text(page)
    print(page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
