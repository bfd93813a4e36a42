"""Scene graphs and PDDL problems of the SGPlan domain, both ways (thesis 2.2 and 3.1.2).

A planner sees a scene graph only as the initial state of a PDDL problem (thesis 3.1.2: "the
initial logical predicates define the hierarchical support structure of the scene along
object states"). :func:`scene_problem` writes that state: every place becomes a
``location``, every receptacle and object a PDDL object whose type is its AI2-THOR class, and
every support edge a fact (``inReceptacle``, ``inObject``, ``objectAtLocation``), next to the
static class facts that ``sgkit/data/sgplan/domain.pddl`` reads (``receptacleType``,
``canContain``, affordances such as ``openable``).

The way back, :func:`problem_scene` and :func:`state_scene`, reads a set of ground atoms as
a scene graph again, so that any state a plan passes through can be drawn as a graph
(:func:`plan_scenes`). Given the room the problem was made from (``load_room(n)``), the graph
gets its positions back; without it, the places and receptacles are rebuilt from the atoms.

What a plan changes and the scene graph model has no layer for is kept as attributes: a
node's ``states`` (a frozenset of names from :data:`STATES`: ``opened``, ``hot``, ...), the
robot's place in ``graph.graph["agent_at"]``, and a held object hangs from the robot's place
by a ``held`` edge.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache

from ..pddl.model import Atom, Domain, Formula, Problem, TypedName
from .catalog import affordances_of, known_classes, objects_for
from .model import SceneGraph

AGENT = "robot"
AGENT_AT = "agent_at"          # graph attribute: the place where the robot stands
HELD = "held"                  # relation of a held object to the robot's place
LOCATION = "location"

# Affordances the domain tests with a static predicate of the same name, by the layer whose
# nodes the predicate is declared for: Table 4 opens receptacles (Openable(r)) and handles
# objects (Pickupable(o), Heatable(o), ...). A Box is openable in AI2-THOR, but no action
# opens an item, and ``(openable box_1)`` would not be well-typed (``openable`` takes a
# receptacle), so a node states only the affordances of its own layer.
STATIC_AFFORDANCES = {"receptacle": ("openable",),
                      "object": ("pickupable", "cleanable", "heatable", "coolable",
                                 "toggleable", "sliceable")}
# Node state name -> the unary fluent of the domain that says it.
STATES = {"opened": "opened", "checked": "checked", "examined": "examined",
          "clean": "isclean", "hot": "ishot", "cool": "iscool", "on": "ison",
          "toggled": "istoggled", "sliced": "issliced"}
FLUENTS = frozenset(STATES.values()) | {"atlocation", "objectatlocation", "inreceptacle",
                                        "inobject", "holds", "holdsany"}


# --- names: AI2-THOR classes as PDDL types and constants ----------------------------------

def type_name(cls: str) -> str:
    """The PDDL type of a class: ``Apple`` -> ``apple`` (PDDL names are lower case)."""
    return cls.lower()


def class_constant(cls: str) -> str:
    """The domain constant naming a class in ``objectType``/``receptacleType`` facts:
    ``Apple`` -> ``appletype`` (Table 4 writes ``AppleType``)."""
    return cls.lower() + "type"


@cache
def _classes_by_type() -> dict[str, str]:
    return {type_name(cls): cls for cls in known_classes()}


def class_of_type(name: str) -> str:
    """The AI2-THOR class of a PDDL type name, or a ValueError."""
    try:
        return _classes_by_type()[name]
    except KeyError:
        raise ValueError(f"{name!r} is not the type of an AI2-THOR class") from None


# --- scene graph -> problem ----------------------------------------------------------------

def scene_problem(scene: SceneGraph, goal: Formula, name: str,
                  stacking: Iterable[tuple[str, str]] | None = None,
                  domain_name: str = "sgplan") -> Problem:
    """The PDDL problem whose initial state is ``scene`` and whose goal is ``goal``.

    The scene must say where the robot stands (``graph.graph["agent_at"]``). Objects are
    listed robot, locations, receptacles, items, each group in the graph's order, so the
    same scene always gives the same text.

    ``stacking`` chooses the ``canStack`` facts: by default every (receptacle object
    class, item class) pair of the compatibility table whose classes the scene has; a task
    generator may state only the pairs its goal is about. That is sound, because
    ``canStack`` only ever appears positively in preconditions: fewer facts can only
    remove plans, and every plan of the smaller problem is one of the full problem. It
    matters for speed, since stacking grounds to every (item, bowl, receptacle) triple:
    in a kitchen of 60 objects, 19,000 of 22,000 ground operators.
    """
    graph = scene.graph
    agent_at = graph.graph.get(AGENT_AT)
    if agent_at not in scene or scene.layer_of(agent_at) != "place":
        raise ValueError(f"the scene does not say at which place the robot stands "
                         f"(graph attribute {AGENT_AT!r} is {agent_at!r})")
    places, receptacles, items = (scene.nodes(layer) for layer in ("place", "receptacle", "object"))
    objects = ([TypedName(AGENT, ("agent",))] + [TypedName(p, (LOCATION,)) for p in places]
               + [TypedName(n, (type_name(scene[n]["cls"]),)) for n in receptacles + items])
    init = [Atom("atlocation", (AGENT, agent_at))]
    for rec in receptacles:
        init += [Atom("receptacleatlocation", (rec, scene.parent(rec))),
                 Atom("receptacletype", (rec, class_constant(scene[rec]["cls"])))]
        init += _affordance_atoms(scene, rec)
    for item in items:
        init.append(Atom("objecttype", (item, class_constant(scene[item]["cls"]))))
        init += _affordance_atoms(scene, item) + _support_atoms(scene, item)
    for node in places + receptacles + items:
        init += [Atom(STATES[s], (node,)) for s in sorted(scene[node].get("states", ()))]
    init += _compatibility_atoms(scene, receptacles, items, stacking)
    return Problem(name, domain_name, objects=tuple(objects), init=tuple(init),
                   numeric_init=((Atom("total-cost"), 0.0),), goal=goal,
                   metric="minimize (total-cost)")


def hold(scene: SceneGraph, item: str) -> None:
    """Put ``item`` in the robot's hand: it hangs from the robot's place by a ``held`` edge."""
    place = scene.graph.graph.get(AGENT_AT)
    if place not in scene:
        raise ValueError("the scene does not say at which place the robot stands")
    scene.move(item, place)
    scene.graph.edges[place, item]["relation"] = HELD


def _affordance_atoms(scene: SceneGraph, node: str) -> list[Atom]:
    affordances = scene[node]["affordances"]
    return [Atom(a, (node,)) for a in STATIC_AFFORDANCES[scene.layer_of(node)]
            if a in affordances]


def _support_atoms(scene: SceneGraph, item: str) -> list[Atom]:
    """Where an item is: the facts for its one support edge."""
    support = scene.parent(item)
    relation = scene.relation(support, item)
    if relation == HELD:
        return [Atom("holds", (AGENT, item)), Atom("holdsany", (AGENT,))]
    layer = scene.layer_of(support)
    if layer == "receptacle":
        return [Atom("inreceptacle", (item, support)),
                Atom("objectatlocation", (item, scene.parent(support)))]
    if layer == "object":
        return [Atom("inobject", (item, support))]
    return [Atom("objectatlocation", (item, support))]          # stands at a place


def _compatibility_atoms(scene: SceneGraph, receptacles: list[str], items: list[str],
                         stacking: Iterable[tuple[str, str]] | None) -> list[Atom]:
    """``canContain`` rows for the classes the scene has, and the ``canStack`` rows asked for.

    Rows about absent classes could never matter: no action creates objects.
    """
    item_classes = sorted({scene[i]["cls"] for i in items})
    atoms = []
    for holder in sorted({scene[r]["cls"] for r in receptacles}):
        accepted = set(objects_for(holder))
        atoms += [Atom("cancontain", (class_constant(holder), class_constant(cls)))
                  for cls in item_classes if cls in accepted]
    if stacking is None:
        containers = [cls for cls in item_classes if "receptacle_object" in affordances_of(cls)]
        stacking = [(c, cls) for c in containers for cls in item_classes if cls in objects_for(c)]
    atoms += [Atom("canstack", (class_constant(c), class_constant(cls))) for c, cls in stacking]
    return atoms


# --- atoms -> scene graph --------------------------------------------------------------------

def problem_scene(problem: Problem, room: SceneGraph | None = None) -> SceneGraph:
    """The scene graph of a problem's initial state (see :func:`atoms_scene`)."""
    return atoms_scene(problem, problem.init, room)


def state_scene(problem: Problem, state: Iterable[Atom | str],
                room: SceneGraph | None = None) -> SceneGraph:
    """The scene graph of any state of ``problem``.

    ``state`` lists the fluents true in it, as atoms or as the fact strings of a ground
    task (``"(holds robot apple_1)"``, what ``Task.describe`` returns); the static facts,
    which a ground task folds away, are taken from the problem.
    """
    fluents = [_atom(a) for a in state]
    statics = [a for a in problem.init if a.predicate not in FLUENTS]
    return atoms_scene(problem, statics + [a for a in fluents if a.predicate in FLUENTS], room)


def plan_scenes(domain: Domain, problem: Problem, plan: list[str],
                room: SceneGraph | None = None) -> list[SceneGraph]:
    """The scene graph before the plan and after each step (replayed by sgkit.validate)."""
    from ..validate.semantics import World
    from ..validate.validator import apply_step

    world, actions = World(domain, problem), {a.name: a for a in domain.actions}
    state = frozenset(problem.init)
    scenes = [atoms_scene(problem, state, room)]
    for step in plan:
        state = apply_step(step, state, actions, world).applied_to(state)
        scenes.append(atoms_scene(problem, state, room))
    return scenes


def _atom(fact: Atom | str) -> Atom:
    if isinstance(fact, Atom):
        return fact
    words = fact.strip().strip("()").split()
    if not words:
        raise ValueError(f"not a ground atom: {fact!r}")
    return Atom(words[0].lower(), tuple(w.lower() for w in words[1:]))


def atoms_scene(problem: Problem, atoms: Iterable[Atom], room: SceneGraph | None = None) -> SceneGraph:
    """Read ground atoms of the SGPlan domain as a scene graph.

    With ``room`` (the scene graph of the floor plan, ``load_room(n)``; any objects and
    states it has are ignored) the places and receptacles are that room's, with their
    positions; every location and receptacle of the problem must be in it. Without it they
    are rebuilt under one room of type "Room".
    """
    facts: dict[str, list[tuple[str, ...]]] = {}
    for atom in atoms:
        facts.setdefault(atom.predicate, []).append(atom.args)
    kinds = {o.name: o.types[0] for o in problem.objects}
    scene = _rooms(problem, kinds, facts, room)
    agent_at = [place for agent, place in facts.get("atlocation", ()) if agent == AGENT]
    if len(agent_at) != 1:
        raise ValueError(f"the robot must be at exactly one location, not {len(agent_at)}")
    scene.graph.graph[AGENT_AT] = agent_at[0]
    _add_items(scene, kinds, facts, agent_at[0])
    states: dict[str, set[str]] = {}
    for state, predicate in STATES.items():
        for (node,) in facts.get(predicate, ()):
            states.setdefault(node, set()).add(state)
    for node, found in states.items():
        scene[node]["states"] = frozenset(found)
    return scene


def _rooms(problem: Problem, kinds: dict[str, str], facts, room: SceneGraph | None) -> SceneGraph:
    """The building, room, places and receptacles: a copy of ``room`` or rebuilt."""
    locations = [name for name, kind in kinds.items() if kind == LOCATION]
    located = dict(facts.get("receptacleatlocation", ()))
    receptacles = [name for name in kinds if name in located]
    scene = SceneGraph(problem.name)
    if room is not None:
        scene.graph = room.graph.copy()
        scene.graph.remove_nodes_from(room.nodes("object"))
        for node in scene.nodes():
            scene[node].pop("states", None)
        missing = [n for n in locations + receptacles if n not in scene]
        if missing:
            raise ValueError(f"the room has no {', '.join(missing[:3])}: "
                             "is it the floor plan this problem was made from?")
        return scene
    scene.add_room("room", "Room", scene.add_building())
    for location in locations:
        scene.add_place(location, "room")
    for rec in receptacles:
        scene.add_receptacle(rec, class_of_type(kinds[rec]), located[rec])
    return scene


def _add_items(scene: SceneGraph, kinds: dict[str, str], facts, agent_at: str) -> None:
    """Add every item under its support; an item in a bowl waits until the bowl is there."""
    support: dict[str, str] = {}
    for item, place in facts.get("objectatlocation", ()):
        support[item] = place
    for key in ("inreceptacle", "inobject"):
        support.update(dict(facts.get(key, ())))
    held = {item for agent, item in facts.get("holds", ()) if agent == AGENT}
    support.update({item: agent_at for item in held})
    items = [name for name, kind in kinds.items()
             if kind not in (LOCATION, "agent") and name not in scene]
    lost = [item for item in items if item not in support]
    if lost:
        raise ValueError(f"the state does not say where {', '.join(lost[:3])} is")
    waiting = items
    while waiting:
        ready = [item for item in waiting if support[item] in scene]
        if not ready:
            raise ValueError(f"the supports of {', '.join(waiting[:3])} form a cycle")
        for item in ready:
            scene.add_object(item, class_of_type(kinds[item]), support[item])
            if item in held:
                scene.graph.edges[agent_at, item]["relation"] = HELD
        waiting = [item for item in waiting if item not in scene]
