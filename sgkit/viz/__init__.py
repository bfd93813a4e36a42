"""Showing what sgkit computes: source code, scene graphs, plans and plots (thesis 2.2, 4).

Notebooks import their display helpers from here, so that every notebook shows things the
same way and none of them defines code another one needs.
"""

from .source import show_source

__all__ = ["show_source"]
