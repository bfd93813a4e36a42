"""Do no harm: safety constraints that a plan must respect (thesis 2.1.3, 3.1.1 and 4.1).

Rearrangement (Batra et al. 2020, thesis 2.1.3) asks an agent to limit what it touches: a
robot looking for a pan should not turn on the stove. Thesis 3.1.1 observes that PDDL can
state such rules as safety constraints (PDDL3's state-trajectory constraints, Gerevini and
Long 2005), but that few planners implement them, and concludes that "do no harm" needs a
plan *validator*: the planner stays unchanged and its plan is judged afterwards. A
:class:`SafetyConstraint` is a goal-like formula together with when it must hold:

* ``"final"``: in the state the plan ends in (PDDL3's ``at end``), e.g. "every fridge is
  closed at the end": ``(forall (?r - fridge) (not (opened ?r)))``;
* ``"always"``: in every state the plan passes through (PDDL3's ``always``), e.g. "the
  stove is never on".

**Only the plan's own harm counts.** A constraint that is already false in the initial
state is not judged (the validator lists it as *preexisting*): do no harm means "do not make
things worse". Otherwise a robot would be blamed for a fridge someone else left open, and
the only harmless plans would be those that also repair the world, which is a goal, not a
safety rule; a task that wants the fridge closed should say so in its goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal as OneOf

from ..pddl.lexer import read_sexpr
from ..pddl.model import Domain, Formula, Problem
from ..pddl.parser import Parser

WHEN = ("final", "always")


@dataclass(frozen=True)
class SafetyConstraint:
    """A named formula that must hold at the end of the plan, or in every state of it."""

    name: str
    formula: Formula
    when: OneOf["final", "always"] = "final"

    def __post_init__(self) -> None:
        if self.when not in WHEN:
            raise ValueError(f"constraint '{self.name}': when must be 'final' or 'always', "
                             f"not {self.when!r}")


def parse_constraint(name: str, text: str, domain: Domain, problem: Problem,
                     when: OneOf["final", "always"] = "final") -> SafetyConstraint:
    """Read the constraint's formula with sgkit's PDDL parser, as if it were a goal.

    Names are checked against the domain and problem like a goal's are, so a typo in a
    predicate or object is a :class:`~sgkit.errors.PDDLError`, not a constraint that is
    silently always true.
    """
    parser = Parser(f"<constraint {name}>")
    parser.requirements = set(domain.requirements) | set(problem.requirements)
    parser.types = set(domain.supertypes())
    parser.predicates = {p.name: p for p in domain.predicates}
    scope = parser.object_scope(domain, {"objects": problem.objects})
    return SafetyConstraint(name, parser.formula(read_sexpr(text, parser.file), scope), when)
