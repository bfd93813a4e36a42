"""Mutex groups and the finite-domain view, checked on every reachable state of small tasks."""

from __future__ import annotations

from collections import deque

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import Task, ground
from sgkit.grounding.mutexes import finite_domain, mutex_groups
from sgkit.grounding.task import State
from sgkit.pddl import load, load_domain, parse_domain, parse_problem

# Two cities with a truck each and one airplane between their airports; two packages must
# change cities. 2 * 2 * 2 * 7 * 7 = 392 reachable states.
LOGISTICS_PROBLEM = """(define (problem two-cities) (:domain logistics-strips)
  (:objects p1 p2 t1 t2 a1 l1 l2 l3 l4 c1 c2)
  (:init (OBJ p1) (OBJ p2) (TRUCK t1) (TRUCK t2) (AIRPLANE a1)
         (LOCATION l1) (LOCATION l2) (LOCATION l3) (LOCATION l4) (AIRPORT l1) (AIRPORT l3)
         (CITY c1) (CITY c2) (in-city l1 c1) (in-city l2 c1) (in-city l3 c2) (in-city l4 c2)
         (at t1 l1) (at t2 l3) (at a1 l1) (at p1 l2) (at p2 l4))
  (:goal (and (at p1 l4) (at p2 l2))))"""

# A negative precondition: (not (broken ?l)) must get a binary variable of its own.
LAMPS = """(define (domain lamps) (:requirements :adl)
  (:types lamp)
  (:predicates (lit ?l - lamp) (off ?l - lamp) (broken ?l - lamp))
  (:action switch-on :parameters (?l - lamp) :precondition (and (off ?l) (not (broken ?l)))
    :effect (and (lit ?l) (not (off ?l))))
  (:action switch-off :parameters (?l - lamp) :precondition (lit ?l)
    :effect (and (off ?l) (not (lit ?l))))
  (:action smash :parameters (?l - lamp) :precondition (and) :effect (broken ?l)))"""
LAMPS_PROBLEM = """(define (problem p) (:domain lamps) (:objects l1 l2 - lamp)
  (:init (off l1) (off l2)) (:goal (and (lit l1) (lit l2))))"""


def logistics(pddlgym_dir) -> Task:
    domain = load_domain(pddlgym_dir / "manylogistics.pddl")
    return ground(domain, parse_problem(LOGISTICS_PROBLEM, domain))


def lamps(_) -> Task:
    domain = parse_domain(LAMPS)
    return ground(domain, parse_problem(LAMPS_PROBLEM, domain))


TASKS = {
    "blocks-4": lambda _: ground(blocks_domain(), generate(4, 3, seed=1)),
    "blocks-5": lambda _: ground(blocks_domain(), generate(5, 4, seed=2)),
    "gripper": lambda d: ground(*load(d / "gripper.pddl", d / "gripper" / "prob01.pddl")),
    "hanoi": lambda d: ground(*load(d / "hanoi.pddl", d / "hanoi" / "problem1.pddl")),
    "logistics": logistics,
    "lamps": lamps,
}


def reachable_states(task: Task) -> set[State]:
    seen, queue = {task.init}, deque([task.init])
    while queue:
        for _, child in task.successors(queue.popleft()):
            if child not in seen:
                seen.add(child)
                queue.append(child)
    return seen


def named(task: Task, groups) -> set[frozenset[str]]:
    return {frozenset(task.facts[f] for f in group) for group in groups}


@pytest.mark.parametrize("name", TASKS)
def test_mutex_groups_hold_in_every_reachable_state(pddlgym_dir, name):
    task = TASKS[name](pddlgym_dir)
    groups = mutex_groups(task)
    assert groups
    for state in reachable_states(task):
        for group in groups:
            assert len(state.intersection(group)) <= 1, [task.facts[f] for f in group]


def test_the_expected_invariants_are_found(pddlgym_dir):
    """The groups a person would write down: where each block is and what is on it, what
    the hand holds; where the robot, each ball and each gripper's load is; where each
    package and vehicle is."""
    task = TASKS["blocks-4"](pddlgym_dir)
    blocks = ["b0", "b1", "b2", "b3"]
    found = named(task, mutex_groups(task))
    for x in blocks:
        assert frozenset([f"(ontable {x})", f"(holding {x})"] +
                         [f"(on {x} {y})" for y in blocks]) in found
        assert frozenset([f"(clear {x})", f"(holding {x})"] +
                         [f"(on {y} {x})" for y in blocks]) in found
    assert frozenset(["(handempty)"] + [f"(holding {x})" for x in blocks]) in found

    task = TASKS["gripper"](pddlgym_dir)
    found = named(task, mutex_groups(task))
    assert frozenset({"(at-robby rooma)", "(at-robby roomb)"}) in found
    assert frozenset({"(at ball1 rooma)", "(at ball1 roomb)",
                      "(carry ball1 left)", "(carry ball1 right)"}) in found
    assert frozenset({"(free left)"} | {f"(carry ball{i} left)" for i in range(1, 5)}) in found

    task = logistics(pddlgym_dir)
    found = named(task, mutex_groups(task))
    assert frozenset({"(at p1 l1)", "(at p1 l2)", "(at p1 l3)", "(at p1 l4)",
                      "(in p1 a1)", "(in p1 t1)", "(in p1 t2)"}) in found
    assert frozenset({"(at a1 l1)", "(at a1 l3)"}) in found
    assert frozenset({"(at t1 l1)", "(at t1 l2)"}) in found


@pytest.mark.parametrize("name", TASKS)
def test_finite_domain_encodes_every_reachable_state_consistently(pddlgym_dir, name):
    task = TASKS[name](pddlgym_dir)
    fdr = finite_domain(task)
    # Every fact is exactly one value of exactly one variable.
    listed = sorted(f for facts in fdr.variables for f in facts)
    assert listed == list(range(len(task.facts)))
    for v, facts in enumerate(fdr.variables):
        for d, fact in enumerate(facts):
            assert (fdr.variable_of[fact], fdr.value_of[fact]) == (v, d)
            assert fdr.fact(v, d) == fact
        assert fdr.fact(v, fdr.none(v)) is None
    for state in reachable_states(task):
        values = fdr.values(state)
        assert len(values) == len(fdr.variables)
        # At most one fact of each variable is true, so the values give the state back ...
        for v, facts in enumerate(fdr.variables):
            assert len(state.intersection(facts)) <= 1
        assert {fdr.fact(v, d) for v, d in enumerate(values)} - {None} == state
        # ... and a variable that cannot be "none of these" never is.
        for v, d in enumerate(values):
            assert fdr.has_none[v] or d != fdr.none(v)


def test_facts_that_must_be_false_get_variables_of_their_own(pddlgym_dir):
    task = lamps(pddlgym_dir)
    fdr = finite_domain(task)
    for lamp in ("l1", "l2"):
        broken = task.fact_index[f"(broken {lamp})"]
        assert fdr.variables[fdr.variable_of[broken]] == [broken]
        assert fdr.has_none[fdr.variable_of[broken]]
        # lit and off of one lamp are one two-valued variable; it is never "none".
        lit = fdr.variable_of[task.fact_index[f"(lit {lamp})"]]
        assert fdr.describe(lit) == [f"(lit {lamp})", f"(off {lamp})"]
        assert not fdr.has_none[lit]
