"""Type checking: every argument of every atom has a type its predicate accepts (thesis 2.1.2).

A typed PDDL domain declares each predicate's parameter types, ``(openable ?r - receptacle)``;
the objects, constants and variables that fill those parameters have types of their own.
An atom is *well-typed* when each argument's type is the parameter's type or one of its
subtypes (``object`` is everybody's supertype); ``(either t1 t2)`` on the parameter accepts
any of the two, and an argument typed ``(either t1 t2)`` must fit with each of them. Strict
readers (unified-planning, VAL) refuse a problem with one ill-typed atom; Fast Downward
never looks. sgkit checks, so that a file sgkit accepts is one those tools accept too.

The check needs the domain and the problem together: an action body may name an object the
domain does not declare (see :func:`~sgkit.pddl.parser.undeclared_constants`), and the
problem's objects type its init and goal. It covers init facts, the goal, preconditions,
effects and effect conditions, and the arguments of cost functions. Each atom remembers
where the parser read it (``Atom.at``), so the error names file, line and column.
"""

from __future__ import annotations

from collections.abc import Iterator

from ..errors import PDDLError
from .model import (ROOT_TYPE, And, AndEffect, Atom, Domain, Effect, Exists, Forall,
                    ForallEffect, Formula, Imply, Increase, Literal, Not, Or, Problem,
                    TypedName, When)

Types = tuple[str, ...]


def check(domain: Domain, problem: Problem | None = None) -> None:
    """Raise a located :class:`PDDLError` at the first ill-typed atom, if there is one.

    Without a problem only the domain's actions are checked, with the domain's constants.
    """
    names = {c.name: c.types for c in domain.constants}
    if problem is not None:
        names |= {o.name: o.types for o in problem.objects}
    signatures = {p.name: p.parameters for p in domain.predicates + domain.functions}
    supertypes = domain.supertypes()
    known: set[tuple[Types, Types]] = set()         # (argument, parameter) types that fit
    for atom, variables in atoms(domain, problem):
        parameters = signatures.get(atom.predicate)
        if parameters is None:                      # '=': any two objects may be compared
            continue
        for index, (arg, parameter) in enumerate(zip(atom.args, parameters), start=1):
            types = variables.get(arg) or names.get(arg, (ROOT_TYPE,))
            if (types, parameter.types) in known:
                continue
            if not fits(types, parameter.types, supertypes):
                raise _ill_typed(atom, index, types, parameter.types)
            known.add((types, parameter.types))


def atoms(domain: Domain, problem: Problem | None) -> Iterator[tuple[Atom, dict[str, Types]]]:
    """Every atom to check, with the types of the variables in scope where it stands."""
    for action in domain.actions:
        scope = _typed(action.parameters)
        yield from _formula_atoms(action.precondition, scope)
        yield from _effect_atoms(action.effect, scope)
    if problem is not None:
        for atom in problem.init:
            yield atom, {}
        for function, _ in problem.numeric_init:
            yield function, {}
        yield from _formula_atoms(problem.goal, {})


def fits(types: Types, expected: Types, supertypes: dict[str, Types]) -> bool:
    """Whether a term of ``types`` may fill a parameter of ``expected`` (either-types both)."""
    return all(set(supertypes.get(t, (t, ROOT_TYPE))) & set(expected) for t in types)


def _ill_typed(atom: Atom, index: int, types: Types, expected: Types) -> PDDLError:
    file, line, column = atom.at or (None, None, None)
    return PDDLError(f"ill-typed {atom}: argument {index} of '{atom.predicate}' is "
                     f"'{atom.args[index - 1]}' of type {_name(types)}, but '{atom.predicate}' "
                     f"expects {_name(expected)}", file, line, column)


def _name(types: Types) -> str:
    return f"'{types[0]}'" if len(types) == 1 else f"'(either {' '.join(types)})'"


def _typed(variables: tuple[TypedName, ...]) -> dict[str, Types]:
    return {v.name: v.types for v in variables}


def _formula_atoms(formula: Formula, scope: dict[str, Types]
                   ) -> Iterator[tuple[Atom, dict[str, Types]]]:
    if isinstance(formula, Atom):
        yield formula, scope
    elif isinstance(formula, Not):
        yield from _formula_atoms(formula.formula, scope)
    elif isinstance(formula, (And, Or)):
        for part in formula.parts:
            yield from _formula_atoms(part, scope)
    elif isinstance(formula, Imply):
        yield from _formula_atoms(formula.condition, scope)
        yield from _formula_atoms(formula.consequence, scope)
    elif isinstance(formula, (Exists, Forall)):
        yield from _formula_atoms(formula.body, {**scope, **_typed(formula.variables)})


def _effect_atoms(effect: Effect, scope: dict[str, Types]
                  ) -> Iterator[tuple[Atom, dict[str, Types]]]:
    if isinstance(effect, Literal):
        yield effect.atom, scope
    elif isinstance(effect, AndEffect):
        for part in effect.parts:
            yield from _effect_atoms(part, scope)
    elif isinstance(effect, When):
        yield from _formula_atoms(effect.condition, scope)
        yield from _effect_atoms(effect.effect, scope)
    elif isinstance(effect, ForallEffect):
        yield from _effect_atoms(effect.effect, {**scope, **_typed(effect.variables)})
    elif isinstance(effect, Increase) and isinstance(effect.amount, Atom):
        yield effect.amount, scope
