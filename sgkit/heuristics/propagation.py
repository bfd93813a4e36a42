"""The relaxed heuristics' inner loops: cost propagation and relaxed-plan extraction (thesis 2.3).

This module holds the two functions every relaxed heuristic spends its time in, written
once, as plain loops that read like the textbook: :func:`explore` (Dijkstra over facts with
per-action counters of unmet preconditions) and :func:`relaxed_plan_steps` (FF's walk back
from the goals through best supporters). It does not import numba. The same function objects
run in two *tiers* (:mod:`.relaxation` picks one):

* **plain Python**, on a :class:`RelaxedTask` of Python lists: no start-up cost, and list
  indexing is several times faster than numpy's scalar indexing, which is what these loops
  do; a student can step through them in a debugger;
* **compiled**, the same functions given to ``numba.njit`` (:mod:`.compiled`) and run on
  the numpy form of the same task (:meth:`RelaxedTask.as_arrays`), for large tasks and long
  searches.

The loops never build an array themselves: they copy the templates the task carries
(``relaxed.unreached.copy()``...), so a list task gives lists and an array task arrays, and
the code is identical in both tiers.
"""

from __future__ import annotations

from heapq import heappop, heappush
from typing import NamedTuple

from ..grounding.task import Task

NO_FACT = -1         # ``forbidden`` when no fact is forbidden
AXIOM = -1           # the operator of an axiom's relaxed action: it is no operator


class RelaxedTask(NamedTuple):
    """The relaxed task as flat integer sequences, the form the loops read.

    Relaxed actions are numbered 0..n-1. Facts are the task's, plus one more, *true*,
    numbered ``len(task.facts)``: the precondition of the actions without any, so that they
    fire like the others when it leaves the queue, where every search starts. Lists per
    action or per fact are stored one after the other, with a start index each (compressed
    sparse rows): the preconditions of action ``a`` are
    ``pre_facts[pre_start[a]:pre_start[a + 1]]``, and likewise ``add_facts`` (the facts it
    adds), ``users`` (per fact: the actions that have it as a precondition) and
    ``achievers`` (per fact: the actions adding it). The last eight fields are the initial
    values of the loops' working arrays; ``no_bucket`` is empty unless every action costs a
    whole number of at least 1, when :func:`explore` queues facts in buckets. Every field
    is a Python list (plain tier) or a numpy array (compiled tier).
    """

    pre_start: list
    pre_facts: list
    add_start: list
    add_facts: list
    user_start: list
    users: list
    achiever_start: list
    achievers: list
    cost: list           # float, per action
    operator: list       # per action: its index in task.operators, or AXIOM
    goal: list           # the goal facts, sorted
    pre_count: list      # per action: its number of preconditions (*true* counted)
    nothing_paid: list   # per action: 0.0
    no_level: list       # per action: 0
    unreached: list      # per fact: inf, the cost of a fact not reached
    zero_level: list     # per fact: 0
    no_supporter: list   # per fact: -1
    unset: list          # per fact: False
    no_bucket: list      # per bucket (one per cost 0, 1, ..., number of facts): -1

    @property
    def n_facts(self) -> int:
        """The task's facts, *true* not counted."""
        return len(self.user_start) - 2

    def preconditions(self, action: int) -> list[int]:
        """The task's facts ``action`` requires (*true* left out)."""
        pre = self.pre_facts[self.pre_start[action]:self.pre_start[action + 1]]
        return [int(fact) for fact in pre if fact != self.n_facts]

    def achievers_of(self, fact: int) -> list[int]:
        return [int(a) for a in
                self.achievers[self.achiever_start[fact]:self.achiever_start[fact + 1]]]

    def as_arrays(self) -> RelaxedTask:
        """The same task as numpy arrays, what the compiled loops take. (numpy is imported
        here, with the compiled tier: the plain tier runs without it.)"""
        import numpy as np

        kinds = {"cost": np.float64, "nothing_paid": np.float64, "unreached": np.float64,
                 "unset": np.bool_}
        return RelaxedTask(*(np.array(field, dtype=kinds.get(name, np.int64))
                             for name, field in zip(self._fields, self)))


def by_row(rows: list[list[int]]) -> tuple[list[int], list[int]]:
    """``(start, items)``: the lists ``rows`` stored one after the other."""
    start = [0]
    for row in rows:
        start.append(start[-1] + len(row))
    return start, [item for row in rows for item in row]


def relaxed_task(task: Task) -> RelaxedTask:
    """Build the relaxed actions of ``task`` (as lists): one per operator effect, one per
    axiom (``task.relaxed_operators``: the operators, then the axioms at cost 0).

    An operator's own adds come with its precondition, each conditional effect with the
    precondition and the effect's condition; effects that add nothing are left out. The
    actions of one operator are listed by decreasing number of preconditions: the order in
    which ties between them are broken, kept from sgkit's earlier numpy version.
    """
    true = len(task.facts)
    n_operators = len(task.operators)
    pres: list[list[int]] = []
    adds: list[list[int]] = []
    cost: list[float] = []
    operator: list[int] = []
    for index, op in enumerate(task.relaxed_operators):
        effects = [(op.pre, op.add)] + [(op.pre | e.pre, e.add) for e in op.conditional]
        for pre, add in sorted(effects, key=lambda effect: -len(effect[0])):
            if add:
                pres.append(sorted(pre) or [true])
                adds.append(sorted(add))
                cost.append(float(op.cost))
                operator.append(index if index < n_operators else AXIOM)
    n_facts = len(task.facts) + 1
    whole = all(c >= 1 and c == int(c) for c in cost)
    users: list[list[int]] = [[] for _ in range(n_facts)]
    achievers: list[list[int]] = [[] for _ in range(n_facts)]
    for action, (pre, add) in enumerate(zip(pres, adds)):
        for fact in pre:
            users[fact].append(action)
        for fact in add:
            achievers[fact].append(action)
    return RelaxedTask(*by_row(pres), *by_row(adds), *by_row(users), *by_row(achievers),
                       cost, operator, sorted(task.goal), [len(pre) for pre in pres],
                       [0.0] * len(pres), [0] * len(pres),
                       [float("inf")] * n_facts, [0] * n_facts, [-1] * n_facts,
                       [False] * n_facts, [-1] * (n_facts + 1 if whole else 0))


def explore(relaxed: RelaxedTask, state, goal, additive: bool, forbidden: int):
    """Every fact's relaxed cost from ``state``: h_add's (``additive``) or h_max's.

    Returns (cost, level, best supporter) per fact, *true* included: ``inf``, 0 and -1 for
    a fact not reached. Stops once every fact of ``goal`` has left the queue (the facts
    still queued then may lack their final cost). No action may add ``forbidden``
    (``NO_FACT``: none is forbidden), which is how landmarks are found.

    Facts leave a priority queue cheapest first, ordered by (cost, level), so a fact's cost
    is final when it leaves. When every action costs a whole number of at least 1 (unit
    costs, say), the queue is a *bucket queue* instead (Dial's): per cost, a doubly linked
    list of the facts offered that cost, emptied cheapest first, so that a push, a pop and
    moving a fact to a cheaper bucket cost a few array writes, where a heap pays a
    logarithm. Order within a bucket does not matter then: a fact's achievers cost at
    least 1, so every offer of cost ``c`` comes from a fact cheaper than ``c``, and all of
    them are made before bucket ``c`` is opened. Costs above the last bucket (h_add's sums
    may grow past the number of facts) go to the heap, which is emptied after the buckets. Each action accumulates what its preconditions cost as they
    leave, the sum (h_add) and the highest level; for h_max the dearest is simply the last
    to leave. It *fires* when its last precondition leaves the queue, and offers each fact
    it adds its cost and level (one more than its preconditions' highest). An offer that is
    cheaper, or as cheap but of lower level, replaces the fact's queue entry (the old entry
    stays and is skipped when popped); a tie in both keeps the achiever that comes first.
    No tie comes after a fact has left the queue: its achievers' preconditions have a
    lower (cost, level), so they left before.
    """
    users, user_start = relaxed.users, relaxed.user_start
    add_facts, add_start = relaxed.add_facts, relaxed.add_start
    action_cost = relaxed.cost
    n_facts = len(user_start) - 1                            # with the fact *true*, the last
    cost = relaxed.unreached.copy()
    level = relaxed.zero_level.copy()
    supporter = relaxed.no_supporter.copy()
    settled = relaxed.unset.copy()
    unmet = relaxed.pre_count.copy()                         # per action: preconditions left
    pre_cost = relaxed.nothing_paid.copy()                   # per action: their costs' sum
    pre_level = relaxed.no_level.copy()                      # per action: their top level
    goal_left = relaxed.unset.copy()
    for fact in goal:
        goal_left[fact] = True
    n_goals_left = len(goal)
    n_buckets = len(relaxed.no_bucket)                       # 0: the heap alone
    first = relaxed.no_bucket.copy()                         # per bucket: its first fact
    after = relaxed.no_supporter.copy()                      # per fact: the next in its bucket
    before = relaxed.no_supporter.copy()                     # ... and the one before it
    start = [fact for fact in state]
    start.append(n_facts - 1)                                # the state's facts and *true*
    queue = [(0.0, 0, fact) for fact in start if n_buckets == 0]   # (cost, level, fact)
    for fact in start:
        cost[fact] = 0.0
        if n_buckets > 0:                                    # into bucket 0
            after[fact], first[0] = first[0], fact
            if after[fact] >= 0:
                before[after[fact]] = fact
    bucket = 0                                               # the bucket being emptied
    while n_goals_left > 0:
        while bucket < n_buckets and first[bucket] < 0:
            bucket += 1                                      # the cheapest bucket not empty
        if bucket < n_buckets:
            fact = first[bucket]
            first[bucket] = after[fact]
            if after[fact] >= 0:
                before[after[fact]] = -1
        elif queue:
            fact = heappop(queue)[2]                         # the cheapest fact left
        else:
            break
        if settled[fact]:
            continue                                         # an older, dearer entry
        settled[fact] = True
        fact_cost, fact_level = cost[fact], level[fact]
        if goal_left[fact]:
            goal_left[fact] = False
            n_goals_left -= 1
        for i in range(user_start[fact], user_start[fact + 1]):
            action = users[i]
            pre_cost[action] += fact_cost
            if fact_level > pre_level[action]:
                pre_level[action] = fact_level
            left = unmet[action] - 1
            unmet[action] = left
            if left > 0:
                continue
            offer_cost = action_cost[action] + (pre_cost[action] if additive else fact_cost)
            offer_level = pre_level[action] + 1              # the action fires
            for j in range(add_start[action], add_start[action + 1]):
                added = add_facts[j]
                if added == forbidden:
                    continue
                known = cost[added]
                if offer_cost < known or (offer_cost == known and offer_level < level[added]):
                    cost[added], level[added] = offer_cost, offer_level
                    supporter[added] = action
                    if offer_cost >= n_buckets:                # the heap's, or past the buckets
                        heappush(queue, (offer_cost, offer_level, added))
                    elif offer_cost < known:                 # to a cheaper bucket
                        if known < n_buckets:                # out of its old one
                            if before[added] >= 0:
                                after[before[added]] = after[added]
                            else:
                                first[int(known)] = after[added]
                            if after[added] >= 0:
                                before[after[added]] = before[added]
                        put = int(offer_cost)
                        after[added], before[added], first[put] = first[put], -1, added
                        if after[added] >= 0:
                            before[after[added]] = added
                elif (offer_cost == known and offer_level == level[added]
                      and action < supporter[added]):
                    supporter[added] = action
    return cost, level, supporter


def relaxed_plan_steps(relaxed: RelaxedTask, level, supporter) -> list[tuple[int, int]]:
    """FF's relaxed plan: the best supporters of the goal facts, of their preconditions,
    and so on back to the state (whose facts have no supporter), each fact once.

    Returns (level, operator) per supporter, the level being that of its preconditions,
    one less than the fact's; an operator may appear once per level it is needed at.
    """
    opened = relaxed.unset.copy()
    steps = []
    open_facts = list(relaxed.goal)
    while open_facts:
        fact = open_facts.pop()
        if opened[fact]:
            continue
        opened[fact] = True
        action = supporter[fact]
        if action >= 0:
            steps.append((level[fact] - 1, relaxed.operator[action]))
            for i in range(relaxed.pre_start[action], relaxed.pre_start[action + 1]):
                open_facts.append(relaxed.pre_facts[i])
    return steps
