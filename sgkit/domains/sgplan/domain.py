"""The SGPlan PDDL domain: thesis Table 4's actions over AI2-THOR's classes (thesis 3.1.2).

The domain is a hand-written file, ``sgkit/data/sgplan/domain.pddl``, shared by every
SGPlan task (thesis 3.1.2: "tasks ... are described with their own PDDL problem file, but
share the same domain file"). Its comments explain the modelling; this module loads it and
says which AI2-THOR classes it knows, from the class catalog the file was written against.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

from ...pddl import Domain, parse_domain
from ...scenegraph.catalog import affordances_of, is_receptacle_class, tables

DOMAIN_FILE = Path(str(resources.files("sgkit") / "data" / "sgplan" / "domain.pddl"))


def domain_text() -> str:
    """The domain file as written, comments included (what ``sgkit sgplan generate`` copies)."""
    return DOMAIN_FILE.read_text()


@cache
def sgplan_domain() -> Domain:
    """The parsed domain (shared and immutable)."""
    return parse_domain(domain_text(), str(DOMAIN_FILE), strict=True)


@cache
def item_classes() -> tuple[str, ...]:
    """The classes of things the robot handles: what some receptacle accepts, and lamps.

    Sliced variants (AppleSliced) are left out: slicing marks an object ``isSliced``
    instead of creating new objects, so no scene ever holds one.
    """
    accepted = {cls for classes in tables()["compatibility"].values() for cls in classes}
    lamps = {cls for cls in tables()["actions"]["toggleable"]}
    return tuple(sorted(cls for cls in accepted | lamps if not cls.endswith("Sliced")))


@cache
def receptacle_classes() -> tuple[str, ...]:
    """The classes of fixed receptacles: receptacle classes that are not items (a bowl is)."""
    movable = set(tables()["movable_receptacles"])
    return tuple(sorted(cls for cls in tables()["compatibility"]
                        if is_receptacle_class(cls) and cls not in movable))


def is_container(cls: str) -> bool:
    """Whether items of this class can hold other items (a bowl, a mug): ``canStack``."""
    return "receptacle_object" in affordances_of(cls)
