"""Search one expansion at a time, for watching it happen (thesis 2.3).

The strategies of :mod:`.uninformed` and :mod:`.best_first` run to the end as fast as they
can and keep only what they need. To *see* a search, as :class:`~sgkit.widgets.SearchExplorer`
shows it, every node must stay inspectable between expansions: the frontier with each
node's ``g`` and ``h``, the closed list, and the search tree. :class:`SteppingSearch` keeps
all of that and advances by one expansion per :meth:`~SteppingSearch.step`.

The four textbook strategies differ in one thing only, the key that orders the frontier:

=========  ======================  =====================================================
strategy   frontier ordered by     goal tested when a node is
=========  ======================  =====================================================
``bfs``    depth (actions so far)  generated: nothing found later can be shallower
``ucs``    ``g``                   expanded: a cheaper path may still turn up
``astar``  ``g + h``, then ``h``   expanded, for the same reason
``gbfs``   ``h``                   generated: greedy search does not care about cost
=========  ======================  =====================================================

Ties are broken first-in first-out, and each choice above is the one the fast strategies
make, so a stepped search expands the same states in the same order as its fast twin and
returns the same plan: a slow, transparent copy, not a different algorithm. UCS and A*
move a node under a new parent when they find a cheaper path to it (the old queue entry
is left behind and skipped as stale), so the tree always shows each state's best known
path; BFS and GBFS never look at a state twice.

Enforced hill-climbing (``ehc``) is not a best-first search, so :class:`SteppingEHC` does
not copy it: it runs EHC's own generator,
:func:`~sgkit.search.hill_climbing.enforced_hill_climbing_steps`, one expansion per step,
and only records what each step reports in the same tree of :class:`Node` objects. The
tree then shows EHC's committed path (the current state's ancestors), the plateau search
in progress below the current state, and the branches of earlier plateau searches that
EHC abandoned when it jumped. :func:`make_stepper` builds the right one for a strategy.
"""

from __future__ import annotations

from dataclasses import dataclass
from heapq import heappop, heappush
from itertools import count
from math import inf
from typing import Iterator

from ..grounding.task import Operator, State, Task
from ..heuristics.base import Blind, GoalCount, Heuristic
from .common import SearchStats
from .hill_climbing import EHCStep, enforced_hill_climbing_steps
from .result import PlanResult

BEST_FIRST = ("bfs", "ucs", "astar", "gbfs")
STEPPABLE = (*BEST_FIRST, "ehc")
INFORMED = frozenset({"astar", "gbfs", "ehc"})
TEST_ON_GENERATION = frozenset({"bfs", "gbfs"})


@dataclass
class Node:
    """A state the search has reached, with its best known path (``parent``, ``op``).

    ``id`` numbers nodes in the order they were first generated, ``n0`` being the initial
    state. ``h`` is None for the uninformed strategies, which never compute it.
    """

    id: int
    state: State
    g: float
    depth: int
    h: float | None = None
    parent: int | None = None
    op: Operator | None = None

    @property
    def label(self) -> str:
        return f"n{self.id}"


class Stepper:
    """What every stepped search keeps and shows: the tree of :class:`Node` objects (by
    state, ``nodes``, and by id, ``by_id``), the ids expanded in order (``closed``), the
    goal once found, and ``status``: ``"running"`` until the search ends (``"solved"``,
    ``"unsolvable"`` or, for EHC, ``"failed"``). Subclasses define :meth:`step`,
    :meth:`frontier` and :meth:`priority`.
    """

    def __init__(self, task: Task, strategy: str, heuristic: Heuristic | None) -> None:
        self.task, self.strategy, self.heuristic = task, strategy, heuristic
        self.nodes: dict[State, Node] = {}
        self.by_id: list[Node] = []
        self.closed: list[int] = []          # ids of expanded nodes, in expansion order
        self.generated = 0
        self.goal: Node | None = None
        self.status = "running"

    # --- what the explorer shows --------------------------------------------------------

    @property
    def expanded(self) -> int:
        return len(self.closed)

    @property
    def done(self) -> bool:
        return self.status != "running"

    @property
    def current(self) -> Node | None:
        """The state a local search stands on; None for the best-first searches."""
        return None

    def edges(self) -> list[tuple[int, int, str]]:
        """The search tree as ``(parent id, child id, action)`` triples."""
        return [(n.parent, n.id, n.op.name) for n in self.by_id if n.parent is not None]

    def path(self, node: Node) -> list[Node]:
        """The nodes from the root to ``node`` along the tree."""
        nodes = [node]
        while nodes[-1].parent is not None:
            nodes.append(self.by_id[nodes[-1].parent])
        return nodes[::-1]

    @property
    def plan(self) -> list[Operator]:
        """The operators of the plan found (empty until the search is solved)."""
        if self.goal is None:
            return []
        return [n.op for n in self.path(self.goal)[1:]]

    def run(self, max_steps: int | None = None) -> int:
        """Step until the search ends or ``max_steps`` expansions; the expansions made."""
        steps = 0
        while (max_steps is None or steps < max_steps) and self.step() is not None:
            steps += 1
        return steps

    def __iter__(self) -> Iterator[Node]:
        """The expanded nodes, one per iteration, until the search ends."""
        while (node := self.step()) is not None:
            yield node

    def _new_node(self, state: State, h: float | None, parent: Node | None,
                  op: Operator | None) -> Node:
        g, depth = (0.0, 0) if parent is None else (parent.g + op.cost, parent.depth + 1)
        node = Node(len(self.by_id), state, g, depth, h,
                    None if parent is None else parent.id, op)
        self.nodes[state] = node
        self.by_id.append(node)
        return node

    def _finish(self, node: Node) -> None:
        self.goal, self.status = node, "solved"


def make_stepper(task: Task, strategy: str = "astar",
                 heuristic: Heuristic | None = None) -> Stepper:
    """The stepped search of ``strategy`` (one of :data:`STEPPABLE`) on ``task``."""
    if strategy == "ehc":
        return SteppingEHC(task, heuristic)
    return SteppingSearch(task, strategy, heuristic)


class SteppingSearch(Stepper):
    """One of the :data:`BEST_FIRST` strategies on ``task``, advanced by :meth:`step`.

    A* and GBFS use ``heuristic`` (by default the fast strategies' defaults: Blind for A*,
    which keeps it optimal, GoalCount for GBFS); BFS and UCS take none.
    """

    def __init__(self, task: Task, strategy: str = "astar",
                 heuristic: Heuristic | None = None) -> None:
        if strategy not in BEST_FIRST:
            raise ValueError(f"cannot step search strategy '{strategy}' best-first: choose "
                             f"one of {', '.join(BEST_FIRST)}")
        if heuristic is not None and strategy not in INFORMED:
            raise ValueError(f"search strategy '{strategy}' takes no heuristic")
        if strategy == "astar":
            heuristic = heuristic or Blind(task)
        elif strategy == "gbfs":
            heuristic = heuristic or GoalCount(task)
        super().__init__(task, strategy, heuristic)
        self._heap: list[tuple] = []
        self._tie = count()
        root = self._evaluated_node(task.init, None, None)
        if strategy in TEST_ON_GENERATION and task.is_goal(task.init):
            self._finish(root)
        elif root.h == inf:
            self.status = "unsolvable"
        else:
            self._push(root)

    def frontier(self) -> list[Node]:
        """The nodes waiting to be expanded, in the order they will be (stale entries,
        left behind by a cheaper path, are not shown)."""
        return [self.by_id[entry[-1]] for entry in sorted(self._heap) if self._live(entry)]

    def priority(self, node: Node) -> tuple[float, ...]:
        """The key ordering the frontier: see the table in the module docstring."""
        if self.strategy == "bfs":
            return (node.depth,)
        if self.strategy == "ucs":
            return (node.g,)
        if self.strategy == "astar":
            return (node.g + node.h, node.h)
        return (node.h,)

    # --- searching ------------------------------------------------------------------------

    def step(self) -> Node | None:
        """Expand one node and return it; None once the search has ended (then ``status``
        says how). UCS and A* recognise the goal when it comes off the frontier, which is
        the call that returns None without expanding anything."""
        while self.status == "running":
            if not self._heap:
                self.status = "unsolvable"
                break
            entry = heappop(self._heap)
            if not self._live(entry):
                continue
            node = self.by_id[entry[-1]]
            if self.strategy not in TEST_ON_GENERATION and self.task.is_goal(node.state):
                self._finish(node)
                break
            self._expand(node)
            return node
        return None

    def _expand(self, node: Node) -> None:
        self.closed.append(node.id)
        reopens = self.strategy in ("ucs", "astar")
        for op, state in self.task.successors(node.state):
            self.generated += 1
            g = node.g + op.cost
            known = self.nodes.get(state)
            if known is not None:
                if reopens and g < known.g and known.h != inf:
                    known.g, known.depth, known.parent, known.op = g, node.depth + 1, node.id, op
                    self._push(known)
                continue
            child = self._evaluated_node(state, node, op)
            if self.strategy in TEST_ON_GENERATION and self.task.is_goal(state):
                self._finish(child)
                return
            if child.h != inf:              # a dead end stays in the tree, never queued
                self._push(child)

    def _evaluated_node(self, state: State, parent: Node | None, op: Operator | None) -> Node:
        h = self.heuristic(state) if self.heuristic is not None else None
        return self._new_node(state, h, parent, op)

    def _push(self, node: Node) -> None:
        """Queue ``node``; the entry remembers its g, so that it can be told stale later."""
        heappush(self._heap, (*self.priority(node), next(self._tie), node.g, node.id))

    def _live(self, entry: tuple) -> bool:
        return entry[-2] == self.by_id[entry[-1]].g


class SteppingEHC(Stepper):
    """Enforced hill-climbing on ``task``, one expansion per :meth:`step`, by running
    :func:`~sgkit.search.hill_climbing.enforced_hill_climbing_steps` itself.

    Besides the tree, it shows where EHC stands: :attr:`current` (the state it has
    committed to), :attr:`plateau` (which breadth-first search is running, and whether it
    uses helpful actions only) and :attr:`jumps` (each ``(from, to)`` move to a better
    state). Each plateau search is a fresh breadth-first search, as in EHC, so a state met
    in two of them appears twice in the tree. ``result`` is EHC's own
    :class:`~sgkit.search.result.PlanResult` once it has ended.
    """

    def __init__(self, task: Task, heuristic: Heuristic | None = None) -> None:
        super().__init__(task, "ehc", heuristic or GoalCount(task))
        self.stats = SearchStats()
        self.jumps: list[tuple[Node, Node]] = []
        self.plateau: tuple[int, bool] | None = None     # (number, helpful actions only)
        self.result: PlanResult | None = None
        self._run = enforced_hill_climbing_steps(task, self.heuristic, stats=self.stats)
        self._current = self._new_node(task.init, None, None, None)
        self._plateau_nodes: dict[State, Node] = {}      # this plateau search's nodes
        self._queue: list[State] = []
        first = self._next()                               # evaluates the initial state
        if first is not None:
            self._current.h = first.value
            if first.value == inf:
                self._next()                                # EHC stops: a dead end

    @property
    def current(self) -> Node:
        return self._current

    def frontier(self) -> list[Node]:
        """The plateau search's queue, first in first out."""
        return [self._plateau_nodes[state] for state in self._queue]

    def priority(self, node: Node) -> tuple[float, ...]:
        """Breadth-first: the number of steps from the current state."""
        return (node.depth - self._current.depth,)

    def step(self) -> Node | None:
        """One expansion of EHC; None once it has ended (``status`` says how)."""
        if self.done or (event := self._next()) is None:
            return None
        if self.plateau is None or self.plateau[0] != event.plateau:
            self.plateau = (event.plateau, event.helpful_only)
            self._plateau_nodes = {self._current.state: self._current}
        node = self._plateau_nodes[event.expanded]
        self.closed.append(node.id)
        for op, state, h in event.children:
            self._plateau_nodes[state] = self._new_node(state, h, node, op)
        self._queue = [state for state, _ in event.frontier]
        if event.better is not None:
            better = self._plateau_nodes[event.better]
            self.jumps.append((self._current, better))
            self._current, self._queue = better, []
            if self.task.is_goal(better.state):
                self._next()                                # EHC ends without expanding
        self.generated = self.stats.generated
        return node

    def _next(self) -> EHCStep | None:
        """Advance EHC's generator; at its end, record its result and return None."""
        try:
            return next(self._run)
        except StopIteration as end:
            self.result = end.value
            self.generated = self.stats.generated
            if self.result.solved:
                self._finish(self._current)
            else:
                self.status = self.result.reason
            return None
