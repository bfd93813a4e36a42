"""The compiled tier: :mod:`.propagation`'s loops given to numba, imported only when used.

Importing numba and loading the cached machine code costs about a second of CPU, more than
a small task's whole search, so :mod:`.relaxation` imports this module only once a search
has spent long enough in the plain-Python loops, or the task is large. ``cache=True``
keeps the compiled code beside ``propagation.py`` (or in the user's cache folder when the
installed package is read-only), so only the first process after an install compiles.
"""

import numpy as np
from numba import njit

from . import propagation

explore = njit(cache=True)(propagation.explore)
relaxed_plan_steps = njit(cache=True)(propagation.relaxed_plan_steps)


def state_array(state: frozenset[int]) -> np.ndarray:
    """A state as the compiled loops take it: its facts in an integer array."""
    return np.fromiter(state, dtype=np.int64, count=len(state))


def every_fact(n_facts: int) -> np.ndarray:
    """The goal of an exploration run to the end: every fact."""
    return np.arange(n_facts)
