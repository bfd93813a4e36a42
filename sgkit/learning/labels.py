"""Training labels for object importance: which objects a problem needs (thesis 2.4.2a, 3.2.3).

A scorer learns from examples ``(domain, problem, positive objects)``. The thesis compares
three ways of choosing the positives, all here:

* :func:`sufficient_objects`, PLOI's *greedy sufficient object sets* (thesis 3.2.3, steps
  1-5): start from every object and drop objects in random order for as long as the
  reduced problem stays solvable. What is left is sufficient, though rarely minimal, and
  it is conservative: it keeps whatever the planner happened to need. ``target`` stops the
  search once the set is that small (the top-50 / top-100 supervision of thesis Table 8,
  whose size for a given problem :func:`top_share_target` says).
  The thesis's step 5 stops at the first object that cannot be dropped; here every object
  gets its try, which costs a planner call per needed object and leaves smaller sets.
* :func:`regression_objects`, the thesis's GAT-Regr labels (3.2.3): the objects named
  along the trajectory of a regression planner, from the goal back to the initial state:
  the objects a backward chain of subgoals actually reaches (in the thesis, fewer and more
  precise labels than sufficient sets).
* :func:`plan_objects`: the objects a forward plan on the full problem acts on, and
  :func:`pruned_plan_objects` the same for a plan found on a scene graph pruned first.

All three add the goal's objects, which every reduced problem keeps anyway
(:meth:`Problem.restrict`), and return a set of object names.

Dropping objects one at a time costs one planner call per object. Most objects of a large
problem are irrelevant, so :func:`sufficient_objects` tries to drop them in chunks: it
halves a chunk when dropping it breaks the problem and doubles it after a success (as
delta debugging does); every object still gets its own try before it is kept.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable, Iterable

from ..grounding import Task, ground
from ..pddl import Domain, Problem
from ..pddl.model import goal_objects
from ..planner import solve
from ..scenegraph.prune import prune
from ..search import Budget, regression_plan
from ..validate import validate_plan
from .guidance import pruning_scorer
from .planners import goal_agenda

Example = tuple[Domain, Problem, set[str]]
THESIS_PROBLEM_SIZE = 135       # objects of the thesis's Figure 19 problems ("135 total objects")


def solves_with(domain: Domain, problem: Problem, keep: set[str],
                timeout: float | None = 10.0) -> bool:
    """Whether the planner solves ``problem`` restricted to ``keep`` (plus goal objects and
    constants) within ``timeout`` seconds, with a plan valid on the *full* problem.

    The second check matters: a reduced problem can be easier than the full one in a way
    the full one does not allow (a quantified precondition that ranges over fewer objects).
    """
    result = solve(domain, problem.restrict(keep, domain), timeout=timeout)
    return result.solved and validate_plan(domain, problem, result.actions).valid


def sufficient_objects(domain: Domain, problem: Problem, seed: int = 0,
                       target: int | None = None, timeout: float | None = 10.0) -> set[str]:
    """A greedy sufficient object set (thesis 3.2.3): objects are dropped in a random
    order (seeded) as long as :func:`solves_with` still holds.

    ``target`` stops as soon as at most that many objects are left. ``timeout`` bounds each
    planner call; a call that times out counts as "not solvable". The full problem must be
    solvable, otherwise no subset is sufficient and a ValueError says so.
    """
    everything = {o.name for o in problem.objects}
    if not solves_with(domain, problem, everything, timeout):
        raise ValueError(f"problem '{problem.name}' is not solved by the planner in "
                         f"{timeout} s: it has no sufficient object set")
    kept = set(everything)
    candidates = sorted(everything - goal_objects(problem.goal))
    random.Random(f"sufficient-{seed}-{problem.name}").shuffle(candidates)
    chunk, index = max(1, len(candidates) // 2), 0
    while index < len(candidates) and (target is None or len(kept) > target):
        size = chunk if target is None else min(chunk, len(kept) - target)
        trial = candidates[index:index + size]
        if solves_with(domain, problem, kept - set(trial), timeout):
            kept -= set(trial)
            index += len(trial)
            chunk = size * 2                # it worked: be bolder
        elif size > 1:
            chunk = max(1, size // 2)
        else:
            index += 1                      # this object is needed: keep it
    return kept


def top_share_target(problem: Problem, top: int | None,
                     of: int = THESIS_PROBLEM_SIZE) -> int | None:
    """The ``target`` of :func:`sufficient_objects` for thesis Table 8's "top ``top``"
    supervision: ``top`` of every ``of`` objects of ``problem``, never fewer than the goal's
    objects (which every set keeps); None (no cut) for ``top=None``.

    Why a share and not ``top`` objects: the thesis's training problems had about a hundred
    objects, ours (Blocks suite a) have 17-25, which a greedy search never cuts at 50 or 100.
    The same *share* of a problem as top-K keeps of the thesis's 135-object problems
    (Figure 19) makes the cut bite: top-100 stops at about 16 of 21 objects, top-50 at 8.
    """
    if top is None:
        return None
    share = round(len(problem.objects) * top / of)
    return max(len(goal_objects(problem.goal)), share)


def objects_of(task: Task, facts: Iterable[int]) -> set[str]:
    """The names in ground facts of ``task``: ``"(on b1 b2)"`` names b1 and b2."""
    return {word for fact in facts for word in task.facts[fact].strip("()").split()[1:]}


def regression_objects(domain: Domain, problem: Problem, timeout: float | None = 5.0,
                       fallback: bool = True) -> set[str]:
    """GAT-Regr labels (thesis 3.2.3): the goal's objects, every object named by a partial
    state of the regression trajectory and every argument of a regressed operator.

    Regression (:func:`sgkit.search.regression_plan`) slows down quickly with size: each
    subgoal ``(clear b)`` has an achiever per block, so on 20-25 blocks it often needs more
    than a few seconds and beyond about 30 it rarely finishes. With ``fallback`` a
    regression that fails within ``timeout`` on the full problem is run again, with the
    same budget, on the problem restricted to :func:`plan_objects` (a forward plan is fast
    to find); the labels are then the objects of *that* trajectory, a subset of the plan's
    objects. Without ``fallback``, or if that fails too, a ValueError is raised.
    """
    labels = _regressed(domain, problem, timeout)
    if labels is None and fallback:
        reduced = problem.restrict(plan_objects(domain, problem, timeout), domain)
        labels = _regressed(domain, reduced, timeout)
    if labels is None:
        raise ValueError(f"regression found no plan for '{problem.name}' in {timeout} s")
    return labels | goal_objects(problem.goal)


def _regressed(domain: Domain, problem: Problem, timeout: float | None) -> set[str] | None:
    start = time.perf_counter()
    task = ground(domain, problem)
    remaining = None if timeout is None else max(0.0, timeout - (time.perf_counter() - start))
    result = regression_plan(task, Budget(remaining))
    if not result.solved:
        return None
    facts = [fact for state in result.trajectory + result.trajectory_neg for fact in state]
    named = objects_of(task, facts) | {arg for op in result.plan for arg in op.args}
    return named & {o.name for o in problem.objects}     # constants are not labelled


def plan_objects(domain: Domain, problem: Problem, timeout: float | None = 10.0) -> set[str]:
    """The objects a plan for the full problem acts on, plus the goal's objects."""
    result = solve(domain, problem, timeout=timeout)
    if not result.solved:
        raise ValueError(f"problem '{problem.name}' is not solved by the planner in "
                         f"{timeout} s ({result.reason})")
    named = {arg for op in result.plan for arg in op.args}
    return (named & {o.name for o in problem.objects}) | goal_objects(problem.goal)


def pruned_plan_objects(domain: Domain, problem: Problem, timeout: float | None = 60.0,
                        agenda: bool = False) -> set[str]:
    """Plan labels found the cheap way on scene graphs: plan on the SCRUB-pruned problem
    (:func:`sgkit.scenegraph.prune.prune`), check the plan on the full problem, and label
    the objects it acts on and the goal's. A full building takes the plain planner up to a
    minute; its pruned problem a fraction of a second, and SCRUB keeps a superset of what a
    plan needs. In a Gibson building (Taskography) even the pruned problem of ten goal
    facts is too large to plan at once: ``agenda`` plans one goal fact at a time, each on
    its own pruned problem (:func:`sgkit.learning.planners.goal_agenda` driven by SCRUB's
    rules), which returns a plan of the full problem."""
    if agenda:
        found = goal_agenda(domain, problem, pruning_scorer(), timeout=timeout)
    else:
        found = solve(domain, prune(problem, domain), timeout=timeout)
    if not (found.solved and validate_plan(domain, problem, found.actions).valid):
        raise ValueError(f"{problem.name}: no plan on the pruned problem valid on the full one")
    named = {arg for op in found.plan for arg in op.args}
    return (named & {o.name for o in problem.objects}) | goal_objects(problem.goal)


LABELERS: dict[str, Callable[..., set[str]]] = {
    "sufficient": sufficient_objects,
    "regression": regression_objects,
    "plan": plan_objects,
    "pruned-plan": pruned_plan_objects,
}


def examples(domain: Domain, problems: Iterable[Problem], method: str = "sufficient",
             skip_unlabelled: bool = False, **options) -> list[Example]:
    """Training examples ``(domain, problem, positives)`` labelled by ``method`` (a key of
    :data:`LABELERS`); ``options`` go to the labeller (``seed``, ``target``, ``timeout``).

    A problem the labeller cannot label (its planner failed in time) raises its ValueError,
    or with ``skip_unlabelled`` is left out: compare the lengths to know how many.
    """
    if method not in LABELERS:
        raise ValueError(f"unknown labels '{method}': choose one of {', '.join(LABELERS)}")
    labelled = []
    for problem in problems:
        try:
            labelled.append((domain, problem, LABELERS[method](domain, problem, **options)))
        except ValueError:
            if not skip_unlabelled:
                raise
    return labelled
