"""Showing what sgkit computes: source code, scene graphs, plans and plots (thesis 2.2, 4).

Notebooks import their display helpers from here, so that every notebook shows things the
same way and none of them defines code another one needs:

* ``source``: :func:`show_source`, a function's or module's code in a cell;
* ``graphs``: :func:`draw_scene_graph`, a scene graph drawn layer by layer with matplotlib,
  coloured by layer or by a score, and :func:`plan_nodes`, the nodes a plan touches;
* ``scene3d``: :func:`draw_scene`, :func:`animate_plan`, :func:`static_html` and
  :func:`show_scene`, the scene in 3D with meshcat and the robot walking a plan, and
  :func:`scene_picture`, a still 3D picture with matplotlib;
* ``plots``: :func:`expansions_chart`, :func:`plan_time_chart`, :func:`training_curves`
  and :func:`grouped_bars`, the planning diagnostics, and the learning experiments'
  figures :func:`table_7_times`, :func:`figure_19`, :func:`figure_20` and
  :func:`table_10_times`.

``import sgkit.viz`` stays light: matplotlib and meshcat are imported only when one of
their functions is first asked for (:func:`sgkit.lazy.lazy_names`).
"""

from __future__ import annotations

from ..lazy import lazy_names
from .source import show_source

_LAZY = {
    "draw_scene_graph": "graphs", "plan_nodes": "graphs", "SceneDrawing": "graphs",
    "draw_scene": "scene3d", "animate_plan": "scene3d", "static_html": "scene3d",
    "show_scene": "scene3d", "scene_picture": "scene3d",
    "expansions_chart": "plots", "plan_time_chart": "plots", "training_curves": "plots",
    "grouped_bars": "plots", "table_7_times": "plots", "figure_19": "plots",
    "figure_20": "plots", "table_10_times": "plots", "save_figure": "plots",
}

__all__ = ["show_source", *_LAZY]
__getattr__, __dir__ = lazy_names(__name__, _LAZY)
