"""Heuristics checked against the truth: the optimal cost h* of every reachable state of
small tasks, hand-computed values, the delete relaxation's guarantees, and landmarks that
really are on every plan."""

from __future__ import annotations

import heapq
import math
from collections import deque
from dataclasses import replace
from functools import cache
from pathlib import Path

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import Task, ground
from sgkit.grounding.task import Operator, State
from sgkit.heuristics import HEURISTICS, Heuristic, make_heuristic
from sgkit.heuristics.cea import ContextEnhancedAdditive
from sgkit.heuristics.landmarks import LandmarkCount, find_landmarks
from sgkit.heuristics.relaxation import HAdd, HFF, HMax, relaxed_effect, relaxed_planning_graph
from sgkit.pddl import load, parse_domain, parse_problem
from sgkit.search import Budget, search
from sgkit.validate import validate_plan

PDDLGYM = Path(__file__).parent / "data" / "external" / "pddlgym" / "pddl"

# --- hand-written tasks ------------------------------------------------------------------

TRUCK = """(define (domain truck) (:requirements :strips :typing :equality)
  (:types place package)
  (:predicates (truck-at ?l - place) (at ?p - package ?l - place) (in ?p - package))
  (:action drive :parameters (?from ?to - place)
    :precondition (and (truck-at ?from) (not (= ?from ?to)))
    :effect (and (not (truck-at ?from)) (truck-at ?to)))
  (:action load :parameters (?p - package ?l - place)
    :precondition (and (truck-at ?l) (at ?p ?l))
    :effect (and (not (at ?p ?l)) (in ?p)))
  (:action unload :parameters (?p - package ?l - place)
    :precondition (and (truck-at ?l) (in ?p))
    :effect (and (not (in ?p)) (at ?p ?l))))"""
# Both packages wait at b, the truck at a; both must come to a. h* = 6: drive, load,
# load, drive, unload, unload.
TRUCK_PROBLEM = """(define (problem fetch-two) (:domain truck)
  (:objects a b - place p1 p2 - package)
  (:init (truck-at a) (at p1 b) (at p2 b))
  (:goal (and (at p1 a) (at p2 a))))"""

CHAIN = """(define (domain chain) (:requirements :strips :action-costs)
  (:predicates (a) (b) (c) (g))
  (:functions (total-cost))
  (:action make-a :parameters () :precondition (and) :effect (and (a) (increase (total-cost) 1)))
  (:action make-b :parameters () :precondition (a) :effect (and (b) (increase (total-cost) 2)))
  (:action make-c :parameters () :precondition (a) :effect (and (c) (increase (total-cost) 1)))
  (:action make-g :parameters () :precondition (and (b) (c))
    :effect (and (g) (increase (total-cost) 1)))
  (:action shortcut :parameters () :precondition (and)
    :effect (and (g) (increase (total-cost) 10))))"""
CHAIN_PROBLEM = """(define (problem build) (:domain chain) (:init) (:goal (g))
  (:metric minimize (total-cost)))"""

# Conditional effects, negative preconditions, a disjunctive goal and dead ends: a smashed
# lamp can never be lit again (flip needs it unbroken), which the delete relaxation cannot
# see, because it ignores negative preconditions.
LAMPS = """(define (domain lamps) (:requirements :adl)
  (:types lamp)
  (:predicates (powered) (lit ?l - lamp) (broken ?l - lamp))
  (:action power-on :parameters () :precondition (not (powered)) :effect (powered))
  (:action flip :parameters (?l - lamp) :precondition (not (broken ?l))
    :effect (when (powered) (lit ?l)))
  (:action smash :parameters (?l - lamp) :precondition (and)
    :effect (and (broken ?l) (not (lit ?l)))))"""
LAMPS_PROBLEM = """(define (problem light-one) (:domain lamps) (:objects l1 l2 - lamp) (:init)
  (:goal (and (lit l1) (or (lit l2) (not (broken l2))))))"""


def hand_task(domain_text: str, problem_text: str) -> Task:
    domain = parse_domain(domain_text)
    return ground(domain, parse_problem(problem_text, domain))


def pddlgym_task(domain: str, problem: str) -> Task:
    return ground(*load(PDDLGYM / f"{domain}.pddl", PDDLGYM / domain / problem))


SMALL_TASKS = {
    "blocks-3": lambda: ground(blocks_domain(), generate(3, 3, seed=0)),
    "blocks-4": lambda: ground(blocks_domain(), generate(4, 3, seed=1)),
    "blocks-5": lambda: ground(blocks_domain(), generate(5, 4, seed=2)),
    "gripper": lambda: pddlgym_task("gripper", "prob01.pddl"),
    "hanoi": lambda: pddlgym_task("hanoi", "problem1.pddl"),
    "hiking": lambda: pddlgym_task("hiking", "problem0.pddl"),          # dead ends
    "travel": lambda: pddlgym_task("travel", "problem2.pddl"),          # negative pre
    "equalityblocks": lambda: pddlgym_task("equalityblocks", "problem0.pddl"),  # disjunctive
    "truck": lambda: hand_task(TRUCK, TRUCK_PROBLEM),
    "chain": lambda: hand_task(CHAIN, CHAIN_PROBLEM),
    "lamps": lambda: hand_task(LAMPS, LAMPS_PROBLEM),
}


# --- the truth: every reachable state and its optimal cost -------------------------------

def state_graph(task: Task) -> dict[State, list[tuple[Operator, State]]]:
    """Every reachable state with its outgoing transitions (breadth-first)."""
    graph: dict[State, list[tuple[Operator, State]]] = {}
    queue = deque([task.init])
    while queue:
        state = queue.popleft()
        if state in graph:
            continue
        graph[state] = list(task.successors(state))
        queue.extend(child for _, child in graph[state] if child not in graph)
    return graph


def optimal_costs(task: Task, graph: dict) -> dict[State, float]:
    """h* of every state in ``graph``: Dijkstra backwards from the goal states."""
    incoming: dict[State, list[tuple[float, State]]] = {s: [] for s in graph}
    for state, edges in graph.items():
        for op, child in edges:
            incoming[child].append((op.cost, state))
    cost = {s: 0.0 for s in graph if task.is_goal(s)}
    heap = [(0.0, i, s) for i, s in enumerate(cost)]
    tie = len(heap)
    while heap:
        c, _, state = heapq.heappop(heap)
        if c > cost[state]:
            continue
        for step, parent in incoming[state]:
            if c + step < cost.get(parent, math.inf):
                cost[parent] = c + step
                tie += 1
                heapq.heappush(heap, (c + step, tie, parent))
    return {s: cost.get(s, math.inf) for s in graph}


@cache
def small(name: str) -> tuple[Task, dict, dict[State, float]]:
    """A small task, its reachable state graph and h* (computed once per test session)."""
    if not PDDLGYM.is_dir():
        pytest.fail("PDDLGym files missing: run `make test` (scripts/fetch_test_data.py)")
    task = SMALL_TASKS[name]()
    graph = state_graph(task)
    return task, graph, optimal_costs(task, graph)


def relaxed_reachable(task: Task, state: State) -> bool:
    """Whether the goal is reachable from ``state`` ignoring deletes (and negative
    preconditions): read off the relaxed planning graph."""
    reached = set().union(*(facts for facts, _ in relaxed_planning_graph(task, state)))
    return task.goal <= reached


@pytest.mark.parametrize("name", ["blocks-4", "hiking", "lamps", "chain"])
def test_optimal_costs_agree_with_uniform_cost_search(name):
    task, graph, h_star = small(name)
    for state in list(graph)[::7]:
        result = search(replace(task, init=state), "ucs")
        assert result.solved == (h_star[state] < math.inf)
        if result.solved:
            assert result.cost == h_star[state]


def test_the_small_tasks_cover_what_the_tests_need():
    """Dead ends, negative preconditions, conditional effects, disjunctive goals, costs."""
    def dead_ends(name):
        return sum(h == math.inf for h in small(name)[2].values())
    assert dead_ends("hiking") > 0 and dead_ends("lamps") > 0
    assert any(op.neg_pre for op in small("travel")[0].operators)
    assert any(op.conditional for op in small("lamps")[0].operators)
    assert any(op.is_goal_test for op in small("equalityblocks")[0].operators)
    assert {op.cost for op in small("chain")[0].operators} == {1.0, 2.0, 10.0}
    assert len(small("blocks-5")[1]) == 866          # all arrangements of 5 blocks, and hand


# --- the delete relaxation ---------------------------------------------------------------

@pytest.mark.parametrize("name", SMALL_TASKS)
def test_hmax_is_admissible_and_below_hff_below_hadd(name):
    task, graph, h_star = small(name)
    h_max, h_add, h_ff = HMax(task), HAdd(task), HFF(task)
    for state in graph:
        assert h_max(state) <= h_star[state]
        assert h_max(state) <= h_ff(state) <= h_add(state)


@pytest.mark.parametrize("name", SMALL_TASKS)
def test_every_heuristic_is_zero_at_goal_states(name):
    task, graph, _ = small(name)
    heuristics = [make_heuristic(h, task) for h in HEURISTICS]
    for state in filter(task.is_goal, graph):
        assert [h(state) for h in heuristics] == [0.0] * len(heuristics)


@pytest.mark.parametrize("name", SMALL_TASKS)
def test_infinite_exactly_when_the_goal_is_relaxed_unreachable(name):
    task, graph, h_star = small(name)
    heuristics = [HMax(task), HAdd(task), HFF(task), LandmarkCount(task)]
    for state in graph:
        unreachable = not relaxed_reachable(task, state)
        assert [h(state) == math.inf for h in heuristics] == [unreachable] * 4
        if unreachable:
            assert h_star[state] == math.inf


@pytest.mark.parametrize("name", SMALL_TASKS)
def test_relaxed_plan_reaches_the_goal_ignoring_deletes_and_helpful_actions_apply(name):
    task, graph, _ = small(name)
    h_ff = HFF(task)
    for state in graph:
        value, helpful = h_ff.evaluate(state)
        if value == math.inf:
            assert helpful == [] and h_ff.relaxed_plan(state) == []
            continue
        plan = h_ff.relaxed_plan(state)
        facts = set(state)
        for op in plan:
            assert op.pre <= facts
            facts |= relaxed_effect(op, facts)
        assert task.goal <= facts
        assert value == sum(op.cost for op in set(plan))
        assert all(op.applicable(state) and op in plan for op in helpful)


def test_hand_computed_values_on_the_truck_task():
    """h_max: unloading p1 at a needs p1 in the truck (2: drive, load), so 1 + 2 = 3.
    h_add counts the drive to b in both packages' costs: 3 + 3 = 6. h_FF's relaxed plan
    drives once, loads and unloads both: 5. h_CEA knows that after loading at b the truck
    is at b, so each package also pays the drive back: 4 + 4 = 8 > h* = 6 (inadmissible)."""
    task, _, h_star = small("truck")
    values = {name: make_heuristic(name, task)(task.init) for name in ("max", "add", "ff", "cea")}
    assert values == {"max": 3.0, "add": 6.0, "ff": 5.0, "cea": 8.0}
    assert h_star[task.init] == 6.0
    for name in ("ff", "cea", "lmcount"):
        assert [op.name for op in make_heuristic(name, task).evaluate(task.init)[1]] \
            == ["(drive a b)"]


def test_hand_computed_values_on_the_chain_task():
    """c(a) = 1, c(b) = 3, c(c) = 2. h_max: make-g costs 1 + max(3, 2) = 4 (< shortcut 10);
    h_add: 1 + 3 + 2 = 6, paying for a twice; h_FF: make-a, make-b, make-c, make-g = 5 = h*.
    All variables are binary here, and then h_CEA is h_add (in every state)."""
    task, graph, h_star = small("chain")
    values = {name: make_heuristic(name, task)(task.init) for name in ("max", "add", "ff")}
    assert values == {"max": 4.0, "add": 6.0, "ff": 5.0}
    assert h_star[task.init] == 5.0
    cea, h_add = ContextEnhancedAdditive(task), HAdd(task)
    assert all(len(values) == 1 for values in cea.fdr.variables)
    assert all(cea(state) == h_add(state) for state in graph)


def test_relaxed_planning_graph_layers_on_the_truck_task():
    task, _, _ = small("truck")
    layers = [(sorted(task.facts[f] for f in facts), sorted(op.name for op in ops))
              for facts, ops in relaxed_planning_graph(task, task.init)]
    assert layers == [
        (["(at p1 b)", "(at p2 b)", "(truck-at a)"], ["(drive a b)"]),
        (["(truck-at b)"], ["(drive b a)", "(load p1 b)", "(load p2 b)"]),
        (["(in p1)", "(in p2)"],
         ["(unload p1 a)", "(unload p1 b)", "(unload p2 a)", "(unload p2 b)"]),
        (["(at p1 a)", "(at p2 a)"], ["(load p1 a)", "(load p2 a)"]),
    ]


# --- h_CEA -------------------------------------------------------------------------------

@pytest.mark.parametrize("name", SMALL_TASKS)
def test_cea_dead_ends_are_real_and_preferred_operators_apply(name):
    """inf only where no plan exists (h* = inf), and always where the goal is relaxed-
    unreachable; preferred operators are applicable, and exist wherever h is finite and
    the state is not a goal; evaluate and __call__ agree."""
    task, graph, h_star = small(name)
    cea = ContextEnhancedAdditive(task)
    for state in graph:
        value, preferred = cea.evaluate(state)
        assert value == cea(state)
        if value == math.inf:
            assert h_star[state] == math.inf and preferred == []
        else:
            assert relaxed_reachable(task, state)
            assert all(op.applicable(state) for op in preferred)
            assert bool(preferred) != task.is_goal(state)


def test_cea_sees_negative_preconditions_the_relaxation_ignores():
    task, _, _ = small("lamps")
    smashed = next(child for op, child in task.successors(task.init) if op.name == "(smash l1)")
    assert ContextEnhancedAdditive(task)(smashed) == math.inf
    assert HMax(task)(smashed) < math.inf
    # From the start: power on (1), then flip l1, whose conditional effect lights it (1).
    value, preferred = ContextEnhancedAdditive(task).evaluate(task.init)
    assert (value, [op.name for op in preferred]) == (2.0, ["(power-on)"])


# --- landmarks ---------------------------------------------------------------------------

def plan_avoiding(task: Task, fact: int) -> bool:
    """Whether some plan never makes ``fact`` true (breadth-first over the states without it)."""
    if fact in task.init:
        return False
    seen, queue = {task.init}, deque([task.init])
    while queue:
        state = queue.popleft()
        if task.is_goal(state):
            return True
        for _, child in task.successors(state):
            if fact not in child and child not in seen:
                seen.add(child)
                queue.append(child)
    return False


def orderings_hold(task: Task, earlier: int, later: int) -> bool:
    """Whether ``earlier`` is true right before ``later`` first becomes true, on every path
    from the initial state: check every step from a state reached without ``later``."""
    seen, queue = {task.init}, deque([task.init])
    while queue:
        state = queue.popleft()
        for _, child in task.successors(state):
            if later in child:
                if earlier not in state:
                    return False
            elif child not in seen:
                seen.add(child)
                queue.append(child)
    return True


@pytest.mark.parametrize("name", SMALL_TASKS)
def test_landmarks_are_on_every_plan_and_orderings_hold(name):
    task, _, _ = small(name)
    graph = find_landmarks(task)
    assert task.goal <= graph.landmarks
    for fact in graph.landmarks:
        assert not plan_avoiding(task, fact), task.facts[fact]
        for later in graph.successors[fact]:
            assert orderings_hold(task, fact, later), (task.facts[fact], task.facts[later])


def test_landmarks_go_beyond_the_goal():
    """Backchaining finds more than the goal wherever the goal needs intermediate facts."""
    for name in ("blocks-5", "gripper", "hanoi", "truck", "lamps"):
        task, _, _ = small(name)
        assert len(find_landmarks(task).landmarks) > len(task.goal), name


def test_hand_computed_landmarks_on_the_truck_task():
    """p1 reaches a only by unloading there from the truck, so it must be in the truck,
    loaded at b, so the truck must be at b: each fact ordered before the next."""
    task, _, _ = small("truck")
    graph = find_landmarks(task)
    name = task.facts.__getitem__
    orderings = {(name(p), name(q)) for p, later in graph.successors.items() for q in later}
    assert sorted(map(name, graph.landmarks)) == [
        "(at p1 a)", "(at p1 b)", "(at p2 a)", "(at p2 b)", "(in p1)", "(in p2)",
        "(truck-at a)", "(truck-at b)"]
    assert orderings == {
        ("(in p1)", "(at p1 a)"), ("(truck-at a)", "(at p1 a)"),
        ("(in p2)", "(at p2 a)"), ("(truck-at a)", "(at p2 a)"),
        ("(at p1 b)", "(in p1)"), ("(truck-at b)", "(in p1)"),
        ("(at p2 b)", "(in p2)"), ("(truck-at b)", "(in p2)"),
        ("(truck-at a)", "(truck-at b)")}
    # Not yet reached: both goals, both (in p), (truck-at b).
    assert LandmarkCount(task)(task.init) == 5.0


@pytest.mark.parametrize("name", SMALL_TASKS)
def test_lmcount_preferred_operators_reach_a_counted_landmark(name):
    task, graph, _ = small(name)
    h = LandmarkCount(task)
    for state in graph:
        value, preferred = h.evaluate(state)
        if value == math.inf:
            assert preferred == []
            continue
        needed = h.needed(state)
        assert value == len(needed)
        for op in preferred:
            assert op.applicable(state) and needed & (op.apply(state) - state)


# --- the registry, and the heuristics as planners' guides --------------------------------

def test_registry_builds_every_heuristic_and_rejects_unknown_names():
    task, _, _ = small("truck")
    for name in HEURISTICS:
        h = make_heuristic(name, task)
        assert isinstance(h, Heuristic) and h.name == name
    with pytest.raises(ValueError, match="unknown heuristic 'hcg'"):
        make_heuristic("hcg", task)


PROBLEMS = [("blocks", "problem3.pddl"), ("gripper", "prob03.pddl"), ("hanoi", "problem1.pddl"),
            ("ferry", "problem1.pddl"), ("travel", "problem4.pddl"),
            ("quantifiedblocks3", "problem1.pddl"), ("manylogistics", "problem0.pddl"),
            ("newspapers", "problem1.pddl")]


@pytest.mark.parametrize("heuristic", ["cea", "lmcount"])
@pytest.mark.parametrize("domain_name, problem_name", PROBLEMS)
def test_cea_and_lmcount_guide_lazy_greedy_search_to_valid_plans(pddlgym_dir, heuristic,
                                                                   domain_name, problem_name):
    domain, problem = load(pddlgym_dir / f"{domain_name}.pddl",
                                   pddlgym_dir / domain_name / problem_name)
    task = ground(domain, problem)
    result = search(task, "lazy-gbfs", make_heuristic(heuristic, task), Budget(node_limit=5000))
    assert result.solved
    report = validate_plan(domain, problem, result.actions)
    assert report.valid, report.failure


def test_cea_solves_a_blocks_problem_with_many_irrelevant_blocks():
    domain, problem = blocks_domain(), generate(20, 8, seed=4)
    task = ground(domain, problem)
    result = search(task, "lazy-gbfs", ContextEnhancedAdditive(task), Budget(node_limit=2000))
    assert result.solved and validate_plan(domain, problem, result.actions).valid
