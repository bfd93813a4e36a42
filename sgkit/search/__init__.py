"""Search strategies: how a planner walks the state space of a ground task (thesis 2.3).

Thesis 2.3 lists the classic strategies, and stresses that what a planner guarantees comes
from the *pair* of search strategy and heuristic. One module per family:

==============  ==========================================  =========  =====================
name            strategy                                    complete?  optimal?
==============  ==========================================  =========  =====================
``bfs``         breadth-first search (``uninformed``)       yes        in plan length
``ucs``         uniform-cost search, Dijkstra               yes        yes
``astar``       A* (``best_first``)                         yes        with admissible h
``wastar``      weighted A*, w = 5                          yes        within factor w
``gbfs``        eager greedy best-first                     yes        no
``lazy-gbfs``   lazy greedy best-first, preferred operators yes        no
``lama``        lazy greedy, h_FF + h_LM (``lama``)         yes        no
``ehc``         enforced hill-climbing, FF (``hill_climb``) no         no
``hc``          steepest-ascent hill-climbing               no         no
``idastar``     iterative-deepening A* (``idastar``)        yes        with admissible h
``regression``  backward search over partial states, HSPr   yes*       no (A* option: yes)
==============  ==========================================  =========  =====================

"Complete" here means: on a finite state space, finds a plan if one exists and otherwise
returns ``reason="unsolvable"`` (provided the heuristic reports ``math.inf`` only for real
dead ends). The asterisk: regression is complete on tasks without conditional effects;
with them it may miss plans, and says ``"failed"`` instead of ``"unsolvable"``. Every
strategy returns a :class:`PlanResult`, honours a :class:`Budget`, and breaks ties
first-in first-out, so the same task gives the same plan every time.
"""

from __future__ import annotations

from typing import Callable

from ..grounding.ground import without_garbage_collector
from ..grounding.task import Task
from ..heuristics.base import Heuristic
from .best_first import astar, greedy_best_first, lazy_greedy_best_first, weighted_astar
from .hill_climbing import enforced_hill_climbing, hill_climbing
from .idastar import iterative_deepening_astar
from .lama import lama
from .regression import RegressionResult, regress, regression_plan
from .result import Budget, PlanResult
from .uninformed import breadth_first_search, uniform_cost_search

SEARCHES: dict[str, Callable[..., PlanResult]] = {
    "bfs": breadth_first_search,
    "ucs": uniform_cost_search,
    "astar": astar,
    "wastar": weighted_astar,
    "gbfs": greedy_best_first,
    "lazy-gbfs": lazy_greedy_best_first,
    "lama": lama,
    "ehc": enforced_hill_climbing,
    "hc": hill_climbing,
    "idastar": iterative_deepening_astar,
    "regression": regression_plan,
}
#: The strategies that take a (forward) heuristic. The others take none: ``bfs`` and ``ucs``
#: are uninformed, ``regression`` builds its own estimate from the initial state, ``lama``
#: always uses its pair, h_FF and the landmark count.
TAKES_HEURISTIC = frozenset({"astar", "wastar", "gbfs", "lazy-gbfs", "ehc", "hc", "idastar"})


def search(task: Task, strategy: str, heuristic: Heuristic | None = None,
           budget: Budget | None = None) -> PlanResult:
    """Run the strategy called ``strategy`` (a key of :data:`SEARCHES`) on ``task``.

    A strategy in :data:`TAKES_HEURISTIC` given no heuristic uses its own default: ``Blind``
    for the optimal ones (astar, wastar, idastar), so that they stay optimal, and
    ``GoalCount`` for the greedy and local ones. Passing a heuristic to a strategy that
    cannot use one is an error rather than being silently ignored.
    """
    if strategy not in SEARCHES:
        raise ValueError(f"unknown search strategy '{strategy}': choose one of "
                         f"{', '.join(SEARCHES)}")
    if strategy not in TAKES_HEURISTIC and heuristic is not None:
        raise ValueError(f"search strategy '{strategy}' takes no heuristic; pass None, or "
                         f"choose one of {', '.join(sorted(TAKES_HEURISTIC))}")
    with without_garbage_collector():
        if strategy in TAKES_HEURISTIC:
            return SEARCHES[strategy](task, heuristic, budget)
        return SEARCHES[strategy](task, budget)


__all__ = [
    "Budget", "PlanResult", "RegressionResult", "SEARCHES", "TAKES_HEURISTIC", "astar",
    "breadth_first_search", "enforced_hill_climbing", "greedy_best_first", "hill_climbing",
    "iterative_deepening_astar", "lama", "lazy_greedy_best_first", "regress", "regression_plan",
    "search", "uniform_cost_search", "weighted_astar",
]
