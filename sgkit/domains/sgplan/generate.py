"""Generating the 7080 SGPlan tasks, reproducibly, as specs, PDDL problems and files.

A task is small to describe: a :class:`TaskSpec` says the split, the type, the floor plan,
the seed string of its object placement and the classes of its goal. Everything else is
recomputed from it: :func:`task_scene` samples the same objects again, :func:`task_problem`
writes the same PDDL problem. So the benchmark harness and the learning code can sample
specs with :func:`generate_tasks` and build problems in memory, while other planners read
the files that :func:`write_tasks` (``sgkit sgplan generate``) writes: ``domain.pddl``,
``<split>/<id>.pddl`` per task and the index ``tasks.csv``.

Reproducible means bit for bit: every random choice comes from a ``random.Random`` seeded
with a string naming the seed and the task (no global state, no set iteration order), and
each task depends on nothing but its own seed, so the files are the same however many
processes make them, and a ``--limit``'ed run writes a subset of the full run's files.

The problems are not committed: :func:`task_folder` generates them on first use into
``data/sgplan/tasks/seed-<n>/`` (git-ignored).

Well-posedness (thesis 3.1.1 defines the ill-posed tasks of ALFWorld's sampler; in its
experiments about 30% of test-unseen were unsolvable) is built in by :func:`~.tasks.options`
and checked twice: :func:`well_posed` (cheap, run for every
task written: every goal class has an object, the goal is false at the start) and
:func:`check_task` (sgkit's planner solves the task and its plan validates), which
``sgkit sgplan generate --check`` and the slow tests run on all tasks. Every task written
is also type-checked (:mod:`sgkit.pddl.typecheck`), so that strict readers such as
unified-planning's accept it as well as Fast Downward does.
"""

from __future__ import annotations

import csv
import io
import random
import time
from dataclasses import dataclass
from functools import cache
from multiprocessing import Pool
from pathlib import Path
from typing import Callable, Iterable, Iterator, TypeVar

from ...errors import PDDLError
from ...grounding import ground
from ...planner import solve_task
from ...pddl import Domain, Problem, typecheck, write_problem
from ...pddl.walk import goal_objects, quantified_variables
from ...scenegraph import SceneGraph, room_type_of
from ...scenegraph.catalog import SCENES_DIR
from ...scenegraph.pddl import scene_problem
from ...validate import validate_plan
from ...validate.semantics import World, holds
from .domain import domain_text, sgplan_domain
from .scenes import instantiate
from .splits import SPLITS, TASK_COUNTS, eligible_floor_plans
from .tasks import TASK_TYPES, choose, describe, goal, options

CACHE_DIR = SCENES_DIR.parent / "tasks"
INDEX = "tasks.csv"
COLUMNS = ("id", "split", "task_type", "scene", "room_type", "objects", "task", "problem")
MAX_ATTEMPTS = 50        # placements tried before a floor plan is declared unfit for a task

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class TaskSpec:
    """One SGPlan task: enough to rebuild its scene and problem exactly."""

    id: str
    split: str
    task_type: str
    floor_plan: int
    seed: str                              # seeds the object placement
    params: tuple[tuple[str, str], ...]    # goal roles and their classes
    objects: int                           # PDDL objects in the problem

    @property
    def scene(self) -> str:
        return f"FloorPlan{self.floor_plan}"

    @property
    def classes(self) -> dict[str, str]:
        """Goal role -> class, e.g. {"object": "Apple", "receptacle": "Fridge"}."""
        return dict(self.params)

    @property
    def description(self) -> str:
        return describe(self.task_type, self.classes)

    @property
    def problem_file(self) -> str:
        """Where :func:`write_tasks` puts the problem, relative to the output folder."""
        return f"{self.split}/{self.id}.pddl"


# --- specs ---------------------------------------------------------------------------------

def task_keys(limit: int | None = None) -> list[tuple[str, str, int]]:
    """(split, type, index) of every task, split by split, type by type (Table 2's order).

    With ``limit``, at most that many of each split and type: a stratified sample.
    """
    return [(split, code, index) for split in SPLITS for code in TASK_TYPES
            for index in range(TASK_COUNTS[split][code] if limit is None
                               else min(limit, TASK_COUNTS[split][code]))]


def task_id(split: str, code: str, index: int) -> str:
    """``train-pap-0042``: a valid PDDL name, so it is also the problem's name."""
    return f"{split}-{code.lower()}-{index:04d}"


@cache
def _floor_plan_order(seed: int, split: str, code: str) -> tuple[int, ...]:
    """The eligible floor plans in a seeded order; task i of the stratum gets entry i mod n,
    so every eligible floor plan gets its share of tasks."""
    plans = list(eligible_floor_plans(split, code))
    random.Random(f"sgplan/{seed}/{split}/{code}/floor plans").shuffle(plans)
    return tuple(plans)


def make_spec(seed: int, split: str, code: str, index: int) -> TaskSpec:
    """The task at ``index`` of its split and type: a placement, then its goal classes.

    A placement can leave a task type no choice (P2P needs two objects of a class that no
    target already holds two of); another placement is then tried.
    """
    plans = _floor_plan_order(seed, split, code)
    floor_plan = plans[index % len(plans)]
    name = task_id(split, code, index)
    for attempt in range(MAX_ATTEMPTS):
        placement = f"sgplan/{seed}/{name}/{attempt}"
        scene = instantiate(floor_plan, random.Random(placement))
        choices = options(code, scene)
        if choices:
            params = choose(choices, random.Random(placement + "/goal"))
            return TaskSpec(name, split, code, floor_plan, placement,
                            tuple((role, params[role]) for role in TASK_TYPES[code].roles),
                            1 + sum(len(scene.nodes(layer))
                                    for layer in ("place", "receptacle", "object")))
    raise RuntimeError(f"no well-posed {code} task found in FloorPlan{floor_plan} "
                       f"after {MAX_ATTEMPTS} placements")


def _spec(key: tuple[int, str, str, int]) -> TaskSpec:
    return make_spec(*key)


def generate_tasks(seed: int = 0, limit: int | None = None, jobs: int = 1,
                   progress: bool = False) -> list[TaskSpec]:
    """The SGPlan task specs of Table 2 (all 7080, or a stratified ``limit``)."""
    keys = [(seed, *key) for key in task_keys(limit)]
    return list(_map(_spec, keys, jobs, progress, "sampling tasks"))


# --- scenes and problems -------------------------------------------------------------------

def task_scene(spec: TaskSpec) -> SceneGraph:
    """The task's scene graph with its sampled objects (the same every time)."""
    return instantiate(spec.floor_plan, random.Random(spec.seed))


def task_problem(spec: TaskSpec, scene: SceneGraph | None = None) -> Problem:
    """The task as a PDDL problem of the SGPlan domain.

    Only a stack-and-place task states a ``canStack`` fact, the one its goal needs (see
    :func:`~sgkit.scenegraph.pddl.scene_problem` for why that is sound and why it matters).
    """
    classes = spec.classes
    stacking = [(classes["container"], classes["object"])] if spec.task_type == "SaP" else []
    return scene_problem(scene if scene is not None else task_scene(spec),
                         goal(spec.task_type, classes), spec.id, stacking)


def well_posed(domain: Domain, problem: Problem) -> list[str]:
    """Why the problem is ill-posed in the thesis's sense (empty when it is not).

    Ill-posed: the goal quantifies over a class the problem has no object of, names an
    object it does not declare, or is already true in the initial state.
    """
    world = World(domain, problem)
    issues = [f"the goal names {name}, which the problem does not declare"
              for name in sorted(goal_objects(problem.goal)) if name not in world.types]
    issues += [f"the problem has no object of type {v.types[0]} for {v.name}"
               for v in quantified_variables(problem.goal) if not world.objects_of(v.types)]
    if not issues and holds(problem.goal, frozenset(problem.init), {}, world):
        issues.append("the goal is already true in the initial state")
    return issues


# --- files ---------------------------------------------------------------------------------

def _render(key: tuple[int, str, str, int]) -> tuple[TaskSpec, str]:
    """One task's spec and problem text; a ValueError if it is not well posed or typed."""
    spec = make_spec(*key)
    problem = task_problem(spec)
    issues = well_posed(sgplan_domain(), problem)
    if issues:
        raise ValueError(f"task {spec.id} is ill-posed: {'; '.join(issues)}")
    try:
        typecheck.check(sgplan_domain(), problem)
    except PDDLError as error:
        raise ValueError(f"task {spec.id}: {error.message}") from None
    return spec, write_problem(problem)


def write_tasks(out: str | Path, seed: int = 0, limit: int | None = None, jobs: int = 1,
                progress: bool = False) -> list[TaskSpec]:
    """Write ``domain.pddl``, one problem per task and ``tasks.csv`` into ``out``.

    The index is written last, so a folder with a ``tasks.csv`` is complete.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(domain_text())
    for split in SPLITS:
        (out / split).mkdir(exist_ok=True)
    specs = []
    keys = [(seed, *key) for key in task_keys(limit)]
    for spec, text in _map(_render, keys, jobs, progress, "writing tasks"):
        (out / spec.problem_file).write_text(text)
        specs.append(spec)
    (out / INDEX).write_text(index_text(specs))
    return specs


def index_text(specs: Iterable[TaskSpec]) -> str:
    """``tasks.csv``: one row per task with the columns of :data:`COLUMNS`."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for spec in specs:
        writer.writerow((spec.id, spec.split, spec.task_type, spec.scene,
                         room_type_of(spec.floor_plan), spec.objects, spec.description,
                         spec.problem_file))
    return buffer.getvalue()


def read_index(folder: str | Path) -> list[dict[str, str]]:
    """The rows of a task folder's ``tasks.csv``."""
    with open(Path(folder) / INDEX, newline="") as f:
        return list(csv.DictReader(f))


def task_folder(seed: int = 0, jobs: int = 1, progress: bool = True) -> Path:
    """The folder of the full task set for ``seed``, generated on first use (a minute or so),
    and again when the generator has changed since (see :func:`_current`)."""
    folder = CACHE_DIR / f"seed-{seed}"
    if not (folder / INDEX).is_file() or not _current(folder, seed):
        write_tasks(folder, seed, jobs=jobs, progress=progress)
    return folder


def _current(folder: Path, seed: int) -> bool:
    """Whether a cached folder holds what this generator writes, judged by the domain and
    the first task (folders written before issue 11 stated ``(openable box_1)`` there)."""
    spec, text = _render((seed, *task_keys(1)[0]))
    problem = folder / spec.problem_file
    return ((folder / "domain.pddl").read_text() == domain_text()
            and problem.is_file() and problem.read_text() == text)


# --- checking ------------------------------------------------------------------------------

@dataclass(frozen=True)
class TaskCheck:
    """What planning one task with sgkit's default planner found."""

    id: str
    task_type: str
    issues: tuple[str, ...]         # ill-posedness, no plan, or an invalid plan
    plan_length: int
    operators: int                  # ground operators
    ground_time: float
    search_time: float

    @property
    def ok(self) -> bool:
        return not self.issues


def check_task(spec: TaskSpec, timeout: float | None = 60.0) -> TaskCheck:
    """Plan the task with sgkit's default planner and validate the plan."""
    domain, problem = sgplan_domain(), task_problem(spec)
    return plan_check(spec.id, spec.task_type, domain, problem, well_posed(domain, problem),
                      timeout)


def plan_check(task_id: str, task_type: str, domain: Domain, problem: Problem,
               issues: list[str], timeout: float | None) -> TaskCheck:
    """Ground, plan with sgkit's default planner and validate: ``issues`` grows by what
    went wrong. Shared by every task set built on scene graphs (SGPlan's, the houses')."""
    start = time.perf_counter()
    task = ground(domain, problem)
    ground_time = time.perf_counter() - start
    result = solve_task(task, timeout=timeout)
    if not result.solved:
        issues.append(f"no plan found ({result.reason})")
    else:
        report = validate_plan(domain, problem, result.actions)
        if not report.valid:
            issues.append(f"the plan is invalid: {report.failure}")
    return TaskCheck(task_id, task_type, tuple(issues), result.length,
                     len(task.operators), ground_time, result.search_time)


def check_tasks(specs: list[TaskSpec], jobs: int = 1, progress: bool = False) -> list[TaskCheck]:
    return list(_map(check_task, specs, jobs, progress, "planning tasks"))


# --- running many ----------------------------------------------------------------------------

def _map(function: Callable[[T], R], items: list[T], jobs: int, progress: bool,
         label: str) -> Iterator[R]:
    """``map`` in input order, over ``jobs`` processes, with a progress bar on stderr."""
    from ...progress import progress as progress_bar

    bar = progress_bar(total=len(items), desc=label, unit="task", disable=not progress)
    if jobs <= 1:
        results: Iterable[R] = map(function, items)
        pool = None
    else:
        pool = Pool(jobs)
        results = pool.imap(function, items, chunksize=max(1, min(16, len(items) // (8 * jobs))))
    try:
        for result in results:
            bar.update()
            yield result
    finally:
        bar.close()
        if pool is not None:
            pool.terminate()
