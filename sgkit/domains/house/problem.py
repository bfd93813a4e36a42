"""A house scene graph as a PDDL problem of the house domain (thesis 2.2 and 3.1.2).

The initial state is the scene graph written as facts, layer by layer: ``place-in`` for the
room -> place edges, ``receptacle-at`` for place -> receptacle, ``in`` for receptacle ->
item, ``door`` both ways between the two door places of each door, and the class tables
(``item-type``, ``receptacle-type``, ``can-hold``) for the classes the house has. The robot
starts at a place and its room, with an empty bag of ``capacity`` slots. The goal puts
items into receptacles.

Every item of the house is in the problem, relevant or not: that is what makes a house a
hard planning problem, and what :mod:`sgkit.scenegraph.prune` and PLOI take away again.
"""

from __future__ import annotations

from collections.abc import Iterable

from ...pddl import And, Atom, Problem, TypedName
from ...scenegraph import SceneGraph, objects_for
from ...scenegraph.pddl import class_constant
from .houses import room_of

AGENT = "robot"


def slot_name(n: int) -> str:
    """The ``slot`` object for the n-th slot of the bag (from 1)."""
    return f"slot{n}"


def house_problem(house: SceneGraph, start: str, moves: Iterable[tuple[str, str]],
                  capacity: int, name: str) -> Problem:
    """The problem: the robot at place ``start`` must put each item of ``moves`` into its
    receptacle, carrying at most ``capacity`` items at a time."""
    if capacity < 1:
        raise ValueError(f"the bag needs at least one slot, not {capacity}")
    if house.layer_of(start) != "place":
        raise ValueError(f"the robot must start at a place, not at {start!r}")
    rooms, places, receptacles, items = (house.nodes(layer)
                                         for layer in ("room", "place", "receptacle", "object"))
    item_classes = sorted({house[i]["cls"] for i in items})
    holder_classes = sorted({house[r]["cls"] for r in receptacles})
    slots = [slot_name(n) for n in range(1, capacity + 1)]
    objects = ([TypedName(AGENT, ("agent",))]
               + [TypedName(s, ("slot",)) for s in slots]
               + [TypedName(r, ("room",)) for r in rooms]
               + [TypedName(p, ("place",)) for p in places]
               + [TypedName(r, ("receptacle",)) for r in receptacles]
               + [TypedName(i, ("item",)) for i in items]
               + [TypedName(class_constant(c), ("otype",)) for c in item_classes]
               + [TypedName(class_constant(c), ("rtype",)) for c in holder_classes])
    init = [Atom("agent-at", (AGENT, start)), Atom("agent-in", (AGENT, room_of(house, start)))]
    init += [Atom("free", (s,)) for s in slots]
    for place in places:
        init.append(Atom("place-in", (place, room_of(house, place))))
        if "door_to" in house[place]:
            init.append(Atom("door", (place, house[place]["door_to"])))
    for rec in receptacles:
        init += [Atom("receptacle-at", (rec, house.parent(rec))),
                 Atom("receptacle-type", (rec, class_constant(house[rec]["cls"])))]
    for item in items:
        init += [Atom("in", (item, house.parent(item))),
                 Atom("item-type", (item, class_constant(house[item]["cls"])))]
    for holder in holder_classes:
        accepted = set(objects_for(holder))
        init += [Atom("can-hold", (class_constant(holder), class_constant(cls)))
                 for cls in item_classes if cls in accepted]
    goal = And(tuple(Atom("in", (item, target)) for item, target in moves))
    return Problem(name, "house", objects=tuple(objects), init=tuple(init), goal=goal)
