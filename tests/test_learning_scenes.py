"""Learning to plan on scene graphs (issue 5, beyond the thesis): the shipped house and SGPlan
checkpoints, the goal agenda planner, SCRUB as a scorer, and benchmarks/learning_scenes.py.

No test here times anything: speed is what the benchmark reports.
"""

from __future__ import annotations

import csv
from dataclasses import replace

import pytest

from sgkit.domains import house, sgplan
from sgkit.bench import experiments, scenes
from sgkit.learning.guidance import knn_scorer, label_scorer, pruning_scorer
from sgkit.learning.planners import agenda, goal_agenda, hierarchical, incremental
from sgkit.learning.training import TrainedModel
from sgkit.paths import shipped_model
from sgkit.pddl.model import And, Atom, Exists, Not, TypedName
from sgkit.scenegraph.prune import relevant_objects
from sgkit.validate import validate_plan


@pytest.fixture(scope="module")
def script(benchmark_script):
    return benchmark_script("learning_scenes")


@pytest.fixture(scope="module")
def house_task():
    """A test-house task with three items to move (unseen floor plans)."""
    return house.task_problem(house.make_spec(0, "test", "rearrangement-5", 1))


def assert_valid(domain, problem, result):
    assert result.solved, result.reason
    report = validate_plan(domain, problem, result.actions)
    assert report.valid and report.goal_reached, report.failure


# --- the shipped checkpoints ----------------------------------------------------------------

def test_the_house_checkpoint_loads_and_guides_plans_on_unseen_houses(house_task):
    domain = house.house_domain()
    model = TrainedModel.load(shipped_model("ploi-house"), domain)
    assert model.config.model == "gnn" and model.vocabulary.domain == "house"
    for planner in (incremental, hierarchical):
        result = planner(domain, house_task, model.scores(domain, house_task), timeout=60)
        assert_valid(domain, house_task, result)
        assert result.objects_used < len(house_task.objects) / 3
    result = goal_agenda(domain, house_task, model.scores, timeout=60)
    assert_valid(domain, house_task, result)


def test_the_sgplan_checkpoint_loads_and_solves_test_unseen_tasks():
    domain = sgplan.sgplan_domain()
    model = TrainedModel.load(shipped_model("ploi-sgplan"), domain)
    assert model.vocabulary.domain == "sgplan"
    for code in ("PaP", "PCoP"):
        problem = sgplan.task_problem(sgplan.make_spec(0, "test-unseen", code, 0))
        result = incremental(domain, problem, model.scores(domain, problem), timeout=60)
        assert_valid(domain, problem, result)


def test_a_scene_checkpoint_refuses_the_other_domain():
    with pytest.raises(ValueError, match="does not match the vocabulary"):
        TrainedModel.load(shipped_model("ploi-house"), sgplan.sgplan_domain())


# --- the goal agenda ---------------------------------------------------------------------------

def test_agenda_lists_ground_goal_literals_and_refuses_quantified_goals():
    facts = (Atom("in", ("apple_1", "fridge_1")), Not(Atom("in", ("cup_1", "sink_1"))))
    assert agenda(And(facts)) == list(facts)
    assert agenda(facts[0]) == [facts[0]]
    quantified = Exists((TypedName("?o", ("item",)),), Atom("in", ("?o", "fridge_1")))
    assert agenda(quantified) == []
    assert agenda(And((facts[0], quantified))) == []


def test_goal_agenda_plans_one_fact_after_another_on_small_problems(house_task):
    domain = house.house_domain()
    result = goal_agenda(domain, house_task, label_scorer([]), timeout=60)
    assert_valid(domain, house_task, result)
    assert result.iterations == len(agenda(house_task.goal)) == 5      # one attempt a step
    whole = relevant_objects(house_task, domain)
    first = replace(house_task, goal=And(agenda(house_task.goal)[:1]))
    assert len(relevant_objects(first, domain)) < len(whole)


def test_goal_agenda_falls_back_to_incremental_on_an_existential_goal():
    domain = sgplan.sgplan_domain()
    problem = sgplan.task_problem(sgplan.make_spec(0, "test-unseen", "PaP", 0))
    result = goal_agenda(domain, problem, knn_scorer(), timeout=60)
    assert_valid(domain, problem, result)


# --- SCRUB as a method ------------------------------------------------------------------------

def test_pruning_scorer_scores_exactly_what_pruning_keeps(house_task):
    domain = house.house_domain()
    scores = pruning_scorer()(domain, house_task)
    assert set(scores) == {o.name for o in house_task.objects}
    assert {o for o, s in scores.items() if s == 1.0} == (
        relevant_objects(house_task, domain) & set(scores))


def test_the_scrub_method_plans_once_on_the_pruned_problem(house_task):
    domain = house.house_domain()
    result = experiments.pruned()(domain, house_task, 60)
    assert_valid(domain, house_task, result)
    assert result.iterations == 1
    assert result.objects_used == len(relevant_objects(house_task, domain) &
                                      {o.name for o in house_task.objects})


# --- the benchmark script ---------------------------------------------------------------------

def test_rearrangement_tasks_are_reproducible_and_in_the_test_houses():
    first, again = scenes.rearrangement("test", 3, 10), scenes.rearrangement("test", 3, 10)
    assert first == again
    assert len(agenda(first.goal)) == 10
    assert len({atom.args[0] for atom in agenda(first.goal)}) == 10     # ten distinct items
    assert first.name == "test-rearrangement-10-003"


def test_quick_run_writes_the_report_figures_and_results(script, tmp_path):
    assert script.main(["--quick", "--out", str(tmp_path)]) == 0
    page = (tmp_path / "learning_scenes.md").read_text()
    assert "## Target: houses, Rearrangement(10)" in page and "load average" in page
    for figure in ("times", "objects"):
        assert (tmp_path / "figures" / f"learning_scenes-{figure}.png").stat().st_size > 0
    with open(tmp_path / "results" / "learning_scenes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert {r["method"] for r in rows} == {"plain", "SCRUB", "random", "K-NN", "PLOI",
                                           "PLOI hierarchical", "PLOI goal agenda",
                                           "SCRUB goal agenda"}
    assert {r["suite"] for r in rows} == {"Houses", "SGPlan test-unseen"}
    for column in ("method", "problem", "objects", "solved", "time_s", "inference_s",
                   "plan_length", "objects_used", "objects_total", "iterations"):
        assert column in rows[0]
    problems = {r["problem"] for r in rows}
    assert len(rows) == 8 * len(problems)
