"""The context-enhanced additive heuristic h_CEA (thesis 2.3; the FD-CEA baseline of 3.1.2).

Helmert & Geffner, "Unifying the causal graph and additive heuristics" (ICAPS 2008), the
heuristic of the thesis' FD-CEA planner (its ref. [108]), which trades plan length for
planning time in the SGPlan benchmark (thesis 4.1).

**Variables, not facts.** h_add (:mod:`.relaxation`) prices every fact on its own, as if
the rest of the world did not matter. h_CEA works on the finite-domain view of the task
(:func:`sgkit.grounding.mutexes.finite_domain`): a block is not a bag of facts
``(on b1 b2)``, ``(holding b1)``, ... but a *variable* with one value at a time, and an
operator is a set of *transitions*, each moving one variable from one value to another
under *conditions* on other variables. A variable's transitions form its *domain transition
graph* (DTG); the variables its conditions mention are its *context*.

**Costs in context.** h_CEA prices "variable x goes from value v to value w": a shortest
path in x's DTG from v to w, where taking a transition costs its operator's cost plus the
cost of each of its conditions y = d, priced recursively as "y goes from its current value
to d". The *current* value is what makes the heuristic context-enhanced: every DTG node
remembers the state of x's context variables along the cheapest path that reached it (the
values the transitions on that path required or set), so a transition's conditions are
priced from where the path left them, not from the evaluated state as h_add does. Having
just unstacked b1 from b2, the hand is known to hold b1 and b2 to be clear. The recursive
queries "y from c to d" are answered in *local problems*, one per (variable, start value),
whose other context variables start, as an approximation, at their values in the evaluated
state; h(s) is the sum of the goal values' costs from the state's values. When every
variable is binary, each DTG path has a single step, the context never changes and h_CEA
is h_add; it differs where a variable passes through several values, each step's side
effects setting the context of the next. Like h_add, it is not admissible.

**Computing it.** All local problems share one priority queue, a Dijkstra over DTG nodes
of all problems at once. A local problem started on behalf of a node of priority p gets
*base priority* p, and its nodes are queued at base + cost. A transition whose condition
lies in another local problem waits on that node; when the node is settled (popped), the
waiting transition adds its cost, and once all its conditions are settled it offers its
target a cost. Priorities only grow, so each node's cost is final when it is popped, and
the evaluation stops as soon as the last goal value is settled: only the part of the DTGs
cheaper than the goal is ever explored, and local problems are built lazily. Two details
keep it fast: the DTGs are precomputed once per task as small records of integers
(:class:`TransitionGraphs`), and a transition that cannot beat the cost its target already
has is skipped before its conditions are looked up (transitions are sorted cheapest and
least conditional first, so the obvious way in usually comes first).

**Choices for features beyond STRIPS.**

* *Negative preconditions and goals* use the *none of these* value: ``finite_domain`` gives
  each fact that must be false its own binary variable, so "not f" is the condition
  "var(f) = none", reached by the operators deleting f. Unlike the delete relaxation,
  h_CEA therefore sees that such facts must be made false.
* *Conditional effects* give one set of transitions per effect, with the operator's
  precondition plus the effect's condition as conditions (and as side effects the
  operator's unconditional effects plus the effect's own).
* *Disjunctive goals* need nothing special: their ``is_goal_test`` pseudo-operators are
  zero-cost transitions of the ``(goal-reached)`` variable.
* *Derived facts* have binary variables; each axiom is a zero-cost transition to its head
  (``Task.relaxed_operators``), and a condition that a derived fact be false is dropped, as
  the relaxed heuristics drop it: no operator ever makes a derived fact false directly.

**Dead ends.** h = ``math.inf`` when the goal is never settled. Every fact h_CEA reaches
is reachable under the delete relaxation, so a state whose goal is relaxed-unreachable
always gets ``inf``. That ``inf`` only ever marks real dead ends is not guaranteed by the
theory (contexts are an approximation); the tests check it on every reachable state of
small tasks, including ones with negative preconditions, where h_CEA finds dead ends
that the delete relaxation misses.

**Preferred operators** (Fast Downward's, for lazy greedy search): follow the cheapest
support of each unsatisfied goal value back to its first transition. If that transition's
conditions all hold in the state, its operator is applicable and preferred; otherwise the
same is done for each of its conditions not holding, in their own local problems.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from heapq import heappop, heappush
from itertools import count
from typing import TYPE_CHECKING, Iterator

from ..grounding.task import Operator, State, Task
from .base import Heuristic

if TYPE_CHECKING:        # imported where used: it needs numpy (see h_CEA's __init__)
    from ..grounding.mutexes import FiniteDomainTask

Assignment = tuple[int, int]    # (variable, value), or (context slot, value) in a transition
# A DTG edge before slots are numbered: (operator, source, target, conditions, side effects).
_Edge = tuple[int, "int | None", int, dict[int, int], dict[int, int]]


@dataclass(frozen=True, slots=True)
class Transition:
    """A DTG edge of one variable: ``operator`` moves it from ``source`` to ``target``.

    ``conditions`` and ``effects`` are (slot, value) pairs over the variable's context
    variables (slot i is ``TransitionGraphs.context[variable][i]``): what the operator
    requires of them, and the side effects it has on them.
    """

    operator: int
    source: int | None          # None: the operator does not care about the old value
    target: int
    cost: float
    conditions: tuple[Assignment, ...]
    effects: tuple[Assignment, ...]


class TransitionGraphs:
    """The domain transition graphs of a finite-domain task, as precomputed tuples.

    ``outgoing[v][d]`` lists the transitions leaving value d of variable v (those with
    ``source is None`` are listed under every value but their own target);
    ``context[v]`` lists the variables v's transition conditions mention.
    ``goal`` is the goal as (variable, value) pairs.
    """

    def __init__(self, fdr: FiniteDomainTask) -> None:
        self.fdr = fdr
        task = fdr.task
        self.goal = tuple(sorted({self._fact(f) for f in task.goal} |
                                 {self._none(f) for f in task.goal_neg - task.derived}))
        edges: list[list[_Edge]] = [[] for _ in fdr.variables]
        operators = task.relaxed_operators
        for index, op in enumerate(operators):
            for variable, edge in self._edges(index, op):
                edges[variable].append(edge)
        self.context: list[tuple[int, ...]] = []
        self.outgoing: list[list[list[Transition]]] = []
        for variable, variable_edges in enumerate(edges):
            context = tuple(sorted({v for edge in variable_edges for v in edge[3]}))
            slot = {v: i for i, v in enumerate(context)}
            outgoing: list[list[Transition]] = [[] for _ in range(fdr.none(variable) + 1)]
            for index, source, target, conditions, effects in variable_edges:
                transition = Transition(
                    index, source, target, operators[index].cost,
                    tuple((slot[v], d) for v, d in sorted(conditions.items())),
                    tuple((slot[v], d) for v, d in sorted(effects.items()) if v in slot))
                sources = range(len(outgoing)) if source is None else (source,)
                for value in sources:
                    if value != target:
                        outgoing[value].append(transition)
            for transitions in outgoing:     # cheap and unconditional first: see _Evaluation.run
                transitions.sort(key=lambda t: (t.cost, len(t.conditions)))
            self.context.append(context)
            self.outgoing.append(outgoing)

    def _edges(self, index: int, op: Operator) -> Iterator[tuple[int, _Edge]]:
        """The DTG edges of operator number ``index``, as (variable, edge) pairs.

        One group of edges for the unconditional effects, one more per conditional effect,
        whose edges also require the effect's condition and whose side effects include
        the unconditional ones.
        """
        unconditional = self._changes(op.add, op.delete)
        groups = [(op.pre, op.neg_pre, unconditional, unconditional)]
        for effect in op.conditional:
            own = self._changes(effect.add, effect.delete)
            groups.append((op.pre | effect.pre, op.neg_pre | effect.neg_pre, own,
                           {**unconditional, **own}))
        for pre, neg_pre, changes, side_changes in groups:
            conditions = self._conditions(pre, neg_pre)
            if conditions is None:
                continue                             # contradictory: never applicable
            # A delete empties a variable only if the precondition says it held the fact.
            side_effects = {v: target for v, (source, target) in side_changes.items()
                            if source is None or conditions.get(v) == source}
            for variable, (source, target) in changes.items():
                if source is not None and conditions.get(variable, source) != source:
                    continue                         # deletes a value it cannot hold then
                source = conditions.get(variable, source)
                if source != target:
                    yield variable, (index, source, target,
                                     {v: d for v, d in conditions.items() if v != variable},
                                     {v: d for v, d in side_effects.items() if v != variable})

    def _fact(self, fact: int) -> Assignment:
        return self.fdr.variable_of[fact], self.fdr.value_of[fact]

    def _none(self, fact: int) -> Assignment:
        """The condition "``fact`` is false": its (binary, see the module) variable is *none*."""
        variable = self.fdr.variable_of[fact]
        return variable, self.fdr.none(variable)

    def _conditions(self, pre: frozenset[int], neg_pre: frozenset[int]) -> dict[int, int] | None:
        """The precondition as variable -> value ("not f": f's variable is *none*), or None
        when it asks two values of one variable."""
        wanted = [self._fact(f) for f in pre] + [self._none(f)
                                                 for f in neg_pre - self.fdr.task.derived]
        conditions = dict(wanted)
        return conditions if len(conditions) == len(set(wanted)) else None

    def _changes(self, add: frozenset[int], delete: frozenset[int]
                 ) -> dict[int, tuple[int | None, int]]:
        """What an effect does to each variable: variable -> (source, target).

        An added fact sets its variable from any value (source None). A deleted fact empties
        its variable to *none*, but only if the variable held that fact (the source) and
        nothing of the same variable is added: adds win over deletes, as in
        ``Operator.apply``.
        """
        changes: dict[int, tuple[int | None, int]] = {}
        for fact in delete - add:
            variable, value = self._fact(fact)
            changes[variable] = (value, self.fdr.none(variable))
        for fact in add:
            variable, value = self._fact(fact)
            changes[variable] = (None, value)
        return changes


class _LocalProblem:
    """The cheapest ways for one variable to go from ``start`` to each of its values.

    Per value: ``cost`` (inf until reached), ``settled`` (cost final), ``context`` (the
    context variables' values along the cheapest path, see :meth:`context_of`), ``parent``
    (the transition and source value that reached it) and the transitions ``waiting`` for
    it to be settled, because one of their conditions asks for it.
    """

    __slots__ = ("variable", "start", "base", "cost", "settled", "context", "parent", "waiting")

    def __init__(self, variable: int, start: int, base: float, size: int,
                 context: list[int]) -> None:
        self.variable, self.start, self.base = variable, start, base
        self.cost = [math.inf] * size
        self.cost[start] = 0.0
        self.settled = [False] * size
        self.context: list[list[int] | None] = [None] * size
        self.context[start] = context
        self.parent: list[tuple[Transition, int] | None] = [None] * size
        self.waiting: dict[int, list[_Pending]] = {}

    def first_transition(self, value: int) -> Transition:
        """The transition leaving the start on the cheapest path to (reached) ``value``."""
        transition, source = self.parent[value]
        while source != self.start:
            transition, source = self.parent[source]
        return transition

    def context_of(self, value: int) -> list[int]:
        """The context of a settled node: its parent's, updated by the transition taken.

        Computed when first needed (most nodes never need theirs), down the path from the
        nearest node that has one."""
        path = []
        while self.context[value] is None:
            path.append(value)
            value = self.parent[value][1]
        context = self.context[value]
        for node in reversed(path):
            transition = self.parent[node][0]
            context = context[:]
            for slot, wanted in transition.conditions:
                context[slot] = wanted
            for slot, wanted in transition.effects:
                context[slot] = wanted
            self.context[node] = context
        return context


class _Pending:
    """A transition taken from a settled node, summing its conditions' costs as they settle.

    ``problem`` is None for the goal, the pseudo-transition whose conditions are the goal.
    """

    __slots__ = ("problem", "source", "transition", "cost", "unsettled")

    def __init__(self, problem: _LocalProblem | None, source: int,
                 transition: Transition | None, cost: float) -> None:
        self.problem, self.source, self.transition = problem, source, transition
        self.cost = cost
        self.unsettled = 0


class _Evaluation:
    """One computation of h_CEA for the state ``values`` (one value per variable).

    ``problems`` holds the local problems started so far, by (variable, start value);
    ``queue`` holds (priority, tie, problem, value) for all of them.
    """

    def __init__(self, graphs: TransitionGraphs, values: tuple[int, ...]) -> None:
        self.graphs, self.values = graphs, values
        self.problems: dict[Assignment, _LocalProblem] = {}
        self.queue: list[tuple[float, int, _LocalProblem, int]] = []
        self.tie = count()

    def run(self) -> float:
        """The cost of the goal: settle nodes cheapest first until all goal values are."""
        goal = _Pending(None, 0, None, 0.0)
        for variable, value in self.graphs.goal:
            if self.values[variable] != value:
                self.ask(goal, variable, self.values[variable], value, 0.0)
        if goal.unsettled == 0:
            return goal.cost
        outgoing, contexts = self.graphs.outgoing, self.graphs.context
        queue = self.queue
        while queue:
            priority, _, problem, value = heappop(queue)
            if problem.settled[value] or problem.base + problem.cost[value] < priority:
                continue                             # stale entry
            problem.settled[value] = True
            cost = problem.cost[value]
            for pending in problem.waiting.pop(value, ()):
                pending.cost += cost
                pending.unsettled -= 1
                if pending.unsettled == 0:
                    if pending.problem is None:
                        return pending.cost
                    self.offer(pending)
            context = None
            for transition in outgoing[problem.variable][value]:
                at_least = cost + transition.cost
                if problem.cost[transition.target] <= at_least:
                    continue                         # cannot beat what the target has
                if context is None:
                    context = problem.context_of(value)
                pending = _Pending(problem, value, transition, at_least)
                for slot, wanted in transition.conditions:
                    if context[slot] != wanted:
                        self.ask(pending, contexts[problem.variable][slot], context[slot],
                                 wanted, priority)
                if pending.unsettled == 0:
                    self.offer(pending)
        return math.inf

    def ask(self, pending: _Pending, variable: int, start: int, value: int,
            priority: float) -> None:
        """Make ``pending`` depend on the cost of ``variable`` going from ``start`` to
        ``value``, starting that local problem (at base ``priority``) if it is new."""
        problem = self.problems.get((variable, start))
        if problem is None:
            context = [self.values[v] for v in self.graphs.context[variable]]
            problem = _LocalProblem(variable, start, priority,
                                    len(self.graphs.outgoing[variable]), context)
            self.problems[variable, start] = problem
            heappush(self.queue, (priority, next(self.tie), problem, start))
        if problem.settled[value]:
            pending.cost += problem.cost[value]
        else:
            pending.unsettled += 1
            problem.waiting.setdefault(value, []).append(pending)

    def offer(self, pending: _Pending) -> None:
        """A transition with all conditions priced: maybe a cheaper way to its target."""
        problem, target = pending.problem, pending.transition.target
        if pending.cost < problem.cost[target] and not problem.settled[target]:
            problem.cost[target] = pending.cost
            problem.parent[target] = (pending.transition, pending.source)
            heappush(self.queue, (problem.base + pending.cost, next(self.tie), problem, target))

    def preferred(self) -> list[int]:
        """The operators (indices) whose transitions start the supports of the goal values
        not yet true, found by following cheapest paths back from the goal (after run)."""
        values, contexts = self.values, self.graphs.context
        todo = [(v, d) for v, d in self.graphs.goal if values[v] != d]
        seen: set[Assignment] = set()
        chosen: dict[int, None] = {}
        while todo:
            variable, value = todo.pop()
            if (variable, value) in seen:
                continue
            seen.add((variable, value))
            first = self.problems[variable, values[variable]].first_transition(value)
            unmet = [(contexts[variable][slot], wanted) for slot, wanted in first.conditions
                     if values[contexts[variable][slot]] != wanted]
            if not unmet:
                chosen.setdefault(first.operator)
            todo += unmet
        return list(chosen)


class ContextEnhancedAdditive(Heuristic):
    """h_CEA (Helmert & Geffner 2008) with Fast Downward-style preferred operators."""

    name = "cea"

    def __init__(self, task: Task) -> None:
        # Imported here: the mutex groups are found with numpy, which plans that do not
        # use h_CEA need not import (0.1 s of a small problem's start-up).
        from ..grounding.mutexes import finite_domain

        super().__init__(task)
        self.fdr = finite_domain(task)
        self.graphs = TransitionGraphs(self.fdr)

    def __call__(self, state: State) -> float:
        return _Evaluation(self.graphs, self.fdr.values(state)).run()

    def evaluate(self, state: State) -> tuple[float, list[Operator]]:
        """h_CEA and the preferred operators: those starting the supports of the goal."""
        evaluation = _Evaluation(self.graphs, self.fdr.values(state))
        h = evaluation.run()
        if h == math.inf:
            return h, []
        operators = self.task.operators           # axioms (higher indices) are not preferred
        return h, [operators[index] for index in evaluation.preferred()
                   if index < len(operators)]
