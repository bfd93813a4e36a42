"""The benchmark's tables: thesis 4.1's Tables 5, 6, 12 and 13 and more, from the store.

Every table is a pandas DataFrame computed from the result records, so a notebook can show,
sort or plot it, and :func:`markdown` prints it for the report. The definitions follow the
thesis:

* **task completion** (TC, Tables 5 and 12): the share of tasks a planner solved within the
  limit *with a valid plan*; an invalid plan is a failure. Table 5's μ and σ are the mean and
  population standard deviation over the seven task types, as the thesis's numbers show.
* **plan time and length** (T and L, Table 13 and Figure 17): means over the solved tasks
  only, as in the thesis. Time here is *end-to-end*: wall-clock around the planner's whole
  process (start-up, parsing, grounding or translation, search), the one clock that means
  the same for every planner. Each planner's own reported time is kept in the store too.
* **Table 6**: TC, T and L of one planner per task type in each split.
* **Figure 18's content**: tasks a planner *proved* unsolvable, and tasks that are
  ill-posed (thesis 3.1.1: the goal is true at the start or names what the scene lacks).
* **Figure 22**: the share of runs that hit the time limit.
* **The two future-work metrics of 4.1**: mean partial completion, and do-no-harm: how many
  valid plans left a receptacle open or a light on that was not (:mod:`.harm`), and the
  completion rate if such a plan counted as a failure, as the thesis suggests.
"""

from __future__ import annotations

import math
from typing import Iterable

import pandas as pd

from . import thesis_numbers as thesis
from .planners import PLANNERS
from .store import Record

REASONS = ("solved", "unsolvable", "failed", "timeout", "memory", "crash", "invalid", "error")
CATEGORY = {"task_type": "task type", "split": "split"}


def results_frame(records: Iterable[Record]) -> pd.DataFrame:
    """One row per result record, planners in registry order, types and splits in the
    thesis's order (categories a task folder adds come after)."""
    df = pd.DataFrame([r for r in records if r.get("kind", "result") == "result"])
    if df.empty:
        raise ValueError("the store has no results yet: run `sgkit bench run` first")
    df["harmful"] = df["harms"].map(bool) & df["valid"].fillna(False).astype(bool)
    df["ill"] = df["ill_posed"].map(bool)
    for column, known in (("planner", tuple(PLANNERS)), ("task_type", thesis.TASK_TYPES),
                          ("split", thesis.SPLITS)):
        present = list(dict.fromkeys(df[column]))
        order = [k for k in known if k in present] + [p for p in present if p not in known]
        df[column] = pd.Categorical(df[column], order, ordered=True)
    return df.sort_values(["planner", "split", "task_type", "task"]).reset_index(drop=True)


def _pivot(df: pd.DataFrame, values: str, by: str, how: str = "mean") -> pd.DataFrame:
    table = df.pivot_table(index="planner", columns=by, values=values, aggfunc=how,
                           observed=True)
    table.columns = list(table.columns)
    table.index = list(table.index)
    return table


def completion(df: pd.DataFrame, by: str = "task_type") -> pd.DataFrame:
    """Task completion per planner by task type (Table 5, with μ and σ) or split (Table 12)."""
    table = _pivot(df.assign(solved=df["solved"].astype(float)), "solved", by)
    if by == "task_type":
        table["μ"] = table.mean(axis=1)
        table["σ"] = table.iloc[:, :-1].std(axis=1, ddof=0)
    return table


def time_length(df: pd.DataFrame, by: str = "task_type") -> pd.DataFrame:
    """Mean end-to-end time T (s) and plan length L over solved runs (Table 13)."""
    solved = df[df["solved"]]
    parts = {"T": _pivot(solved, "wall_time", by), "L": _pivot(solved, "length", by)}
    categories = list(dict.fromkeys(c for part in parts.values() for c in part.columns))
    table = pd.DataFrame({(c, m): parts[m].get(c) for c in categories for m in ("T", "L")})
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    return table.reindex(list(dict.fromkeys(df["planner"])))


def ablation(df: pd.DataFrame, planner: str) -> pd.DataFrame:
    """Table 6: TC, T (s) and L of one planner per task type (rows) in each split."""
    mine = df[df["planner"] == planner]
    if mine.empty:
        raise ValueError(f"the store has no results for planner {planner}")
    columns = {}
    for split in [s for s in df["split"].cat.categories if (mine["split"] == s).any()]:
        cell = mine[mine["split"] == split].groupby("task_type", observed=True)
        solved = mine[(mine["split"] == split) & mine["solved"]].groupby("task_type",
                                                                          observed=True)
        columns[(split, "TC")] = cell["solved"].mean()
        columns[(split, "T")] = solved["wall_time"].mean()
        columns[(split, "L")] = solved["length"].mean()
    table = pd.DataFrame(columns)
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    table.index = list(table.index)
    return table


def rate(df: pd.DataFrame, reason: str, by: str = "task_type") -> pd.DataFrame:
    """The share of each planner's runs that ended with ``reason`` (Figure 22: timeouts)."""
    return _pivot(df.assign(hit=(df["reason"] == reason).astype(float)), "hit", by)


def count(df: pd.DataFrame, reason: str, by: str = "task_type") -> pd.DataFrame:
    """How many runs ended with ``reason`` (Figure 18: ``unsolvable``)."""
    return _pivot(df.assign(hit=(df["reason"] == reason).astype(int)), "hit", by, "sum")


def ill_posed(df: pd.DataFrame) -> pd.DataFrame:
    """"ill-posed / all" tasks by task type and split (a task is counted once)."""
    cells = df.drop_duplicates("task").groupby(["task_type", "split"], observed=True)["ill"]
    shown = (cells.sum().astype(int).astype(str) + " / " + cells.count().astype(str))
    table = shown.unstack("split").fillna("–")
    table.index, table.columns = list(table.index), list(table.columns)
    return table


def outcomes(df: pd.DataFrame) -> pd.DataFrame:
    """How each planner's runs ended: one column per reason that occurs."""
    table = df.pivot_table(index="planner", columns="reason", values="task", aggfunc="count",
                           observed=True).fillna(0).astype(int)
    table = table[[r for r in REASONS if r in table.columns] +
                  [r for r in table.columns if r not in REASONS]]
    table.columns, table.index = list(table.columns), list(table.index)
    table["runs"] = table.sum(axis=1)
    return table


def future_metrics(df: pd.DataFrame) -> pd.DataFrame:
    """Partial completion and do-no-harm per planner (thesis 4.1's proposed metrics)."""
    rows = {}
    for planner, mine in df.groupby("planner", observed=True):
        valid = mine[mine["valid"].fillna(False).astype(bool)]
        kinds = [h.split()[0] for harms in valid["harms"] for h in harms]
        rows[planner] = {
            "TC": mine["solved"].mean(),
            "partial completion": mine["partial_completion"].mean(),
            "valid plans": len(valid),
            "harmful plans": int(valid["harmful"].sum()),
            "left-open": kinds.count("left-open"),
            "left-on": kinds.count("left-on"),
            "TC, harm = failure": (mine["solved"] & ~mine["harmful"]).mean(),
        }
    return pd.DataFrame.from_dict(rows, orient="index")


def thesis_completion(by: str = "task_type") -> pd.DataFrame:
    """Thesis Table 5 (``by="task_type"``) or Table 12 (``by="split"``), rows labelled."""
    if by == "task_type":
        table = pd.DataFrame(thesis.TABLE_5, index=thesis.TABLE_5_COLUMNS).T
    else:
        table = pd.DataFrame(thesis.TABLE_12, index=thesis.SPLITS).T
    table.index = [f"{name} (thesis)" for name in table.index]
    return table


def thesis_time_length() -> pd.DataFrame:
    """Thesis Table 13, in the layout of :func:`time_length`."""
    rows = {}
    for name, cells in thesis.TABLE_13.items():
        rows[f"{name} (thesis)"] = {(t, m): (None if cell is None else cell[i])
                                    for t, cell in zip(thesis.TASK_TYPES, cells)
                                    for i, m in enumerate(("T", "L"))}
    table = pd.DataFrame(rows).T
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    return table


def with_thesis(ours: pd.DataFrame, published: pd.DataFrame) -> pd.DataFrame:
    """Our rows, then the thesis's, over our columns (a column only one side has is blank)."""
    return pd.concat([ours, published.reindex(columns=ours.columns)])


def target(df: pd.DataFrame, planner: str = "classic",
           peer: str = "fd-lama-first") -> list[str]:
    """Issue 4's targets for ``planner``: completion 1.00 with valid plans, and mean plan
    time no more than ``peer``'s mean end-to-end time on the same tasks."""
    mine, theirs = df[df["planner"] == planner], df[df["planner"] == peer]
    if mine.empty:
        return [f"- no results for {planner}"]
    lines = [f"- {planner}: task completion {mine['solved'].mean():.2f} "
             f"({int(mine['solved'].sum())}/{len(mine)}), invalid plans: "
             f"{int((mine['reason'] == 'invalid').sum())}, limit {mine['timeout'].max():g} s"]
    if theirs.empty:
        return lines
    both = set(mine.loc[mine["solved"], "task"]) & set(theirs.loc[theirs["solved"], "task"])
    mine, theirs = mine[mine["task"].isin(both)], theirs[theirs["task"].isin(both)]
    if not both:
        return lines + [f"- no task solved by both {planner} and {peer}"]
    own, end = mine["time"].mean(), mine["wall_time"].mean()
    peer_end = theirs["wall_time"].mean()
    lines += [f"- on the {len(both)} tasks both solved: {planner} mean plan time "
              f"{own:.3f} s (its own clock: parse, ground, search), {end:.3f} s end to end; "
              f"{peer} mean end-to-end time {peer_end:.3f} s "
              f"(its own clock: {theirs['time'].mean():.3f} s)",
              f"- ratio {planner} plan time / {peer} end-to-end: {own / peer_end:.2f} "
              f"(target: at most 1); end to end against end to end: {end / peer_end:.2f}"]
    return lines


# --- Taskography -------------------------------------------------------------------------

def by_domain(df: pd.DataFrame) -> pd.DataFrame:
    """Success rate and mean end-to-end time over solved runs, per Taskography domain (rows)
    and planner: the layout of Taskography's own tables (the domain is the task type)."""
    solved = df[df["solved"]]
    columns = {}
    for planner in dict.fromkeys(df["planner"]):
        mine = df[df["planner"] == planner].groupby("task_type", observed=True)
        columns[(planner, "success")] = mine["solved"].mean()
        columns[(planner, "T")] = (solved[solved["planner"] == planner]
                                   .groupby("task_type", observed=True)["wall_time"].mean())
    table = pd.DataFrame(columns)
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    table.index = list(table.index)
    return table


def published_by_domain() -> pd.DataFrame:
    """Taskography's published test-split results in the layout of :func:`by_domain`
    (T is planning time for the classical planners, wall time for PLOI and hierarchical)."""
    rows = {}
    for domain, cells in thesis.TASKOGRAPHY.items():
        rows[domain] = {(f"{name} (published)", m): (None if cell is None else cell[i])
                        for name, cell in zip(thesis.TASKOGRAPHY_PLANNERS, cells)
                        for i, m in enumerate(("success", "T"))}
    table = pd.DataFrame(rows).T
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    return table


# --- Markdown ----------------------------------------------------------------------------

def cell(value: object, digits: int = 2) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def markdown(table: pd.DataFrame, digits: int = 2, corner: str | None = "") -> str:
    """A DataFrame as a Markdown table; two-level columns become ``top sub`` headers.

    ``corner`` heads the index column; None heads it with the index's name.
    """
    headers = [" ".join(str(p) for p in c) if isinstance(c, tuple) else str(c)
               for c in table.columns]
    if corner is None:
        corner = str(table.index.name or "")
    lines = ["| " + " | ".join([corner] + headers) + " |",
             "|" + "---|" * (len(headers) + 1)]
    for index, *values in table.itertuples(name=None):   # keeps each column's type
        lines.append("| " + " | ".join([str(index)] + [cell(v, digits) for v in values]) + " |")
    return "\n".join(lines)
