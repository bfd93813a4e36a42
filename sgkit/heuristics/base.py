"""The interface every heuristic implements, and the two simplest heuristics.

A heuristic estimates the cost from a state to the goal (thesis 2.3). ``h(state)`` returns
that estimate (``math.inf`` for a recognised dead end); ``h.evaluate(state)`` also returns
the *preferred* (helpful) operators where the heuristic can name them, FF's helpful actions.
"""

from __future__ import annotations

import math

from ..grounding.task import Operator, State, Task

INFINITY = math.inf


class Heuristic:
    """Base class: subclasses implement ``__call__`` and, optionally, ``evaluate``."""

    name = "abstract"
    admissible = False

    def __init__(self, task: Task) -> None:
        self.task = task

    def __call__(self, state: State) -> float:
        raise NotImplementedError

    def evaluate(self, state: State) -> tuple[float, list[Operator]]:
        """The estimate and the preferred operators (none, unless overridden)."""
        return self(state), []


class Blind(Heuristic):
    """0 at goal states, else the cheapest operator cost: uniform-cost search in disguise."""

    name = "blind"
    admissible = True

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.min_cost = min((op.cost for op in task.operators), default=0.0)

    def __call__(self, state: State) -> float:
        return 0.0 if self.task.is_goal(state) else self.min_cost


class GoalCount(Heuristic):
    """The number of goal facts not yet true: cheap, uninformed about how hard each is."""

    name = "goalcount"

    def __call__(self, state: State) -> float:
        return float(len(self.task.goal - state) + len(self.task.goal_neg & state))
