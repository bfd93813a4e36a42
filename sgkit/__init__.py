"""sgkit: a notebook-first toolkit for robot task planning over 3D scene graphs.

Subpackages, one per idea (thesis section in brackets): ``pddl`` (2.1.2), ``grounding``
(2.1.1), ``search`` and ``heuristics`` (2.3), ``validate`` (4.1's future work), ``domains``.
Importing ``sgkit`` stays light: nothing heavy (torch, matplotlib) is imported here.

**Lazy imports, one rule**, written down in :mod:`sgkit.lazy`: a heavy module (torch,
pandas, matplotlib, meshcat) is imported where it is first used, inside the function that
uses it or, for a package's public names, by :func:`sgkit.lazy.lazy_names`.
"""

from .errors import PDDLError, UnsupportedFeature

__version__ = "0.1.0"
__all__ = ["PDDLError", "UnsupportedFeature", "__version__"]
