"""The open list of greedy search with preferred operators: two queues, taken in turn.

FF's *helpful actions* (Hoffmann & Nebel 2001) and Fast Downward's *preferred operators*
(Helmert 2006, section 5.3) are operators a heuristic singles out as probably useful,
e.g. those starting its relaxed plan. Pruning all the others makes search fast but
incomplete; Fast Downward instead keeps two queues:

* one holding every successor, and
* one holding only successors reached by a preferred operator,

and takes from them alternately, so preferred successors get (at least) every second
expansion while nothing is ever thrown away. Each queue has a priority counter that grows
by one each time it is used; the queue with the smaller counter goes next. Whenever search
makes *progress* (finds a state with a new best heuristic value), the preferred queue's
counter is lowered by ``boost`` (1000 by default), so it is used for the next ~1000
expansions: progress suggests the preferred operators are working, so follow them.

LAMA (Richter & Westphal, JAIR 2010) orders states by *two* heuristics, h_FF and the
landmark count, and gives each its own pair of queues: four queues, taken in the same
round-robin by counters, so the search follows whichever estimate is making progress.
Here an entry carries one key per heuristic, and the queues are "every" and "preferred"
for each key; with one key this is exactly the two-queue list above.
"""

from __future__ import annotations

from heapq import heappop, heappush, heapreplace
from itertools import count
from typing import Any, Sequence


class AlternatingOpenList:
    """One pair of min-heaps (every entry; preferred entries) per key, ties broken
    first-in first-out, alternated as above.

    The queues are numbered every_0 .. every_{k-1}, then preferred_0 .. preferred_{k-1};
    the non-empty queue with the smallest counter goes next, the lower number on a tie.

    Items come in *batches* that share their keys: lazy search queues all successors of a
    state under the state's values at once, and only a few of them are ever taken off.
    A heap entry ``(key, tie, position, batch)`` stands for the batch's items from
    ``position`` on; taking one puts the rest back with ``position + 1``. Entries compare
    exactly as if every item had been queued alone with its own tie, so the order is the
    same, at one heap operation per batch pushed and per item taken instead of per item.
    """

    def __init__(self, boost: int = 1000, keys: int = 1) -> None:
        self.keys = keys
        self.queues: list[list[tuple]] = [[] for _ in range(2 * keys)]
        self.priorities = [0] * (2 * keys)
        self.boost = boost
        self.tie = count()
        self.size = 0

    def push(self, keys: Sequence[float], items: Sequence[Any],
             preferred: Sequence[Any] = ()) -> None:
        """Queue ``items`` under one key per heuristic, and ``preferred`` (those of them
        reached through a preferred operator, in the same order) in the preferred heaps
        too. The search skips the second copy of a preferred item as a duplicate."""
        tie = next(self.tie)
        for batch, queues in ((items, self.queues[:self.keys]),
                              (preferred, self.queues[self.keys:])):
            if batch:
                for queue, key in zip(queues, keys):
                    heappush(queue, (key, tie, 0, batch))
                self.size += len(batch) * self.keys

    def pop(self) -> tuple[float, Any]:
        """The ``(key, item)`` with the smallest key in the queue whose turn it is."""
        _, turn = min((priority, i) for i, priority in enumerate(self.priorities)
                      if self.queues[i])
        self.priorities[turn] += 1
        queue = self.queues[turn]
        key, tie, position, batch = queue[0]
        if position + 1 < len(batch):
            heapreplace(queue, (key, tie, position + 1, batch))
        else:
            heappop(queue)
        self.size -= 1
        return key, batch[position]

    def boost_preferred(self) -> None:
        """Progress was made: give the preferred queues the next ``boost`` turns."""
        for i in range(self.keys, 2 * self.keys):
            self.priorities[i] -= self.boost

    def __len__(self) -> int:
        """The number of items queued, each copy counted."""
        return self.size
