"""Rule-based pruning of scene graph problems, in the spirit of Taskography's SCRUB.

A house problem lists every item of the house, but a task that moves two of them needs only
those two, the receptacles and places involved, and the doors between here and there. Agia
et al. (Taskography, 2022) call such a planner-agnostic, rule-based cut SCRUB: read the
scene graph, keep the goal's objects and what the hierarchy says they need, drop the rest.
The smaller problem grounds to far fewer operators (thesis 1 and 2.1.3: classical planners
founder on the many objects of a scene graph that a task does not need), and any planner
can solve it. It is the
hand-written counterpart of PLOI's learned object scores (thesis 2.4.2a, Silver et al.),
built on the same :meth:`~sgkit.pddl.model.Problem.restrict`.

The rules, applied to a problem's init facts (the scene graph written as PDDL):

1. *Seeds*: the objects the goal names; every object of a type the goal quantifies over
   (SGPlan's "some apple in some fridge"), except places, which rule 3 brings in; the
   agent; and *tools*: objects that an action the goal needs singles out by a class
   constant (heating needs a receptacle of type MicrowaveType), found by a backward
   relevance analysis from the goal over the actions' literals.
2. *Ancestors*: the support chain of everything kept (item -> receptacle -> place -> room),
   read from the domain's support facts. Objects in no support fact are not part of the
   scene graph: a class (``appletype``) is kept with the objects of that class, a slot of
   the bag or an item the robot carries, tied to no scene object, is always kept.
3. *Doors*: the door places (and rooms) on the shortest door path from the agent's room to
   every kept room, so the agent can still get there.

What a domain's facts mean as a scene graph is a :class:`Hierarchy`; sgkit knows those of
its house domain, of the SGPlan domain and of Taskography's domains (Gibson buildings,
whose doors join rooms, not places). The rules' parts are public (:func:`parents_of`,
:func:`needs_of`, :func:`scene_nodes`, :func:`reachable`, :func:`door_paths`,
:func:`attribute_objects`) because
PLOI's planners apply rules 2 and 3 to the objects a scorer picks
(:func:`sgkit.learning.planners.support_closure`). Pruning is sound for these domains as long as
the dropped objects are truly irrelevant, but not proven so: callers validate the plan of
a pruned problem on the full problem (:func:`sgkit.validate.validate_plan`), as PLOI does.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from ..errors import PDDLError
from ..pddl import load_domain, load_problem, write_problem
from ..grounding.normalize import flatten_effect
from ..pddl.model import Atom, Domain, Formula, Problem, is_variable
from ..pddl.walk import goal_objects, quantified_types, signed_atoms


@dataclass(frozen=True)
class Hierarchy:
    """How a domain writes a scene graph as init facts.

    ``support``: (predicate, child position, parent position) for each fact that is a tree
    edge (``(in apple_1 fridge_1)``: the fridge supports the apple). ``door``: a binary
    predicate joining a place of one room to a place of another, or ``room_door``, one
    joining two rooms. ``anchors``: (predicate, kept position, needed position): keeping the
    first argument requires the second (in SGPlan the robot can only walk to a location
    through a receptacle standing there; in Taskography a room is entered by its door
    regions, a region at its entry location, and a goal about a class of items is about
    every item of that class).
    """

    support: tuple[tuple[str, int, int], ...]
    place_type: str
    agent_type: str = "agent"
    door: str | None = None
    anchors: tuple[tuple[str, int, int], ...] = ()
    room_door: str | None = None


HIERARCHIES = {
    "house": Hierarchy(
        support=(("in", 0, 1), ("receptacle-at", 0, 1), ("place-in", 0, 1),
                 ("agent-at", 0, 1), ("agent-in", 0, 1)),
        place_type="place", door="door"),
    "sgplan": Hierarchy(
        support=(("inreceptacle", 0, 1), ("inobject", 0, 1), ("objectatlocation", 0, 1),
                 ("receptacleatlocation", 0, 1), ("atlocation", 0, 1)),
        place_type="location", anchors=(("receptacleatlocation", 1, 0),)),
    "taskography": Hierarchy(
        support=(("inreceptacle", 0, 1), ("itematlocation", 0, 1),
                 ("receptacleatlocation", 0, 1), ("locationinplace", 0, 1),
                 ("placeinroom", 0, 1), ("atlocation", 0, 1), ("inplace", 0, 1),
                 ("inroom", 0, 1)),
        place_type="location", room_door="roomsconnected",
        anchors=(("roomplace", 1, 0), ("placelocation", 1, 0), ("itemclass", 1, 0),
                 ("receptacleclass", 1, 0))),
}


def _hierarchy_name(domain: Domain) -> str:
    """All Taskography domains (``taskographyv2tiny10``, ...) write their scenes alike."""
    return "taskography" if domain.name.startswith("taskography") else domain.name


def writes_scene_graph(domain: Domain) -> bool:
    """Whether sgkit knows how ``domain``'s init facts write a scene graph."""
    return _hierarchy_name(domain) in HIERARCHIES


def hierarchy_of(domain: Domain) -> Hierarchy:
    """The scene graph reading of ``domain``, or a PDDLError for a domain sgkit cannot prune."""
    try:
        return HIERARCHIES[_hierarchy_name(domain)]
    except KeyError:
        raise PDDLError(f"pruning knows the scene graphs of the {' and '.join(HIERARCHIES)} "
                        f"domains, not of domain '{domain.name}'") from None


def prune(problem: Problem, domain: Domain) -> Problem:
    """The problem restricted to :func:`relevant_objects` (see the module docstring)."""
    return problem.restrict(relevant_objects(problem, domain), domain)


def relevant_objects(problem: Problem, domain: Domain) -> set[str]:
    """The objects the three rules keep."""
    h = hierarchy_of(domain)
    parents = parents_of(problem, h)
    needs = needs_of(problem, h, parents)
    in_scene = scene_nodes(parents)
    kinds = _kinds(problem, domain)
    agents = {name for name, types in kinds.items() if h.agent_type in types}
    quantified = quantified_types(problem.goal) - {h.place_type}
    seeds = (agents | goal_objects(problem.goal) | tools(problem, domain)
             | {name for name, types in kinds.items() if types & quantified})
    keep = reachable(seeds, needs)
    keep = reachable(keep | door_paths(keep, agents, parents, problem, h), needs)
    return keep | attribute_objects(keep, in_scene, problem)


# --- rule 1: seeds ---------------------------------------------------------------------------

def _kinds(problem: Problem, domain: Domain) -> dict[str, set[str]]:
    """Object -> its declared types and their supertypes."""
    supertypes = domain.supertypes()
    return {o.name: {s for t in o.types for s in supertypes.get(t, (t,))}
            for o in problem.objects + domain.constants}


def tools(problem: Problem, domain: Domain) -> set[str]:
    """Objects that the goal's relevant actions require by a class constant.

    Backward relevance: a literal is relevant if the goal has it or a relevant action
    needs it; an action is relevant if an effect of it makes a relevant literal true
    (adds a positive one, deletes a negative one). A relevant action's precondition such as
    ``(receptacletype ?r microwavetype)``, on a static predicate and naming a constant,
    picks out the objects that make it true in the initial state: the microwaves.
    """
    effects = {action.name: flatten_effect(action.effect)[0] for action in domain.actions}
    changed = {e.literal.atom.predicate for flat in effects.values() for e in flat}
    relevant = {(atom.predicate, positive) for atom, positive in _literals(problem.goal)}
    needed: list[Atom] = []
    chosen: set[str] = set()
    grew = True
    while grew:
        grew = False
        for action in domain.actions:
            if action.name in chosen or not any(
                    (e.literal.atom.predicate, not e.literal.negated) in relevant
                    for e in effects[action.name]):
                continue
            chosen.add(action.name)
            grew = True
            conditions = [action.precondition] + [e.condition for e in effects[action.name]]
            for condition in conditions:
                for atom, positive in _literals(condition):
                    relevant.add((atom.predicate, positive))
                    if positive and atom.predicate not in changed:
                        needed.append(atom)
    found: set[str] = set()
    for pattern in needed:
        fixed = {i: arg for i, arg in enumerate(pattern.args) if not is_variable(arg)}
        if not fixed or len(fixed) == len(pattern.args):
            continue
        for atom in problem.init:
            if atom.predicate == pattern.predicate and all(
                    atom.args[i] == arg for i, arg in fixed.items()):
                found |= {atom.args[i] for i in range(len(atom.args)) if i not in fixed}
    return found


def _literals(formula: Formula) -> Iterator[tuple[Atom, bool]]:
    """Every atom of a formula but equalities, with the polarity it must have."""
    return ((atom, positive) for atom, positive in signed_atoms(formula)
            if atom.predicate != "=")


# --- rule 2: ancestors -----------------------------------------------------------------------

def parents_of(problem: Problem, h: Hierarchy) -> dict[str, list[str]]:
    """Child -> its parents in the support facts of the initial state.

    This is the scene graph's tree read back out of PDDL (``(in apple_1 fridge_1)`` makes
    the fridge a parent of the apple); an item has one parent, the robot two (place, room).
    """
    return _edges(problem, h.support)


def needs_of(problem: Problem, h: Hierarchy, parents: dict[str, list[str]]
             ) -> dict[str, list[str]]:
    """Object -> what keeping it requires: its parents, and what is anchored to it.

    ``parents`` is :func:`parents_of`'s map. Following these edges from a set of objects
    (:func:`reachable`) gives rule 2's closure: an item needs its receptacle, a receptacle
    its place, a place its room, and in SGPlan a location the receptacle standing there.
    """
    needs = {node: list(ps) for node, ps in parents.items()}
    for node, anchored in _edges(problem, h.anchors).items():
        needs.setdefault(node, []).extend(anchored)
    return needs


def _edges(problem: Problem, patterns: tuple[tuple[str, int, int], ...]
           ) -> dict[str, list[str]]:
    """For (predicate, i, j) patterns: argument i -> the arguments j of its init facts."""
    where = {name: (i, j) for name, i, j in patterns}
    edges: dict[str, list[str]] = {}
    for atom in problem.init:
        if atom.predicate in where:
            i, j = where[atom.predicate]
            edges.setdefault(atom.args[i], []).append(atom.args[j])
    return edges


def scene_nodes(parents: dict[str, list[str]]) -> set[str]:
    """The objects of the scene graph: every child and parent of :func:`parents_of`'s map."""
    return set(parents) | {p for ps in parents.values() for p in ps}


def reachable(nodes: set[str], edges: dict[str, list[str]]) -> set[str]:
    """``nodes`` and everything their edges lead to, transitively.

    With :func:`parents_of`'s edges that is a set with all its ancestors; with
    :func:`needs_of`'s, a set with everything it needs.
    """
    found, frontier = set(nodes), list(nodes)
    while frontier:
        for other in edges.get(frontier.pop(), []):
            if other not in found:
                found.add(other)
                frontier.append(other)
    return found


def attribute_objects(keep: set[str], in_scene: set[str], problem: Problem,
                      untied: bool = True) -> set[str]:
    """The objects outside the scene graph that belong with what is kept.

    An object in no support fact (not in ``in_scene``, :func:`scene_nodes`) is an
    attribute (a class such as ``appletype``) or a resource (a slot of the bag): kept when
    a fact ties it to a kept scene object, or (if ``untied``) when no fact ties it to any
    scene object.
    """
    ties: dict[str, set[str]] = {o.name: set() for o in problem.objects
                                 if o.name not in in_scene}
    for atom in problem.init:
        scene_args = [a for a in atom.args if a in in_scene]
        for arg in atom.args:
            if arg in ties:
                ties[arg].update(scene_args)
    return {name for name, tied in ties.items() if (untied and not tied) or tied & keep}


# --- rule 3: doors -----------------------------------------------------------------------------

def door_paths(keep: set[str], agents: set[str], parents: dict[str, list[str]],
                problem: Problem, h: Hierarchy) -> set[str]:
    """The door places and rooms between the agents' rooms and every kept room (rule 3).

    Rooms are the parents of door places; two rooms are adjacent when a door fact joins
    their places (or, with ``room_door``, the rooms themselves). A breadth-first search
    from the agents' rooms finds each kept room's shortest door path; everything on it is
    kept.
    """
    doors = _doors(problem, parents, h)
    rooms = set(doors) | {there for ways in doors.values() for _, _, there in ways}
    start = sorted(rooms & reachable(agents, parents))
    came_from: dict[str, tuple[str, str, str] | None] = {r: None for r in start}
    queue = deque(start)
    while queue:
        here = queue.popleft()
        for p, q, there in doors.get(here, []):
            if there not in came_from:
                came_from[there] = (here, p, q)
                queue.append(there)
    found: set[str] = set()
    for target in keep & rooms:
        step = came_from.get(target)
        while step is not None:
            here, p, q = step
            found |= {here, p, q}
            step = came_from[here]
    return found


def _doors(problem: Problem, parents: dict[str, list[str]], h: Hierarchy
           ) -> dict[str, list[tuple[str, str, str]]]:
    """Room -> (door node here, door node there, room there) for each way out of it."""
    doors: dict[str, list[tuple[str, str, str]]] = {}
    if h.room_door is not None:
        for atom in problem.init:
            if atom.predicate == h.room_door:
                here, there = atom.args
                doors.setdefault(here, []).append((here, there, there))
        return doors
    room = {p: parents[p][0] for a in problem.init if a.predicate == h.door
            for p in a.args if parents.get(p)}
    for atom in problem.init:
        if atom.predicate == h.door and all(p in room for p in atom.args):
            p, q = atom.args
            doors.setdefault(room[p], []).append((p, q, room[q]))
    return doors


# --- command -------------------------------------------------------------------------------

def prune_command(domain_file: Path, problem_file: Path, out: Path) -> int:
    """``sgkit prune``: write the pruned problem to ``out``; prints kept/total objects."""
    domain = load_domain(domain_file)
    problem = load_problem(problem_file, domain)
    try:
        pruned = prune(problem, domain)
    except PDDLError as error:
        raise PDDLError(error.message, str(domain_file)) from None
    try:
        Path(out).write_text(write_problem(pruned))
    except OSError as error:
        raise PDDLError(f"cannot write the pruned problem: {error.strerror}", str(out)) from None
    kept, total = len(pruned.objects), len(problem.objects)
    print(f"kept {kept} of {total} objects ({100 * kept / max(total, 1):.0f}%), "
          f"{len(pruned.init)} of {len(problem.init)} init facts: wrote {out}")
    return 0
