"""The ground task: the search space every planner in sgkit walks (thesis 2.1.1).

Grounding turns the lifted (P, A, T, O, I, G) into a *propositional* task: every fact is an
integer, a state is the frozenset of the facts true in it, and every operator lists the
facts it needs, adds and deletes. Sets of small integers make the two operations search
does millions of times cheap and obvious:

* ``op.applicable(state)`` is ``op.pre <= state and state.isdisjoint(op.neg_pre)``;
* ``op.apply(state)`` is ``(state - op.delete) | op.add`` (plus conditional effects).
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
        for op in self.applicable(state):
            yield op, op.apply(state)

    def describe(self, state: State) -> list[str]:
        """The facts true in ``state``, by name, sorted."""
        return sorted(self.facts[i] for i in state)

    def plan_names(self, plan: list[Operator]) -> list[str]:
        return [op.name for op in plan if not op.is_goal_test]
