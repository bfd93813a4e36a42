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
"""

from .catalog import (AFFORDANCES, affordances_of, floor_plans, is_receptacle_class, objects_for,
                      receptacles_for, room_type_of, room_types, split_of, support_relation,
                      task_room_types)
from .model import ADJACENT, LAYERS, SceneGraph
from .rooms import load_room, room_data, scene_statistics

__all__ = ["ADJACENT", "AFFORDANCES", "LAYERS", "SceneGraph", "affordances_of", "floor_plans",
           "is_receptacle_class", "load_room", "objects_for", "receptacles_for", "room_data",
           "room_type_of", "room_types", "scene_statistics", "split_of", "support_relation",
           "task_room_types"]
