"""What a PDDL formula and effect *mean*, evaluated directly on the lifted domain.

A validator is only worth something if it does not share the code it checks. The planner
works on the grounded task of :mod:`sgkit.grounding` (integer facts, precomputed operators);
this module instead reads the lifted action schemas the way the PDDL definition does
(McDermott et al. 1998, thesis 2.1.2), so a bug in grounding, normalisation or the successor
generator cannot hide itself by being repeated here.

The representation is the textbook one. A *state* is a frozenset of ground
:class:`~sgkit.pddl.model.Atom` values, the atoms that are true; every other atom is false
(the closed-world assumption of thesis 2.1.1). A *binding* maps the variables in scope
(``?x``) to object names. Formulas are evaluated by structural recursion, and a quantifier
ranges over the objects of its variable's type, found once per type by :class:`World`.

Derived predicates (PDDL 2.2) are read the same direct way: :func:`derive` recomputes them
in every state, stratum by stratum, by evaluating each rule's body for every binding of its
head until nothing new appears (the textbook least fixed point, slow and obviously right).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product
from typing import Iterator

from ..errors import PDDLError
from ..pddl.model import (ROOT_TYPE, And, AndEffect, Atom, DerivedRule, Domain, Effect, Exists,
                          Forall, ForallEffect, Formula, Imply, Increase, Literal, Not, Or,
                          Problem, TypedName, When)
from ..pddl.walk import signed_atoms, walk

State = frozenset[Atom]
Binding = dict[str, str]


class UndefinedValue(LookupError):
    """A cost term such as ``(distance a b)`` to which the problem's init gives no value."""


class World:
    """A problem's objects with all their types, and its table of numeric values.

    An object declared ``b1 - block`` where ``block - thing`` is also a ``thing`` and an
    ``object``: :meth:`Domain.supertypes` gives that closure, and ``is_a`` asks whether one
    of the object's types is among the types a parameter accepts (several for ``either``).
    Costs count only when the problem has a metric; without one each step costs 1 and the
    cost table is not consulted (as in Fast Downward).
    """

    def __init__(self, domain: Domain, problem: Problem) -> None:
        supertypes = domain.supertypes()
        self.types: dict[str, frozenset[str]] = {
            obj.name: frozenset(ancestor for declared in obj.types
                                for ancestor in supertypes.get(declared, (declared, ROOT_TYPE)))
            for obj in domain.constants + problem.objects}
        self.values: dict[Atom, float] = dict(problem.numeric_init)
        self.counts_costs = problem.metric is not None
        self._members: dict[tuple[str, ...], tuple[str, ...]] = {}

    def is_a(self, obj: str, types: tuple[str, ...]) -> bool:
        return not self.types[obj].isdisjoint(types)

    def objects_of(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The objects a variable of these types ranges over, in declaration order."""
        if types not in self._members:
            self._members[types] = tuple(obj for obj in self.types if self.is_a(obj, types))
        return self._members[types]

    def bindings(self, variables: tuple[TypedName, ...], binding: Binding) -> Iterator[Binding]:
        """``binding`` extended by every assignment of objects to the quantified variables."""
        names = [v.name for v in variables]
        for objects in product(*(self.objects_of(v.types) for v in variables)):
            yield {**binding, **dict(zip(names, objects))}

    def amount(self, amount: float | Atom, binding: Binding) -> float:
        """The value of an ``increase`` amount: a number or a term of the init's cost table."""
        if not isinstance(amount, Atom):
            return amount
        term = ground(amount, binding)
        if term not in self.values:
            raise UndefinedValue(f"the cost {term} has no value in the problem's init")
        return self.values[term]


def ground(atom: Atom, binding: Binding) -> Atom:
    """The atom with its variables replaced by the objects they are bound to."""
    return Atom(atom.predicate, tuple(binding.get(arg, arg) for arg in atom.args))


def holds(formula: Formula, state: State, binding: Binding, world: World) -> bool:
    """Is the formula true in the state, under the binding? (closed world, thesis 2.1.1)"""
    match formula:
        case Atom("=", (left, right)):
            return binding.get(left, left) == binding.get(right, right)
        case Atom():
            return ground(formula, binding) in state
        case Not(inner):
            return not holds(inner, state, binding, world)
        case And(parts):
            return all(holds(part, state, binding, world) for part in parts)
        case Or(parts):
            return any(holds(part, state, binding, world) for part in parts)
        case Imply(condition, consequence):
            return (not holds(condition, state, binding, world)
                    or holds(consequence, state, binding, world))
        case Exists(variables, body):
            return any(holds(body, state, b, world) for b in world.bindings(variables, binding))
        case Forall(variables, body):
            return all(holds(body, state, b, world) for b in world.bindings(variables, binding))
    raise TypeError(f"not a formula: {formula!r}")


def strata(domain: Domain) -> list[list[DerivedRule]]:
    """The derived rules grouped so that a rule only negates predicates of earlier groups.

    A predicate's stratum is at least that of every derived predicate its rules use, and
    more than that of every one they negate; raising strata until that holds ends within
    as many rounds as there are predicates, unless some predicate depends on its own
    negation (then the rules have no meaning and the domain is refused).
    """
    names = domain.derived_predicates
    level = dict.fromkeys(names, 0)
    for _ in range(len(names) + 1):
        changed = False
        for rule in domain.derived:
            for atom, positive in signed_atoms(rule.body):
                if atom.predicate in names:
                    need = level[atom.predicate] + (0 if positive else 1)
                    if need > level[rule.name]:
                        level[rule.name], changed = need, True
        if not changed:
            return [[r for r in domain.derived if level[r.name] == k]
                    for k in sorted(set(level.values()))]
    raise PDDLError("the derived predicates are not stratified (one depends on its own "
                    "negation)")


def derive(state: State, domain: Domain, world: World,
           layers: list[list[DerivedRule]] | None = None) -> State:
    """``state`` with its derived atoms recomputed from the others (PDDL 2.2 semantics).

    ``layers`` are :func:`strata` of the domain, passed in by callers that derive often.
    """
    if not domain.derived:
        return state
    names = domain.derived_predicates
    current = frozenset(atom for atom in state if atom.predicate not in names)
    for rules in layers if layers is not None else strata(domain):
        heads = {rule.name for rule in rules}
        recursive = any(atom.predicate in heads for rule in rules
                        for atom, _ in signed_atoms(rule.body))
        while True:
            new = {ground(rule.head, b) for rule in rules
                   for b in world.bindings(rule.parameters, {})
                   if ground(rule.head, b) not in current and holds(rule.body, current, b, world)}
            current |= new
            if not new or not recursive:      # without recursion one round is the fixpoint
                break
    return current


@dataclass
class Changes:
    """What one action application does: atoms it deletes and adds, and what it costs."""

    adds: set[Atom] = field(default_factory=set)
    deletes: set[Atom] = field(default_factory=set)
    cost: float = 0.0

    def applied_to(self, state: State) -> State:
        """Deletes first, then adds: an atom both deleted and added stays true (STRIPS)."""
        return (state - self.deletes) | self.adds


def collect(effect: Effect, state: State, binding: Binding, world: World,
            changes: Changes) -> None:
    """Add the effect's changes to ``changes``, reading every condition in the OLD ``state``.

    Conditions of ``when`` are evaluated before anything changes: all effects of an action
    happen at once, so one effect cannot enable or disable another.
    """
    match effect:
        case Literal(atom, negated):
            (changes.deletes if negated else changes.adds).add(ground(atom, binding))
        case AndEffect(parts):
            for part in parts:
                collect(part, state, binding, world, changes)
        case When(condition, inner):
            if holds(condition, state, binding, world):
                collect(inner, state, binding, world, changes)
        case ForallEffect(variables, inner):
            for extended in world.bindings(variables, binding):
                collect(inner, state, extended, world, changes)
        case Increase(amount):
            if world.counts_costs:
                changes.cost += world.amount(amount, binding)
        case _:
            raise TypeError(f"not an effect: {effect!r}")


def conjuncts(formula: Formula) -> list[Formula]:
    """The parts of a conjunction, nested ``and`` flattened; any other formula is one part."""
    return [part for part in walk(formula, into=(And,)) if not isinstance(part, And)]
