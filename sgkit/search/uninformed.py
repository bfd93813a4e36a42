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

from ..grounding.task import Task
from .common import SearchStats, extract_plan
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
        for op, child in task.successors(state):
            stats.generated += 1
            if child in parents:
                continue
            parents[child] = (state, op)
            if task.is_goal(child):
                return stats.result("solved", extract_plan(parents, child))
            frontier.append(child)
        stats.frontier(len(frontier))
    return stats.result("unsolvable")


def uniform_cost_search(task: Task, budget: Budget | None = None) -> PlanResult:
    """Uniform-cost search (Dijkstra): complete, and optimal for non-negative costs.

    The frontier is a binary heap of ``(g, tie, state)``; ``tie`` is an insertion counter,
    so equal costs are expanded first-in first-out and runs are reproducible. A cheaper path
    to a queued state pushes a second entry instead of updating the first in place (heaps
    cannot do that cheaply); the stale entry is recognised and skipped when it surfaces.
    """
    budget = budget or Budget()
    stats = SearchStats()
    parents = {task.init: None}
    best_g = {task.init: 0.0}
    tie = count()
    frontier = [(0.0, next(tie), task.init)]
    while frontier:
        g, _, state = heappop(frontier)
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
            if child_g < best_g.get(child, inf):
                best_g[child] = child_g
                parents[child] = (state, op)
                heappush(frontier, (child_g, next(tie), child))
        stats.frontier(len(frontier))
    return stats.result("unsolvable")
