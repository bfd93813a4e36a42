"""Shared test fixtures: where the imported public PDDL files live, the benchmark scripts
as modules, ``sgkit`` run as a user runs it, measured, and the wrong assignment
submissions two test files grade."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import random
import subprocess
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import pytest

from sgkit.pddl import Domain, Problem, parse_domain, parse_problem
from sgkit.search.common import extract_plan

ROOT = Path(__file__).resolve().parent.parent
BENCHMARKS = ROOT / "benchmarks"
EXTERNAL = Path(__file__).parent / "data" / "external"
PDDLGYM = EXTERNAL / "pddlgym" / "pddl"
ALFRED = EXTERNAL / "alfworld" / "alfred.pddl"


@pytest.fixture(scope="session")
def pddlgym_dir() -> Path:
    if not PDDLGYM.is_dir():
        pytest.fail("PDDLGym files missing: run `make test` (scripts/fetch_test_data.py)")
    return PDDLGYM


@pytest.fixture(scope="session")
def alfred_file() -> Path:
    if not ALFRED.is_file():
        pytest.fail("alfred.pddl missing: run `make test` (scripts/fetch_test_data.py)")
    return ALFRED


def read_strictly(domain: str | Path, problem: str | Path | None = None):
    """The task as unified-planning's PDDL reader sees it, or the reader's exception.

    unified-planning checks argument types strictly (it refuses "'openable(box_1)' is not
    well-formed"), so PDDL that sgkit writes is read with it to show other tools accept it.
    """
    from unified_planning.io import PDDLReader

    return PDDLReader().parse_problem(str(domain), None if problem is None else str(problem))


def load_benchmark(name: str) -> ModuleType:
    """``benchmarks/<name>.py`` as a module, registered in ``sys.modules`` before it runs:
    the dataclasses of a script loaded from a path look their module up by name."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def benchmark_script() -> Callable[[str], ModuleType]:
    """A loader of benchmark scripts: ``benchmark_script("learning_scenes")`` is
    ``benchmarks/learning_scenes.py`` as a freshly run module (for its functions and main)."""
    return load_benchmark


KITCHEN = """(define (domain kitchen) (:requirements :typing :existential-preconditions)
  (:types item receptacle - object egg apple - item fridge counter - receptacle)
  (:predicates (in ?o - item ?r - receptacle) (cool ?o - item)))"""


@pytest.fixture(scope="session")
def kitchen() -> tuple[Domain, Callable[..., Problem]]:
    """A toy domain with SGPlan-style existential goals, and a maker of its tasks: "some
    ``wanted`` (egg or apple), cool, in some counter", items placed at random by ``seed``."""
    domain = parse_domain(KITCHEN)

    def task(eggs: int, apples: int, counters: int, wanted: str, seed: int) -> Problem:
        rng = random.Random(seed)
        items = [f"e{i}" for i in range(1, eggs + 1)] + [f"a{i}" for i in range(1, apples + 1)]
        places = ["f1"] + [f"c{i}" for i in range(1, counters + 1)]
        init = " ".join(f"(in {item} {rng.choice(places)})" for item in items)
        return parse_problem(f"""(define (problem p{seed}) (:domain kitchen)
          (:objects {" ".join(i for i in items if i[0] == "e")} - egg
                    {" ".join(i for i in items if i[0] == "a")} - apple
                    f1 - fridge {" ".join(places[1:])} - counter)
          (:init {init})
          (:goal (exists (?o - {wanted} ?r - counter) (and (cool ?o) (in ?o ?r)))))""", domain)
    return domain, task


#: The address space of ``python -m sgkit.cli`` when :func:`sgkit.cli.main` starts and
#: ``--memory`` starts counting (16 MB measured), with room to spare: a run's peak memory
#: is at most its ``--memory`` plus this.
START_MB = 64

#: Runs a command and writes its exit code, wall time and peak memory (RUSAGE_CHILDREN) to
#: a file. Forked from pytest, the command itself would count pytest's own hundreds of MB
#: as its peak (the copy before exec); forked from this small launcher, it counts its own.
LAUNCHER = """import json, resource, subprocess, sys, time
report, cap, argv = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
start = time.perf_counter()
try:
    code = subprocess.run(argv, timeout=cap).returncode
except subprocess.TimeoutExpired:
    code = -9
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
open(report, "w").write(json.dumps([code, wall, peak]))
"""


@dataclass
class Measured:
    """One ``sgkit`` process: exit code, output, wall time (s) and peak resident memory (MB)."""

    code: int
    stdout: str
    stderr: str
    wall: float
    peak_mb: float


def run_sgkit(args: list[str], cap: float = 600.0) -> Measured:
    """``python -m sgkit.cli ARGS`` in a fresh process, as a user runs it, measured: the
    wall time from its start to its exit and its peak memory (:data:`LAUNCHER`). Killed
    after ``cap`` seconds, which shows as exit code -9."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
    with tempfile.TemporaryDirectory() as folder:
        report = Path(folder) / "measured.json"
        done = subprocess.run([sys.executable, "-c", LAUNCHER, str(report), str(cap),
                               sys.executable, "-m", "sgkit.cli", *args],
                              capture_output=True, text=True, env=env, errors="replace")
        code, wall, peak = json.loads(report.read_text())
    return Measured(code, done.stdout, done.stderr, wall, peak)

#: Wrong assignment submissions, as source text since nbgrader grades them inside a
#: student's notebook; the checkers' own tests exec them (:func:`submitted`).
WRONG_SUBMISSIONS = {
    # h_max where h_add was asked for, the student's own code (sgkit's HMax is blocked)
    "h_max_mistake": """def h_add(task, state):
    cost = {fact: 0.0 for fact in state}
    changed = True
    while changed:
        changed = False
        for op in task.operators:
            if all(fact in cost for fact in op.pre):
                reached = op.cost + max((cost[fact] for fact in op.pre), default=0.0)
                for fact in op.add:
                    if reached < cost.get(fact, math.inf):
                        cost[fact], changed = reached, True
    return max((cost.get(fact, math.inf) for fact in task.goal), default=0.0)
""",
    # blind BFS looping over task.operators, never calling task.successors(): the
    # shortcut that once reported 0 expansions (issue 15)
    "blind_over_operators": """def greedy_best_first(task, h):
    parents, frontier = {task.init: None}, [task.init]
    for state in frontier:
        if task.is_goal(state):
            return extract_plan(parents, state)
        for op in task.operators:
            if op.applicable(state):
                child = op.apply(state)
                if child not in parents:
                    parents[child] = (state, op)
                    frontier.append(child)
    return None
""",
}


@pytest.fixture(scope="session")
def wrong_submission() -> dict[str, str]:
    """:data:`WRONG_SUBMISSIONS`: the wrong answers the checkers and nbgrader must catch."""
    return WRONG_SUBMISSIONS


@pytest.fixture(scope="session")
def submitted() -> Callable[[str, str], Callable]:
    """``submitted(source, name)``: the function ``name`` that a submission's source
    defines, run as a notebook would (``math`` and sgkit's ``extract_plan`` imported)."""
    def define(source: str, name: str) -> Callable:
        namespace = {"math": math, "extract_plan": extract_plan}
        exec(source, namespace)
        return namespace[name]
    return define
