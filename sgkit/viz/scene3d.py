"""A scene graph in 3D with meshcat: receptacles, objects, the robot walking a plan (thesis 2.2).

A 3D scene graph is metric: its nodes have positions in the room (thesis 2.2, after Armeni et
al. and Rosinol et al.), and seeing them is the quickest way to understand why a kitchen
task takes the steps it does. This module draws a :class:`~sgkit.scenegraph.SceneGraph` with
`meshcat <https://github.com/rdeits/meshcat-python>`_, a three.js viewer driven from Python:

* every receptacle is a translucent box at its AI2-THOR position (an object with no
  size of its own gets a default for its class, :data:`SIZES`), every object a small box
  on top of its support (``on``) or inside it (``in``), every place a tile on the floor,
  the robot a cylinder at its place, every room with a size its footprint (a flat tile
  at its height: a building of several floors shows them stacked), and names float above
  as labels;
* :func:`animate_plan` turns the scenes a plan passes through (``plan_scenes`` in
  :mod:`sgkit.scenegraph.pddl`) into a meshcat animation: one keyframe per state, the
  robot gliding from place to place and the objects it carries riding on top of it;
* :func:`static_html` writes all of it as one self-contained page, meshcat's JavaScript
  bundle included, that opens offline in any browser; :func:`show_scene` shows that page
  in a notebook cell.

meshcat normally sends its drawing commands to a viewer server over ZeroMQ. A page needs
none: :class:`Recorder` takes the server's place and keeps the commands, so drawing, saving
and showing a scene work without a server, a browser or a network. Pass a ``vis`` made
with ``meshcat.Visualizer()`` instead to draw into a live viewer.

AI2-THOR's y axis points up, meshcat's z axis does; :func:`to_meshcat` swaps the two, which
also turns Unity's left-handed axes into meshcat's right-handed ones.
"""

from __future__ import annotations

import base64
import html
import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import meshcat.transformations as tf
import numpy as np
import umsgpack
from meshcat.animation import Animation

from ..scenegraph.model import SceneGraph, Vector
from ..scenegraph.pddl import AGENT_AT, HELD

# Box sizes (x, y, z) in metres, y up, for classes whose size the scene does not record:
# rough sizes of the AI2-THOR models, enough to tell a fridge from a drawer.
SIZES: dict[str, Vector] = {
    "ArmChair": (0.8, 0.8, 0.8), "BathtubBasin": (1.4, 0.4, 0.7), "Bed": (1.6, 0.6, 2.0),
    "Cabinet": (0.5, 0.6, 0.45), "CoffeeMachine": (0.25, 0.35, 0.3),
    "CoffeeTable": (1.0, 0.45, 0.6), "CounterTop": (1.2, 0.08, 0.6), "Desk": (1.2, 0.75, 0.6),
    "DiningTable": (1.4, 0.75, 0.9), "Drawer": (0.45, 0.15, 0.45), "Dresser": (1.0, 0.8, 0.5),
    "Fridge": (0.75, 1.8, 0.7), "GarbageCan": (0.3, 0.45, 0.3), "Microwave": (0.5, 0.3, 0.35),
    "Shelf": (0.8, 0.05, 0.3), "SideTable": (0.5, 0.6, 0.5), "SinkBasin": (0.5, 0.15, 0.4),
    "Sofa": (2.0, 0.8, 0.9), "StoveBurner": (0.25, 0.04, 0.25), "TVStand": (1.2, 0.5, 0.4),
    "Toaster": (0.25, 0.2, 0.15), "Toilet": (0.4, 0.7, 0.6),
    "BaseballBat": (0.08, 0.8, 0.08), "Box": (0.35, 0.25, 0.35), "Bowl": (0.16, 0.07, 0.16),
    "DeskLamp": (0.2, 0.45, 0.2), "FloorLamp": (0.35, 1.6, 0.35), "Kettle": (0.2, 0.25, 0.2),
    "Laptop": (0.35, 0.03, 0.25), "Pan": (0.3, 0.06, 0.3), "Pillow": (0.5, 0.15, 0.35),
    "Plate": (0.25, 0.03, 0.25), "Pot": (0.3, 0.2, 0.3), "TennisRacket": (0.3, 0.7, 0.05),
}
DEFAULT_SIZES: dict[str, Vector] = {"receptacle": (0.5, 0.5, 0.5), "object": (0.1, 0.1, 0.1)}
COLOURS = {"receptacle": 0xf28e2b, "object": 0x59a14f, "place": 0xa0a0a0, "agent": 0x4e79a7,
           "highlight": 0xd62728, "path": 0x4e79a7, "room": 0x4e79a7}
AGENT_HEIGHT = 0.9           # metres: the AI2-THOR agent's camera height
AGENT_RADIUS = 0.15
GAP = 0.06                   # between objects side by side on one support
FRAMES_PER_STEP = 30         # one second per plan step at meshcat's 30 frames per second
ROOT = "sgkit"               # every path this module draws is under /meshcat/sgkit


# --- where things go (AI2-THOR coordinates: metres, y up) --------------------------------------

def box_size(scene: SceneGraph, node: str) -> Vector:
    """The node's recorded size, else its class's size from :data:`SIZES`, else its layer's."""
    data = scene[node]
    if data.get("size") and all(data["size"]):
        return tuple(data["size"])
    return SIZES.get(data["cls"], DEFAULT_SIZES.get(data["layer"], DEFAULT_SIZES["object"]))


def layout(scene: SceneGraph) -> dict[str, Vector]:
    """The centre of every place, receptacle and object box, and of the robot (``"agent"``).

    A receptacle is centred on its recorded position, lifted to rest on the floor where the
    position is its model's base (AI2-THOR records a fridge's feet, a drawer's middle).
    Objects of one support stand side by side in a grid: on its top face, inside it, on the
    floor at a place, or on the robot's head while held.
    """
    missing = [n for layer in ("place", "receptacle") for n in scene.nodes(layer)
               if scene[n]["position"] is None]
    if missing:
        raise ValueError(f"cannot draw {missing[0]!r} in 3D: it has no position (rebuild the "
                         "scene from its room, e.g. plan_scenes(..., room=load_room(n)))")
    centres: dict[str, Vector] = {}
    for place in scene.nodes("place"):          # on its floor: 0 in a room, a storey up
        centres[place] = tuple(scene[place]["position"])
    for rec in scene.nodes("receptacle"):
        x, y, z = scene[rec]["position"]
        centres[rec] = (x, max(y, box_size(scene, rec)[1] / 2), z)
    agent_at = scene.graph.graph.get(AGENT_AT)
    if agent_at in centres:
        x, y, z = centres[agent_at]
        centres["agent"] = (x, y + AGENT_HEIGHT / 2, z)
    for support in scene.nodes("place") + scene.nodes("receptacle"):
        _place_objects(scene, support, centres)
    return centres


def _place_objects(scene: SceneGraph, support: str, centres: dict[str, Vector]) -> None:
    """Lay out the objects ``support`` holds, then what those hold in turn."""
    groups: dict[str, list[str]] = {}
    for child in scene.children(support):
        if scene.layer_of(child) == "object":
            groups.setdefault(scene.relation(support, child), []).append(child)
    for relation, items in groups.items():
        base = _base(scene, support, relation, centres)
        for item, (dx, dz) in zip(items, _grid([box_size(scene, i) for i in items])):
            lift = 0.0 if relation == "in" else box_size(scene, item)[1] / 2
            centres[item] = (base[0] + dx, base[1] + lift, base[2] + dz)
            _place_objects(scene, item, centres)


def _base(scene: SceneGraph, support: str, relation: str, centres: dict[str, Vector]) -> Vector:
    """Where a support's objects go: its centre for ``in``, else the surface they stand on."""
    x, y, z = centres[support]
    if relation == HELD:
        return (x, y + AGENT_HEIGHT, z)
    if scene.layer_of(support) == "place" or relation == "in":
        return (x, y, z)
    return (x, y + box_size(scene, support)[1] / 2, z)


def _grid(sizes: list[Vector]) -> list[tuple[float, float]]:
    """(x, z) offsets that set boxes of these sizes side by side in a square grid."""
    columns = math.ceil(math.sqrt(len(sizes)))
    cell = max(max(w, d) for w, _, d in sizes) + GAP
    rows = math.ceil(len(sizes) / columns)
    return [((i % columns - (columns - 1) / 2) * cell, (i // columns - (rows - 1) / 2) * cell)
            for i in range(len(sizes))]


def to_meshcat(v: Vector) -> np.ndarray:
    """AI2-THOR (x, y up, z) as meshcat (x, y, z up)."""
    x, y, z = v
    return np.array([x, z, y], dtype=float)


# --- a visualizer that needs no server ---------------------------------------------------------

class Recorder:
    """A stand-in for meshcat's viewer window that keeps the drawing commands.

    ``meshcat.Visualizer(window=Recorder())`` draws as usual; :meth:`get_scene`, which
    ``Visualizer.static_html()`` calls, replays the commands, in order, in a page that
    carries meshcat's viewer bundle.
    """

    def __init__(self, title: str = "sgkit scene") -> None:
        self.commands: list[bytes] = []
        self.title = title

    def send(self, command) -> None:
        self.commands.append(umsgpack.packb(command.lower()))

    def get_scene(self) -> str:
        return page(self.commands, self.title)


def viewer_bundle() -> str:
    """meshcat's viewer (three.js included) as one JavaScript file, from the installed package."""
    bundle = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    if not bundle.is_file():
        raise FileNotFoundError(f"meshcat's viewer bundle is missing ({bundle}): "
                                "reinstall the meshcat package")
    return bundle.read_text(encoding="utf-8")


def page(commands: Sequence[bytes], title: str = "sgkit scene") -> str:
    """A self-contained HTML page that builds a meshcat viewer and replays ``commands``.

    The commands are embedded as base64 strings and decoded synchronously, so they run in
    the order they were drawn; nothing is fetched from anywhere.
    """
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    return f"""<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{html.escape(title)}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_bundle()}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
for (const command of {encoded}) {{
    viewer.handle_command_bytearray(Uint8Array.from(atob(command), c => c.charCodeAt(0)));
}}
</script>
</body>
</html>
"""


def visualizer(title: str = "sgkit scene") -> meshcat.Visualizer:
    """A meshcat visualizer that records instead of sending: no server, no browser."""
    return meshcat.Visualizer(window=Recorder(title))


# --- drawing -------------------------------------------------------------------------------------

class _Sprite(mg.Object):
    """A three.js sprite: a picture that always faces the camera (here, a name)."""
    _type = "Sprite"


class _SpriteMaterial(mg.GenericMaterial):
    _type = "SpriteMaterial"


def _label(text: str) -> _Sprite:
    """A name drawn by meshcat's viewer onto a canvas texture (its ``_text`` texture type)."""
    texture = mg.GenericTexture({"type": "_text", "text": text, "font_size": 40,
                                 "font_face": "sans-serif"})
    return _Sprite(mg.Box([1, 1, 1]), _SpriteMaterial(map=texture, transparent=True,
                                                       depthWrite=False))


def _box(size: Vector, colour: int, opacity: float = 1.0) -> tuple[mg.Box, mg.Material]:
    w, h, d = size
    return mg.Box([w, d, h]), mg.MeshLambertMaterial(color=colour, opacity=opacity)


def _at(v: Vector) -> np.ndarray:
    return tf.translation_matrix(to_meshcat(v))


def draw_scene(scene: SceneGraph, vis: meshcat.Visualizer | None = None, labels: bool = True,
               highlight: Iterable[str] = ()) -> meshcat.Visualizer:
    """Draw ``scene`` under ``/meshcat/sgkit`` (replacing an earlier drawing), centred on the
    origin, where meshcat's camera looks, and aim the camera to see all of it.

    ``highlight`` names nodes to draw in red (the goal objects, say). Returns the
    visualizer: a new recording one (:func:`visualizer`) unless ``vis`` is given.
    """
    vis = vis if vis is not None else visualizer(scene.graph.graph.get("name", "sgkit scene"))
    highlighted = set(highlight)
    unknown = sorted(highlighted - set(scene.nodes()))
    if unknown:
        raise ValueError(f"highlight names nodes the scene has not: {', '.join(unknown[:3])}")
    centres = layout(scene)
    root = vis[ROOT]
    root.delete()
    root.set_transform(tf.translation_matrix(-to_meshcat(_floor_centre(centres.values()))))
    for room in scene.nodes("room"):
        if scene[room]["position"] is not None and scene[room]["size"] is not None:
            width, _, depth = scene[room]["size"]
            root["rooms"][room].set_object(*_box((width, 0.005, depth), COLOURS["room"], 0.15))
            root["rooms"][room].set_transform(_at(scene[room]["position"]))
    for place in scene.nodes("place"):
        root["places"][place].set_object(*_box((0.3, 0.01, 0.3), COLOURS["place"], 0.8))
        root["places"][place].set_transform(_at(centres[place]))
    for layer, opacity in (("receptacle", 0.35), ("object", 1.0)):
        for node in scene.nodes(layer):
            colour = COLOURS["highlight"] if node in highlighted else COLOURS[layer]
            frame = root[layer + "s"][node]
            frame["box"].set_object(*_box(box_size(scene, node), colour, opacity))
            frame.set_transform(_at(centres[node]))
            if labels:
                _draw_label(frame["label"], node, box_size(scene, node), layer)
    if "agent" in centres:
        body = root["agent"]["body"]
        body.set_object(mg.Cylinder(AGENT_HEIGHT, AGENT_RADIUS),
                        mg.MeshLambertMaterial(color=COLOURS["agent"]))
        # a three.js cylinder stands on its y axis; meshcat's up is z
        body.set_transform(tf.rotation_matrix(math.pi / 2, [1, 0, 0]))
        root["agent"].set_transform(_at(centres["agent"]))
    _aim_camera(vis, centres.values())
    return vis


def _draw_label(frame: meshcat.Visualizer, name: str, size: Vector, layer: str) -> None:
    scale = 0.8 if layer == "receptacle" else 0.3
    frame.set_object(_label(name))
    frame.set_transform(tf.translation_matrix([0, 0, size[1] / 2 + 0.08])
                        @ np.diag([scale, scale, scale, 1.0]))


def _floor_centre(points: Iterable[Vector]) -> Vector:
    """The middle of the points' bounding box, on the floor."""
    xs, _, zs = zip(*points)
    return ((min(xs) + max(xs)) / 2, 0.0, (min(zs) + max(zs)) / 2)


def _aim_camera(vis: meshcat.Visualizer, points: Iterable[Vector]) -> None:
    """Back the default camera off far enough to see the whole scene from above one side.

    meshcat's camera frame is y-up, so (0, up, back) there is above and south of the centre.
    """
    xs, _, zs = zip(*points)
    extent = max(max(xs) - min(xs), max(zs) - min(zs), 2.0)
    vis["/Cameras/default/rotated/<object>"].set_property("position",
                                                          [0.0, 1.0 * extent, 0.5 * extent])


def animate_plan(steps: Sequence[SceneGraph], vis: meshcat.Visualizer,
                 frames_per_step: int = FRAMES_PER_STEP, play: bool = True) -> Animation:
    """Animate the states a plan passes through: one keyframe per state, ``frames_per_step``
    frames apart, for the robot and for every object that moves at some point.

    ``steps`` is the scene before the plan and after each step, as ``plan_scenes`` returns
    it, so the animation has ``len(plan) + 1`` keyframes; meshcat glides between them. The
    robot's route is drawn on the floor. Call :func:`draw_scene` on ``steps[0]`` first.
    """
    if not steps:
        raise ValueError("no scenes to animate: pass the scenes before and after each step")
    layouts = [layout(scene) for scene in steps]
    if any("agent" not in centres for centres in layouts):
        raise ValueError(f"a scene does not say where the robot is (graph attribute {AGENT_AT!r})")
    objects = steps[0].nodes("object")
    moving = [o for o in objects if any(centres[o] != layouts[0][o] for centres in layouts)]
    animation = Animation()
    for k, centres in enumerate(layouts):
        with animation.at_frame(vis, k * frames_per_step) as frame:
            frame[ROOT]["agent"].set_transform(_at(centres["agent"]))
            for obj in moving:
                frame[ROOT]["objects"][obj].set_transform(_at(centres[obj]))
    _draw_route(vis, [centres["agent"] for centres in layouts])
    vis.set_animation(animation, play=play)
    return animation


def _draw_route(vis: meshcat.Visualizer, stops: list[Vector]) -> None:
    """The robot's route as a line just above the floor, through the places it stops at."""
    points = np.array([to_meshcat((x, 0.02, z)) for x, _, z in stops], dtype=np.float32).T
    vis[ROOT]["route"].set_object(mg.Line(mg.PointsGeometry(points),
                                          mg.LineBasicMaterial(color=COLOURS["path"],
                                                               linewidth=3)))


# --- pages and notebooks -------------------------------------------------------------------------

def _draw(scene: SceneGraph | Sequence[SceneGraph], vis: meshcat.Visualizer | None,
          labels: bool, highlight: Iterable[str], frames_per_step: int) -> meshcat.Visualizer:
    """Draw a scene, or the first of a plan's scenes and the plan's animation."""
    steps = [scene] if isinstance(scene, SceneGraph) else list(scene)
    if not steps:
        raise ValueError("no scene to draw")
    vis = draw_scene(steps[0], vis, labels, highlight)
    if len(steps) > 1:
        animate_plan(steps, vis, frames_per_step)
    return vis


def static_html(scene: SceneGraph | Sequence[SceneGraph], labels: bool = True,
                highlight: Iterable[str] = (), frames_per_step: int = FRAMES_PER_STEP,
                vis: meshcat.Visualizer | None = None) -> str:
    """One self-contained HTML page of the scene (or of a plan's scenes, animated).

    The page carries meshcat's viewer bundle and the drawing, so the file opens offline.
    ``scene`` is one scene graph, or the scenes a plan passes through (``plan_scenes``).
    With a live ``vis`` the page comes from its server, with whatever else it shows.
    """
    return _draw(scene, vis, labels, highlight, frames_per_step).static_html()


def show_scene(scene: SceneGraph | Sequence[SceneGraph], height: int = 480, labels: bool = True,
               highlight: Iterable[str] = (), frames_per_step: int = FRAMES_PER_STEP,
               vis: meshcat.Visualizer | None = None):
    """The 3D view for a notebook cell: the :func:`static_html` page in an iframe, or, with a
    live ``vis``, that viewer's own cell."""
    from IPython.display import HTML

    drawn = _draw(scene, vis, labels, highlight, frames_per_step)
    if vis is not None and not isinstance(vis.window, Recorder):
        return drawn.jupyter_cell(height=height)
    return HTML(f'<div style="height: {height}px; width: 100%"><iframe srcdoc='
                f'"{html.escape(drawn.static_html(), quote=True)}" '
                'style="width: 100%; height: 100%; border: none"></iframe></div>')
