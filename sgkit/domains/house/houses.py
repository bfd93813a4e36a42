"""Houses: real AI2-THOR rooms joined by doors into one building (the thesis's future work).

The thesis ends by asking for scene graphs at the scale of buildings (4.1, 5; and 2.2:
Armeni et al.'s building -> room -> object layers, Rosinol et al.'s places), since one
AI2-THOR room gives "rather flat" graphs. Taskography (Agia et al. 2022) plans in Gibson
buildings of about 260-330 objects. sgkit has no Gibson scenes, but it has 120 real rooms;
a house here is a kitchen, a living room, one or two bedrooms and one or two bathrooms,
each a real floor plan loaded with :func:`~sgkit.scenegraph.load_room` into one shared
:class:`~sgkit.scenegraph.SceneGraph`, so the graph has all five layers: building, rooms,
places, receptacles and objects.

Doors. The living room is the hall: the kitchen, the bedrooms and the first bathroom open
onto it; a second bathroom is en suite, opening onto the first bedroom. So the rooms form a
tree and some trips cross two doors. A door is a room adjacency edge plus one *door place*
on each side (a place attribute ``door_to`` names the place across the door), set on the
reachable floor cell nearest the other room.

Layout. Each floor plan has its own coordinates; a house shifts every room so that it sits
beside the room its door opens onto (east, west, north or south of it). The layout is a
schematic one, good for drawing the graph and for distances inside a room; rooms placed on
different sides of the hall may overlap.

Objects. Every class of item AI2-THOR puts in a room gets :data:`MIN_COPIES` to
:data:`MAX_COPIES` instances there, each in a receptacle of the room that the compatibility
table allows (a receptacle class uniformly, then one of its instances, as in
:mod:`sgkit.domains.sgplan.scenes`). Items are named per house (``apple_1`` ... ``apple_9``
over all rooms); receptacles and places keep their room's name as a prefix
(``kitchen_fridge_1``). A house whose item count falls outside :data:`ITEM_RANGE` is drawn
again, so every house has the 200-400 objects of a Taskography building.

Splits: a train house is made of ALFWorld's train floor plans only, a test house of test
floor plans only, so test houses are unseen rooms. Everything is seeded by a string.
"""

from __future__ import annotations

import math
import random

from ...scenegraph import SceneGraph, floor_plans, load_room, receptacles_for
from ..sgplan.domain import item_classes

MIN_COPIES, MAX_COPIES = 2, 6
ITEM_RANGE = (200, 400)
MAX_ATTEMPTS = 50
HALL = "livingroom"
WALL = 0.25            # metres between two rooms in the layout

# Room role -> (its AI2-THOR room type, the role of the room its door opens onto, the side
# of that room it sits on as a unit (x, z) vector). Optional roles appear in some houses.
ROLES = {
    "livingroom": ("LivingRoom", None, None),
    "kitchen": ("Kitchen", HALL, (1, 0)),
    "bedroom1": ("Bedroom", HALL, (-1, 0)),
    "bathroom1": ("Bathroom", HALL, (0, -1)),
    "bedroom2": ("Bedroom", HALL, (0, 1)),
    "bathroom2": ("Bathroom", "bedroom1", (-1, 0)),
}
OPTIONAL = ("bedroom2", "bathroom2")


def choose_rooms(rng: random.Random, split: str) -> tuple[tuple[str, int], ...]:
    """(role, floor plan) for each room of a house, from the floor plans of ``split``.

    Two bedrooms (or bathrooms) are different floor plans: a house has no twin rooms.
    """
    roles = [role for role in ROLES if role not in OPTIONAL or rng.random() < 0.5]
    chosen: list[tuple[str, int]] = []
    for role in roles:
        room_type = ROLES[role][0]
        used = {plan for _, plan in chosen}
        chosen.append((role, rng.choice([n for n in floor_plans(room_type, split)
                                         if n not in used])))
    return tuple(chosen)


def build_house(name: str, rooms: tuple[tuple[str, int], ...], rng: random.Random) -> SceneGraph:
    """The scene graph of a house of ``rooms`` (from :func:`choose_rooms`), with its items."""
    house = SceneGraph(name)
    room_of: dict[str, str] = {}
    for role, plan in rooms:
        load_room(plan, house, prefix=role + "_")
        room_of[role] = house.nodes("room")[-1]
        house[room_of[role]]["role"] = role
    for role, _ in rooms:
        parent, side = ROLES[role][1:]
        if parent is not None:
            _place_beside(house, room_of[role], room_of[parent], side)
    for role, _ in rooms:
        parent = ROLES[role][1]
        if parent is not None:
            add_door(house, room_of[parent], room_of[role])
    _add_items(house, rng)
    return house


def make_house(name: str, split: str, seed: str) -> SceneGraph:
    """A house of ``split``'s floor plans with 200-400 items, the same for the same seed."""
    for attempt in range(MAX_ATTEMPTS):
        rng = random.Random(f"{seed}/{attempt}")
        house = build_house(name, choose_rooms(rng, split), rng)
        low, high = ITEM_RANGE
        if low <= len(house.nodes("object")) <= high:
            return house
    raise RuntimeError(f"no house with {ITEM_RANGE} items after {MAX_ATTEMPTS} attempts")


def room_of(house: SceneGraph, place: str) -> str:
    """The room a place lies in."""
    return house.parent(place)


def door_places(house: SceneGraph) -> list[str]:
    return [p for p in house.nodes("place") if "door_to" in house[p]]


# --- layout and doors ------------------------------------------------------------------------

def _place_beside(house: SceneGraph, room: str, other: str, side: tuple[int, int]) -> None:
    """Shift ``room`` (and all it holds) so that it sits on ``side`` of room ``other``."""
    (cx, _, cz), (sx, _, sz) = house[room]["position"], house[room]["size"]
    (ox, _, oz), (osx, _, osz) = house[other]["position"], house[other]["size"]
    ux, uz = side
    target_x = ox + ux * ((osx + sx) / 2 + WALL)
    target_z = oz + uz * ((osz + sz) / 2 + WALL)
    dx, dz = target_x - cx, target_z - cz
    for node in [room] + house.descendants(room):
        x, y, z = house[node]["position"]
        house[node]["position"] = (x + dx, y, z + dz)
    house[room]["floor"] = tuple((x + dx, z + dz) for x, z in house[room]["floor"])


def add_door(house: SceneGraph, a: str, b: str) -> tuple[str, str]:
    """Join rooms ``a`` and ``b`` by a door: an adjacency edge and a door place on each side.

    Returns the two door places (in ``a``, in ``b``).
    """
    place_a = _door_place(house, a, b)
    place_b = _door_place(house, b, a)
    house[place_a]["door_to"] = place_b
    house[place_b]["door_to"] = place_a
    house.connect_rooms(a, b, distance=house.distance(place_a, place_b))
    return place_a, place_b


def _door_place(house: SceneGraph, room: str, other: str) -> str:
    """A place of ``room`` on its reachable floor cell nearest to the centre of ``other``."""
    ox, _, oz = house[other]["position"]
    x, z = min(house[room]["floor"], key=lambda cell: math.dist(cell, (ox, oz)))
    return house.add_place(f"{house[room]['role']}_door_{house[other]['role']}", room,
                           (x, 0.0, z))


# --- items ---------------------------------------------------------------------------------

def _add_items(house: SceneGraph, rng: random.Random) -> None:
    """Sample the item instances of every room (see the module docstring)."""
    known = set(item_classes())
    count: dict[str, int] = {}
    for room in house.nodes("room"):
        by_class: dict[str, list[str]] = {}
        for place in house.children(room):
            for rec in house.children(place):
                by_class.setdefault(house[rec]["cls"], []).append(rec)
        for cls in sorted(house[room]["classes"]):
            holders = [rc for rc in receptacles_for(cls) if rc in by_class]
            if cls not in known or not holders:
                continue          # scenery (windows, chairs), lamps, or nowhere to put it
            for _ in range(rng.randint(MIN_COPIES, MAX_COPIES)):
                count[cls] = count.get(cls, 0) + 1
                house.add_object(f"{cls.lower()}_{count[cls]}", cls,
                                 rng.choice(by_class[rng.choice(holders)]))
