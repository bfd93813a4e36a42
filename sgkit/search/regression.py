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

A *conditional* effect ``(when c e)`` fires only where ``c`` holds, so regression has to
decide whether it fires (:func:`regress`). An effect that would destroy part of ``P``
must not fire: its condition is required false, which a partial state can say only for a
one-literal condition (ALFWorld's ``toggle``: ``(when (isOn ?o) (not (isOn ?o)))``); for a
longer one the operator is not used. An effect that achieves part of ``P`` is made to
fire: its condition joins the preconditions. Requiring *every* achieving effect at once
keeps one regressed state per operator, and sound, but may miss plans that need only some
of them; so on tasks with conditional effects regression is not complete, and an
exhausted search reports ``"failed"`` rather than claiming ``"unsolvable"``.

HSPr (Bonet & Geffner 2001) made regression fast with one observation: its heuristic
needs the cost of reaching each fact *from the initial state*, and the initial state never
changes during a backward search, so those costs can be computed once, before search, and
a partial state's estimate is then just a sum (h_add) or a maximum (h_max) of looked-up
numbers (thesis 2.3: "6-7 times faster node expansion"). :class:`FactCosts` takes that
table from the cost equations h_add and h_max solve (:mod:`sgkit.heuristics.relaxation`).
The price, as thesis 2.3 notes, is *spurious* partial states: backward search happily
builds conditions no reachable state satisfies (holding two blocks at once), which forward
search never meets. Their estimates look cheap, so without a filter the search drowns in
them (a 5-block problem is not solved in seconds). HSPr's remedy, used here, is to discard
every partial state requiring two facts of one *mutex group* (:mod:`sgkit.grounding.mutexes`,
:class:`Mutexes`): no reachable state satisfies it, nor anything regressed from it.
Facts that must be false are not estimated (they count 0).

Thesis 3.2.3 uses the trajectory of partial states to label *important objects* (those
named by facts on it); :class:`RegressionResult` therefore keeps the trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from heapq import heappop, heappush
from itertools import count
from math import inf

from ..grounding.task import ConditionalEffect, Operator, Task
from ..heuristics.relaxation import Propagation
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
    the result contradicts itself (a fact required both true and false).

    Without conditional effects: ``((true - add) | pre, (false - delete) | neg_pre)``. A
    conditional effect that achieves part of ``partial`` is required to fire (its condition
    is added); one that would destroy part of it is required not to (see the module
    docstring); the others are irrelevant.
    """
    true, false = partial
    removes = op.delete - op.add            # a fact both added and deleted ends up true
    if true & removes or false & op.add:
        return None                         # op would destroy part of the subgoal
    achieved_true, achieved_false = true & op.add, false & removes
    needed_true, needed_false = op.pre, op.neg_pre
    must_not_fire = []
    for effect in op.conditional:
        deletes = effect.delete - op.add
        if true & deletes or false & effect.add:
            must_not_fire.append(effect)
        elif true & effect.add or false & deletes:
            achieved_true |= true & effect.add
            achieved_false |= false & deletes
            needed_true |= effect.pre
            needed_false |= effect.neg_pre
    if not achieved_true and not achieved_false:
        return None                         # op achieves nothing the subgoal asks for
    new_true = (true - achieved_true) | needed_true
    new_false = (false - achieved_false) | needed_false
    for effect in sorted(must_not_fire, key=_condition_size):
        if effect.pre & new_false or effect.neg_pre & new_true:
            continue                        # its condition is already required false
        if _condition_size(effect) != 1:
            return None                     # "not (a and b)" is no partial state
        new_false |= effect.pre
        new_true |= effect.neg_pre
    if not new_true.isdisjoint(new_false):
        return None
    return new_true, new_false


def _condition_size(effect: ConditionalEffect) -> int:
    return len(effect.pre) + len(effect.neg_pre)


class FactCosts:
    """HSPr's heuristic: each fact's relaxed cost from the initial state, computed once.

    ``kind="add"`` sums the costs of an operator's preconditions (h_add: informative, not
    admissible); ``kind="max"`` takes their maximum (h_max: admissible, weaker). The costs
    are the heuristics package's, solved once from the initial state
    (:meth:`sgkit.heuristics.relaxation.Propagation.fact_costs`, what h_add and h_max
    solve in every state of a forward search); only the way a partial state is scored
    differs. ``h(facts)`` estimates a partial state (inf: unreachable).
    """

    def __init__(self, task: Task, kind: str = "add") -> None:
        if kind not in ("add", "max"):
            raise ValueError(f"unknown fact cost '{kind}': choose 'add' or 'max'")
        self.additive = kind == "add"
        cost, _, _ = Propagation(task).fact_costs(task.init, self.additive)
        self.cost: list[float] = cost.tolist()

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
    (supersets of ones already seen) are not, for simplicity. Partial states requiring two
    mutex facts are pruned (:class:`Mutexes`), which loses no plan. Tasks with derived
    predicates (axioms) are not handled: ``"failed"`` at once. Complete on tasks
    without conditional effects: ``"unsolvable"`` once every partial state has been
    expanded (with conditional effects, ``"failed"``: see the module docstring).
    """
    budget = budget or Budget()
    stats = SearchStats()
    if task.axioms:            # derived facts have no achievers to regress through
        return _result(stats, "failed")
    h = FactCosts(task, fact_costs)
    from ..grounding.mutexes import Mutexes   # here: it imports numpy (see search.lama)

    mutexes = Mutexes(task)
    achievers: dict[int, list[Operator]] = {}   # fact -> operators (maybe) adding it
    removers: dict[int, list[Operator]] = {}    # fact -> operators (maybe) making it false
    for op in task.operators:
        adds, deletes = set(op.add), op.delete - op.add
        for effect in op.conditional:
            adds |= effect.add
            deletes |= effect.delete - op.add
        for fact in sorted(adds):
            achievers.setdefault(fact, []).append(op)
        for fact in sorted(deletes):
            removers.setdefault(fact, []).append(op)
    exhausted = "failed" if any(op.conditional for op in task.operators) else "unsolvable"

    goal: PartialState = (task.goal, task.goal_neg)
    h_goal = h(task.goal)
    stats.evaluated += 1
    if h_goal == inf or mutexes.clash(task.goal):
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
            if child is None or mutexes.clash(child[0], child[0] - partial[0]):
                continue                    # irrelevant, inconsistent or spurious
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
    return _result(stats, exhausted)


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
