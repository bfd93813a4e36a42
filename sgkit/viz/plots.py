"""Planning diagnostics as plots: search effort, pruning against plan time, training, benchmarks.

The thesis argues with numbers drawn as figures: how many nodes a search expands with each
heuristic (2.3), how planning time grows with the objects a problem keeps (Figure 12, and
PLOI's incremental planning in 3.2), how a GNN's loss falls while it trains (4.2), and
benchmark tables broken down by task type or planner (4.1). One function per kind of figure,
each drawing into ``ax`` if given (so a notebook can put several side by side) or into a
new figure, and returning the axes.

The learning experiments' figures (thesis 4.2) are here too, drawn from the rows of
:func:`sgkit.bench.experiments.run` so that a script and a notebook reading its results
draw the same picture: :func:`table_7_times`, :func:`figure_19`, :func:`figure_20` and
:func:`table_10_times`;
:func:`save_figure` writes one to a file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..bench import thesis_numbers
from ..bench.experiments import summary, top_k_success
from ..search.result import PlanResult

if TYPE_CHECKING:
    import pandas as pd

FAILED_HATCH = "//"      # bars of searches that found no plan


def _axes(ax: Axes | None, size: tuple[float, float] = (6.0, 4.0)) -> Axes:
    if ax is not None:
        return ax
    _, ax = plt.subplots(figsize=size)
    return ax


def expansions_chart(results: Mapping[str, PlanResult], ax: Axes | None = None,
                     log: bool = True, title: str = "nodes expanded") -> Axes:
    """One bar per heuristic (or strategy): the nodes its search expanded.

    ``results`` maps a name to its :class:`PlanResult`. A search that found no plan gets a
    hatched bar labelled with its reason, so a timeout does not pass for a cheap success.
    Expansions span orders of magnitude between blind and informed search, so the axis is
    logarithmic unless ``log=False``.
    """
    if not results:
        raise ValueError("no results to plot")
    ax = _axes(ax)
    names = list(results)
    # a log axis has no zero: a search that expanded nothing still gets a bar of height 1
    counts = [max(results[n].expanded, 1) if log else results[n].expanded for n in names]
    bars = ax.bar(names, counts, color="#4e79a7")
    for bar, name in zip(bars, names):
        result = results[name]
        if not result.solved:
            bar.set_hatch(FAILED_HATCH)
            bar.set_facecolor("#bab0ac")
        ax.annotate(f"{result.expanded}" if result.solved else result.reason,
                    (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                    xytext=(0, 2), textcoords="offset points", ha="center", va="bottom",
                    fontsize=8)
    if log:
        ax.set_yscale("log")
    ax.set_ylabel("nodes expanded")
    ax.set_title(title)
    return ax


def plan_time_chart(objects_kept: Sequence[float], seconds: Sequence[float],
                    ax: Axes | None = None, label: str | None = None,
                    log: bool = False) -> Axes:
    """Planning time against the number of objects kept in the problem, as a line.

    Call it once per method on the same ``ax`` (with a ``label`` each) to compare, say,
    planning on the full problem with PLOI's pruned ones (thesis Figure 12). Points are
    drawn in order of objects kept.
    """
    if len(objects_kept) != len(seconds):
        raise ValueError(f"{len(objects_kept)} object counts but {len(seconds)} times")
    ax = _axes(ax)
    order = np.argsort(objects_kept, kind="stable")
    ax.plot(np.asarray(objects_kept)[order], np.asarray(seconds)[order], marker="o",
            label=label)
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("objects kept")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel("planning time (s)")
    if label is not None:
        ax.legend()
    return ax


def training_curves(history: Mapping[str, Sequence[float]], ax: Axes | None = None,
                    log: bool = False, title: str = "training") -> Axes:
    """One line per series of a training history, e.g. ``{"train": [...], "validation": [...]}``
    with one loss per epoch; epochs are numbered from 1."""
    if not history:
        raise ValueError("the history is empty")
    ax = _axes(ax)
    for name, values in history.items():
        ax.plot(range(1, len(values) + 1), values, label=name)
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("epoch")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel("loss")
    ax.set_title(title)
    ax.legend()
    return ax


def grouped_bars(table: "pd.DataFrame", category: str, group: str, value: str,
                 ax: Axes | None = None, aggregate: str = "mean") -> Axes:
    """Bars of ``value`` for each ``category`` (x axis), one coloured bar per ``group``.

    ``table`` is long form, one row per run, as benchmark results are kept: e.g.
    ``grouped_bars(runs, "task type", "planner", "time")``. Rows sharing a category and a
    group are combined with ``aggregate`` ("mean", "median", "sum", ...). Categories and
    groups keep the order in which they first appear.
    """
    missing = [c for c in (category, group, value) if c not in table.columns]
    if missing:
        raise ValueError(f"the table has no column {missing[0]!r}; it has "
                         f"{', '.join(map(str, table.columns))}")
    wide = table.pivot_table(index=category, columns=group, values=value, aggfunc=aggregate,
                             sort=False)
    ax = _axes(ax, (max(6.0, 0.9 * len(wide.index) * max(1, len(wide.columns)) ** 0.5), 4.0))
    width = 0.8 / len(wide.columns)
    x = np.arange(len(wide.index))
    for i, name in enumerate(wide.columns):
        ax.bar(x + (i - (len(wide.columns) - 1) / 2) * width, wide[name].to_numpy(), width,
               label=str(name))
    ax.set_xticks(x, [str(c) for c in wide.index])
    ax.set_xlabel(category)
    ax.set_ylabel(value if aggregate == "sum" else f"{value} ({aggregate})")
    ax.legend(title=group)
    return ax


# --- the learning experiments (thesis 4.2) ----------------------------------------------------

def table_7_times(rows: "pd.DataFrame", methods: Sequence[str] = ("plain", "random", "PLOI"),
                  ax: Axes | None = None) -> Axes:
    """Thesis Table 7 as a plot: each method's time on each problem against the problem's
    objects, on a log scale (random guidance is tens of times slower than PLOI).

    Points only, no lines: two problems may have the same number of objects.
    """
    ax = _axes(ax, (7.0, 4.0))
    sizes = rows.groupby("problem")["objects_total"].first().sort_values(kind="stable")
    for method, marker in zip(methods, "s^odv"):
        times = rows[rows["method"] == method].set_index("problem")["time_s"]
        ax.plot(sizes.to_numpy(), times.reindex(sizes.index).to_numpy(), marker, label=method)
    ax.set_yscale("log")
    ax.set_xlabel("objects in the problem")
    ax.set_ylabel("time per problem (s)")
    ax.set_title("Table 7: time per test problem")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    return ax


def figure_19(rows: "pd.DataFrame", ax: Axes | None = None) -> Axes:
    """Thesis Figure 19: the success rate of one planning attempt with the top K objects,
    against K, one line per scorer (:func:`~sgkit.bench.experiments.top_k_success`).

    The thesis prints no numbers for this figure; the two its text gives for the GNN
    (:data:`~sgkit.bench.thesis_numbers.FIGURE_19_GNN`) are drawn as black crosses.
    """
    ax = _axes(ax, (6.5, 4.0))
    rates = top_k_success(rows)
    for scorer, style in zip(rates.columns, ("o-", "s--", "^:", "d-.")):
        ax.plot(rates.index, rates[scorer], style, label=f"{scorer} (sgkit)")
    thesis = thesis_numbers.FIGURE_19_GNN
    ax.plot(list(thesis), list(thesis.values()), "x", color="black", markersize=10,
            label="GNN (thesis, text)")
    ax.set_xlabel("K, objects kept (goal objects included)")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("Figure 19: one attempt with the top K objects")
    ax.grid(alpha=0.3)
    ax.legend()
    return ax


def figure_20(rows: "pd.DataFrame", axes: Sequence[Axes] | None = None) -> Sequence[Axes]:
    """Thesis Figure 20: every method as one point, its mean time per problem against its
    mean plan length (left) and against its task completion rate (right), error bars one
    standard deviation of the time; the thesis's methods (its Tables 9 and 11) as named
    black crosses on the same axes. Returns the two axes (``axes`` if given).

    Methods that keep the same objects find the same plans and fall on one spot, so ours
    are told apart by a legend rather than by names.
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(12.0, 4.5))
    left, right = axes
    for ax in axes:
        ax.set_prop_cycle(color=plt.cm.tab20.colors)      # a colour each for a dozen methods
    for method, line in summary(rows).iterrows():
        for ax, x in ((left, line["plan length"]), (right, 1.0 - line["failure rate"])):
            ax.errorbar(x, line["time mean (s)"], yerr=line["time std (s)"], fmt="o",
                        capsize=3, label=method)
    by_time = sorted(thesis_numbers.TABLE_9.items(), key=lambda item: item[1]["time"])
    for rank, (name, numbers) in enumerate(by_time):
        length = thesis_numbers.TABLE_11.get(name, {}).get("mean", math.nan)
        for ax, x in ((left, length), (right, 1.0 - numbers["fail"])):
            if not math.isnan(x):
                ax.plot(x, numbers["time"], "kx")
                ax.annotate(name, (x, numbers["time"]), fontsize=7,
                            xytext=(5, 8 * (rank % 4) - 12), textcoords="offset points")
    left.set(xlabel="plan length (mean over solved problems)", ylabel="time per problem (s)",
             yscale="log", title="time vs plan length")
    right.set(xlabel="task completion rate", ylabel="time per problem (s)", yscale="log",
              xlim=(-0.05, 1.05), title="time vs task completion")
    right.legend(fontsize=7, loc="lower left")
    left.figure.suptitle("Figure 20: sgkit's methods (colours) and the thesis's (crosses)")
    return axes


def table_10_times(rows: "pd.DataFrame", ax: Axes | None = None) -> Axes:
    """Thesis Table 10 as a plot: each method's time on each test problem (solved runs
    only), one line per method, on a log scale; the problems in their order, named by size.
    """
    ax = _axes(ax, (10.0, 5.0))
    ax.set_prop_cycle(color=plt.cm.tab20.colors)      # a colour each for a dozen methods
    problems = list(dict.fromkeys(rows["problem"]))
    for method, group in rows.groupby("method", sort=False):
        solved = group[group.solved].set_index("problem")["time_s"]
        xs = [i + 1 for i, p in enumerate(problems) if p in solved.index]
        ax.plot(xs, [solved[problems[x - 1]] for x in xs], marker="o", label=method)
    sizes = rows.drop_duplicates("problem").set_index("problem")["objects_total"]
    ax.set_xticks(range(1, len(problems) + 1),
                  [f"T{i + 1}\n{sizes[p]} blocks" for i, p in enumerate(problems)])
    ax.set(xlabel="test problem", ylabel="time (s, inference + planning)",
           yscale="log", title="Time per test problem (solved runs)")
    ax.legend(fontsize=8)
    return ax


def save_figure(figure: Figure, path: Path, dpi: int = 120) -> Path:
    """Lay ``figure`` out, write it to ``path`` (making its folder) and close it: what an
    experiment script does with each figure it draws."""
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=dpi)
    plt.close(figure)
    return path
