"""Tests for sgkit.search.stepping: the step-by-step searches behind the SearchExplorer.

A stepped search must be a transparent copy of the fast one: the same expansions, the same
plan, only slower. Beyond that, what it shows must be right: the frontier in expansion
order without stale entries, a tree whose edges are each node's best known path, and the
goal test where each strategy makes it. Enforced hill-climbing is stepped by running its own
generator, so the stepped run must end exactly as the plain one on every problem: plan,
expansions, reason.
"""

from __future__ import annotations

from math import inf

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.grounding.task import Operator, Task
from sgkit.grounding.task import State
from sgkit.heuristics import make_heuristic
from sgkit.heuristics.base import GoalCount
from sgkit.search import search
from sgkit.search.stepping import STEPPABLE, SteppingEHC, SteppingSearch, make_stepper

# strategy and heuristic pairs, with the heuristic the fast search is given
CONFIGS = [("bfs", None), ("ucs", None), ("astar", None), ("astar", "max"),
           ("gbfs", None), ("gbfs", "ff")]


def blocks_task(n: int, seed: int) -> Task:
    return ground(blocks_domain(), generate(n, seed=seed))


def route_task() -> Task:
    """s -> a costs 5, s -> b -> a costs 2, a -> t costs 1: the direct edge is found first,
    the cheaper detour to ``a`` later, so UCS and A* must move ``a`` to a new parent."""
    facts = ["(at s)", "(at a)", "(at b)", "(at t)"]
    s, a, b, t = range(4)

    def move(name: str, frm: int, to: int, cost: float) -> Operator:
        return Operator(f"(move {name})", frozenset({frm}), frozenset({to}), frozenset({frm}),
                        cost)

    return Task("route", facts, frozenset({s}), frozenset({t}),
                [move("s a", s, a, 5), move("s b", s, b, 1), move("b a", b, a, 1),
                 move("a t", a, t, 1)], uses_costs=True)


@pytest.mark.parametrize("strategy,heuristic", CONFIGS)
@pytest.mark.parametrize("n,seed", [(3, 0), (4, 1), (5, 2)])
def test_same_expansions_and_plan_as_the_fast_search(strategy, heuristic, n, seed):
    task = blocks_task(n, seed)
    fast = search(task, strategy, make_heuristic(heuristic, task) if heuristic else None)
    stepped = SteppingSearch(task, strategy,
                             make_heuristic(heuristic, task) if heuristic else None)
    stepped.run()
    assert stepped.status == "solved"
    assert stepped.expanded == fast.expanded
    assert sum(op.cost for op in stepped.plan) == fast.cost
    assert [op.name for op in stepped.plan] == fast.actions


def test_each_step_expands_one_node_and_the_frontier_is_in_expansion_order():
    task = blocks_task(4, 1)
    stepper = SteppingSearch(task, "astar", make_heuristic("max", task))
    for k in range(1, 8):
        upcoming = stepper.frontier()
        node = stepper.step()
        assert node is upcoming[0]                  # the frontier's head is expanded next
        assert stepper.expanded == k and stepper.closed[-1] == node.id
        keys = [stepper.priority(n) for n in stepper.frontier()]
        assert keys == sorted(keys)
        assert all(n.h is not None for n in stepper.frontier())


def test_the_tree_holds_every_node_once_with_consistent_g():
    task = blocks_task(4, 0)
    stepper = SteppingSearch(task, "ucs")
    stepper.run(max_steps=30)
    edges = stepper.edges()
    assert len(edges) == len(stepper.by_id) - 1     # a tree: one parent for each but n0
    assert len({child for _, child, _ in edges}) == len(edges)
    for parent, child, action in edges:
        node = stepper.by_id[child]
        assert node.op.name == action
        assert node.g == stepper.by_id[parent].g + node.op.cost
        assert node.depth == stepper.by_id[parent].depth + 1


def test_a_cheaper_path_moves_a_node_and_leaves_no_stale_entry():
    task = route_task()
    stepper = SteppingSearch(task, "ucs")
    stepper.step()                                  # s: generates a (g 5) and b (g 1)
    a = stepper.nodes[frozenset({1})]
    assert (a.g, stepper.by_id[a.parent].label) == (5, "n0")
    stepper.step()                                  # b: finds a again, for g 2
    assert (a.g, stepper.by_id[a.parent].state) == (2, frozenset({2}))
    assert [n.id for n in stepper.frontier()].count(a.id) == 1
    stepper.run()
    assert stepper.status == "solved"
    assert [op.name for op in stepper.plan] == ["(move s b)", "(move b a)", "(move a t)"]
    assert stepper.goal.g == 3 == search(task, "ucs").cost


def test_bfs_tests_the_goal_on_generation_and_ucs_on_expansion():
    task = route_task()
    bfs = SteppingSearch(task, "bfs")
    bfs.run()
    assert [op.name for op in bfs.plan] == ["(move s a)", "(move a t)"]   # fewest steps
    assert bfs.expanded == search(task, "bfs").expanded == 2
    ucs = SteppingSearch(task, "ucs")
    assert ucs.run() == 3 and ucs.step() is None    # s, b, a expanded; t popped: the goal
    assert ucs.goal.id not in ucs.closed


def test_unsolvable_when_the_frontier_runs_dry():
    task = route_task()
    task.goal = frozenset({0, 3})                   # at s and at t at once: never
    stepper = SteppingSearch(task, "bfs")
    stepper.run()
    assert stepper.status == "unsolvable" and stepper.plan == []
    assert stepper.expanded == search(task, "bfs").expanded
    assert stepper.step() is None


def test_an_initial_goal_needs_no_expansion():
    task = route_task()
    task.goal = frozenset({0})
    for strategy in STEPPABLE:
        stepper = make_stepper(task, strategy)
        stepper.run()
        assert (stepper.status, stepper.expanded, stepper.plan) == ("solved", 0, [])


def test_iterating_yields_the_expanded_nodes():
    task = blocks_task(3, 0)
    stepper = SteppingSearch(task, "gbfs", make_heuristic("ff", task))
    ids = [node.id for node in stepper]
    assert ids == stepper.closed and stepper.done


def test_unknown_strategy_and_misplaced_heuristic_are_refused():
    task = route_task()
    with pytest.raises(ValueError, match="cannot step search strategy 'hc'"):
        make_stepper(task, "hc")
    with pytest.raises(ValueError, match="'bfs' takes no heuristic"):
        make_stepper(task, "bfs", make_heuristic("ff", task))


# --- enforced hill-climbing ---------------------------------------------------------------

def dead_end_task() -> Task:
    """Goal x and y. Grabbing x at once counts one goal (GoalCount drops from 2 to 1), so EHC
    jumps there, but it uses up ``free``, which both routes need: a dead end. The plan
    is prepare, then both."""
    free, p, x, y = range(4)
    ops = [Operator("(grab-x)", frozenset({free}), frozenset({x}), frozenset({free})),
           Operator("(prepare)", frozenset({free}), frozenset({p}), frozenset({free})),
           Operator("(both)", frozenset({p}), frozenset({x, y}), frozenset({p}))]
    return Task("dead-end", ["(free)", "(p)", "(x)", "(y)"], frozenset({free}),
                frozenset({x, y}), ops)


class MisleadingHelp(GoalCount):
    """GoalCount whose only helpful action is ``(detour)``, which leads nowhere better:
    EHC's helpful-actions-only search exhausts and it must search again with all."""

    name = "misleading"

    def evaluate(self, state: State):
        value = self(state)
        return value, [op for op in self.task.applicable(state) if op.name == "(detour)"]


def detour_task() -> Task:
    s, d, t = range(3)
    ops = [Operator("(detour)", frozenset({s}), frozenset({d}), frozenset({s})),
           Operator("(go)", frozenset({s}), frozenset({t}), frozenset({s}))]
    return Task("detour", ["(s)", "(d)", "(t)"], frozenset({s}), frozenset({t}), ops)


def assert_ehc_as_plain(task: Task, heuristic=None) -> SteppingEHC:
    fast = search(task, "ehc", heuristic)
    stepped = make_stepper(task, "ehc", heuristic)
    stepped.run()
    assert stepped.status == fast.reason
    assert stepped.expanded == fast.expanded == stepped.result.expanded
    assert stepped.generated == fast.generated
    assert [op.name for op in stepped.plan] == fast.actions
    return stepped


@pytest.mark.parametrize("heuristic", [None, "ff", "add"])
@pytest.mark.parametrize("n,seed", [(3, 0), (4, 1), (5, 2), (6, 3)])
def test_stepped_ehc_gives_the_plan_and_expansions_of_the_plain_ehc(heuristic, n, seed):
    task = blocks_task(n, seed)
    stepped = assert_ehc_as_plain(task, make_heuristic(heuristic, task) if heuristic else None)
    assert stepped.status == "solved" and stepped.goal is stepped.current
    assert stepped.jumps and stepped.jumps[-1][1] is stepped.goal


def test_stepped_ehc_fails_in_a_dead_end_as_the_plain_one():
    stepped = assert_ehc_as_plain(dead_end_task())
    assert stepped.status == "failed" and stepped.plan == []
    assert [(a.label, b.op.name) for a, b in stepped.jumps] == [("n0", "(grab-x)")]
    assert stepped.current.h == 1 and stepped.step() is None


def test_stepped_ehc_searches_again_with_all_operators_when_helpful_ones_fail():
    task = detour_task()
    stepped = SteppingEHC(task, MisleadingHelp(task))
    stepped.step()                                  # s, through its helpful action only
    assert stepped.plateau == (0, True) and [n.op.name for n in stepped.frontier()] == ["(detour)"]
    stepped.step()                                  # d: nothing better, exhausted
    assert stepped.frontier() == [] and not stepped.jumps
    assert stepped.step().id == 0                   # s again, now with every operator
    assert stepped.plateau == (1, False) and stepped.done
    assert [op.name for op in stepped.plan] == ["(go)"]
    assert stepped.expanded == search(task, "ehc", MisleadingHelp(task)).expanded == 3


def test_each_ehc_step_shows_the_plateau_search_from_the_current_state():
    task = blocks_task(5, 2)
    stepped = make_stepper(task, "ehc", make_heuristic("goalcount", task))
    assert stepped.current.id == 0 and stepped.current.h == GoalCount(task)(task.init)
    while not stepped.done:
        before = stepped.current
        node = stepped.step()
        if node is None:
            break
        if stepped.current is before:              # still on the plateau: no better state
            assert all(n.h >= before.h for n in stepped.frontier())
            keys = [stepped.priority(n) for n in stepped.frontier()]
            assert keys == sorted(keys) and keys[0][0] >= 1
        else:                                      # jumped: strictly better, along the tree
            assert stepped.current.h < before.h
            assert stepped.path(stepped.current)[:len(stepped.path(before))] == \
                stepped.path(before)
    assert stepped.status == "solved"
    assert [b.h for _, b in stepped.jumps] == sorted((b.h for _, b in stepped.jumps),
                                                     reverse=True)


def test_ehc_on_an_initial_goal_or_a_relaxed_dead_end_needs_no_step():
    """No operator adds (z): h_max is infinite at once, and EHC stops before expanding."""
    task = route_task()
    task.goal = frozenset({0})
    stepped = make_stepper(task, "ehc")
    assert (stepped.status, stepped.expanded, stepped.plan) == ("solved", 0, [])
    stay = Operator("(stay)", frozenset({0}), frozenset({0}), frozenset())
    unreachable = Task("attic", ["(s)", "(z)"], frozenset({0}), frozenset({1}), [stay])
    h = make_heuristic("max", unreachable)
    stepped = make_stepper(unreachable, "ehc", h)
    assert (stepped.status, stepped.expanded, stepped.current.h) == ("unsolvable", 0, inf)
    assert search(unreachable, "ehc", h).reason == "unsolvable"
