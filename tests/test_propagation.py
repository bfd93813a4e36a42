"""The relaxed heuristics' loops (sgkit.heuristics.propagation) against a textbook fixed point
over sets, their two tiers (plain Python on lists, numba on arrays) against each other, the
switch between the tiers, and numba's cache across processes."""

from __future__ import annotations

import itertools
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import Task, ground
from sgkit.grounding.task import Operator, State
from sgkit.heuristics import relaxation
from sgkit.heuristics.landmarks import LandmarkCount
from sgkit.heuristics.relaxation import HAdd, HFF, HMax
from sgkit.pddl import parse_problem
from sgkit.pddl.writer import write_domain, write_problem
from test_derived import paths
from test_heuristics import SMALL_TASKS, small

# --- the loops against the textbook fixed point over sets --------------------------------


def reference_actions(task: Task) -> list[tuple[frozenset[int], frozenset[int], float, int]]:
    """The relaxed actions (pre, add, cost, operator index or -1 for an axiom), in the
    order that breaks ties: by operator, then by decreasing number of preconditions."""
    actions = []
    for index, op in enumerate(task.relaxed_operators):
        effects = [(op.pre, op.add)] + [(op.pre | e.pre, e.add) for e in op.conditional]
        for pre, add in sorted(effects, key=lambda effect: -len(effect[0])):
            if add:
                actions.append((pre, add, op.cost, index if index < len(task.operators) else -1))
    return actions


def reference_fixpoint(task: Task, state: State, combine) -> tuple[dict, dict, list]:
    """Bellman-Ford on sets: recompute every fact's cost from every action, round after
    round, until nothing changes. A fact's level is the round it got its final cost in."""
    actions = reference_actions(task)
    cost, level = {fact: 0.0 for fact in state}, {fact: 0 for fact in state}
    for round_ in itertools.count(1):
        offers = [a[2] + combine([cost[p] for p in a[0]]) if a[0] <= cost.keys() else math.inf
                  for a in actions]
        new = {}
        for (_, add, _, _), offer in zip(actions, offers):
            for fact in add:
                if offer < min(cost.get(fact, math.inf), new.get(fact, math.inf)):
                    new[fact] = offer
        if not new:
            return cost, level, offers
        cost |= new
        level |= dict.fromkeys(new, round_)


def reference_ff(task: Task, state: State) -> tuple[list[Operator], float]:
    """FF's relaxed plan from best supporters: of the cheapest achievers, those whose
    preconditions have the lowest level, the first of them."""
    cost, level, offers = reference_fixpoint(task, state, sum)
    if not task.goal <= cost.keys():
        return [], math.inf
    actions = reference_actions(task)

    def action_level(a: int) -> int:
        return max((level[p] for p in actions[a][0]), default=0)

    steps, done, todo = set(), set(state), list(task.goal)
    while todo:
        fact = todo.pop()
        if fact in done:
            continue
        done.add(fact)
        cheapest = [a for a, (_, add, _, _) in enumerate(actions)
                    if fact in add and offers[a] == cost[fact]]
        best = min(cheapest, key=action_level)
        steps.add((action_level(best), actions[best][3]))
        todo += actions[best][0]
    plan = [task.operators[index] for _, index in sorted(steps) if index >= 0]
    return plan, sum(task.operators[i].cost for i in {i for _, i in steps} if i >= 0)


def derived_task() -> Task:
    return ground(*paths())


def tasks_and_states(names) -> list[tuple[str, Task, list[State]]]:
    found = [(name, small(name)[0], list(small(name)[1])[:60]) for name in names]
    task = derived_task()
    return found + [("paths (axioms)", task, [task.init] + [c for _, c in
                                                          task.successors(task.init)])]


@pytest.mark.parametrize("compiled", [False, True], ids=["plain", "compiled"])
def test_loops_equal_the_textbook_fixpoint(compiled):
    for name, task, states in tasks_and_states(SMALL_TASKS):
        h_max, h_add, h_ff = HMax(task), HAdd(task), HFF(task)
        for h in (h_max, h_add, h_ff):
            if compiled:
                h.propagation.compile()
            assert h.propagation.compiled == compiled
        for state in states:
            cost, _, _ = reference_fixpoint(task, state, lambda xs: max(xs, default=0.0))
            assert h_max(state) == max((cost.get(g, math.inf) for g in task.goal),
                                       default=0.0), name
            cost, _, _ = reference_fixpoint(task, state, sum)
            assert h_add(state) == sum(cost.get(g, math.inf) for g in task.goal), name
            plan, value = reference_ff(task, state)
            assert (h_ff.relaxed_plan(state), h_ff(state)) == (plan, value), name
            helpful = list(dict.fromkeys(op for op in plan if op.applicable(state)))
            assert h_ff.evaluate(state) == (value, helpful), name


def test_hand_computed_costs_from_the_state():
    """Two blocks on the table, goal (on b0 b1): (holding b0) costs 1 at level 1 (pick-up
    needs only facts of the state), the goal 2 at level 2 (stack needs it and the free
    (clear b1)); h_max = h_add = h_FF = 2."""
    domain = blocks_domain()
    problem = parse_problem("""(define (problem two) (:domain blocks) (:objects b0 b1 - block)
      (:init (handempty) (ontable b0) (ontable b1) (clear b0) (clear b1))
      (:goal (on b0 b1)))""", domain)
    task = ground(domain, problem)
    propagation = relaxation.Propagation(task)
    cost, level, supporter = propagation.fact_costs(task.init, additive=True)
    holding = task.facts.index("(holding b0)")
    on = task.facts.index("(on b0 b1)")
    assert (cost[holding], level[holding], cost[on], level[on]) == (1.0, 1, 2.0, 2)
    assert [cost[f] for f in task.init] == [0.0] * len(task.init)
    assert (HMax(task)(task.init), HAdd(task)(task.init), HFF(task)(task.init)) == (2, 2, 2)


# --- the two tiers ---------------------------------------------------------------------

def test_both_tiers_give_identical_costs_levels_and_supporters():
    """Every fact's cost, level and best supporter, run to the end and stopped at the goal,
    with and without a forbidden fact, are the same lists in both tiers."""
    for name, task, states in tasks_and_states(["blocks-5", "gripper", "hiking",
                                                "equalityblocks", "lamps"]):
        plain, compiled = relaxation.Propagation(task), relaxation.Propagation(task)
        compiled.compile()
        assert not plain.compiled and compiled.compiled
        forbidden = sorted(task.goal)[0]
        for state, additive, fact in itertools.product(states[:20], (False, True),
                                                       (relaxation.NO_FACT, forbidden)):
            for to_end in (False, True):
                a = plain.explore(state, additive, fact, to_end)
                b = compiled.explore(state, additive, fact, to_end)
                assert [list(x) for x in a] == [x.tolist() for x in b], name
                assert plain.plan_steps(*a[1:]) == compiled.plan_steps(*b[1:]), name


def test_the_tier_switches_after_the_time_threshold(monkeypatch):
    task = small("blocks-4")[0]
    monkeypatch.setattr(relaxation, "COMPILE_AFTER", 0.0)
    h = HFF(task)
    assert not h.propagation.compiled
    before = h.evaluate(task.init)                 # the first call runs plain Python
    assert h.evaluate(task.init) == before and h.propagation.compiled
    monkeypatch.setattr(relaxation, "JIT", "0")
    h = HFF(task)
    h.evaluate(task.init)
    assert not h.propagation.compiled


def test_large_tasks_start_compiled(monkeypatch):
    task = small("blocks-4")[0]
    monkeypatch.setattr(relaxation, "COMPILE_LARGER_THAN", 10)
    assert HFF(task).propagation.compiled and LandmarkCount(task).propagation.compiled
    monkeypatch.setattr(relaxation, "JIT", "0")
    assert not HFF(task).propagation.compiled


TIER_SCRIPT = """
import json, sys
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.heuristics.relaxation import HFF
import sgkit.planner, sgkit.search
loaded_by_import = "numba" in sys.modules
task = ground(blocks_domain(), generate(8, 4, seed=3))
h = HFF(task)
states = [task.init] + [child for _, child in task.successors(task.init)]
values = [[h(s), [op.name for op in h.evaluate(s)[1]]] for s in states]
print(json.dumps({"import": loaded_by_import, "compiled": h.propagation.compiled,
                  "numba": "numba" in sys.modules, "numpy": "numpy" in sys.modules,
                  "values": values}))
"""


def run_tier(jit: str) -> dict:
    env = {**os.environ, "SGKIT_JIT": jit}
    done = subprocess.run([sys.executable, "-c", TIER_SCRIPT], env=env, check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout)


def test_sgkit_jit_forces_a_tier_and_importing_the_planner_never_loads_numba():
    plain, compiled = run_tier("0"), run_tier("1")
    assert plain["import"] is compiled["import"] is False
    assert (plain["compiled"], plain["numba"]) == (False, False)
    assert (compiled["compiled"], compiled["numba"]) == (True, True)
    assert plain["values"] == compiled["values"]
    assert plain["numpy"] is False              # the plain tier runs without numpy too


CLI_SCRIPT = """
import sys
from sgkit.cli import main
code = main(sys.argv[1:])
print("numpy" in sys.modules, "numba" in sys.modules, code)
"""


@pytest.mark.parametrize("search, numpy_loaded", [("lazy-gbfs", False), ("lama", True)])
def test_a_small_plan_imports_numpy_only_for_the_searches_that_need_it(tmp_path, search,
                                                                       numpy_loaded):
    """numpy costs 0.1 s of a small plan's start-up: lazy greedy search with h_FF never
    imports it on a small task; LAMA does, for its mutex groups."""
    (tmp_path / "d.pddl").write_text(write_domain(blocks_domain()))
    (tmp_path / "p.pddl").write_text(write_problem(generate(6, 3, seed=1)))
    done = subprocess.run([sys.executable, "-c", CLI_SCRIPT, "plan", str(tmp_path / "d.pddl"),
                           str(tmp_path / "p.pddl"), "--search", search],
                          env={**os.environ, "SGKIT_JIT": ""}, check=True,
                          capture_output=True, text=True)
    assert done.stdout.split()[-3:] == [str(numpy_loaded), "False", "0"]


# --- numba's cache -----------------------------------------------------------------------

CACHE_SCRIPT = """
import json
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.heuristics import compiled, relaxation
task = ground(blocks_domain(), generate(4, 3, seed=1))
relaxation.HFF(task).evaluate(task.init)
stats = compiled.explore.stats
print(json.dumps({"path": stats.cache_path, "hits": sum(stats.cache_hits.values()),
                  "misses": sum(stats.cache_misses.values())}))
"""


def cache_runs(tmp_path: Path, read_only: bool) -> tuple[list[dict], Path, Path]:
    """Two processes evaluating h_FF, compiled, with a copy of sgkit without cache,
    writable (as an editable install) or read-only (site-packages of a system install: a
    read-only tmpfs mounted in a user namespace, which even root cannot write to)."""
    staging, user_cache = tmp_path / "staging", tmp_path / "user-cache"
    shutil.copytree(Path(relaxation.__file__).parents[1], staging / "sgkit",
                    ignore=shutil.ignore_patterns("__pycache__"))
    site = tmp_path / "site"
    site.mkdir()
    env = {key: value for key, value in os.environ.items() if key != "NUMBA_CACHE_DIR"}
    env |= {"PYTHONPATH": str(site), "XDG_CACHE_HOME": str(user_cache),
            "PYTHONDONTWRITEBYTECODE": "1", "SGKIT_JIT": "1"}
    run = f"{shlex.quote(sys.executable)} -c {shlex.quote(CACHE_SCRIPT)}"
    if read_only:
        shell = (f"mount -t tmpfs none {site} && cp -r {staging / 'sgkit'} {site} && "
                 f"mount -o remount,ro {site} && {run} && {run}")
        command = ["unshare", "--map-root-user", "--mount", "sh", "-c", shell]
    else:
        shutil.copytree(staging / "sgkit", site / "sgkit")
        command = ["sh", "-c", f"{run} && {run}"]
    done = subprocess.run(command, env=env, cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()], site, user_cache


@pytest.mark.slow
@pytest.mark.parametrize("read_only", [False, True], ids=["editable", "read-only"])
def test_the_compiled_code_is_cached_for_the_next_process(tmp_path, read_only):
    """The first process compiles and writes numba's cache, the second only reads it: next
    to the source in a writable checkout, in the user's cache folder when the installed
    package cannot be written to (numba's own fallback)."""
    if read_only and shutil.which("unshare") is None:
        pytest.skip("needs unshare(1) to mount a read-only file system")
    (first, second), site, user_cache = cache_runs(tmp_path, read_only)
    assert first["misses"] >= 1 and first["hits"] == 0
    assert second["hits"] >= 1 and second["misses"] == 0
    expected = user_cache if read_only else site / "sgkit" / "heuristics" / "__pycache__"
    assert Path(second["path"]).is_relative_to(expected)
