"""Grading assignment 2: a student's greedy best-first search and enforced hill-climbing.

``check_search(gbfs, ehc)`` runs both of the student's functions, ``search(task, h)`` returning
a list of operators (or ``None`` for "no plan"), with h_FF on practice problems or the
instructor's held-out ones (:mod:`.problems`). A case passes when

* the plan is **valid**: :func:`sgkit.validate.validate_plan` replays it on the lifted PDDL,
  without sgkit's grounding, and its message says which step breaks and why;
* the search did **not much more work** than sgkit's: at most ``FACTOR`` times the states
  sgkit's :func:`~sgkit.search.greedy_best_first` or :func:`~sgkit.search.enforced_hill_climbing`
  expanded, plus ``SLACK``. Tie-breaking and where the goal test sits change the count a
  little; a search that forgets visited states, or orders its frontier by g, changes it a lot.

Expansions are counted on the operators themselves: the student's search gets a
:class:`CountingTask` whose every operator counts the states its ``applicable`` and
``apply`` are asked about (and so do the task's ``applicable`` and ``successors``), so a
search that loops over ``task.operators`` is counted like one that asks for successors,
and nothing depends on the student's own bookkeeping. sgkit's EHC is run *without* helpful
actions, the plain algorithm of the assignment (a student who adds FF's helpful actions only
expands fewer). While the student's search runs, sgkit's own searches refuse to run
(:mod:`.guard`; ``extract_plan`` stays allowed, the notebook offers it).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Callable, Iterator, Sequence

from ..domains.blocks import blocks_domain, generate
from ..grounding.task import Operator, State, Task
from ..heuristics.base import Heuristic
from ..heuristics.relaxation import HFF
from ..pddl import And, Atom
from ..search import PlanResult, enforced_hill_climbing, greedy_best_first
from ..validate import validate_plan
from .guard import forbidden_functions
from .problems import PRACTICE_SEED, HeldOut, search_problems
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


class ExpansionCounter:
    """Counts expansions: the distinct states, in a row, that operators are tried on.

    Trying every operator on one state, then applying some, counts once; the next state
    asked about counts again.
    """

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.expanded = 0
        self._last: State | None = None

    def count(self, state: State) -> None:
        if state != self._last:
            self._last = state
            self.expanded += 1
            if self.expanded > self.limit:
                raise ExpansionLimit(f"stopped after {self.limit} expansions")


@dataclass(eq=False, slots=True)
class CountedOperator(Operator):
    """An operator that reports every state it is tested on or applied to."""

    counter: ExpansionCounter | None = None

    def applicable(self, state: State) -> bool:
        self.counter.count(state)
        return Operator.applicable(self, state)

    def apply(self, state: State) -> State:
        self.counter.count(state)
        return Operator.apply(self, state)


@dataclass(eq=False)
class CountingTask(Task):
    """The task, its operators counting expansions (:class:`CountedOperator`); ``expanded``
    is the count. Build one with :meth:`wrap`."""

    counter: ExpansionCounter | None = None

    @classmethod
    def wrap(cls, task: Task, limit: int) -> CountingTask:
        counter = ExpansionCounter(limit)
        operators = [CountedOperator(**_fields(op, Operator), counter=counter)
                     for op in task.operators]
        return cls(**{**_fields(task, Task), "operators": operators}, counter=counter)

    @property
    def expanded(self) -> int:
        return self.counter.expanded

    def applicable(self, state: State) -> Iterator[Operator]:
        self.counter.count(state)
        return Task.applicable(self, state)


def _fields(value: object, kind: type) -> dict:
    """A dataclass instance's fields of ``kind`` by name, to copy it into a subclass."""
    return {f.name: getattr(value, f.name) for f in fields(kind)}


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
    counting = CountingTask.wrap(task, limit)
    try:
        result, error = attempt(lambda: search(counting, HFF(task)), sgkit_searches())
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


def sgkit_searches() -> tuple:
    """What a student's search may not call: sgkit's searches (``extract_plan`` is allowed)."""
    return forbidden_functions("sgkit.search", allow=("extract_plan",))


def check_search(greedy_best_first_fn: StudentSearch,
                 enforced_hill_climbing_fn: StudentSearch, seed: int = PRACTICE_SEED,
                 pddlgym: Sequence[Sequence[str]] = ()) -> Report:
    """Grade ``gbfs(task, h)`` and ``ehc(task, h)`` (plans or None) on the problems of
    ``seed``, the named PDDLGym problems and two edge cases."""
    report = Report("greedy best-first search and enforced hill-climbing (assignment 2)")
    for problem in search_problems(seed, pddlgym) + special_problems():
        task = problem.task
        _judge(report, "gbfs", greedy_best_first_fn, problem,
               greedy_best_first(task, HFF(task)))
        _judge(report, "ehc", enforced_hill_climbing_fn, problem,
               enforced_hill_climbing(task, WithoutHelpfulActions(HFF(task))))
    return report
