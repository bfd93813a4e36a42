"""Uninformed search: breadth-first search and uniform-cost search (thesis 2.3).

Neither strategy looks at a heuristic; both explore the state space outward from the
initial state in rings, and differ only in how a ring is measured:

* **Breadth-first search** (BFS) expands states in order of the *number* of actions that
  reach them. It is complete and finds a plan with the fewest actions.
* **Uniform-cost search** (UCS) expands states in order of the *cost* ``g`` of the cheapest
  known path to them: Dijkstra's algorithm (Dijkstra 1959) run on the implicit state graph.
  It is complete and, with non-negative action costs, optimal.

Both are exhaustive: on a finite state space they either find a plan or prove that none
exists (``reason="unsolvable"``). The price is that they expand every state closer to the
initial state than the goal, which on large tasks is hopeless; heuristics (``best_first``)
exist to avoid exactly that.

One detail teaches the difference between the two: BFS may test for the goal as soon as a
state is *generated*, because nothing generated later can be fewer actions away. UCS must
wait until a state is *expanded* (taken off the queue): a cheaper path to it may still
turn up before then.
"""

from __future__ import annotations

from collections import deque
from heapq import heappop, heappush
from itertools import count
from math import inf

from ..grounding.task import State, Task
from ..heuristics.base import Heuristic
from .common import SearchStats, extract_plan, new_successors
from .result import Budget, PlanResult


def breadth_first_search(task: Task, budget: Budget | None = None) -> PlanResult:
    """Breadth-first search: complete, and optimal in plan length (not cost).

    A FIFO queue holds the frontier; ``parents`` doubles as the set of states already seen,
    so each state is queued at most once.
    """
    budget = budget or Budget()
    stats = SearchStats()
    parents = {task.init: None}
    if task.is_goal(task.init):
        return stats.result("solved", [])
    frontier = deque([task.init])
    while frontier:
        if reason := budget.exceeded(stats.expanded):
            return stats.result(reason)
        state = frontier.popleft()
        stats.expanded += 1
        for _, child in new_successors(task, state, parents, stats):
            if task.is_goal(child):
                return stats.result("solved", extract_plan(parents, child))
            frontier.append(child)
        stats.frontier(len(frontier))
    return stats.result("unsolvable")


def uniform_cost_search(task: Task, budget: Budget | None = None) -> PlanResult:
    """Uniform-cost search (Dijkstra): complete, and optimal for non-negative costs.

    The loop is :func:`cheapest_first` without a heuristic, so states leave the queue in
    order of ``g`` alone.
    """
    return cheapest_first(task, budget)


def cheapest_first(task: Task, budget: Budget | None = None,
                   heuristic: Heuristic | None = None, weight: float = 1.0) -> PlanResult:
    """Expand the queued state of least ``g + weight * h`` first; ``h = 0`` without a heuristic.

    Without a heuristic this is uniform-cost search; with one it is A* (thesis 2.3), which
    :mod:`~sgkit.search.best_first` builds on this loop: one loop shows that A* is
    uniform-cost search with an estimate of the cost to go added to the key.
    The frontier is a binary heap of ``(f, h, tie, g, state)``: among equal f, the state
    estimated closer to the goal goes first, then the older one (``tie`` is an insertion
    counter, so runs are reproducible). A cheaper path to a queued state pushes a second
    entry instead of updating the first in place (heaps cannot do that cheaply); the stale
    entry is recognised and skipped when it surfaces. A cheaper path to an expanded state
    reopens it. Heuristic values are cached per state, so a reopened state is never
    evaluated twice; ``h = inf`` marks a dead end, which is never queued.
    """
    budget = budget or Budget()
    stats = SearchStats()
    h_of: dict[State, float] = {}
    h_init = 0.0
    if heuristic is not None:
        h_init = h_of[task.init] = heuristic(task.init)
        stats.evaluated += 1
        if h_init == inf:
            return stats.result("unsolvable")
    parents = {task.init: None}
    best_g = {task.init: 0.0}
    tie = count()
    frontier = [(weight * h_init, h_init, next(tie), 0.0, task.init)]
    while frontier:
        _, _, _, g, state = heappop(frontier)
        if g > best_g[state]:
            continue                        # stale: a cheaper path was found after this push
        if task.is_goal(state):
            return stats.result("solved", extract_plan(parents, state))
        if reason := budget.exceeded(stats.expanded):
            return stats.result(reason)
        stats.expanded += 1
        for op, child in task.successors(state):
            stats.generated += 1
            child_g = g + op.cost
            if child_g >= best_g.get(child, inf):
                continue                    # not a cheaper path to a state already reached
            child_h = 0.0
            if heuristic is not None:
                child_h = h_of.get(child)
                if child_h is None:
                    child_h = h_of[child] = heuristic(child)
                    stats.evaluated += 1
                if child_h == inf:
                    continue                # dead end
            best_g[child] = child_g
            parents[child] = (state, op)
            heappush(frontier, (child_g + weight * child_h, child_h, next(tie), child_g, child))
        stats.frontier(len(frontier))
    return stats.result("unsolvable")
