"""Tests for sgkit.domains.sgplan: the domain of Table 4, scene instantiation, the task types
of Table 3, the splits of Table 2, well-posedness and ``sgkit sgplan generate``.

The fast tests plan a stratified sample (3 tasks of every split and type, 81 in all); the
slow ones sample and plan all 7080.
"""

from __future__ import annotations

import csv
import hashlib
import random
from collections import Counter
from dataclasses import replace
from multiprocessing import Pool
from pathlib import Path

import pytest
from conftest import read_strictly

from sgkit.cli import main
from sgkit.domains.sgplan import (SPLITS, TASK_COUNTS, TASK_TYPES, check_tasks,
                                  domain_text, eligible_floor_plans, generate_tasks,
                                  instantiate, item_classes, make_spec, options,
                                  receptacle_classes, sgplan_domain, task_problem, task_scene,
                                  well_posed, write_tasks)
from sgkit.domains.sgplan.generate import task_keys
from sgkit.domains.sgplan.scenes import MAX_COPIES
from sgkit.domains.sgplan.tasks import goal
from sgkit.grounding import ground
from sgkit.pddl import load_domain, load_problem, parse_problem, write_problem
from sgkit.pddl.model import Increase
from sgkit.planner import solve
from sgkit.scenegraph import (floor_plans, receptacles_for, room_type_of, split_of,
                              task_room_types)
from sgkit.scenegraph.pddl import class_constant, type_name
from sgkit.validate import validate_plan


@pytest.fixture(scope="module")
def sample():
    """Three tasks of every split and type: the stratified sample the fast tests plan."""
    return generate_tasks(seed=0, limit=3)


# --- the domain ----------------------------------------------------------------------------

TABLE_4_COSTS = {"look": 0, "examine-receptacle": 0, "go-to-location": 1, "open-object": 1,
                 "close-object": 1, "pickup-object": 1, "put-object": 1, "stack-object": 1,
                 "unstack-object": 1, "clean-object": 5, "heat-object": 5, "cool-object": 5,
                 "toggle-object": 5, "slice-object": 5}


def test_the_domain_has_table_4s_actions_and_costs():
    domain = sgplan_domain()
    costs = {a.name: [p.amount for p in a.effect.parts if isinstance(p, Increase)]
             for a in domain.actions}
    assert costs == {name: [cost] for name, cost in TABLE_4_COSTS.items()}
    assert ":action-costs" in domain.requirements


def test_the_domain_declares_a_type_and_a_constant_for_every_class_of_the_catalog():
    domain = sgplan_domain()
    parents = {t.name: t.types for t in domain.types}
    assert sorted(n for n, p in parents.items() if p == ("item",)) == \
        sorted(type_name(c) for c in item_classes())
    assert sorted(n for n, p in parents.items() if p == ("receptacle",)) == \
        sorted(type_name(c) for c in receptacle_classes())
    constants = {c.name: c.types for c in domain.constants}
    assert constants == {**{class_constant(c): ("otype",) for c in item_classes()},
                         **{class_constant(c): ("rtype",) for c in receptacle_classes()}}


def test_the_domain_file_is_what_generate_copies():
    assert domain_text().startswith("; The SGPlan domain of sgkit")


# --- scenes ----------------------------------------------------------------------------------

def test_instantiation_is_reproducible_from_a_seed_string():
    first = instantiate(12, random.Random("seed"))
    again = instantiate(12, random.Random("seed"))
    other = instantiate(12, random.Random("other"))

    def where(scene):
        return [(o, scene.parent(o)) for o in scene.nodes("object")]
    assert where(first) == where(again)
    assert where(first) != where(other)
    assert first.graph.graph["agent_at"] == again.graph.graph["agent_at"]


def test_every_object_is_of_a_room_class_and_in_a_compatible_receptacle():
    for floor_plan in (1, 12, 201, 305, 410):
        scene = instantiate(floor_plan, random.Random(f"t{floor_plan}"))
        room_classes = set(scene[scene.nodes("room")[0]]["classes"])
        counts = Counter(scene[o]["cls"] for o in scene.nodes("object"))
        assert set(counts) <= room_classes & set(item_classes())
        assert max(counts.values()) <= MAX_COPIES
        for obj in scene.nodes("object"):
            support = scene.parent(obj)
            if scene.layer_of(support) == "receptacle" and scene[obj]["cls"] != "DeskLamp":
                assert scene[support]["cls"] in receptacles_for(scene[obj]["cls"])
            else:
                assert scene[obj]["cls"] in ("DeskLamp", "FloorLamp")


def test_a_kitchen_holds_on_the_order_of_a_hundred_objects():
    scene = instantiate(12, random.Random("kitchen"))
    pddl_objects = 1 + sum(len(scene.nodes(layer)) for layer in ("place", "receptacle", "object"))
    assert 40 <= len(scene.nodes("object")) and 80 <= pddl_objects <= 150


# --- task types and splits ---------------------------------------------------------------------

def test_task_counts_are_table_2():
    per_split = {split: sum(counts.values()) for split, counts in TASK_COUNTS.items()}
    assert per_split == {"train": 6374, "validation": 200, "test-seen": 251, "test-unseen": 255}
    keys = Counter((split, code) for split, code, _ in task_keys())
    assert keys == Counter({(s, c): n for s, counts in TASK_COUNTS.items()
                            for c, n in counts.items() if n})
    assert sum(keys.values()) == 7080
    per_type = Counter()
    for (_, code), n in keys.items():
        per_type[code] += n
    # Table 2's total row says 984 for PCoP, but its four cells add up to 994 (and the
    # split totals to 7080 only with 994): the cells are taken as right.
    assert per_type == {"LoiL": 794, "PaP": 1110, "SaP": 1055, "P2P": 1165, "PCoP": 994,
                        "PHeP": 994, "PClP": 968}


def test_tasks_go_only_to_allowed_room_types_and_the_splits_floor_plans():
    allowed = task_room_types()
    for split in SPLITS:
        for code, task in TASK_TYPES.items():
            plans = eligible_floor_plans(split, code)
            assert plans, (split, code)
            assert {room_type_of(n) for n in plans} <= set(allowed[task.alfworld])
            expected = "test" if split == "test-unseen" else "train"
            assert {split_of(n) for n in plans} == {expected}
    assert {room_type_of(n) for n in eligible_floor_plans("train", "PHeP")} == {"Kitchen"}


def test_the_sample_follows_the_split_and_room_rules(sample):
    assert len(sample) == 81 and len({s.id for s in sample}) == 81
    for spec in sample:
        assert spec.floor_plan in eligible_floor_plans(spec.split, spec.task_type)
        assert (split_of(spec.floor_plan) == "test") == (spec.split == "test-unseen")
        assert set(spec.classes) == set(TASK_TYPES[spec.task_type].roles)


def test_a_spec_is_a_pure_function_of_seed_split_type_and_index(sample):
    spec = sample[4]
    index = int(spec.id.rsplit("-", 1)[1])
    assert make_spec(0, spec.split, spec.task_type, index) == spec
    assert make_spec(1, spec.split, spec.task_type, index) != spec
    assert write_problem(task_problem(spec)) == write_problem(task_problem(spec))


def test_options_exclude_goals_that_already_hold():
    scene = instantiate(12, random.Random("options"))
    for choice in options("PaP", scene):
        where = [scene.parent(o) for o in scene.nodes("object")
                 if scene[o]["cls"] == choice["object"]]
        assert choice["receptacle"] not in {scene[w]["cls"] for w in where}
    assert all(c["receptacle"] != "Microwave" for c in options("PHeP", scene))
    assert options("PHeP", instantiate(301, random.Random("bedroom"))) == []


def test_only_stack_and_place_problems_state_can_stack(sample):
    for spec in sample[:40]:
        stacks = [a for a in task_problem(spec).init if a.predicate == "canstack"]
        if spec.task_type == "SaP":
            assert stacks == [a for a in stacks if a.args == (
                class_constant(spec.classes["container"]), class_constant(spec.classes["object"]))]
            assert len(stacks) == 1
        else:
            assert stacks == []


# --- well-posedness ---------------------------------------------------------------------------

def test_the_sample_is_well_posed_and_solved_with_valid_plans(sample):
    checks = check_tasks(sample, jobs=2)
    assert [c.issues for c in checks if not c.ok] == []
    assert all(c.plan_length >= 1 for c in checks)


def test_a_plan_for_a_sampled_task_validates_and_reaches_the_goal(sample):
    spec = next(s for s in sample if s.task_type == "PHeP")
    domain, problem = sgplan_domain(), task_problem(spec)
    result = solve(domain, problem)
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached
    assert any(step.startswith("(heat-object") for step in result.actions)
    assert report.cost > result.length          # heating costs 5 (Table 4)


def test_well_posed_names_what_is_wrong(sample):
    domain = sgplan_domain()
    spec = next(s for s in sample if s.task_type == "PaP")
    problem = task_problem(spec)
    assert well_posed(domain, problem) == []
    scene = task_scene(spec)
    obj = next(o for o in scene.nodes("object") if scene[o]["cls"] == spec.classes["object"])
    already = goal("PaP", {"object": spec.classes["object"],
                           "receptacle": scene[scene.parent(obj)]["cls"]})
    assert well_posed(domain, replace(problem, goal=already)) == [
        "the goal is already true in the initial state"]
    absent = goal("PaP", {"object": "BaseballBat", "receptacle": spec.classes["receptacle"]})
    assert "no object of type baseballbat" in well_posed(domain, replace(problem, goal=absent))[0]


def test_ground_operators_stay_in_the_low_thousands(sample):
    for spec in sample[::10]:
        task = ground(sgplan_domain(), task_problem(spec))
        assert 50 < len(task.operators) < 10000


# --- files and the command line -----------------------------------------------------------------

def _digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_generate_is_reproducible_bit_for_bit(tmp_path):
    write_tasks(tmp_path / "a", seed=3, limit=1)
    write_tasks(tmp_path / "b", seed=3, limit=1, jobs=2)
    write_tasks(tmp_path / "c", seed=3, limit=2)
    a, b, c = (_digest(tmp_path / name) for name in "abc")
    assert a == b
    assert len(a) == 2 + 27                              # domain, index, one task per stratum
    assert {k: v for k, v in c.items() if k in a and k != "tasks.csv"} == \
        {k: v for k, v in a.items() if k != "tasks.csv"}
    write_tasks(tmp_path / "d", seed=4, limit=1)
    assert _digest(tmp_path / "d") != a


def test_the_cli_writes_the_domain_the_problems_and_the_index(tmp_path, capsys):
    assert main(["sgplan", "generate", "--out", str(tmp_path), "--limit", "1", "--seed", "5"]) == 0
    assert "wrote 27 tasks" in capsys.readouterr().out
    assert (tmp_path / "domain.pddl").read_text() == domain_text()
    with open(tmp_path / "tasks.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["id", "split", "task_type", "scene", "room_type", "objects",
                             "task", "problem"]
    assert Counter(r["split"] for r in rows) == {"train": 7, "validation": 6, "test-seen": 7,
                                                 "test-unseen": 7}
    domain = sgplan_domain()
    for row in rows:
        path = tmp_path / row["problem"]
        problem = parse_problem(path.read_text(), domain, str(path))
        assert problem.name == row["id"] and len(problem.objects) == int(row["objects"])
        assert row["scene"].startswith("FloorPlan")


def test_the_cli_check_flag_plans_every_task(tmp_path, capsys):
    code = main(["sgplan", "generate", "--out", str(tmp_path), "--limit", "1", "--check"])
    out = capsys.readouterr().out
    assert code == 0 and "27 of 27 tasks solved with valid plans" in out


def strict_reading(folder: Path, problem_file: str) -> str | None:
    """None if unified-planning reads the task as sgkit does (same objects, same initial
    facts), else what went wrong."""
    try:
        read = read_strictly(folder / "domain.pddl", folder / problem_file)
    except Exception as error:           # the reader's own error types (UPTypeError, ...)
        return f"{problem_file}: {type(error).__name__}: {error}"
    domain = load_domain(folder / "domain.pddl")
    problem = load_problem(folder / problem_file, domain)
    if (len(read.all_objects), len(read.explicit_initial_values)) != \
            (len(problem.objects) + len(domain.constants), len(problem.init)):
        return f"{problem_file}: unified-planning reads other objects or facts"
    return None


def test_unified_planning_reads_a_task_of_every_split_and_type(tmp_path):
    specs = write_tasks(tmp_path, seed=0, limit=1)
    assert len({(s.split, s.task_type) for s in specs}) == len(specs) == 27
    assert [strict_reading(tmp_path, s.problem_file) for s in specs] == [None] * 27


def test_the_generator_refuses_an_ill_typed_task(sample, monkeypatch):
    from sgkit.domains.sgplan import generate
    from sgkit.pddl import Atom

    spec = sample[0]
    problem = task_problem(spec)
    wrong = replace(problem, init=problem.init + (Atom("openable", ("robot",)),))
    monkeypatch.setattr(generate, "task_problem", lambda _: wrong)
    with pytest.raises(ValueError, match=r"ill-typed \(openable robot\): argument 1 of "
                                         r"'openable' is 'robot' of type 'agent', but "
                                         r"'openable' expects 'receptacle'"):
        generate._render((0, spec.split, spec.task_type, 0))


def test_a_cached_task_folder_from_an_older_generator_is_not_current(tmp_path):
    from sgkit.domains.sgplan.generate import _current

    specs = write_tasks(tmp_path, seed=0, limit=1)
    assert _current(tmp_path, seed=0) and not _current(tmp_path, seed=1)
    first = tmp_path / specs[0].problem_file
    first.write_text(first.read_text().replace("(:init", "(:init (openable robot)"))
    assert not _current(tmp_path, seed=0)


def test_the_cli_rejects_a_bad_limit(capsys):
    with pytest.raises(SystemExit) as error:
        main(["sgplan", "generate", "--limit", "0"])
    assert error.value.code == 2


# --- all 7080 (slow) -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def everything():
    return generate_tasks(seed=0, jobs=2)


@pytest.mark.slow
def test_all_tasks_follow_table_2_and_the_split_rules(everything):
    counts = Counter((s.split, s.task_type) for s in everything)
    assert counts == Counter({(s, c): n for s, cs in TASK_COUNTS.items() for c, n in cs.items() if n})
    test_plans = set(floor_plans(split="test"))
    for spec in everything:
        assert (spec.floor_plan in test_plans) == (spec.split == "test-unseen")
        assert room_type_of(spec.floor_plan) in task_room_types()[TASK_TYPES[spec.task_type].alfworld]


@pytest.mark.slow
def test_all_tasks_are_well_posed_and_solved_with_valid_plans(everything):
    checks = check_tasks(everything, jobs=2)
    assert [(c.id, c.issues) for c in checks if not c.ok] == []


def _strict_reading(arguments: tuple[Path, str]) -> str | None:
    return strict_reading(*arguments)


@pytest.mark.slow
def test_unified_planning_reads_all_tasks(tmp_path):
    specs = write_tasks(tmp_path, seed=0, jobs=2)
    with Pool(2) as pool:
        problems = pool.map(_strict_reading, [(tmp_path, s.problem_file) for s in specs],
                            chunksize=20)
    assert len(problems) == 7080 and [p for p in problems if p] == []
