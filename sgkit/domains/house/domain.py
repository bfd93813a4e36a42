"""The house PDDL domain: rooms, places and doors, a bag of n slots (Taskography's domains).

The domain is a hand-written file, ``sgkit/data/house/domain.pddl``, shared by every house
task; its comments explain the modelling (hierarchical moves through door places, a bag
counted by ``count`` objects, classes as objects for the ``can-hold`` table). This module
loads it.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

from ...pddl import Domain, parse_domain

DOMAIN_FILE = Path(str(resources.files("sgkit") / "data" / "house" / "domain.pddl"))


def domain_text() -> str:
    """The domain file as written, comments included (what the generator copies)."""
    return DOMAIN_FILE.read_text()


@cache
def house_domain() -> Domain:
    """The parsed domain (shared and immutable)."""
    return parse_domain(domain_text(), str(DOMAIN_FILE), strict=True)
