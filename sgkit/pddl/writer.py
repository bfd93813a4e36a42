"""From :mod:`sgkit.pddl.model` values back to PDDL text.

Used to save generated problems (SGPlan tasks, Blocks suites, PLOI's reduced problems) and to
hand them to other planners. ``parse(write(x)) == x`` holds for every file sgkit reads; the
tests check it on all of PDDLGym.
"""

from __future__ import annotations

from .model import (ROOT_TYPE, Action, And, AndEffect, Atom, DerivedRule, Domain, Effect, Exists,
                    ForallEffect, Formula, Imply, Increase, Literal, Not, Or, Problem,
                    TypedName, When)


def typed_list(items: tuple[TypedName, ...]) -> str:
    """Group consecutive names of the same type: ``a b - block c - robot``."""
    chunks: list[str] = []
    index = 0
    while index < len(items):
        types = items[index].types
        group = []
        while index < len(items) and items[index].types == types:
            group.append(items[index].name)
            index += 1
        type_text = types[0] if len(types) == 1 else "(either " + " ".join(types) + ")"
        # Untyped names take the type of the next "- type": only the last group may omit it.
        last = index == len(items)
        chunks.append(" ".join(group) + ("" if last and types == (ROOT_TYPE,) else f" - {type_text}"))
    return " ".join(chunks)


def formula(f: Formula) -> str:
    if isinstance(f, Atom):
        return str(f)
    if isinstance(f, Not):
        return f"(not {formula(f.formula)})"
    if isinstance(f, And):
        return "(and " + " ".join(formula(p) for p in f.parts) + ")" if f.parts else "(and)"
    if isinstance(f, Or):
        return "(or " + " ".join(formula(p) for p in f.parts) + ")"
    if isinstance(f, Imply):
        return f"(imply {formula(f.condition)} {formula(f.consequence)})"
    keyword = "exists" if isinstance(f, Exists) else "forall"
    return f"({keyword} ({typed_list(f.variables)}) {formula(f.body)})"


def effect(e: Effect) -> str:
    if isinstance(e, Literal):
        return f"(not {e.atom})" if e.negated else str(e.atom)
    if isinstance(e, AndEffect):
        return "(and " + " ".join(effect(p) for p in e.parts) + ")" if e.parts else "(and)"
    if isinstance(e, When):
        return f"(when {formula(e.condition)} {effect(e.effect)})"
    if isinstance(e, ForallEffect):
        return f"(forall ({typed_list(e.variables)}) {effect(e.effect)})"
    assert isinstance(e, Increase)
    amount = str(e.amount) if isinstance(e.amount, Atom) else _number(e.amount)
    return f"(increase (total-cost) {amount})"


def _number(value: float) -> str:
    return str(int(value)) if value == int(value) else repr(value)


def _action(a: Action) -> str:
    return (f"  (:action {a.name}\n"
            f"    :parameters ({typed_list(a.parameters)})\n"
            f"    :precondition {formula(a.precondition)}\n"
            f"    :effect {effect(a.effect)})")


def _declared(parameters: tuple[TypedName, ...]) -> tuple[TypedName, ...]:
    """A predicate's parameters with repeated names made distinct (``?obj ?obj`` becomes
    ``?obj ?obj-2``): the names of a declaration mean nothing, and strict readers
    (unified-planning) refuse repeats that sgkit and Fast Downward accept."""
    seen: dict[str, int] = {}
    named = []
    for p in parameters:
        seen[p.name] = seen.get(p.name, 0) + 1
        name = p.name if seen[p.name] == 1 else f"{p.name}-{seen[p.name]}"
        named.append(TypedName(name, p.types))
    return tuple(named)


def _derived(rule: DerivedRule) -> str:
    head = " ".join([rule.name] + ([typed_list(rule.parameters)] if rule.parameters else []))
    return f"  (:derived ({head})\n    {formula(rule.body)})"


def write_domain(domain: Domain) -> str:
    lines = [f"(define (domain {domain.name})"]
    if domain.requirements:
        lines.append(f"  (:requirements {' '.join(domain.requirements)})")
    if domain.types:
        lines.append(f"  (:types {typed_list(domain.types)})")
    if domain.constants:
        lines.append(f"  (:constants {typed_list(domain.constants)})")
    if domain.predicates:
        lines.append("  (:predicates")
        for p in domain.predicates:
            parameters = [typed_list(_declared(p.parameters))] if p.parameters else []
            lines.append(f"    ({' '.join([p.name] + parameters)})")
        lines[-1] += ")"
    if domain.functions:
        declared = [f"({' '.join([f.name] + ([typed_list(f.parameters)] if f.parameters else []))})"
                    for f in domain.functions]
        lines.append(f"  (:functions {' '.join(declared)})")
    lines += [_derived(rule) for rule in domain.derived]
    lines += [_action(a) for a in domain.actions]
    return "\n".join(lines) + ")\n"


def write_problem(problem: Problem) -> str:
    lines = [f"(define (problem {problem.name})", f"  (:domain {problem.domain_name})"]
    if problem.requirements:
        lines.append(f"  (:requirements {' '.join(problem.requirements)})")
    lines.append(f"  (:objects {typed_list(problem.objects)})")
    init = [f"    {atom}" for atom in problem.init]
    init += [f"    (= {fluent} {_number(value)})" for fluent, value in problem.numeric_init]
    lines.append("  (:init\n" + "\n".join(init) + ")")
    lines.append(f"  (:goal {formula(problem.goal)})")
    if problem.metric:
        lines.append(f"  (:metric {problem.metric})")
    return "\n".join(lines) + ")\n"
