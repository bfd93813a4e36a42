"""One walk over PDDL formulas and effects, for every pass that reads or rewrites them.

Checking types, finding the objects a goal names, the variables it quantifies, the
predicates a derived rule negates, replacing variables by objects: each is a walk over the
same trees of :mod:`sgkit.pddl.model` (thesis 2.1.2). The tree's shape is written once here,
in :func:`_children`; every reading pass is a filter over :func:`walk` (or
:func:`scoped_atoms`, :func:`signed_atoms` when it needs the quantified variables above a
node or the polarity of an atom) and every rewriting pass is a :func:`map_atoms`.
"""

from __future__ import annotations

from typing import Callable, Iterator, Union

from .model import (TRUE, And, AndEffect, Atom, Effect, Exists, Forall, ForallEffect, Formula,
                    Imply, Increase, Literal, Not, Or, TypedName, When, is_variable)

Node = Union[Formula, Effect]
Types = tuple[str, ...]
Scope = dict[str, Types]        # variable -> its types, for the variables bound above a node


def _children(node: Node, scope: Scope, positive: bool) -> Iterator[tuple[Node, Scope, bool]]:
    """The node's direct parts in written order, each with its scope and polarity.

    A quantifier (``exists``, ``forall``, ``forall`` effect) adds its variables to the
    scope of its body; ``not`` and the condition of ``imply`` flip the polarity. A cost
    ``increase`` by a function term such as ``(distance ?a ?b)`` has that term as a part.
    """
    match node:
        case Not(inner):
            yield inner, scope, not positive
        case And(parts) | Or(parts) | AndEffect(parts):
            for part in parts:
                yield part, scope, positive
        case Imply(condition, consequence):
            yield condition, scope, not positive
            yield consequence, scope, positive
        case Exists(variables, body) | Forall(variables, body) | ForallEffect(variables, body):
            yield body, {**scope, **{v.name: v.types for v in variables}}, positive
        case Literal(atom):
            yield atom, scope, positive
        case When(condition, effect):
            yield condition, scope, positive
            yield effect, scope, positive
        case Increase(Atom() as term):
            yield term, scope, positive


def _visit(node: Node, scope: Scope, positive: bool, into: tuple[type, ...] | None
           ) -> Iterator[tuple[Node, Scope, bool]]:
    yield node, scope, positive
    if into is None or isinstance(node, into):
        for child, inner, sign in _children(node, scope, positive):
            yield from _visit(child, inner, sign, into)


def walk(node: Node, into: tuple[type, ...] | None = None) -> Iterator[Node]:
    """The node and every formula and effect below it, parents first, in written order.

    ``into`` names the node types to descend into (``(And,)``: the conjuncts of a
    conjunction, and no deeper); by default every one.
    """
    return (n for n, _, _ in _visit(node, {}, True, into))


def scoped_atoms(node: Node, scope: Scope | None = None) -> Iterator[tuple[Atom, Scope]]:
    """Every atom below the node with the types of the variables in scope where it stands.

    ``scope`` types the variables bound outside the node (an action's parameters).
    """
    for n, inner, _ in _visit(node, dict(scope or {}), True, None):
        if isinstance(n, Atom):
            yield n, inner


def signed_atoms(formula: Formula) -> Iterator[tuple[Atom, bool]]:
    """Every atom of a formula with the truth value it must have for the formula to hold
    (false under an odd number of negations, counting an ``imply``'s condition as one)."""
    for n, _, positive in _visit(formula, {}, True, None):
        if isinstance(n, Atom):
            yield n, positive


def goal_objects(formula: Formula) -> set[str]:
    """The objects (not variables) a formula names."""
    return {arg for n in walk(formula) if isinstance(n, Atom)
            for arg in n.args if not is_variable(arg)}


def free_variables(formula: Formula) -> list[str]:
    """The variables ``formula`` mentions but does not quantify, in order of appearance."""
    return list(dict.fromkeys(arg for atom, scope in scoped_atoms(formula)
                              for arg in atom.args if is_variable(arg) and arg not in scope))


def quantified_variables(formula: Formula) -> list[TypedName]:
    """The variables the formula's quantifiers introduce, outermost first."""
    return [v for n in walk(formula) if isinstance(n, (Exists, Forall)) for v in n.variables]


def quantified_types(formula: Formula) -> set[str]:
    """The types of the variables the formula's quantifiers introduce (SGPlan's goals
    quantify over classes: ``(exists (?o - apple) ...)`` is about every apple)."""
    return {t for v in quantified_variables(formula) for t in v.types}


AtomChange = Callable[[Atom, frozenset[str]], Union[Formula, None]]


def map_atoms(formula: Formula, change: AtomChange) -> Formula:
    """The formula with each atom replaced by ``change(atom, variables bound above it)``.

    ``change`` may return None to drop the atom: it leaves the ``and`` or ``or`` it is a
    part of, and anywhere else it becomes true (an empty ``and``).
    """
    def rebuilt(f: Formula, bound: frozenset[str]) -> Formula | None:
        # isinstance, most frequent first: this runs in grounding's inner loops.
        if isinstance(f, Atom):
            return change(f, bound)
        if isinstance(f, (And, Or)):
            kept = (rebuilt(part, bound) for part in f.parts)
            return type(f)(tuple(part for part in kept if part is not None))
        if isinstance(f, Not):
            return Not(whole(f.formula, bound))
        if isinstance(f, (Exists, Forall)):
            return type(f)(f.variables, whole(f.body, bound | {v.name for v in f.variables}))
        if isinstance(f, Imply):
            return Imply(whole(f.condition, bound), whole(f.consequence, bound))
        raise TypeError(f"not a formula: {f!r}")

    def whole(f: Formula, bound: frozenset[str]) -> Formula:
        new = rebuilt(f, bound)
        return TRUE if new is None else new

    return whole(formula, frozenset())


def substitute(formula: Formula, binding: dict[str, str]) -> Formula:
    """The formula with its free variables replaced by the terms ``binding`` maps them to.

    A quantifier's own variables shadow the binding inside its body.
    """
    def replaced(atom: Atom, bound: frozenset[str]) -> Atom:
        return Atom(atom.predicate, tuple([arg if arg in bound else binding.get(arg, arg)
                                           for arg in atom.args]))

    return map_atoms(formula, replaced)
