"""PDDL: the language planning problems are written in (thesis 2.1.2).

``model`` holds the lifted domain and problem as Python values, ``parser`` reads them from
text with errors that name file, line and column, ``files`` reads a domain file and a
problem file together as a planner wants them, ``writer`` prints them back and ``walk``
is the one walk over formulas and effects that every other pass reads them with.
"""

from .model import (Action, And, AndEffect, Atom, DerivedRule, Domain, Effect, Exists, Forall,
                    ForallEffect, Formula, Imply, Increase, Literal, Not, Or, Predicate,
                    Problem, TypedName, When)
from .files import load, planning_domain
from .parser import (load_domain, load_problem, parse_domain, parse_problem,
                     undeclared_constants)
from .walk import (free_variables, goal_objects, map_atoms, quantified_types,
                   quantified_variables, scoped_atoms, signed_atoms, substitute, walk)
from .writer import write_domain, write_problem

__all__ = [
    "Action", "And", "AndEffect", "Atom", "DerivedRule", "Domain", "Effect", "Exists", "Forall",
    "ForallEffect", "Formula", "Imply", "Increase", "Literal", "Not", "Or", "Predicate",
    "Problem", "TypedName", "When", "load", "load_domain", "load_problem", "parse_domain",
    "parse_problem", "planning_domain", "undeclared_constants", "write_domain", "write_problem",
    "free_variables", "goal_objects", "map_atoms", "quantified_types", "quantified_variables",
    "scoped_atoms", "signed_atoms", "substitute", "walk",
]
