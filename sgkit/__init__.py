"""sgkit: a notebook-first toolkit for robot task planning over 3D scene graphs.

Subpackages, one per idea (thesis section in brackets): ``pddl`` (2.1.2), ``grounding``
(2.1.1), ``search`` and ``heuristics`` (2.3), ``validate`` (4.1's future work), ``domains``.
Importing ``sgkit`` stays light: nothing heavy (torch, matplotlib) is imported here.
"""

from .errors import PDDLError, UnsupportedFeature

__version__ = "0.1.0"
__all__ = ["PDDLError", "UnsupportedFeature", "__version__"]
