"""3D scene graphs (thesis 2.2) and the real AI2-THOR rooms of SGPlan (thesis 3.1.1).

``model``: :class:`SceneGraph`, the building -> room -> place -> receptacle -> object hierarchy
with its queries. ``catalog``: class affordances, the object-receptacle compatibility table,
room types and train/test splits. ``rooms``: :func:`load_room` for the 120 imported floor plans.
``pddl`` and ``taskography``: scene graphs as PDDL problems and back, for SGPlan's rooms and
for Taskography's Gibson buildings. ``prune``: SCRUB-style pruning.

>>> g = load_room(1)
>>> g.add_object("apple_1", "Apple", "fridge_1")
'apple_1'
>>> g.ancestors("apple_1")
['fridge_1', 'place_fridge_1', 'floorplan1', 'building']

``import sgkit.scenegraph`` stays light: the scene-graph class and the rooms, which need
networkx, are imported the first time one of them is asked for, so that a guided plan, which
reads a problem's scene graph out of its facts (``prune``), does not pay networkx's import
(0.16 s, a sixth of a whole ``sgkit plan`` process on a Taskography problem).
"""

from __future__ import annotations

from ..lazy import lazy_names
from .catalog import (AFFORDANCES, affordances_of, floor_plans, is_receptacle_class, objects_for,
                      receptacles_for, room_type_of, room_types, split_of, support_relation,
                      task_room_types)

_LAZY = {"ADJACENT": "model", "LAYERS": "model", "SceneGraph": "model",
         "load_room": "rooms", "room_data": "rooms", "scene_statistics": "rooms"}

__all__ = ["ADJACENT", "AFFORDANCES", "LAYERS", "SceneGraph", "affordances_of", "floor_plans",
           "is_receptacle_class", "load_room", "objects_for", "receptacles_for", "room_data",
           "room_type_of", "room_types", "scene_statistics", "split_of", "support_relation",
           "task_room_types"]
__getattr__, __dir__ = lazy_names(__name__, _LAZY)
