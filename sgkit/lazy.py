"""Lazy imports, one rule: a heavy module is imported where it is first used.

Start-up time is part of every plan's time (``sgkit plan`` on a small problem takes a
fraction of a second), and torch (~1 s), pandas, networkx, matplotlib and meshcat cost more
than the plan. So a module that needs one of them imports it inside the function that uses
it (each ``sgkit`` command imports its own package in its body). A package whose public
names stand for such modules (``sgkit.viz``, which notebooks use as ``from sgkit.viz import
draw_scene``; ``sgkit.bench``, whose command line is part of ``sgkit``'s parser) cannot do
that, since its names must exist before any function runs: it declares which module
defines each name, and :func:`lazy_names` imports that module on the first access to the
name (a module ``__getattr__``, PEP 562). Names that a command line or a widget needs before
that (the guidance names, the modes) live in light modules of their own
(``sgkit.learning.names``). Numpy, which every search needs, is imported eagerly.

This module imports nothing of sgkit, so any layer may use it.
"""

from __future__ import annotations

import importlib
from typing import Any, Callable


def lazy_names(package: str, modules: dict[str, str]) -> tuple[Callable[[str], Any],
                                                               Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` for names defined in submodules.

    ``modules`` maps each public name to the submodule that defines it (``"graphs"`` for
    ``sgkit.viz.graphs``); a name that *is* a submodule maps to itself. Use as
    ``__getattr__, __dir__ = lazy_names(__name__, {...})`` in the package's ``__init__``.
    """
    namespace = vars(importlib.import_module(package))

    def __getattr__(name: str) -> Any:
        """Import the module defining ``name`` the first time ``name`` is asked for."""
        if name not in modules:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(f".{modules[name]}", package)
        value = module if modules[name] == name else getattr(module, name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(modules))

    return __getattr__, __dir__
