"""Running the benchmark: every planner on every task, isolated, limited, checked, stored.

Thesis 4.1 gives every planner 10 seconds per task. A benchmark harness has to make that
limit hold whatever the planner does, and keep going when a planner misbehaves, so each
run (one planner on one task) is a separate process that:

* runs in its own session, so that on the time limit the whole process group is killed:
  Fast Downward's driver starts the translator and the search as children of its own;
* starts under a memory cap, ``RLIMIT_AS`` set by a tiny wrapper that then ``exec``'s the
  planner (thread-safe, unlike ``preexec_fn``, which matters under Dask's threaded
  workers), and a CPU-time cap a little above the time limit, so a planner orphaned by a
  killed benchmark still stops;
* is read afterwards into a reason: ``solved``, ``unsolvable`` (proven), ``failed`` (an
  incomplete search gave up), ``timeout``, ``memory``, ``crash``, or ``error`` when the task
  itself could not be read. A hang is a timeout, a segfault a crash, and the run goes on.

Then the plan is *not* trusted: :func:`sgkit.validate.validate_plan` replays it on the
lifted domain, and an invalid plan is recorded as ``invalid``, not solved. The replay also
measures the two metrics thesis 4.1 proposes, partial completion and do-no-harm (with the
constraints of :mod:`.harm`), and the task's ill-posedness (thesis 3.1.1) is recorded.

:func:`run_benchmark` runs many, one after another, on a local process pool (``jobs``) or
through Dask (:mod:`.cluster`), appending each record to the :class:`~.store.Store` as it
arrives and skipping the records already there, behind a progress bar.
"""

from __future__ import annotations

import math
import os
import platform
import shlex
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from datetime import datetime
from functools import cache
from pathlib import Path
from typing import Callable, Iterable, Iterator

import sgkit

from ..domains.sgplan import well_posed
from ..errors import PDDLError
from ..pddl import Domain, Problem, load_problem, planning_domain
from ..pddl.writer import write_domain, write_problem
from ..validate import parse_plan, validate_plan
from .harm import sgplan_constraints
from .planners import Answer, Finished, Planner
from .store import Record, Store
from .tasks import BenchTask

DEFAULT_TIMEOUT = 10.0       # seconds, wall-clock, as in thesis 4.1
DEFAULT_MEMORY_MB = 2048
CPU_SLACK = 5                # CPU seconds above the time limit before RLIMIT_CPU stops a run

# Set the limits, then become the planner: argv is memory bytes, CPU seconds, command...
LIMITED = ("import os, resource, sys\n"
           "memory, cpu = int(sys.argv[1]), int(sys.argv[2])\n"
           "resource.setrlimit(resource.RLIMIT_AS, (memory, memory))\n"
           "resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))\n"
           "os.execvp(sys.argv[3], sys.argv[3:])\n")


@dataclass(frozen=True)
class Run:
    """One planner on one task with its limits: the unit of work sent to a worker."""

    planner: Planner
    task: BenchTask
    timeout: float = DEFAULT_TIMEOUT
    memory_mb: int = DEFAULT_MEMORY_MB

    @property
    def key(self) -> tuple[str, str]:
        return self.planner.name, self.task.id


# --- one run ---------------------------------------------------------------------------------

def limited(command: list[str], timeout: float, memory_mb: int) -> list[str]:
    """``command`` behind the wrapper that sets its memory and CPU-time limits."""
    return [sys.executable, "-c", LIMITED, str(memory_mb * 2**20),
            str(math.ceil(timeout) + CPU_SLACK), *command]


def execute(command: list[str], folder: Path, timeout: float,
            memory_mb: int | None) -> Finished | None:
    """Run ``command`` in ``folder`` under the limits; None if it hit the time limit.

    Whatever stops the wait (the limit, or a KeyboardInterrupt in this process), the
    planner's process group is killed: no planner outlives its run. With ``memory_mb``
    None the command runs as it is, under the time limit only: a speed comparison
    (:mod:`.speed`) times the planner's process alone, not the wrapper's Python start-up.
    """
    wrapped = command if memory_mb is None else limited(command, timeout, memory_mb)
    process = subprocess.Popen(wrapped, cwd=folder,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True)
    try:
        stdout, stderr = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        kill_group(process)
        return None
    except BaseException:
        kill_group(process)
        raise
    return Finished(process.returncode, stdout, stderr, folder)


def kill_group(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.communicate()


@cache
def parsed_domain(path: str) -> Domain:
    """The domain (PDDLGym action predicates removed), parsed once per worker process."""
    return planning_domain(path)


def read_task(task: BenchTask) -> tuple[Domain, Problem]:
    domain = parsed_domain(task.domain)
    return domain, load_problem(task.problem, domain)


def ask(planner: Planner, domain: Path, problem: Path, folder: Path, timeout: float,
        memory_mb: int | None) -> tuple[Answer, float]:
    """``planner``'s answer on two PDDL files, run in ``folder`` under the limits (see
    :func:`execute`), and the wall-clock seconds it took (preparing its files included)."""
    start = time.perf_counter()
    files = planner.prepare(domain, problem, folder)
    done = execute(planner.command(*files), folder, timeout, memory_mb)
    wall = time.perf_counter() - start
    return (Answer("timeout") if done is None else planner.answer(done)), wall


def run_one(run: Run) -> Record:
    """Run, time and judge one planner on one task; never raises for a planner's fault."""
    with tempfile.TemporaryDirectory(prefix="sgkit-bench-") as name:
        start = time.perf_counter()
        try:
            answer, wall = ask(run.planner, Path(run.task.domain), Path(run.task.problem),
                               Path(name), run.timeout, run.memory_mb)
        except OSError as error:
            return record(run, Answer("error", note=str(error)), time.perf_counter() - start)
    return record(run, answer, wall)


def record(run: Run, answer: Answer, wall: float) -> Record:
    """The store record of a run: the planner's answer, checked by the validator."""
    fields: Record = {
        "kind": "result", "planner": run.planner.name, "task": run.task.id,
        "split": run.task.split, "task_type": run.task.task_type,
        "reason": answer.reason, "solved": False, "valid": None, "time": answer.time,
        "wall_time": wall, "length": None, "cost": None, "expansions": answer.expansions,
        "failure": answer.note or None, "partial_completion": None, "harms": [],
        "harm_checks": 0, "ill_posed": [], "timeout": run.timeout,
        "memory_mb": run.memory_mb, "sgkit_version": sgkit.__version__,
        "planner_version": run.planner.version(),
    }
    try:
        domain, problem = read_task(run.task)
    except (OSError, PDDLError) as error:
        return fields | {"reason": "error", "failure": str(error)}
    constraints = sgplan_constraints(problem)
    fields["ill_posed"] = well_posed(domain, problem)
    fields["harm_checks"] = len(constraints)
    steps: list[str] = []
    if answer.plan is not None:
        try:
            steps = parse_plan(answer.plan, f"{run.planner.name}'s plan")
        except PDDLError as error:
            return fields | {"reason": "invalid", "valid": False, "failure": str(error),
                             "partial_completion": validate_plan(domain, problem, [])
                             .partial_completion}
    report = validate_plan(domain, problem, steps, constraints)
    fields["partial_completion"] = report.partial_completion
    if answer.plan is None:
        return fields
    fields |= {"valid": report.valid, "length": len(steps), "cost": report.cost,
               "harms": report.harms}
    if not report.valid:
        return fields | {"reason": "invalid", "failure": report.failure}
    return fields | {"solved": answer.reason == "solved"}


# --- a peer on a problem in memory --------------------------------------------------------

@dataclass
class PeerResult:
    """A peer planner's outcome on a problem in memory (:func:`solve_with_peer`).

    sgkit never grounds the task a peer plans, so the plan is text: ``actions`` are its
    steps as ``(action arg ...)`` strings, already validated on the problem, and ``cost``
    is the validator's. ``reason`` is a :class:`~.planners.Answer`'s, or ``"invalid"``
    for a plan the validator rejects. ``search_time`` is the whole run (the peer's parsing
    and translation included) and ``expanded`` the expansions the peer reports. It reads
    like a :class:`~sgkit.search.result.PlanResult`, so a peer can be the planner of a
    guided method (:mod:`sgkit.learning.planners`' ``solver``); the counters a peer does not
    report (generated, evaluated, grounding time, frontier) read 0.
    """

    solved: bool
    reason: str
    actions: list[str] = field(default_factory=list)
    cost: float = 0.0
    search_time: float = 0.0
    expanded: int = 0
    generated = evaluated = peak_frontier = 0
    ground_time = 0.0

    @property
    def length(self) -> int:
        return len(self.actions)


def solve_with_peer(planner: Planner, domain: Domain, problem: Problem,
                    timeout: float | None = DEFAULT_TIMEOUT,
                    memory_mb: int = DEFAULT_MEMORY_MB) -> PeerResult:
    """Run ``planner`` on a parsed problem (a reduced one, say), isolated and limited as
    :func:`run_one` runs it on files, and validate its plan on ``problem``.

    The PDDL is written to a temporary folder. The result's ``search_time`` is the whole
    run, the peer's parsing and translation included (as ``wall_time`` in the benchmark
    store). A plan the validator rejects is ``"invalid"``, not solved.
    """
    if reason := planner.missing():
        raise RuntimeError(f"{planner.name} cannot run here: {reason}")
    with tempfile.TemporaryDirectory(prefix="sgkit-peer-") as name:
        folder = Path(name)
        (folder / "domain.pddl").write_text(write_domain(domain))
        (folder / "problem.pddl").write_text(write_problem(problem))
        answer, wall = ask(planner, folder / "domain.pddl", folder / "problem.pddl", folder,
                           3600.0 if timeout is None else timeout, memory_mb)
    result = PeerResult(False, answer.reason, search_time=wall, expanded=answer.expansions or 0)
    if answer.plan is None:
        return result
    try:
        steps = parse_plan(answer.plan, f"{planner.name}'s plan")
    except PDDLError:
        result.reason = "invalid"
        return result
    report = validate_plan(domain, problem, steps)
    if not report.valid:
        result.reason = "invalid"
        return result
    result.solved, result.actions, result.cost = answer.reason == "solved", steps, report.cost
    return result


# --- many runs -------------------------------------------------------------------------------

def plan_runs(tasks: list[BenchTask], planners: list[Planner], timeout: float = DEFAULT_TIMEOUT,
              memory_mb: int = DEFAULT_MEMORY_MB) -> tuple[list[Run], list[str]]:
    """Every planner on every task, task by task (so an interrupted benchmark has all the
    planners on the tasks it reached), and notes on the pairs left out because the planner
    does not run on the domain (pyperplan on SGPlan, PLOI without a checkpoint for it)."""
    runs, skipped = [], {}
    for task in tasks:
        for planner in planners:
            domain = parsed_domain(task.domain)
            if planner.supports(domain):
                runs.append(Run(planner, task, timeout, memory_mb))
            else:
                why = planner.why_not(domain)
                skipped[planner.name, why] = skipped.get((planner.name, why), 0) + 1
    notes = [f"{name} skipped on {count} task(s): {why}"
             for (name, why), count in skipped.items()]
    return runs, notes


def local_results(runs: list[Run], jobs: int = 1) -> Iterator[Record]:
    """Records in the order they finish, from ``jobs`` worker processes (or this one)."""
    if jobs <= 1:
        yield from map(run_one, runs)
        return
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_one, run) for run in runs]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


Dispatch = Callable[[list[Run]], Iterable[Record]]


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        cpu = next((line.split(":", 1)[1].strip() for line in cpuinfo.read_text().splitlines()
                    if line.startswith("model name")), cpu)
    return f"{os.cpu_count()} CPUs ({cpu}), Python {platform.python_version()}"


def load_average() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()] if hasattr(os, "getloadavg") else []


def run_benchmark(runs: list[Run], store: Store, dispatch: Dispatch | None = None,
                  argv: list[str] | None = None, progress: bool = True,
                  settings: Record | None = None) -> dict[str, int]:
    """Run what the store does not have yet, appending each record as it arrives.

    ``dispatch`` turns runs into records (default: this process); the store is written only
    here, by one process, so records never interleave. Returns counts for a summary line.
    """
    from ..progress import progress as progress_bar

    done = store.done()
    todo = [run for run in runs if run.key not in done]
    started = time.time()
    store.append({"kind": "session", "started": datetime.now().isoformat(timespec="seconds"),
                  "command": shlex.join(["sgkit", "bench", "run", *(argv or [])]),
                  "machine": machine(), "load_average": load_average(),
                  "runs": len(runs), "todo": len(todo), **(settings or {})})
    wanted = {run.key for run in runs}
    solved = sum(r["solved"] for r in store.results() if (r["planner"], r["task"]) in wanted)
    bar = progress_bar(total=len(runs), initial=len(runs) - len(todo), unit="run",
                       disable=not progress, dynamic_ncols=True)
    bar.set_postfix(solved=solved, refresh=False)
    ran = 0
    try:
        for result in (dispatch or local_results)(todo):
            store.append(result)
            ran += 1
            solved += result["solved"]
            bar.update()
            bar.set_postfix(solved=solved, refresh=False)
    finally:
        bar.close()
    store.append({"kind": "session-end", "elapsed": round(time.time() - started, 2),
                  "ran": ran, "load_average": load_average()})
    return {"runs": len(runs), "skipped": len(runs) - len(todo), "ran": ran, "solved": solved}
