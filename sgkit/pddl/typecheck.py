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
from .model import ROOT_TYPE, Atom, Domain, Problem, TypedName
from .walk import scoped_atoms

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
        yield from scoped_atoms(action.precondition, scope)
        yield from scoped_atoms(action.effect, scope)
    if problem is not None:
        for atom in problem.init:
            yield atom, {}
        for function, _ in problem.numeric_init:
            yield function, {}
        yield from scoped_atoms(problem.goal)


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

