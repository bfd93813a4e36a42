"""The successor generator must find exactly what testing every operator finds, in order."""

from __future__ import annotations

import random

import pytest

from sgkit.domains import pddlgym
from sgkit.grounding import ground, successors
from sgkit.grounding.successors import SuccessorGenerator, in_search_order
from sgkit.pddl import load, parse_domain, parse_problem

from test_grounding import ADL, ADL_PROBLEM

# Varied domains: STRIPS (blocks, gripper, logistics, hanoi, sokoban, ferry), negative
# preconditions (quantifiedblocks, casino, and the two below), conditional effects (below).
DOMAINS = ["blocks", "gripper", "manylogistics", "hanoi", "sokoban", "manyferry",
           "quantifiedblocks", "casino", "conditionalferry"]
# Lamps: negative preconditions on facts that change, and conditional effects.
LAMPS = """(define (domain lamps) (:requirements :adl)
  (:types lamp)
  (:predicates (on ?l - lamp) (broken ?l - lamp) (linked ?a ?b - lamp))
  (:action switch-on :parameters (?l - lamp)
    :precondition (and (not (on ?l)) (not (broken ?l)))
    :effect (on ?l))
  (:action overload :parameters (?a ?b - lamp)
    :precondition (and (on ?a) (not (on ?b)) (linked ?a ?b))
    :effect (and (broken ?a) (not (on ?a))
                 (forall (?l - lamp) (when (and (linked ?a ?l) (on ?l)) (broken ?l)))))
  (:action repair :parameters (?l - lamp)
    :precondition (and (broken ?l) (not (on ?l)))
    :effect (and (not (broken ?l))
                 (forall (?o - lamp) (when (broken ?o) (not (on ?o)))))))"""


def lamps_problem(n: int) -> str:
    lamps = " ".join(f"l{i}" for i in range(n))
    links = " ".join(f"(linked l{i} l{j})" for i in range(n) for j in range(n) if (i + j) % 3)
    return (f"(define (problem lamps{n}) (:domain lamps) (:objects {lamps} - lamp) "
            f"(:init {links}) (:goal (and (broken l0) (on l1))))")


def brute_force(task, state):
    return [op for op in task.operators if op.applicable(state)]


def visited_states(task, rng: random.Random, walks: int = 20, steps: int = 15):
    """States on random walks from the initial state, and random subsets of the facts
    (unreachable states test the negative preconditions in every combination)."""
    states = []
    for _ in range(walks):
        state = task.init
        for _ in range(steps):
            states.append(state)
            options = brute_force(task, state)
            if not options:
                break
            state = rng.choice(options).apply(state)
    n = len(task.facts)
    states += [frozenset(f for f in range(n) if rng.random() < p)
               for p in (0.1, 0.3, 0.5, 0.7, 0.9) for _ in range(20)]
    return states


def tasks(pddlgym_dir):
    for name in DOMAINS:
        problem_file = pddlgym.problem_files(pddlgym_dir / name)[0]
        yield name, ground(*load(pddlgym_dir / f"{name}.pddl", problem_file))
    for name, domain_text, problem_text in (("adl", ADL, ADL_PROBLEM),
                                            ("lamps", LAMPS, lamps_problem(7))):
        domain = parse_domain(domain_text)
        yield name, ground(domain, parse_problem(problem_text, domain))


@pytest.mark.parametrize("bucket_size", [0, 1, successors.BUCKET_SIZE])
def test_applicable_operators_equal_a_scan_of_all_operators(pddlgym_dir, monkeypatch,
                                                            bucket_size):
    """Bucket size 0 makes the trie branch down to the last test of every operator."""
    monkeypatch.setattr(successors, "BUCKET_SIZE", bucket_size)
    rng = random.Random(12)
    checked = {}
    for name, task in tasks(pddlgym_dir):
        generator = SuccessorGenerator(task.operators)
        ordered = in_search_order(task.operators)
        states = visited_states(task, rng)
        for state in states:
            expected = [op for op in ordered if op.applicable(state)]
            assert generator.applicable(state) == expected, name
        checked[name] = len(states)
    assert all(count >= 100 for count in checked.values())


def test_domains_cover_negative_preconditions_and_conditional_effects(pddlgym_dir):
    found = {name: (any(op.neg_pre for op in task.operators),
                    any(op.conditional for op in task.operators))
             for name, task in tasks(pddlgym_dir)}
    assert all(found[name][0] for name in ("quantifiedblocks", "casino", "adl", "lamps"))
    assert found["adl"][1] and found["lamps"][1]


def test_search_order_lists_operators_by_their_rarest_precondition(pddlgym_dir):
    """Operators without preconditions first, then by the id of the rarest precondition
    (the fact fewest operators need; the lowest id among equally rare ones), then by place
    in the task."""
    for name, task in tasks(pddlgym_dir):
        uses = {}
        for op in task.operators:
            for fact in op.pre:
                uses[fact] = uses.get(fact, 0) + 1
        place = {id(op): i for i, op in enumerate(task.operators)}

        def key(op):
            rarest = min((uses[f] for f in op.pre), default=0)
            return (min((f for f in op.pre if uses[f] == rarest), default=-1), place[id(op)])
        ordered = in_search_order(task.operators)
        assert sorted(map(id, ordered)) == sorted(map(id, task.operators))
        keys = [key(op) for op in ordered]
        assert keys == sorted(keys), name


def test_task_applicable_is_the_generators_answer(pddlgym_dir):
    task = ground(*load(pddlgym_dir / "gripper.pddl",
                                pddlgym.problem_files(pddlgym_dir / "gripper")[0]))
    applicable = list(task.applicable(task.init))
    assert applicable and applicable == task.successor_generator.applicable(task.init)
    assert set(applicable) == set(brute_force(task, task.init))
