"""The seven SGPlan task types of thesis Table 3, as goal formulas over AI2-THOR classes.

Each task asks for an object *of a class*, as ALFWorld's do ("put an apple in the fridge"),
so a goal is an existential over the class types of ``domain.pddl``:

=======  =========================  ================================================
code     task                       goal (``o``, ``r`` ... range over the classes named)
=======  =========================  ================================================
LoiL     look at object in light    the robot holds an ``o`` and stands at a lit lamp
PaP      pick and place             an ``o`` is in a receptacle ``r``
SaP      stack and place            an ``o`` is in a receptacle object ``c``, ``c`` in ``r``
P2P      pick two and place         two different ``o`` are in the same ``r``
PCoP     pick, cool and place       a cool ``o`` is in ``r``
PHeP     pick, heat and place       a hot ``o`` is in ``r``
PClP     pick, clean and place      a clean ``o`` is in ``r``
=======  =========================  ================================================

:func:`options` lists the class choices a sampled scene allows for a type: the classes must
be present, the target must accept the object (``canContain``), the appliance the type
needs must be in the room (a microwave to heat), and the goal must not already hold. That
is how SGPlan here avoids the ill-posed tasks the thesis counted in ALFWorld's sampler
(thesis 3.1.1: goals true at the start, or naming absent objects).
"""

from __future__ import annotations

import random
from collections import Counter
from dataclasses import dataclass

from ...pddl.model import And, Atom, Exists, Formula, Not, TypedName
from ...scenegraph import (SceneGraph, objects_for, receptacles_for, room_data,
                           support_relation)
from ...scenegraph.pddl import AGENT, type_name
from .domain import is_container, item_classes
from .scenes import LAMPS

Params = dict[str, str]          # role ("object", "receptacle", ...) -> AI2-THOR class


@dataclass(frozen=True)
class TaskType:
    """One row of thesis Table 3, with ALFWorld's name for it (which says the room types)."""

    code: str
    title: str
    alfworld: str
    difficulty: str
    roles: tuple[str, ...]
    appliance: str | None = None    # the receptacle class its state change needs
    state: str | None = None        # the unary fluent the object must end in


TASK_TYPES = {t.code: t for t in (
    TaskType("LoiL", "look at object in light", "look_at_obj_in_light", "easy",
             ("object", "lamp")),
    TaskType("PaP", "pick and place", "pick_and_place_simple", "easy",
             ("object", "receptacle")),
    TaskType("SaP", "stack and place", "pick_and_place_with_movable_recep", "medium",
             ("object", "container", "receptacle")),
    TaskType("P2P", "pick two and place", "pick_two_obj_and_place", "medium",
             ("object", "receptacle")),
    TaskType("PCoP", "pick, cool and place", "pick_cool_then_place_in_recep", "hard",
             ("object", "receptacle"), "Fridge", "iscool"),
    TaskType("PHeP", "pick, heat and place", "pick_heat_then_place_in_recep", "hard",
             ("object", "receptacle"), "Microwave", "ishot"),
    TaskType("PClP", "pick, clean and place", "pick_clean_then_place_in_recep", "hard",
             ("object", "receptacle"), "SinkBasin", "isclean"),
)}
# The affordance an object needs for the state change of a type.
_STATE_AFFORDANCE = {"iscool": "coolable", "ishot": "heatable", "isclean": "cleanable"}


def possible_in(code: str, floor_plan: int) -> bool:
    """Whether the floor plan has what the type needs: a lamp, the appliance, or (to stack)
    a receptacle object and something that fits into it."""
    task = TASK_TYPES[code]
    data = room_data(floor_plan)
    if code == "LoiL":
        return any(lamp in data["classes"] for lamp in LAMPS)
    if code == "SaP":
        holders = {r["class"] for r in data["receptacles"]}
        present = [c for c in data["classes"]
                   if c in item_classes() and holders & set(receptacles_for(c))]
        return any(o in objects_for(c) for c in present if is_container(c)
                   for o in present if not is_container(o))
    return task.appliance is None or any(r["class"] == task.appliance for r in data["receptacles"])


# --- goals -------------------------------------------------------------------------------

def _var(name: str, cls: str) -> TypedName:
    return TypedName(name, (type_name(cls),))


def goal(code: str, params: Params) -> Formula:
    """The goal formula of a task of type ``code`` over the classes in ``params``."""
    task = TASK_TYPES[code]
    obj = params["object"]
    if code == "LoiL":
        return Exists((_var("?o", obj), _var("?lamp", params["lamp"]),
                       TypedName("?l", ("location",))),
                      And((Atom("holds", (AGENT, "?o")), Atom("ison", ("?lamp",)),
                           Atom("atlocation", (AGENT, "?l")),
                           Atom("objectatlocation", ("?lamp", "?l")))))
    target = _var("?r", params["receptacle"])
    if code == "SaP":
        return Exists((_var("?o", obj), _var("?c", params["container"]), target),
                      And((Atom("inobject", ("?o", "?c")), Atom("inreceptacle", ("?c", "?r")))))
    if code == "P2P":
        return Exists((target, _var("?o1", obj), _var("?o2", obj)),
                      And((Atom("inreceptacle", ("?o1", "?r")), Atom("inreceptacle", ("?o2", "?r")),
                           Not(Atom("=", ("?o1", "?o2"))))))
    placed = Atom("inreceptacle", ("?o", "?r"))
    body = placed if task.state is None else And((Atom(task.state, ("?o",)), placed))
    return Exists((_var("?o", obj), target), body)


def describe(code: str, params: Params) -> str:
    """The task in words: ``put a hot apple on a countertop``."""
    obj = params["object"]
    if code == "LoiL":
        return f"look at a {obj} under a {params['lamp']}"
    where = f"{support_relation(params['receptacle'])} a {params['receptacle']}"
    if code == "SaP":
        return f"put a {obj} in a {params['container']} and the {params['container']} {where}"
    if code == "P2P":
        return f"put two {obj}s {where}"
    state = TASK_TYPES[code].state
    adjective = {"iscool": "cool ", "ishot": "hot ", "isclean": "clean "}[state] if state else ""
    return f"put a {adjective}{obj} {where}"


# --- what a scene allows -------------------------------------------------------------------

def options(code: str, scene: SceneGraph) -> list[Params]:
    """Every choice of classes for a task of type ``code`` that is well posed in ``scene``."""
    task = TASK_TYPES[code]
    items: dict[str, list[str]] = {}
    for item in scene.nodes("object"):
        items.setdefault(scene[item]["cls"], []).append(item)
    holders = sorted({scene[r]["cls"] for r in scene.nodes("receptacle")})
    carried = sorted(cls for cls, names in items.items()
                     if "pickupable" in scene[names[0]]["affordances"])
    supports = {item: scene.parent(item) for item in scene.nodes("object")}

    def targets(cls: str) -> list[str]:
        return [r for r in holders if cls in objects_for(r) and r != task.appliance]

    def holding(cls: str, target: str) -> Counter:
        """How many objects of ``cls`` each receptacle of class ``target`` holds now."""
        return Counter(supports[i] for i in items[cls] if scene[supports[i]]["cls"] == target)

    if task.appliance is not None and task.appliance not in holders:
        return []
    if code == "LoiL":
        return [{"object": o, "lamp": lamp} for o in carried for lamp in LAMPS if lamp in items]
    if code == "SaP":
        return [{"object": o, "container": c, "receptacle": r}
                for o in carried if not is_container(o)
                for c in carried if is_container(c) and o in objects_for(c)
                for r in targets(c)]
    if code == "P2P":
        return [{"object": o, "receptacle": r} for o in carried if len(items[o]) >= 2
                for r in targets(o) if max(holding(o, r).values(), default=0) < 2]
    needs = _STATE_AFFORDANCE.get(task.state)
    return [{"object": o, "receptacle": r} for o in carried
            if needs is None or needs in scene[items[o][0]]["affordances"]
            for r in targets(o) if not holding(o, r)]


def choose(choices: list[Params], rng: random.Random) -> Params:
    """An object class uniformly, then one of its choices: no class dominates because it
    fits in many receptacles."""
    classes = sorted({c["object"] for c in choices})
    obj = rng.choice(classes)
    return rng.choice([c for c in choices if c["object"] == obj])
