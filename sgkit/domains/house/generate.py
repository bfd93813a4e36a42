"""Writing the house tasks as PDDL files, and checking that sgkit's planner solves them.

:func:`write_tasks` writes ``domain.pddl``, one problem per task under ``train/`` and
``test/`` and the index ``tasks.csv`` (written last, so a folder with an index is
complete); the files are the same bit for bit for the same seed. :func:`check_task` plans a
task with sgkit's default planner and validates the plan, recording the plan time and the
number of ground operators: the figures that show why houses need pruning or PLOI.
"""

from __future__ import annotations

import csv
import io
import time
from collections.abc import Iterable
from pathlib import Path

from ...errors import UsageError
from ...pddl import write_problem
from ..sgplan.generate import TaskCheck, plan_check
from .domain import domain_text, house_domain
from .tasks import SPLITS, TASK_TYPES, TaskSpec, generate_tasks, task_house, task_problem

INDEX = "tasks.csv"
COLUMNS = ("id", "split", "task_type", "k", "slots", "house", "floor_plans", "items",
           "objects", "problem")


def write_tasks(out: str | Path, seed: int = 0, limit: int | None = None,
                progress: bool = False) -> list[TaskSpec]:
    """Write the domain, the problems and ``tasks.csv`` of the task set into ``out``."""
    from ...progress import progress as progress_bar

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(domain_text())
    for split in SPLITS:
        (out / split).mkdir(exist_ok=True)
    specs = generate_tasks(seed, limit)
    rows = []
    for spec in progress_bar(specs, desc="writing house tasks", unit="task",
                             disable=not progress):
        problem = task_problem(spec)
        (out / spec.problem_file).write_text(write_problem(problem))
        rows.append(index_row(spec, len(problem.objects)))
    (out / INDEX).write_text(index_text(rows))
    return specs


def index_row(spec: TaskSpec, objects: int) -> tuple:
    """One row of ``tasks.csv`` (see :data:`COLUMNS`)."""
    house = task_house(spec)
    plans = " ".join(str(house[room]["floor_plan"]) for room in house.nodes("room"))
    kind = TASK_TYPES[spec.task_type]
    return (spec.id, spec.split, spec.task_type, kind.k, kind.slots, spec.house, plans,
            len(house.nodes("object")), objects, spec.problem_file)


def index_text(rows: Iterable[tuple]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    writer.writerows(rows)
    return buffer.getvalue()


def read_index(folder: str | Path) -> list[dict[str, str]]:
    """The rows of a task folder's ``tasks.csv``."""
    with open(Path(folder) / INDEX, newline="") as f:
        return list(csv.DictReader(f))


def check_task(spec: TaskSpec, timeout: float | None = 60.0) -> TaskCheck:
    """Plan the task with sgkit's default planner (lazy GBFS, h_FF) and validate the plan."""
    return plan_check(spec.id, spec.task_type, house_domain(), task_problem(spec), [], timeout)


def house_generate_command(out: Path, seed: int = 0, limit: int | None = None) -> int:
    """``sgkit house generate``: write the house task set; the exit code (0)."""
    out = Path(out)
    if limit is not None and limit < 1:
        raise UsageError(f"argument --limit: expected a positive number, got {limit}")
    if out.exists() and not out.is_dir():
        raise UsageError(f"argument --out: {out} is a file, expected a folder")
    start = time.perf_counter()
    specs = write_tasks(out, seed, limit, progress=True)
    houses = len({spec.house for spec in specs})
    print(f"wrote {len(specs)} house tasks in {houses} houses to {out} "
          f"in {time.perf_counter() - start:.1f} s")
    return 0
