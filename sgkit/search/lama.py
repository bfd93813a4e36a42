"""LAMA's first search: lazy greedy best-first search over two heuristics (thesis 2.3).

LAMA (Richter & Westphal, "The LAMA planner: guiding cost-based anytime planning with
landmarks", JAIR 2010) won the 2008 planning competition with a greedy search that asks
two heuristics at once: h_FF, which estimates how far the goal is by a relaxed plan, and
the landmark count h_LM (:mod:`~sgkit.heuristics.landmarks`), which counts the facts every
plan must still pass through. They fail in different places: h_FF is misled by deletes it
ignores, h_LM is coarse (many states share a count) but sees progress towards subgoals
that h_FF's relaxed plan takes for granted. So neither orders the search alone:

* every successor entry is queued with *both* of its parent's values (lazy evaluation, as
  in :func:`~sgkit.search.best_first.lazy_greedy_best_first`), in four queues: one per
  heuristic, and one per heuristic for entries reached by a *preferred* operator, one that
  h_FF's relaxed plan starts with (LAMA 2008 also preferred the operators that make a
  counted landmark true: ``landmark_preferred=True``);
* the queues are taken in turn (:class:`~sgkit.search.open_list.AlternatingOpenList`), so
  whichever heuristic is making progress leads;
* whenever either heuristic reaches a value better than any before, the preferred queues
  are *boosted* by 1000 turns: progress suggests the preferred operators are working.

**Action costs.** LAMA's first iteration, Fast Downward's ``lama-first``, ignores them:
both heuristics count every operator as 1 (``cost_type=one``), because a greedy search
that wants a plan *quickly* is served by distance estimates (a cheap detour of many steps
looks close to a cost-based h_FF). Later iterations of LAMA then search for cheaper plans,
which sgkit does not do. So here h_FF runs on a unit-cost copy of a task with costs; plans
are returned with the task's own operators, and so with their real costs.

**The landmark count remembers the path** (Richter & Westphal 2010, section 3.2): each
state carries the set of landmarks *reached* on the path that first created it, kept in
``reached`` beside ``parents`` and inherited from the parent along the transition
(:class:`~sgkit.heuristics.landmarks.ReachedLandmarks`). Lazy search builds a state when
its entry is popped, so that is when its set is computed, from ``(parent, op)``; later
paths to the same state are duplicates and change nothing (``reopen_closed=false``, as
in Fast Downward's lazy search). The state-based count
:class:`~sgkit.heuristics.landmarks.LandmarkCount` remains the ``lmcount`` heuristic of
the other searches, which hand a heuristic states, not paths.

**Negative conditions are made visible.** Fast Downward's translator turns every fact
into a variable, so "``(holdsany robot)`` is false" is a value that relaxed plans must
achieve and that can be a landmark; sgkit's relaxation drops negative preconditions. So
the search runs on :func:`~sgkit.grounding.negation.with_negation_twins` of the task,
where each such fact has a positive twin; plans are mapped back to the task's operators.
Measured on Taskography ``taskographyv2medium10/train/problem30`` (the robot may hold one
item at a time): 24,281 expansions without the twins, 1,089 with them (Fast Downward's
lama-first: 979). The twins are what matter there: with them, the state-based count
expands 973, the path-dependent one 1,089 (``benchmarks/lama_fidelity.md`` compares more
problems).

**Operators that can never apply are dropped** before the heuristics are built
(:func:`~sgkit.grounding.mutexes.without_mutex_preconditions`): grounding keeps every
operator whose preconditions are relaxed-reachable one by one, including some that ask for
two facts no state has together, and relaxed plans take them. On Barman
(``tests/data/ipc``), where 258 of 1648 operators ask for a hand both holding and empty,
LAMA expanded 20,773 states with them and 2,986 without (Fast Downward's lama-first,
whose translator drops them too: 5,195).

**Preferred operators of h_FF only, by default**, as in Fast Downward's ``lama-first``
(``landmark_sum(..., pref=false)``). Measured on Blocks with 20 blocks (seed 0), the
landmark count's preferred operators raise expansions from 117 to 334 (Fast Downward's
lama-first: 136; ``tests/test_lama.py`` checks the comparison).

**Dead ends** are those of h_FF (a goal fact relaxed-unreachable); the landmark count
makes no exploration of its own, so a state costs one relaxed exploration, h_FF's.
"""

from __future__ import annotations

import dataclasses
from math import inf

from ..grounding.negation import with_negation_twins
from ..grounding.task import Operator, Task
from ..heuristics.landmarks import ReachedLandmarks, achieving, find_landmarks
from ..heuristics.relaxation import HFF
from .best_first import pop_new_state, queue_successors
from .common import SearchStats, extract_plan
from .open_list import AlternatingOpenList
from .result import Budget, PlanResult


def unit_cost(task: Task) -> tuple[Task, dict[int, Operator]]:
    """``task`` with every operator costing 1 (compiled goal tests stay free), and the map
    from the copy's operators (by ``id``) back to the task's own."""
    if not task.uses_costs:
        return task, {id(op): op for op in task.operators}
    copies = [op.with_cost(0.0 if op.is_goal_test else 1.0) for op in task.operators]
    unit = dataclasses.replace(task, operators=copies, uses_costs=False)
    return unit, {id(copy): op for copy, op in zip(copies, task.operators)}


def lama(task: Task, budget: Budget | None = None, boost: int = 1000,
         landmark_preferred: bool = False) -> PlanResult:
    """Lazy greedy best-first search alternating h_FF and h_LM, with h_FF's preferred
    operators (and h_LM's too if ``landmark_preferred``) and boosting (see the module
    docstring). Complete on finite state spaces."""
    budget = budget or Budget()
    stats = SearchStats()
    if task.is_goal(task.init):
        return stats.result("solved", [])
    # Imported here, not at the top: the mutex groups are found with numpy, and plans by
    # the other searches, which never call this, start 0.1 s sooner without it.
    from ..grounding.mutexes import without_mutex_preconditions

    compiled, original = with_negation_twins(task)
    compiled = without_mutex_preconditions(compiled)
    unit, to_compiled = unit_cost(compiled)
    ff = HFF(unit)
    landmarks = ReachedLandmarks(find_landmarks(compiled, ff.propagation))
    reached = {compiled.init: landmarks.progress(ReachedLandmarks.NONE, compiled.init)}
    parents = {compiled.init: None}
    frontier = AlternatingOpenList(boost, keys=2)
    best = [inf, inf]
    state = compiled.init
    while True:
        # `state` is new and not a goal: evaluate it, then queue its successors.
        h_ff, ff_preferred = ff.evaluate(state)
        stats.evaluated += 1
        if h_ff < inf:
            needed = landmarks.needed(reached[state], state)
            values = (h_ff, float(needed.bit_count()))
            if any(value < best_value for value, best_value in zip(values, best)):
                best = [min(pair) for pair in zip(values, best)]
                frontier.boost_preferred()
            if reason := budget.exceeded(stats.expanded):
                return stats.result(reason)
            stats.expanded += 1
            applicable = list(compiled.applicable(state))
            preferred = {to_compiled[id(op)] for op in ff_preferred}
            if landmark_preferred:
                preferred.update(achieving(compiled, state, landmarks.landmarks(needed),
                                           applicable))
            queue_successors(frontier, stats, values, state, applicable, preferred)
        state = pop_new_state(compiled, frontier, parents)
        if state is None:
            return stats.result("unsolvable")
        if compiled.is_goal(state):
            plan = extract_plan(parents, state)
            return stats.result("solved", [original[id(op)] for op in plan])
        parent, _ = parents[state]
        reached[state] = landmarks.progress(reached[parent], state)
