"""The ground task: the search space every planner in sgkit walks (thesis 2.1.1).

Grounding turns the lifted (P, A, T, O, I, G) into a *propositional* task: every fact is an
integer, a state is the frozenset of the facts true in it, and every operator lists the
facts it needs, adds and deletes. Sets of small integers make the two operations search
does millions of times cheap and obvious:

* ``op.applicable(state)`` is ``op.pre <= state and state.isdisjoint(op.neg_pre)``;
* ``op.apply(state)`` is ``(state - op.delete) | op.add`` (plus conditional effects).

Derived predicates (PDDL 2.2) add *axioms*: a derived fact is true exactly when some axiom
for it fires, in the least fixed point computed layer by layer (``not`` read as failure to
derive a fact of a lower layer). Every state search sees is *closed* under the axioms:
:meth:`Task.close` recomputes the derived facts from the others, and
:meth:`Task.successors` and :meth:`Task.apply` close every successor.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Iterator

from .successors import SuccessorGenerator

State = frozenset  # frozenset[int]: the ids of the facts that are true


@dataclass(frozen=True)
class ConditionalEffect:
    """``(when condition effect)`` grounded: fires when ``pre`` hold and ``neg_pre`` do not."""

    pre: frozenset[int]
    neg_pre: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]


@dataclass(frozen=True)
class Axiom:
    """A ground derived-predicate rule: ``head`` holds if ``pre`` hold and ``neg_pre`` do not.

    ``layer`` is the head's stratum: ``neg_pre`` only names facts of lower layers (or facts
    actions change), so they are final when this layer is evaluated.
    """

    head: int
    pre: frozenset[int]
    neg_pre: frozenset[int]
    layer: int

    def operator(self, name: str) -> "Operator":
        """The axiom as relaxed heuristics see it: a zero-cost operator ``pre -> {head}``,
        its negative conditions dropped (as Fast Downward's heuristics do)."""
        return Operator(name, self.pre, frozenset({self.head}), frozenset(), 0.0)


@dataclass(eq=False, slots=True)
class Operator:
    """A ground action: ``name`` is how plans print it, ``(stack b1 b2)``."""

    name: str
    pre: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]
    cost: float = 1.0
    neg_pre: frozenset[int] = frozenset()
    conditional: tuple[ConditionalEffect, ...] = ()
    action: str = ""                        # the lifted action's name
    args: tuple[str, ...] = ()              # its arguments, objects in order
    is_goal_test: bool = False              # the pseudo-operator of a disjunctive goal

    def applicable(self, state: State) -> bool:
        return self.pre <= state and state.isdisjoint(self.neg_pre)

    def apply(self, state: State) -> State:
        """The successor state. Conditions are read in the old state; adds win over deletes."""
        if not self.conditional:
            return (state - self.delete) | self.add
        add, delete = set(self.add), set(self.delete)
        for effect in self.conditional:
            if effect.pre <= state and state.isdisjoint(effect.neg_pre):
                add |= effect.add
                delete |= effect.delete
        return (state - (delete - add)) | add

    def with_effects(self, pre: frozenset[int], add: frozenset[int], delete: frozenset[int],
                     conditional: tuple[ConditionalEffect, ...]) -> "Operator":
        """A copy with other preconditions and effects, everything else kept. Compilations
        copy every operator of tasks of 60,000, and a constructor call costs a sixth of
        ``dataclasses.replace``."""
        return Operator(self.name, pre, add, delete, self.cost, self.neg_pre, conditional,
                        self.action, self.args, self.is_goal_test)

    def with_cost(self, cost: float) -> "Operator":
        """A copy at another cost (see :meth:`with_effects`)."""
        return Operator(self.name, self.pre, self.add, self.delete, cost, self.neg_pre,
                        self.conditional, self.action, self.args, self.is_goal_test)

    def __repr__(self) -> str:
        return f"Operator{self.name}"


@dataclass(eq=False)
class Task:
    """A ground planning task: facts, initial state, goal and operators.

    ``goal`` must hold and ``goal_neg`` must not hold in a goal state. A disjunctive goal is
    compiled, as in Fast Downward, into a fact ``(goal-reached)`` added by one zero-cost
    pseudo-operator per disjunct (``is_goal_test``); plans never print those.
    """

    name: str
    facts: list[str]
    init: State
    goal: frozenset[int]
    operators: list[Operator]
    goal_neg: frozenset[int] = frozenset()
    objects: tuple[str, ...] = ()
    uses_costs: bool = False
    statistics: dict[str, float] = field(default_factory=dict)
    axioms: list[Axiom] = field(default_factory=list)
    derived: frozenset[int] = frozenset()      # the ids of derived facts

    @cached_property
    def relaxed_operators(self) -> list[Operator]:
        """The operators followed by the axioms as zero-cost operators: what the relaxed
        heuristics explore. Indices below ``len(self.operators)`` are real operators."""
        return self.operators + [axiom.operator(f"(axiom {self.facts[axiom.head]})")
                                 for axiom in self.axioms]

    @cached_property
    def _axiom_index(self) -> tuple:
        """The axioms as flat lists for :meth:`close`: each one's head and layer, the count
        of its conditions, the axioms each fact is a condition (or negative condition) of,
        per layer the heads of condition-free axioms with how many such axioms each head
        has, and the facts that are conditions of some axiom."""
        n_layers = 1 + max((a.layer for a in self.axioms), default=0)
        pre_of: dict[int, list[int]] = {}
        neg_of: dict[int, list[int]] = {}
        free: list[dict[int, int]] = [{} for _ in range(n_layers)]
        for index, axiom in enumerate(self.axioms):
            for fact in axiom.pre:
                pre_of.setdefault(fact, []).append(index)
            for fact in axiom.neg_pre:
                neg_of.setdefault(fact, []).append(index)
            if not axiom.pre:
                heads = free[axiom.layer]
                heads[axiom.head] = heads.get(axiom.head, 0) + 1
        return ([a.head for a in self.axioms], [a.layer for a in self.axioms],
                [len(a.pre) for a in self.axioms], pre_of, neg_of,
                [(frozenset(heads), heads) for heads in free], frozenset(pre_of) | set(neg_of))

    def close(self, state: State) -> State:
        """``state`` with its derived facts recomputed from the others (a no-op without
        axioms).

        As in a relaxed exploration, each axiom counts its conditions not yet true and
        fires when the count reaches zero, unless a negative condition is true; facts are
        derived layer by layer, so a negative condition is final before it is read. The
        many condition-free axioms that compiled quantifiers produce (``(not (p x))`` for
        one x each) are handled as sets: their heads all hold except those whose every
        such axiom is blocked. So the work follows the facts true and their uses, not the
        number of axioms."""
        if not self.axioms:
            return state
        heads, layer_of, counts, pre_of, neg_of, free, used = self._axiom_index
        missing = list(counts)
        blocked = [0] * len(counts)
        blocked_free: dict[int, int] = {}       # head -> its condition-free axioms blocked
        ready: list[list[int]] = [[] for _ in free]
        true = set(state - self.derived)

        def became_true(fact: int) -> None:
            for index in pre_of.get(fact, ()):
                missing[index] -= 1
                if missing[index] == 0:
                    ready[layer_of[index]].append(index)
            for index in neg_of.get(fact, ()):
                blocked[index] += 1
                if blocked[index] == 1 and counts[index] == 0:
                    blocked_free[heads[index]] = blocked_free.get(heads[index], 0) + 1

        for fact in true & used:
            became_true(fact)
        for layer, (free_heads, free_count) in enumerate(free):
            if free_heads:
                exhausted = {h for h, n in blocked_free.items() if n == free_count.get(h)}
                new = free_heads - exhausted - true
                true |= new
                for fact in new & used:
                    became_true(fact)
            for index in ready[layer]:          # the list grows while it is read
                head = heads[index]
                if not blocked[index] and head not in true:
                    true.add(head)
                    became_true(head)
        return frozenset(true)

    def apply(self, op: Operator, state: State) -> State:
        """The successor of ``state`` by ``op``, closed under the axioms."""
        return self.close(op.apply(state))

    @cached_property
    def fact_index(self) -> dict[str, int]:
        return {fact: i for i, fact in enumerate(self.facts)}

    def is_goal(self, state: State) -> bool:
        return self.goal <= state and state.isdisjoint(self.goal_neg)

    @cached_property
    def successor_generator(self) -> SuccessorGenerator:
        """The precondition trie that finds applicable operators, built on first use."""
        return SuccessorGenerator(self.operators)

    def applicable(self, state: State) -> Iterator[Operator]:
        """The operators applicable in ``state``, in a fixed order (``in_search_order``)."""
        return iter(self.successor_generator.applicable(state))

    def successors(self, state: State) -> Iterator[tuple[Operator, State]]:
        close = self.close if self.axioms else None    # no call per successor without axioms
        for op in self.applicable(state):
            yield op, close(op.apply(state)) if close else op.apply(state)

    def describe(self, state: State) -> list[str]:
        """The facts true in ``state``, by name, sorted."""
        return sorted(self.facts[i] for i in state)

    def plan_names(self, plan: list[Operator]) -> list[str]:
        return [op.name for op in plan if not op.is_goal_test]
