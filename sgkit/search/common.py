"""What the searches share: counting their work and following parent pointers to a plan.

A search remembers, for every state it reaches, only *how* it got there: the parent state
and the operator applied to it (``parents[state] = (parent, op)``; ``None`` for the initial
state). Copying a path into every node would cost memory and time proportional to its
length; a parent pointer costs one dictionary entry, and the plan is read off backwards
once, at the end.
"""

from __future__ import annotations

import time

from collections.abc import Iterator

from ..grounding.task import Operator, State, Task
from .result import PlanResult

Parents = dict[State, "tuple[State, Operator] | None"]


def extract_plan(parents: Parents, state: State) -> list[Operator]:
    """The operators leading from the root of ``parents`` to ``state``, in execution order."""
    plan = []
    step = parents[state]
    while step is not None:
        state, op = step
        plan.append(op)
        step = parents[state]
    plan.reverse()
    return plan


def new_successors(task: Task, state: State, parents: Parents,
                   stats: SearchStats) -> Iterator[tuple[Operator, State]]:
    """The successors of ``state`` that no state led to before, each recorded in
    ``parents`` as reached from ``state``; every successor counts as generated.

    What breadth-first and eager greedy search do with a state they expand: both keep the
    first path to a state (neither reopens one), so ``parents`` doubles as the seen set.
    """
    for op, child in task.successors(state):
        stats.generated += 1
        if child not in parents:
            parents[child] = (state, op)
            yield op, child


class SearchStats:
    """The work one search has done so far, and the clock it started.

    *expanded*: states whose successors were generated; *generated*: successors produced;
    *evaluated*: heuristic calls; *peak_frontier*: the largest the open list ever got.
    """

    __slots__ = ("start", "expanded", "generated", "evaluated", "peak_frontier")

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.expanded = self.generated = self.evaluated = self.peak_frontier = 0

    def frontier(self, size: int) -> None:
        """Record the current size of the open list."""
        if size > self.peak_frontier:
            self.peak_frontier = size

    def result(self, reason: str, plan: list[Operator] | None = None) -> PlanResult:
        """The :class:`PlanResult` for stopping now with ``reason`` (and ``plan`` if solved)."""
        return PlanResult(solved=reason == "solved", plan=plan or [], reason=reason,
                          expanded=self.expanded, generated=self.generated,
                          evaluated=self.evaluated,
                          search_time=time.perf_counter() - self.start,
                          peak_frontier=self.peak_frontier)
