"""Mutex groups and the finite-domain (SAS+) view of a ground task (thesis 2.3).

A ground task describes a state by thousands of true/false facts, but many facts come in
families of which at most one can be true: a block is on exactly one of the other blocks,
on the table, or in the hand. Such a set is a *mutex group*, and it is really one
*multi-valued variable* ("where is b1?") in disguise. Heuristics of Fast Downward's
causal-graph family, such as h_CEA (``sgkit.heuristics.cea``), reason about how a variable
moves from value to value, so they need this finite-domain view (Helmert 2009, "Concise
finite-domain representations for PDDL planning tasks", which finds the groups on the lifted
task; sgkit finds them on the ground task, as explained below).

Finding groups: candidates and the balance test
-----------------------------------------------
A *candidate* is a small pattern over predicates, read off the fact names:

* ``{(on, 0), (ontable, 0), (holding, 0)}`` stands, for every object X, for the group of
  facts with X as argument 0 of ``on``, ``ontable`` or ``holding``: ``(on X *)``,
  ``(ontable X)``, ``(holding X)``. The object X is the group's *key*.
* ``{(handempty, None), (holding, None)}`` (no argument position) is one group: all
  ``handempty`` and ``holding`` facts together.

A candidate is *verified* by an inductive argument, the **balance test**, on every ground
operator at once. If at most one fact of each group is true initially, and every operator
that makes a fact of a group true also deletes a fact of the same group that its
precondition requires (so that fact was the group's one true fact), and adds at most one
fact of the group, then no operator can ever raise a group's count above one: the groups
are mutex in every reachable state, by induction over plans.

Candidates start as single (predicate, position) pairs and grow when they fail: if an
operator adds ``(on X Y)`` without deleting a fact of X's group, the facts about X it does
delete (here ``(holding X)``) are the missing members, so the candidate extended with their
(predicate, position) is tried next. This is the refinement step of Helmert's invariant
synthesis, applied to ground operators; verification is a few NumPy operations over arrays
of (operator, fact) pairs, so a 150-block task (23k facts, 45k operators) takes a fraction
of a second.

From groups to variables
------------------------
Groups overlap (``(holding b1)`` is in "where is b1" and in "what is in the hand"), so a
greedy cover picks the group with the most uncovered facts, removes its facts from the
others and repeats; facts left over become binary variables. Each variable's values are its
facts plus an implicit last value *none of these* (index ``len(variables[v])``), which
``has_none`` says can really occur. A fact that some precondition or goal requires to be
*false* gets its own binary variable, so that "false" is a value a heuristic can aim for.
"""

from __future__ import annotations

import dataclasses
import heapq
from collections import deque
from dataclasses import dataclass
from functools import cached_property
from itertools import chain
from operator import attrgetter
from typing import Callable

import numpy as np

from .task import Operator, State, Task

Candidate = frozenset  # frozenset[tuple[str, int | None]]: (predicate, key position or None)

MAX_CANDIDATE_SIZE = 6          # predicates in one candidate; real invariants are small
MAX_CANDIDATES_TESTED = 400     # a safety net for unusual domains


def split_fact(name: str) -> tuple[str, tuple[str, ...]]:
    """``"(on b1 b2)"`` -> ``("on", ("b1", "b2"))``."""
    parts = name.strip("()").split()
    return parts[0], tuple(parts[1:])


def _pairs(operators: list[Operator], facts_of: Callable[[Operator], frozenset[int]]
           ) -> tuple[np.ndarray, np.ndarray]:
    """Every (operator index, fact) with the fact in ``facts_of(operator)``, as two arrays."""
    sets = [facts_of(op) for op in operators]
    sizes = np.fromiter(map(len, sets), dtype=np.int64, count=len(sets))
    facts = np.fromiter(chain.from_iterable(sets), dtype=np.int64, count=int(sizes.sum()))
    return np.repeat(np.arange(len(sets), dtype=np.int64), sizes), facts


def _member(values: np.ndarray, pool: np.ndarray) -> np.ndarray:
    """Which ``values`` occur in the sorted array ``pool``: set membership, vectorised."""
    if len(pool) == 0:
        return np.zeros(len(values), dtype=bool)
    position = np.searchsorted(pool, values).clip(max=len(pool) - 1)
    return pool[position] == values


class _BalancePairs:
    """The (operator, fact) pairs the balance test looks at, split by the fact's predicate.

    ``adds``: the facts an operator may make true. Conditional adds are included; an add of
    a fact the precondition already requires (and the operator does not delete) changes
    nothing and is left out. ``deletes``: the facts an operator deletes unconditionally and
    requires, the deletes that can balance an add.
    """

    def __init__(self, task: Task, predicate_of: np.ndarray) -> None:
        width = len(task.facts)
        ops = task.operators
        pre_op, pre_fact = _pairs(ops, attrgetter("pre"))
        pre = np.sort(pre_op * width + pre_fact)
        del_op, del_fact = _pairs(ops, attrgetter("delete"))
        deleted = np.sort(del_op * width + del_fact)
        add_op, add_fact = _pairs(ops, attrgetter("add"))
        codes = add_op * width + add_fact
        changes = ~_member(codes, pre) | _member(codes, deleted)
        add_op, add_fact = add_op[changes], add_fact[changes]
        conditional = [(j, f) for j, op in enumerate(ops) for effect in op.conditional
                       for f in effect.add if f not in op.pre or f in op.delete]
        if conditional:
            extra = np.array(conditional, dtype=np.int64)
            add_op = np.concatenate([add_op, extra[:, 0]])
            add_fact = np.concatenate([add_fact, extra[:, 1]])
        required = _member(del_op * width + del_fact, pre)
        self.adds = _by_predicate(add_op, add_fact, predicate_of)
        self.deletes = _by_predicate(del_op[required], del_fact[required], predicate_of)


def _by_predicate(ops: np.ndarray, facts: np.ndarray, predicate_of: np.ndarray
                  ) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    predicates = predicate_of[facts]
    return {int(p): (ops[predicates == p], facts[predicates == p]) for p in np.unique(predicates)}


class MutexFinder:
    """Proposes candidates from the fact names and keeps those passing the balance test."""

    def __init__(self, task: Task) -> None:
        self.task = task
        names = [split_fact(f) for f in task.facts]
        self.objects = sorted({a for _, args in names for a in args})
        object_id = {o: i for i, o in enumerate(self.objects)}
        arity = max((len(args) for _, args in names), default=0)
        self.args = np.array([[object_id[a] for a in args] + [-1] * (arity - len(args))
                              for _, args in names], dtype=np.int64).reshape(len(names), arity)
        self.predicate_of = [p for p, _ in names]
        self.predicate_id = {p: i for i, p in enumerate(sorted(set(self.predicate_of)))}
        predicate_ids = np.array([self.predicate_id[p] for p in self.predicate_of], dtype=np.int64)
        self.facts_of = {p: np.flatnonzero(predicate_ids == i) for p, i in self.predicate_id.items()}
        self.arity = {p: len(names[facts[0]][1]) for p, facts in self.facts_of.items()}
        self.init = np.array(sorted(task.init), dtype=np.int64)
        self.pairs = _BalancePairs(task, predicate_ids)
        self.tested = 0

    def keys(self, candidate: Candidate) -> np.ndarray:
        """Each fact's group key under ``candidate``: an object id, 0 if unkeyed, else -1."""
        key = np.full(len(self.task.facts), -1, dtype=np.int64)
        for predicate, position in candidate:
            facts = self.facts_of[predicate]
            key[facts] = 0 if position is None else self.args[facts, position]
        return key

    def test(self, candidate: Candidate) -> tuple[bool, tuple[int, int] | None]:
        """The balance test: (verified, an unbalanced (operator, key) to refine on, if any)."""
        self.tested += 1
        key = self.keys(candidate)
        init_keys = key[self.init]
        if np.any(np.bincount(init_keys[init_keys >= 0], minlength=1) > 1):
            return False, None                   # two facts of a group true initially
        width = len(self.objects) + 1            # an (operator, key) pair as one integer
        adds = np.sort(self._codes(self.pairs.adds, candidate, key, width))
        if np.any(adds[1:] == adds[:-1]):
            return False, None                   # an operator adds two facts of a group
        deletes = np.sort(self._codes(self.pairs.deletes, candidate, key, width))
        unbalanced = adds[~_member(adds, deletes)]
        if len(unbalanced) == 0:
            return True, None
        return False, (int(unbalanced[0] // width), int(unbalanced[0] % width))

    def _codes(self, pairs, candidate: Candidate, key: np.ndarray, width: int) -> np.ndarray:
        """``operator * width + key`` for the (operator, fact) pairs of the candidate's facts."""
        parts = [pairs[self.predicate_id[p]] for p, _ in candidate
                 if self.predicate_id[p] in pairs]
        if not parts:
            return np.empty(0, dtype=np.int64)
        ops = np.concatenate([o for o, _ in parts])
        facts = np.concatenate([f for _, f in parts])
        return ops * width + key[facts]

    def refinements(self, candidate: Candidate, op_index: int, key: int) -> list[Candidate]:
        """Candidates extended by a fact the unbalanced operator deletes about the same key."""
        op = self.task.operators[op_index]
        used = {p for p, _ in candidate}
        keyed = next(iter(candidate))[1] is not None
        result = []
        for fact in sorted(op.delete & op.pre):
            predicate = self.predicate_of[fact]
            if predicate in used:
                continue
            if not keyed:
                result.append(candidate | {(predicate, None)})
                continue
            for position in range(self.arity[predicate]):
                if self.args[fact, position] == key:
                    result.append(candidate | {(predicate, position)})
        return result

    def invariants(self) -> list[Candidate]:
        """All verified candidates, found breadth-first from single (predicate, position)."""
        queue: deque[Candidate] = deque()
        for predicate in sorted(self.facts_of):
            queue.append(frozenset({(predicate, None)}))
            queue.extend(frozenset({(predicate, k)}) for k in range(self.arity[predicate]))
        seen, verified = set(queue), []
        while queue and self.tested < MAX_CANDIDATES_TESTED:
            candidate = queue.popleft()
            ok, unbalanced = self.test(candidate)
            if ok:
                verified.append(candidate)
            elif unbalanced is not None and len(candidate) < MAX_CANDIDATE_SIZE:
                for refined in self.refinements(candidate, *unbalanced):
                    if refined not in seen:
                        seen.add(refined)
                        queue.append(refined)
        return verified

    def groups(self) -> list[tuple[int, ...]]:
        """The mutex groups (two or more facts) of all verified candidates, without repeats."""
        result: dict[tuple[int, ...], None] = {}
        for candidate in self.invariants():
            key = self.keys(candidate)
            facts = np.flatnonzero(key >= 0)
            order = facts[np.argsort(key[facts], kind="stable")]
            bounds = np.flatnonzero(np.diff(key[order])) + 1
            for group in np.split(order, bounds):
                if len(group) > 1:
                    result.setdefault(tuple(sorted(group.tolist())), None)
        return list(result)


def mutex_groups(task: Task) -> list[tuple[int, ...]]:
    """Sets of facts (as sorted tuples of fact ids) of which at most one is ever true.

    Derived facts are left out: the balance test reasons about operator effects, and no
    operator changes a derived fact (the axioms do)."""
    groups = MutexFinder(task).groups()
    if not task.derived:
        return groups
    kept = (tuple(f for f in group if f not in task.derived) for group in groups)
    return [group for group in kept if len(group) > 1]


@dataclass
class FiniteDomainTask:
    """A ground task seen through multi-valued variables.

    ``variables[v]`` lists the facts that are variable v's values; value
    ``len(variables[v])`` is *none of these*. Every fact is the value of exactly one
    variable: ``variable_of[fact]`` and ``value_of[fact]`` locate it. ``has_none[v]`` is
    False when the invariants prove that exactly one of v's facts is always true.
    """

    task: Task
    variables: list[list[int]]
    variable_of: list[int]
    value_of: list[int]
    has_none: list[bool]
    groups: list[tuple[int, ...]]           # all verified mutex groups, before the cover

    def none(self, variable: int) -> int:
        """The index of variable's *none of these* value."""
        return len(self.variables[variable])

    @cached_property
    def _all_none(self) -> list[int]:
        return [len(values) for values in self.variables]

    def values(self, state: State) -> tuple[int, ...]:
        """The state as one value per variable (the facts true in it, variable by variable)."""
        result = self._all_none[:]
        variable_of, value_of = self.variable_of, self.value_of
        for fact in state:
            result[variable_of[fact]] = value_of[fact]
        return tuple(result)

    def fact(self, variable: int, value: int) -> int | None:
        """The fact that is ``variable``'s ``value``, or None for *none of these*."""
        facts = self.variables[variable]
        return facts[value] if value < len(facts) else None

    def describe(self, variable: int) -> list[str]:
        """A variable's values by name, for notebooks."""
        names = [self.task.facts[f] for f in self.variables[variable]]
        return names + (["<none of these>"] if self.has_none[variable] else [])


def finite_domain(task: Task) -> FiniteDomainTask:
    """The finite-domain view of ``task``: mutex groups, greedy cover, binary leftovers."""
    groups = mutex_groups(task)
    negative = set(task.goal_neg) | task.derived     # derived facts: binary variables
    for op in task.operators:
        negative |= op.neg_pre
        for effect in op.conditional:
            negative |= effect.neg_pre
    variables = _greedy_cover(groups, excluded=negative)
    covered = {f for facts in variables for f in facts}
    variables += [[f] for f in range(len(task.facts)) if f not in covered]
    variable_of = [0] * len(task.facts)
    value_of = [0] * len(task.facts)
    for v, facts in enumerate(variables):
        for d, f in enumerate(facts):
            variable_of[f], value_of[f] = v, d
    return FiniteDomainTask(task, variables, variable_of, value_of,
                            _has_none(task, variables, variable_of), groups)


def _greedy_cover(groups: list[tuple[int, ...]], excluded: set[int]) -> list[list[int]]:
    """Greedily pick the group with the most not-yet-covered facts (two or more), repeatedly.

    A lazy priority queue: a group's stored size is only an upper bound once other groups
    took some of its facts, so it is recomputed when it reaches the top.
    """
    covered = set(excluded)
    heap = [(-len(g), i) for i, g in enumerate(groups)]
    heapq.heapify(heap)
    chosen = []
    while heap:
        size, i = heapq.heappop(heap)
        remaining = [f for f in groups[i] if f not in covered]
        if len(remaining) < 2:
            continue
        if len(remaining) < -size and heap and len(remaining) < -heap[0][0]:
            heapq.heappush(heap, (-len(remaining), i))
            continue
        chosen.append(remaining)
        covered.update(remaining)
    return chosen


def _has_none(task: Task, variables: list[list[int]], variable_of: list[int]) -> list[bool]:
    """Whether each variable can be *none of these*: none of its facts is true initially,
    or an operator may delete one of its facts without adding another."""
    var = np.array(variable_of, dtype=np.int64)
    width = len(variables)
    add_op, add_fact = _pairs(task.operators, attrgetter("add"))
    adds = np.sort(add_op * width + var[add_fact])
    del_op, del_fact = _pairs(task.operators, attrgetter("delete"))
    deletes = del_op * width + var[del_fact]
    emptied = deletes[~_member(deletes, adds)] % width
    conditional = [variable_of[f] for op in task.operators for effect in op.conditional
                   for f in effect.delete]
    result = np.ones(width, dtype=bool)
    result[var[sorted(task.init)]] = False
    result[emptied] = True
    result[conditional] = True
    result[var[sorted(task.derived)]] = True        # the axioms may stop deriving them
    return result.tolist()


class Mutexes:
    """Which facts can never be true together, for pruning what no reachable state has:
    regression's spurious partial states (:mod:`sgkit.search.regression`) and operators
    whose preconditions clash (:func:`without_mutex_preconditions`).

    Built from the task's mutex groups. A fact's *partners* (the facts sharing a group with
    it) are collected the first time the fact is asked about: regression only asks about
    the few facts each regression step adds to a partial state, while a table for all
    facts of a 150-block task would hold millions of pairs.
    """

    def __init__(self, task: Task) -> None:
        self.groups = [frozenset(group) for group in mutex_groups(task)]
        self.groups_of: dict[int, list[int]] = {}         # per fact: its groups' indices
        for index, group in enumerate(self.groups):
            for fact in group:
                self.groups_of.setdefault(fact, []).append(index)
        self._partners: dict[int, frozenset[int]] = {}

    def partners(self, fact: int) -> frozenset[int]:
        """The facts mutex with ``fact``."""
        found = self._partners.get(fact)
        if found is None:
            found = frozenset().union(*(self.groups[i] for i in self.groups_of.get(fact, ())))
            found -= {fact}
            self._partners[fact] = found
        return found

    def clash(self, facts: frozenset[int], among: frozenset[int] | None = None) -> bool:
        """Whether two of ``facts`` are mutex. With ``among``, only pairs with one fact of
        ``among`` are checked (the rest are known to be compatible). Without it, two facts
        clash when they share a group, which takes no partner sets."""
        if among is not None:
            return any(not self.partners(fact).isdisjoint(facts) for fact in among)
        seen: set[int] = set()
        for fact in facts:
            groups = self.groups_of.get(fact, ())
            if not seen.isdisjoint(groups):
                return True
            seen.update(groups)
        return False


def without_mutex_preconditions(task: Task) -> Task:
    """``task`` without the operators whose precondition asks for two facts of one mutex
    group. No reachable state has both, so such an operator is never applicable and plans
    are unchanged; but the delete relaxation, which sees each fact alone, would use it.
    In Barman, ``(fill-shot shot1 ingredient1 left left dispenser1)`` asks for the left
    hand to hold the shot *and* be empty: 258 of the 1648 ground operators are of that
    kind, and relaxed plans built from them never need the second hand. Fast Downward's
    translator drops them as well (its 1390 operators are the other 1390)."""
    mutexes = Mutexes(task)
    kept = [op for op in task.operators if not mutexes.clash(op.pre)]
    if len(kept) == len(task.operators):
        return task
    return dataclasses.replace(task, operators=kept)
