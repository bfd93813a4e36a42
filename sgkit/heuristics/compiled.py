"""The compiled tier: :mod:`.propagation`'s loops given to numba, imported only when used.

Importing numba and loading the cached machine code costs about a second of CPU, more than
a small task's whole search, so :mod:`.relaxation` imports this module only once a search
has spent long enough in the plain-Python loops, or the task is large. ``cache=True``
keeps the compiled code beside ``propagation.py`` (or in the user's cache folder when the
installed package is read-only), so only the first process after an install compiles.
"""

from numba import njit

from . import propagation

explore = njit(cache=True)(propagation.explore)
relaxed_plan_steps = njit(cache=True)(propagation.relaxed_plan_steps)
