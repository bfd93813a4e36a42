"""Putting a matplotlib figure into an ``Output`` widget, from any thread, with or without IPython.

The explorers draw on :class:`matplotlib.figure.Figure` objects made directly, not through
``pyplot``: pyplot would keep every figure alive, and the notebook's inline backend would
show each one a second time below the cell. The figure is rendered to PNG here and set as
the widget's only output. Setting ``Output.outputs`` is a plain trait assignment: unlike
``with output: display(...)``, it works from a background thread (where the PlanExplorer
finishes its runs) and outside IPython (in tests, which can then read the image back).
"""

from __future__ import annotations

import base64
import io

import ipywidgets as w
from matplotlib.figure import Figure

DPI = 90


def show_figure(output: w.Output, figure: Figure) -> None:
    """Replace what ``output`` shows by ``figure``, as a PNG image."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, bbox_inches="tight")
    png = base64.b64encode(buffer.getvalue()).decode("ascii")
    output.outputs = ({"output_type": "display_data", "metadata": {},
                       "data": {"image/png": png, "text/plain": repr(figure)}},)
