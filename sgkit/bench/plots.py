"""The benchmark's figures: thesis Figures 17, 21 and 22 redrawn from the store.

Each figure has two panels, by task type (left) and by split (right), with one bar per
planner in each group, as in the thesis. Where the thesis published the numbers (Tables 5,
12 and 13), they are drawn over our bars as black markers labelled "(thesis)", so the
reader sees at once where sgkit's rebuilt benchmark agrees with the original.

The functions return matplotlib figures, which a notebook shows inline. They are made
with :class:`matplotlib.figure.Figure` rather than pyplot, so drawing touches no global
state and needs no display: :func:`save` renders PNG files with the Agg canvas, on a
server as on a laptop.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from . import reports

MARKERS = ("o", "s", "^", "D", "v")


def bars(ax: Axes, table: pd.DataFrame, title: str, ylabel: str,
         published: pd.DataFrame | None = None) -> None:
    """Grouped bars: one group per column of ``table``, one bar per row (planner)."""
    groups = list(table.columns)
    width = 0.8 / max(1, len(table))
    for i, (planner, row) in enumerate(table.iterrows()):
        offsets = [g - 0.4 + width * (i + 0.5) for g in range(len(groups))]
        ax.bar(offsets, row.fillna(0).to_numpy(), width, label=str(planner))
    if published is not None:
        for marker, (name, row) in zip(MARKERS, published.iterrows()):
            values = [row.get(g) for g in groups]
            points = [(g, v) for g, v in enumerate(values) if v is not None and pd.notna(v)]
            if points:
                ax.scatter(*zip(*points), marker=marker, color="black", s=28, zorder=3,
                           label=str(name))
    ax.set_xticks(range(len(groups)), [str(g) for g in groups], rotation=30, ha="right")
    ax.set_title(title)
    ax.set_ylabel(ylabel)


def _pair(title: str, rows: int = 1) -> tuple[Figure, list[Axes]]:
    figure = Figure(figsize=(15, 4.6 * rows))
    FigureCanvasAgg(figure)
    axes = figure.subplots(rows, 2, squeeze=False)
    figure.suptitle(title)
    return figure, list(axes.flat)


def _finish(figure: Figure, axes: list[Axes]) -> Figure:
    handles, labels = [], []
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    figure.legend(handles, labels, loc="center right", fontsize=8, frameon=False)
    figure.tight_layout(rect=(0, 0, 0.86, 1))
    return figure


def figure_17(df: pd.DataFrame) -> Figure:
    """Mean end-to-end plan time (top) and plan length (bottom), by task type and split."""
    figure, axes = _pair("Plan time and length over solved tasks (cf. thesis Figure 17)", 2)
    published = reports.thesis_time_length()
    for column, by in enumerate(("task_type", "split")):
        table = reports.time_length(df, by)
        for row, (measure, label) in enumerate((("T", "mean time (s)"),
                                                ("L", "mean plan length"))):
            ours = table.xs(measure, axis=1, level=1)
            theirs = published.xs(measure, axis=1, level=1) if by == "task_type" else None
            bars(axes[2 * row + column], ours, f"{label} by {reports.CATEGORY[by]}", label,
                 theirs)
    return _finish(figure, axes)


def figure_21(df: pd.DataFrame) -> Figure:
    """Task completion by task type and by split (thesis Tables 5 and 12 as markers)."""
    figure, axes = _pair("Task completion (cf. thesis Figure 21)")
    for ax, by in zip(axes, ("task_type", "split")):
        ours = reports.completion(df, by)
        ours = ours[[c for c in ours.columns if c not in ("μ", "σ")]]
        bars(ax, ours, f"task completion by {reports.CATEGORY[by]}", "task completion",
             reports.thesis_completion(by))
        ax.set_ylim(0, 1.05)
    return _finish(figure, axes)


def figure_22(df: pd.DataFrame) -> Figure:
    """The share of runs that hit the time limit, by task type and by split."""
    limit = df["timeout"].max()
    figure, axes = _pair(f"{limit:g} s timeout rates (cf. thesis Figure 22)")
    for ax, by in zip(axes, ("task_type", "split")):
        bars(ax, reports.rate(df, "timeout", by), f"timeouts by {reports.CATEGORY[by]}",
             "share of runs timed out")
        ax.set_ylim(0, 1.05)
    return _finish(figure, axes)


def taskography_figure(df: pd.DataFrame) -> Figure:
    """Success rate and mean time per Taskography domain, the published values as markers."""
    figure, axes = _pair("Taskography: success rate and mean time by domain")
    ours, published = reports.by_domain(df), reports.published_by_domain()
    for ax, (measure, label) in zip(axes, (("success", "success rate"),
                                           ("T", "mean time over solved (s)"))):
        theirs = published.xs(measure, axis=1, level=1).T.reindex(columns=ours.index)
        bars(ax, ours.xs(measure, axis=1, level=1).T, label, label, theirs)
    axes[0].set_ylim(0, 1.05)
    return _finish(figure, axes)


FIGURES = {"figure17": figure_17, "figure21": figure_21, "figure22": figure_22}
TASKOGRAPHY_FIGURES = {"by_domain": taskography_figure}


def save(df: pd.DataFrame, folder: Path, prefix: str,
         figures: dict[str, Callable[[pd.DataFrame], Figure]] = FIGURES) -> dict[str, Path]:
    """Write each figure as ``folder/<prefix>-<figure>.png``; returns name -> path."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, draw in figures.items():
        figure = draw(df)
        paths[name] = folder / f"{prefix}-{name}.png"
        figure.savefig(paths[name], dpi=110)
    return paths
