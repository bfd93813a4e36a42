"""The delete relaxation: h_max, h_add (HSP) and h_FF (FF) with helpful actions (thesis 2.3).

**The relaxation.** Pretend that operators never delete anything. Then a fact, once true,
stays true, the set of true facts only grows, and no action ever hurts another: the
*relaxed task* is easy to reason about. Its cheapest plan, h+, never costs more than a real
plan (every real plan is also a relaxed plan), so h+ is an admissible estimate, but finding
it is NP-hard. The three heuristics here approximate h+ cheaply. Negative preconditions
and negative goals are dropped as well, and an operator with conditional effects becomes
one *pseudo-action* per effect, whose preconditions are the operator's plus the effect's
condition (Fast Downward's treatment). Pseudo-operators of disjunctive goals are ordinary
zero-cost actions, and so are axioms (derived predicates): ``pre -> {head}`` at cost 0,
their negative conditions dropped (``Task.relaxed_operators``).

**h_max and h_add** (Bonet & Geffner, "Planning as heuristic search", AIJ 2001; the HSP
heuristic of thesis ref. [19]) give every fact ``p`` a cost ``c(p)``: 0 if ``p`` is true in
the state, otherwise the cheapest way to add it,

    c(p) = min over actions a adding p of  cost(a) + C(pre(a)),

where the cost ``C`` of a set of facts is its **max** (h_max) or its **sum** (h_add), and
h(state) = C(goal). h_max is admissible: any plan must at some point achieve its most
expensive goal, and at that point it has paid at least for that goal's most expensive
precondition chain, so C never exceeds h+ <= h*. h_add pretends that the facts of a set
must be achieved independently; when two goals share a subgoal (both need the hand empty,
say) it pays for the subgoal twice. So it can overestimate, which makes it inadmissible,
but it sees every goal, not just the hardest one, and guides greedy search much better.

**h_FF** (Hoffmann & Nebel, "The FF planning system", JAIR 2001; thesis ref. [20]) repairs
the double counting by building an actual relaxed plan: starting from the goals, choose
for each open fact its *best supporter* (the achiever of least h_add cost), add it to the
plan and open its preconditions. Each action enters the plan once however many facts it
serves, so the value, the plan's cost, is that of a real relaxed plan: h_max <= h+ <= h_FF
<= h_add. The relaxed plan also names the *helpful actions* (Fast Downward's preferred
operators): the plan's operators applicable right now, the moves that make progress.

**Computing the costs.** The equations above are solved by fixed-point iteration, like
Bellman-Ford shortest paths: start with 0 for the facts of the state and infinity for the
rest, then repeatedly recompute every action's cost from its preconditions and every
fact's cost from its achievers until nothing changes. After round k a fact's cost is the
cheapest over support trees of depth <= k, so the rounds are the layers of the relaxed
planning graph (:func:`relaxed_planning_graph`) and there are few of them. Each round is a
handful of numpy operations over index arrays built once per task (:class:`RelaxedTask`),
so a state with 45,000 operators costs milliseconds rather than a Python loop over them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from itertools import chain

import numpy as np

from ..grounding.task import Operator, State, Task
from .base import Heuristic

Combine = Callable[..., np.ndarray]   # np.add or np.maximum, called as f(x, y, out=x)


def relaxed_effect(op: Operator, facts: set[int] | frozenset[int]) -> frozenset[int]:
    """What ``op`` adds when applied, ignoring deletes, where ``facts`` are true."""
    added = set(op.add)
    for effect in op.conditional:
        if effect.pre <= facts:
            added |= effect.add
    return frozenset(added)


def relaxed_planning_graph(task: Task, state: State) -> list[tuple[set[int], list[Operator]]]:
    """The relaxed planning graph from ``state``, layer by layer, for showing on small tasks.

    Layer k is (the facts first reached at layer k, the operators first applicable at layer
    k): layer 0 holds the state's facts, and the facts of layer k+1 are those the operators
    applicable so far add for the first time. The graph stops growing when a layer brings
    no new fact; a goal fact never reached is unreachable even with deletes ignored.
    Unit-cost h_max is the index of the first layer by which all goal facts are reached.
    """
    reached = set(state)
    new_facts = set(state)
    waiting = list(task.relaxed_operators)
    applicable: list[Operator] = []
    layers = []
    while True:
        first_applicable = [op for op in waiting if op.pre <= reached]
        waiting = [op for op in waiting if not op.pre <= reached]
        applicable += first_applicable
        layers.append((new_facts, first_applicable))
        added = set().union(*(relaxed_effect(op, reached) for op in applicable))
        new_facts = added - reached
        if not new_facts:
            return layers
        reached |= new_facts


class RelaxedTask:
    """The relaxed task as flat integer arrays, built once, and the cost fixed point.

    The relaxed task has one pseudo-action per (operator, effect): the operator's own adds,
    and each conditional effect separately. They are numbered by decreasing number of
    preconditions, so that the preconditions can be stored *by column*:
    ``pre_columns[j]`` holds the j-th precondition of every pseudo-action that has more
    than j of them, and those pseudo-actions are exactly the first ``len(pre_columns[j])``.
    Combining the precondition costs of all pseudo-actions is then one vectorised step per
    column (blocks world has at most 3) instead of a loop over tens of thousands of actions.

    The achievers go the other way, by fact: ``achievers`` lists pseudo-actions sorted by
    the fact they add (then by operator), and the achievers of fact f are
    ``achievers[achiever_offsets[f]:achiever_offsets[f + 1]]``, also kept as the array
    ``achievers_of[f]``. ``achieved`` are the facts with at least one achiever and
    ``achieved_starts`` where each one's run begins, the segments ``np.minimum.reduceat``
    takes the minimum over.

    The relaxed plan, unlike the costs, is built one fact at a time, and visits only a few
    dozen facts. For that walk each pseudo-action's preconditions are also kept as a tuple
    (``pre_rows``) and its operator as a plain int (``operator_index``): a Python loop
    reads these far faster than it can slice and index numpy arrays.
    """

    def __init__(self, task: Task) -> None:
        self.task = task
        self.n_facts = len(task.facts)
        # The pseudo-actions as plain Python lists (cheap to build for 45k operators).
        operator_of, pres, add_counts, add_facts = [], [], [], []
        operators = task.relaxed_operators        # real operators first, then the axioms
        for index, op in enumerate(operators):
            effects = [(op.pre, op.add)] + [(op.pre | e.pre, e.add) for e in op.conditional]
            for pre, add in effects:
                if add:
                    operator_of.append(index)
                    pres.append(tuple(pre))
                    add_counts.append(len(add))
                    add_facts += add
        counts = np.array([len(pre) for pre in pres], dtype=np.intp)
        order = np.argsort(-counts, kind="stable")     # new number i = old number order[i]
        renumber = np.empty_like(order)
        renumber[order] = np.arange(len(order))
        self.operator_of = np.array(operator_of, dtype=np.intp)[order]
        self.operator_cost = np.array([op.cost for op in operators], dtype=np.float64)
        self.action_cost = self.operator_cost[self.operator_of]
        # Column j: the j-th precondition of the pseudo-actions with more than j of them.
        pre_facts_array = np.fromiter(chain.from_iterable(pres), dtype=np.intp,
                                      count=int(counts.sum()))
        first_pre = (np.cumsum(counts) - counts)[order]
        self.pre_columns = [pre_facts_array[first_pre[:np.count_nonzero(counts > j)] + j]
                            for j in range(int(counts.max(initial=0)))]
        self.pre_rows = [pres[old] for old in order.tolist()]

        fact = np.array(add_facts, dtype=np.intp)
        action = renumber[np.repeat(np.arange(len(order)), add_counts)]
        by_fact = np.lexsort((action, self.operator_of[action], fact))
        self.achievers = action[by_fact]
        per_fact = np.bincount(fact, minlength=self.n_facts)
        self.achiever_offsets = np.concatenate(([0], np.cumsum(per_fact)))
        self.achieved = np.flatnonzero(per_fact)
        self.achieved_starts = self.achiever_offsets[self.achieved]
        self.achievers_of = np.split(self.achievers, self.achiever_offsets[1:-1])
        self.operator_index = self.operator_of.tolist()
        self.goal = np.array(sorted(task.goal), dtype=np.intp)

    @property
    def n_actions(self) -> int:
        return len(self.operator_of)

    def preconditions(self, action: int) -> list[int]:
        """The preconditions of one pseudo-action, in the order of its column entries."""
        return list(self.pre_rows[action])

    def action_level(self, action: int, level: np.ndarray) -> int:
        """The level of a pseudo-action: the highest level of its preconditions (0 if none)."""
        return int(max(map(level.__getitem__, self.pre_rows[action]), default=0))

    def over_preconditions(self, fact_values: np.ndarray, combine: Combine) -> np.ndarray:
        """Each pseudo-action's sum (``np.add``) or max (``np.maximum``) of ``fact_values``
        over its preconditions; 0 for an action without any."""
        result = np.zeros(self.n_actions, dtype=fact_values.dtype)
        for column in self.pre_columns:
            rows = result[:len(column)]          # a view: the actions with this column
            combine(rows, fact_values[column], out=rows)
        return result

    def fact_costs(self, state: State,
                   combine: Combine) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Solve the cost equations for ``state`` (``np.add``: h_add, ``np.maximum``: h_max).

        Returns (fact costs, fact levels, pseudo-action costs). A fact's *level* is the
        round in which it got its final cost (0 for the state's facts); its best supporter
        always has preconditions of lower level, which keeps relaxed plans free of cycles.
        """
        cost = np.full(self.n_facts, math.inf)
        cost[np.fromiter(state, dtype=np.intp, count=len(state))] = 0.0
        level = np.zeros(self.n_facts, dtype=np.intp)
        round_ = 0
        while True:
            round_ += 1
            action_cost = self.over_preconditions(cost, combine)
            action_cost += self.action_cost
            best = np.minimum.reduceat(action_cost[self.achievers], self.achieved_starts)
            improved = best < cost[self.achieved]
            if not improved.any():
                return cost, level, action_cost
            facts = self.achieved[improved]
            cost[facts] = best[improved]
            level[facts] = round_

    def best_supporter(self, fact: int, cost: np.ndarray, level: np.ndarray,
                       action_cost: np.ndarray) -> tuple[int, int]:
        """The achiever of ``fact`` that h_FF uses, and its level: of the achievers of least
        h_add cost, the first (in operator order) of lowest level.

        No cheapest achiever has a level below ``level[fact] - 1``: one that did would have
        given the fact its final cost a round earlier. So when the first cheapest achiever
        has that level, it is the answer, and only the rare other case compares them all.
        """
        achievers = self.achievers_of[fact]
        first = int(achievers[action_cost[achievers].argmin()])
        first_level = self.action_level(first, level)
        if first_level < level[fact]:
            return first, first_level
        cheapest = achievers[action_cost[achievers] == cost[fact]].tolist()
        return min(((a, self.action_level(a, level)) for a in cheapest), key=lambda p: p[1])

    def relaxed_plan(self, state: State) -> tuple[list[Operator], float]:
        """FF's relaxed plan from h_add best supporters, in a valid order, and its cost.

        The plan lists operators by the level of their pseudo-actions, so each one comes
        after the supporters of its preconditions. An operator whose different conditional
        effects are needed at different levels is listed once per level; its cost, like
        every operator's, counts once. An unreachable goal gives ([], inf).
        """
        cost, level, action_cost = self.fact_costs(state, np.add)
        if not np.isfinite(cost[self.goal]).all():
            return [], math.inf
        steps: set[tuple[int, int]] = set()      # (level, operator index) of each supporter
        done: set[int] = set(state)
        open_facts = self.goal.tolist()
        while open_facts:
            fact = open_facts.pop()
            if fact in done:
                continue
            done.add(fact)
            supporter, supporter_level = self.best_supporter(fact, cost, level, action_cost)
            steps.add((supporter_level, self.operator_index[supporter]))
            open_facts += self.pre_rows[supporter]
        real = self.task.operators                 # axioms are not part of the plan
        plan = [real[index] for _, index in sorted(steps) if index < len(real)]
        used = sorted({index for _, index in steps})
        return plan, float(self.operator_cost[used].sum())


class HMax(Heuristic):
    """h_max: the cost of the most expensive goal fact (Bonet & Geffner 2001). Admissible."""

    name = "max"
    admissible = True

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.relaxed = RelaxedTask(task)

    def __call__(self, state: State) -> float:
        cost, _, _ = self.relaxed.fact_costs(state, np.maximum)
        return float(cost[self.relaxed.goal].max(initial=0.0))


class HAdd(Heuristic):
    """h_add: the sum of the goal facts' costs, HSP's heuristic (Bonet & Geffner 2001)."""

    name = "add"

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.relaxed = RelaxedTask(task)

    def __call__(self, state: State) -> float:
        cost, _, _ = self.relaxed.fact_costs(state, np.add)
        return float(cost[self.relaxed.goal].sum())


class HFF(Heuristic):
    """h_FF: the cost of a relaxed plan, with its helpful actions (Hoffmann & Nebel 2001)."""

    name = "ff"

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.relaxed = RelaxedTask(task)

    def relaxed_plan(self, state: State) -> list[Operator]:
        """The relaxed plan h_FF counts: applied in order, ignoring deletes, it reaches the
        goal from ``state`` (empty if the goal is unreachable or already true)."""
        return self.relaxed.relaxed_plan(state)[0]

    def __call__(self, state: State) -> float:
        return self.relaxed.relaxed_plan(state)[1]

    def evaluate(self, state: State) -> tuple[float, list[Operator]]:
        """h_FF and the helpful actions: the relaxed plan's operators applicable in ``state``,
        in plan order."""
        plan, value = self.relaxed.relaxed_plan(state)
        return value, list(dict.fromkeys(op for op in plan if op.applicable(state)))
