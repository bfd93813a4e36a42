"""Running planning methods side by side on a set of problems (thesis 4.2's tables).

Every row of Tables 7-11 is a *method* (the plain planner, random guidance, PLOI, GAT, ...)
run on the same test problems under the same time limit. A method here is any function
``(domain, problem, timeout) -> Attempt`` (a PlanResult, or a peer's
:class:`~.runner.PeerResult`); :func:`run` times each method on each problem
and :func:`summary` reduces the rows to the thesis's columns: mean time, its standard
deviation, failure rate and plan length. Time is wall-clock around the whole method, so a
guided method pays for its inference and for every failed attempt.

On scene graphs a further row is rule-based pruning (:func:`pruned`, Taskography's SCRUB
as :mod:`sgkit.scenegraph.prune` writes it): the hand-written rival of a learned scorer;
:func:`agenda` plans a conjunctive goal fact by fact over any scorer.
"""

from __future__ import annotations

import resource
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace

import pandas as pd

from ..learning.guidance import Scorer, pruning_scorer
from ..learning.planners import (PLANNERS, Attempt, GuidedResult, GuideOptions, Solver,
                                 goal_agenda)
from ..pddl import Domain, Problem
from ..planner import solve
from ..progress import progress as progress_bar
from ..search.result import Budget
from ..validate import validate_plan
from .planners import planners
from .runner import solve_with_peer

Method = Solver    # a row of a table plans as a planner does: (domain, problem, timeout)


def plain() -> Method:
    """The planner on the full problem: every table's first row."""
    return lambda domain, problem, timeout: solve(domain, problem, timeout=timeout)


def peer(name: str) -> Method:
    """A peer planner of :mod:`sgkit.bench.planners` (``"fd-classic"``: Fast Downward, lazy
    greedy h_FF, the thesis's plain planner) on the problem, end to end, its plan validated.

    As a planner row it is the thesis's baseline; as ``guided(..., solver=peer(name))`` it
    plans PLOI's reduced problems, the configuration the thesis measured.
    """
    planner = planners([name])[0]
    return lambda domain, problem, timeout: solve_with_peer(planner, domain, problem, timeout)


def peer_missing(name: str) -> str | None:
    """Why the peer planner ``name`` cannot run on this machine (one line), or None."""
    return planners([name])[0].missing()


def guided(scorer: Scorer, mode: str = "incremental", **options) -> Method:
    """Score the objects with ``scorer``, then plan with one of
    :mod:`sgkit.learning.planners`' modes.

    ``options`` are :class:`~sgkit.learning.planners.GuideOptions` fields: ``gamma``
    (incremental, hierarchical), ``threshold`` (one-shot), ``k`` (top-k), ``solver`` (what
    plans the reduced problems: :func:`peer`); the time limit is the method's ``timeout``
    argument, spent through one Budget on scoring and planning.
    The scorer's time is recorded as ``inference_time``.
    """
    if mode not in PLANNERS:
        raise ValueError(f"unknown mode '{mode}': choose one of {', '.join(PLANNERS)}")
    settings = GuideOptions(**options)

    def method(domain: Domain, problem: Problem, timeout: float | None) -> GuidedResult:
        budget = Budget(timeout)
        scores = scorer(domain, problem)
        inference = budget.elapsed()
        result = PLANNERS[mode](domain, problem, scores, options=settings.within(budget))
        result.inference_time = inference
        return result
    return method


def pruned() -> Method:
    """SCRUB: prune the problem by the scene graph's rules, then plan once, no recourse.

    This is the one-shot planner over the 0/1 scores of
    :func:`~sgkit.learning.guidance.pruning_scorer`, so the reduced plan is validated on the
    full problem like every guided plan, and the pruning time is recorded as its
    ``inference_time``.
    """
    return guided(pruning_scorer(), "one-shot", threshold=1.0)


def agenda(scorer: Scorer, **options) -> Method:
    """Goal facts one at a time (:func:`~sgkit.learning.planners.goal_agenda`), ``scorer``
    called for every step's goal; ``options`` (``gamma``) are GuideOptions fields."""
    settings = GuideOptions(**options)

    def method(domain: Domain, problem: Problem, timeout: float | None) -> GuidedResult:
        return goal_agenda(domain, problem, scorer, options=replace(settings, timeout=timeout))
    return method


def run(methods: Mapping[str, Method], domain: Domain, problems: Sequence[Problem],
        timeout: float | None = 60.0, progress: bool = True) -> pd.DataFrame:
    """One row per method x problem, the methods interleaved problem by problem so that
    a change in the machine's load touches all of them alike.

    Besides wall-clock time (``time_s``, the thesis's measure) each row has the CPU time
    (``cpu_s``) of this process and of the peer planners it ran: on a shared machine a busy
    neighbour stretches the first, hardly the second, so the two together tell slowness
    from interference.
    """
    rows = []
    bar = progress_bar(total=len(methods) * len(problems), disable=not progress, desc="runs")
    for problem in problems:
        for name, method in methods.items():
            start, cpu = time.perf_counter(), cpu_seconds()
            result = method(domain, problem, timeout)
            elapsed = time.perf_counter() - start
            rows.append(row(name, domain, problem, result, elapsed))
            rows[-1]["cpu_s"] = cpu_seconds() - cpu
            bar.update()
    bar.close()
    return pd.DataFrame(rows)


def median_run(methods: Mapping[str, Method], domain: Domain, problems: Sequence[Problem],
               timeout: float | None, repeat: int) -> pd.DataFrame:
    """:func:`run` ``repeat`` times; per method and problem, the run of median wall-clock
    time (the upper one of an even count), with ``repeats`` saying how many.

    The machine is shared: one run of a 0.3 s method can take three times as long when a
    neighbour's job starts. Every repetition does the same work (the methods are
    deterministic), so the median keeps the measurement and drops the interference.
    """
    runs = pd.concat([run(methods, domain, problems, timeout) for _ in range(repeat)],
                     ignore_index=True)
    runs["position"] = runs.index % (len(runs) // repeat)     # the same in every run
    rank = runs.groupby("position")["time_s"].rank(method="first")
    picked = runs[rank == repeat // 2 + 1].sort_values("position")
    return picked.drop(columns="position").assign(repeats=repeat).reset_index(drop=True)


def children_cpu_seconds() -> float:
    """CPU time (user and system) of this process's children that have ended."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return children.ru_utime + children.ru_stime


def cpu_seconds() -> float:
    """CPU time of this process and of its children that have ended (peer planners)."""
    return time.process_time() + children_cpu_seconds()


def row(method: str, domain: Domain, problem: Problem, result: Attempt,
        elapsed: float) -> dict:
    """The columns every experiment records (``benchmarks/results/*.csv``).

    ``ground_s`` and ``search_s`` split the planner's part of ``time_s`` (summed over a
    guided method's attempts), so a report can say where a slow method's time went;
    ``evaluated`` (heuristic evaluations) turns search time into time per evaluation.
    ``valid`` is the independent validator's verdict on the plan, replayed on the full
    problem after the clock stopped (None without a plan): guided and peer planners check
    their plans already, the plain planner does not, and a table claims valid plans for all.
    """
    is_guided = isinstance(result, GuidedResult)
    return {
        "method": method,
        "problem": problem.name,
        "objects_total": len(problem.objects),
        "solved": result.solved,
        "reason": result.reason,
        "time_s": elapsed,
        "inference_s": result.inference_time if is_guided else 0.0,
        "ground_s": result.ground_time,
        "search_s": result.search_time,
        "evaluated": result.evaluated,
        "plan_length": len(result.actions) if result.solved else None,
        "valid": (validate_plan(domain, problem, result.actions).valid if result.solved
                  else None),
        "objects_used": result.objects_used if is_guided else len(problem.objects),
        "iterations": result.iterations if is_guided else 1,
    }


def summary(rows: pd.DataFrame) -> pd.DataFrame:
    """Per method, in the order first run: the thesis's columns.

    Time is the mean over *all* problems (a failure costs what it took, up to the limit),
    as the thesis's "time per problem"; plan length is over solved problems only.
    """
    grouped = rows.groupby("method", sort=False)
    return pd.DataFrame({
        "solved": grouped["solved"].sum().astype(int),
        "problems": grouped["solved"].count(),
        "failure rate": 1.0 - grouped["solved"].mean(),
        "time mean (s)": grouped["time_s"].mean(),
        "time std (s)": grouped["time_s"].std(ddof=0),
        "plan length": grouped["plan_length"].mean(),
        "objects used": grouped["objects_used"].mean(),
    })


def top_k_success(rows: pd.DataFrame) -> pd.DataFrame:
    """Thesis Figure 19's numbers: per K (the index) and scorer (the columns), the share of
    problems that one top-K attempt solved.

    ``rows`` are :func:`run`'s, for methods named ``"top-<K> <scorer>"`` (as
    ``benchmarks/learning_blocks_large.py`` names them); rows of other methods are ignored.
    """
    parts = rows["method"].str.extract(r"^top-(\d+) (.+)$")
    topk = rows.assign(K=parts[0], scorer=parts[1]).dropna(subset=["K"])
    return topk.astype({"K": int}).pivot_table(index="K", columns="scorer", values="solved",
                                               aggfunc="mean")
