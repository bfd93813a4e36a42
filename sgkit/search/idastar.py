"""Iterative-deepening A* (IDA*; Korf 1985): A*'s optimality in depth-first memory (thesis 2.3).

A* must store every state it reaches; on large tasks memory runs out before time does.
IDA* stores only the current path. It runs a series of depth-first searches, each
pruning every node whose ``f = g + h`` exceeds a *bound*: the first bound is h of the
initial state, and each next bound is the smallest f that the previous iteration pruned.
So iteration by iteration it explores the same f-contours A* would, and with an admissible
h the first goal it meets is reached by a cheapest plan: complete and optimal.

The price is repetition: each iteration redoes all the work of the previous ones, and with
no memory of visited states a state reachable by many paths is searched once per path.
The only duplicate check is against the states on the *current path* (a cycle would never
lead anywhere new). IDA* suits tasks with few distinct f values and few transpositions;
planning tasks usually have many, which is why planners prefer A* or greedy search.
"""

from __future__ import annotations

from math import inf

from ..grounding.task import Task
from ..heuristics.base import Blind, Heuristic
from .common import SearchStats
from .result import Budget, PlanResult


def iterative_deepening_astar(task: Task, heuristic: Heuristic | None = None,
                              budget: Budget | None = None) -> PlanResult:
    """IDA*: depth-first searches with a growing f-bound; optimal with admissible h.

    Without a heuristic, :class:`~sgkit.heuristics.base.Blind` is used (iterative
    deepening on cost). *expanded* and *evaluated* add up over all iterations;
    *peak_frontier* is the longest path held (IDA*'s whole memory).
    """
    h = heuristic or Blind(task)
    budget = budget or Budget()
    stats = SearchStats()
    if task.is_goal(task.init):
        return stats.result("solved", [])
    bound = h(task.init)
    stats.evaluated += 1
    while bound < inf:
        # One depth-first search. The path is a stack of (state, g, untried successors);
        # `plan[i]` is the operator leading from path[i] to path[i + 1].
        path, plan, on_path = [], [], {task.init}
        next_bound = inf                    # the smallest f pruned in this iteration
        if reason := budget.exceeded(stats.expanded):
            return stats.result(reason)
        stats.expanded += 1
        path.append((task.init, 0.0, task.successors(task.init)))
        while path:
            state, g, untried = path[-1]
            step = next(untried, None)
            if step is None:                # every successor tried: backtrack
                path.pop()
                on_path.discard(state)
                if plan:
                    plan.pop()
                continue
            op, child = step
            stats.generated += 1
            if child in on_path:
                continue                    # a cycle on the current path
            child_g = g + op.cost
            f = child_g + h(child)
            stats.evaluated += 1
            if f > bound:
                next_bound = min(next_bound, f)
                continue
            if task.is_goal(child):
                return stats.result("solved", plan + [op])
            if reason := budget.exceeded(stats.expanded):
                return stats.result(reason)
            stats.expanded += 1
            path.append((child, child_g, task.successors(child)))
            on_path.add(child)
            plan.append(op)
            stats.frontier(len(path))
        bound = next_bound
    return stats.result("unsolvable")
