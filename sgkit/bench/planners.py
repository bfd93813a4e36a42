"""The planners of the SGPlan benchmark: one registry, one name each (thesis 4.1, Table 5).

Thesis 4.1 compares FF-X and three Fast Downward configurations (FD-Classic, FD-CEA,
FD-Dijkstra). This registry holds sgkit's own configurations that mirror those rows, the same
Fast Downward configurations (through the ``up-fast-downward`` package: ``sgkit[peers]``)
and pyperplan, which reads STRIPS only and so runs on Blocks, not on SGPlan:

=================  ==================================================  ======================
name               what runs                                           thesis row it mirrors
=================  ==================================================  ======================
classic            sgkit, lazy greedy best-first, h_FF, helpful ops    FD-Classic
lama               sgkit's default, LAMA-first's search                FD lama-first
cea                sgkit, eager greedy best-first, h_CEA, preferred    FD-CEA
dijkstra           sgkit, uniform-cost search                          FD-Dijkstra
ehc                sgkit, enforced hill-climbing, h_FF                 FF-X (FF's strategy)
astar-max          sgkit, A* with h_max (optimal)
regression         sgkit, backward search (HSPr)
fd-lama-first      Fast Downward ``--alias lama-first``
fd-classic         FD lazy greedy, h_FF, preferred operators           FD-Classic
fd-cea             FD eager greedy, h_CEA, preferred operators         FD-CEA
fd-dijkstra        FD ``astar(blind())``                               FD-Dijkstra
pyperplan-gbf-hff  pyperplan ``-H hff -s gbf`` (STRIPS only)
=================  ==================================================  ======================

Every planner is run the same way, as a whole process on the PDDL files (the runner adds the
time and memory limits), so a planner is described by two things: the command line that
runs it, and how to read its answer (the plan, its own time and its expansions) from what it
printed and the files it left behind. Planners are frozen dataclasses, not closures, so a
run can be pickled and sent to another process or to a Dask worker, with the planner in it.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import sgkit

from ..paths import models_dir
from ..pddl import Domain, planning_domain

# Fast Downward's exit codes (its driver's returncodes.py): a plan found (0, or 1-3 when an
# anytime search then ran out of memory or time), no plan, proven (10: by the translator,
# 11: by the search) or not (12: an incomplete search gave up), and out of memory or time
# in the translator (20, 21) or the search (22-24).
FD_PLAN_FOUND = {0, 1, 2, 3}
FD_UNSOLVABLE = {10: "unsolvable", 11: "unsolvable", 12: "failed"}
FD_OUT_OF_MEMORY = {20, 22, 24}
FD_OUT_OF_TIME = {21, 23}
MEMORY_SIGNS = ("MemoryError", "bad_alloc", "out of memory", "Cannot allocate memory")
STRIPS = {":strips", ":typing"}


@dataclass(frozen=True)
class Finished:
    """A planner process after it exited: its exit code, output and working folder."""

    code: int
    stdout: str
    stderr: str
    folder: Path


@dataclass
class Answer:
    """What a planner said: ``reason`` is ``solved``, ``unsolvable`` (proven), ``failed``
    (gave up without proof), ``timeout``, ``memory`` or ``crash``; ``plan`` is its plan text
    (unchecked: the runner validates it) and ``time`` the planning time it reports itself.

    The last four fields are the search statistics a speed comparison reads
    (:mod:`.speed`), where the planner reports them: states evaluated, the time before the
    search (sgkit's grounding, Fast Downward's translator, pyperplan's parsing and
    grounding), the search alone, and the number of ground operators."""

    reason: str
    plan: str | None = None
    time: float | None = None
    expansions: int | None = None
    note: str = ""
    evaluated: int | None = None
    prep_time: float | None = None
    search_time: float | None = None
    ground_operators: int | None = None


@dataclass(frozen=True)
class Planner:
    """A planner the benchmark can run: subclasses say how to call it and read its answer."""

    name: str
    description: str

    def prepare(self, domain: Path, problem: Path, folder: Path) -> tuple[Path, Path]:
        """The files to give the planner, which runs in ``folder`` (copies, for a planner
        that writes beside its input)."""
        return domain, problem

    def command(self, domain: Path, problem: Path) -> list[str]:
        """The command line (absolute program path first)."""
        raise NotImplementedError

    def answer(self, done: Finished) -> Answer:
        """Read the process's answer; exit codes the planner does not define are crashes."""
        raise NotImplementedError

    def supports(self, domain: Domain) -> bool:
        """Whether the planner reads this domain's PDDL (pyperplan reads STRIPS only)."""
        return True

    def why_not(self, domain: Domain) -> str:
        """Why the planner does not run on a domain it does not :meth:`support`."""
        return "it cannot read their domain's PDDL"

    def version(self) -> str:
        return sgkit.__version__

    def missing(self) -> str | None:
        """Why the planner cannot run on this machine (one line), or None."""
        return None


def failure(done: Finished) -> Answer:
    """An exit the planner does not explain: out of memory if it says so, else a crash."""
    text = done.stderr + done.stdout
    if any(sign in text for sign in MEMORY_SIGNS):
        return Answer("memory", note=last_line(text))
    how = f"killed by signal {-done.code}" if done.code < 0 else f"exit code {done.code}"
    said = last_line(done.stderr or done.stdout)
    return Answer("crash", note=f"{how}: {said}" if said else how)


def last_line(text: str) -> str:
    lines = text.strip().splitlines()
    return lines[-1][:200] if lines else ""


def last_number(pattern: str, text: str, kind: type = int) -> int | float | None:
    """The last number ``pattern`` captures in a log (searches log progress as they go)."""
    found = re.findall(pattern, text)
    return kind(found[-1]) if found else None


def log_seconds(event: str, log: str) -> float | None:
    """The time of day of a Python-logging line ``... INFO <event>`` (pyperplan's), in
    seconds: its millisecond time stamp."""
    match = re.search(r"(\d\d):(\d\d):(\d\d),(\d{3}) INFO\s+" + event, log)
    if match is None:
        return None
    h, m, s, ms = map(int, match.groups())
    return 3600 * h + 60 * m + s + ms / 1000


def sgkit_program() -> list[str]:
    """How to start sgkit's command line: the ``sgkit`` console script beside this Python
    when it is installed, else ``python -m sgkit.cli``. Python never caches the bytecode of
    a ``-m`` main module, so that form compiles the 600-line ``cli.py`` on every start
    (tens of milliseconds, a quarter of a small problem's whole run)."""
    script = Path(sys.executable).with_name("sgkit")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "sgkit.cli"]


# --- sgkit ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Sgkit(Planner):
    """``sgkit plan --json``, whose one JSON line carries the plan, reason and statistics."""

    search: str = "lazy-gbfs"
    heuristic: str = "ff"

    def command(self, domain: Path, problem: Path) -> list[str]:
        return [*sgkit_program(), "plan", str(domain), str(problem), "--json", "--search",
                self.search, "--heuristic", self.heuristic]

    def answer(self, done: Finished) -> Answer:
        if done.code not in (0, 1):
            return failure(done)
        try:
            result = json.loads(done.stdout)
        except json.JSONDecodeError:
            return failure(done)
        return Answer(result["reason"] if result["reason"] != "node-limit" else "failed",
                      "\n".join(result["plan"]) if result["solved"] else None,
                      result["time"], result["expanded"], evaluated=result["evaluated"],
                      prep_time=result["ground_time"], search_time=result["search_time"])


def domain_model(domain: Domain) -> Path:
    """The shipped PLOI checkpoint of a domain: ``data/models/ploi-<domain name>.pt``."""
    return models_dir() / f"ploi-{domain.name}.pt"


@dataclass(frozen=True)
class SgkitGuided(Sgkit):
    """``sgkit plan --guidance gnn`` with the domain's shipped PLOI checkpoint, as a whole
    process (model loading and inference included in its time). It runs on the domains a
    checkpoint ships for (:func:`domain_model`)."""

    mode: str = "incremental"

    def command(self, domain: Path, problem: Path) -> list[str]:
        # A report shows the command on the placeholders DOMAIN and PROBLEM: MODEL then.
        model = domain_model(parse_domain_file(domain)) if domain.is_file() else "MODEL"
        return super().command(domain, problem) + ["--guidance", "gnn", "--model", str(model),
                                                   "--mode", self.mode]

    def supports(self, domain: Domain) -> bool:
        return domain_model(domain).is_file()

    def why_not(self, domain: Domain) -> str:
        return f"no shipped checkpoint {domain_model(domain).name} for their domain"


@cache
def parse_domain_file(path: Path) -> Domain:
    return planning_domain(path)


# --- Fast Downward ---------------------------------------------------------------------------

def fast_downward_driver() -> Path | None:
    """``fast-downward.py`` inside the installed up-fast-downward package, if any."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    driver = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return driver if driver.is_file() else None


@dataclass(frozen=True)
class FastDownward(Planner):
    """Fast Downward's driver: ``before`` goes before the files (an alias), ``after``
    after them (evaluators and the search). It writes ``output.sas`` and ``sas_plan``."""

    before: tuple[str, ...] = ()
    after: tuple[str, ...] = ()

    def command(self, domain: Path, problem: Path) -> list[str]:
        return [sys.executable, str(fast_downward_driver()), *self.before, str(domain),
                str(problem), *self.after]

    def answer(self, done: Finished) -> Answer:
        """The plan and statistics from ``sas_plan`` and the log; the translator logs its
        operator count and wall-clock time, the search its expansions, evaluations and
        time."""
        log = done.stdout + done.stderr
        time = last_number(r"Planner time: ([\d.]+)s", log, float)
        expansions = last_number(r"Expanded (\d+) state", log)
        operators = last_number(r"Translator operators: (\d+)", log)
        if done.code in FD_UNSOLVABLE:
            return Answer(FD_UNSOLVABLE[done.code], time=time, expansions=expansions,
                          ground_operators=operators)
        if done.code in FD_OUT_OF_MEMORY:
            return Answer("memory", note=f"exit code {done.code}")
        if done.code in FD_OUT_OF_TIME:
            return Answer("timeout", note=f"exit code {done.code}")
        plan = done.folder / "sas_plan"
        if done.code not in FD_PLAN_FOUND or not plan.is_file():
            return failure(done)
        return Answer("solved", plan.read_text(), time, expansions,
                      evaluated=last_number(r"Evaluated (\d+) state", log),
                      prep_time=last_number(r"Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]",
                                            log, float),
                      search_time=last_number(r"Search time: ([\d.]+)s", log, float),
                      ground_operators=operators)

    def version(self) -> str:
        return _distribution_version("up-fast-downward")

    def missing(self) -> str | None:
        if fast_downward_driver() is None:
            return (f"{self.name} needs Fast Downward: pip install 'sgkit-planning[peers]' "
                    "(the up-fast-downward package)")
        return None


# --- pyperplan -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Pyperplan(Planner):
    """pyperplan, which writes ``PROBLEM.soln`` beside the problem: it is given copies of the
    files in its working folder, so that nothing is written next to the benchmark's files."""

    heuristic: str = "hff"
    search: str = "gbf"

    def prepare(self, domain: Path, problem: Path, folder: Path) -> tuple[Path, Path]:
        return (Path(shutil.copy(domain, folder / "domain.pddl")),
                Path(shutil.copy(problem, folder / "problem.pddl")))

    def command(self, domain: Path, problem: Path) -> list[str]:
        return [sys.executable, "-m", "pyperplan", "-H", self.heuristic, "-s", self.search,
                str(domain), str(problem)]

    def answer(self, done: Finished) -> Answer:
        """The plan from ``problem.pddl.soln``. pyperplan logs expansions, not evaluations,
        and its times with two significant digits, so its phases are read from the log's
        millisecond time stamps instead."""
        if done.code != 0:
            return failure(done)
        log = done.stderr + done.stdout
        solution = done.folder / "problem.pddl.soln"
        expansions = last_number(r"(\d+) Nodes expanded", log)
        operators = last_number(r"(\d+) Operators created", log)
        if not solution.is_file():
            return Answer("unsolvable", expansions=expansions, ground_operators=operators)
        started, searching, ended = (log_seconds(event, log) for event in
                                     ("using search", "Search start", "Search end"))
        return Answer("solved", solution.read_text(), None, expansions,
                      prep_time=searching - started if started and searching else None,
                      search_time=ended - searching if searching and ended else None,
                      ground_operators=operators)

    def supports(self, domain: Domain) -> bool:
        return set(domain.requirements) <= STRIPS

    def version(self) -> str:
        return _distribution_version("pyperplan")

    def missing(self) -> str | None:
        if importlib.util.find_spec("pyperplan") is None:
            return f"{self.name} needs pyperplan: pip install 'sgkit-planning[peers]'"
        return None


# --- any program -----------------------------------------------------------------------------

@dataclass(frozen=True)
class Command(Planner):
    """Any program that prints its plan on stdout, one ``(action arg ...)`` a line, and
    exits 0; ``{domain}`` and ``{problem}`` in ``argv`` are replaced by the files. A way to
    benchmark a new planner without writing a class (and how the tests fake broken ones)."""

    argv: tuple[str, ...] = ()

    def command(self, domain: Path, problem: Path) -> list[str]:
        return [arg.format(domain=domain, problem=problem) for arg in self.argv]

    def answer(self, done: Finished) -> Answer:
        if done.code != 0:
            return failure(done)
        plan = done.stdout if done.stdout.strip() else None
        return Answer("solved" if plan else "failed", plan)

    def version(self) -> str:
        return ""


def _distribution_version(name: str) -> str:
    import importlib.metadata     # ~60 modules: only for the store's session line

    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


PLANNERS: dict[str, Planner] = {p.name: p for p in (
    Sgkit("classic", "sgkit: lazy greedy best-first, h_FF, helpful actions", "lazy-gbfs", "ff"),
    Sgkit("lama", "sgkit's default: LAMA-first's search, lazy greedy best-first alternating "
          "h_FF and the landmark count", "lama", "ff"),
    Sgkit("cea", "sgkit: eager greedy best-first, h_CEA, preferred operators", "gbfs", "cea"),
    Sgkit("dijkstra", "sgkit: uniform-cost search", "ucs", "blind"),
    Sgkit("ehc", "sgkit: enforced hill-climbing, h_FF, helpful actions (FF)", "ehc", "ff"),
    Sgkit("astar-max", "sgkit: A* with h_max", "astar", "max"),
    Sgkit("regression", "sgkit: regression (backward) search", "regression", "ff"),
    SgkitGuided("ploi", "sgkit: PLOI (thesis 2.4.2a) with the domain's shipped checkpoint, "
                "incremental planning", "lazy-gbfs", "ff"),
    # LAMA plans the agenda's steps: on a lifted goal ("a bottle in the microwave, a bottle
    # in the fridge") lazy greedy h_FF moves the bottle already placed and stalls (2 of
    # Lifted Rearrangement(5)'s 10 unseen problems out of 30 s); LAMA's landmarks do not.
    SgkitGuided("ploi-agenda", "sgkit: PLOI's scores with FF's goal agenda, one goal fact at "
                "a time, each on its own kept objects, planned by LAMA", "lama", "ff",
                "agenda"),
    SgkitGuided("ploi-hierarchical", "sgkit: PLOI scoring rooms first, then the objects in "
                "the kept rooms (Taskography's hierarchical planner)", "lazy-gbfs", "ff",
                "hierarchical"),
    FastDownward("fd-lama-first", "Fast Downward: lama-first", ("--alias", "lama-first")),
    FastDownward("fd-classic", "Fast Downward: lazy greedy, h_FF, preferred operators", (),
                 ("--evaluator", "h=ff()", "--search", "lazy_greedy([h], preferred=[h])")),
    FastDownward("fd-cea", "Fast Downward: eager greedy, h_CEA, preferred operators", (),
                 ("--evaluator", "h=cea()", "--search", "eager_greedy([h], preferred=[h])")),
    FastDownward("fd-dijkstra", "Fast Downward: uniform-cost, astar(blind())", (),
                 ("--search", "astar(blind())")),
    Pyperplan("pyperplan-gbf-hff", "pyperplan: greedy best-first, h_FF (STRIPS only)"),
)}


def planners(names: list[str] | None = None) -> list[Planner]:
    """The planners called ``names`` (all of them by default), or a ValueError naming the
    unknown ones."""
    if names is None:
        return list(PLANNERS.values())
    unknown = [n for n in names if n not in PLANNERS]
    if unknown:
        raise ValueError(f"unknown planner(s) {', '.join(unknown)}; "
                         f"choose from {', '.join(PLANNERS)}")
    return [PLANNERS[n] for n in names]
