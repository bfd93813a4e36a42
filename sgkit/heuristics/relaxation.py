"""The delete relaxation: h_max, h_add (HSP) and h_FF (FF) with helpful actions (thesis 2.3).

**The relaxation.** Pretend that operators never delete anything. Then a fact, once true,
stays true, the set of true facts only grows, and no action ever hurts another: the
*relaxed task* is easy to reason about. Its cheapest plan, h+, never costs more than a real
plan (every real plan is also a relaxed plan), so h+ is an admissible estimate, but finding
it is NP-hard. The three heuristics here approximate h+ cheaply. Negative preconditions
and negative goals are dropped as well, and an operator with conditional effects becomes
one *pseudo-action* per effect, whose preconditions are the operator's plus the effect's
condition (Fast Downward's treatment). Pseudo-operators of disjunctive goals are ordinary
zero-cost actions, and so are axioms (derived predicates): ``pre -> {head}`` at cost 0,
their negative conditions dropped (``Task.relaxed_operators``).

**h_max and h_add** (Bonet & Geffner, "Planning as heuristic search", AIJ 2001; the HSP
heuristic of thesis ref. [19]) give every fact ``p`` a cost ``c(p)``: 0 if ``p`` is true in
the state, otherwise the cheapest way to add it,

    c(p) = min over actions a adding p of  cost(a) + C(pre(a)),

where the cost ``C`` of a set of facts is its **max** (h_max) or its **sum** (h_add), and
h(state) = C(goal). h_max is admissible: any plan must at some point achieve its most
expensive goal, and at that point it has paid at least for that goal's most expensive
precondition chain, so C never exceeds h+ <= h*. h_add pretends that the facts of a set
must be achieved independently; when two goals share a subgoal (both need the hand empty,
say) it pays for the subgoal twice. So it can overestimate, which makes it inadmissible,
but it sees every goal, not just the hardest one, and guides greedy search much better.

**h_FF** (Hoffmann & Nebel, "The FF planning system", JAIR 2001; thesis ref. [20]) repairs
the double counting by building an actual relaxed plan: starting from the goals, choose
for each open fact its *best supporter* (the achiever of least h_add cost), add it to the
plan and open its preconditions. Each action enters the plan once however many facts it
serves, so the value, the plan's cost, is that of a real relaxed plan: h_max <= h+ <= h_FF
<= h_add. The relaxed plan also names the *helpful actions* (Fast Downward's preferred
operators): the plan's operators applicable right now, the moves that make progress.

**Computing the costs** (:func:`~sgkit.heuristics.propagation.explore`) is Dijkstra's
shortest-path algorithm on facts, generalised to actions with several preconditions (Knuth
1977; what HSP, FF and Fast Downward do): facts leave a priority queue cheapest first, so a
fact's cost is final when it leaves; each action counts its preconditions not yet reached,
and when the count drops to zero the action *fires* and offers each fact it adds the cost
``cost(a) + C(pre(a))``. Every action fires at most once, so one evaluation is linear in
the size of the task (plus the queue), and it stops as soon as the last goal fact leaves the
queue. A fact's *level* is the depth of its cheapest support (the layer of the relaxed
planning graph, :func:`relaxed_planning_graph`, by which it is reached at its cost); the
queue orders facts by (cost, level), and h_FF's best supporter is the cheapest achiever of
lowest level, the first in operator order among those. Its preconditions have a lower level
than the fact itself, which keeps relaxed plans free of cycles even through zero-cost
actions, and lets the plan be listed level by level.

**Two tiers, one code** (:class:`Propagation`). The loops of :mod:`.propagation` run as
plain Python on lists while a search is short, because importing numba and loading its
cached machine code costs about a second of CPU, more than a small problem's whole search.
Once a heuristic has spent ``COMPILE_AFTER`` seconds of CPU in them (CPU, not the wall
clock, so that a busy machine does not change the tier), or at once if the task has
more than ``COMPILE_LARGER_THAN`` relaxed actions, the same functions run compiled by numba
(:mod:`.compiled`) on arrays: the values are identical, only the speed changes. The
environment variable ``SGKIT_JIT`` forces a tier: ``0`` plain Python only (numba never
imported), ``1`` compiled from the first call. (``NUMBA_DISABLE_JIT=1``, numba's own switch,
makes the compiled tier run the same functions uncompiled on arrays.)
"""

from __future__ import annotations

import math
import os
from time import process_time
from typing import TYPE_CHECKING

from ..grounding.task import Operator, State, Task
from . import propagation
from .base import Heuristic
from .propagation import AXIOM, NO_FACT, relaxed_task

if TYPE_CHECKING:
    import numpy as np

JIT = os.environ.get("SGKIT_JIT", "")    # "0": plain Python, "1": compiled, else tiered
# CPU seconds in the plain loops before compiling: about what switching costs (importing
# numba and the first compiled call: 0.73-0.89 s, benchmarks/tier_switch.md).
# Waiting as long as the switch costs is never worse than twice the best choice made
# knowing the future (the ski-rental argument); 0.3 s, used before, let many short
# searches (a PLOI step, say) pay the switch for a few hundred milliseconds of loops.
COMPILE_AFTER = 0.8
COMPILE_LARGER_THAN = 20_000             # relaxed actions: compile from the start


def relaxed_effect(op: Operator, facts: set[int] | frozenset[int]) -> frozenset[int]:
    """What ``op`` adds when applied, ignoring deletes, where ``facts`` are true."""
    added = set(op.add)
    for effect in op.conditional:
        if effect.pre <= facts:
            added |= effect.add
    return frozenset(added)


def relaxed_planning_graph(task: Task, state: State) -> list[tuple[set[int], list[Operator]]]:
    """The relaxed planning graph from ``state``, layer by layer, for showing on small tasks.

    Layer k is (the facts first reached at layer k, the operators first applicable at layer
    k): layer 0 holds the state's facts, and the facts of layer k+1 are those the operators
    applicable so far add for the first time. The graph stops growing when a layer brings
    no new fact; a goal fact never reached is unreachable even with deletes ignored.
    Unit-cost h_max is the index of the first layer by which all goal facts are reached.
    """
    reached = set(state)
    new_facts = set(state)
    waiting = list(task.relaxed_operators)
    applicable: list[Operator] = []
    layers = []
    while True:
        first_applicable = [op for op in waiting if op.pre <= reached]
        waiting = [op for op in waiting if not op.pre <= reached]
        applicable += first_applicable
        layers.append((new_facts, first_applicable))
        added = set().union(*(relaxed_effect(op, reached) for op in applicable))
        new_facts = added - reached
        if not new_facts:
            return layers
        reached |= new_facts


class Propagation:
    """A task's relaxed actions and the tier of loops that explores them (see above).

    ``lists`` is the task as Python lists, kept for reading (landmarks walk its achievers);
    ``relaxed`` is the form the current tier runs on, the lists or their arrays.
    """

    def __init__(self, task: Task) -> None:
        self.lists = relaxed_task(task)
        self.goal: list[int] = self.lists.goal
        self.relaxed, self.loops = self.lists, propagation
        self.every_fact: range | np.ndarray = range(self.lists.n_facts)
        self.spent = 0.0
        large = len(self.lists.cost) > COMPILE_LARGER_THAN
        if JIT == "1" or (JIT != "0" and large):
            self.compile()

    @property
    def compiled(self) -> bool:
        return self.loops is not propagation

    def compile(self) -> None:
        """Switch to the compiled tier (importing numpy and numba, once per process)."""
        from . import compiled
        self.relaxed, self.loops = self.lists.as_arrays(), compiled
        self.every_fact = compiled.every_fact(self.lists.n_facts)

    def explore(self, state: State, additive: bool, forbidden: int = NO_FACT,
                to_end: bool = False) -> tuple:
        """(cost, level, supporter) per fact from ``state`` (lists or arrays, *true*
        last), until the goal facts (``to_end``: all facts) have their costs."""
        if not self.compiled and self.spent > COMPILE_AFTER and JIT != "0":
            self.compile()
        goal = self.every_fact if to_end else self.relaxed.goal
        if self.compiled:
            return self.loops.explore(self.relaxed, self.loops.state_array(state), goal,
                                      additive, forbidden)
        start = process_time()
        result = propagation.explore(self.relaxed, state, goal, additive, forbidden)
        self.spent += process_time() - start
        return result

    def plan_steps(self, level, supporter) -> list[tuple[int, int]]:
        """(level, operator) of each best supporter on h_FF's relaxed plan."""
        return self.loops.relaxed_plan_steps(self.relaxed, level, supporter)

    def reaches_goal(self, cost) -> bool:
        return all(cost[fact] < math.inf for fact in self.goal)

    def fact_costs(self, state: State, additive: bool,
                   forbidden: int = NO_FACT) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(cost, level, best supporter) arrays of every fact of the task, *true* left out,
        with the exploration run to the end rather than stopped at the goal."""
        import numpy as np          # only landmarks ask for this, and LAMA needs numpy anyway

        cost, level, supporter = self.explore(state, additive, forbidden, to_end=True)
        return (np.asarray(cost, dtype=np.float64)[:-1], np.asarray(level)[:-1],
                np.asarray(supporter)[:-1])


class Relaxation(Heuristic):
    """What h_max, h_add and h_FF share: the relaxed task and its propagation."""

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.propagation = Propagation(task)


class HMax(Relaxation):
    """h_max: the cost of the most expensive goal fact (Bonet & Geffner 2001). Admissible."""

    name = "max"
    admissible = True

    def __call__(self, state: State) -> float:
        cost, _, _ = self.propagation.explore(state, additive=False)
        return float(max((cost[fact] for fact in self.propagation.goal), default=0.0))


class HAdd(Relaxation):
    """h_add: the sum of the goal facts' costs, HSP's heuristic (Bonet & Geffner 2001)."""

    name = "add"

    def __call__(self, state: State) -> float:
        cost, _, _ = self.propagation.explore(state, additive=True)
        return float(sum(cost[fact] for fact in self.propagation.goal))


class HFF(Relaxation):
    """h_FF: the cost of a relaxed plan, with its helpful actions (Hoffmann & Nebel 2001)."""

    name = "ff"

    def plan_and_cost(self, state: State) -> tuple[list[Operator], float]:
        """The relaxed plan in a valid order, and its cost (``([], inf)``: unreachable).

        The plan lists operators by level (that of the facts they support, less one), so
        each one comes after the supporters of its preconditions. An operator whose
        conditional effects are needed at different levels is listed once per level; its
        cost, like every operator's, counts once. Axioms cost nothing and are not listed.
        """
        cost, level, supporter = self.propagation.explore(state, additive=True)
        if not self.propagation.reaches_goal(cost):
            return [], math.inf
        steps = sorted(set(self.propagation.plan_steps(level, supporter)))
        operators = self.task.operators
        plan = [operators[index] for _, index in steps if index != AXIOM]
        return plan, float(sum(operators[index].cost for index in {i for _, i in steps}
                               if index != AXIOM))

    def relaxed_plan(self, state: State) -> list[Operator]:
        """The relaxed plan h_FF counts: applied in order, ignoring deletes, it reaches the
        goal from ``state`` (empty if the goal is unreachable or already true)."""
        return self.plan_and_cost(state)[0]

    def __call__(self, state: State) -> float:
        return self.plan_and_cost(state)[1]

    def evaluate(self, state: State) -> tuple[float, list[Operator]]:
        """h_FF and the helpful actions: the relaxed plan's operators applicable in ``state``,
        in plan order."""
        plan, value = self.plan_and_cost(state)
        return value, list(dict.fromkeys(op for op in plan if op.applicable(state)))
