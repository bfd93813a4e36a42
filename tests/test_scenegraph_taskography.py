"""Taskography problems as scene graphs: the reading, the way back, drawing, pruning.

The problems are the committed train splits (data/taskography/). The round trip must give
the problem back (same objects, init and goal), so every plan of one is a plan of the
other; the planning tests check that on the files too, as the brief asks.
"""

from __future__ import annotations

from dataclasses import replace

import pytest
import umsgpack

from sgkit.domains import taskography
from sgkit.domains.taskography import DOMAINS
from sgkit.grounding import ground
from sgkit.learning.guidance import pruning_scorer
from sgkit.learning.planners import goal_agenda, support_closure
from sgkit.pddl import Atom, load_problem, write_problem
from sgkit.planner import solve
from sgkit.scenegraph.model import LAYERS
from sgkit.scenegraph.prune import prune, prune_command
from sgkit.scenegraph.taskography import (class_from_name, location_position, problem_scene,
                                          scene_problem)
from sgkit.validate import validate_plan
from sgkit.viz import graphs, scene3d

REARRANGE1 = ("taskographyv2medium1", 5)        # an 8-step task in a 124-object building


def _load(name: str, number: int):
    return taskography.load(name, taskography.problem_paths(name)[number])


@pytest.fixture(scope="module")
def building():
    domain, problem = _load("taskographyv2tiny10", 0)
    return domain, problem, problem_scene(problem)


def test_location_names_give_positions_in_metres_and_floors():
    assert location_position("location_Xneg10_Yneg73_place52_room22_floorB") == (
        (-1.0, 3.0, -7.3), "B")
    assert location_position("location_xpos3_ypos0_place1_room2_floorc1")[1] == "C1"
    with pytest.raises(ValueError, match="does not say where it is"):
        location_position("location_kitchen")
    assert class_from_name("item38_potted_plant_largeitem") == "potted_plant"
    assert class_from_name("receptacle12_chair") == "chair"
    assert class_from_name("room24_lobby") == "lobby"


def test_a_gibson_building_reads_as_a_layered_scene_graph(building):
    _, problem, scene = building
    kinds = {o.name: o.types[0] for o in problem.objects}
    count = {k: sum(1 for v in kinds.values() if v == k) for k in set(kinds.values())}
    assert scene.nodes("building") == ["Darden"]
    assert len(scene.nodes("room")) == count["room"]
    assert len(scene.nodes("place")) == count["location"]
    assert len(scene.nodes("receptacle")) == count["receptacle"]
    assert len(scene.nodes("object")) == count["item"]
    doors = sum(1 for a in problem.init if a.predicate == "roomsconnected")
    assert sum(len(scene.adjacent_rooms(r)) for r in scene.nodes("room")) == doors
    assert {scene[r]["storey"] for r in scene.nodes("room") if scene[r]["position"]} >= {"A", "B"}
    for rec in scene.nodes("receptacle"):
        assert scene.ancestors(rec)[1:] == [scene.parent(scene.parent(rec)), "Darden"]
    regions = {a.args[0] for a in problem.init if a.predicate == "placeinroom"}
    assert {scene[p]["region"] for p in scene.nodes("place")} == regions


def _written(problem, path):
    """The problem as sgkit writes and reads it again."""
    path.write_text(write_problem(problem))
    return path


@pytest.mark.parametrize("name", DOMAINS)
def test_the_scene_graph_writes_the_same_problem_back(name, tmp_path):
    domain, problem = _load(name, 1)
    back = scene_problem(problem_scene(problem), domain, problem.goal, problem.name)
    assert set(back.objects) == set(problem.objects)
    assert set(back.init) == set(problem.init)
    assert back.goal == problem.goal
    assert load_problem(_written(back, tmp_path / "p.pddl"), domain) == back


@pytest.mark.slow
def test_every_committed_problem_reads_as_a_scene_graph_and_back():
    for name in DOMAINS:
        for path in taskography.problem_paths(name):
            domain, problem = taskography.load(name, path)
            back = scene_problem(problem_scene(problem), domain, problem.goal, problem.name)
            assert set(back.init) == set(problem.init), path
            assert set(back.objects) == set(problem.objects), path


def test_plans_of_the_problem_and_of_its_round_trip_are_valid_on_each_other(tmp_path):
    domain, problem = _load(*REARRANGE1)
    back = load_problem(_written(scene_problem(problem_scene(problem), domain, problem.goal,
                                               "back"), tmp_path / "back.pddl"), domain)
    assert [o.name for o in back.objects] != [o.name for o in problem.objects]   # reordered
    assert len(ground(domain, back).operators) == len(ground(domain, problem).operators)
    plans = [solve(domain, p, timeout=60) for p in (problem, back)]
    assert all(result.solved for result in plans)
    for result, other in zip(plans, (back, problem)):
        report = validate_plan(domain, other, result.actions)
        assert report.valid and report.goal_reached, report.failure


def test_facts_the_scene_graph_cannot_say_are_refused():
    _, problem = _load(*REARRANGE1)
    held = replace(problem, init=problem.init + (Atom("holdsany", ("robot",)),))
    with pytest.raises(ValueError, match=r"differ on \(holdsany robot\)"):
        problem_scene(held)
    odd = replace(problem, init=problem.init + (Atom("inslot", ("robot",)),))
    with pytest.raises(ValueError, match="no reading of"):
        problem_scene(odd)


# --- drawing -----------------------------------------------------------------------------------

def test_the_layered_drawing_has_every_node_of_a_building(building):
    _, _, scene = building
    drawing = graphs.draw_scene_graph(scene, labels=("room",))
    for layer in LAYERS:
        assert len(drawing.layers[layer].get_offsets()) == len(scene.nodes(layer))
    dashed = [line for line in drawing.axes.get_lines() if line.get_linestyle() == "--"]
    assert len(dashed) == sum(len(scene.adjacent_rooms(r)) for r in scene.nodes("room")) // 2


def test_the_3d_view_has_boxes_at_the_positions_and_room_footprints(building):
    _, _, scene = building
    vis = scene3d.draw_scene(scene, labels=False)
    commands = vis.window.commands
    assert len(commands) > len(scene.nodes("receptacle")) + len(scene.nodes("object"))
    centres = scene3d.layout(scene)
    for rec in scene.nodes("receptacle"):
        x, y, z = scene[rec]["position"]
        assert centres[rec] == pytest.approx((x, y, z))
    storeys = {scene[p]["storey"]: centres[p][1] for p in scene.nodes("place")}
    assert storeys["B"] == pytest.approx(storeys["A"] + 3.0)   # floors stacked
    drawn = {c["path"] for c in map(umsgpack.unpackb, commands) if c["type"] == "set_object"}
    rooms = [r for r in scene.nodes("room") if scene[r]["size"] is not None]
    assert rooms and {f"/meshcat/sgkit/rooms/{r}" for r in rooms} <= drawn


# --- pruning -----------------------------------------------------------------------------------

def _assert_sound(domain, problem, reduced):
    result = solve(domain, reduced, timeout=60)
    assert result.solved, result.reason
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached, report.failure


@pytest.mark.parametrize("name,number", [REARRANGE1, ("taskographyv2tiny1", 3)])
def test_a_pruned_taskography_problem_has_a_plan_valid_on_the_full_problem(name, number):
    domain, problem = _load(name, number)
    pruned = prune(problem, domain)
    assert len(pruned.objects) < len(problem.objects)
    assert len(ground(domain, pruned).operators) < len(ground(domain, problem).operators)
    _assert_sound(domain, problem, pruned)


@pytest.mark.slow
@pytest.mark.parametrize("name", DOMAINS)
def test_pruned_problems_of_every_domain_keep_a_plan_valid_on_the_full_problem(name):
    """Ten goal facts are slow for one search, so the pruned problem is planned one goal
    fact at a time (the goal agenda, on SCRUB's objects for each step's goal)."""
    domain, problem = _load(name, 0)
    pruned = prune(problem, domain)
    result = goal_agenda(domain, pruned, pruning_scorer(), timeout=300)
    assert result.solved, result.reason
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached, report.failure


def test_pruning_a_lifted_goal_keeps_every_item_and_receptacle_of_its_classes():
    domain, problem = _load("taskographyv4medium5", 0)
    kept = {o.name for o in prune(problem, domain).objects}
    classes = {c for a in problem.goal.parts for c in a.args}
    for atom in problem.init:
        if atom.predicate in ("itemclass", "receptacleclass") and atom.args[1] in classes:
            assert atom.args[0] in kept


def test_ancestor_closure_brings_an_items_receptacle_place_room_and_the_way_there(building):
    domain, problem, scene = building
    item = next(i for i in scene.nodes("object") if scene.layer_of(scene.parent(i)) == "receptacle")
    kept = support_closure(domain, problem)({item})
    receptacle = scene.parent(item)
    location = scene.parent(receptacle)
    room = scene.parent(location)
    assert {item, receptacle, location, scene[location]["region"], room} <= kept
    here = scene.graph.graph["agent_at"]
    assert {here, scene.parent(here)} <= kept
    doors = {a.args[0] for a in problem.init if a.predicate == "roomplace" and a.args[1] == room}
    assert doors <= kept
    _assert_sound(domain, problem, problem.restrict(kept, domain))


def test_prune_command_on_a_taskography_problem(tmp_path, capsys):
    name, number = REARRANGE1
    out = tmp_path / "pruned.pddl"
    code = prune_command(taskography.domain_path(name), taskography.problem_paths(name)[number],
                         out)
    assert code == 0 and "kept" in capsys.readouterr().out
    domain, problem = _load(name, number)
    _assert_sound(domain, problem, load_problem(out, domain))


def test_a_goal_fact_already_true_brings_its_objects_bare(building):
    """The objects of a reached goal fact stay (restrict keeps goal objects) without their
    ancestors, so that an agenda step does not keep what the steps before it reached."""
    domain, problem, scene = building
    here = scene.graph.graph["agent_at"]
    item = next(i for i in scene.nodes("object") if scene.layer_of(scene.parent(i)) == "receptacle"
                and scene.parent(scene.parent(i)) != here)
    receptacle = scene.parent(item)
    reached = Atom("inreceptacle", (item, receptacle))
    assert reached in problem.init
    other = next(r for r in scene.nodes("receptacle") if r != receptacle)
    for goal, brought in ((reached, False), (Atom("inreceptacle", (item, other)), True)):
        kept = support_closure(domain, replace(problem, goal=goal))(set())
        assert (scene.parent(receptacle) in kept) == brought
