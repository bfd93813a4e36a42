"""The whole pipeline in one call: parse, ground, search (thesis 2.1-2.3, Figure 4's phases).

``solve_files`` is what ``sgkit plan`` runs; ``solve`` does the same on parsed values, for
notebooks and for the learning code, which builds reduced problems in memory.
"""

from __future__ import annotations

import time
from pathlib import Path

from .errors import GroundingLimit
from .grounding import Task, ground
from .heuristics import make_heuristic
from .pddl import Domain, Problem, load
from .search import TAKES_HEURISTIC, search
from .search.result import Budget, PlanResult

#: The default search: LAMA's first iteration (:mod:`sgkit.search.lama`), as Fast Downward's
#: ``lama-first``. Measured against lazy greedy best-first search with h_FF, the default
#: before it (``benchmarks/lama_fidelity.md``, loaded, 60 s each): 16 of 16 Taskography
#: problems solved against 8, all 8 problems of ``tests/data/ipc`` against 6 (lazy GBFS
#: times out on barman and visitall), and fewer expansions on Blocks of 50 and 100 (117
#: against 114 on 20 blocks).
DEFAULT_SEARCH = "lama"
#: The search of each reduced problem in guided planning (PLOI, thesis 4.2): lazy greedy
#: best-first search with h_FF, what the committed PLOI and GAT tables were measured with
#: (a guided run may ask for any other, as ``ploi-agenda`` asks for lama).
GUIDED_SEARCH = "lazy-gbfs"
DEFAULT_HEURISTIC = "ff"


def solve_task(task: Task, strategy: str = DEFAULT_SEARCH, heuristic: str = DEFAULT_HEURISTIC,
               timeout: float | None = None, node_limit: int | None = None) -> PlanResult:
    """Search a ground task with a strategy and heuristic given by name.

    Strategies that take no heuristic (bfs, ucs, regression) ignore ``heuristic``.
    """
    h = make_heuristic(heuristic, task) if strategy in TAKES_HEURISTIC else None
    return search(task, strategy, h, Budget(timeout, node_limit))


def solve(domain: Domain, problem: Problem, strategy: str = DEFAULT_SEARCH,
          heuristic: str = DEFAULT_HEURISTIC, timeout: float | None = None,
          node_limit: int | None = None) -> PlanResult:
    """Ground and search; the result's ``ground_time`` says how long grounding took.

    The time limit covers grounding and search together, as a planner's does; a grounding
    that runs out of time or memory ends in an unsolved result whose reason says so.
    """
    start = time.perf_counter()
    try:
        task = ground(domain, problem, timeout)
    except GroundingLimit as limit:
        return PlanResult(False, reason=limit.reason, ground_time=time.perf_counter() - start)
    ground_time = time.perf_counter() - start
    remaining = None if timeout is None else max(0.0, timeout - ground_time)
    result = solve_task(task, strategy, heuristic, remaining, node_limit)
    result.ground_time = ground_time
    return result


def solve_files(domain_file: str | Path, problem_file: str | Path, **options) -> PlanResult:
    """Parse two PDDL files (PDDLGym action predicates are dropped) and :func:`solve`."""
    domain, problem = load(domain_file, problem_file)
    return solve(domain, problem, **options)
