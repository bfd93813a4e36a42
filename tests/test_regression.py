"""Tests for sgkit.search.regression: regress(), HSPr's fact costs and the backward planner.

``regress`` is checked on hand-made operators, case by case and then exhaustively: over
every state of a five-fact world, a state satisfying the regressed partial state must
reach the original one through the operator (soundness), and for operators without
conditional effects every state that does so must satisfy it (regression computes the
weakest precondition). The planner's plans are checked by the independent validator, its
trajectory against a forward replay of the plan, and its optimal mode against brute force.
"""

from __future__ import annotations

from heapq import heappop, heappush
from itertools import combinations, count
from math import inf
from pathlib import Path

import pytest

from sgkit.domains import blocks
from sgkit.domains.pddlgym import problem_files
from sgkit.grounding import ConditionalEffect, Operator, Task, ground
from sgkit.heuristics import make_heuristic
from sgkit.pddl import load, parse_domain, parse_problem
from sgkit.search import Budget, RegressionResult, regress, regression_plan, search
from sgkit.grounding.mutexes import Mutexes
from sgkit.search.regression import FactCosts
from sgkit.validate import validate_plan
from test_search import COURIER_DOMAIN, COURIER_PROBLEM, VAULT_DOMAIN, vault_problem

F = frozenset
A, B, C, G, K = range(5)          # five facts: two preconditions, a condition, goal, keep


def op(pre=(), add=(), delete=(), neg_pre=(), conditional=(), cost=1.0, name="(o)"):
    return Operator(name, F(pre), F(add), F(delete), cost, F(neg_pre), tuple(conditional))


def when(pre=(), neg_pre=(), add=(), delete=()):
    return ConditionalEffect(F(pre), F(neg_pre), F(add), F(delete))


# --- regress, case by case -------------------------------------------------------------

def test_what_the_operator_achieves_is_replaced_by_its_preconditions():
    assert regress((F({G, K}), F()), op(pre={A, B}, add={G}, delete={C})) == (F({A, B, K}), F())


def test_an_operator_achieving_nothing_asked_for_is_irrelevant():
    assert regress((F({G, K}), F()), op(pre={A}, add={B})) is None


def test_an_operator_destroying_a_required_fact_is_inconsistent():
    assert regress((F({G, K}), F()), op(pre={A}, add={G}, delete={K})) is None


def test_an_operator_adding_a_forbidden_fact_is_inconsistent():
    assert regress((F({G}), F({C})), op(pre={A}, add={G, C})) is None


def test_deleting_a_forbidden_fact_achieves_it():
    assert regress((F({K}), F({C})), op(pre={A}, delete={C})) == (F({A, K}), F())


def test_negative_preconditions_become_facts_required_false():
    assert regress((F({G}), F()), op(pre={A}, neg_pre={B}, add={G})) == (F({A}), F({B}))


def test_a_regressed_state_requiring_a_fact_both_true_and_false_is_dropped():
    assert regress((F({G}), F({A})), op(pre={A}, add={G})) is None


def test_a_fact_both_added_and_deleted_ends_up_true():
    assert regress((F({G}), F()), op(pre={A}, add={G}, delete={G})) == (F({A}), F())


def test_an_achieving_conditional_effect_is_made_to_fire():
    effect = when(pre={C}, add={G})
    assert regress((F({G, K}), F()), op(pre={A}, conditional=[effect])) == (F({A, C, K}), F())
    effect = when(neg_pre={C}, add={G})
    assert regress((F({G}), F()), op(pre={A}, conditional=[effect])) == (F({A}), F({C}))


def test_a_destroying_conditional_effect_is_kept_from_firing():
    destroyer = when(pre={C}, delete={K})
    assert regress((F({G, K}), F()), op(pre={A}, add={G}, conditional=[destroyer])) == (
        F({A, K}), F({C}))
    destroyer = when(neg_pre={C}, add={B})               # B is required false
    assert regress((F({G}), F({B})), op(add={G}, conditional=[destroyer])) == (F({C}), F({B}))


def test_a_destroying_effect_already_ruled_out_needs_nothing_more():
    destroyer = when(pre={C}, delete={K})
    assert regress((F({G, K}), F()), op(pre={A}, neg_pre={C}, add={G},
                                       conditional=[destroyer])) == (F({A, K}), F({C}))


def test_a_destroying_effect_with_a_longer_condition_rules_the_operator_out():
    destroyer = when(pre={B, C}, delete={K})             # "not (B and C)": no partial state
    assert regress((F({G, K}), F()), op(pre={A}, add={G}, conditional=[destroyer])) is None


def test_an_effect_that_both_achieves_and_destroys_cannot_be_used():
    both = when(pre={C}, add={G}, delete={K})
    assert regress((F({G, K}), F()), op(pre={A}, conditional=[both])) is None


def test_alfworld_toggle_regresses_both_ways():
    """ALFWorld's toggle: (when (isOn ?o) (not (isOn ?o))) (when (not (isOn ?o)) (isOn ?o))."""
    on = G
    toggle = op(pre={A}, conditional=[when(pre={on}, delete={on}), when(neg_pre={on}, add={on})])
    assert regress((F({on}), F()), toggle) == (F({A}), F({on}))
    assert regress((F(), F({on})), toggle) == (F({A, on}), F())


# --- regress, exhaustively -------------------------------------------------------------

OPERATORS = [
    op(pre={A}, add={G}, delete={B}),
    op(pre={A, B}, add={G, K}, delete={C}),
    op(pre={A}, neg_pre={C}, add={G}),
    op(pre={A}, add={G}, delete={G, K}),
    op(delete={C}, add={B}),
    op(pre={A}, conditional=[when(pre={C}, add={G}), when(pre={B}, delete={K})]),
    op(add={K}, conditional=[when(neg_pre={B}, add={G}), when(pre={C}, delete={A})]),
    op(pre={B}, conditional=[when(pre={G}, delete={G}), when(neg_pre={G}, add={G})]),
    op(pre={A}, add={G}, conditional=[when(pre={B, C}, delete={K})]),
]
FACTS = range(5)
STATES = [F(s) for size in range(6) for s in combinations(FACTS, size)]
PARTIAL_STATES = [(F(t), F(f)) for t in STATES for f in STATES if not t & f and len(t | f) <= 3]


def satisfies(state, partial) -> bool:
    return partial[0] <= state and state.isdisjoint(partial[1])


@pytest.mark.parametrize("index", range(len(OPERATORS)))
def test_regress_is_sound_and_for_strips_exact(index):
    operator = OPERATORS[index]
    regressed_somewhere = False
    for partial in PARTIAL_STATES:
        before = regress(partial, operator)
        if before is None:
            continue
        regressed_somewhere = True
        for state in STATES:
            reaches = operator.applicable(state) and satisfies(operator.apply(state), partial)
            if satisfies(state, before):
                assert reaches, (partial, before, state)
            elif not operator.conditional:
                assert not reaches, (partial, before, state)
    assert regressed_somewhere


# --- fact costs ------------------------------------------------------------------------

def tiny_task() -> Task:
    """0 -> 1 (cost 2), 0 -> 2 (cost 3), 1 & 2 -> 3 (cost 1), and 4 from a conditional
    effect on 3 (cost 1); fact 5 is never added."""
    operators = [op(pre={0}, add={1}, cost=2), op(pre={0}, add={2}, cost=3),
                 op(pre={1, 2}, add={3}, cost=1),
                 op(pre={0}, conditional=[when(pre={3}, add={4})], cost=1)]
    return Task("tiny", [f"(f{i})" for i in range(6)], F({0}), F({4}), operators)


def test_fact_costs_add_and_max():
    task = tiny_task()
    additive, maximum = FactCosts(task, "add"), FactCosts(task, "max")
    assert additive.cost == [0, 2, 3, 6, 7, inf]
    assert maximum.cost == [0, 2, 3, 4, 5, inf]
    assert (additive(F({1, 2})), maximum(F({1, 2}))) == (5, 3)
    assert additive(F()) == maximum(F()) == 0
    assert additive(F({1, 5})) == maximum(F({1, 5})) == inf


def test_fact_costs_reject_an_unknown_kind():
    with pytest.raises(ValueError, match="unknown fact cost 'min': choose 'add' or 'max'"):
        FactCosts(tiny_task(), "min")


# --- the planner -----------------------------------------------------------------------

def blocks_case(n: int, seed: int):
    domain, problem = blocks.blocks_domain(), blocks.generate(n, n, seed)
    return domain, problem, ground(domain, problem)


def pddlgym_case(folder: Path, name: str, index: int):
    domain, problem = load(folder / f"{name}.pddl", problem_files(folder / name)[index])
    return domain, problem, ground(domain, problem)


def courier_case():
    domain = parse_domain(COURIER_DOMAIN, "courier.pddl")
    problem = parse_problem(COURIER_PROBLEM, domain, "courier-1.pddl")
    return domain, problem, ground(domain, problem)


@pytest.fixture(scope="module")
def solvable(pddlgym_dir):
    """Blocks, gripper, hanoi and ferry problems, and the ADL courier task (conditional
    effects, action costs)."""
    cases = {f"blocks-{n}-{seed}": blocks_case(n, seed) for n in (5, 6, 8) for seed in (0, 1)}
    for name, index in (("gripper", 0), ("gripper", 1), ("hanoi", 0), ("hanoi", 1),
                        ("ferry", 0)):
        cases[f"{name}-{index}"] = pddlgym_case(pddlgym_dir, name, index)
    cases["courier"] = courier_case()
    return cases


SOLVABLE = ([f"blocks-{n}-{seed}" for n in (5, 6, 8) for seed in (0, 1)]
            + ["gripper-0", "gripper-1", "hanoi-0", "hanoi-1", "ferry-0", "courier"])


def fixed_point_costs(task: Task, kind: str) -> list[float]:
    """Each fact's relaxed cost from the initial state, by plain rounds of relaxation
    until nothing improves: the cost equations, solved the slowest, plainest way."""
    cost = [0.0 if fact in task.init else inf for fact in range(len(task.facts))]
    actions = [(op.pre, op.add, op.cost) for op in task.operators]
    actions += [(op.pre | e.pre, e.add, op.cost) for op in task.operators for e in op.conditional]
    improved = True
    while improved:
        improved = False
        for pre, add, action_cost in actions:
            values = [cost[fact] for fact in pre]
            value = action_cost + (sum(values) if kind == "add" else max(values, default=0.0))
            for fact in add:
                if value < cost[fact]:
                    cost[fact], improved = value, True
    return cost


@pytest.mark.parametrize("name", SOLVABLE)
@pytest.mark.parametrize("kind", ["add", "max"])
def test_fact_costs_are_the_heuristics_packages_h_add_and_h_max(solvable, name, kind):
    task = solvable[name][2]
    costs = FactCosts(task, kind)
    assert costs.cost == fixed_point_costs(task, kind)
    assert costs(task.goal) == make_heuristic(kind, task)(task.init)


def check_trajectory(task: Task, result: RegressionResult) -> None:
    """The documented invariant, and what it means forward: with n = len(plan), the
    partial state trajectory[n - k] holds in the state reached by the plan's first k
    steps; trajectory[0] is the goal, trajectory[n] holds initially."""
    n = len(result.plan)
    assert len(result.trajectory) == len(result.trajectory_neg) == n + 1
    assert (result.trajectory[0], result.trajectory_neg[0]) == (task.goal, task.goal_neg)
    for i in range(n):
        partial = (result.trajectory[i], result.trajectory_neg[i])
        assert regress(partial, result.plan[-(i + 1)]) == (
            result.trajectory[i + 1], result.trajectory_neg[i + 1])
    state = task.init
    for k in range(n + 1):
        assert satisfies(state, (result.trajectory[n - k], result.trajectory_neg[n - k])), k
        if k < n:
            assert result.plan[k].applicable(state)
            state = result.plan[k].apply(state)
    assert task.is_goal(state)


@pytest.mark.parametrize("name", SOLVABLE)
def test_regression_plans_validate_and_follow_their_trajectory(solvable, name):
    domain, problem, task = solvable[name]
    result = regression_plan(task)
    assert isinstance(result, RegressionResult)
    assert result.solved and result.reason == "solved"
    report = validate_plan(domain, problem, result.actions)
    assert report.valid, report.failure
    assert report.cost == pytest.approx(result.cost)
    check_trajectory(task, result)


def test_regression_through_the_registry_keeps_the_trajectory(solvable):
    _, _, task = solvable["gripper-0"]
    result = search(task, "regression")
    assert isinstance(result, RegressionResult) and result.solved
    assert result.actions == regression_plan(task).actions
    check_trajectory(task, result)


def test_mutex_pruning_keeps_blocks_regression_small(solvable):
    """Requiring two facts of one mutex group (holding two blocks, a block on two others)
    is spurious. Before pruning, blocks-5-0 was not solved in 40,000 expansions; with it,
    22 suffice (the bound leaves room)."""
    _, _, task = solvable["blocks-5-0"]
    mutexes = Mutexes(task)
    holding = task.fact_index["(holding b0)"]
    assert task.fact_index["(handempty)"] in mutexes.partners(holding)
    assert mutexes.clash(F({holding, task.fact_index["(holding b1)"]}))
    assert not mutexes.clash(F({holding, task.fact_index["(clear b1)"]}))
    assert regression_plan(task).expanded < 100


def cheapest_cost(task: Task) -> float:
    """Dijkstra over every forward state."""
    best, tie = {task.init: 0.0}, count()
    queue = [(0.0, next(tie), task.init)]
    while queue:
        g, _, state = heappop(queue)
        if g > best[state]:
            continue
        if task.is_goal(state):
            return g
        for operator, child in task.successors(state):
            if g + operator.cost < best.get(child, inf):
                best[child] = g + operator.cost
                heappush(queue, (g + operator.cost, next(tie), child))
    return inf


@pytest.mark.parametrize("name", ["blocks-5-0", "blocks-6-1", "gripper-0", "hanoi-0"])
def test_regression_astar_with_h_max_is_optimal(solvable, name):
    _, _, task = solvable[name]
    result = regression_plan(task, fact_costs="max", greedy=False)
    assert result.solved
    assert result.cost == cheapest_cost(task)
    check_trajectory(task, result)


def test_regression_on_a_goal_true_initially():
    task = tiny_task()
    task.goal = F({0})
    result = regression_plan(task)
    assert (result.solved, result.plan, result.trajectory, result.expanded) == (
        True, [], [F({0})], 0)


def test_regression_honours_the_node_limit(solvable):
    _, _, task = solvable["blocks-8-0"]
    result = regression_plan(task, Budget(node_limit=5))
    assert (result.solved, result.reason, result.expanded) == (False, "node-limit", 5)
    assert (result.plan, result.trajectory, result.trajectory_neg) == ([], [], [])


# --- unsolvable tasks ------------------------------------------------------------------

def vault_task(goal: str) -> Task:
    domain = parse_domain(VAULT_DOMAIN, "vault.pddl")
    return ground(domain, parse_problem(vault_problem(goal), domain, "vault-1.pddl"))


def test_regression_proves_the_one_way_vault_unsolvable():
    """The gold cannot be carried through the door, although it can in the relaxation:
    the proof takes a (small) exhaustive backward search."""
    result = regression_plan(vault_task("(item-at gold vault)"))
    assert (result.solved, result.reason) == (False, "unsolvable")
    assert result.expanded >= 1
    assert result.trajectory == []


@pytest.mark.parametrize("goal", ["(and (at hall) (at vault))", "(at attic)"])
def test_regression_rejects_a_mutex_or_unreachable_goal_at_once(goal):
    result = regression_plan(vault_task(goal))
    assert (result.solved, result.reason, result.expanded) == (False, "unsolvable", 0)


SWITCH_DOMAIN = """
(define (domain switch)
  (:requirements :adl)
  (:predicates (on) (fresh))
  (:action flip
    :parameters ()
    :precondition (and)
    :effect (and (not (fresh)) (when (on) (not (on))) (when (not (on)) (on)))))
"""
SWITCH_PROBLEM = """
(define (problem switch-1) (:domain switch) (:init (fresh)) (:goal (and (on) (fresh))))
"""


def test_with_conditional_effects_an_exhausted_regression_claims_no_proof():
    """Flipping the switch turns it on but spends the fresh state: unsolvable, as forward
    search proves. Regression with conditional effects is not complete, so it says
    "failed" instead."""
    domain = parse_domain(SWITCH_DOMAIN, "switch.pddl")
    task = ground(domain, parse_problem(SWITCH_PROBLEM, domain, "switch-1.pddl"))
    assert any(o.conditional for o in task.operators)
    assert search(task, "bfs").reason == "unsolvable"
    result = regression_plan(task)
    assert (result.solved, result.reason) == (False, "failed")
