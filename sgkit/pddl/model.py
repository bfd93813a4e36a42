"""The PDDL language as Python values: the lifted domain and problem (thesis 2.1.2).

A planning problem is the tuple (P, A, T, O, I, G) of thesis section 2.1.1: predicates,
actions, types, objects, initial state and goal. PDDL splits it in two files: the *domain*
(P, A, T and constants) and the *problem* (O, I, G). The classes below mirror that split one
to one. They are frozen dataclasses made of tuples, so two parses of the same text compare
equal, which is what lets the writer promise ``parse(write(x)) == x``.

Names are stored lower-case: PDDL is case-insensitive. Variables keep their ``?``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Union

ROOT_TYPE = "object"


# --- Terms and typed parameters -------------------------------------------------------

@dataclass(frozen=True)
class TypedName:
    """A variable or object with its type; ``either`` types have several names."""

    name: str
    types: tuple[str, ...] = (ROOT_TYPE,)


def is_variable(term: str) -> bool:
    return term.startswith("?")


# --- Formulas (preconditions, goals, effect conditions) -------------------------------

@dataclass(frozen=True)
class Atom:
    """``(predicate t1 ... tn)``; the predicate ``=`` is equality.

    ``at`` is where the parser read it, (file, line, column), so that checks made after
    parsing (:mod:`sgkit.pddl.typecheck`) can point at it; it takes no part in equality.
    """

    predicate: str
    args: tuple[str, ...] = ()
    at: tuple[str | None, int, int] | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate,) + self.args) + ")"


@dataclass(frozen=True)
class Not:
    formula: "Formula"


@dataclass(frozen=True)
class And:
    parts: tuple["Formula", ...]


@dataclass(frozen=True)
class Or:
    parts: tuple["Formula", ...]


@dataclass(frozen=True)
class Imply:
    condition: "Formula"
    consequence: "Formula"


@dataclass(frozen=True)
class Exists:
    variables: tuple[TypedName, ...]
    body: "Formula"


@dataclass(frozen=True)
class Forall:
    variables: tuple[TypedName, ...]
    body: "Formula"


Formula = Union[Atom, Not, And, Or, Imply, Exists, Forall]
TRUE = And(())


# --- Effects ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Literal:
    """An add effect ``(p ...)`` or, when ``negated``, a delete effect ``(not (p ...))``."""

    atom: Atom
    negated: bool = False


@dataclass(frozen=True)
class Increase:
    """``(increase (total-cost) amount)``: the only numeric effect sgkit supports.

    ``amount`` is a number or a ground-able function term such as ``(distance ?a ?b)``,
    whose values the problem gives in its init as ``(= (distance a b) 3)``.
    """

    amount: Union[float, Atom]


@dataclass(frozen=True)
class When:
    condition: Formula
    effect: "Effect"


@dataclass(frozen=True)
class ForallEffect:
    variables: tuple[TypedName, ...]
    effect: "Effect"


@dataclass(frozen=True)
class AndEffect:
    parts: tuple["Effect", ...]


Effect = Union[Literal, Increase, When, ForallEffect, AndEffect]


# --- Domain and problem ----------------------------------------------------------------

@dataclass(frozen=True)
class Predicate:
    name: str
    parameters: tuple[TypedName, ...] = ()

    @property
    def arity(self) -> int:
        return len(self.parameters)


@dataclass(frozen=True)
class Function:
    """A numeric function; sgkit supports ``total-cost`` and static cost tables."""

    name: str
    parameters: tuple[TypedName, ...] = ()


@dataclass(frozen=True)
class Action:
    name: str
    parameters: tuple[TypedName, ...]
    precondition: Formula
    effect: Effect


@dataclass(frozen=True)
class DerivedRule:
    """``(:derived (name ?x ...) body)``: ``name(x...)`` holds whenever ``body`` does (PDDL 2.2).

    A derived predicate is never changed by an action: its value in a state is the least
    fixed point of its rules over the state's other facts, with ``not`` read as failure to
    derive (the rules must be stratified). A predicate may have several rules; they act as
    a disjunction.
    """

    name: str
    parameters: tuple[TypedName, ...]
    body: Formula

    @property
    def head(self) -> Atom:
        return Atom(self.name, tuple(p.name for p in self.parameters))


@dataclass(frozen=True)
class Domain:
    name: str
    requirements: tuple[str, ...] = ()
    types: tuple[TypedName, ...] = ()          # each type with its parent type(s)
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[Predicate, ...] = ()
    functions: tuple[Function, ...] = ()
    actions: tuple[Action, ...] = ()
    derived: tuple[DerivedRule, ...] = ()

    @property
    def derived_predicates(self) -> frozenset[str]:
        return frozenset(rule.name for rule in self.derived)

    def predicate(self, name: str) -> Predicate:
        return {p.name: p for p in self.predicates}[name]

    def action(self, name: str) -> Action:
        return {a.name: a for a in self.actions}[name]

    def supertypes(self) -> dict[str, tuple[str, ...]]:
        """Each type mapped to itself and all its ancestors, ``object`` included."""
        parents = {t.name: t.types for t in self.types}
        closure: dict[str, tuple[str, ...]] = {}

        def ancestors(name: str, seen: tuple[str, ...] = ()) -> tuple[str, ...]:
            if name in closure:
                return closure[name]
            result = [name]
            for parent in parents.get(name, ()):
                if parent != name and parent not in seen:
                    result += [a for a in ancestors(parent, seen + (name,)) if a not in result]
            if ROOT_TYPE not in result:
                result.append(ROOT_TYPE)
            closure[name] = tuple(result)
            return closure[name]

        for name in list(parents) + [ROOT_TYPE]:
            ancestors(name)
        return closure


@dataclass(frozen=True)
class Problem:
    name: str
    domain_name: str
    requirements: tuple[str, ...] = ()
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()
    numeric_init: tuple[tuple[Atom, float], ...] = ()   # ((distance a b), 3.0), ...
    goal: Formula = TRUE
    metric: str | None = None                           # "minimize (total-cost)" or None
    source: str | None = field(default=None, compare=False)

    def restrict(self, keep: set[str] | frozenset[str] | list[str],
                 domain: Domain | None = None) -> "Problem":
        """The problem on a subset of its objects: PLOI's projective abstraction (thesis 2.4.2a).

        Objects named in the goal are always kept (dropping them would change the task),
        and every init fact or cost entry that mentions a dropped object is removed. The
        result is an ordinary :class:`Problem`, so any planner can solve it; a plan for it is
        a plan for the full problem whenever the dropped objects were truly irrelevant, which
        is why callers validate such plans on the full problem.
        """
        keep = set(keep) | goal_objects(self.goal)
        if domain is not None:
            keep |= {c.name for c in domain.constants}
        objects = tuple(o for o in self.objects if o.name in keep)
        names = {o.name for o in objects}
        if domain is not None:
            names |= {c.name for c in domain.constants}

        def kept(atom: Atom) -> bool:
            return all(arg in names for arg in atom.args)

        return replace(
            self,
            objects=objects,
            init=tuple(a for a in self.init if kept(a)),
            numeric_init=tuple((f, v) for f, v in self.numeric_init if kept(f)),
        )


# The walker reads these classes, so it is imported after them; ``restrict`` needs it, and
# ``goal_objects`` stays importable from here, where it was first written.
from .walk import goal_objects  # noqa: E402
