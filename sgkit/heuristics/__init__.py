"""Heuristics: estimates of the cost to the goal that guide search (thesis 2.3).

``base`` (blind, goal count), ``relaxation`` (the delete relaxation: h_max, h_add of HSP,
h_FF of FF with helpful actions), ``cea`` (the context-enhanced additive heuristic of Fast
Downward's causal-graph family) and ``landmarks`` (landmark count, h_LM).
"""

from __future__ import annotations

from ..grounding.task import Task
from .base import Blind, GoalCount, Heuristic

_BY_NAME = {
    "blind": ("base", "Blind"),
    "goalcount": ("base", "GoalCount"),
    "max": ("relaxation", "HMax"),
    "add": ("relaxation", "HAdd"),
    "ff": ("relaxation", "HFF"),
    "cea": ("cea", "ContextEnhancedAdditive"),
    "lmcount": ("landmarks", "LandmarkCount"),
}
HEURISTICS = tuple(_BY_NAME)


def make_heuristic(name: str, task: Task) -> Heuristic:
    """The heuristic called ``name`` (one of :data:`HEURISTICS`) for ``task``."""
    if name not in _BY_NAME:
        raise ValueError(f"unknown heuristic '{name}': choose one of {', '.join(HEURISTICS)}")
    module_name, class_name = _BY_NAME[name]
    module = __import__(f"{__name__}.{module_name}", fromlist=[class_name])
    return getattr(module, class_name)(task)


__all__ = ["Blind", "GoalCount", "HEURISTICS", "Heuristic", "make_heuristic"]
