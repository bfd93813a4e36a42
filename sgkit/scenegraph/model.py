"""A hierarchical 3D scene graph: building -> room -> place -> receptacle -> object.

Thesis 2.2: Armeni et al.'s 3D scene graph stacks buildings, rooms and objects; Rosinol et
al.'s dynamic scene graphs add a layer of *places* (where an agent can stand) between rooms and
objects. SGPlan's agent moves between receptacle locations (thesis 3.1.2, Table 4), so here a
place is the pose the agent takes to reach one receptacle, and receptacles sit between places
and the objects they support.

The graph is a ``networkx.DiGraph`` (``SceneGraph.graph``) whose tree edges point from parent
to child and carry a ``relation``, read "child <relation> parent":

=============  ==========================  =================================================
relation       edge                         meaning
=============  ==========================  =================================================
in building    building -> room             the room belongs to the building
in room        room -> place                the place lies in the room
at             place -> receptacle/object   reached from that place (a receptacle, or an
                                            object standing on the floor such as a floor lamp)
in / on        receptacle -> object         support: in a fridge, on a table (also an object
                                            in or on a receptacle object: an apple in a bowl)
=============  ==========================  =================================================

and ``adjacent`` edges, both ways, join rooms that share a door. Every edge also has a
``distance``: between the two nodes' positions when both have one, else ``None``.

Every node has ``layer``, ``cls`` (an AI2-THOR class, a room type, ``Place``, ``Building``),
``position`` and ``size`` (``(x, y, z)`` metres, y up as in AI2-THOR, or ``None``) and
``affordances`` (a frozenset of names from ``catalog.AFFORDANCES``); loaders add more keys.

Classes come from the AI2-THOR catalog, which says what each affords. A scene from another
source (Gibson's buildings in Taskography, :mod:`sgkit.scenegraph.taskography`) passes its
receptacles' and objects' ``affordances`` itself, its classes unchecked, and a receptacle
then says in ``supports`` whether what it holds is ``in`` or ``on`` it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator

import networkx as nx

from .catalog import affordances_of, is_receptacle_class, support_relation

LAYERS = ("building", "room", "place", "receptacle", "object")
ADJACENT = "adjacent"

Vector = tuple[float, float, float]


class SceneGraph:
    """A scene graph under construction or query; node names are unique across layers."""

    def __init__(self, name: str = "scene") -> None:
        self.graph = nx.DiGraph(name=name)

    # --- building the graph ------------------------------------------------------------------

    def _add(self, name: str, layer: str, cls: str, parent: str | None, relation: str,
             position: Vector | None, size: Vector | None, affordances: frozenset[str],
             attrs: dict) -> str:
        if name in self.graph:
            raise ValueError(f"scene graph already has a node named {name!r}")
        self.graph.add_node(name, layer=layer, cls=cls,
                            position=None if position is None else tuple(position),
                            size=None if size is None else tuple(size),
                            affordances=affordances, **attrs)
        if parent is not None:
            self.graph.add_edge(parent, name, relation=relation,
                                distance=self._distance_or_none(parent, name))
        return name

    def _expect(self, name: str, layers: tuple[str, ...], role: str) -> None:
        """A ValueError unless ``name`` is a node of one of ``layers``."""
        if name not in self.graph:
            raise ValueError(f"unknown {role} {name!r}")
        if self.layer_of(name) not in layers:
            raise ValueError(f"{name!r} is a {self.layer_of(name)}, not a {role}")

    def add_building(self, name: str = "building", **attrs) -> str:
        return self._add(name, "building", "Building", None, "", None, None, frozenset(), attrs)

    def add_room(self, name: str, room_type: str, building: str,
                 position: Vector | None = None, size: Vector | None = None, **attrs) -> str:
        self._expect(building, ("building",), "building")
        return self._add(name, "room", room_type, building, "in building",
                         position, size, frozenset(), attrs)

    def add_place(self, name: str, room: str, position: Vector | None = None, **attrs) -> str:
        self._expect(room, ("room",), "room")
        return self._add(name, "place", "Place", room, "in room",
                         position, None, frozenset(), attrs)

    def add_receptacle(self, name: str, cls: str, place: str, position: Vector | None = None,
                       size: Vector | None = None, affordances: frozenset[str] | None = None,
                       **attrs) -> str:
        """A receptacle of class ``cls`` (Fridge, CounterTop, ...) reached from ``place``;
        with ``affordances``, of a class outside the AI2-THOR catalog (module docstring)."""
        self._expect(place, ("place",), "place")
        if affordances is None and not is_receptacle_class(cls):
            raise ValueError(f"{cls!r} is not a receptacle class")
        return self._add(name, "receptacle", cls, place, "at", position, size,
                         affordances_of(cls) if affordances is None else affordances, attrs)

    def add_object(self, name: str, cls: str, receptacle: str, position: Vector | None = None,
                   size: Vector | None = None, affordances: frozenset[str] | None = None,
                   **attrs) -> str:
        """An object of class ``cls`` in or on ``receptacle``.

        The support may also be a receptacle object (an apple in a bowl) or a place, for what
        stands on the floor and is in no receptacle (a floor lamp). Without a position of its
        own, an object takes its support's: that is where a robot would look for it. With
        ``affordances`` the class is not looked up in the AI2-THOR catalog.
        """
        if affordances is None:
            affordances = affordances_of(cls)
        relation = self._support(receptacle)
        if position is None:
            position = self.graph.nodes[receptacle]["position"]
        return self._add(name, "object", cls, receptacle, relation,
                         position, size, affordances, attrs)

    def _support(self, support: str) -> str:
        """The relation of an object to ``support``, or a ValueError if nothing can go there."""
        self._expect(support, ("receptacle", "object", "place"), "receptacle")
        node = self.graph.nodes[support]
        if node["layer"] == "place":
            return "at"
        if node["layer"] == "object" and "receptacle_object" not in node["affordances"]:
            raise ValueError(f"{support!r} ({node['cls']}) cannot hold other objects")
        return node.get("supports") or support_relation(node["cls"])

    def move(self, obj: str, support: str) -> None:
        """Put object ``obj`` in or on another support (a plan's put action, say)."""
        self._expect(obj, ("object",), "object")
        if support == obj or support in self.descendants(obj):
            raise ValueError(f"cannot put {obj!r} inside itself")
        relation = self._support(support)
        self.graph.remove_edge(self.parent(obj), obj)
        self.graph.nodes[obj]["position"] = self.graph.nodes[support]["position"]
        self.graph.add_edge(support, obj, relation=relation,
                            distance=self._distance_or_none(support, obj))

    def connect_rooms(self, a: str, b: str, distance: float | None = None) -> None:
        """Join two rooms by a door (an ``adjacent`` edge each way); the distance defaults to
        that between the rooms' positions."""
        self._expect(a, ("room",), "room")
        self._expect(b, ("room",), "room")
        if distance is None:
            distance = self._distance_or_none(a, b)
        self.graph.add_edge(a, b, relation=ADJACENT, distance=distance)
        self.graph.add_edge(b, a, relation=ADJACENT, distance=distance)

    # --- queries -----------------------------------------------------------------------------

    def __contains__(self, name: object) -> bool:
        return name in self.graph

    def __len__(self) -> int:
        return self.graph.number_of_nodes()

    def __iter__(self) -> Iterator[str]:
        return iter(self.graph)

    def __getitem__(self, name: str) -> dict:
        """The attributes of node ``name`` (layer, cls, position, size, affordances, ...)."""
        self._check(name)
        return self.graph.nodes[name]

    def _check(self, name: str) -> None:
        if name not in self.graph:
            raise KeyError(f"no node named {name!r} in the scene graph")

    def layer_of(self, name: str) -> str:
        return self[name]["layer"]

    def relation(self, parent: str, child: str) -> str:
        return self.graph.edges[parent, child]["relation"]

    def parent(self, name: str) -> str | None:
        """The node one layer up that holds ``name`` (``None`` for a building)."""
        return next((p for p in self.graph.predecessors(name)
                     if self.graph.edges[p, name]["relation"] != ADJACENT), None)

    def children(self, name: str) -> list[str]:
        return [c for c in self.graph.successors(name)
                if self.graph.edges[name, c]["relation"] != ADJACENT]

    def ancestors(self, name: str) -> list[str]:
        """Everything that supports ``name``, nearest first, up to the building."""
        self._check(name)
        chain, node = [], self.parent(name)
        while node is not None:
            chain.append(node)
            node = self.parent(node)
        return chain

    def descendants(self, name: str) -> list[str]:
        """Everything ``name`` holds, breadth first (a room's places, receptacles, objects)."""
        self._check(name)
        found, frontier = [], [name]
        while frontier:
            frontier = [c for node in frontier for c in self.children(node)]
            found += frontier
        return found

    def nodes(self, layer: str | None = None) -> list[str]:
        """The nodes of one layer (all nodes if ``layer`` is None), in insertion order."""
        if layer is not None and layer not in LAYERS:
            raise ValueError(f"unknown layer {layer!r}; layers are {', '.join(LAYERS)}")
        return [n for n, data in self.graph.nodes(data=True)
                if layer is None or data["layer"] == layer]

    def layers(self) -> Iterator[tuple[str, list[str]]]:
        """(layer, its nodes) from the building down to the objects."""
        for layer in LAYERS:
            yield layer, self.nodes(layer)

    def by_class(self, cls: str) -> list[str]:
        """The nodes of class ``cls`` (e.g. every Drawer), in insertion order."""
        return [n for n, data in self.graph.nodes(data=True) if data["cls"] == cls]

    def adjacent_rooms(self, room: str) -> list[str]:
        self._expect(room, ("room",), "room")
        return [r for r in self.graph.successors(room)
                if self.graph.edges[room, r]["relation"] == ADJACENT]

    def support_closure(self, names: Iterable[str]) -> SceneGraph:
        """The scene graph restricted to ``names`` and everything that supports them.

        This is the part of a scene that a task about these objects needs to mention: the
        objects, what they are in or on, where the agent stands to reach them, and the rooms
        and building above (thesis 2.2: a full scene graph holds all objects regardless of
        the query).
        """
        keep = set()
        for name in names:
            keep.add(name)
            keep.update(self.ancestors(name))
        closure = SceneGraph(self.graph.graph.get("name", "scene"))
        closure.graph = self.graph.subgraph(keep).copy()
        return closure

    def distance(self, a: str, b: str) -> float:
        """The straight-line distance in metres between two nodes' positions."""
        d = self._distance_or_none(a, b)
        if d is None:
            raise ValueError(f"{a!r} or {b!r} has no position")
        return d

    def _distance_or_none(self, a: str, b: str) -> float | None:
        pa, pb = self[a]["position"], self[b]["position"]
        return None if pa is None or pb is None else math.dist(pa, pb)

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(nodes)} {layer}" for layer, nodes in self.layers())
        return f"SceneGraph({self.graph.graph.get('name', 'scene')!r}: {counts})"
