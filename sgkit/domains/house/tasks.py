"""House tasks: Rearrangement(k) and Courier(n, k), after Taskography (Agia et al. 2022).

*Rearrangement(k)*: put k items into given receptacles, carrying one at a time.
*Courier(n, k)*: the same with a bag of n slots, so that a good plan gathers several items
before walking to where they go. Both share the house domain; they differ only in the
number of ``slot`` objects. A target is in another room than its item whenever the item's
class fits some receptacle there, so most tasks send the robot through doors.

A task is a :class:`TaskSpec`: its house (by name and seed), the robot's start place and
the moves, so its problem is rebuilt exactly by :func:`task_problem`. Splits: a train task
is set in a train house, a test task in a test house (unseen floor plans, see
:mod:`.houses`). The default set (:func:`generate_tasks`) has, for each of the five task
types of :data:`TASK_TYPES`, 40 train tasks over 10 houses and 10 test tasks over 5
houses: 250 tasks. Each task depends only on its own seed strings, so a ``limit``'ed set is
a subset of the full one.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import cache

from ...pddl import Problem
from ...scenegraph import SceneGraph, objects_for
from .houses import make_house, room_of
from .problem import house_problem

SPLITS = ("train", "test")
HOUSES = {"train": 10, "test": 5}                 # houses per split
TASKS = {"train": 40, "test": 10}                 # tasks per split and task type


@dataclass(frozen=True)
class TaskType:
    name: str
    k: int            # items to move
    slots: int        # bag slots

    @property
    def title(self) -> str:
        return (f"Rearrangement({self.k})" if self.slots == 1
                else f"Courier({self.slots}, {self.k})")


TASK_TYPES = {t.name: t for t in (
    TaskType("rearrangement-1", 1, 1),
    TaskType("rearrangement-2", 2, 1),
    TaskType("rearrangement-5", 5, 1),
    TaskType("courier-2-4", 4, 2),
    TaskType("courier-3-6", 6, 3),
)}


@dataclass(frozen=True)
class TaskSpec:
    """One house task: enough to rebuild its house and problem exactly."""

    id: str
    split: str
    task_type: str
    house: str                             # the house's name, e.g. train-house-03
    house_seed: str
    start: str                             # the robot's start place
    moves: tuple[tuple[str, str], ...]     # (item, target receptacle)

    @property
    def slots(self) -> int:
        return TASK_TYPES[self.task_type].slots

    @property
    def problem_file(self) -> str:
        """Where the problem is written, relative to the output folder."""
        return f"{self.split}/{self.id}.pddl"


def check_split(split: str) -> str:
    if split not in SPLITS:
        raise ValueError(f"unknown split {split!r}; splits are {', '.join(SPLITS)}")
    return split


def house_name(split: str, index: int) -> str:
    return f"{check_split(split)}-house-{index:02d}"


def house_seed(seed: int, split: str, index: int) -> str:
    return f"house/{seed}/{split}/{index}"


@cache
def shared_house(name: str, split: str, seed: str) -> SceneGraph:
    """:func:`~.houses.make_house`, made once per process (shared: do not modify)."""
    return make_house(name, split, seed)


def task_house(spec: TaskSpec) -> SceneGraph:
    """The task's house (shared between the tasks set in it: do not modify)."""
    return shared_house(spec.house, spec.split, spec.house_seed)


def task_id(split: str, task_type: str, index: int) -> str:
    return f"{split}-{task_type}-{index:03d}"


def make_spec(seed: int, split: str, task_type: str, index: int) -> TaskSpec:
    """Task ``index`` of its split and type: house ``index`` mod the split's houses, a start
    place and ``k`` distinct items with their targets, all drawn from the task's seed."""
    kind = TASK_TYPES[task_type]
    number = index % HOUSES[check_split(split)]
    name, hseed = house_name(split, number), house_seed(seed, split, number)
    house = shared_house(name, split, hseed)
    identifier = task_id(split, task_type, index)
    rng = random.Random(f"house/{seed}/{identifier}")
    start = rng.choice(house.nodes("place"))
    options = targets(house)
    items = rng.sample([i for i in house.nodes("object") if options[i]], kind.k)
    moves = tuple((item, rng.choice(options[item])) for item in items)
    return TaskSpec(identifier, split, task_type, name, hseed, start, moves)


def targets(house: SceneGraph) -> dict[str, list[str]]:
    """Item -> the receptacles a task may ask it to be put into.

    Those of another room that can hold the item's class; failing that, the other ones of
    its own room. Never the receptacle it is in, so no goal is true from the start.
    """
    holders: dict[str, list[str]] = {}
    room = {}
    for rec in house.nodes("receptacle"):
        holders.setdefault(house[rec]["cls"], []).append(rec)
        room[rec] = room_of(house, house.parent(rec))
    fitting: dict[str, list[str]] = {}
    for rc, recs in holders.items():
        for cls in objects_for(rc):
            fitting.setdefault(cls, []).extend(recs)
    found = {}
    for item in house.nodes("object"):
        support = house.parent(item)
        fits = fitting[house[item]["cls"]]
        elsewhere = [r for r in fits if room[r] != room[support]]
        found[item] = elsewhere or [r for r in fits if r != support]
    return found


def task_problem(spec: TaskSpec) -> Problem:
    """The task as a PDDL problem of the house domain."""
    return house_problem(task_house(spec), spec.start, spec.moves, spec.slots, spec.id)


def task_keys(limit: int | None = None) -> list[tuple[str, str, int]]:
    """(split, type, index) of every task; with ``limit``, at most that many per split
    and type."""
    return [(split, name, index) for split in SPLITS for name in TASK_TYPES
            for index in range(TASKS[split] if limit is None else min(limit, TASKS[split]))]


def generate_tasks(seed: int = 0, limit: int | None = None) -> list[TaskSpec]:
    """The default task set for ``seed`` (250 tasks, or a ``limit``'ed subset)."""
    return [make_spec(seed, *key) for key in task_keys(limit)]
