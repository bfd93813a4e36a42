"""Reading PDDLGym's benchmark files (the problems PLOI was evaluated on, thesis 3.2).

PDDLGym domains may declare *action predicates*: a comment ``; (:actions pickup ...)`` names
predicates such as ``(pickup ?x)`` that PDDLGym adds to preconditions so that a learning
agent sees actions as literals. To a classical planner they are noise (and, when a problem
omits them from its init, they make every action inapplicable), so this loader removes
them from the domain and from the problems, as PDDLGym itself does before calling a planner.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

from ..pddl import (And, Atom, Domain, Formula, Not, Or, Problem, load_problem, parse_domain,
                    typecheck)
from ..pddl.model import Exists, Forall, Imply
from ..pddl.parser import read_text

#: Where ``scripts/fetch_test_data.py`` unpacks PDDLGym 0.0.7's PDDL files (git-ignored, so
#: absent from an installed wheel): the folder tests, assignments and experiments read.
PDDLGYM_DIR = (Path(__file__).resolve().parents[2] / "tests" / "data" / "external" / "pddlgym"
               / "pddl")
_ACTIONS_COMMENT = re.compile(r";\s*\(:actions\s+([^)]*)\)", re.IGNORECASE)


def action_predicates(domain_text: str) -> set[str]:
    match = _ACTIONS_COMMENT.search(domain_text)
    return set(match.group(1).lower().split()) if match else set()


def _without(formula: Formula, names: set[str]) -> Formula:
    if isinstance(formula, Atom):
        return And(()) if formula.predicate in names else formula
    if isinstance(formula, Not):
        return Not(_without(formula.formula, names))
    if isinstance(formula, (And, Or)):
        return type(formula)(tuple(_without(p, names) for p in formula.parts
                                   if not (isinstance(p, Atom) and p.predicate in names)))
    if isinstance(formula, Imply):
        return Imply(_without(formula.condition, names), _without(formula.consequence, names))
    assert isinstance(formula, (Exists, Forall))
    return type(formula)(formula.variables, _without(formula.body, names))


def load_domain(path: str | Path) -> tuple[Domain, Domain]:
    """The domain as written and the same domain with action predicates removed."""
    text = read_text(path)
    written = parse_domain(text, str(path))
    names = action_predicates(text)
    if not names:
        return written, written
    stripped = replace(
        written,
        predicates=tuple(p for p in written.predicates if p.name not in names),
        actions=tuple(replace(a, precondition=_without(a.precondition, names))
                      for a in written.actions))
    return written, stripped


def load(domain_path: str | Path, problem_path: str | Path) -> tuple[Domain, Problem]:
    """A PDDLGym domain and problem ready for a classical planner, type-checked together
    (:mod:`sgkit.pddl.typecheck`: a located PDDLError at the first ill-typed atom)."""
    written, stripped = load_domain(domain_path)
    problem = load_problem(problem_path, written)
    typecheck.check(written, problem)
    removed = {p.name for p in written.predicates} - {p.name for p in stripped.predicates}
    return stripped, replace(problem, init=tuple(a for a in problem.init
                                                 if a.predicate not in removed))


def problem_files(folder: str | Path) -> list[Path]:
    """A PDDLGym problem folder's files, in numeric order (problem2 before problem10)."""
    def number(path: Path) -> tuple[int, str]:
        digits = re.findall(r"\d+", path.stem)
        return (int(digits[-1]) if digits else -1, path.name)
    return sorted(Path(folder).glob("*.pddl"), key=number)
