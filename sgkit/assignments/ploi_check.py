"""Grading assignment 5: PLOI's incremental planning loop and greedy sufficient object sets.

``check_incremental(incremental_plan)`` grades the student's
``incremental_plan(domain, problem, scores, gamma) -> (plan, kept)``, PLOI's loop (thesis
2.4.2a): keep the objects scoring at least gamma**k (k = 1, 2, ...; thresholds that add no
object are skipped), plan on the reduced problem, accept a plan only if it is valid on the
full problem. ``plan`` is the accepted plan as action strings (None if there is none) and
``kept`` the number of objects of each attempt's reduced problem. Each case compares both
with :func:`sgkit.learning.planners.incremental` on a Blocks problem with seeded scores
(and two edge cases: every score 0, every score 1).

``check_sufficient(sufficient_objects)`` grades
``sufficient_objects(domain, problem, order) -> set of object names``, PLOI's greedy
sufficient object set (thesis 3.2.3) with the order of the drops given: starting from every
object, drop each object of ``order`` in turn if the problem stays solvable without it (with
a plan valid on the full problem). A case passes when the set is sufficient and is the set
that greedy order gives (:func:`sgkit.learning.labels.solves_with` decides each drop).

Problems come from the practice seed or the instructor's (:mod:`.problems`). While the
student's code runs, :mod:`sgkit.learning.planners` and :mod:`sgkit.learning.labels` refuse
to run (:mod:`.guard`); sgkit's planner, ``Problem.restrict`` and the validator are allowed.
"""

from __future__ import annotations

import random
from typing import Callable, Sequence

from ..domains.blocks import blocks_domain, generate
from ..learning.labels import solves_with
from ..learning.planners import incremental
from ..pddl import Domain, Problem
from ..pddl.model import goal_objects
from ..validate import validate_plan
from .guard import forbidden_functions
from .problems import PRACTICE_SEED
from .report import Report, attempt

GAMMA = 0.8
Incremental = Callable[[Domain, Problem, dict, float], tuple]
Sufficient = Callable[[Domain, Problem, Sequence[str]], set]


def sgkit_ploi() -> tuple:
    """What the student's PLOI code may not call: sgkit's own loop and labels."""
    return forbidden_functions("sgkit.learning.planners", "sgkit.learning.labels")


def blocks_cases(seed: int) -> list[tuple[str, Problem, dict[str, float]]]:
    """(name, problem, scores): Blocks problems with a few goal blocks and seeded scores."""
    rng = random.Random(seed)
    cases = []
    for index, (n, goal) in enumerate([(7, 3), (8, 3), (9, 4)]):
        problem = generate(n, goal, seed=seed + index)
        scores = {o.name: round(rng.random(), 3) for o in problem.objects}
        cases.append((f"blocks-{n}, random scores", problem, scores))
    problem = generate(7, 2, seed=seed + 7)
    cases.append(("blocks-7, every score 0", problem, {o.name: 0.0 for o in problem.objects}))
    cases.append(("blocks-7, every score 1", problem, {o.name: 1.0 for o in problem.objects}))
    return cases


def _check_loop(report: Report, name: str, student: Incremental, problem: Problem,
                scores: dict[str, float], gamma: float) -> None:
    domain = blocks_domain()
    expected = incremental(domain, problem, scores, gamma=gamma)
    counts = [objects for _, objects, _ in expected.attempts]
    wanted = f"a valid plan after attempts keeping {counts} objects"
    out, error = attempt(lambda: student(domain, problem, dict(scores), gamma), sgkit_ploi())
    if error is None and not (isinstance(out, tuple) and len(out) == 2):
        error = f"returned a {type(out).__name__}, not the pair (plan, kept)"
    if error:
        report.add(name, wanted, error, False, "return (plan as action strings, kept counts)")
        return
    plan, kept = out
    if plan is None:
        report.add(name, wanted, f"no plan after attempts keeping {kept}", False,
                   "lower the threshold until every object is kept: PLOI is complete")
        return
    replay = validate_plan(domain, problem, [str(step) for step in plan])
    if not replay.valid:
        report.add(name, wanted, f"invalid on the full problem: {replay.failure}", False,
                   "validate each reduced plan on the *full* problem before accepting it")
    elif list(kept) != counts:
        report.add(name, wanted, f"a valid plan after attempts keeping {list(kept)}", False,
                   "thresholds gamma**k for k = 1, 2, ...; skip those that add no object; "
                   "count the reduced problem's objects (goal objects included)")
    else:
        report.add(name, wanted, f"a valid plan after attempts keeping {list(kept)}", True)


def check_incremental(incremental_plan: Incremental, seed: int = PRACTICE_SEED,
                      gamma: float = GAMMA) -> Report:
    """Grade PLOI's incremental loop against sgkit's on Blocks problems."""
    report = Report("PLOI's incremental planning (assignment 5)")
    for name, problem, scores in blocks_cases(seed):
        _check_loop(report, name, incremental_plan, problem, scores, gamma)
    return report


def greedy_reference(domain: Domain, problem: Problem, order: Sequence[str]) -> set[str]:
    """The greedy sufficient set for ``order``: each drop kept if the problem stays solved."""
    kept = {o.name for o in problem.objects}
    for name in order:
        if solves_with(domain, problem, kept - {name}):
            kept.discard(name)
    return kept


def check_sufficient(sufficient_objects: Sufficient, seed: int = PRACTICE_SEED) -> Report:
    """Grade greedy sufficient object sets on Blocks problems, the drop order given."""
    report = Report("greedy sufficient object sets (assignment 5)")
    domain, rng = blocks_domain(), random.Random(seed + 1)
    for index, (n, goal) in enumerate([(6, 2), (7, 3), (8, 3)]):
        problem = generate(n, goal, seed=seed + 10 + index)
        order = sorted({o.name for o in problem.objects} - goal_objects(problem.goal))
        rng.shuffle(order)
        expected = greedy_reference(domain, problem, order)
        name, wanted = f"blocks-{n}", f"{sorted(expected)}"
        got, error = attempt(lambda: sufficient_objects(domain, problem, list(order)),
                             sgkit_ploi())
        if error:
            report.add(name, wanted, error, False, "return a set of object names")
            continue
        got = set(got) | goal_objects(problem.goal)
        if not solves_with(domain, problem, got):
            report.add(name, wanted, f"{sorted(got)}: not sufficient", False,
                       "drop an object only if the problem without it is still solved, "
                       "with a plan valid on the full problem")
        else:
            report.add(name, wanted, f"{sorted(got)}", got == expected,
                       "try the objects in the order given, one at a time, each against "
                       "the objects still kept")
    return report
