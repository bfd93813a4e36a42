"""Heuristics: estimates of the cost to the goal that guide search (thesis 2.3).

``base`` (blind, goal count), ``relaxation`` (the delete relaxation: h_max, h_add of HSP,
h_FF of FF with helpful actions), ``cea`` (the context-enhanced additive heuristic of Fast
Downward's causal-graph family) and ``landmarks`` (landmark count, h_LM).
"""

from __future__ import annotations

from ..grounding.task import Task
from .base import Blind, GoalCount, Heuristic
from .cea import ContextEnhancedAdditive
from .landmarks import LandmarkCount
from .relaxation import HAdd, HFF, HMax

#: The heuristics by the names ``sgkit plan --heuristic`` knows them by.
BY_NAME: dict[str, type[Heuristic]] = {
    "blind": Blind,
    "goalcount": GoalCount,
    "max": HMax,
    "add": HAdd,
    "ff": HFF,
    "cea": ContextEnhancedAdditive,
    "lmcount": LandmarkCount,
}
HEURISTICS = tuple(BY_NAME)


def make_heuristic(name: str, task: Task) -> Heuristic:
    """The heuristic called ``name`` (one of :data:`HEURISTICS`) for ``task``."""
    if name not in BY_NAME:
        raise ValueError(f"unknown heuristic '{name}': choose one of {', '.join(HEURISTICS)}")
    return BY_NAME[name](task)


__all__ = ["Blind", "GoalCount", "HEURISTICS", "Heuristic", "make_heuristic"]
