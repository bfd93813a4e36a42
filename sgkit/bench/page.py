"""The benchmark report: one Markdown page with every table, the figures and how they were made.

A number without its conditions cannot be compared, so the page starts with what the store
recorded about each ``sgkit bench run`` (command, machine, load average, duration) and the
command line of every planner, then its targets (sgkit classic solves every task with a
valid plan, no slower than FD lama-first), then the thesis's tables with the thesis's own
numbers beneath ours, labelled as such.
"""

from __future__ import annotations

import re
import shlex
import sys
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path

import pandas as pd

from . import plots, reports
from .planners import PLANNERS, Planner, Pyperplan, fast_downward_driver
from .store import Record, Store

TABLE_6_DEFAULT = ("fd-dijkstra", "dijkstra", "classic")   # the thesis ablates FD-Dijkstra


def planner_line(name: str) -> str:
    planner = PLANNERS.get(name)
    if planner is None:
        return f"- `{name}`"
    command = shlex.join(planner.command(Path("DOMAIN"), Path("PROBLEM")))
    command = command.replace(sys.executable, "python")
    driver = fast_downward_driver()
    if driver is not None:
        command = command.replace(str(driver), "fast-downward.py")
    return f"- `{name}`: {planner.description}: `{command}`"


def absent_lines(present: list[str]) -> list[str]:
    """Registry planners this store has no results for, and why a STRIPS-only one is absent."""
    absent = [p for p in PLANNERS.values() if p.name not in present]
    if not absent:
        return []
    why = {p.name: " (reads STRIPS only)" if isinstance(p, Pyperplan) else
           " (runs where a PLOI checkpoint ships for the domain)"
           for p in absent if type(p).supports is not Planner.supports}
    return ["- Not run here: " + ", ".join(f"`{p.name}`{why.get(p.name, '')}"
                                          for p in absent)]


def is_loaded(start: Record, end: Record) -> bool:
    """Whether a ``bench run`` shared its machine: a one-minute load average, at its start
    or its end, above the machine's CPU count (read from ``N CPUs`` in its ``machine``)."""
    cpus = re.match(r"(\d+) CPUs", start.get("machine", ""))
    loads = [r["load_average"][0] for r in (start, end) if r.get("load_average")]
    return cpus is not None and max(loads, default=0.0) > int(cpus.group(1))


def session_lines(sessions: list[Record]) -> list[str]:
    """One line per ``bench run``, with its duration if it ended normally, and "loaded"
    when other work ran beside it (:func:`is_loaded`: its times are then upper bounds)."""
    lines = []
    for start, end in zip(sessions, sessions[1:] + [{}]):
        if start.get("kind") != "session":
            continue
        if end.get("kind") != "session-end":
            end = {}
        ended = (f", finished in {end['elapsed']:.0f} s ({end['ran']} runs; load average "
                 f"at the end {end['load_average']})" if end else ", interrupted")
        loaded = "; loaded: other work shared the CPUs" if is_loaded(start, end) else ""
        lines.append(f"- {start['started']}: `{start['command']}`: {start['todo']} of "
                     f"{start['runs']} runs to do, jobs {start.get('jobs', 1)}, dispatch "
                     f"{start.get('dispatch', 'local')}; {start['machine']}; load average "
                     f"at the start {start['load_average']}{ended}{loaded}")
    return lines


def versions(df: pd.DataFrame) -> str:
    pairs = df.drop_duplicates("planner")[["planner", "planner_version"]]
    shown = {"sgkit": df["sgkit_version"].iloc[0]}
    for planner, version in pairs.itertuples(index=False):
        family = ("Fast Downward (up-fast-downward)" if planner.startswith("fd-") else
                  "pyperplan" if planner.startswith("pyperplan") else None)
        if family:
            shown[family] = version
    return ", ".join(f"{name} {version}" for name, version in shown.items())


def tasks_table(df: pd.DataFrame) -> pd.DataFrame:
    tasks = df.drop_duplicates("task")
    table = tasks.pivot_table(index="task_type", columns="split", values="task",
                              aggfunc="count", observed=True).fillna(0).astype(int)
    table.index, table.columns = list(table.index), list(table.columns)
    table["all"] = table.sum(axis=1)
    return table


def header(df: pd.DataFrame, sessions: list[Record], title: str, made_by: str, unit: str,
           group: str, replayed: str = "", notes: Sequence[str] = ()) -> list[str]:
    """The top of a report page: the title, what it was written from, and how the numbers
    were made (the runs, the limits, the versions, every planner's command line, then
    ``notes``), ending with the count of ``unit`` (tasks, problems) by ``group`` and split.
    ``replayed`` says on what the plans were validated."""
    planners = list(dict.fromkeys(df["planner"]))
    return [
        f"# {title}",
        "",
        f"Written by `{made_by}` on {datetime.now():%Y-%m-%d %H:%M} from "
        f"{len(df)} results ({df['task'].nunique()} {unit} x {len(planners)} planners).",
        "",
        "## How these numbers were made",
        "",
        *session_lines(sessions),
        f"- Limits per run: {df['timeout'].max():g} s wall-clock, "
        f"{df['memory_mb'].max()} MB address space; every plan replayed by `sgkit.validate`"
        f"{replayed}.",
        f"- Versions: {versions(df)}",
        "- Planners (each run as a whole process, in a fresh folder):",
        *[f"  {planner_line(p)}" for p in planners],
        *notes,
        "",
        f"{unit.capitalize()} by {group} and split:",
        "",
        reports.markdown(tasks_table(df)),
    ]


def section(heading: str, *blocks: str) -> list[str]:
    """A ``##`` section of a page: its heading, each block (a paragraph, a table) after a
    blank line, and a blank line to end it."""
    return [f"## {heading}", *(line for block in blocks for line in ("", block)), ""]


def figure_section(figures: dict[str, str]) -> list[str]:
    """The last section of a page: every figure, by its path relative to the page."""
    return ["## Figures", "", *[f"![{name}]({path})\n" for name, path in figures.items()]]


def render(records: list[Record], sessions: list[Record], figures: dict[str, str],
           title: str, ablate: str | None = None, made_by: str = "sgkit bench report") -> str:
    """The report page; ``figures`` maps figure names to paths relative to the page."""
    df = reports.results_frame(records)
    planners = list(dict.fromkeys(df["planner"]))
    ablate = ablate or next((p for p in TABLE_6_DEFAULT if p in planners), planners[0])
    md = reports.markdown
    published = reports.thesis_completion
    sections = [
        *header(df, sessions, title, made_by, "tasks", "task type",
                notes=absent_lines(planners)),
        "",
        "Times are *end to end*: wall-clock around the planner's process (interpreter "
        "start-up, parsing, grounding or translation, search), means over solved tasks. "
        "The limit is wall-clock too, so other work on the machine (see the load averages "
        "above) slows every planner and can push runs near the limit over it.",
        "",
        *section("Targets: sgkit classic solves every task with a valid plan, no slower than "
                 "FD lama-first", "\n".join(reports.target(df))),
        *section("Task completion by task type (thesis Table 5)",
                 md(reports.with_thesis(reports.completion(df, "task_type"),
                                        published("task_type")))),
        *section("Task completion by split (thesis Table 12)",
                 md(reports.with_thesis(reports.completion(df, "split"), published("split")))),
        *section("Plan time (s) and length by task type (thesis Table 13)",
                 md(reports.with_thesis(reports.time_length(df, "task_type"),
                                        reports.thesis_time_length()))),
        *section("Plan time (s) and length by split (thesis Figure 17, right)",
                 md(reports.time_length(df, "split"))),
        *section(f"{ablate} per task type in each split (thesis Table 6)",
                 md(reports.ablation(df, ablate))),
        *section("How the runs ended",
                 "*unsolvable*: the planner proved there is no plan; *failed*: an incomplete "
                 "search gave up; *invalid*: a plan the validator rejected (counted as not "
                 "solved).", md(reports.outcomes(df))),
        *section("Reported unsolvable (thesis Figure 18)",
                 md(reports.count(df, "unsolvable", "task_type")),
                 md(reports.count(df, "unsolvable", "split")),
                 "Ill-posed tasks (goal true at the start, or naming a class the scene lacks) "
                 "/ tasks, by task type and split:", md(reports.ill_posed(df))),
        *section("Timeout rates (thesis Figure 22)", md(reports.rate(df, "timeout", "task_type")),
                 md(reports.rate(df, "timeout", "split"))),
        *section("Partial completion and do no harm (thesis 4.1, future work)",
                 "Partial completion: the share of the goal's conjuncts true where the plan "
                 "ends (SGPlan goals are one existential, so this is 0 or 1 per task). Harm: a "
                 "valid plan that leaves open a receptacle it opened, or on a light it switched "
                 "on that the goal does not need (`sgkit.bench.harm`); the last column counts "
                 "such a plan as failed.", md(reports.future_metrics(df))),
        *figure_section(figures),
    ]
    return "\n".join(sections)


def render_taskography(records: list[Record], sessions: list[Record], figures: dict[str, str],
                       title: str, made_by: str = "sgkit bench report") -> str:
    """The report page of a Taskography store: per domain, ours beside the published."""
    df = reports.results_frame(records)
    md = reports.markdown
    domains = list(dict.fromkeys(df["task_type"]))
    sections = [
        *header(df, sessions, title, made_by, "problems", "domain",
                replayed=" on the full problem"),
        "",
        *section("Success rate and mean time (s) per domain",
                 "Ours: the share of problems solved with a valid plan within the limit, and "
                 "the mean end-to-end wall-clock time over the solved ones.",
                 md(reports.by_domain(df)),
                 "Published (Taskography, CoRL 2021; test splits, on its own machine and "
                 "limits; T is mean planning time for FD, FF and BFWS and wall time for PLOI "
                 "and hierarchical):", md(reports.published_by_domain().reindex(domains))),
        *section("How the runs ended", md(reports.outcomes(df))),
        *figure_section(figures),
    ]
    return "\n".join(sections)


def is_taskography(df: pd.DataFrame) -> bool:
    return all(str(t).startswith("taskography") for t in df["task_type"].cat.categories)


def write_report(store_path: str | Path, out: str | Path | None = None,
                 ablate: str | None = None) -> Path:
    """Write ``OUT/<store name>.md`` and its figures under ``OUT/figures/``."""
    store = Store(store_path)
    out = Path(out) if out is not None else store.path.parent
    stem = store.path.stem
    df = reports.results_frame(store.results())
    taskography = is_taskography(df)
    figure_set = plots.TASKOGRAPHY_FIGURES if taskography else plots.FIGURES
    paths = plots.save(df, out / "figures", stem, figure_set)
    figures = {name: path.relative_to(out).as_posix() for name, path in paths.items()}
    page = out / f"{stem}.md"
    made_by = shlex.join(["sgkit", "bench", "report", "--store", str(store_path),
                          "--out", str(out)])
    if taskography:
        text = render_taskography(store.results(), store.sessions(), figures,
                                  f"Taskography benchmark: {stem}", made_by)
    else:
        text = render(store.results(), store.sessions(), figures,
                      f"SGPlan benchmark: {stem}", ablate, made_by)
    page.write_text(text)
    return page
