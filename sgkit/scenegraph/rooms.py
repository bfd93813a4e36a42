"""The 120 AI2-THOR rooms of SGPlan (thesis 3.1.1) as scene graphs.

Each floor plan was imported from ALFWorld by ``scripts/import_alfworld_scenes.py`` into
``data/sgplan/scenes/FloorPlan<n>.json``: the receptacles with their positions and the agent
pose that reaches each of them, the object classes the room holds, and the reachable floor.
:func:`load_room` turns one into a :class:`SceneGraph` with a building, one room, one place per
receptacle (as ALFWorld's agent goes to receptacle locations) and the receptacles. The rooms
ship *without* object instances: a task generator samples those per task with
:meth:`SceneGraph.add_object`, choosing receptacles from :func:`~.catalog.receptacles_for`.
"""

from __future__ import annotations

import json
from functools import cache

from .catalog import SCENES_DIR, floor_plans, room_type_of, split_of
from .model import SceneGraph


@cache
def room_data(floor_plan: int) -> dict:
    """The imported record of one floor plan (shared: do not modify)."""
    room_type_of(floor_plan)
    return json.loads((SCENES_DIR / f"FloorPlan{floor_plan}.json").read_text())


def floor_cells(floor: dict) -> tuple[tuple[float, float], ...]:
    """The reachable (x, z) grid points of a room, from the imported character map."""
    x0, z0 = floor["origin"]
    step = floor["step"]
    return tuple((x0 + i * step, z0 + j * step)
                 for j, row in enumerate(floor["rows"])
                 for i, char in enumerate(row) if char == "#")


def room_name(floor_plan: int) -> str:
    return f"floorplan{floor_plan}"


def load_room(floor_plan: int, graph: SceneGraph | None = None, prefix: str = "") -> SceneGraph:
    """The scene graph of one AI2-THOR floor plan (1-30, 201-230, 301-330, 401-430).

    With ``graph`` the room is added to it (under its building, created if missing), which is
    how several rooms make a house; ``prefix`` keeps node names unique there. The room node
    knows its ``floor_plan``, ``split``, the object ``classes`` AI2-THOR puts in it, and its
    reachable ``floor`` points; its position and size are those of the reachable floor's
    bounding box. Places carry the agent's ``rotation`` and camera ``horizon`` in degrees.
    """
    data = room_data(floor_plan)
    graph = graph if graph is not None else SceneGraph(f"FloorPlan{floor_plan}")
    building = "building"
    if building not in graph:
        graph.add_building(building)
    floor = floor_cells(data["floor"])
    step = data["floor"]["step"]
    xs, zs = [x for x, _ in floor], [z for _, z in floor]
    room = graph.add_room(
        prefix + room_name(floor_plan), room_type_of(floor_plan), building,
        position=((min(xs) + max(xs)) / 2, 0.0, (min(zs) + max(zs)) / 2),
        size=(max(xs) - min(xs) + step, 0.0, max(zs) - min(zs) + step),
        floor_plan=floor_plan, split=split_of(floor_plan),
        classes=tuple(data["classes"]), floor=floor)
    for rec in data["receptacles"]:
        x, z, rotation, horizon = rec["place"]
        place = graph.add_place(prefix + "place_" + rec["name"], room, (x, 0.0, z),
                                rotation=rotation, horizon=horizon)
        graph.add_receptacle(prefix + rec["name"], rec["class"], place, rec["position"],
                             thor_id=rec["thor_id"])
    return graph


def scene_statistics() -> "pd.DataFrame":
    """Per room type: floor plans, receptacles per scene (mean, min, max), distinct receptacle
    classes, object classes per scene (mean) and reachable floor area per scene (mean, m^2)."""
    import pandas as pd     # only for this table: loading rooms should not pay for pandas

    rows = []
    for number in floor_plans():
        data = room_data(number)
        cells = floor_cells(data["floor"])
        rows.append({"room type": room_type_of(number),
                     "receptacles": len(data["receptacles"]),
                     "receptacle classes": {r["class"] for r in data["receptacles"]},
                     "object classes": len(data["classes"]),
                     "floor m2": len(cells) * data["floor"]["step"] ** 2})
    per_scene = pd.DataFrame(rows).groupby("room type")
    return pd.DataFrame({
        "floor plans": per_scene.size(),
        "receptacles mean": per_scene["receptacles"].mean().round(1),
        "receptacles min": per_scene["receptacles"].min(),
        "receptacles max": per_scene["receptacles"].max(),
        "receptacle classes": per_scene["receptacle classes"].agg(lambda s: len(set().union(*s))),
        "object classes mean": per_scene["object classes"].mean().round(1),
        "floor m2 mean": per_scene["floor m2"].mean().round(1),
    })
