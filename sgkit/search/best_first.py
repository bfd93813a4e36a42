"""Heuristic best-first search: A*, weighted A*, and greedy best-first search (thesis 2.3).

All three keep a priority queue of frontier states and always expand the most promising
one; they differ in what "promising" means, and that choice decides what they guarantee:

* **A*** (Hart, Nilsson & Raphael 1968) orders by ``f = g + h``, the cost so far plus the
  estimated cost to go. With an *admissible* h (never overestimating) the first goal it
  expands is reached by a cheapest plan: A* is complete and optimal. When it finds a
  cheaper path to a state it has already expanded, it *reopens* the state, which an
  admissible but inconsistent h can require.
* **Weighted A*** (Pohl 1970) orders by ``f = g + w * h`` with ``w > 1``: it trusts the
  heuristic more, expands far fewer states, and returns plans costing at most ``w`` times
  the optimum (with admissible h). Complete, bounded-suboptimal.
* **Greedy best-first search** (GBFS) orders by ``h`` alone: it rushes towards states
  that look close to the goal, ignoring what it cost to get there. Complete on finite
  state spaces (it never discards a state), but without any bound on plan cost. The
  planners of thesis 2.3 (HSP2, FF's fallback, Fast Downward) use it for satisficing
  planning.

GBFS comes in two forms. *Eager* GBFS computes h for every successor when it is generated.
*Lazy* GBFS (Fast Downward's ``lazy_greedy``; Richter & Helmert 2009) defers that: a
successor is queued with its *parent's* h, and its own h is computed only when it is
taken off the queue to be expanded. Since most generated states are never expanded, and
computing h dominates the run time, lazy search evaluates far fewer states; combined with
preferred operators (:mod:`~sgkit.search.open_list`) it is the configuration that makes
satisficing planners fast.

Every queue entry carries an insertion counter, so ties are broken first-in first-out and
two runs expand the same states in the same order. ``h = math.inf`` marks a dead end: the
state is never queued. Satisficing searches (GBFS) test for the goal as soon as a state is
generated; A* must wait until a state is expanded, or it could return a costlier path.
"""

from __future__ import annotations

from math import inf

from ..grounding.task import Operator, State, Task
from ..heuristics.base import Blind, GoalCount, Heuristic
from .common import SearchStats, extract_plan, new_successors
from .open_list import AlternatingOpenList
from .result import Budget, PlanResult
from .uninformed import cheapest_first


def astar(task: Task, heuristic: Heuristic | None = None, budget: Budget | None = None,
          weight: float = 1.0) -> PlanResult:
    """A* ordered by ``g + weight * h``; optimal when ``weight == 1`` and h is admissible.

    Without a heuristic, A* uses :class:`~sgkit.heuristics.base.Blind`, which keeps it
    optimal (it becomes uniform-cost search). The loop is uniform-cost search's
    (:func:`~sgkit.search.uninformed.cheapest_first`) with ``weight * h`` added to the key.
    """
    return cheapest_first(task, budget, heuristic or Blind(task), weight)


def weighted_astar(task: Task, heuristic: Heuristic | None = None,
                   budget: Budget | None = None, weight: float = 5.0) -> PlanResult:
    """Weighted A* (``f = g + weight * h``): plans cost at most ``weight`` times optimal
    when h is admissible. The same code as :func:`astar`, with a heavier heuristic."""
    return astar(task, heuristic, budget, weight)


def greedy_start(task: Task, heuristic: Heuristic | None, budget: Budget | None
                 ) -> tuple[Heuristic, Budget, SearchStats, dict]:
    """What every greedy search starts from: its heuristic (the goal count if none is
    given), its budget, fresh counters, and the initial state as the only one reached."""
    return heuristic or GoalCount(task), budget or Budget(), SearchStats(), {task.init: None}


def greedy_best_first(task: Task, heuristic: Heuristic | None = None,
                      budget: Budget | None = None, preferred: bool = False,
                      boost: int = 1000) -> PlanResult:
    """Eager greedy best-first search: every new successor is evaluated at once.

    Without a heuristic, it uses :class:`~sgkit.heuristics.base.GoalCount` (blind search is
    not greedy about anything). With ``preferred=True`` it asks the heuristic for preferred
    operators (``heuristic.evaluate``) and alternates a second queue of successors reached
    through them, boosted on progress (:class:`~sgkit.search.open_list.AlternatingOpenList`).
    A state's preferred operators are kept in its queue entry until it is expanded.
    """
    h, budget, stats, parents = greedy_start(task, heuristic, budget)
    if task.is_goal(task.init):
        return stats.result("solved", [])
    h_init, preferred_init = h.evaluate(task.init) if preferred else (h(task.init), [])
    stats.evaluated += 1
    if h_init == inf:
        return stats.result("unsolvable")
    best_h = h_init
    frontier = AlternatingOpenList(boost)
    frontier.push((h_init,), [(task.init, preferred_init)])
    while frontier:
        _, (state, preferred_ops) = frontier.pop()
        if reason := budget.exceeded(stats.expanded):
            return stats.result(reason)
        stats.expanded += 1
        preferred_ops = set(preferred_ops)
        for op, child in new_successors(task, state, parents, stats):
            if task.is_goal(child):
                return stats.result("solved", extract_plan(parents, child))
            child_h, child_preferred = h.evaluate(child) if preferred else (h(child), [])
            stats.evaluated += 1
            if child_h == inf:
                continue                    # dead end
            if child_h < best_h:
                best_h = child_h
                frontier.boost_preferred()
            entry = [(child, child_preferred)]
            frontier.push((child_h,), entry, entry if op in preferred_ops else ())
        stats.frontier(len(frontier))
    return stats.result("unsolvable")


def queue_successors(frontier, stats: SearchStats, key: tuple, state: State,
                     applicable: list[Operator], preferred: set[Operator]) -> None:
    """Lazy search's push: an entry ``(state, op)`` per applicable operator, all keyed by
    ``state``'s values, those through ``preferred`` operators also in the preferred queue."""
    entries = [(state, op) for op in applicable]
    frontier.push(key, entries, [entry for entry in entries if entry[1] in preferred])
    stats.generated += len(entries)
    stats.frontier(len(frontier))


def pop_new_state(task: Task, frontier, parents: dict) -> State | None:
    """Lazy search's pop: take ``(parent, op)`` entries off ``frontier`` until one leads to
    a state not in ``parents``, record how it was reached and return it; None once the
    frontier is empty."""
    while frontier:
        _, (parent, op) = frontier.pop()
        state = task.apply(op, parent)
        if state not in parents:
            parents[state] = (parent, op)
            return state
    return None


def lazy_greedy_best_first(task: Task, heuristic: Heuristic | None = None,
                           budget: Budget | None = None, boost: int = 1000) -> PlanResult:
    """Lazy greedy best-first search with preferred operators (deferred evaluation).

    The queue holds ``(parent, operator)`` pairs keyed by the parent's h: a successor state
    is not even built until its entry is popped. Then, if the state is new, it is tested for
    the goal, evaluated once (``heuristic.evaluate`` gives h and the preferred operators),
    and expanded. Successors through preferred operators also enter the preferred queue.
    Here *generated* counts queued entries and *expanded* counts evaluated, non-dead-end
    states. Without a heuristic, :class:`~sgkit.heuristics.base.GoalCount` is used.
    Complete on finite state spaces: ``"unsolvable"`` when the queue runs dry.
    """
    h, budget, stats, parents = greedy_start(task, heuristic, budget)
    if task.is_goal(task.init):
        return stats.result("solved", [])
    frontier = AlternatingOpenList(boost)
    best_h = inf
    state = task.init
    while True:
        # `state` is new and not a goal: evaluate it, then queue its successors.
        value, preferred_ops = h.evaluate(state)
        stats.evaluated += 1
        if value < inf:
            if value < best_h:
                best_h = value
                frontier.boost_preferred()
            if reason := budget.exceeded(stats.expanded):
                return stats.result(reason)
            stats.expanded += 1
            queue_successors(frontier, stats, (value,), state, list(task.applicable(state)),
                             set(preferred_ops))
        state = pop_new_state(task, frontier, parents)
        if state is None:
            return stats.result("unsolvable")
        if task.is_goal(state):
            return stats.result("solved", extract_plan(parents, state))
