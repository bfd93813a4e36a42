"""Tests for sgkit.search: every strategy, what it guarantees, what it counts, its limits.

Plans are checked by the independent lifted validator (:func:`sgkit.validate.validate_plan`),
never by replaying them with the search's own successor function, and the validator's cost
must equal the one the search reports. Optimality is checked against brute force written
here: a breadth-first count of steps and a Dijkstra over ``task.successors`` on problems
small enough to enumerate. Two hand-written domains complete the PDDLGym and Blocks
problems:

* ``courier`` (ADL with action costs): conditional effects in a ``forall``, existential
  and negative preconditions, and roads whose lengths make the shortest plan (10 steps)
  dearer than the cheapest one (12 steps, cost 12);
* ``vault`` (STRIPS): a one-way door that only an empty-handed robot fits through, so the
  goal "the gold in the vault" is reachable in the delete relaxation but not really: only
  exhausting the (three-state) space proves it unsolvable.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections import deque
from dataclasses import dataclass
from heapq import heappop, heappush
from itertools import count
from math import inf
from pathlib import Path

import pytest

from sgkit.domains import blocks
from sgkit.domains.pddlgym import problem_files
from sgkit.grounding import Task, ground
from sgkit.heuristics import Heuristic, make_heuristic
from sgkit.pddl import Domain, Problem, load, parse_domain, parse_problem
from sgkit.search import (SEARCHES, TAKES_HEURISTIC, Budget, PlanResult, greedy_best_first,
                          lazy_greedy_best_first, search, weighted_astar)
from sgkit.validate import validate_plan

COURIER_DOMAIN = """
(define (domain courier)
  (:requirements :adl :action-costs)
  (:types place parcel)
  (:predicates (at ?p - place) (road ?a ?b - place) (in ?x - parcel ?p - place)
               (carried ?x - parcel) (closed ?p - place) (key-at ?p - place) (has-key))
  (:functions (total-cost) - number (length ?a ?b - place) - number)
  (:action drive
    :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b) (not (closed ?b)))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (length ?a ?b))))
  (:action pick-key
    :parameters (?p - place)
    :precondition (and (at ?p) (key-at ?p))
    :effect (and (has-key) (not (key-at ?p)) (increase (total-cost) 1)))
  (:action unlock
    :parameters (?p - place)
    :precondition (and (closed ?p) (has-key) (exists (?q - place) (and (at ?q) (road ?q ?p))))
    :effect (and (not (closed ?p)) (increase (total-cost) 1)))
  (:action load
    :parameters (?x - parcel ?p - place)
    :precondition (and (at ?p) (in ?x ?p))
    :effect (and (carried ?x) (not (in ?x ?p)) (increase (total-cost) 1)))
  (:action unload-all
    :parameters (?p - place)
    :precondition (and (at ?p) (exists (?x - parcel) (carried ?x)))
    :effect (and (forall (?x - parcel) (when (carried ?x) (and (in ?x ?p) (not (carried ?x)))))
                 (increase (total-cost) 1))))
"""

# p1 goes from the depot into the locked vault, p2 from `far` to the depot. Fewest steps:
# pick-key, load p1, drive depot far, unlock vault, drive far vault, unload-all, drive vault
# far, load p2, drive far depot, unload-all: 10 steps. Going depot-mid-far instead of
# straight (length 2 instead of 5, one step more) both ways gives the cheapest plan:
# 12 steps costing 1+1+2+1+1+1+1+1+2+1 = 12. Loading p2 on the way to the vault would be a
# mistake: unload-all (a conditional effect) would drop it in the vault too.
COURIER_PROBLEM = """
(define (problem courier-1)
  (:domain courier)
  (:objects depot mid far vault - place p1 p2 - parcel)
  (:init (at depot) (key-at depot) (closed vault) (in p1 depot) (in p2 far)
         (road depot mid) (road mid depot) (road mid far) (road far mid)
         (road depot far) (road far depot) (road far vault) (road vault far)
         (= (length depot mid) 1) (= (length mid depot) 1) (= (length mid far) 1)
         (= (length far mid) 1) (= (length depot far) 5) (= (length far depot) 5)
         (= (length far vault) 1) (= (length vault far) 1) (= (total-cost) 0))
  (:goal (and (in p1 vault) (in p2 depot)))
  (:metric minimize (total-cost)))
"""

VAULT_DOMAIN = """
(define (domain vault)
  (:requirements :strips :typing)
  (:types place item)
  (:predicates (at ?p - place) (item-at ?i - item ?p - place) (holding ?i - item)
               (handempty) (door ?a ?b - place))
  (:action pick
    :parameters (?i - item ?p - place)
    :precondition (and (at ?p) (item-at ?i ?p) (handempty))
    :effect (and (holding ?i) (not (item-at ?i ?p)) (not (handempty))))
  (:action drop
    :parameters (?i - item ?p - place)
    :precondition (and (at ?p) (holding ?i))
    :effect (and (item-at ?i ?p) (handempty) (not (holding ?i))))
  (:action squeeze-through
    :parameters (?a ?b - place)
    :precondition (and (at ?a) (door ?a ?b) (handempty))
    :effect (and (at ?b) (not (at ?a)))))
"""


def vault_problem(goal: str) -> str:
    """The robot and the gold in the hall; a door leads (one way) into the vault and none
    into the attic."""
    return f"""
(define (problem vault-1)
  (:domain vault)
  (:objects hall vault attic - place gold - item)
  (:init (at hall) (item-at gold hall) (handempty) (door hall vault))
  (:goal {goal}))
"""


@dataclass
class Case:
    domain: Domain
    problem: Problem
    task: Task


def _text_case(domain_text: str, problem_text: str) -> Case:
    domain = parse_domain(domain_text, "domain.pddl")
    problem = parse_problem(problem_text, domain, "problem.pddl")
    return Case(domain, problem, ground(domain, problem))


@pytest.fixture(scope="session")
def case(pddlgym_dir: Path):
    """``case(name)``: a problem by name, parsed and ground once per session."""
    pddlgym = {"gripper-1": ("gripper", 0), "hanoi-0": ("hanoi", 0), "ferry-1": ("ferry", 0)}
    generated = {"blocks-5": (5, 5, 0), "blocks-7-3-5": (7, 3, 5), "blocks-30-8-2": (30, 8, 2)}
    texts = {"courier": (COURIER_DOMAIN, COURIER_PROBLEM),
             "vault": (VAULT_DOMAIN, vault_problem("(item-at gold vault)")),
             "vault-attic": (VAULT_DOMAIN, vault_problem("(at attic)")),
             "vault-done": (VAULT_DOMAIN, vault_problem("(and (at hall) (handempty))"))}
    cache: dict[str, Case] = {}

    def get(name: str) -> Case:
        if name not in cache:
            if name in pddlgym:
                folder, index = pddlgym[name]
                domain, problem = load(pddlgym_dir / f"{folder}.pddl",
                                       problem_files(pddlgym_dir / folder)[index])
                cache[name] = Case(domain, problem, ground(domain, problem))
            elif name in generated:
                domain, problem = blocks.blocks_domain(), blocks.generate(*generated[name])
                cache[name] = Case(domain, problem, ground(domain, problem))
            else:
                cache[name] = _text_case(*texts[name])
        return cache[name]
    return get


def run(task: Task, strategy: str, heuristic: str | None = None,
        budget: Budget | None = None) -> PlanResult:
    return search(task, strategy, make_heuristic(heuristic, task) if heuristic else None, budget)


def assert_valid(c: Case, result: PlanResult) -> None:
    """The plan is solved, names itself consistently, and the validator agrees, cost too."""
    assert result.solved and result.reason == "solved"
    assert result.actions == c.task.plan_names(result.plan)
    assert result.length == len(result.actions)
    report = validate_plan(c.domain, c.problem, result.actions)
    assert report.valid, report.failure
    assert report.cost == pytest.approx(result.cost)


# --- brute force ----------------------------------------------------------------------

def reachable_states(task: Task) -> set:
    seen, queue = {task.init}, deque([task.init])
    while queue:
        for _, child in task.successors(queue.popleft()):
            if child not in seen:
                seen.add(child)
                queue.append(child)
    return seen


def fewest_steps(task: Task) -> float:
    """The length of a shortest plan, by breadth-first search over every state."""
    depth, queue = {task.init: 0}, deque([task.init])
    while queue:
        state = queue.popleft()
        if task.is_goal(state):
            return depth[state]
        for _, child in task.successors(state):
            if child not in depth:
                depth[child] = depth[state] + 1
                queue.append(child)
    return inf


def cheapest_cost(task: Task) -> float:
    """The cost of a cheapest plan: Dijkstra's algorithm over every state."""
    best, tie = {task.init: 0.0}, count()
    queue = [(0.0, next(tie), task.init)]
    while queue:
        g, _, state = heappop(queue)
        if g > best[state]:
            continue
        if task.is_goal(state):
            return g
        for op, child in task.successors(state):
            if g + op.cost < best.get(child, inf):
                best[child] = g + op.cost
                heappush(queue, (g + op.cost, next(tie), child))
    return inf


# --- every strategy solves problems ----------------------------------------------------

SMALL = ["blocks-5", "gripper-1", "hanoi-0", "courier"]
SOLVES = ([(s, None, name) for s in ("bfs", "ucs", "regression", "lama") for name in SMALL]
          + [(s, "ff", name) for s in sorted(TAKES_HEURISTIC - {"hc"})
             for name in SMALL + ["ferry-1"]]
          + [(s, None, "ferry-1") for s in ("regression", "lama")]
          + [("hc", "ff", "blocks-7-3-5")])


def test_the_matrix_covers_every_strategy():
    assert {strategy for strategy, _, _ in SOLVES} == set(SEARCHES)


@pytest.mark.parametrize("strategy, heuristic, name", SOLVES)
def test_every_strategy_solves_small_problems(case, strategy, heuristic, name):
    c = case(name)
    assert_valid(c, run(c.task, strategy, heuristic))


@pytest.mark.parametrize("strategy", sorted(TAKES_HEURISTIC - {"hc"}))
def test_default_heuristics_solve_the_adl_task(case, strategy):
    """Without a heuristic: Blind for astar/wastar/idastar (optimal), GoalCount otherwise."""
    c = case("courier")
    result = run(c.task, strategy)
    assert_valid(c, result)
    if strategy in ("astar", "idastar"):
        assert result.cost == cheapest_cost(c.task)


def test_hill_climbing_gives_up_on_a_plateau(case):
    """In gripper, picking up the second ball does not lower h_FF: a plateau, and
    steepest-ascent hill-climbing stops there, where enforced hill-climbing carries on."""
    task = case("gripper-1").task
    result = run(task, "hc", "ff")
    assert (result.solved, result.reason, result.plan) == (False, "failed", [])
    assert result.expanded >= 1
    assert run(task, "ehc", "ff").solved


def test_a_goal_true_initially_needs_an_empty_plan(case):
    c = case("vault-done")
    for strategy in SEARCHES:
        result = run(c.task, strategy, "ff" if strategy in TAKES_HEURISTIC else None)
        assert_valid(c, result)
        assert (result.plan, result.length, result.cost) == ([], 0, 0)


# --- optimality ------------------------------------------------------------------------

@pytest.mark.parametrize("name", SMALL)
def test_breadth_first_search_finds_a_shortest_plan(case, name):
    task = case(name).task
    assert run(task, "bfs").length == fewest_steps(task)


OPTIMAL = ([("ucs", None, name) for name in SMALL]
           + [("astar", h, name) for h in ("max", "blind") for name in SMALL]
           + [("idastar", "max", name) for name in ("blocks-5", "hanoi-0", "courier")])


@pytest.mark.parametrize("strategy, heuristic, name", OPTIMAL)
def test_optimal_strategies_find_a_cheapest_plan(case, strategy, heuristic, name):
    c = case(name)
    result = run(c.task, strategy, heuristic)
    assert_valid(c, result)
    assert result.cost == cheapest_cost(c.task)


def test_the_shortest_courier_plan_is_not_the_cheapest(case):
    c = case("courier")
    assert (fewest_steps(c.task), cheapest_cost(c.task)) == (10, 12)
    shortest, cheapest = run(c.task, "bfs"), run(c.task, "ucs")
    assert shortest.length == 10 and shortest.cost > 12
    assert (cheapest.length, cheapest.cost) == (12, 12)


@pytest.mark.parametrize("name", SMALL)
def test_weighted_astar_stays_within_its_weight(case, name):
    c = case(name)
    optimum = cheapest_cost(c.task)
    h = make_heuristic("max", c.task)
    for weight in (2.0, 5.0):
        result = weighted_astar(c.task, h, weight=weight)
        assert_valid(c, result)
        assert optimum <= result.cost <= weight * optimum
    assert run(c.task, "wastar", "max").cost <= 5 * optimum   # the registry's weight is 5


# --- statistics ------------------------------------------------------------------------

@pytest.mark.parametrize("strategy", sorted(SEARCHES))
def test_plan_result_fields_and_counters(case, strategy):
    """The counters obey the same relations for every strategy:

    * ``expanded <= generated + 1``: every state expanded, except the initial one, was
      generated first. (IDA* and EHC expand some states more than once, but each extra
      expansion is preceded by generated successors that were pruned or rejected, so the
      bound still holds; it is measured here for all of them.)
    * ``evaluated <= generated + 1``: h is computed at most once per generated state,
      plus once for the initial state; uninformed searches compute it never.
    * ``peak_frontier``: hill-climbing keeps exactly one state; IDA* holds its whole
      current path, which reaches the plan's length; the others keep a queue.
    """
    name = "blocks-7-3-5" if strategy == "hc" else "blocks-5"
    c = case(name)
    result = run(c.task, strategy, "ff" if strategy in TAKES_HEURISTIC else None)
    assert_valid(c, result)
    assert isinstance(result.search_time, float) and result.search_time >= 0
    assert result.length >= 2 and result.cost == result.length     # unit costs
    assert 1 <= result.expanded <= result.generated + 1
    assert result.evaluated <= result.generated + 1
    if strategy in ("bfs", "ucs"):
        assert result.evaluated == 0
    else:
        assert result.evaluated >= 1
    if strategy == "lazy-gbfs":                   # each expanded state evaluated once
        assert result.evaluated >= result.expanded
    if strategy == "hc":
        assert result.peak_frontier == 1
    elif strategy == "idastar":
        assert result.peak_frontier >= result.length
    elif strategy != "ehc":                      # EHC may jump at once, queueing nothing
        assert result.peak_frontier >= 1


@pytest.mark.parametrize("strategy", sorted(SEARCHES))
def test_searches_are_deterministic(case, strategy):
    c = case("blocks-7-3-5" if strategy == "hc" else "courier")
    heuristic = "ff" if strategy in TAKES_HEURISTIC else None
    first, second = run(c.task, strategy, heuristic), run(c.task, strategy, heuristic)
    assert first.solved
    assert first.actions == second.actions
    assert ((first.expanded, first.generated, first.evaluated, first.peak_frontier)
            == (second.expanded, second.generated, second.evaluated, second.peak_frontier))


DETERMINISM_SCRIPT = """
import sys
from sgkit.pddl import load
from sgkit.grounding import ground
from sgkit.heuristics import make_heuristic
from sgkit.search import search
task = ground(*load(sys.argv[1], sys.argv[2]))
result = search(task, "gbfs", make_heuristic("ff", task))
print(result.actions, result.expanded, result.generated, result.evaluated)
"""


def test_the_same_plan_in_every_process(pddlgym_dir):
    """Python salts string hashes per process; nothing from grounding to search may depend
    on the order of a set of strings, or two runs of `sgkit plan` would disagree."""
    files = [str(pddlgym_dir / "ferry.pddl"), str(problem_files(pddlgym_dir / "ferry")[0])]
    outputs = set()
    for seed in ("1", "2"):
        completed = subprocess.run(
            [sys.executable, "-c", DETERMINISM_SCRIPT, *files], capture_output=True,
            text=True, check=True, env={**os.environ, "PYTHONHASHSEED": seed})
        outputs.add(completed.stdout)
    assert len(outputs) == 1


# --- budgets ---------------------------------------------------------------------------

def test_budget_reasons():
    assert Budget().exceeded(10 ** 9) is None
    assert Budget(node_limit=3).exceeded(2) is None
    assert Budget(node_limit=3).exceeded(3) == "node-limit"
    assert Budget(time_limit=0.0).exceeded(0) == "timeout"
    assert Budget(time_limit=60.0).exceeded(0) is None
    assert Budget(time_limit=0.0, node_limit=1).exceeded(1) == "node-limit"


@pytest.mark.parametrize("strategy", sorted(SEARCHES))
def test_node_limit_stops_every_strategy(case, strategy):
    name, limit = ("blocks-7-3-5", 2) if strategy == "hc" else ("blocks-5", 3)
    task = case(name).task
    heuristic = "ff" if strategy in TAKES_HEURISTIC else None
    assert run(task, strategy, heuristic).expanded > limit     # it needs more than that
    result = run(task, strategy, heuristic, Budget(node_limit=limit))
    assert (result.solved, result.reason, result.plan) == (False, "node-limit", [])
    assert result.expanded == limit
    assert (result.length, result.cost) == (0, 0)


@pytest.mark.parametrize("strategy", sorted(SEARCHES))
def test_an_expired_time_limit_stops_every_strategy_before_expanding(case, strategy):
    task = case("blocks-5").task
    result = run(task, strategy, "ff" if strategy in TAKES_HEURISTIC else None,
                 Budget(time_limit=0.0))
    assert (result.solved, result.reason, result.plan, result.expanded) == (
        False, "timeout", [], 0)


@pytest.mark.parametrize("strategy", ["bfs", "astar"])
def test_time_limit_stops_a_hopeless_search(case, strategy):
    """Blind search cannot solve 30 blocks; a fifth of a second later it has stopped."""
    result = run(case("blocks-30-8-2").task, strategy, None, Budget(time_limit=0.2))
    assert (result.solved, result.reason, result.plan) == (False, "timeout", [])


# --- unsolvable tasks ------------------------------------------------------------------

COMPLETE = [("bfs", None), ("ucs", None), ("astar", "max"), ("astar", "ff"),
            ("wastar", "ff"), ("gbfs", "ff"), ("lazy-gbfs", "ff"), ("idastar", "max"),
            ("regression", None), ("lama", None)]


def test_the_vault_goal_is_relaxed_reachable(case):
    """So no heuristic can spot the dead end: the searches must exhaust the space."""
    task = case("vault").task
    assert make_heuristic("ff", task)(task.init) == 3     # pick, squeeze through, drop
    assert make_heuristic("max", task)(task.init) < inf
    assert len(reachable_states(task)) == 3


@pytest.mark.parametrize("strategy, heuristic", COMPLETE)
def test_complete_strategies_prove_the_vault_unsolvable(case, strategy, heuristic):
    result = run(case("vault").task, strategy, heuristic)
    assert (result.solved, result.reason, result.plan) == (False, "unsolvable", [])
    assert result.expanded >= 1


def test_eager_greedy_search_with_preferred_operators_is_complete(case):
    task = case("vault").task
    result = greedy_best_first(task, make_heuristic("ff", task), preferred=True)
    assert result.reason == "unsolvable"


@pytest.mark.parametrize("strategy", ["ehc", "hc"])
def test_local_searches_fail_without_a_proof(case, strategy):
    result = run(case("vault").task, strategy, "ff")
    assert (result.solved, result.reason, result.plan) == (False, "failed", [])


def test_blind_searches_exhaust_every_reachable_state(case):
    task = case("vault-attic").task                     # no door leads to the attic
    for strategy in ("bfs", "ucs"):
        result = run(task, strategy)
        assert result.reason == "unsolvable"
        assert result.expanded == len(reachable_states(task)) == 3


@pytest.mark.parametrize("strategy", sorted(set(SEARCHES) - {"bfs", "ucs"}))
def test_a_relaxed_unreachable_goal_is_unsolvable_at_once(case, strategy):
    """The attic is unreachable even ignoring deletes: h_max is infinite in the initial
    state (regression's fact costs likewise), so nothing needs expanding."""
    task = case("vault-attic").task
    assert make_heuristic("max", task)(task.init) == inf
    result = run(task, strategy, "max" if strategy in TAKES_HEURISTIC else None)
    assert (result.solved, result.reason, result.expanded) == (False, "unsolvable", 0)


# --- preferred operators ---------------------------------------------------------------

class WithoutPreferred(Heuristic):
    """The same estimates as another heuristic, but naming no preferred operators."""

    def __init__(self, inner: Heuristic) -> None:
        super().__init__(inner.task)
        self.inner = inner

    def __call__(self, state) -> float:
        return self.inner(state)


def test_preferred_operators_save_expansions_on_30_blocks(case):
    """Measured on blocks-30-8-2 with h_FF: eager GBFS expands 60 states, 14 with preferred
    operators; lazy GBFS 164, and 32 with them. The assertion asks for a factor of two."""
    c = case("blocks-30-8-2")
    ff = make_heuristic("ff", c.task)
    plain = greedy_best_first(c.task, ff)
    preferred = greedy_best_first(c.task, ff, preferred=True)
    lazy_plain = lazy_greedy_best_first(c.task, WithoutPreferred(ff))
    lazy_preferred = lazy_greedy_best_first(c.task, ff)
    for result in (plain, preferred, lazy_plain, lazy_preferred):
        assert_valid(c, result)
    assert 2 * preferred.expanded < plain.expanded
    assert 2 * lazy_preferred.expanded < lazy_plain.expanded
    assert search(c.task, "lazy-gbfs", ff).expanded == lazy_preferred.expanded


# --- the search() entry point ----------------------------------------------------------

def test_unknown_strategy_lists_the_choices(case):
    with pytest.raises(ValueError, match="unknown search strategy 'dfs'") as error:
        search(case("courier").task, "dfs")
    assert all(name in str(error.value) for name in SEARCHES)


@pytest.mark.parametrize("strategy", ["bfs", "ucs", "regression"])
def test_strategies_without_a_heuristic_refuse_one(case, strategy):
    task = case("courier").task
    with pytest.raises(ValueError, match=f"search strategy '{strategy}' takes no heuristic"):
        search(task, strategy, make_heuristic("ff", task))
