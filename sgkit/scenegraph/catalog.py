"""The AI2-THOR class catalog: what each class of thing affords and where it may be put.

A 3D scene graph node carries "action affordances" (thesis 2.2, after Armeni et al.), and the
SGPlan actions of thesis Table 4 test exactly these: ``Openable``, ``Pickupable``,
``Heatable``, ``Coolable``, ``Cleanable``, ``Toggleable``, ``Sliceable``, and ``CanContain``
for putting an object into a receptacle. All of them are properties of a *class* (every
Fridge opens, every Apple can be sliced), so they live here, in tables imported from ALFWorld's
``constants.py`` by ``scripts/import_alfworld_scenes.py`` into ``data/sgplan/scenes/tables.json``,
together with the room type and the train/test split of each floor plan.
"""

from __future__ import annotations

import json
from functools import cache
from ..paths import data_dir

SCENES_DIR = data_dir() / "sgplan" / "scenes"

AFFORDANCES = ("openable", "pickupable", "receptacle_object", "heatable", "coolable",
               "cleanable", "toggleable", "sliceable")

# Receptacle classes one puts things *in* rather than *on*: what opens, and the open vessels,
# basins and bins. This is sgkit's own reading of the class names, used to label support edges.
_VESSELS = frozenset({"BathtubBasin", "Bowl", "Cup", "GarbageCan", "LaundryHamper", "Mug",
                      "Pan", "Pot", "SinkBasin", "Toaster"})


@cache
def tables() -> dict:
    """The imported tables (see ``scripts/import_alfworld_scenes.py`` for their keys)."""
    path = SCENES_DIR / "tables.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: run scripts/import_alfworld_scenes.py")
    return json.loads(path.read_text())


@cache
def _classes_with() -> dict[str, frozenset[str]]:
    """Affordance -> the classes that have it.

    ALFWorld lists no pickupable classes (the simulator knows them); a class is pickupable
    here when some receptacle class accepts it, which is what "can be carried and put
    somewhere" means for a planner.
    """
    t = tables()
    found = {name: frozenset(classes) for name, classes in t["actions"].items()}
    found["openable"] = frozenset(t["openable"])
    found["receptacle_object"] = frozenset(t["movable_receptacles"])
    found["pickupable"] = frozenset().union(*map(frozenset, t["compatibility"].values()))
    return {name: found[name] for name in AFFORDANCES}


@cache
def known_classes() -> frozenset[str]:
    """Every class name the tables mention (objects, receptacles, sliced variants, and the
    classes found in the rooms)."""
    t = tables()
    return (frozenset(t["object_classes"]) | frozenset(t["receptacle_classes"])
            | frozenset(t["scene_classes"])
            | frozenset(t["compatibility"]) | frozenset().union(*_classes_with().values()))


def check_class(cls: str) -> str:
    """Return ``cls`` if it is an AI2-THOR class; a ValueError naming it otherwise."""
    if cls not in known_classes():
        raise ValueError(f"unknown object class {cls!r}")
    return cls


def affordances_of(cls: str) -> frozenset[str]:
    """The affordances (names from ``AFFORDANCES``) of a class, e.g. Apple: pickupable, ..."""
    check_class(cls)
    return frozenset(name for name, classes in _classes_with().items() if cls in classes)


def is_receptacle_class(cls: str) -> bool:
    """Whether objects can be put in or on things of this class (a Fridge, a Bowl)."""
    return check_class(cls) in tables()["compatibility"]


def receptacles_for(object_class: str) -> list[str]:
    """The receptacle classes an object class may be put in or on (``CanContain``), sorted."""
    check_class(object_class)
    return sorted(rec for rec, objects in tables()["compatibility"].items()
                  if object_class in objects)


def objects_for(receptacle_class: str) -> list[str]:
    """The object classes a receptacle class accepts (``CanContain``), sorted."""
    check_class(receptacle_class)
    return list(tables()["compatibility"].get(receptacle_class, []))


def support_relation(receptacle_class: str) -> str:
    """``"in"`` for what opens or holds (Fridge, Drawer, SinkBasin, Bowl), else ``"on"``."""
    check_class(receptacle_class)
    if receptacle_class in _VESSELS or receptacle_class in _classes_with()["openable"]:
        return "in"
    return "on"


def room_types() -> list[str]:
    return sorted(tables()["room_types"])


def floor_plans(room_type: str | None = None, split: str | None = None) -> list[int]:
    """The floor plan numbers, optionally of one room type and/or one split (train, test)."""
    t = tables()
    if room_type is not None and room_type not in t["room_types"]:
        raise ValueError(f"unknown room type {room_type!r}; known: {', '.join(room_types())}")
    if split is not None and split not in t["splits"]:
        raise ValueError(f"unknown split {split!r}; known: {', '.join(sorted(t['splits']))}")
    chosen = t["room_types"][room_type] if room_type else sum(t["room_types"].values(), [])
    if split is not None:
        chosen = [n for n in chosen if n in set(t["splits"][split])]
    return sorted(chosen)


def room_type_of(floor_plan: int) -> str:
    """Kitchen, LivingRoom, Bedroom or Bathroom; a ValueError for an unknown floor plan."""
    for room_type, numbers in tables()["room_types"].items():
        if floor_plan in numbers:
            return room_type
    raise ValueError(f"unknown floor plan {floor_plan!r}: AI2-THOR's are 1-30 (kitchens), "
                     "201-230 (living rooms), 301-330 (bedrooms), 401-430 (bathrooms)")


def split_of(floor_plan: int) -> str:
    """``"train"`` or ``"test"``: ALFWorld's split of the floor plans (test = unseen scenes)."""
    room_type_of(floor_plan)
    return next(name for name, numbers in tables()["splits"].items() if floor_plan in numbers)


def task_room_types() -> dict[str, list[str]]:
    """ALFWorld task type -> the room types it is valid in (heating only in kitchens, ...)."""
    return {task: list(rooms) for task, rooms in tables()["task_room_types"].items()}
