"""The held-out problems the checkers grade on: ones no assignment notebook shows.

A function that is only right on the examples it was written against has not been
understood, so the checkers grade on other problems: Blocks worlds generated with seeds the
notebooks never use, an SGPlan kitchen task (cool a bottle; its actions cost 0, 1 or 5, so
costs matter) and PDDLGym's gripper, logistics and ferry problems. The PDDLGym files are
the ones ``make test-data`` (part of ``make test``) extracts into ``tests/data/external/``
(git-ignored); without them (``make lab`` does not fetch them) the checkers grade on the
generated problems alone.

None of these tasks has conditional effects, so a student's relaxation can ignore them.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import cached_property

from ..domains import pddlgym
from ..domains.blocks import blocks_domain, generate
from ..domains.sgplan import make_spec, sgplan_domain, task_problem
from ..grounding import Task, ground
from ..grounding.task import State
from ..pddl import Domain, Problem

#: The seed of every held-out choice; no notebook uses it.
SEED = 6021
PDDLGYM = pddlgym.PDDLGYM_DIR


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


def _pddlgym(domain: str, problem: str) -> list[HeldOut]:
    """A PDDLGym problem, or nothing if the test data was not fetched."""
    domain_file, problem_file = PDDLGYM / f"{domain}.pddl", PDDLGYM / domain / problem
    if not problem_file.is_file():
        return []
    return [HeldOut(f"{domain}/{problem_file.stem}", *pddlgym.load(domain_file, problem_file))]


def _sgplan_kitchen() -> HeldOut:
    spec = make_spec(seed=SEED, split="test-unseen", code="PCoP", index=2)
    return HeldOut(f"sgplan-{spec.scene}", sgplan_domain(), task_problem(spec))


def heuristic_problems() -> list[HeldOut]:
    """Problems to compare heuristic values on: small and large, unit cost and not."""
    return ([_blocks(6, 4, SEED), _blocks(10, 10, SEED + 1), _sgplan_kitchen()]
            + _pddlgym("gripper", "prob03.pddl") + _pddlgym("manylogistics", "problem2.pddl"))


def search_problems() -> list[HeldOut]:
    """Problems every correct greedy search and EHC solve in well under a second."""
    return ([_blocks(6, 6, SEED), _blocks(8, 8, SEED + 1)]
            + _pddlgym("gripper", "prob03.pddl") + _pddlgym("ferry", "problem2.pddl"))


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
