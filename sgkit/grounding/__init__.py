"""Grounding: from lifted PDDL to a propositional task over integer facts (thesis 2.1.1).

``normalize`` compiles ADL (quantifiers, disjunctions, conditional effects) into simple
shapes, ``axioms`` turns the conditions whose normal form would be big into derived
predicates and sorts those into strata, ``ground`` instantiates only the relaxed-reachable
operators and axioms, and ``task`` is the data structure search runs on.
"""

from .ground import Grounder, ground
from .task import Axiom, ConditionalEffect, Operator, State, Task

__all__ = ["Axiom", "ConditionalEffect", "Grounder", "Operator", "State", "Task", "ground"]
