"""LAMA's first search: the four-queue open list, unit costs for the heuristics, positive
twins of negative conditions, the path-dependent reached landmarks, and plans with the
task's own operators (sgkit.search.lama, sgkit.search.open_list, sgkit.grounding.negation,
sgkit.heuristics.landmarks)."""

from __future__ import annotations

import random
from pathlib import Path
from heapq import heappop, heappush
from itertools import count

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.grounding.negation import with_negation_twins
from sgkit.heuristics.landmarks import (LandmarkCount, LandmarkGraph, ReachedLandmarks,
                                        achieving)
from sgkit.search import Budget, lama, search
from sgkit.search.lama import unit_cost
from sgkit.search.open_list import AlternatingOpenList
from sgkit.validate import validate_plan

from test_search import case  # noqa: F401  (the fixture)
from test_successors import tasks


class OneByOne:
    """The open list as the module docstring describes it: every item queued alone."""

    def __init__(self, boost: int, keys: int) -> None:
        self.queues = [[] for _ in range(2 * keys)]
        self.priorities = [0] * (2 * keys)
        self.keys, self.boost, self.tie = keys, boost, count()

    def push(self, keys, items, preferred):
        for item in items:
            tie = next(self.tie)
            for i, key in enumerate(keys):
                heappush(self.queues[i], (key, tie, item))
            if item in preferred:
                for i, key in enumerate(keys):
                    heappush(self.queues[self.keys + i], (key, tie, item))

    def pop(self):
        turn = min((p, i) for i, p in enumerate(self.priorities) if self.queues[i])[1]
        self.priorities[turn] += 1
        key, _, item = heappop(self.queues[turn])
        return key, item

    def boost_preferred(self):
        for i in range(self.keys, 2 * self.keys):
            self.priorities[i] -= self.boost


@pytest.mark.parametrize("keys", [1, 2])
def test_batches_come_off_in_the_order_of_items_queued_one_by_one(keys):
    rng = random.Random(keys)
    batched, single = AlternatingOpenList(boost=3, keys=keys), OneByOne(boost=3, keys=keys)
    items = count()
    popped = 0
    for _ in range(400):
        action = rng.random()
        if action < 0.4:
            values = [float(rng.randrange(5)) for _ in range(keys)]
            batch = [next(items) for _ in range(rng.randrange(1, 6))]
            preferred = [item for item in batch if rng.random() < 0.3]
            batched.push(values, batch, preferred)
            single.push(values, batch, set(preferred))
        elif action < 0.45:
            batched.boost_preferred()
            single.boost_preferred()
        elif len(batched):
            assert batched.pop() == single.pop()
            popped += 1
    assert popped > 100
    assert len(batched) == sum(map(len, single.queues))


def test_unit_cost_copies_operators_and_maps_them_back(case):
    task = case("courier").task
    assert task.uses_costs and any(op.cost != 1 for op in task.operators)
    unit, original = unit_cost(task)
    assert not unit.uses_costs and unit.facts is task.facts and unit.init == task.init
    for copy, op in zip(unit.operators, task.operators):
        assert original[id(copy)] is op and copy.name == op.name and copy.pre == op.pre
        assert copy.cost == (0.0 if op.is_goal_test else 1.0)
    plain = case("gripper-1").task
    assert unit_cost(plain)[0] is plain


def test_lama_plans_use_the_tasks_operators_and_real_costs(case):
    c = case("courier")
    result = lama(c.task)
    operators = {id(op) for op in c.task.operators}
    assert result.solved and all(id(op) in operators for op in result.plan)
    report = validate_plan(c.domain, c.problem, result.actions)
    assert report.valid and report.cost == pytest.approx(result.cost)
    assert result.cost > result.length           # the courier's legs cost more than 1


def test_lama_is_reproducible_and_honours_the_node_limit(case):
    task = case("blocks-30-8-2").task
    first, second = search(task, "lama"), search(task, "lama")
    assert first.solved and first.actions == second.actions
    assert first.expanded == second.expanded and first.evaluated == second.evaluated
    limited = search(task, "lama", budget=Budget(node_limit=3))
    assert (limited.solved, limited.reason, limited.expanded) == (False, "node-limit", 3)


def test_landmark_preferred_operators_are_those_that_reach_a_counted_landmark(pddlgym_dir):
    """``achieving`` reads the add lists; the definition applies the operator."""
    rng = random.Random(3)
    checked = 0
    for name, task in tasks(pddlgym_dir):
        landmarks = LandmarkCount(task)
        state = task.init
        for _ in range(30):
            applicable = list(task.applicable(state))
            if not applicable:
                break
            needed = landmarks.needed(state)
            expected = [op for op in applicable
                        if not needed.isdisjoint(op.apply(state) - state)]
            assert achieving(task, state, needed, applicable) == expected, name
            checked += bool(expected)
            state = rng.choice(applicable).apply(state)
    assert checked > 50


def test_landmark_preferred_operators_cost_expansions_on_blocks():
    """Why ``lama`` prefers h_FF's operators only, as Fast Downward's lama-first does: on
    20 blocks the landmark count's preferred operators multiply the expansions (117 against
    334 when measured; Fast Downward's lama-first expands 136)."""
    task = ground(blocks_domain(), generate(20, 20, 0))
    ff_only, both = lama(task), lama(task, landmark_preferred=True)
    assert ff_only.solved and both.solved
    assert 2 * ff_only.expanded < both.expanded


def test_reached_landmarks_stay_reached_unless_required_again():
    """A hand-made chain p ->gn q ->gn g, g the goal (facts 0, 1, 2): say p = (holding a),
    q = (on a b), g = (on b c)... any three facts ordered so. The reached set follows the
    path, not the state."""
    p, q, g = 0, 1, 2
    graph = LandmarkGraph(frozenset({p, q, g}), frozenset({g}),
                          {p: frozenset({q}), q: frozenset({g}), g: frozenset()})
    landmarks = ReachedLandmarks(graph)
    bits = landmarks.landmarks
    start = landmarks.progress(ReachedLandmarks.NONE, frozenset())
    assert bits(start) == set() and bits(landmarks.needed(start, frozenset())) == {p, q, g}
    # q true before p was reached is not reached: its predecessor p is not.
    assert bits(landmarks.progress(start, frozenset({q}))) == set()
    after_p = landmarks.progress(start, frozenset({p}))
    assert bits(after_p) == {p} and bits(landmarks.needed(after_p, frozenset({p}))) == {q, g}
    # p deleted again: still reached, but required again, since q (after it) is not reached.
    lost_p = landmarks.progress(after_p, frozenset())
    assert bits(lost_p) == {p} and bits(landmarks.needed(lost_p, frozenset())) == {p, q, g}
    # Once q is reached, p may stay false: it has served its purpose.
    after_q = landmarks.progress(lost_p, frozenset({q}))
    assert bits(after_q) == {p, q}
    assert bits(landmarks.needed(after_q, frozenset())) == {q, g}   # q lost, g's predecessor
    # The goal reached and lost again is counted again, being a goal.
    done = landmarks.progress(after_q, frozenset({q, g}))
    assert bits(done) == {p, q, g} and landmarks.needed(done, frozenset({q, g})) == 0
    assert bits(landmarks.needed(done, frozenset({q}))) == {g}


def test_negation_twins_are_true_exactly_when_their_fact_is_false(pddlgym_dir):
    """On random walks, the compiled task applies the same operators as the task, each
    twin holds exactly when its fact does not, and the facts of the task are the same."""
    rng = random.Random(5)
    twinned = 0
    for name, task in tasks(pddlgym_dir):
        compiled, original = with_negation_twins(task)
        twins = {compiled.facts.index(f"(not {task.facts[fact]})"): fact
                 for fact in range(len(task.facts))
                 if f"(not {task.facts[fact]})" in compiled.facts[len(task.facts):]}
        twinned += len(twins)
        state, mirror = task.init, compiled.init
        for _ in range(40):
            assert mirror & set(range(len(task.facts))) == state, name
            assert all((twin in mirror) == (fact not in state) for twin, fact in twins.items())
            applicable = list(compiled.applicable(mirror))
            assert ({id(original[id(op)]) for op in applicable}
                    == {id(op) for op in task.applicable(state)})
            if not applicable:
                break
            op = rng.choice(applicable)
            state, mirror = task.apply(original[id(op)], state), compiled.apply(op, mirror)
    assert twinned > 10



def test_negative_conditions_of_axioms_get_twins_and_landmarks(pddlgym_dir):
    """PDDLGym fridge: "every screw of the compressor is unscrewed" becomes the twin of a
    derived fact, whose axioms ask for unscrewed screws. Their twins must be in those
    axioms' conditions, so that the landmarks name the screws and LAMA finds the plan in
    about as many expansions as Fast Downward's lama-first (113, measured)."""
    from sgkit.heuristics.landmarks import find_landmarks
    from sgkit.pddl import load

    domain, problem = load(pddlgym_dir / "fridge.pddl", pddlgym_dir / "fridge" / "problem1.pddl")
    task = ground(domain, problem)
    compiled, _ = with_negation_twins(task)
    twin = {f"(not {task.facts[f]})": f for f in range(len(task.facts))}
    twin_of = {fact: compiled.facts.index(name) for name, fact in twin.items()
               if name in compiled.facts[len(task.facts):]}
    screws = [a for a in compiled.axioms if a.neg_pre - task.derived]
    assert screws and all({twin_of[f] for f in a.neg_pre - task.derived} <= a.pre
                          for a in screws)
    landmarks = find_landmarks(compiled).landmarks
    assert any(compiled.facts[f].startswith("(not (screwed ") for f in landmarks)
    result = lama(task)
    assert result.solved and validate_plan(domain, problem, result.actions).valid
    assert result.expanded <= 2 * 113


def test_operators_with_mutex_preconditions_are_dropped_for_the_relaxation():
    """Barman: 258 ground operators ask for a hand that holds a container and is empty.
    None is ever applicable (on a random walk, the operators applicable in the task and
    in the pruned one are the same), and without them LAMA's relaxed plans use both hands:
    it expanded 20,773 states with them; Fast Downward's lama-first, whose translator
    drops them too, expands 5,195 (measured)."""
    from sgkit.grounding.mutexes import without_mutex_preconditions
    from sgkit.pddl import load

    folder = Path(__file__).parent / "data" / "ipc" / "barman-sat11-strips"
    domain, problem = load(folder / "domain.pddl", folder / "pfile06-021.pddl")
    task = ground(domain, problem)
    pruned = without_mutex_preconditions(task)
    assert len(task.operators) - len(pruned.operators) == 258
    kept = {id(op) for op in pruned.operators}
    assert all("left left" in op.name or "right right" in op.name
               for op in task.operators if id(op) not in kept)
    rng, state = random.Random(3), task.init
    for _ in range(200):
        applicable = list(task.applicable(state))
        assert {id(op) for op in pruned.applicable(state)} == {id(op) for op in applicable}
        state = task.apply(rng.choice(applicable), state)
    result = lama(task)
    assert result.solved and validate_plan(domain, problem, result.actions).valid
    assert result.expanded <= 5195
