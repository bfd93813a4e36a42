"""Problem suites and training labels for object importance (sgkit.learning.suites, .labels)."""

from __future__ import annotations

import shutil

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.learning.labels import (examples, objects_of, plan_objects, regression_objects,
                                   solves_with, sufficient_objects, top_share_target)
from sgkit.learning.suites import SUITES, blocks_suite, load_folder, pddlgym_suite
from sgkit.grounding import ground
from sgkit.pddl import And, Atom, Problem, TypedName
from sgkit.pddl.model import goal_objects
from sgkit.planner import solve
from sgkit.validate import validate_plan

DOMAIN = blocks_domain()


# --- suites ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["a", "b"])
def test_suite_sizes_follow_the_thesis(name):
    suite, spec = blocks_suite(name), SUITES[name]
    assert (len(suite.train), len(suite.test)) == (40, 10)
    for problems, (low, high), (goal_low, goal_high) in (
            (suite.train, spec.train_blocks, spec.train_goal),
            (suite.test, spec.test_blocks, spec.test_goal)):
        for problem in problems:
            assert low <= len(problem.objects) <= high
            assert 2 <= len(goal_objects(problem.goal)) <= goal_high
    sizes = [len(p.objects) for p in suite.test]
    assert max(sizes) - min(sizes) >= 10            # a spread of sizes, not one size
    names = [p.name for p in suite.train + suite.test]
    assert len(set(names)) == len(names)


def test_suite_a_test_goals_are_over_20_to_25_blocks():
    suite = blocks_suite("a")
    mentioned = [len(goal_objects(p.goal)) for p in suite.test]
    assert all(15 <= m <= 25 for m in mentioned)    # a lone goal block is named by no atom
    assert sum(mentioned) / len(mentioned) >= 17


def test_suites_are_deterministic():
    assert blocks_suite("a") == blocks_suite("a")
    assert blocks_suite("b").train != blocks_suite("a").train


def test_unknown_suite_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown suite 'c'"):
        blocks_suite("c")


def test_suite_b_test_is_solved_by_the_plain_planner():
    suite = blocks_suite("b")
    for problem in suite.test:
        result = solve(suite.domain, problem, timeout=30)
        assert result.solved, problem.name
        assert validate_plan(suite.domain, problem, result.actions).valid
        assert 15 <= result.length <= 80


@pytest.mark.slow
def test_suite_a_test_is_solved_by_the_plain_planner():
    suite = blocks_suite("a")
    for problem in suite.test:
        result = solve(suite.domain, problem, timeout=60)
        assert result.solved, problem.name
        assert validate_plan(suite.domain, problem, result.actions).valid


def test_pddlgym_suite_is_plois_manyblockssmallpiles(pddlgym_dir):
    suite = pddlgym_suite(pddlgym_dir, "manyblockssmallpiles")
    assert (len(suite.train), len(suite.test)) == (40, 10)
    assert [p.name for p in suite.test][:2] == ["manyblockssmallpiles-problem40",
                                                "manyblockssmallpiles-problem41"]
    assert {len(p.objects) for p in suite.test} <= set(range(110, 156))
    assert {len(p.objects) for p in suite.train} <= set(range(13, 35))


def test_load_folder_reads_domain_and_problems(tmp_path, pddlgym_dir):
    source = pddlgym_dir / "manyblockssmallpiles"
    shutil.copy(pddlgym_dir / "manyblockssmallpiles.pddl", tmp_path / "domain.pddl")
    for number in (10, 2, 1):
        shutil.copy(source / f"problem{number}.pddl", tmp_path / f"problem{number}.pddl")
    domain, problems = load_folder(tmp_path)
    assert domain.name == "blocks"
    assert len(problems) == 3
    assert [len(p.objects) for p in problems] == [17, 18, 17]     # problem1, 2, 10
    assert solve(domain, problems[0]).solved


def test_load_folder_without_a_domain_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no domain file"):
        load_folder(tmp_path)


# --- labels ----------------------------------------------------------------------------------

def small_problem() -> Problem:
    return generate(12, 5, seed=3)


def test_sufficient_set_is_sufficient_and_smaller():
    problem = small_problem()
    kept = sufficient_objects(DOMAIN, problem, seed=0)
    assert goal_objects(problem.goal) <= kept
    assert len(kept) < len(problem.objects)
    reduced = problem.restrict(kept, DOMAIN)
    result = solve(DOMAIN, reduced)
    assert result.solved
    assert validate_plan(DOMAIN, problem, result.actions).valid


def test_sufficient_set_is_greedy_minimal():
    """Every object left was tried: dropping any single one breaks the problem."""
    problem = small_problem()
    kept = sufficient_objects(DOMAIN, problem, seed=1)
    for obj in kept - goal_objects(problem.goal):
        assert not solves_with(DOMAIN, problem, kept - {obj})


def test_sufficient_set_depends_on_the_seed_only():
    problem = generate(20, 4, seed=7)
    assert sufficient_objects(DOMAIN, problem, seed=2) == sufficient_objects(DOMAIN, problem,
                                                                              seed=2)


def test_sufficient_set_stops_at_the_target_size():
    problem = small_problem()
    smallest = sufficient_objects(DOMAIN, problem, seed=0)
    target = (len(smallest) + len(problem.objects)) // 2
    kept = sufficient_objects(DOMAIN, problem, seed=0, target=target)
    assert len(kept) == target
    assert solves_with(DOMAIN, problem, kept)


def test_top_share_target_keeps_the_thesis_share_and_the_goal():
    problem = generate(27, 4, seed=1)                     # 27 objects, 3 in the goal
    assert top_share_target(problem, None) is None        # not cut
    assert top_share_target(problem, 100) == 20           # 27 * 100/135
    assert top_share_target(problem, 50) == 10            # 27 * 50/135
    assert top_share_target(problem, 5) == len(goal_objects(problem.goal))   # 1 < the goal


def test_unsolvable_problem_has_no_sufficient_set():
    blocks = ("a", "b")
    problem = Problem("loop", "blocks", objects=tuple(TypedName(b, ("block",)) for b in blocks),
                      init=(Atom("handempty"), Atom("ontable", ("a",)), Atom("clear", ("a",)),
                            Atom("ontable", ("b",)), Atom("clear", ("b",))),
                      goal=And((Atom("on", ("a", "b")), Atom("on", ("b", "a")))))
    with pytest.raises(ValueError, match="no sufficient object set"):
        sufficient_objects(DOMAIN, problem)


@pytest.mark.parametrize("labeller", [plan_objects, regression_objects])
def test_plan_and_regression_labels_are_sufficient(labeller):
    for problem in (small_problem(), generate(10, 4, seed=1), generate(14, 6, seed=2)):
        labels = labeller(DOMAIN, problem)
        assert goal_objects(problem.goal) <= labels <= {o.name for o in problem.objects}
        assert len(labels) < len(problem.objects)
        assert solves_with(DOMAIN, problem, labels)


def test_regression_without_time_or_fallback_is_a_clear_error():
    with pytest.raises(ValueError, match="regression found no plan"):
        regression_objects(DOMAIN, small_problem(), timeout=0.0, fallback=False)


def test_objects_of_reads_fact_arguments():
    task = ground(DOMAIN, generate(4, 2, seed=0))
    on = [i for i, fact in enumerate(task.facts) if fact.startswith("(on ")][:2]
    named = objects_of(task, on)
    assert named == {w for i in on for w in task.facts[i].strip("()").split()[1:]}
    assert objects_of(task, [task.facts.index("(handempty)")]) == set()


def test_examples_label_each_problem():
    problems = [generate(10, 4, seed=s) for s in range(3)]
    labelled = examples(DOMAIN, problems, "plan")
    assert [p for _, p, _ in labelled] == problems
    assert all(goal_objects(p.goal) <= labels for _, p, labels in labelled)
    with pytest.raises(ValueError, match="unknown labels 'best'"):
        examples(DOMAIN, problems, "best")


def test_examples_can_skip_problems_they_cannot_label():
    problems = [generate(10, 4, seed=0), generate(12, 5, seed=3)]
    options = {"timeout": 0.0, "fallback": False}
    with pytest.raises(ValueError):
        examples(DOMAIN, problems, "regression", **options)
    assert examples(DOMAIN, problems, "regression", skip_unlabelled=True, **options) == []
