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
"""

from __future__ import annotations

from heapq import heappop, heappush
from itertools import count
from typing import Any


class AlternatingOpenList:
    """Two min-heaps on ``key``, ties broken first-in first-out, alternated as above."""

    def __init__(self, boost: int = 1000) -> None:
        self.every: list[tuple] = []        # all entries
        self.preferred: list[tuple] = []    # entries reached through a preferred operator
        self.every_priority = self.preferred_priority = 0
        self.boost = boost
        self.tie = count()

    def push(self, key: float, item: Any, preferred: bool) -> None:
        """Queue ``item``; a preferred one goes into both heaps (the other copy is skipped
        later as a duplicate by the search)."""
        entry = (key, next(self.tie), item)
        heappush(self.every, entry)
        if preferred:
            heappush(self.preferred, entry)

    def pop(self) -> tuple[float, Any]:
        """The ``(key, item)`` with the smallest key in the queue whose turn it is."""
        use_preferred = self.preferred and (
            not self.every or self.preferred_priority < self.every_priority)
        if use_preferred:
            self.preferred_priority += 1
            key, _, item = heappop(self.preferred)
        else:
            self.every_priority += 1
            key, _, item = heappop(self.every)
        return key, item

    def boost_preferred(self) -> None:
        """Progress was made: give the preferred queue the next ``boost`` turns."""
        self.preferred_priority -= self.boost

    def __len__(self) -> int:
        return len(self.every) + len(self.preferred)
