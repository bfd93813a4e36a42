"""PDDL: the language planning problems are written in (thesis 2.1.2).

``model`` holds the lifted domain and problem as Python values, ``parser`` reads them from
text with errors that name file, line and column, and ``writer`` prints them back.
"""

from .model import (Action, And, AndEffect, Atom, DerivedRule, Domain, Effect, Exists, Forall,
                    ForallEffect, Formula, Imply, Increase, Literal, Not, Or, Predicate,
                    Problem, TypedName, When)
from .parser import (load_domain, load_problem, parse_domain, parse_problem,
                     undeclared_constants)
from .writer import write_domain, write_problem

__all__ = [
    "Action", "And", "AndEffect", "Atom", "DerivedRule", "Domain", "Effect", "Exists", "Forall",
    "ForallEffect", "Formula", "Imply", "Increase", "Literal", "Not", "Or", "Predicate",
    "Problem", "TypedName", "When", "load_domain", "load_problem", "parse_domain",
    "parse_problem", "undeclared_constants", "write_domain", "write_problem",
]
