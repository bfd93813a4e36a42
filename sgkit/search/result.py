"""What every search returns, and the limits every search honours."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from ..grounding.task import Operator


@dataclass
class PlanResult:
    """The outcome of one search: the plan (if any) and how much work finding it took.

    ``reason`` is ``"solved"``, ``"unsolvable"`` (the search space was exhausted: proven),
    ``"timeout"``, ``"node-limit"`` or, for incomplete strategies such as enforced
    hill-climbing, ``"failed"`` (gave up without a proof).

    The plan comes in two forms: ``plan`` is the ground :class:`Operator` sequence the
    search found (what a successor generator applies, with the goal-test steps that a
    compiled goal adds), ``actions`` the same plan as ``(action arg ...)`` strings without
    those steps (what a plan file, the validator and a reader see); ``length`` counts
    ``actions``. An external planner's plan is text only and has its own result type
    (:class:`sgkit.bench.runner.PeerResult`).
    """

    solved: bool
    plan: list[Operator] = field(default_factory=list)
    reason: str = "solved"
    expanded: int = 0
    generated: int = 0
    evaluated: int = 0
    search_time: float = 0.0
    peak_frontier: int = 0
    ground_time: float = 0.0

    @property
    def actions(self) -> list[str]:
        """The plan as ``(action args)`` strings, without compiled goal-test steps."""
        return [op.name for op in self.plan if not op.is_goal_test]

    @property
    def length(self) -> int:
        return len(self.actions)

    @property
    def cost(self) -> float:
        return sum(op.cost for op in self.plan)


class Budget:
    """A time limit and a node (expansion) limit, checked by searches as they expand.

    ``exceeded`` returns the reason to stop (``"timeout"`` or ``"node-limit"``) or None.
    """

    def __init__(self, time_limit: float | None = None, node_limit: int | None = None) -> None:
        self.start = time.perf_counter()
        self.deadline = None if time_limit is None else self.start + time_limit
        self.node_limit = node_limit

    def exceeded(self, expanded: int) -> str | None:
        if self.node_limit is not None and expanded >= self.node_limit:
            return "node-limit"
        if self.deadline is not None and time.perf_counter() > self.deadline:
            return "timeout"
        return None

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def remaining(self) -> float | None:
        """Seconds left of the time limit (0 once it has passed), None without a limit: what
        a run that spends one budget over several searches gives the next one."""
        return None if self.deadline is None else max(0.0, self.deadline - time.perf_counter())

    def out_of_time(self) -> bool:
        return self.deadline is not None and time.perf_counter() >= self.deadline
