"""Regression: planning backward from the goal over partial states (thesis 2.4.2b, 3.2.3).

Progression (every other search here) walks forward from the initial state through full
states. Regression walks backward from the goal through *partial states*, sets of
conditions ``(true, false)``: facts that must hold and facts that must not. A partial
state stands for every state satisfying it; the goal is the first one.

Regressing a partial state ``P`` through an operator ``o`` asks: what must hold *before*
``o`` so that ``P`` holds after it? ``o`` is

* *relevant* if it achieves part of ``P``: it adds a fact of ``true`` or deletes one of
  ``false``; and
* *consistent* if it destroys no part of ``P``: it deletes no fact of ``true`` and adds
  no fact of ``false``.

Then the regressed partial state is ``(true - add) | pre`` and ``(false - delete) | neg_pre``:
what ``o`` achieves is no longer required, its preconditions now are. Regression stops at
a partial state the initial state satisfies; the operators, in the order they were
regressed *reversed*, form a plan executable forward from the initial state.

Only *unconditional* effects count as achieving anything. An operator with conditional
effects may still be used, but only if none of those effects could destroy part of ``P``
had it fired, so the regression stays sound without reasoning about which ones fire.

HSPr (Bonet & Geffner 2001) made regression fast with one observation: its heuristic
needs the cost of reaching each fact *from the initial state*, and the initial state never
changes during a backward search, so those costs can be computed once, before search, and
a partial state's estimate is then just a sum (h_add) or a maximum (h_max) of looked-up
numbers (thesis 2.3: "6-7 times faster node expansion"). :class:`FactCosts` computes that
table with a Dijkstra-like sweep over facts (Knuth's generalisation to AND-OR graphs).
The price, as thesis 2.3 notes, is *spurious* partial states: backward search happily
builds conditions no reachable state satisfies (holding two blocks at once), which forward
search never meets. Facts that must be false are not estimated (they count 0).

Thesis 3.2.3 uses the trajectory of partial states to label *important objects* (those
named by facts on it); :class:`RegressionResult` therefore keeps the trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from heapq import heappop, heappush
from itertools import count
from math import inf

from ..grounding.task import Operator, Task
from .common import SearchStats
from .result import Budget, PlanResult

PartialState = tuple[frozenset[int], frozenset[int]]  # (facts true, facts false)


@dataclass
class RegressionResult(PlanResult):
    """A :class:`PlanResult` whose ``plan`` runs forward from the initial state, plus the
    trajectory of partial states from the goal back to one satisfied by the initial state:
    ``trajectory[i + 1]`` is ``trajectory[i]`` regressed through ``plan[-(i + 1)]``.
    ``trajectory`` holds the facts required true; ``trajectory_neg`` those required false.
    """

    trajectory: list[frozenset[int]] = field(default_factory=list)
    trajectory_neg: list[frozenset[int]] = field(default_factory=list)


def regress(partial: PartialState, op: Operator) -> PartialState | None:
    """``partial`` regressed through ``op``; None if ``op`` is irrelevant, inconsistent, or
    the result contradicts itself (a fact required both true and false)."""
    true, false = partial
    removes = op.delete - op.add            # a fact both added and deleted ends up true
    if true & removes or false & op.add:
        return None                         # op would destroy part of the subgoal
    if true.isdisjoint(op.add) and false.isdisjoint(removes):
        return None                         # op achieves nothing the subgoal asks for
    for effect in op.conditional:
        if true & (effect.delete - op.add) or false & effect.add:
            return None                     # a conditional effect might destroy part of it
    new_true = (true - op.add) | op.pre
    new_false = (false - removes) | op.neg_pre
    if not new_true.isdisjoint(new_false):
        return None
    return new_true, new_false


class FactCosts:
    """HSPr's heuristic: each fact's relaxed cost from the initial state, computed once.

    ``kind="add"`` sums the costs of an operator's preconditions (h_add: informative, not
    admissible); ``kind="max"`` takes their maximum (h_max: admissible, weaker). Relaxation
    ignores deletes and negative preconditions; only unconditional adds count, matching
    what regression can use. ``costs(facts)`` estimates a partial state (inf: unreachable).
    """

    def __init__(self, task: Task, kind: str = "add") -> None:
        if kind not in ("add", "max"):
            raise ValueError(f"unknown fact cost '{kind}': choose 'add' or 'max'")
        self.additive = kind == "add"
        self.cost = self._sweep(task)

    def _sweep(self, task: Task) -> list[float]:
        """Dijkstra over facts: a fact is settled in order of cost; an operator fires once
        its last precondition is settled, offering ``op.cost + combine(pre costs)``."""
        cost = [inf] * len(task.facts)
        waiting = [len(op.pre) for op in task.operators]
        users: dict[int, list[int]] = {}
        for index, op in enumerate(task.operators):
            for fact in op.pre:
                users.setdefault(fact, []).append(index)
        queue = [(0.0, fact) for fact in sorted(task.init)]
        for fact in task.init:
            cost[fact] = 0.0
        settled = set()

        def fire(op: Operator) -> None:
            pre_costs = [cost[fact] for fact in op.pre]
            value = op.cost + (sum(pre_costs) if self.additive else max(pre_costs, default=0.0))
            for fact in op.add:
                if value < cost[fact]:
                    cost[fact] = value
                    heappush(queue, (value, fact))

        for op in task.operators:
            if not op.pre:
                fire(op)
        while queue:
            _, fact = heappop(queue)
            if fact in settled:
                continue
            settled.add(fact)
            for index in users.get(fact, ()):
                waiting[index] -= 1
                if waiting[index] == 0:
                    fire(task.operators[index])
        return cost

    def __call__(self, facts: frozenset[int]) -> float:
        if self.additive:
            return sum(self.cost[fact] for fact in facts)
        return max((self.cost[fact] for fact in facts), default=0.0)


def regression_plan(task: Task, budget: Budget | None = None, fact_costs: str = "add",
                    greedy: bool = True) -> RegressionResult:
    """Best-first regression from the goal, HSPr-style.

    ``greedy=True`` orders partial states by their estimate h alone (greedy best-first:
    fast, no cost guarantee); ``greedy=False`` by ``g + h`` (A*), where ``g`` is the cost
    of the operators regressed so far: with ``fact_costs="max"`` (admissible and
    consistent) the plan is optimal. Exact duplicates are detected; subsumed partial states
    (supersets of ones already seen) are not, for simplicity. Complete: ``"unsolvable"``
    once every reachable partial state has been expanded.
    """
    budget = budget or Budget()
    stats = SearchStats()
    h = FactCosts(task, fact_costs)
    achievers: dict[int, list[Operator]] = {}   # fact -> operators adding it
    removers: dict[int, list[Operator]] = {}    # fact -> operators making it false
    for op in task.operators:
        for fact in op.add:
            achievers.setdefault(fact, []).append(op)
        for fact in op.delete - op.add:
            removers.setdefault(fact, []).append(op)

    goal: PartialState = (task.goal, task.goal_neg)
    h_goal = h(task.goal)
    stats.evaluated += 1
    if h_goal == inf:
        return _result(stats, "unsolvable")
    parents: dict[PartialState, tuple[PartialState, Operator] | None] = {goal: None}
    best_g = {goal: 0.0}
    tie = count()
    frontier = [(h_goal, h_goal, next(tie), 0.0, goal)]   # (key, h, tie, g, partial state)
    while frontier:
        _, _, _, g, partial = heappop(frontier)
        if g > best_g[partial]:
            continue                        # stale: reached more cheaply since
        true, false = partial
        if true <= task.init and task.init.isdisjoint(false):
            return _result(stats, "solved", parents, partial)
        if reason := budget.exceeded(stats.expanded):
            return _result(stats, reason)
        stats.expanded += 1
        for op in _relevant(partial, achievers, removers):
            child = regress(partial, op)
            if child is None:
                continue
            stats.generated += 1
            child_g = g + op.cost
            if child_g >= best_g.get(child, inf):
                continue
            child_h = h(child[0])
            stats.evaluated += 1
            if child_h == inf:
                continue                    # needs a fact unreachable from the initial state
            best_g[child] = child_g
            parents[child] = (partial, op)
            heappush(frontier, (child_h if greedy else child_g + child_h, child_h, next(tie),
                                child_g, child))
        stats.frontier(len(frontier))
    return _result(stats, "unsolvable")


def _relevant(partial: PartialState, achievers: dict[int, list[Operator]],
              removers: dict[int, list[Operator]]) -> list[Operator]:
    """Operators adding a required fact or removing a forbidden one, each once, in a fixed
    order (candidates for :func:`regress`, which makes the final check)."""
    true, false = partial
    seen, candidates = set(), []
    for index, facts in ((achievers, true), (removers, false)):
        for fact in sorted(facts):
            for op in index.get(fact, ()):
                if op not in seen:
                    seen.add(op)
                    candidates.append(op)
    return candidates


def _result(stats: SearchStats, reason: str,
            parents: dict[PartialState, tuple[PartialState, Operator] | None] | None = None,
            partial: PartialState | None = None) -> RegressionResult:
    """Package the outcome; when solved, walk the parents from ``partial`` to the goal."""
    if reason != "solved":
        return RegressionResult(**vars(stats.result(reason)))
    # Walking from the partial state the initial state satisfies towards the goal visits
    # the operators in forward order and the trajectory in reverse.
    plan, states = [], [partial]
    step = parents[partial]
    while step is not None:
        partial, op = step
        plan.append(op)
        states.append(partial)
        step = parents[partial]
    states.reverse()
    return RegressionResult(**vars(stats.result("solved", plan)),
                            trajectory=[true for true, _ in states],
                            trajectory_neg=[false for _, false in states])
