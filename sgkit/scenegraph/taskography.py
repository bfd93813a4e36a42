"""Taskography problems as 3D scene graphs of real Gibson buildings, and back (thesis 2.2, 5).

A Taskography problem (Agia et al., CoRL 2021) writes a Gibson 3D scene graph as init facts:
rooms joined by ``roomsconnected``, *places* (regions of a room, ``placeinroom``; the door
regions also ``roomplace``), *locations* in a place where the agent can stand
(``locationinplace``; the one the agent arrives at, ``placelocation``), receptacles at
locations and items in receptacles or at locations. The positions are in the location names,
``location_Xneg10_Yneg73_place52_room22_floorB``: x = -10, y = -73 on floor B.

:func:`problem_scene` reads that into a :class:`~sgkit.scenegraph.model.SceneGraph`:

==========================  ======================================================
scene graph                 Taskography
==========================  ======================================================
building                    the Gibson building the problem is named after
room                        ``room``; ``storey`` is its floor letter, its position
                            and size the footprint of its locations
place                       ``location`` (a pose the agent takes, as in SGPlan);
                            ``region`` names its Taskography place, ``entry`` and
                            ``door`` say whether it is that place's
                            ``placelocation`` and whether the place is a door region
receptacle                  ``receptacle``, class from its name (``chair``);
                            ``openable`` when it has an opening type
object                      ``item`` in its receptacle or at its location;
                            ``size_class`` small, medium or large
==========================  ======================================================

The rooms' doors are ``adjacent`` edges. Floors are an attribute, not a layer, because
every Taskography room lies on one floor and a layer of one or two nodes says nothing the
attribute does not. What is no scene graph node (bag slots, the lifted domains' class
objects) is kept as graph attributes. :func:`scene_problem` writes the same facts back,
so a problem read and written again has the same objects and init, hence the same plans.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable

from ..pddl.model import Atom, Domain, Formula, Problem, TypedName
from .model import SceneGraph
from .pddl import AGENT_AT, HELD

# Gibson coordinates in location names are tenths of a metre: buildings span 10-30 m.
PER_METRE = 10
STOREY_HEIGHT = 3.0           # metres between floors A, B, C, ... in the 3D view
RECEPTACLE_HEIGHT = 0.5       # the box meshcat draws for a receptacle of unknown size
_LOCATION = re.compile(r"location_x(neg|pos)(\d+)_y(neg|pos)(\d+)_.*_floor([a-z]\d*)$",
                       re.IGNORECASE)
_SIZE = re.compile(r"_(small|medium|large)item$")
SIZE_PREDICATES = {"small": "smallitem", "medium": "mediumitem", "large": "largeitem"}
# Graph attributes for what is not a scene graph node, and their PDDL types.
EXTRA_OBJECTS = {"bagslots": "bagslot", "item_classes": "iclass", "receptacle_classes": "rclass"}


def location_position(name: str) -> tuple[tuple[float, float, float], str]:
    """Where a location is, (x, height, y) in metres with y up as in the scene graph model,
    and its floor (a letter, once ``C1``: the height is the letter's), read from its name; a
    ValueError for a name without them."""
    match = _LOCATION.match(name)
    if not match:
        raise ValueError(f"location {name!r} does not say where it is "
                         "(expected location_X<neg|pos>N_Y<neg|pos>N_..._floor<letter>)")
    xs, x, ys, y, floor = match.groups()
    sign = {"neg": -1.0, "pos": 1.0}
    storey = floor.upper()
    height = STOREY_HEIGHT * (ord(storey[0]) - ord("A"))
    return (sign[xs.lower()] * int(x) / PER_METRE, height,
            sign[ys.lower()] * int(y) / PER_METRE), storey


def class_from_name(name: str) -> str:
    """The Gibson class in a room, receptacle or item name: ``item8_bowl_smallitem`` -> bowl."""
    return _SIZE.sub("", re.sub(r"^[a-z]+\d+_", "", name)) or name


# --- problem -> scene graph --------------------------------------------------------------------

def problem_scene(problem: Problem, name: str | None = None) -> SceneGraph:
    """The scene graph of a Taskography problem's initial state (module docstring).

    ``name`` is the building's (default: the problem name up to ``taskography``). Every
    init fact must be one this reading knows; a ValueError names the first that is not.
    """
    facts = _facts(problem)
    kinds = {o.name: o.types[0] for o in problem.objects}
    building = name or problem.name.split("taskography")[0].capitalize() or "building"
    scene = SceneGraph(building)
    scene.add_building(building)
    region_room = dict(facts["placeinroom"])
    locations = {loc: location_position(loc) for loc in _of(kinds, "location")}
    in_region = dict(facts["locationinplace"])
    for room in _of(kinds, "room"):
        mine = [loc for loc, region in in_region.items() if region_room.get(region) == room]
        scene.add_room(room, class_from_name(room), building,
                       **_footprint([locations[loc] for loc in mine]))
    for a, b in facts["roomsconnected"]:
        scene.connect_rooms(a, b)
    entries = set(facts["placelocation"])
    doors = {region for region, room in facts["roomplace"]}
    for loc, region in in_region.items():
        position, storey = locations[loc]
        scene.add_place(loc, region_room[region], position, region=region, storey=storey,
                        entry=(loc, region) in entries, door=region in doors)
    _add_receptacles(scene, kinds, facts)
    _add_items(scene, kinds, facts)
    for attribute, kind in EXTRA_OBJECTS.items():
        scene.graph.graph[attribute] = tuple(_of(kinds, kind))
    mismatch = set(problem.init) ^ set(_init(scene, problem.objects))
    if mismatch:
        raise ValueError(f"the scene graph and the problem differ on "
                         f"{sorted(map(str, mismatch))[0]}: not a problem Taskography writes")
    return scene


KNOWN = ("atlocation", "inplace", "inroom", "roomsconnected", "placeinroom", "roomplace",
         "locationinplace", "placelocation", "receptacleatlocation", "receptacleopeningtype",
         "receptacleopened", "receptacleclass", "inreceptacle", "inanyreceptacle",
         "itematlocation", "itemclass", "classrelation", "holds", "holdsany",
         *SIZE_PREDICATES.values())


def _facts(problem: Problem) -> dict[str, list[tuple[str, ...]]]:
    facts: dict[str, list[tuple[str, ...]]] = {p: [] for p in KNOWN}
    for atom in problem.init:
        if atom.predicate not in facts:
            raise ValueError(f"a Taskography scene graph has no reading of {atom}")
        facts[atom.predicate].append(atom.args)
    return facts


def _of(kinds: dict[str, str], kind: str) -> list[str]:
    return [name for name, k in kinds.items() if k == kind]


def _footprint(points: list[tuple[tuple[float, float, float], str]]) -> dict:
    """A room's position, size and storey: the bounding box of its locations, 1 m wider."""
    if not points:
        return {}
    xs, zs = [p[0] for p, _ in points], [p[2] for p, _ in points]
    storey = Counter(s for _, s in points).most_common(1)[0][0]
    height = points[0][0][1]
    return {"position": ((min(xs) + max(xs)) / 2, height, (min(zs) + max(zs)) / 2),
            "size": (max(xs) - min(xs) + 1.0, 0.0, max(zs) - min(zs) + 1.0), "storey": storey}


def _add_receptacles(scene: SceneGraph, kinds: dict[str, str], facts) -> None:
    openable = {r for (r,) in facts["receptacleopeningtype"]}
    opened = {r for (r,) in facts["receptacleopened"]}
    classes = dict(facts["receptacleclass"])
    at = dict(facts["receptacleatlocation"])
    for rec in _of(kinds, "receptacle"):
        x, y, z = scene[at[rec]]["position"]
        scene.add_receptacle(rec, class_from_name(rec), at[rec], (x, y + RECEPTACLE_HEIGHT / 2, z),
                             affordances=frozenset({"openable"} if rec in openable else ()),
                             supports="in" if rec in openable else "on",
                             states=frozenset({"opened"} if rec in opened else ()),
                             **({"pddl_class": classes[rec]} if rec in classes else {}))


def _add_items(scene: SceneGraph, kinds: dict[str, str], facts) -> None:
    inside = dict(facts["inreceptacle"])
    at = dict(facts["itematlocation"])
    held = {item for _, item in facts["holds"]}
    classes = dict(facts["itemclass"])
    sizes = {args[0]: size for size, predicate in SIZE_PREDICATES.items()
             for args in facts[predicate]}
    agent_at = [loc for _, loc in facts["atlocation"]]
    if len(agent_at) != 1:
        raise ValueError(f"the agent must be at exactly one location, not {len(agent_at)}")
    scene.graph.graph[AGENT_AT] = agent_at[0]
    for item in _of(kinds, "item"):
        support = inside.get(item) or at.get(item) or (agent_at[0] if item in held else None)
        if support is None:
            raise ValueError(f"the problem does not say where {item} is")
        attrs = {"size_class": sizes[item]} if item in sizes else {}
        if item in inside and at.get(item) != scene.parent(inside[item]):
            attrs["location"] = at.get(item)    # Taskography's data has a few such items
        if item in classes:
            attrs["pddl_class"] = classes[item]
        scene.add_object(item, class_from_name(item), support,
                         affordances=frozenset({"pickupable"}), **attrs)
        if item in held:
            scene.graph.edges[support, item]["relation"] = HELD


# --- scene graph -> problem --------------------------------------------------------------------

def scene_problem(scene: SceneGraph, domain: Domain, goal: Formula, name: str,
                  agent: str = "robot") -> Problem:
    """The Taskography problem of ``domain`` whose initial state is ``scene`` (the inverse
    of :func:`problem_scene`): the objects, then every fact, group by group."""
    objects = [TypedName(agent, ("agent",))]
    objects += [TypedName(r, ("room",)) for r in scene.nodes("room")]
    objects += [TypedName(p, ("place",)) for p in _regions(scene)]
    objects += [TypedName(n, (kind,)) for layer, kind in (("place", "location"),
                                                           ("receptacle", "receptacle"),
                                                           ("object", "item"))
                for n in scene.nodes(layer)]
    objects += [TypedName(n, (kind,)) for attribute, kind in EXTRA_OBJECTS.items()
                for n in scene.graph.graph.get(attribute, ())]
    init = _init(scene, objects, agent)
    declared = {p.name for p in domain.predicates}
    return Problem(name, domain.name, objects=tuple(objects),
                   init=tuple(a for a in init if a.predicate in declared), goal=goal)


def _regions(scene: SceneGraph) -> list[str]:
    return list(dict.fromkeys(scene[loc]["region"] for loc in scene.nodes("place")))


def _init(scene: SceneGraph, objects: Iterable[TypedName], agent: str = "robot") -> list[Atom]:
    """Every init fact the scene graph says (only the size facts and class facts need the
    objects: a domain without size or class predicates has no such objects)."""
    agent = next((o.name for o in objects if "agent" in o.types), agent)
    here = scene.graph.graph[AGENT_AT]
    init = [Atom("atlocation", (agent, here)), Atom("inplace", (agent, scene[here]["region"])),
            Atom("inroom", (agent, scene.parent(here)))]
    init += [Atom("roomsconnected", (r, other)) for r in scene.nodes("room")
             for other in scene.adjacent_rooms(r)]
    for loc in scene.nodes("place"):
        region, room = scene[loc]["region"], scene.parent(loc)
        init += [Atom("locationinplace", (loc, region)), Atom("placeinroom", (region, room))]
        if scene[loc]["entry"]:
            init.append(Atom("placelocation", (loc, region)))
        if scene[loc]["door"]:
            init.append(Atom("roomplace", (region, room)))
    for rec in scene.nodes("receptacle"):
        init.append(Atom("receptacleatlocation", (rec, scene.parent(rec))))
        if "openable" in scene[rec]["affordances"]:
            init.append(Atom("receptacleopeningtype", (rec,)))
        if "opened" in scene[rec]["states"]:
            init.append(Atom("receptacleopened", (rec,)))
        if "pddl_class" in scene[rec]:
            init.append(Atom("receptacleclass", (rec, scene[rec]["pddl_class"])))
    for item in scene.nodes("object"):
        init += _item_atoms(scene, item, agent)
    return list(dict.fromkeys(init))


def _item_atoms(scene: SceneGraph, item: str, agent: str) -> list[Atom]:
    """Where an item is, its size and class facts, and the class relation it makes true."""
    data, support = scene[item], scene.parent(item)
    atoms = []
    if scene.relation(support, item) == HELD:
        atoms += [Atom("holds", (agent, item)), Atom("holdsany", (agent,))]
    elif scene.layer_of(support) == "receptacle":
        atoms += [Atom("inreceptacle", (item, support)), Atom("inanyreceptacle", (item,))]
        location = data.get("location", scene.parent(support))
        if location is not None:
            atoms.append(Atom("itematlocation", (item, location)))
        if "pddl_class" in data and "pddl_class" in scene[support]:
            atoms.append(Atom("classrelation", (data["pddl_class"],
                                                scene[support]["pddl_class"])))
    else:
        atoms.append(Atom("itematlocation", (item, support)))
    if "size_class" in data:
        atoms.append(Atom(SIZE_PREDICATES[data["size_class"]], (item,)))
    if "pddl_class" in data:
        atoms.append(Atom("itemclass", (item, data["pddl_class"])))
    return atoms
