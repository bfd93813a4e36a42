"""Grounding: the ground task must be exactly the relaxed-reachable part of the naive one."""

from __future__ import annotations

import itertools

import pytest

from sgkit import PDDLError
from sgkit.domains import pddlgym
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.pddl import load, parse_domain, parse_problem


def naive_reachable_operators(domain, problem) -> set[str]:
    """A reference for STRIPS domains: try every binding, iterate a relaxed fixpoint."""
    supertypes = domain.supertypes()
    objects = {}
    for obj in domain.constants + problem.objects:
        for t in obj.types:
            for s in supertypes.get(t, (t,)):
                objects.setdefault(s, set()).add(obj.name)
    facts = {(a.predicate, a.args) for a in problem.init}
    candidates = []
    for action in domain.actions:
        domains = [sorted({o for t in p.types for o in objects.get(t, ())}) for p in action.parameters]
        for combo in itertools.product(*domains):
            binding = dict(zip((p.name for p in action.parameters), combo))
            pre = action.precondition
            parts = pre.parts if hasattr(pre, "parts") else (pre,)
            positive = [(a.predicate, tuple(binding.get(x, x) for x in a.args))
                        for a in parts if hasattr(a, "predicate")]
            effects = action.effect.parts if hasattr(action.effect, "parts") else (action.effect,)
            adds = [(e.atom.predicate, tuple(binding.get(x, x) for x in e.atom.args))
                    for e in effects if hasattr(e, "atom") and not e.negated]
            name = "(" + " ".join((action.name,) + combo) + ")"
            candidates.append((name, positive, adds))
    reached_ops: set[str] = set()
    changed = True
    while changed:
        changed = False
        for name, positive, adds in candidates:
            if name not in reached_ops and all(p in facts for p in positive):
                reached_ops.add(name)
                facts.update(adds)
                changed = True
    return reached_ops


@pytest.mark.parametrize("domain_name, count", [("blocks", 3), ("gripper", 3), ("hanoi", 3),
                                                ("ferry", 2), ("elevator", 2),
                                                pytest.param("sokoban", 1, marks=pytest.mark.slow)])
def test_ground_operators_equal_the_naive_relaxed_fixpoint(pddlgym_dir, domain_name, count):
    for problem_file in pddlgym.problem_files(pddlgym_dir / domain_name)[:count]:
        domain, problem = load(pddlgym_dir / f"{domain_name}.pddl", problem_file)
        task = ground(domain, problem)
        assert {op.name for op in task.operators} == naive_reachable_operators(domain, problem)


def test_blocks_counts():
    """Without an inequality precondition, (stack b1 b1) is relaxed-reachable (PDDLGym's
    4-operator blocks has none), so every ordered pair gives an on-fact and two operators."""
    task = ground(blocks_domain(), generate(20, 10, seed=3))
    n = 20
    assert len(task.facts) == n * n + 3 * n + 1        # on, clear/ontable/holding, handempty
    assert len(task.operators) == 2 * n * n + 2 * n    # stack/unstack pairs, pick-up/put-down
    assert {op.action for op in task.operators} == {"pick-up", "put-down", "stack", "unstack"}


STATIC = """(define (domain roads) (:requirements :strips :typing :negative-preconditions :equality)
  (:types city)
  (:predicates (road ?a ?b - city) (at ?c - city) (visited ?c - city) (closed ?c - city))
  (:action drive :parameters (?a ?b - city)
    :precondition (and (at ?a) (road ?a ?b) (not (closed ?b)) (not (= ?a ?b)))
    :effect (and (not (at ?a)) (at ?b) (visited ?b))))"""
STATIC_PROBLEM = """(define (problem p) (:domain roads) (:objects x y z w - city)
  (:init (at x) (road x y) (road y z) (road x x) (road z w) (closed w))
  (:goal (visited z)))"""


def test_static_facts_are_folded_and_unreachable_operators_never_built():
    task = ground(parse_domain(STATIC), parse_problem(STATIC_PROBLEM, parse_domain(STATIC)))
    assert sorted(op.name for op in task.operators) == ["(drive x y)", "(drive y z)"]
    # road and closed are static: no ground fact mentions them
    assert not any("road" in f or "closed" in f for f in task.facts)
    assert sorted(task.facts) == ["(at x)", "(at y)", "(at z)", "(visited y)", "(visited z)"]


ADL = """(define (domain adl) (:requirements :adl :action-costs)
  (:types box room)
  (:predicates (in ?b - box ?r - room) (here ?r - room) (carried ?b - box) (light ?r - room))
  (:functions (total-cost) (effort ?r - room))
  (:action move :parameters (?from ?to - room)
    :precondition (and (here ?from) (or (light ?to) (exists (?b - box) (carried ?b))))
    :effect (and (not (here ?from)) (here ?to)
                 (forall (?b - box) (when (carried ?b) (and (in ?b ?to) (not (in ?b ?from)))))
                 (increase (total-cost) (effort ?to))))
  (:action take :parameters (?b - box ?r - room)
    :precondition (and (here ?r) (in ?b ?r) (forall (?o - box) (not (carried ?o))))
    :effect (and (carried ?b) (increase (total-cost) 1))))"""
ADL_PROBLEM = """(define (problem p) (:domain adl) (:objects b1 b2 - box r1 r2 r3 - room)
  (:init (here r1) (in b1 r1) (in b2 r2) (light r2) (= (effort r1) 1) (= (effort r2) 2) (= (effort r3) 5))
  (:goal (or (in b1 r3) (and (in b2 r1) (not (carried b2)))))
  (:metric minimize (total-cost)))"""


def test_adl_compiles_quantifiers_disjunctions_conditional_effects_and_costs():
    domain = parse_domain(ADL)
    task = ground(domain, parse_problem(ADL_PROBLEM, domain))
    ops = {op.name: op for op in task.operators if not op.is_goal_test}
    facts = task.fact_index
    # forall precondition: 'take' needs both boxes not carried
    take = ops["(take b1 r1)"]
    assert take.neg_pre == {facts["(carried b1)"], facts["(carried b2)"]}
    # exists -> extra parameter, or -> variants: (move r1 r3) exists only through carrying
    move_variants = [op for op in task.operators if op.name == "(move r1 r3)"]
    assert move_variants and all(op.pre >= {facts["(here r1)"]} for op in move_variants)
    assert all(op.cost == 5 for op in move_variants)          # cost from (effort r3)
    # forall + when -> conditional effects per box, each guarded by that box being carried
    for op in move_variants:
        guarded = {}
        for effect in op.conditional:
            (condition,) = effect.pre
            entry = guarded.setdefault(task.facts[condition], [set(), set()])
            entry[0] |= {task.facts[f] for f in effect.add}
            entry[1] |= {task.facts[f] for f in effect.delete}
        assert guarded["(carried b1)"] == [{"(in b1 r3)"}, {"(in b1 r1)"}]
        assert guarded["(carried b2)"][0] == {"(in b2 r3)"}
    # disjunctive goal -> a goal-reached fact and one pseudo-operator per disjunct
    goal_tests = [op for op in task.operators if op.is_goal_test]
    assert len(goal_tests) == 2 and task.goal == {facts["(goal-reached)"]}
    assert task.uses_costs


def test_conditional_effects_apply_in_the_old_state():
    domain = parse_domain(ADL)
    task = ground(domain, parse_problem(ADL_PROBLEM, domain))
    facts = task.fact_index
    state = task.init
    for name in ["(take b1 r1)", "(move r1 r2)"]:
        op = next(o for o in task.operators if o.name == name and o.applicable(state))
        state = op.apply(state)
    assert facts["(in b1 r2)"] in state and facts["(in b1 r1)"] not in state
    assert facts["(in b2 r2)"] in state            # not carried: not moved


def test_missing_cost_value_is_a_pddl_error():
    domain = parse_domain(ADL)
    problem = parse_problem(ADL_PROBLEM.replace("(= (effort r3) 5)", ""), domain)
    with pytest.raises(PDDLError, match=r"no value for \(effort r3\)"):
        ground(domain, problem)


def test_restrict_keeps_goal_objects_and_drops_facts_of_removed_ones():
    problem = generate(30, 6, seed=2)
    goal_objects = {a for atom in problem.goal.parts for a in atom.args}
    small = problem.restrict({"b0"})
    kept = {o.name for o in small.objects}
    assert kept == goal_objects | {"b0"}
    assert all(set(a.args) <= kept for a in small.init)
    task = ground(blocks_domain(), small)
    assert len(task.operators) < len(ground(blocks_domain(), problem).operators)


def test_grounding_is_deterministic():
    a = ground(blocks_domain(), generate(15, 8, seed=4))
    b = ground(blocks_domain(), generate(15, 8, seed=4))
    assert a.facts == b.facts
    assert [(o.name, o.pre, o.add, o.delete) for o in a.operators] == \
           [(o.name, o.pre, o.add, o.delete) for o in b.operators]


def test_selective_join_order_keeps_the_operators_and_their_order(monkeypatch):
    """The selective join order (static literals with a bound argument first) must change
    only the speed: the same operators in the same order as the written order gives."""
    import importlib
    from pathlib import Path
    module = importlib.import_module("sgkit.grounding.ground")
    # On Barman the two orders find some instances in another order (so this fails
    # without the re-sorting); Taskography's problems are where the order saves time.
    folder = Path(__file__).parent / "data" / "ipc" / "barman-sat11-strips"
    domain, problem = load(folder / "domain.pddl", folder / "pfile06-021.pddl")
    plans = {}
    original = module.Grounder._join_order

    def recorded(self, rule, first, selective=True):
        order = original(self, rule, first, selective)
        plans.setdefault(selective, []).append([j for j, _ in order])
        return order

    monkeypatch.setattr(module.Grounder, "_join_order", recorded)
    fast = ground(domain, problem)
    assert plans[True] != plans[False]         # the orders differ, so results are re-sorted
    monkeypatch.setattr(module.Grounder, "_join_order",
                        lambda self, rule, first, selective=True:
                        original(self, rule, first, selective=False))
    written = ground(domain, problem)
    assert fast.facts == written.facts
    assert [(o.name, o.pre, o.add, o.delete, o.neg_pre) for o in fast.operators] == \
           [(o.name, o.pre, o.add, o.delete, o.neg_pre) for o in written.operators]


def test_operator_copies_keep_every_other_field():
    import dataclasses
    from sgkit.grounding.task import ConditionalEffect, Operator
    effect = ConditionalEffect(frozenset({7}), frozenset(), frozenset({8}), frozenset())
    op = Operator("(a b)", frozenset({1}), frozenset({2}), frozenset({3}), 2.5, frozenset({4}),
                  (effect,), "a", ("b",), True)
    changes = dict(pre=frozenset({5}), add=frozenset({6}), delete=frozenset(),
                   conditional=())
    for copy, expected in ((op.with_effects(**changes), dataclasses.replace(op, **changes)),
                           (op.with_cost(1.0), dataclasses.replace(op, cost=1.0))):
        assert [getattr(copy, f.name) for f in dataclasses.fields(Operator)] == \
               [getattr(expected, f.name) for f in dataclasses.fields(Operator)]
