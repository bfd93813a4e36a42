"""Scene instantiation: object instances sampled into a real AI2-THOR room (thesis 3.1.1).

An imported floor plan knows its receptacles and which object classes AI2-THOR puts in the
room, but not where the objects are: that is sampled per task, as ALFWorld does ("object
locations on receptacles are sampled according to realistic distributions"). For each class
the room holds, :func:`instantiate` makes 1 to :data:`MAX_COPIES` instances and puts each
into a receptacle of the room that the compatibility table allows for that class (an apple
in the fridge or on a countertop, never in a drawer): first a receptacle class, uniformly,
then one receptacle of that class, so that the eight drawers of a kitchen do not swallow
everything. Lamps are not carried anywhere: a desk lamp stands on a desk, side table or
dresser, a floor lamp at a place of its own.

All randomness comes from the ``random.Random`` passed in, so a seed string fixes the scene.
"""

from __future__ import annotations

import random

from ...scenegraph import SceneGraph, load_room, receptacles_for
from ...scenegraph.pddl import AGENT_AT
from .domain import item_classes

MAX_COPIES = 4
DESK_LAMP_SUPPORTS = ("Desk", "Dresser", "SideTable")
LAMPS = ("DeskLamp", "FloorLamp")


def instantiate(floor_plan: int, rng: random.Random) -> SceneGraph:
    """Floor plan ``floor_plan`` with sampled objects and a start place for the robot."""
    scene = load_room(floor_plan)
    room = scene.nodes("room")[0]
    by_class: dict[str, list[str]] = {}
    for rec in scene.nodes("receptacle"):
        by_class.setdefault(scene[rec]["cls"], []).append(rec)
    places = scene.nodes("place")
    known = set(item_classes())
    for cls in sorted(scene[room]["classes"]):
        if cls in LAMPS:
            scene.add_object(instance_name(cls, 1), cls, _lamp_support(cls, by_class, places, rng))
            continue
        if cls not in known:
            continue                  # scenery the robot does not handle: windows, chairs
        holders = [rc for rc in receptacles_for(cls) if rc in by_class]
        if not holders:
            continue                  # nowhere in this room that the class may be put
        for k in range(1, rng.randint(1, MAX_COPIES) + 1):
            scene.add_object(instance_name(cls, k), cls, rng.choice(by_class[rng.choice(holders)]))
    scene.graph.graph[AGENT_AT] = rng.choice(places)
    return scene


def instance_name(cls: str, k: int) -> str:
    """``apple_2``: the k-th instance, named like the imported receptacles (``fridge_1``)."""
    return f"{cls.lower()}_{k}"


def _lamp_support(cls: str, by_class: dict[str, list[str]], places: list[str],
                  rng: random.Random) -> str:
    """A desk lamp on a piece of furniture if the room has one, else at a place."""
    if cls == "DeskLamp":
        furniture = [rec for rc in DESK_LAMP_SUPPORTS for rec in by_class.get(rc, ())]
        if furniture:
            return rng.choice(furniture)
    return rng.choice(places)
