"""Grading assignment 1: a student's h_add against sgkit's (thesis 2.3, HSP).

``check_h_add(h_add)`` calls the student's ``h_add(task, state)`` on states of practice
problems, or of the instructor's held-out ones (``check_h_add(h_add, **instructor("h_add"))``,
:mod:`.problems`), and compares every value with :class:`sgkit.heuristics.relaxation.HAdd`.
h_add has one right answer per state, the least fixed point of its cost equations, so the
comparison is exact up to rounding. While the student's function runs, every function of
:mod:`sgkit.heuristics` refuses to run (:mod:`.guard`): ``HAdd(task)(state)`` is no answer.

When a value is wrong, the hint names the likely mistake by recognising the wrong answer:
the same states are scored with h_max, with h_FF and with h_add ignoring action costs, and a
student's values that match one of those are that mistake.
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from typing import Callable, Sequence

from ..grounding.task import Operator, State, Task
from ..heuristics.relaxation import HAdd, HFF, HMax
from ..search import greedy_best_first
from .guard import forbidden_functions
from .problems import PRACTICE_SEED, heuristic_problems, sample_states
from .report import Report, attempt

StudentHeuristic = Callable[[Task, State], float]
STATES = 6                  # states per problem
TOLERANCE = 1e-6


def _close(a: float, b: float) -> bool:
    return a == b or math.isclose(a, b, rel_tol=TOLERANCE, abs_tol=TOLERANCE)


def _all_close(got: Sequence[float], expected: Sequence[float]) -> bool:
    return len(got) == len(expected) and all(_close(g, e) for g, e in zip(got, expected))


def _values(values: Sequence[float]) -> str:
    return ", ".join(f"{value:g}" for value in values)


def unit_cost(task: Task) -> Task:
    """The same task with every operator costing 1 (to recognise ignored costs)."""
    return replace(task, operators=[op.with_cost(1.0) for op in task.operators])


def unreachable_task() -> Task:
    """Three facts; the goal (b) needs (c), which nothing adds: h_add must be infinite."""
    needs_c = Operator("(make-b)", pre=frozenset({2}), add=frozenset({1}), delete=frozenset())
    makes_a = Operator("(make-a)", pre=frozenset(), add=frozenset({0}), delete=frozenset())
    return Task("unreachable", ["(a)", "(b)", "(c)"], frozenset(), frozenset({1}),
                [makes_a, needs_c])


def _hint(task: Task, states: list[State], got: list[float], expected: list[float]) -> str:
    """Name the mistake that explains the student's values, if a known one does."""
    if any(math.isinf(g) and not math.isinf(e) for g, e in zip(got, expected)):
        return ("a reachable goal fact got no cost: keep passing over the operators until "
                "no cost changes")
    if any(math.isinf(e) and not math.isinf(g) for g, e in zip(got, expected)):
        return "a goal fact nothing can add must cost math.inf, and so must the sum"
    if _all_close(got, [HMax(task)(s) for s in states]):
        return "these are h_max values: h_add sums the costs of preconditions and goals"
    if _all_close(got, [HFF(task)(s) for s in states]):
        return "these are h_FF values (a relaxed plan's cost): h_add sums the goal facts' costs"
    if task.uses_costs or any(op.cost != 1 for op in task.operators):
        if _all_close(got, [HAdd(unit_cost(task))(s) for s in states]):
            return "action costs are ignored: an operator adds its facts at cost op.cost + ..."
    if any(not _close(g, 0.0) for g, s in zip(got, states) if task.is_goal(s)):
        return "the facts true in the state cost 0, so at a goal state h_add is 0"
    return ("compare your fact costs with c(p) = min over achievers of cost(a) + sum of "
            "c(pre(a)), starting from 0 for the state's facts")


def _check_states(report: Report, name: str, student: StudentHeuristic, task: Task,
                  states: list[State]) -> None:
    expected = [HAdd(task)(s) for s in states]
    got, error = attempt(lambda: [float(student(task, s)) for s in states],
                         forbidden_functions("sgkit.heuristics"))
    if error:
        report.add(name, _values(expected), error, False,
                   "your function raised: run the notebook's small checks first")
    elif _all_close(got, expected):
        report.add(name, _values(expected), _values(got), True)
    else:
        report.add(name, _values(expected), _values(got), False,
                   _hint(task, states, got, expected))


def check_h_add(h_add: StudentHeuristic, seed: int = PRACTICE_SEED,
                pddlgym: Sequence[Sequence[str]] = ()) -> Report:
    """Grade ``h_add(task, state) -> float`` on the problems of ``seed`` and the named
    PDDLGym problems (``[("gripper", "prob03.pddl")]``); display the report."""
    report = Report("h_add (assignment 1)")
    rng = random.Random(seed)
    tiny = unreachable_task()
    _check_states(report, "unreachable goal", h_add, tiny, [tiny.init])
    for index, problem in enumerate(heuristic_problems(seed, pddlgym)):
        task = problem.task
        states = sample_states(task, STATES, 12, rng)
        if index == 0:                  # one goal state, reached by sgkit's planner
            plan = greedy_best_first(task, HFF(task)).plan
            goal_state = task.init
            for op in plan:
                goal_state = task.apply(op, goal_state)
            _check_states(report, f"{problem.name}: a goal state", h_add, task, [goal_state])
        _check_states(report, f"{problem.name}: {len(states)} states", h_add, task, states)
    return report
