"""Rewriting ADL formulas into the simple shapes grounding needs.

Grounding wants every precondition as a list of *conjunctions of literals*: PDDL's ``or``,
``imply``, ``exists`` and ``forall`` are compiled away first, the way Fast Downward's
translator does:

* negations are pushed down to atoms (negation normal form);
* ``forall`` over typed objects becomes a conjunction over those objects;
* ``exists`` becomes extra parameters of the action, so the grounder's join finds the
  witnesses instead of enumerating them;
* ``or`` splits the action into one variant per disjunct (disjunctive normal form).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ..pddl.model import (And, AndEffect, Atom, Effect, Exists, Forall, ForallEffect, Formula,
                          Imply, Increase, Literal, Not, Or, TypedName, When)
from ..pddl.walk import substitute

ObjectsByType = dict[str, list[str]]


@dataclass(frozen=True)
class Conjunction:
    """One disjunct: extra (existential) parameters and literals ``(atom, positive)``."""

    parameters: tuple[TypedName, ...]
    literals: tuple[tuple[Atom, bool], ...]


def bindings(variables: tuple[TypedName, ...], objects: ObjectsByType) -> list[dict[str, str]]:
    """Every assignment of objects to typed variables (an ``either`` type is a union)."""
    domains = [sorted({o for t in v.types for o in objects.get(t, [])}) for v in variables]
    return [dict(zip((v.name for v in variables), combo)) for combo in itertools.product(*domains)]


def negation_normal_form(formula: Formula, positive: bool = True) -> Formula:
    """Push every ``not`` down to an atom; ``imply`` becomes ``or``."""
    if isinstance(formula, Atom):
        return formula if positive else Not(formula)
    if isinstance(formula, Not):
        return negation_normal_form(formula.formula, not positive)
    if isinstance(formula, Imply):
        return negation_normal_form(Or((Not(formula.condition), formula.consequence)), positive)
    if isinstance(formula, (And, Or)):
        keep = type(formula) if positive else (Or if isinstance(formula, And) else And)
        return keep(tuple(negation_normal_form(p, positive) for p in formula.parts))
    keep = type(formula) if positive else (Forall if isinstance(formula, Exists) else Exists)
    return keep(formula.variables, negation_normal_form(formula.body, positive))


def disjunctive_normal_form(formula: Formula, objects: ObjectsByType,
                            expand_exists: bool = False) -> list[Conjunction]:
    """The formula as a list of conjunctions whose disjunction is equivalent to it.

    With ``expand_exists`` false, existential variables become parameters of the
    conjunction (renamed apart so two ``exists`` never clash); with it true, they are
    expanded over objects like ``forall`` (for goals and effect conditions, which have no
    parameters to add).
    """
    counter = itertools.count()

    def walk(f: Formula) -> list[Conjunction]:
        if isinstance(f, Atom):
            return [Conjunction((), ((f, True),))]
        if isinstance(f, Not):
            return [Conjunction((), ((f.formula, False),))]
        if isinstance(f, Or):
            return [c for part in f.parts for c in walk(part)]
        if isinstance(f, And):
            result = [Conjunction((), ())]
            for part in f.parts:
                result = [Conjunction(a.parameters + b.parameters, a.literals + b.literals)
                          for a in result for b in walk(part)]
            return result
        if isinstance(f, Forall) or expand_exists:
            parts = tuple(substitute(f.body, b) for b in bindings(f.variables, objects))
            return walk(And(parts) if isinstance(f, Forall) else Or(parts))
        renamed = {v.name: f"{v.name}#{next(counter)}" for v in f.variables}
        fresh = tuple(TypedName(renamed[v.name], v.types) for v in f.variables)
        return [Conjunction(fresh + c.parameters, c.literals)
                for c in walk(substitute(f.body, renamed))]

    return walk(negation_normal_form(formula))


@dataclass(frozen=True)
class FlatEffect:
    """One effect literal with the ``forall`` variables and ``when`` condition above it."""

    variables: tuple[TypedName, ...]
    condition: Formula
    literal: Literal


def flatten_effect(effect: Effect) -> tuple[list[FlatEffect], list[Increase]]:
    """Effects as flat (variables, condition, literal) triples, plus the cost increases."""
    literals: list[FlatEffect] = []
    costs: list[Increase] = []

    def walk(e: Effect, variables: tuple[TypedName, ...], condition: Formula) -> None:
        if isinstance(e, Literal):
            literals.append(FlatEffect(variables, condition, e))
        elif isinstance(e, Increase):
            costs.append(e)
        elif isinstance(e, AndEffect):
            for part in e.parts:
                walk(part, variables, condition)
        elif isinstance(e, When):
            joined = e.condition if condition == And(()) else And((condition, e.condition))
            walk(e.effect, variables, joined)
        else:
            assert isinstance(e, ForallEffect)
            walk(e.effect, variables + e.variables, condition)

    walk(effect, (), And(()))
    return literals, costs
