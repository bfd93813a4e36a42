"""Local search: hill-climbing and FF's enforced hill-climbing (thesis 2.3).

Local search keeps one current state and commits to moves that make the heuristic better,
never reconsidering: it uses almost no memory and evaluates few states, but it is
*incomplete* (it can stop without a plan although one exists) and not optimal.

* **Hill-climbing**, as HSP used it (Bonet & Geffner 2001): evaluate the successors of the
  current state and move to one with a strictly smaller h. *Steepest ascent* moves to the
  best successor; *simple* (first-choice) hill-climbing to the first better one found. At a
  local minimum or plateau (no successor is better) it gives up (``reason="failed"``).
* **Enforced hill-climbing** (EHC), FF's search (Hoffmann & Nebel 2001): when no successor
  is better, do not give up but run a *breadth-first search* from the current state until
  some state strictly better than it is found, and jump there, appending the whole path.
  That escapes plateaus and local minima of any width, so EHC fails only when the current
  state has no strictly better state reachable at all, which (for a goal-aware h) means it
  has walked into a *dead end*, e.g. after an irreversible action. EHC is therefore
  complete on tasks without dead ends and incomplete in general; thesis 2.3 notes such
  dead ends are common in scene-graph planning (slicing fruit cannot be undone).

Like FF, EHC first searches using only the heuristic's *helpful actions* (its preferred
operators, ``heuristic.evaluate``), which prunes most of the branching; where that
breadth-first search finds nothing better, it is repeated with all operators. FF would
instead hand the task to a complete best-first search; here that choice is left to the
user (``gbfs``). Both searches ignore action costs: they count steps, as FF does.
"""

from __future__ import annotations

from collections import deque
from math import inf

from ..grounding.task import Operator, State, Task
from ..heuristics.base import GoalCount, Heuristic
from .common import SearchStats, extract_plan
from .result import Budget, PlanResult


def hill_climbing(task: Task, heuristic: Heuristic | None = None, budget: Budget | None = None,
                  steepest: bool = True) -> PlanResult:
    """Steepest-ascent (or, with ``steepest=False``, first-choice) hill-climbing.

    Every move strictly lowers h, so no state is visited twice and no memory of visited
    states is needed. Stops with ``"failed"`` when no successor is better, and, like
    :func:`enforced_hill_climbing`, with ``"unsolvable"`` when h says the initial state is
    a dead end. Without a heuristic, :class:`~sgkit.heuristics.base.GoalCount` is used.
    """
    h = heuristic or GoalCount(task)
    budget = budget or Budget()
    stats = SearchStats()
    stats.frontier(1)                       # only the current state is ever kept
    state, plan = task.init, []
    if task.is_goal(state):
        return stats.result("solved", plan)
    value = h(state)
    stats.evaluated += 1
    if value == inf:
        return stats.result("unsolvable")
    while not task.is_goal(state):
        if reason := budget.exceeded(stats.expanded):
            return stats.result(reason)
        stats.expanded += 1
        best = None                         # (h, op, successor) of the best move so far
        for op, child in task.successors(state):
            stats.generated += 1
            if task.is_goal(child):
                return stats.result("solved", plan + [op])
            child_value = h(child)
            stats.evaluated += 1
            if child_value < (value if best is None else best[0]):
                best = (child_value, op, child)
                if not steepest:
                    break
        if best is None:
            return stats.result("failed")   # a local minimum, plateau or dead end
        value, op, state = best
        plan.append(op)
    return stats.result("solved", plan)


def enforced_hill_climbing(task: Task, heuristic: Heuristic | None = None,
                           budget: Budget | None = None) -> PlanResult:
    """FF's enforced hill-climbing: breadth-first search for a strictly better state.

    Incomplete: returns ``"failed"`` when no better state is reachable from the current one
    (a dead end, or a heuristic that is not goal-aware). Without a heuristic,
    :class:`~sgkit.heuristics.base.GoalCount` is used (it names no helpful actions, so
    every step searches with all operators).
    """
    h = heuristic or GoalCount(task)
    budget = budget or Budget()
    stats = SearchStats()
    state, plan = task.init, []
    if task.is_goal(state):
        return stats.result("solved", plan)
    value, helpful = h.evaluate(state)
    stats.evaluated += 1
    if value == inf:
        return stats.result("unsolvable")
    while not task.is_goal(state):
        step = "exhausted"
        if helpful:
            step = _search_better_state(task, h, state, value, helpful, True, budget, stats)
        if step == "exhausted":
            step = _search_better_state(task, h, state, value, helpful, False, budget, stats)
        if step == "exhausted":
            return stats.result("failed")
        if isinstance(step, str):
            return stats.result(step)       # over budget
        path, state, value, helpful = step
        plan += path
    return stats.result("solved", plan)


def _search_better_state(task: Task, h: Heuristic, state: State, value: float,
                         helpful: list[Operator], helpful_only: bool, budget: Budget,
                         stats: SearchStats
                         ) -> tuple[list[Operator], State, float, list[Operator]] | str:
    """Breadth-first search from ``state`` for a goal or a state with h below ``value``.

    Returns ``(path, better state, its h, its helpful actions)``, or a reason to stop:
    ``"exhausted"`` when every state reachable this way is no better, or the budget's.
    With ``helpful_only``, each state is expanded through its helpful actions alone.
    """
    parents = {state: None}
    frontier = deque([(state, helpful)])
    while frontier:
        if reason := budget.exceeded(stats.expanded):
            return reason
        node, node_helpful = frontier.popleft()
        stats.expanded += 1
        allowed = set(node_helpful)
        for op in task.applicable(node):
            if helpful_only and op not in allowed:
                continue
            child = task.apply(op, node)
            stats.generated += 1
            if child in parents:
                continue
            parents[child] = (node, op)
            if task.is_goal(child):
                return extract_plan(parents, child), child, 0.0, []
            child_value, child_helpful = h.evaluate(child)
            stats.evaluated += 1
            if child_value < value:
                return extract_plan(parents, child), child, child_value, child_helpful
            if child_value < inf:
                frontier.append((child, child_helpful))
        stats.frontier(len(frontier))
    return "exhausted"
