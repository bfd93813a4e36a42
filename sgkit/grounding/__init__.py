"""Grounding: from lifted PDDL to a propositional task over integer facts (thesis 2.1.1).

``normalize`` compiles ADL (quantifiers, disjunctions, conditional effects) into simple
shapes, ``ground`` instantiates only the relaxed-reachable operators, and ``task`` is the
data structure search runs on.
"""

from .ground import Grounder, ground
from .task import ConditionalEffect, Operator, State, Task

__all__ = ["ConditionalEffect", "Grounder", "Operator", "State", "Task", "ground"]
