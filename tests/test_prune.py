"""SCRUB-style pruning: pruned problems keep a plan that is valid on the full problem."""

from __future__ import annotations

import networkx as nx
import pytest

from sgkit import PDDLError
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.domains.house import generate_tasks, house_domain, task_house, task_problem
from sgkit.domains.house.houses import room_of
from sgkit.domains.sgplan import generate_tasks as sgplan_tasks
from sgkit.domains.sgplan import sgplan_domain
from sgkit.domains.sgplan import task_problem as sgplan_problem
from sgkit.grounding import ground
from sgkit.pddl import load_problem, write_domain, write_problem
from sgkit.planner import solve
from sgkit.scenegraph.prune import prune, prune_command, relevant_objects, tools
from sgkit.validate import validate_plan


@pytest.fixture(scope="module")
def house_specs():
    specs = generate_tasks(seed=0, limit=1)
    return {s.id: s for s in specs}


@pytest.fixture(scope="module")
def sgplan_specs():
    return [s for s in sgplan_tasks(seed=0, limit=1) if s.split == "train"]


def assert_sound(domain, problem, pruned):
    """The pruned problem has a plan, and that plan solves the full problem."""
    result = solve(domain, pruned, timeout=60)
    assert result.solved
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached, report.failure


# --- houses --------------------------------------------------------------------------------

@pytest.mark.parametrize("task", ["test-rearrangement-2-000", "test-courier-3-6-000",
                                  "train-rearrangement-5-000", "train-courier-2-4-000"])
def test_a_pruned_house_problem_has_a_plan_valid_on_the_full_problem(house_specs, task):
    domain, problem = house_domain(), task_problem(house_specs[task])
    pruned = prune(problem, domain)
    assert len(pruned.objects) < len(problem.objects) / 4
    assert_sound(domain, problem, pruned)


def test_pruning_keeps_goal_items_their_supports_and_the_agent(house_specs):
    spec = house_specs["train-courier-3-6-000"]
    house, problem = task_house(spec), task_problem(spec)
    kept = relevant_objects(problem, house_domain())
    items = {item for item, _ in spec.moves}
    assert kept & set(house.nodes("object")) == items
    for item, target in spec.moves:
        assert set(house.ancestors(item)[:-1]) <= kept           # all but the building
        assert set(house.ancestors(target)[:-1]) <= kept
    assert {"robot", spec.start, room_of(house, spec.start)} <= kept
    assert {"slot1", "slot2", "slot3"} <= kept
    kept_classes = {o for o in kept if o.endswith("type")}
    assert kept_classes == {house[n]["cls"].lower() + "type" for n in kept if n in house
                            and house.layer_of(n) in ("receptacle", "object")}


def test_pruning_keeps_the_doors_that_join_the_kept_rooms(house_specs):
    for spec in house_specs.values():
        house, problem = task_house(spec), task_problem(spec)
        pruned = prune(problem, house_domain())
        rooms = {o.name for o in pruned.objects if o.types == ("room",)}
        place_room = {a.args[0]: a.args[1] for a in pruned.init if a.predicate == "place-in"}
        doors = nx.Graph([(place_room[p], place_room[q])
                          for p, q in (a.args for a in pruned.init if a.predicate == "door")])
        doors.add_nodes_from(rooms)
        assert nx.is_connected(doors), spec.id
        needed = {room_of(house, house.parent(r)) for _, r in spec.moves}
        assert needed <= rooms


def test_pruning_cuts_ground_operators_by_orders_of_magnitude(house_specs):
    domain, problem = house_domain(), task_problem(house_specs["test-rearrangement-2-000"])
    full = len(ground(domain, problem).operators)
    pruned = len(ground(domain, prune(problem, domain)).operators)
    assert pruned * 100 < full


# --- SGPlan ------------------------------------------------------------------------------

def test_a_pruned_sgplan_problem_has_a_plan_valid_on_the_full_problem(sgplan_specs):
    domain = sgplan_domain()
    assert {s.task_type for s in sgplan_specs} == {"LoiL", "PaP", "SaP", "P2P", "PCoP",
                                                   "PHeP", "PClP"}
    for spec in sgplan_specs:
        problem = sgplan_problem(spec)
        pruned = prune(problem, domain)
        assert len(pruned.objects) < len(problem.objects), spec.id
        assert len(ground(domain, pruned).operators) < len(ground(domain, problem).operators)
        assert_sound(domain, problem, pruned)


def test_tools_are_the_appliances_the_goal_needs(sgplan_specs):
    domain = sgplan_domain()
    by_type = {s.task_type: sgplan_problem(s) for s in sgplan_specs}
    assert all(o.startswith("microwave") for o in tools(by_type["PHeP"], domain))
    assert all(o.startswith("fridge") for o in tools(by_type["PCoP"], domain))
    assert all(o.startswith("sinkbasin") for o in tools(by_type["PClP"], domain))
    assert tools(by_type["PHeP"], domain) and tools(by_type["PClP"], domain)
    assert tools(by_type["PaP"], domain) == tools(by_type["LoiL"], domain) == set()


def test_sgplan_pruning_keeps_every_candidate_of_a_quantified_goal(sgplan_specs):
    spec = next(s for s in sgplan_specs if s.task_type == "PaP")
    problem = sgplan_problem(spec)
    kept = relevant_objects(problem, sgplan_domain())
    wanted = {spec.classes["object"].lower(), spec.classes["receptacle"].lower()}
    assert {o.name for o in problem.objects if o.types[0] in wanted} <= kept


def test_pruning_an_unknown_domain_is_an_error():
    with pytest.raises(PDDLError, match="blocks"):
        prune(generate(5, 2), blocks_domain())


# --- the command ---------------------------------------------------------------------------

def test_prune_command_writes_the_pruned_problem(tmp_path, house_specs, capsys):
    domain, problem = house_domain(), task_problem(house_specs["test-rearrangement-1-000"])
    (tmp_path / "domain.pddl").write_text(write_domain(domain))
    (tmp_path / "problem.pddl").write_text(write_problem(problem))
    out = tmp_path / "pruned.pddl"
    assert prune_command(tmp_path / "domain.pddl", tmp_path / "problem.pddl", out) == 0
    line = capsys.readouterr().out.strip()
    pruned = load_problem(out, domain)
    assert line.startswith(f"kept {len(pruned.objects)} of {len(problem.objects)} objects")
    assert "\n" not in line
    assert pruned == prune(problem, domain)


def test_prune_command_rejects_bad_input(tmp_path):
    blocks = tmp_path / "blocks.pddl"
    blocks.write_text(write_domain(blocks_domain()))
    problem = tmp_path / "p.pddl"
    problem.write_text(write_problem(generate(4, 2)))
    with pytest.raises(PDDLError, match="blocks"):
        prune_command(blocks, problem, tmp_path / "out.pddl")
    with pytest.raises(PDDLError, match="cannot read"):
        prune_command(blocks, tmp_path / "missing.pddl", tmp_path / "out.pddl")
    (tmp_path / "bad.pddl").write_text("(define (problem")
    with pytest.raises(PDDLError):
        prune_command(blocks, tmp_path / "bad.pddl", tmp_path / "out.pddl")


# --- all of them (slow) ----------------------------------------------------------------------

@pytest.mark.slow
def test_every_pruned_default_house_task_has_a_plan_valid_on_the_full_problem():
    domain = house_domain()
    for spec in generate_tasks(seed=0):
        problem = task_problem(spec)
        assert_sound(domain, problem, prune(problem, domain))


@pytest.mark.slow
def test_pruned_sgplan_tasks_of_every_split_keep_plans_valid_on_the_full_problem():
    domain = sgplan_domain()
    for spec in sgplan_tasks(seed=0, limit=10):
        problem = sgplan_problem(spec)
        assert_sound(domain, problem, prune(problem, domain))
