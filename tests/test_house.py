"""Building-scale houses: generation, the hierarchical domain, tasks and their files."""

from __future__ import annotations

import csv
import random
from collections import Counter

import networkx as nx
import pytest

from sgkit.errors import UsageError
from sgkit.domains.house import (HOUSES, ITEM_RANGE, ROLES, SPLITS, TASK_TYPES, TASKS,
                                 build_house, check_task, choose_rooms, domain_text,
                                 generate_tasks, house_domain, house_generate_command,
                                 house_problem, make_house, read_index, task_house,
                                 task_problem, write_tasks)
from sgkit.domains.house.houses import door_places, room_of
from sgkit.pddl import And, Atom, parse_problem, write_problem
from sgkit.planner import solve
from sgkit.scenegraph import LAYERS, objects_for, split_of
from sgkit.validate import validate_plan
from sgkit.validate.semantics import World, holds


@pytest.fixture(scope="module")
def house():
    return make_house("h", "train", "test-house/1")


@pytest.fixture(scope="module")
def specs():
    return generate_tasks(seed=0, limit=2)


def graph_data(scene):
    return (sorted(scene.graph.nodes(data=True), key=lambda n: n[0]),
            sorted(scene.graph.edges(data=True), key=lambda e: (e[0], e[1])))


# --- houses --------------------------------------------------------------------------------

def test_a_house_has_all_five_layers_and_200_to_400_items(house):
    counts = {layer: len(nodes) for layer, nodes in house.layers()}
    assert list(counts) == list(LAYERS)
    assert counts["building"] == 1
    assert all(counts[layer] > 0 for layer in LAYERS)
    assert ITEM_RANGE[0] <= counts["object"] <= ITEM_RANGE[1]
    rooms = Counter(house[r]["cls"] for r in house.nodes("room"))
    assert rooms["Kitchen"] == 1 and rooms["LivingRoom"] == 1
    assert 1 <= rooms["Bedroom"] <= 2 and 1 <= rooms["Bathroom"] <= 2


def test_every_item_sits_in_a_receptacle_that_can_hold_it(house):
    for item in house.nodes("object"):
        support = house.parent(item)
        assert house.layer_of(support) == "receptacle"
        assert house[item]["cls"] in objects_for(house[support]["cls"])


def test_house_generation_is_reproducible(house):
    again = make_house("h", "train", "test-house/1")
    assert graph_data(again) == graph_data(house)
    other = make_house("h", "train", "test-house/2")
    assert graph_data(other) != graph_data(house)


def test_the_rooms_are_connected_by_doors_with_a_door_place_on_each_side(house):
    rooms = house.nodes("room")
    adjacency = nx.Graph([(a, b) for a in rooms for b in house.adjacent_rooms(a)])
    assert set(adjacency.nodes) == set(rooms)
    assert nx.is_connected(adjacency)
    assert nx.is_tree(adjacency)                    # the hall and an en-suite bathroom
    doors = door_places(house)
    assert len(doors) == 2 * adjacency.number_of_edges()
    for place in doors:
        other = house[place]["door_to"]
        assert house[other]["door_to"] == place
        assert room_of(house, other) in house.adjacent_rooms(room_of(house, place))


def test_each_room_is_shifted_to_its_side_of_the_room_its_door_opens_onto(house):
    by_role = {house[r]["role"]: r for r in house.nodes("room")}
    for role, room in by_role.items():
        _, parent, side = ROLES[role]
        if parent is None:
            continue
        (x, _, z), (px, _, pz) = house[room]["position"], house[by_role[parent]]["position"]
        assert (x - px) * side[0] + (z - pz) * side[1] > 0
    for room in by_role.values():
        xs, zs = [x for x, _ in house[room]["floor"]], [z for _, z in house[room]["floor"]]
        for place in house.children(room):             # the places moved with their room
            x, _, z = house[place]["position"]
            assert min(xs) - 0.01 <= x <= max(xs) + 0.01 and min(zs) - 0.01 <= z <= max(zs) + 0.01


@pytest.mark.parametrize("split", SPLITS)
def test_houses_use_only_the_floor_plans_of_their_split(split):
    for index in range(5):
        rooms = choose_rooms(random.Random(f"split-test/{index}"), split)
        assert all(split_of(plan) == split for _, plan in rooms)
        assert len({plan for _, plan in rooms}) == len(rooms)
    house = make_house("h", split, f"split-test/{split}")
    assert {house[r]["split"] for r in house.nodes("room")} == {split}


def test_build_house_names_items_per_house_and_rooms_by_role():
    rooms = (("livingroom", 201), ("kitchen", 1), ("bedroom1", 301), ("bathroom1", 401))
    house = build_house("small", rooms, random.Random("x"))
    assert sorted(house[r]["role"] for r in house.nodes("room")) == sorted(r for r, _ in rooms)
    assert all(p.split("_")[0] in dict(rooms) for p in house.nodes("place"))
    names = house.nodes("object")
    assert len(set(names)) == len(names)
    apples = sorted(n for n in names if house[n]["cls"] == "Apple")
    assert apples == [f"apple_{k}" for k in range(1, len(apples) + 1)]


# --- the domain and problems ---------------------------------------------------------------

def test_the_domain_is_hierarchical():
    domain = house_domain()
    assert [a.name for a in domain.actions] == ["go-to-place", "cross-door", "pick", "put"]
    assert {p.name for p in domain.predicates} >= {"place-in", "receptacle-at", "door",
                                                   "agent-in", "agent-at", "in", "free",
                                                   "in-slot"}


def test_a_problem_round_trips_through_pddl_text(specs):
    problem = task_problem(specs[0])
    assert parse_problem(write_problem(problem), house_domain()) == problem


def test_problem_objects_and_bag_slots(house):
    item = house.nodes("object")[0]
    target = next(r for r in house.nodes("receptacle")
                  if house[item]["cls"] in objects_for(house[r]["cls"])
                  and r != house.parent(item))
    problem = house_problem(house, house.nodes("place")[0], [(item, target)], 3, "p")
    kinds = Counter(o.types[0] for o in problem.objects)
    assert kinds["agent"] == 1 and kinds["slot"] == 3
    assert kinds["item"] == len(house.nodes("object"))
    assert kinds["room"] == len(house.nodes("room"))
    assert problem.goal == And((Atom("in", (item, target)),))
    assert sum(a.predicate == "door" for a in problem.init) == len(door_places(house))
    with pytest.raises(ValueError, match="slot"):
        house_problem(house, house.nodes("place")[0], [], 0, "p")
    with pytest.raises(ValueError, match="place"):
        house_problem(house, item, [], 1, "p")


# --- tasks ---------------------------------------------------------------------------------

def test_the_default_task_set_has_50_tasks_per_type():
    assert sum(TASKS.values()) == 50
    assert set(HOUSES) == set(TASKS) == set(SPLITS)
    assert {t.title for t in TASK_TYPES.values()} == {
        "Rearrangement(1)", "Rearrangement(2)", "Rearrangement(5)", "Courier(2, 4)",
        "Courier(3, 6)"}


def test_tasks_are_well_posed_and_use_their_split(specs):
    assert len(specs) == 2 * len(SPLITS) * len(TASK_TYPES)
    assert len({s.id for s in specs}) == len(specs)
    domain = house_domain()
    for spec in specs:
        house = task_house(spec)
        assert spec.house.startswith(spec.split)
        assert {house[r]["split"] for r in house.nodes("room")} == {spec.split}
        items = [item for item, _ in spec.moves]
        assert len(items) == len(set(items)) == TASK_TYPES[spec.task_type].k
        for item, target in spec.moves:
            assert house[item]["cls"] in objects_for(house[target]["cls"])
            assert house.parent(item) != target
        problem = task_problem(spec)
        assert not holds(problem.goal, frozenset(problem.init), {}, World(domain, problem))


def test_most_targets_are_in_another_room(specs):
    moves = [(task_house(s), item, target) for s in specs for item, target in s.moves]
    elsewhere = [room_of(h, h.parent(h.parent(item))) != room_of(h, h.parent(target))
                 for h, item, target in moves]
    assert sum(elsewhere) >= 0.8 * len(elsewhere)


def test_a_limited_task_set_is_a_subset_of_a_larger_one(specs):
    assert set(generate_tasks(seed=0, limit=1)) < set(specs)
    assert generate_tasks(seed=1, limit=1) != generate_tasks(seed=0, limit=1)


@pytest.mark.parametrize("task_type", ["rearrangement-1", "rearrangement-2"])
def test_small_tasks_are_solved_by_the_default_planner(specs, task_type):
    spec = next(s for s in specs if s.task_type == task_type and s.split == "test")
    domain, problem = house_domain(), task_problem(spec)
    result = solve(domain, problem, timeout=60)
    assert result.solved
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached
    assert any(step.startswith("(cross-door") for step in result.actions)


@pytest.mark.slow
def test_every_default_task_is_solved_with_a_valid_plan():
    checks = [check_task(spec, timeout=300) for spec in generate_tasks(seed=0)]
    assert [c.id for c in checks if not c.ok] == []


# --- files and the command -----------------------------------------------------------------

def test_house_generate_command_writes_domain_problems_and_index(tmp_path, capsys):
    assert house_generate_command(tmp_path / "a", seed=0, limit=1) == 0
    assert "10 house tasks" in capsys.readouterr().out
    out = tmp_path / "a"
    assert (out / "domain.pddl").read_text() == domain_text()
    rows = read_index(out)
    assert len(rows) == len(SPLITS) * len(TASK_TYPES)
    domain = house_domain()
    for row in rows:
        text = (out / row["problem"]).read_text()
        problem = parse_problem(text, domain)
        assert len(problem.objects) == int(row["objects"])
        assert ITEM_RANGE[0] <= int(row["items"]) <= ITEM_RANGE[1]
        assert row["problem"].startswith(row["split"] + "/")
    with open(out / "tasks.csv", newline="") as f:
        assert next(csv.reader(f))[:3] == ["id", "split", "task_type"]


def test_the_written_files_are_reproducible_bit_for_bit(tmp_path):
    write_tasks(tmp_path / "a", seed=3, limit=1)
    write_tasks(tmp_path / "b", seed=3, limit=1)
    files = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*.*"))
    assert len(files) == 2 + len(SPLITS) * len(TASK_TYPES)
    for name in files:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_house_generate_command_rejects_bad_input(tmp_path):
    with pytest.raises(UsageError, match="limit"):
        house_generate_command(tmp_path / "a", seed=0, limit=0)
    afile = tmp_path / "file"
    afile.write_text("x")
    with pytest.raises(UsageError, match="is a file"):
        house_generate_command(afile, seed=0, limit=1)
