"""Tests for sgkit.scenegraph.pddl: scene graph -> SGPlan problem -> scene graph.

The scene is a real kitchen (floor plan 12) with sampled objects, plus what plans create:
an opened fridge, a hot apple, an apple in a bowl, a held object, a lamp at a place.
"""

from __future__ import annotations

import random

import pytest

from sgkit.domains.sgplan import instantiate, sgplan_domain
from sgkit.domains.sgplan.tasks import goal
from sgkit.grounding import ground
from sgkit.grounding.normalize import flatten_effect
from sgkit.pddl import Atom, parse_problem, write_problem
from sgkit.planner import solve_task
from sgkit.scenegraph import load_room
from sgkit.scenegraph.pddl import (AGENT_AT, FLUENTS, HELD, STATES, STATIC_AFFORDANCES,
                                   hold, plan_scenes, problem_scene, scene_problem,
                                   state_scene)

PLACE_LAMP = goal("PaP", {"object": "Apple", "receptacle": "CounterTop"})


@pytest.fixture
def scene():
    scene = instantiate(12, random.Random("round trip"))
    scene["fridge_1"]["states"] = frozenset({"opened", "checked"})
    scene["apple_1"]["states"] = frozenset({"hot"})
    scene.move("apple_1", "bowl_1")
    scene.add_object("floorlamp_1", "FloorLamp", "place_sinkbasin_1")
    scene["floorlamp_1"]["states"] = frozenset({"on", "toggled"})
    hold(scene, "knife_1")
    return scene


def snapshot(scene, positions=True):
    """What a scene graph says, node by node, for comparing two of them."""
    nodes = {}
    for name in scene.nodes():
        node, parent = scene[name], scene.parent(name)
        nodes[name] = (node["layer"], node["cls"], parent,
                       scene.relation(parent, name) if parent else None,
                       node.get("states", frozenset()),
                       node["position"] if positions else None)
    return nodes, scene.graph.graph[AGENT_AT]


def same_problem(a, b) -> bool:
    """Equal up to the order of objects and facts (an item in a bowl comes after the bowl)."""
    return (set(a.objects), set(a.init), a.goal, a.metric) == (set(b.objects), set(b.init),
                                                                b.goal, b.metric)


def test_the_vocabulary_matches_the_domain():
    domain = sgplan_domain()
    changed = {fe.literal.atom.predicate for a in domain.actions
               for fe in flatten_effect(a.effect)[0]}
    assert FLUENTS == changed
    predicates = {p.name: p for p in domain.predicates}
    for layer, pddl_type in (("receptacle", "receptacle"), ("object", "item")):
        for name in STATIC_AFFORDANCES[layer]:       # static, and typed for the layer's nodes
            assert name in predicates and name not in changed
            assert [p.types for p in predicates[name].parameters] == [(pddl_type,)]
    assert set(STATES.values()) <= changed


def test_a_scene_becomes_the_facts_of_its_support_tree(scene):
    init = set(scene_problem(scene, PLACE_LAMP, "t").init)
    some = next(o for o in scene.nodes("object") if scene.parent(o) == "countertop_1")
    assert {Atom("inreceptacle", (some, "countertop_1")),
            Atom("objectatlocation", (some, "place_countertop_1"))} <= init
    assert Atom("inobject", ("apple_1", "bowl_1")) in init
    assert not any(a.predicate in ("inreceptacle", "objectatlocation") and a.args[0] == "apple_1"
                   for a in init)
    assert {Atom("holds", ("robot", "knife_1")), Atom("holdsany", ("robot",)),
            Atom("objectatlocation", ("floorlamp_1", "place_sinkbasin_1")),
            Atom("ison", ("floorlamp_1",)), Atom("opened", ("fridge_1",)),
            Atom("ishot", ("apple_1",)), Atom("openable", ("fridge_1",)),
            Atom("receptacletype", ("fridge_1", "fridgetype")),
            Atom("objecttype", ("apple_1", "appletype")),
            Atom("cancontain", ("fridgetype", "appletype"))} <= init
    assert Atom("canstack", ("bowltype", "appletype")) in init
    assert not any(a.predicate == "canstack"
                   for a in scene_problem(scene, PLACE_LAMP, "t", stacking=()).init)


def test_round_trip_through_the_problem_with_the_room(scene):
    problem = scene_problem(scene, PLACE_LAMP, "t")
    back = problem_scene(problem, room=load_room(12))
    assert snapshot(back) == snapshot(scene)
    assert snapshot(problem_scene(problem, room=scene)) == snapshot(scene)   # objects ignored
    assert back.relation("place_" + "sinkbasin_1", "floorlamp_1") == "at"
    assert back.relation(scene.graph.graph[AGENT_AT], "knife_1") == HELD
    assert same_problem(scene_problem(back, PLACE_LAMP, "t"), problem)


def test_round_trip_through_pddl_text_without_the_room(scene):
    domain = sgplan_domain()
    problem = scene_problem(scene, PLACE_LAMP, "t")
    parsed = parse_problem(write_problem(problem), domain)
    back = problem_scene(parsed)
    ours, theirs = snapshot(scene, positions=False)[0], snapshot(back, positions=False)[0]
    below_room = {n: v for n, v in ours.items() if v[0] in ("receptacle", "object")}
    assert {n: v for n, v in theirs.items() if n in below_room} == below_room
    assert sorted(back.nodes("place")) == sorted(scene.nodes("place"))
    assert same_problem(scene_problem(back, PLACE_LAMP, "t"), problem)


def test_a_plan_state_reads_as_a_scene_graph():
    scene = instantiate(12, random.Random("plan"))
    to = "CounterTop"
    apple = next(o for o in scene.nodes("object") if scene[o]["cls"] == "Apple")
    if scene[scene.parent(apple)]["cls"] == to:
        to = "DiningTable" if scene.by_class("DiningTable") else "Fridge"
    problem = scene_problem(scene, goal("PHeP", {"object": "Apple", "receptacle": to}), "t")
    domain = sgplan_domain()
    task = ground(domain, problem)
    result = solve_task(task)
    state = task.init
    for op in result.plan:
        state = op.apply(state)
    final = state_scene(problem, task.describe(state), room=load_room(12))
    hot = [o for o in final.nodes("object") if "hot" in final[o].get("states", ())]
    assert len(hot) == 1 and final[final.parent(hot[0])]["cls"] == to
    scenes = plan_scenes(domain, problem, result.actions, room=load_room(12))
    assert len(scenes) == len(result.actions) + 1
    assert snapshot(scenes[0]) == snapshot(problem_scene(problem, load_room(12)))
    assert snapshot(scenes[-1]) == snapshot(final)
    held = [s for s in scenes if any(s.relation(s.parent(o), o) == HELD for o in s.nodes("object"))]
    assert held and all(len(s.nodes("object")) == len(scene.nodes("object")) for s in scenes)


def test_conversion_errors_say_what_is_missing(scene):
    del scene.graph.graph[AGENT_AT]
    with pytest.raises(ValueError, match="at which place the robot stands"):
        scene_problem(scene, PLACE_LAMP, "t")
    kitchen = instantiate(12, random.Random("e"))
    problem = scene_problem(kitchen, PLACE_LAMP, "t")
    with pytest.raises(ValueError, match="the room has no"):
        problem_scene(problem, room=load_room(1))
    lost = [a for a in problem.init if not (a.predicate in ("inreceptacle", "objectatlocation")
                                              and a.args[0] == "apple_1")]
    with pytest.raises(ValueError, match="does not say where apple_1 is"):
        state_scene(problem, [a for a in lost if a.predicate in FLUENTS])
