"""The problems the checkers grade on: practice ones, and the instructor's held-out ones.

A function that is only right on the examples it was written against has not been
understood, so the checkers grade on problems the notebook does not show: Blocks worlds
drawn from a seed, an SGPlan kitchen task (cool a bottle; its actions cost 0, 1 or 5, so
costs matter) and PDDLGym's gripper, logistics and ferry problems.

Two sets. The **practice** set (``PRACTICE_SEED``, generated problems only) is what a
student's own run of a checker uses: readable by anyone, it gives feedback, not grades.
The **held-out** set is the instructor's: a seed and a list of PDDLGym problems in
``held_out.json`` of the course's instructor folder (``course/instructor/`` in an sgkit
checkout), which :func:`instructor` reads from the folder ``$SGKIT_INSTRUCTOR`` names
(``course/nbgrader_config.py`` sets it for ``nbgrader autograde``). Neither the student's
copy of a notebook nor this package contains it.

Missing data is an error, never a smaller set of cases: :class:`MissingData` says what to
fetch. None of these tasks has conditional effects, so a student's relaxation can ignore
them.
"""

from __future__ import annotations

import json
import os
import random
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Sequence

from ..domains import pddlgym
from ..domains.blocks import blocks_domain, generate
from ..domains.sgplan import make_spec, sgplan_domain, task_problem
from ..grounding import Task, ground
from ..grounding.task import State
from ..pddl import Domain, Problem, load

#: The seed of the practice problems a student's own check runs on.
PRACTICE_SEED = 6021
PDDLGYM = pddlgym.PDDLGYM_DIR
INSTRUCTOR = "SGKIT_INSTRUCTOR"
PATH_KEYS = {"reference", "problems"}   # held_out.json entries naming files in the folder


class MissingData(RuntimeError):
    """Grading data is not where it should be; the message says how to get it."""


@dataclass(eq=False)
class HeldOut:
    """A named problem, with its lifted form (for the validator) and its ground task."""

    name: str
    domain: Domain
    problem: Problem

    @cached_property
    def task(self) -> Task:
        return ground(self.domain, self.problem)


def _blocks(n: int, goal_blocks: int, seed: int) -> HeldOut:
    return HeldOut(f"blocks-{n}", blocks_domain(), generate(n, goal_blocks, seed=seed))


def pddlgym_problem(domain: str, problem: str) -> HeldOut:
    """PDDLGym's problem file ``problem`` of ``domain``, e.g. gripper's prob03.pddl."""
    domain_file, problem_file = PDDLGYM / f"{domain}.pddl", PDDLGYM / domain / problem
    if not problem_file.is_file():
        raise MissingData(f"{problem_file} is missing: the held-out problems include PDDLGym's; "
                          "run `python scripts/fetch_test_data.py` in the sgkit checkout (it "
                          "unpacks the pddlgym==0.0.7 wheel from PyPI into tests/data/external)")
    return HeldOut(f"{domain}/{problem_file.stem}", *load(domain_file, problem_file))


def _sgplan_kitchen(seed: int) -> HeldOut:
    spec = make_spec(seed=seed, split="test-unseen", code="PCoP", index=2)
    return HeldOut(f"sgplan-{spec.scene}", sgplan_domain(), task_problem(spec))


def heuristic_problems(seed: int = PRACTICE_SEED,
                       pddlgym: Sequence[Sequence[str]] = ()) -> list[HeldOut]:
    """Problems to compare heuristic values on: small and large, unit cost and not."""
    return ([_blocks(6, 4, seed), _blocks(10, 10, seed + 1), _sgplan_kitchen(seed)]
            + [pddlgym_problem(*names) for names in pddlgym])


def search_problems(seed: int = PRACTICE_SEED,
                    pddlgym: Sequence[Sequence[str]] = ()) -> list[HeldOut]:
    """Problems every correct greedy search and EHC solve in well under a second."""
    return ([_blocks(6, 6, seed), _blocks(8, 8, seed + 1)]
            + [pddlgym_problem(*names) for names in pddlgym])


def instructor_folder() -> Path:
    """The instructor's folder, from ``$SGKIT_INSTRUCTOR``; MissingData if it is not set."""
    folder = os.environ.get(INSTRUCTOR)
    if not folder or not (Path(folder) / "held_out.json").is_file():
        raise MissingData(f"the instructor's held-out problems are not available (${INSTRUCTOR} "
                          f"is {folder!r}): grade with `nbgrader autograde` in the course "
                          "folder, whose nbgrader_config.py sets it to course/instructor")
    return Path(folder)


def instructor(assignment: str) -> dict:
    """The keyword arguments of ``assignment``'s checker for grading, from
    ``held_out.json``: a seed, PDDLGym problems, files (paths are made absolute)."""
    folder = instructor_folder()
    settings = json.loads((folder / "held_out.json").read_text())
    if assignment not in settings:
        raise MissingData(f"{folder / 'held_out.json'} has no entry for '{assignment}'")
    entry = dict(settings[assignment])
    for key in set(entry) & PATH_KEYS:
        value = entry[key]
        entry[key] = ([str(folder / v) for v in value] if isinstance(value, list)
                      else str(folder / value))
    return entry


def sample_states(task: Task, count: int, steps: int, rng: random.Random) -> list[State]:
    """The initial state and ``count - 1`` states reached by random walks of up to ``steps``.

    States reached by walking are states a search really meets (a random set of facts may
    be no state at all: a block on two others).
    """
    states = [task.init]
    while len(states) < count:
        state = task.init
        for _ in range(rng.randint(1, steps)):
            moves = list(task.successors(state))
            if not moves:
                break
            state = rng.choice(moves)[1]
        states.append(state)
    return states
