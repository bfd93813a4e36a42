"""sgkit: a notebook-first toolkit for robot task planning over 3D scene graphs.

Subpackages, one per idea (thesis section in brackets): ``pddl`` (2.1.2), ``grounding``
(2.1.1), ``search`` and ``heuristics`` (2.3), ``validate`` (4.1's future work), ``domains``.
Importing ``sgkit`` stays light: nothing heavy (torch, matplotlib) is imported here.

**Lazy imports, one rule.** Start-up time is part of every plan's time (``sgkit plan`` on
a small problem takes a fraction of a second), and torch (~1 s), networkx, matplotlib and
meshcat cost more than the plan. So a module that needs one of them is imported *where it
is first used*: inside the function that uses it (each ``sgkit`` command imports its own
package in its body), or, for a package whose public names stand for such modules
(``sgkit.viz``, which notebooks use as ``from sgkit.viz import draw_scene``), by the
package's module ``__getattr__`` on the first access to the name. Names that a command
line or a widget needs before that (the guidance names, the modes) live in light modules
of their own (``sgkit.learning.names``). Numpy, which every search needs, is imported
eagerly.
"""

from .errors import PDDLError, UnsupportedFeature

__version__ = "0.1.0"
__all__ = ["PDDLError", "UnsupportedFeature", "__version__"]
