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

EHC is written once, as a generator that yields an :class:`EHCStep` after every expansion
(:func:`enforced_hill_climbing_steps`): :func:`enforced_hill_climbing` runs it to its end,
and :class:`~sgkit.search.stepping.SteppingEHC` advances it one step per click, so what
the SearchExplorer shows is the very run the planner makes.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from math import inf
from typing import Generator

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


@dataclass(slots=True)
class EHCStep:
    """What enforced hill-climbing did in one step, as :func:`enforced_hill_climbing_steps`
    yields it, so that a viewer (:class:`~sgkit.search.stepping.SteppingEHC`) can show EHC's
    own run rather than a copy of it.

    The first step of a run only evaluates the initial state (``expanded`` is None); every
    later one is one expansion of a breadth-first plateau search (number ``plateau``, from
    0) from ``current``, whose h is ``value``. ``children`` are the states that expansion
    reached for the first time in this plateau search, with their h; ``frontier`` is that
    search's queue afterwards. ``better`` is the state EHC jumps to when the expansion found
    one strictly better than ``current`` (or a goal): the last child.
    """

    current: State
    value: float
    expanded: State | None = None
    plateau: int = -1
    helpful_only: bool = False
    children: list[tuple[Operator, State, float]] = field(default_factory=list)
    frontier: deque = field(default_factory=deque)
    better: State | None = None


def enforced_hill_climbing(task: Task, heuristic: Heuristic | None = None,
                           budget: Budget | None = None) -> PlanResult:
    """FF's enforced hill-climbing: breadth-first search for a strictly better state.

    Incomplete: returns ``"failed"`` when no better state is reachable from the current one
    (a dead end, or a heuristic that is not goal-aware). Without a heuristic,
    :class:`~sgkit.heuristics.base.GoalCount` is used (it names no helpful actions, so
    every step searches with all operators). This runs
    :func:`enforced_hill_climbing_steps` to its end: the stepped and the plain run are
    one piece of code.
    """
    steps = enforced_hill_climbing_steps(task, heuristic, budget)
    while True:
        try:
            next(steps)
        except StopIteration as end:
            return end.value


def enforced_hill_climbing_steps(task: Task, heuristic: Heuristic | None = None,
                                 budget: Budget | None = None,
                                 stats: SearchStats | None = None
                                 ) -> Generator[EHCStep, None, PlanResult]:
    """Enforced hill-climbing as a generator: one :class:`EHCStep` per expansion (and one
    first, for the initial state's evaluation); its return value is the
    :class:`PlanResult`. ``stats``, if given, is the counter the run updates as it goes.
    """
    h = heuristic or GoalCount(task)
    budget = budget or Budget()
    stats = stats if stats is not None else SearchStats()
    state, plan = task.init, []
    if task.is_goal(state):
        return stats.result("solved", plan)
    value, helpful = h.evaluate(state)
    stats.evaluated += 1
    yield EHCStep(state, value)
    if value == inf:
        return stats.result("unsolvable")
    plateau = 0
    while not task.is_goal(state):
        step = "exhausted"
        for helpful_only in ((True, False) if helpful else (False,)):
            step = yield from _search_better_state(task, h, state, value, helpful,
                                                   helpful_only, budget, stats, plateau)
            plateau += 1
            if step != "exhausted":
                break
        if step == "exhausted":
            return stats.result("failed")
        if isinstance(step, str):
            return stats.result(step)       # over budget
        path, state, value, helpful = step
        plan += path
    return stats.result("solved", plan)


def _search_better_state(task: Task, h: Heuristic, state: State, value: float,
                         helpful: list[Operator], helpful_only: bool, budget: Budget,
                         stats: SearchStats, plateau: int
                         ) -> Generator[EHCStep, None,
                                        tuple[list[Operator], State, float, list[Operator]]
                                        | str]:
    """Breadth-first search from ``state`` for a goal or a state with h below ``value``,
    yielding an :class:`EHCStep` after each expansion.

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
        step = EHCStep(state, value, node, plateau, helpful_only, [], frontier)
        allowed = set(node_helpful)
        for op in task.applicable(node):
            if helpful_only and op not in allowed:
                continue
            child = task.apply(op, node)
            stats.generated += 1
            if child in parents:
                continue
            parents[child] = (node, op)
            goal = task.is_goal(child)
            if goal:
                child_value, child_helpful = 0.0, []
            else:
                child_value, child_helpful = h.evaluate(child)
                stats.evaluated += 1
            step.children.append((op, child, child_value))
            if goal or child_value < value:
                step.better = child
                yield step
                return extract_plan(parents, child), child, child_value, child_helpful
            if child_value < inf:
                frontier.append((child, child_helpful))
        stats.frontier(len(frontier))
        yield step
    return "exhausted"
