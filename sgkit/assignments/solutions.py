"""Model answers to the three assignments, written the way a student would write them.

These are deliberately *not* sgkit's library code: that is vectorised with numpy (h_add),
keeps statistics and budgets (the searches) or is a whole network (the GNN). A model answer
is the plain version of the same idea, and the checkers grade it, like any student's
answer, against the library. The tests fill these into the notebooks' stubs (a stub's
``raise NotImplementedError`` becomes a call to the function of the same qualified name
here) and run the notebooks top to bottom.
"""

from __future__ import annotations

import math
from collections import deque
from heapq import heappop, heappush
from itertools import count

import torch
from torch import nn
from torch.nn.functional import logsigmoid

from ..grounding.task import Operator, State, Task
from ..heuristics.base import Heuristic
from ..learning.models import mlp
from ..search.common import extract_plan


# --- Assignment 1: h_add ----------------------------------------------------------------------

def h_add(task: Task, state: State) -> float:
    """HSP's additive heuristic: the sum over the goal facts of their relaxed costs.

    Costs start at 0 for the facts of ``state``; every pass over the operators lowers the
    cost of what an operator adds to ``cost(op) + sum of its preconditions' costs``, until a
    pass changes nothing. A fact never given a cost is unreachable, even ignoring deletes.
    """
    cost = {fact: 0.0 for fact in state}
    changed = True
    while changed:
        changed = False
        for op in task.operators:
            if not all(fact in cost for fact in op.pre):
                continue
            reached = op.cost + sum(cost[fact] for fact in op.pre)
            for fact in op.add:
                if reached < cost.get(fact, math.inf):
                    cost[fact] = reached
                    changed = True
    return sum(cost.get(fact, math.inf) for fact in task.goal)


# --- Assignment 2: greedy best-first search and enforced hill-climbing -------------------------

def greedy_best_first(task: Task, h: Heuristic) -> list[Operator] | None:
    """Expand the frontier state of least h; test successors for the goal when generated."""
    if task.is_goal(task.init):
        return []
    h_init = h(task.init)
    if h_init == math.inf:
        return None
    parents = {task.init: None}
    tie = count()                       # equal h: first in, first out
    frontier = [(h_init, next(tie), task.init)]
    while frontier:
        _, _, state = heappop(frontier)
        for op, child in task.successors(state):
            if child in parents:
                continue
            parents[child] = (state, op)
            if task.is_goal(child):
                return extract_plan(parents, child)
            child_h = h(child)
            if child_h < math.inf:
                heappush(frontier, (child_h, next(tie), child))
    return None


def enforced_hill_climbing(task: Task, h: Heuristic) -> list[Operator] | None:
    """From the current state, search breadth-first for a strictly better one; jump there."""
    state, plan = task.init, []
    value = h(state)
    if value == math.inf:
        return None
    while not task.is_goal(state):
        step = better_state(task, h, state, value)
        if step is None:
            return None                 # nothing better is reachable: a dead end
        path, state, value = step
        plan += path
    return plan


def better_state(task: Task, h: Heuristic, start: State,
                 value: float) -> tuple[list[Operator], State, float] | None:
    """Breadth-first from ``start`` to the first goal or state with h below ``value``."""
    parents = {start: None}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        for op, child in task.successors(state):
            if child in parents:
                continue
            parents[child] = (state, op)
            if task.is_goal(child):
                return extract_plan(parents, child), child, 0.0
            child_h = h(child)
            if child_h < value:
                return extract_plan(parents, child), child, child_h
            if child_h < math.inf:
                queue.append(child)
    return None


# --- Assignment 3: a message-passing layer and PLOI's loss --------------------------------------

class MessagePassingLayer(nn.Module):
    """One step of PLOI's graph network: update every edge, then every node from its edges."""

    def __init__(self, hidden: int) -> None:
        super().__init__()
        self.update_edge = mlp(3 * hidden, hidden, hidden)    # [e, v_receiver, v_sender]
        self.update_node = mlp(2 * hidden, hidden, hidden)    # [v, mean of incoming e]

    def forward(self, v: torch.Tensor, e: torch.Tensor, senders: torch.Tensor,
                receivers: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        total = v.new_zeros(v.shape[0], e.shape[1]).index_add_(0, receivers, e)
        incoming = torch.bincount(receivers, minlength=v.shape[0]).clamp(min=1)
        v = self.update_node(torch.cat([v, total / incoming.unsqueeze(1)], dim=1))
        return v, e


def ploi_loss(logits: torch.Tensor, targets: torch.Tensor,
              positive_weight: float) -> torch.Tensor:
    """Weighted binary cross-entropy, averaged over objects; logsigmoid keeps it finite."""
    positive = positive_weight * targets * logsigmoid(logits)
    negative = (1 - positive_weight) * (1 - targets) * logsigmoid(-logits)
    return -(positive + negative).mean()
