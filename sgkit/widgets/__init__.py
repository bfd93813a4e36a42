"""Widgets for exploring planning in a notebook (ipywidgets), usable without a browser.

* :class:`PlanExplorer` (``plan_explorer``): choose a problem and a planner, run it with a
  progress bar and a Stop button, and walk through the plan step by step;
* :class:`SearchExplorer` (``search_explorer``): step two searches side by side, one
  expansion at a time, watching frontier, closed list and search tree grow;
* :class:`ImportanceExplorer` (``importance_explorer``): a scorer's object importances on
  a problem, a threshold, the objects kept and whether planning on them succeeds;
* :class:`GammaExplorer` (``gamma_explorer``): PLOI's incremental planner for a gamma on a
  slider, every attempt's threshold, objects kept and outcome.

Their helpers: ``problems`` (the problem picker), ``background`` (a search in a thread, and
the budget that stops it), ``towers`` (a Blocks state drawn as text).
"""

from .gamma_explorer import GammaExplorer
from .importance_explorer import ImportanceExplorer
from .plan_explorer import PlanExplorer
from .search_explorer import SearchExplorer

__all__ = ["GammaExplorer", "ImportanceExplorer", "PlanExplorer", "SearchExplorer"]
