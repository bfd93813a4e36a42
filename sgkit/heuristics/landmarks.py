"""Fact landmarks and the landmark-count heuristic h_LM (thesis 2.3; LAMA's heuristic).

A *landmark* is a fact that is true at some point of every plan (Hoffmann, Porteous &
Sebastia, "Ordered landmarks in planning", JAIR 2004). The goal facts are landmarks, and
so, in blocks world, is ``(holding b1)`` when ``(on b1 b2)`` is a goal and b1 is not held:
whatever the plan, it has to pick b1 up. Counting the landmarks a state still has to pass
through gives the heuristic of LAMA (Richter & Westphal, "The LAMA planner", JAIR 2010).

**Finding landmarks by backchaining** (the idea of Zhu & Givan's and of RHW's methods,
kept to its simplest sound form). Take a landmark q not true initially. In every plan,
the first time q becomes true, some operator adds it, and that operator was applicable in
a state where q had never been true. So it is among q's *first achievers*: the achievers
whose preconditions are reachable from the initial state, under the delete relaxation, by
operators that never add q. Whatever every first achiever requires must be true right
before q first becomes true: a fact in the precondition of *all* first achievers is
itself a landmark p, and p is *greedy-necessarily ordered* before q (p ->gn q). Starting
from the goals and repeating this for every new landmark finds the landmark graph. Each
step is one relaxed exploration run to the end with that one fact forbidden
(:meth:`~sgkit.heuristics.relaxation.Propagation.fact_costs`). Conditional effects count as
achievers with the effect's condition added to the precondition; negative preconditions are ignored
(which only makes the reachable set larger, so no false landmark can come of it).

**Counting along the path** (:class:`ReachedLandmarks`, what LAMA's search uses; Richter
& Westphal 2010, section 3.2). LAMA counts the landmarks not yet *reached* on the path
to a state: a landmark is reached once it is true and all its predecessors in the graph
were reached one step before. A reached landmark is counted again only if it is
*required again*: a goal that is false, or a false landmark greedy-necessarily ordered
before one not reached yet. The set needs the path, so the search keeps it per state
(:mod:`~sgkit.search.lama`).

**Counting from the state alone** (:class:`LandmarkCount`, the ``lmcount`` heuristic of
the other searches, which give a heuristic only the state). Acceptance is inferred from
the orderings instead: p ->gn q means p was true right before q first became true, on
every path from the initial state. So a landmark is *accepted* in a state if it, or any
landmark ordered after it (transitively), is true there. The value counts the landmarks
false in the state that are either not accepted, or still *required*: goals, and
greedy-necessary predecessors of a landmark that is not accepted (as LAMA does). This is
an honest approximation: a landmark that was true and lost, with nothing after it true
yet, is counted again, and one whose successor happens to be true is taken as reached.
At a goal state every landmark is accepted and the value is 0. Neither count is
admissible (a single action can reach several landmarks).

**Dead ends** (of :class:`LandmarkCount`) are recognised as the delete relaxation does:
``math.inf`` when some goal fact is relaxed-unreachable from the state. (An unreachable
non-goal landmark proves nothing from the state alone: it may already have served its
purpose.)

**Preferred operators**: the applicable operators that make a counted landmark true.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable

from ..grounding.task import Operator, State, Task
from .base import Heuristic
from .propagation import NO_FACT
from .relaxation import Propagation

if TYPE_CHECKING:
    import numpy as np


def relaxed_reachable(propagation: Propagation, state: State, forbidden: int = NO_FACT
                      ) -> np.ndarray:
    """Which facts are reachable from ``state`` ignoring deletes (and negative
    preconditions), when no action may add ``forbidden``: a boolean array by fact."""
    cost, _, _ = propagation.fact_costs(state, additive=False, forbidden=forbidden)
    return cost < math.inf


@dataclass
class LandmarkGraph:
    """Fact landmarks of a task and their greedy-necessary orderings.

    ``successors[p]`` are the landmarks q with p ->gn q: p is true right before q first
    becomes true, on every path from the initial state.
    """

    landmarks: frozenset[int]
    goal: frozenset[int]
    successors: dict[int, frozenset[int]]

    def predecessors(self) -> dict[int, set[int]]:
        result: dict[int, set[int]] = {p: set() for p in self.landmarks}
        for p, later in self.successors.items():
            for q in later:
                result[q].add(p)
        return result


def find_landmarks(task: Task, propagation: Propagation | None = None) -> LandmarkGraph:
    """Backchain from the goals through shared preconditions of first achievers."""
    propagation = propagation or Propagation(task)
    relaxed = propagation.lists
    goal = frozenset(task.goal)
    landmarks = set(goal)
    successors: dict[int, set[int]] = {p: set() for p in goal}
    todo = deque(sorted(goal - task.init))
    while todo:
        fact = todo.popleft()
        reachable = relaxed_reachable(propagation, task.init, forbidden=fact)
        first = [relaxed.preconditions(a) for a in relaxed.achievers_of(fact)]
        first = [set(pre) for pre in first if reachable[pre].all()]
        if not first:
            continue              # relaxed-unreachable: the task is unsolvable (h = inf)
        for p in sorted(set.intersection(*first)):
            successors.setdefault(p, set()).add(fact)
            if p not in landmarks:
                landmarks.add(p)
                if p not in task.init:
                    todo.append(p)
    return LandmarkGraph(frozenset(landmarks), goal,
                         {p: frozenset(q) for p, q in successors.items()})


def achieving(task: Task, state: State, needed: set[int], operators: Iterable[Operator]
              ) -> list[Operator]:
    """The ``operators`` (applicable in ``state``) that make a landmark of ``needed`` true:
    h_LM's preferred operators. The landmarks of ``needed`` are false in ``state``, so an
    operator makes one true exactly when it adds it (adds win over deletes),
    unconditionally or by an effect whose condition holds. A derived landmark is made true
    through the axioms, so with derived predicates the successor, closed under them, is
    what is compared."""
    if task.axioms:
        return [op for op in operators if not needed.isdisjoint(task.apply(op, state) - state)]
    return [op for op in operators
            if not needed.isdisjoint(op.add)
            or any(not needed.isdisjoint(effect.add) and effect.pre <= state
                   and state.isdisjoint(effect.neg_pre) for effect in op.conditional)]


class ReachedLandmarks:
    """LAMA's landmark count, path-dependent (Richter & Westphal 2010, section 3.2).

    LAMA does not infer from a state which landmarks were passed: it remembers. Each search
    node carries the set of landmarks *reached* on the path that created it, inherited along
    the transition from its parent ``s`` to ``s'``:

        reached(s') = reached(s) | {l true in s' : every predecessor of l is in reached(s)}

    and the initial state's are the landmarks true in it with no predecessor
    (``progress(NONE, init)``). A landmark reached stays reached when it is deleted again,
    unless it is *required again*: a goal false in ``s'``, or false in ``s'`` and
    greedy-necessarily ordered before a landmark not yet reached (it must be true right
    before that one first becomes true). h_LM counts the landmarks not reached plus those
    required again. Sets are Python ints, bit ``i`` standing for ``facts[i]``, so a node's
    set costs one small integer and the updates are a few bit operations per landmark.
    """

    NONE = 0

    def __init__(self, graph: LandmarkGraph) -> None:
        self.facts = sorted(graph.landmarks)
        bit = {fact: 1 << i for i, fact in enumerate(self.facts)}
        self.goal = sum(bit[fact] for fact in graph.goal)
        predecessors = graph.predecessors()
        self.predecessors = [sum(bit[p] for p in predecessors[fact]) for fact in self.facts]

    def true_in(self, state: State) -> int:
        """The landmarks true in ``state``."""
        return sum(1 << i for i, fact in enumerate(self.facts) if fact in state)

    def progress(self, reached: int, state: State) -> int:
        """The reached set of ``state``, entered from a parent whose set is ``reached``."""
        for i, fact in enumerate(self.facts):
            if fact in state and not self.predecessors[i] & ~reached:
                reached |= 1 << i
        return reached

    def needed(self, reached: int, state: State) -> int:
        """The landmarks h_LM counts in ``state``: not reached, or required again."""
        false = ~self.true_in(state)
        required = self.goal
        for i, predecessors in enumerate(self.predecessors):
            if not reached >> i & 1:
                required |= predecessors
        not_reached = ~reached & ((1 << len(self.facts)) - 1)
        return not_reached | (reached & false & required)

    def landmarks(self, bits: int) -> set[int]:
        """The facts of a set of landmarks."""
        return {fact for i, fact in enumerate(self.facts) if bits >> i & 1}


class LandmarkCount(Heuristic):
    """h_LM: the landmarks a state still has to reach (Richter & Westphal 2010), counted
    from the state alone (see the module docstring)."""

    name = "lmcount"

    def __init__(self, task: Task) -> None:
        super().__init__(task)
        self.propagation = Propagation(task)
        self.graph = find_landmarks(task, self.propagation)
        self._predecessors = self.graph.predecessors()

    def accepted(self, state: State) -> set[int]:
        """The landmarks true in ``state`` or ordered (transitively) before one that is."""
        result = set(self.graph.landmarks & state)
        todo = list(result)
        while todo:
            for p in self._predecessors[todo.pop()]:
                if p not in result:
                    result.add(p)
                    todo.append(p)
        return result

    def needed(self, state: State) -> set[int]:
        """The landmarks counted in ``state``: false, and not accepted or required again."""
        accepted = self.accepted(state)
        successors = self.graph.successors
        return {p for p in self.graph.landmarks - state
                if p not in accepted or p in self.graph.goal
                or not successors[p] <= accepted}

    def __call__(self, state: State) -> float:
        needed = self._needed_unless_dead_end(state)
        return math.inf if needed is None else float(len(needed))

    def evaluate(self, state: State) -> tuple[float, list[Operator]]:
        """h_LM and the applicable operators that make a counted landmark true."""
        needed = self._needed_unless_dead_end(state)
        if needed is None:
            return math.inf, []
        applicable = self.task.applicable(state)
        return float(len(needed)), achieving(self.task, state, needed, applicable)

    def _needed_unless_dead_end(self, state: State) -> set[int] | None:
        cost, _, _ = self.propagation.explore(state, additive=False)
        if not self.propagation.reaches_goal(cost):
            return None
        return self.needed(state)
