"""Grading assignment 2: a student's greedy best-first search and enforced hill-climbing.

``check_search(gbfs, ehc)`` runs both of the student's functions, ``search(task, h)`` returning
a list of operators (or ``None`` for "no plan"), with h_FF on held-out problems
(:mod:`.problems`). A case passes when

* the plan is **valid**: :func:`sgkit.validate.validate_plan` replays it on the lifted PDDL,
  without sgkit's grounding, and its message says which step breaks and why;
* the search did **not much more work** than sgkit's: at most ``FACTOR`` times the states
  sgkit's :func:`~sgkit.search.greedy_best_first` or :func:`~sgkit.search.enforced_hill_climbing`
  expanded, plus ``SLACK``. Tie-breaking and where the goal test sits change the count a
  little; a search that forgets visited states, or orders its frontier by g, changes it a lot.

Expansions are counted by the task itself: the student's search gets a :class:`CountingTask`
whose ``successors`` and ``applicable`` count the states they are asked about, so nothing
depends on the student's own bookkeeping. sgkit's EHC is run *without* helpful actions, the
plain algorithm of the assignment (a student who adds FF's helpful actions only expands fewer).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Iterator, Sequence

from ..domains.blocks import blocks_domain, generate
from ..grounding.task import Operator, State, Task
from ..heuristics.base import Heuristic
from ..heuristics.relaxation import HFF
from ..pddl import And, Atom
from ..search import PlanResult, enforced_hill_climbing, greedy_best_first
from ..validate import validate_plan
from .problems import HeldOut, search_problems
from .report import Report, attempt

StudentSearch = Callable[[Task, Heuristic], "Sequence[Operator] | None"]
FACTOR = 3.0
SLACK = 20
RUNAWAY = 20        # stop a student's search after this many times sgkit's expansions (+ 2000)


class ExpansionLimit(BaseException):
    """Raised inside a student's search that runs far past sgkit's work.

    A BaseException, like KeyboardInterrupt, so that a student's ``except Exception`` cannot
    swallow it and keep the checker waiting.
    """


class CountingTask:
    """A task that counts expansions: the states whose successors a search asks for.

    Everything else (``init``, ``goal``, ``is_goal``, ``operators``...) is the task's own.
    Asking ``applicable`` and then ``successors`` of the same state counts once.
    """

    def __init__(self, task: Task, limit: int) -> None:
        self._task = task
        self._limit = limit
        self._last: State | None = None
        self.expanded = 0

    def __getattr__(self, name: str):
        return getattr(self._task, name)

    def _count(self, state: State) -> None:
        if state != self._last:
            self._last = state
            self.expanded += 1
            if self.expanded > self._limit:
                raise ExpansionLimit(f"stopped after {self._limit} expansions")

    def applicable(self, state: State) -> Iterator[Operator]:
        self._count(state)
        return self._task.applicable(state)

    def successors(self, state: State) -> Iterator[tuple[Operator, State]]:
        self._count(state)
        return self._task.successors(state)


class WithoutHelpfulActions(Heuristic):
    """A heuristic's values without its preferred operators: EHC as the assignment states it."""

    def __init__(self, heuristic: Heuristic) -> None:
        super().__init__(heuristic.task)
        self.heuristic = heuristic
        self.name = heuristic.name

    def __call__(self, state: State) -> float:
        return self.heuristic(state)


def plan_names(plan: Sequence[Operator | str]) -> list[str]:
    """A returned plan as the validator's step strings (operators or ``(name args)``)."""
    if isinstance(plan, (str, bytes)) or not isinstance(plan, Sequence):
        raise TypeError(f"a plan is a list of operators, got {type(plan).__name__}")
    names = []
    for step in plan:
        if isinstance(step, Operator):
            if not step.is_goal_test:
                names.append(step.name)
        elif isinstance(step, str):
            names.append(step)
        else:
            raise TypeError(f"a plan step must be an Operator, got {type(step).__name__}")
    return names


HINTS = {
    "gbfs": {
        "none": "the problem is solvable: GBFS only gives up when its frontier is empty",
        "invalid": "read the plan off the parent pointers of the goal state (extract_plan)",
        "slow": ("order the frontier by h alone (a heap of (h, tie, state)) and never queue "
                 "a state seen before"),
    },
    "ehc": {
        "none": ("the problem has no dead ends: from each state, search breadth-first until "
                 "a strictly better state turns up"),
        "invalid": ("the plan must apply in order from the initial state: append each "
                    "breadth-first path to the plan before jumping"),
        "slow": ("stop each breadth-first search at the first state with smaller h, and "
                 "restart from there"),
    },
}


def _run(search: StudentSearch, task: Task, reference: PlanResult
         ) -> tuple[object, str | None, int]:
    """The student's result, the error (if any) and the expansions counted."""
    limit = RUNAWAY * reference.expanded + 2000
    counting = CountingTask(task, limit)
    try:
        result, error = attempt(lambda: search(counting, HFF(task)))
    except ExpansionLimit as stop:
        result, error = None, f"{stop} (sgkit needed {reference.expanded})"
    return result, error, counting.expanded


def _judge(report: Report, kind: str, search: StudentSearch, problem: HeldOut,
           reference: PlanResult) -> None:
    """One case: the student's search on one problem, judged against sgkit's run."""
    name = f"{kind}: {problem.name}"
    hints = HINTS[kind]
    bound = int(FACTOR * reference.expanded + SLACK)
    if reference.solved:
        expected = ("[] (already at the goal)" if not reference.plan else
                    f"valid plan, <= {bound} expansions (sgkit: {reference.expanded})")
    else:
        expected = "None (no plan exists)"
    plan, error, expanded = _run(search, problem.task, reference)
    if error:
        report.add(name, expected, error, False,
                   hints["slow"] if error.startswith("stopped") else "your search raised")
        return
    if plan is None:
        report.add(name, expected, f"None after {expanded} expansions",
                   not reference.solved, hints["none"])
        return
    names, error = attempt(lambda: plan_names(plan))
    if error:
        report.add(name, expected, error, False, "return the list of operators, or None")
        return
    validation = validate_plan(problem.domain, problem.problem, names)
    got = f"{len(names)} steps, {expanded} expansions"
    if not reference.solved:
        report.add(name, expected, f"a plan of {got}", False,
                   "no plan exists, so return None once every reachable state is explored")
    elif not validation.valid:
        report.add(name, expected, f"invalid: {validation.failure}", False, hints["invalid"])
    elif expanded > bound:
        report.add(name, expected, f"valid, {got}", False, hints["slow"])
    else:
        report.add(name, expected, f"valid, {got}", True)


def special_problems() -> list[HeldOut]:
    """Two small edge cases: a goal true from the start, and a goal that cannot be reached."""
    start = generate(3, 3, seed=1)
    at_goal = replace(start, name="already-solved",
                      goal=And(tuple(a for a in start.init if a.predicate == "on")
                               or tuple(a for a in start.init if a.predicate == "ontable")))
    cycle = replace(start, name="unsolvable",
                    goal=And((Atom("on", ("b0", "b1")), Atom("on", ("b1", "b0")))))
    return [HeldOut("blocks-3 already solved", blocks_domain(), at_goal),
            HeldOut("blocks-3 unsolvable", blocks_domain(), cycle)]


def check_search(greedy_best_first_fn: StudentSearch,
                 enforced_hill_climbing_fn: StudentSearch) -> Report:
    """Grade ``gbfs(task, h)`` and ``ehc(task, h)`` (plans or None) on held-out problems."""
    report = Report("greedy best-first search and enforced hill-climbing (assignment 2)")
    for problem in search_problems() + special_problems():
        task = problem.task
        _judge(report, "gbfs", greedy_best_first_fn, problem,
               greedy_best_first(task, HFF(task)))
        _judge(report, "ehc", enforced_hill_climbing_fn, problem,
               enforced_hill_climbing(task, WithoutHelpfulActions(HFF(task))))
    return report
