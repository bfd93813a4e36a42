"""A planning task read from its two files, ready for a classical planner (thesis 2.1.2).

:func:`load` is what every file-reading caller uses (``sgkit plan``, the benchmarks, the
tests): it parses the domain and the problem, type-checks them together and drops the
domain's *action predicates*.

Action predicates are PDDLGym's convention (PDDLGym's files are the problems PLOI was
evaluated on, thesis 3.2): a comment ``; (:actions pickup ...)`` in the domain names
predicates such as ``(pickup ?x)`` that PDDLGym adds to preconditions so that a learning
agent sees actions as literals. To a classical planner they are noise (and, when a problem
omits them from its init, they make every action inapplicable), so the loader removes them
from the domain and from the problem, as PDDLGym itself does before calling a planner. A
domain without that comment is read as written; ``keep_action_predicates`` reads it as
written in any case.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

from . import typecheck
from .model import Domain, Formula, Problem
from .parser import load_problem, parse_domain, read_text
from .walk import map_atoms

_ACTIONS_COMMENT = re.compile(r";\s*\(:actions\s+([^)]*)\)", re.IGNORECASE)


def action_predicates(domain_text: str) -> set[str]:
    """The predicates a domain's ``; (:actions ...)`` comment names (none without one)."""
    match = _ACTIONS_COMMENT.search(domain_text)
    return set(match.group(1).lower().split()) if match else set()


def without_predicates(domain: Domain, names: set[str]) -> Domain:
    """The domain with the ``names`` predicates undeclared and dropped from preconditions."""
    def drop(formula: Formula) -> Formula:
        return map_atoms(formula, lambda atom, _: None if atom.predicate in names else atom)

    return replace(domain,
                   predicates=tuple(p for p in domain.predicates if p.name not in names),
                   actions=tuple(replace(a, precondition=drop(a.precondition))
                                 for a in domain.actions))


def planning_domain(path: str | Path) -> Domain:
    """The domain file as a planner reads it: without its action predicates."""
    text = read_text(path)
    return without_predicates(parse_domain(text, str(path)), action_predicates(text))


def load(domain_path: str | Path, problem_path: str | Path,
         keep_action_predicates: bool = False) -> tuple[Domain, Problem]:
    """The domain and problem, type-checked together (a located PDDLError at the first
    ill-typed atom, :mod:`.typecheck`), without action predicates unless asked to keep them.

    The problem is parsed and checked against the domain as written, since its init may
    list action predicates; they leave both afterwards.
    """
    text = read_text(domain_path)
    written = parse_domain(text, str(domain_path))
    problem = load_problem(problem_path, written)
    typecheck.check(written, problem)
    names = set() if keep_action_predicates else action_predicates(text)
    if not names:
        return written, problem
    return without_predicates(written, names), replace(
        problem, init=tuple(a for a in problem.init if a.predicate not in names))
