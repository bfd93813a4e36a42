"""Running a search behind a widget: in a thread, with progress and a Stop button.

A notebook's kernel handles button clicks between cells' code, so a search that runs in the
click handler blocks the Stop button it should obey. The widgets therefore run searches in
a background thread, and stop them the way every sgkit search already stops: through its
:class:`~sgkit.search.result.Budget`, which each strategy asks ``exceeded(expanded)`` once
per expansion. :class:`StoppableBudget` answers ``"stopped"`` once Stop has been pressed,
and uses the same call to report progress; no search needs to know about widgets.
"""

from __future__ import annotations

import threading
import time
from typing import Callable

from ..search.result import Budget

STOPPED = "stopped"
Progress = Callable[[int, float], None]      # (nodes expanded, seconds elapsed)


class StoppableBudget(Budget):
    """A :class:`Budget` that also ends when :meth:`stop` is called from another thread.

    ``on_progress(expanded, elapsed)`` is called at most every ``every`` seconds while the
    search runs, for a progress bar; it runs in the search's thread.
    """

    def __init__(self, time_limit: float | None = None, node_limit: int | None = None,
                 on_progress: Progress | None = None, every: float = 0.2) -> None:
        super().__init__(time_limit, node_limit)
        self.stop_requested = threading.Event()
        self.on_progress, self.every = on_progress, every
        self.last_report = self.start

    def stop(self) -> None:
        self.stop_requested.set()

    def exceeded(self, expanded: int) -> str | None:
        if self.stop_requested.is_set():
            return STOPPED
        if self.on_progress is not None:
            now = time.perf_counter()
            if now - self.last_report >= self.every:
                self.last_report = now
                self.on_progress(expanded, now - self.start)
        return super().exceeded(expanded)

