"""Drawing a 3D scene graph as layers: building, rooms, places, receptacles, objects (thesis 2.2).

Thesis 2.2 describes a 3D scene graph as a stack of layers, each a level of abstraction above
the next. The drawing keeps that picture: one horizontal band per layer, building at the top,
every node placed above the middle of what it holds, so each room's places, receptacles and
objects sit under it as a tree. An object in or on another object (an apple in a bowl)
stays in the object band, a little lower than its support, and rooms that share a door are
joined by a dashed bracket.

Two questions come up again and again and get their own arguments:

* *which objects matter?* ``scores`` colours the nodes by a number, such as the importance
  PLOI's network gives each object (thesis 3.2), with a colour bar;
* *which did something use?* ``highlight`` rings a set of nodes and fades the rest: the
  objects pruning kept, or the nodes a plan touches (:func:`plan_nodes`).

:func:`draw_scene_graph` returns a :class:`SceneDrawing`, which holds the figure and axes and
where each node went, so a notebook can draw more on top and a test can check what was drawn.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.colorbar import Colorbar
from matplotlib.colors import Normalize, to_rgba
from matplotlib.figure import Figure

from ..scenegraph.model import LAYERS, SceneGraph
from ..scenegraph.pddl import HELD
from ..validate.plans import read_step

LAYER_COLOURS = {"building": "#555555", "room": "#4e79a7", "place": "#a0a0a0",
                 "receptacle": "#f28e2b", "object": "#59a14f"}
NODE_SIZES = {"building": 320, "room": 220, "place": 50, "receptacle": 110, "object": 70}
UNSCORED = "#d9d9d9"          # nodes a score dict says nothing about (rooms, places, ...)
FADED_ALPHA = 0.25            # nodes outside the highlighted set
NESTING_DROP = 0.3            # how much lower an object in an object is drawn than its support
DOOR_RISE, DOOR_STACK = 0.4, 0.08   # height of a door's bracket above the rooms, and spacing
LABELLED = ("building", "room", "receptacle", "object")

Point = tuple[float, float]


@dataclass
class SceneDrawing:
    """What :func:`draw_scene_graph` drew.

    ``layers`` has one scatter collection per non-empty layer, its points in the order of
    ``scene.nodes(layer)``; ``highlight`` rings the highlighted nodes (None without any).
    """

    figure: Figure
    axes: Axes
    positions: dict[str, Point]
    layers: dict[str, PathCollection]
    highlight: PathCollection | None = None
    colorbar: Colorbar | None = None

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(c.get_offsets())} {layer}" for layer, c in self.layers.items())
        return f"SceneDrawing({counts})"


def layered_positions(scene: SceneGraph) -> dict[str, Point]:
    """Where each node goes: y is its layer's band, x the middle of the leaves below it.

    Leaves (nodes holding nothing) take consecutive x slots in depth-first order, so a
    subtree occupies one contiguous stretch and no tree edges cross.
    """
    band = {layer: float(len(LAYERS) - 1 - i) for i, layer in enumerate(LAYERS)}
    positions: dict[str, Point] = {}
    next_slot = 0

    def place(node: str, nesting: int) -> float:
        nonlocal next_slot
        children = scene.children(node)
        layer = scene.layer_of(node)
        if children:
            xs = [place(c, nesting + 1 if scene.layer_of(c) == layer else 0) for c in children]
            x = (xs[0] + xs[-1]) / 2
        else:
            x, next_slot = float(next_slot), next_slot + 1
        positions[node] = (x, band[layer] - NESTING_DROP * nesting)
        return x

    for root in scene.nodes():
        if scene.parent(root) is None:
            place(root, 0)
    return positions


def plan_nodes(actions: Iterable[str], scene: SceneGraph) -> set[str]:
    """The scene graph nodes a plan names: every argument of its steps that is a node.

    ``actions`` are plan steps as strings, ``"(pickup-object robot place_1 apple_1 fridge_1)"``,
    as :attr:`PlanResult.actions` gives them; arguments that are no node (the robot) are
    left out.
    """
    touched = set()
    for action in actions:
        step = read_step(action)
        if step is None:
            raise ValueError(f"not a plan step: {action!r}")
        touched.update(arg for arg in step[1] if arg in scene)
    return touched


def draw_scene_graph(scene: SceneGraph, scores: Mapping[str, float] | None = None,
                     highlight: Iterable[str] = (), ax: Axes | None = None,
                     labels: Sequence[str] = LABELLED, cmap: str = "viridis",
                     score_range: tuple[float, float] | None = None,
                     score_label: str = "score", title: str | None = None) -> SceneDrawing:
    """Draw ``scene`` layer by layer, coloured by layer or by ``scores``.

    ``scores`` maps node names to numbers (nodes it leaves out are grey); ``score_range``
    fixes the colour scale (default: the scores' own range). ``highlight`` names nodes to
    ring while the others fade. ``labels`` lists the layers whose nodes get their names
    written (places are left out by default: in SGPlan each one just repeats its
    receptacle's name). Pass ``ax`` to draw into an existing figure.
    """
    _check_names(scene, scores or {}, "scores")
    highlighted = set(highlight)
    _check_names(scene, highlighted, "highlight")
    positions = layered_positions(scene)
    width = len({x for x, _ in positions.values()})
    if ax is None:
        _, ax = plt.subplots(figsize=(min(40.0, max(6.0, 0.22 * width)), 5.0))
    norm = _score_norm(scores, score_range)
    _draw_edges(ax, scene, positions)
    layers = {}
    for layer in LAYERS:
        nodes = scene.nodes(layer)
        if not nodes:
            continue
        colours = _node_colours(nodes, layer, scores, norm, cmap, highlighted)
        xy = np.array([positions[n] for n in nodes])
        layers[layer] = ax.scatter(xy[:, 0], xy[:, 1], s=NODE_SIZES[layer], c=colours,
                                   edgecolors="white", linewidths=0.5, zorder=3)
        if layer in labels:
            _write_labels(ax, nodes, positions, layer)
    rings = None
    if highlighted:
        xy = np.array([positions[n] for n in scene.nodes() if n in highlighted])
        rings = ax.scatter(xy[:, 0], xy[:, 1], s=260, facecolors="none", edgecolors="#d62728",
                           linewidths=2.0, zorder=4)
    colorbar = None
    if norm is not None:
        mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        colorbar = ax.figure.colorbar(mappable, ax=ax, label=score_label, fraction=0.03, pad=0.01)
    _style_axes(ax, title if title is not None else scene.graph.graph.get("name", "scene"))
    return SceneDrawing(ax.figure, ax, positions, layers, rings, colorbar)


def _check_names(scene: SceneGraph, names: Iterable[str], argument: str) -> None:
    unknown = sorted(n for n in names if n not in scene)
    if unknown:
        raise ValueError(f"{argument} names nodes the scene graph does not have: "
                         f"{', '.join(unknown[:3])}")


def _score_norm(scores: Mapping[str, float] | None,
                score_range: tuple[float, float] | None) -> Normalize | None:
    if not scores:
        return None
    low, high = score_range if score_range is not None else (min(scores.values()),
                                                             max(scores.values()))
    return Normalize(vmin=low, vmax=high if high > low else low + 1.0)


def _node_colours(nodes: list[str], layer: str, scores: Mapping[str, float] | None,
                  norm: Normalize | None, cmap: str, highlighted: set[str]) -> np.ndarray:
    """One RGBA row per node: its layer's colour or its score's, faded outside the highlight."""
    colourmap = plt.get_cmap(cmap)
    if norm is None:
        colours = np.array([to_rgba(LAYER_COLOURS[layer])] * len(nodes))
    else:
        colours = np.array([colourmap(norm(scores[n])) if n in scores else to_rgba(UNSCORED)
                            for n in nodes])
    if highlighted:
        colours[:, 3] = [1.0 if n in highlighted else FADED_ALPHA for n in nodes]
    return colours


def _draw_edges(ax: Axes, scene: SceneGraph, positions: dict[str, Point]) -> None:
    """Support edges as straight lines (a held object's in red); each door between two rooms
    as a dashed bracket above the room band, stacked so that no two coincide."""
    support, held = [], []
    for node in scene.nodes():
        parent = scene.parent(node)
        if parent is not None:
            segment = [positions[parent], positions[node]]
            (held if scene.relation(parent, node) == HELD else support).append(segment)
    ax.add_collection(LineCollection(support, colors="#bbbbbb", linewidths=0.8, zorder=1))
    if held:
        ax.add_collection(LineCollection(held, colors="#e15759", linewidths=1.5, zorder=2))
    doors = sorted({tuple(sorted((room, other), key=lambda n: positions[n][0]))
                    for room in scene.nodes("room") for other in scene.adjacent_rooms(room)},
                   key=lambda pair: positions[pair[0]][0])
    for k, (left, right) in enumerate(doors):
        (x1, y), (x2, _) = positions[left], positions[right]
        top = y + DOOR_RISE + DOOR_STACK * k
        ax.plot([x1, x1, x2, x2], [y, top, top, y], linestyle="--", linewidth=0.9,
                color=LAYER_COLOURS["room"], zorder=2)


def _write_labels(ax: Axes, nodes: list[str], positions: dict[str, Point], layer: str) -> None:
    """Names above the wide upper layers; rotated in the crowded lower ones: receptacles'
    beside the edge up to their place, objects' below the object band."""
    for node in nodes:
        x, y = positions[node]
        if layer in ("building", "room"):
            ax.annotate(node, (x, y), xytext=(0, 9), textcoords="offset points",
                        ha="center", va="bottom", fontsize=8)
        elif layer == "object":
            ax.annotate(node, (x, y), xytext=(0, -7), textcoords="offset points",
                        ha="center", va="top", rotation=90, fontsize=6)
        else:
            ax.annotate(node, (x, y), xytext=(3, 6), textcoords="offset points",
                        ha="left", va="bottom", rotation=90, fontsize=6)


def _style_axes(ax: Axes, title: str) -> None:
    """Name the bands on the y axis; the x axis means nothing and is hidden."""
    ax.set_yticks([len(LAYERS) - 1 - i for i in range(len(LAYERS))], LAYERS)
    ax.set_xticks([])
    ax.set_ylim(-1.6, len(LAYERS) - 0.4)
    ax.autoscale(axis="x")
    ax.margins(x=0.02)
    for side in ("top", "right", "bottom"):
        ax.spines[side].set_visible(False)
    ax.set_title(title)
