"""The thesis's published learning results (section 4.2, Tables 7-11), as data.

They are printed beside sgkit's own measurements by the experiment scripts in
``benchmarks/`` and by the notebooks, always labelled as the thesis's numbers: they were
measured with other code on other hardware, so only their shape compares, not their seconds.
Each table maps a row (a method, as the thesis names it) to its columns.
"""

from __future__ import annotations
