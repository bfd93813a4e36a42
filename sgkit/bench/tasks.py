"""Which tasks a benchmark runs: a task folder, filters and a stratified sample (thesis 4.1).

A *task folder* is what ``sgkit sgplan generate`` writes: ``domain.pddl``, one problem file
per task and an index ``tasks.csv`` whose rows give each task's ``id``, ``split``,
``task_type`` and ``problem`` file. Any folder laid out so can be benchmarked (the tests use
a small Blocks one), and every planner reads the same files.

Running all 7080 SGPlan tasks with every planner takes hours; the thesis's tables only need
their *shape*, which a sample shows if it keeps every cell of the split x task type grid.
:func:`stratified_sample` therefore takes ``n`` tasks of each task type and shares them out
as evenly as it can over the splits that have that type, so the rare splits (validation has
19 LoiL tasks, train 692) are as well represented as train; a split with fewer tasks than
its share gives the rest to the others. The choice inside each cell is random but seeded.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path

from ..domains import taskography
from ..domains.sgplan import read_index, task_folder


@dataclass(frozen=True)
class BenchTask:
    """One benchmark task: its place in the grid and the files a planner reads."""

    id: str
    split: str
    task_type: str
    domain: str
    problem: str


def load_tasks(folder: str | Path | None = None) -> list[BenchTask]:
    """The tasks of a task folder, in index order; by default SGPlan's seed-0 folder,
    which is generated on first use."""
    folder = Path(folder) if folder is not None else task_folder(0)
    if not (folder / "tasks.csv").is_file():
        raise FileNotFoundError(f"{folder} is not a task folder: it has no tasks.csv "
                                "(write one with `sgkit sgplan generate --out DIR`)")
    domain = str((folder / "domain.pddl").resolve())
    return [BenchTask(row["id"], row["split"], row["task_type"], domain,
                      str((folder / row["problem"]).resolve()))
            for row in read_index(folder)]


def taskography_tasks(domains: list[str] | None = None, split: str = "train", skip: int = 0
                      ) -> list[BenchTask]:
    """The imported Taskography problems of ``domains`` (default: all eight) in one split,
    as benchmark tasks, less the first ``skip`` of each domain. Each domain is a "task
    type" of the report, so the tables have a row per domain as Taskography's do; the task
    id names domain, split and problem."""
    tasks = []
    for name in domains or taskography.DOMAINS:
        domain = str(taskography.domain_path(name).resolve())
        for path in taskography.problem_paths(name, split)[skip:]:
            tasks.append(BenchTask(f"{name}/{split}/{path.stem}", split, name, domain,
                                   str(path.resolve())))
    return tasks


def select(tasks: list[BenchTask], splits: list[str] | None = None,
           task_types: list[str] | None = None, limit: int | None = None) -> list[BenchTask]:
    """The tasks of the given splits and types; with ``limit``, the first ``limit`` of each
    split and type (as ``sgkit sgplan generate --limit`` writes them)."""
    for name, wanted, present in (
            ("split", splits, dict.fromkeys(t.split for t in tasks)),
            ("task type", task_types, dict.fromkeys(t.task_type for t in tasks))):
        unknown = [w for w in wanted or () if w not in present]
        if unknown:
            raise ValueError(f"no {name} {', '.join(unknown)} among the tasks; "
                             f"they have {', '.join(present)}")
    chosen = [t for t in tasks if (not splits or t.split in splits)
              and (not task_types or t.task_type in task_types)]
    if limit is None:
        return chosen
    taken: dict[tuple[str, str], int] = {}
    kept = []
    for task in chosen:
        cell = (task.split, task.task_type)
        if taken.get(cell, 0) < limit:
            taken[cell] = taken.get(cell, 0) + 1
            kept.append(task)
    return kept


def shares(n: int, sizes: list[int]) -> list[int]:
    """``n`` shared as evenly as possible among cells of the given sizes, none over its size.

    Water-filling: each round gives every cell that still has room an equal part of what is
    left (the first cells get the remainder), until ``n`` is given out or all cells are full.
    """
    given = [0] * len(sizes)
    left = min(n, sum(sizes))
    while left:
        open_cells = [i for i, size in enumerate(sizes) if given[i] < size]
        part, extra = divmod(left, len(open_cells))
        for rank, i in enumerate(open_cells):
            more = min(part + (rank < extra), sizes[i] - given[i])
            given[i] += more
            left -= more
    return given


def stratified_sample(tasks: list[BenchTask], n: int, seed: int = 0) -> list[BenchTask]:
    """``n`` tasks of each task type (or all it has), spread evenly over the splits.

    The result keeps the tasks' index order, and the same ``seed`` gives the same sample.
    """
    cells: dict[tuple[str, str], list[BenchTask]] = {}
    for task in tasks:
        cells.setdefault((task.task_type, task.split), []).append(task)
    chosen: set[str] = set()
    for task_type in dict.fromkeys(t.task_type for t in tasks):
        keys = [key for key in cells if key[0] == task_type]
        for key, count in zip(keys, shares(n, [len(cells[key]) for key in keys])):
            rng = random.Random(f"sgkit.bench/{seed}/{key[1]}/{key[0]}")
            chosen.update(t.id for t in rng.sample(cells[key], count))
    return [t for t in tasks if t.id in chosen]
