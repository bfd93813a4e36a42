"""Scorers and the planners over scores (sgkit.learning.guidance, sgkit.learning.planners)."""

from __future__ import annotations

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.domains.house import generate_tasks as house_tasks
from sgkit.domains.house import house_domain
from sgkit.domains.house import task_problem as task_problem_of_house
from sgkit.domains.sgplan import generate_tasks, sgplan_domain, task_problem
from sgkit.learning.guidance import (goal_anchors, knn_scorer, label_scorer, make_scorer,
                                     random_scorer)
from sgkit.learning.labels import plan_objects, solves_with
from sgkit.learning.planners import (MODES, GuideOptions, goal_agenda, guided_plan,
                                     hierarchical, incremental, is_scene_problem, one_shot,
                                     room_members, support_closure, threshold_sets, top_k)
from sgkit.pddl import And, Atom, Exists, Problem, TypedName, parse_domain, parse_problem
from sgkit.pddl.model import goal_objects
from sgkit.planner import solve
from sgkit.scenegraph import SceneGraph, load_room
from sgkit.scenegraph.pddl import AGENT, AGENT_AT, scene_problem
from sgkit.validate import validate_plan

DOMAIN = blocks_domain()


def blocks(*names: str) -> tuple[TypedName, ...]:
    return tuple(TypedName(n, ("block",)) for n in names)


def piles_problem() -> Problem:
    """b2 on b0 on b1 | b3 | b4; the goal puts b1 on b4."""
    init = (Atom("handempty"), Atom("ontable", ("b1",)), Atom("on", ("b0", "b1")),
            Atom("on", ("b2", "b0")), Atom("clear", ("b2",)), Atom("ontable", ("b3",)),
            Atom("clear", ("b3",)), Atom("ontable", ("b4",)), Atom("clear", ("b4",)))
    return Problem("piles", "blocks", objects=blocks("b0", "b1", "b2", "b3", "b4"), init=init,
                   goal=And((Atom("on", ("b1", "b4")),)))


# --- scorers ---------------------------------------------------------------------------------

def test_random_scores_are_uniform_and_seeded():
    problem = generate(40, 10, seed=1)
    first = random_scorer(3)(DOMAIN, problem)
    assert first == random_scorer(3)(DOMAIN, problem)
    assert first != random_scorer(4)(DOMAIN, problem)
    assert set(first) == {o.name for o in problem.objects}
    assert all(0.0 <= s < 1.0 for s in first.values())
    assert len(set(first.values())) == len(first)


def test_knn_ranks_goal_adjacent_blocks_above_far_ones():
    scores = knn_scorer()(DOMAIN, piles_problem())
    assert scores["b1"] == scores["b4"] == 1.0            # the goal's blocks
    assert scores["b0"] == 0.5                            # on b1: one hop
    assert scores["b2"] == pytest.approx(1 / 3)           # on b0: two hops
    assert scores["b3"] == 0.0                            # another pile


def test_goal_anchors_of_an_existential_goal_are_its_typed_objects():
    problem = task_problem(generate_tasks(seed=0, limit=1)[1])     # put a SprayBottle ...
    anchors = goal_anchors(sgplan_domain(), problem)
    typed = {o.name for o in problem.objects if o.types[0] in ("spraybottle", "cabinet")}
    assert typed and anchors == typed | goal_objects(problem.goal)


def test_label_scorer_is_an_oracle():
    scores = label_scorer({"b1", "b4"})(DOMAIN, piles_problem())
    assert {o for o, s in scores.items() if s == 1.0} == {"b1", "b4"}
    assert sorted(scores.values()) == [0.0, 0.0, 0.0, 1.0, 1.0]


def test_make_scorer_errors_are_clear():
    with pytest.raises(ValueError, match="unknown guidance 'oracle'"):
        make_scorer("oracle")
    with pytest.raises(ValueError, match="needs a trained model"):
        make_scorer("gnn")


def test_model_scorer_wraps_a_trained_checkpoint(tmp_path):
    training = pytest.importorskip("sgkit.learning.training")
    problems = [generate(10, 4, seed=s) for s in range(4)]
    examples = [(DOMAIN, p, plan_objects(DOMAIN, p)) for p in problems]
    model = training.train(examples, training.TrainConfig(epochs=3, hidden=8), progress=False)
    path = tmp_path / "model.pt"
    model.save(path)
    problem = generate(15, 5, seed=9)
    scores = make_scorer("gnn", str(path))(DOMAIN, problem)
    assert scores == pytest.approx(model.scores(DOMAIN, problem))
    assert set(scores) == {o.name for o in problem.objects}
    result = guided_plan(DOMAIN, problem, "gnn", str(path), "incremental")
    assert result.solved
    assert validate_plan(DOMAIN, problem, result.actions).valid


# --- thresholds ------------------------------------------------------------------------------

def test_thresholds_fall_geometrically_and_skip_empty_steps():
    scores = {"a": 0.95, "b": 0.5, "c": 0.0}
    steps = list(threshold_sets(scores, 0.9, ["a", "b", "c"]))
    assert [keep for _, keep in steps] == [{"a"}, {"a", "b"}, {"a", "b", "c"}]
    assert steps[0][0] == 0.9
    assert 0.9 ** 7 <= steps[1][0] <= 0.5 < 0.9 ** 6      # the first threshold <= 0.5
    assert steps[2][0] == 0.0


def test_gamma_must_lie_between_zero_and_one():
    with pytest.raises(ValueError, match="gamma must lie strictly between 0 and 1"):
        next(threshold_sets({"a": 1.0}, 1.0, ["a"]))


# --- planners on Blocks ----------------------------------------------------------------------

def test_incremental_with_random_scores_is_complete_in_the_limit():
    problem = generate(40, 10, seed=4)
    result = incremental(DOMAIN, problem, random_scorer(0)(DOMAIN, problem), gamma=0.8)
    assert result.solved
    assert result.iterations > 1                          # random scores needed recourse
    assert result.iterations == len(result.thresholds)
    assert result.thresholds == sorted(result.thresholds, reverse=True)
    assert validate_plan(DOMAIN, problem, result.actions).valid
    assert result.objects_total == 40


@pytest.mark.parametrize("n, goal, seed, strategy", [(40, 10, 4, "lazy-gbfs"),
                                                     (24, 6, 3, "gbfs")])
def test_incremental_with_oracle_scores_solves_at_once_with_less(n, goal, seed, strategy):
    """Fewer objects, fewer successors. Lazy greedy search with preferred operators already
    ignores irrelevant blocks when it *expands* (its expansions stay the same), but still
    generates their successors; eager greedy search expands fewer nodes too."""
    problem = generate(n, goal, seed=seed)
    plain = solve(DOMAIN, problem, strategy=strategy)
    sufficient = plan_objects(DOMAIN, problem)
    result = incremental(DOMAIN, problem, label_scorer(sufficient)(DOMAIN, problem),
                         strategy=strategy)
    assert result.solved and result.iterations == 1
    assert result.objects_used == len(sufficient) < len(problem.objects)
    assert result.kept == frozenset(sufficient)
    assert result.expanded <= plain.expanded
    assert result.generated < plain.generated / 2
    if strategy == "gbfs":
        assert result.expanded < plain.expanded
    assert validate_plan(DOMAIN, problem, result.actions).valid


def test_one_shot_with_too_high_a_threshold_fails_cleanly():
    problem = generate(30, 8, seed=2)
    scores = knn_scorer()(DOMAIN, problem)
    result = one_shot(DOMAIN, problem, scores, threshold=0.99)
    assert not result.solved
    assert result.reason == "failed"
    assert result.iterations == 1
    assert result.objects_used == len(goal_objects(problem.goal))
    assert result.actions == []


def test_one_shot_with_a_sufficient_set_solves():
    problem = generate(30, 8, seed=2)
    scores = label_scorer(plan_objects(DOMAIN, problem))(DOMAIN, problem)
    result = one_shot(DOMAIN, problem, scores, threshold=0.5)
    assert result.solved and result.iterations == 1


@pytest.mark.parametrize("k", [0, 5, 12])
def test_top_k_uses_exactly_k_and_the_goal_objects(k):
    problem = generate(30, 8, seed=2)
    scores = random_scorer(1)(DOMAIN, problem)
    goal = goal_objects(problem.goal)
    result = top_k(DOMAIN, problem, scores, k=k)
    assert result.objects_used == k + len(goal)
    assert goal <= result.kept
    chosen = result.kept - goal
    others = [o.name for o in problem.objects if o.name not in goal]
    assert all(scores[c] >= scores[o] for c in chosen for o in others if o not in chosen)


def test_top_k_with_every_object_solves():
    problem = generate(30, 8, seed=2)
    result = top_k(DOMAIN, problem, random_scorer(1)(DOMAIN, problem), k=30)
    assert result.solved and result.objects_used == 30


HALL = """
(define (domain hall)
  (:requirements :strips :typing :universal-preconditions)
  (:types door)
  (:predicates (open ?d - door) (out))
  (:action open-door :parameters (?d - door) :precondition (and) :effect (open ?d))
  (:action leave :parameters () :precondition (forall (?d - door) (open ?d)) :effect (out)))
"""
HALL_PROBLEM = """
(define (problem two-doors) (:domain hall)
  (:objects front back - door) (:init) (:goal (out)))
"""


def test_a_reduced_plan_invalid_on_the_full_problem_is_rejected():
    """Without the back door, "open the front door and leave" is a plan; with it, not."""
    domain = parse_domain(HALL)
    problem = parse_problem(HALL_PROBLEM, domain)
    scores = {"front": 1.0, "back": 0.1}
    once = one_shot(domain, problem, scores, threshold=0.5)
    assert not once.solved and once.reason == "failed" and once.invalid_plans == 1
    result = incremental(domain, problem, scores)
    assert result.solved
    assert (result.iterations, result.invalid_plans, result.objects_used) == (2, 1, 2)
    assert validate_plan(domain, problem, result.actions).valid


def test_timeout_stops_the_incremental_planner():
    problem = generate(40, 10, seed=4)
    result = incremental(DOMAIN, problem, random_scorer(0)(DOMAIN, problem), timeout=0.0)
    assert not result.solved
    assert result.reason == "timeout"


# --- one options object ---------------------------------------------------------------------

def test_an_options_object_and_keywords_plan_alike():
    problem = generate(30, 8, seed=2)
    scores = random_scorer(0)(DOMAIN, problem)
    given = incremental(DOMAIN, problem, scores, options=GuideOptions(gamma=0.8, timeout=60))
    keywords = incremental(DOMAIN, problem, scores, gamma=0.8, timeout=60)
    assert given.solved and given.attempts == keywords.attempts
    assert given.thresholds[:2] == pytest.approx([0.8, 0.64])


def test_keywords_replace_the_fields_of_the_options_given():
    problem = generate(30, 8, seed=2)
    scores = random_scorer(0)(DOMAIN, problem)
    result = incremental(DOMAIN, problem, scores, options=GuideOptions(gamma=0.5), gamma=0.8)
    assert result.thresholds[0] == pytest.approx(0.8)


def test_the_one_shot_threshold_is_its_own_field():
    problem = generate(30, 8, seed=2)
    everything = guided_plan(DOMAIN, problem, "knn", mode="one-shot", gamma=0.9, threshold=0.0)
    assert everything.objects_used == everything.objects_total == 30
    assert everything.thresholds == [0.0]


def test_a_positional_gamma_is_refused():
    problem = piles_problem()
    with pytest.raises(TypeError):
        incremental(DOMAIN, problem, {}, 0.9)


def test_the_goal_agenda_takes_no_solver():
    with pytest.raises(ValueError, match="takes no solver"):
        goal_agenda(DOMAIN, piles_problem(), knn_scorer(), solver=lambda d, p, t: solve(d, p))


# --- guided_plan, the command line's entry ---------------------------------------------------

@pytest.mark.parametrize("mode", ["incremental", "one-shot", "top-k"])
def test_guided_plan_reports_what_guidance_did(mode):
    problem = generate(30, 8, seed=2)
    result = guided_plan(DOMAIN, problem, "knn", None, mode, gamma=0.9, threshold=0.9, k=30,
                         seed=0, timeout=60)
    assert result.objects_total == 30
    assert 0 < result.objects_used <= 30
    assert result.iterations >= 1
    assert result.inference_time >= 0.0
    assert result.total_time >= result.inference_time
    if mode == "one-shot":
        assert result.iterations == 1
        assert result.solved == validate_plan(DOMAIN, problem, result.actions).valid
    else:                                   # complete, or given every object
        assert result.solved
        assert validate_plan(DOMAIN, problem, result.actions).valid


def test_guided_plan_rejects_unknown_modes():
    with pytest.raises(ValueError, match="unknown mode 'greedy'"):
        guided_plan(DOMAIN, piles_problem(), "random", mode="greedy")
    assert "hierarchical" in MODES


def test_hierarchical_needs_a_scene_graph_problem():
    with pytest.raises(ValueError, match="writes no scene graph"):
        hierarchical(DOMAIN, piles_problem(), {})


# --- scene graphs ----------------------------------------------------------------------------

def sgplan_problem() -> Problem:
    return task_problem(generate_tasks(seed=0, limit=1)[1])


def test_kept_objects_bring_their_ancestors_in_scene_graphs():
    problem, domain = sgplan_problem(), sgplan_domain()
    assert is_scene_problem(domain) and not is_scene_problem(DOMAIN)
    closure = support_closure(domain, problem)
    facts = {(a.predicate, a.args[0]): a.args[1] for a in problem.init if len(a.args) == 2}
    item = next(a.args[0] for a in problem.init if a.predicate == "inreceptacle")
    receptacle = facts["inreceptacle", item]
    place = facts["receptacleatlocation", receptacle]
    start = facts["atlocation", AGENT]
    at_start = {a.args[0] for a in problem.init
                if a.predicate == "receptacleatlocation" and a.args[1] == start}
    kept = closure({item})
    assert {item, receptacle, place, AGENT, start} | at_start <= kept
    assert closure(set()) == {AGENT, start} | at_start | goal_objects(problem.goal)
    assert len(kept) < len(problem.objects)
    assert support_closure(DOMAIN, piles_problem())({"b0"}) == {"b0"}


@pytest.mark.parametrize("guidance, tasks", [("knn", 6), ("random", 2)])
def test_incremental_solves_sgplan_tasks(guidance, tasks):
    domain = sgplan_domain()
    for spec in generate_tasks(seed=0, limit=1)[:tasks]:
        problem = task_problem(spec)
        result = guided_plan(domain, problem, guidance, timeout=60)
        assert result.solved, spec.id
        assert validate_plan(domain, problem, result.actions).valid
        assert support_closure(domain, problem)(set(result.kept)) == set(result.kept)
        if guidance == "knn":
            assert result.objects_used < result.objects_total


def house() -> tuple[SceneGraph, Problem]:
    """A kitchen and a living room; the task is in the kitchen."""
    scene = load_room(1, SceneGraph("house"), prefix="k_")
    load_room(201, scene, prefix="l_")
    scene.connect_rooms("k_floorplan1", "l_floorplan201")
    scene.add_object("apple_1", "Apple", "k_fridge_1")
    scene.add_object("apple_2", "Apple", "k_countertop_1")
    scene.add_object("remotecontrol_1", "RemoteControl", "l_sofa_1")
    scene.add_object("remotecontrol_2", "RemoteControl", "l_coffeetable_1")
    scene.add_object("pillow_1", "Pillow", "l_sofa_1")
    scene.graph.graph[AGENT_AT] = "k_place_countertop_2"
    goal = Exists((TypedName("?o", ("apple",)),), Atom("inreceptacle", ("?o", "k_countertop_2")))
    return scene, scene_problem(scene, goal, "house-apple")


def test_hierarchical_plans_in_the_best_room_first():
    scene, problem = house()
    domain = sgplan_domain()
    members = room_members(domain, problem, scene)
    assert set(members) == {"k_floorplan1", "l_floorplan201"}
    assert room_members(domain, problem) == {}          # SGPlan's PDDL has no rooms
    assert "remotecontrol_1" in members["l_floorplan201"]
    assert "apple_1" in members["k_floorplan1"]
    scores = knn_scorer()(domain, problem)
    result = hierarchical(domain, problem, scores, scene=scene)
    assert result.solved
    assert validate_plan(domain, problem, result.actions).valid
    assert not result.kept & set(members["l_floorplan201"])    # the living room was not needed
    assert solves_with(domain, problem, set(result.kept))


def test_houses_plan_on_a_few_rooms_and_objects():
    domain = house_domain()
    spec = next(s for s in house_tasks(seed=0, limit=1) if s.id.startswith("test-rearr"))
    problem = task_problem_of_house(spec)
    members = room_members(domain, problem)
    assert len(members) >= 4
    assert all(room in names for room, names in members.items())
    assert sum(map(len, members.values())) < len(problem.objects)     # robot, slots, classes
    scores = knn_scorer()(domain, problem)
    for result in (incremental(domain, problem, scores),
                   hierarchical(domain, problem, scores)):
        assert result.solved
        assert validate_plan(domain, problem, result.actions).valid
        assert result.objects_used < len(problem.objects) / 2
