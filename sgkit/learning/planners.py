"""Planning over importance scores: PLOI's incremental planner and its variants (thesis 2.4.2a).

Given a score per object (:mod:`.guidance`), a planner keeps the objects that score high,
plans on the *reduced* problem (:meth:`Problem.restrict`: PLOI's projective abstraction),
and accepts a plan only if it is valid on the *full* problem
(:func:`~sgkit.validate.validate_plan`): dropping objects can make a problem easier in
ways the full problem does not allow, for instance a precondition ``(forall (?o) ...)``
over fewer objects.

* :func:`incremental`: PLOI. Keep the objects scoring at least ``gamma ** k``, and the
  goal's objects always; if no valid plan is found, lower the threshold geometrically
  (``k += 1``) and try again. Thresholds that would add no object are skipped. Once the
  threshold passes below every score all objects are kept, so the planner is complete in
  the limit (thesis 2.4.2a): given the time, it fails only where the plain planner fails.
* :func:`one_shot`: one threshold and no recourse (thesis 3.2.3, "PLOI 1-shot" and
  GAT-Regr in Table 9): fast when the scores are right, a failure when they are not.
* :func:`top_k`: the ``k`` best-scoring objects besides the goal's (thesis 4.2.1, Figure 19):
  how well a scorer *ranks* objects.
* :func:`hierarchical`: on scene graphs, rooms first (as Hierarchical Mechanical Search
  does, thesis 2.4.2b): a room scores as its best object; the incremental planner runs on
  the best room's objects; if that fails, the best room is kept whole and the incremental
  planner runs on the second room's objects, and so on.
* :func:`goal_agenda`: a conjunctive goal one fact at a time (FF's goal agenda), each step
  with the incremental planner on the objects scored for that step's goal: on house
  rearrangements, ten short searches on small problems instead of one long one.

On scene-graph problems (the SGPlan and house domains) an object is useless without what
supports it, so keeping an object also keeps its ancestors (receptacle, the bowl it is in,
place, room), in the spirit of Taskography's SEEK, and the robot with where it stands is
always kept; in a house, so are the doors on the way to every kept room
(:func:`support_closure`, which reads the scene graph out of the init facts as
:mod:`sgkit.scenegraph.prune` does).

Every planner takes one :class:`GuideOptions` (keywords replace its fields, for a
notebook's convenience): the schedule (``gamma``, ``threshold``, ``k``), the time limit of
the whole run (spent through one :class:`~sgkit.search.result.Budget` over all attempts)
and what plans the reduced problems: sgkit's planner (``strategy``, ``heuristic``,
``node_limit``) or any ``solver``, a function ``(domain, problem, timeout) -> Attempt`` such
as a peer planner run by the experiment harness (:func:`sgkit.bench.experiments.peer`; the
thesis ran PLOI over Fast Downward). This package never imports the harness: a solver is
anything that reads like a :class:`PlanResult` (:class:`Attempt`).

:func:`guided_plan` does everything from a guidance name, as ``sgkit plan --guidance``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Protocol, TypeVar

from ..errors import PDDLError
from ..grounding.task import Operator
from ..pddl import Domain, Problem
from ..pddl.model import And, Atom, Formula, Not, goal_objects, is_variable
from ..planner import DEFAULT_HEURISTIC, GUIDED_SEARCH, solve
from ..scenegraph import prune
from ..search.result import Budget, PlanResult
from ..validate import validate_plan
from .guidance import Scorer, make_scorer
from .names import DEFAULT_GAMMA, DEFAULT_K, DEFAULT_MODE, MODES

if TYPE_CHECKING:     # a scene graph needs networkx, which a plan from PDDL never imports
    from ..scenegraph import SceneGraph

Closure = Callable[[set[str]], set[str]]
COUNTERS = ("expanded", "generated", "evaluated", "search_time", "ground_time")


class Attempt(Protocol):
    """What planning a reduced problem returns: a :class:`PlanResult`, or an external
    planner's result that reads like one (:class:`sgkit.bench.runner.PeerResult`, whose plan
    is text only)."""

    solved: bool
    reason: str
    expanded: int
    generated: int
    evaluated: int
    search_time: float
    ground_time: float
    peak_frontier: int

    @property
    def actions(self) -> list[str]: ...

    @property
    def cost(self) -> float: ...


Solver = Callable[[Domain, Problem, float | None], Attempt]     # (domain, problem, timeout)


@dataclass(frozen=True)
class GuideOptions:
    """How the guided planners of this module plan, in one object.

    ``gamma`` is the decay of the incremental schedule (thresholds ``gamma ** k``: the
    incremental, hierarchical and agenda planners), ``threshold`` the one-shot planner's
    score threshold and ``k`` the top-K planner's object count. ``timeout`` is in seconds
    for the whole run, every attempt (and, in :func:`guided_plan`, the scoring) included.
    Reduced problems are planned by ``solver`` if given, else by sgkit's planner with
    ``strategy``, ``heuristic`` and a ``node_limit`` per attempt. ``scene`` gives the
    hierarchical planner its rooms.
    """

    gamma: float = DEFAULT_GAMMA
    threshold: float = 0.5
    k: int = DEFAULT_K
    timeout: float | None = None
    strategy: str = GUIDED_SEARCH
    heuristic: str = DEFAULT_HEURISTIC
    node_limit: int | None = None
    solver: Solver | None = None
    scene: SceneGraph | None = None

    def within(self, budget: Budget) -> GuideOptions:
        """These options with what is left of ``budget`` as their time limit."""
        return replace(self, timeout=budget.remaining())


def _options(options: GuideOptions | None, changes: dict) -> GuideOptions:
    """``options`` (the defaults if None) with the fields given as keywords replaced."""
    return replace(options or GuideOptions(), **changes)


@dataclass
class GuidedResult(PlanResult):
    """A :class:`PlanResult` summed over every planning attempt, plus what guidance did.

    ``plan`` is the accepted plan (``actions`` gives it as strings); when an external solver
    found it, sgkit holds it as text only: ``external`` is then that attempt, ``plan`` stays
    empty and ``actions`` and ``cost`` are the external plan's. The search counters and
    times add up all attempts. ``objects_used`` counts the objects of the last reduced
    problem (goal objects included), ``iterations`` the planning attempts, ``thresholds``
    the score threshold of each, ``invalid_plans`` the reduced plans the full problem
    rejected. ``attempts`` lists each attempt of the PLOI planners as (threshold, objects
    of its reduced problem, outcome: "valid plan", "invalid plan" or "no plan (reason)").
    ``inference_time`` is the scorer's time, ``total_time`` everything.
    """

    objects_used: int = 0
    objects_total: int = 0
    iterations: int = 0
    inference_time: float = 0.0
    total_time: float = 0.0
    invalid_plans: int = 0
    thresholds: list[float] = field(default_factory=list)
    kept: frozenset[str] = frozenset()
    attempts: list[tuple[float, int, str]] = field(default_factory=list)
    external: Attempt | None = None

    @property
    def actions(self) -> list[str]:
        return list(self.external.actions) if self.external is not None else super().actions

    @property
    def cost(self) -> float:
        return self.external.cost if self.external is not None else super().cost

    def add_counters(self, found: Attempt) -> None:
        """Add ``found``'s search counters and times to these (the frontier peak is a max)."""
        for counter in COUNTERS:
            setattr(self, counter, getattr(self, counter) + getattr(found, counter))
        self.peak_frontier = max(self.peak_frontier, found.peak_frontier)

    def add_attempt(self, found: Attempt, threshold: float) -> None:
        """Book one planning attempt at ``threshold``: its search's counters and times."""
        self.iterations += 1
        self.thresholds.append(threshold)
        self.add_counters(found)

    def add_run(self, found: GuidedResult) -> None:
        """Book a whole guided run's attempts (a step of :func:`goal_agenda`)."""
        self.add_counters(found)
        self.iterations += found.iterations
        self.invalid_plans += found.invalid_plans
        self.thresholds += found.thresholds
        self.objects_used, self.kept = found.objects_used, found.kept

    def take_plan(self, found: Attempt) -> None:
        """Hold ``found``'s plan as this result's: operators if sgkit found it, else text."""
        is_ours = isinstance(found, PlanResult)
        self.plan = list(found.plan) if is_ours else []
        self.external = None if is_ours else found

    def accept(self, found: Attempt, domain: Domain, problem: Problem,
               complete: bool) -> bool:
        """Take the attempt's plan if it is valid on the full ``problem``; True if taken.

        Otherwise ``reason`` says why not. An attempt that left something out
        (``complete`` False) proves nothing by finding no plan, so its "unsolvable" is
        "failed"; a plan the full problem rejects counts as an invalid plan ("failed").
        """
        if not found.solved:
            self.reason = found.reason if found.reason != "unsolvable" or complete else "failed"
            return False
        if not validate_plan(domain, problem, found.actions).valid:
            self.invalid_plans += 1
            self.reason = "failed"
            return False
        self.solved, self.reason = True, "solved"
        self.take_plan(found)
        return True


# --- keeping what kept objects need ---------------------------------------------------------

def is_scene_problem(domain: Domain) -> bool:
    """Whether ``domain`` writes a scene graph that sgkit can read (SGPlan's, the house's,
    Taskography's)."""
    return prune.writes_scene_graph(domain)


def support_closure(domain: Domain, problem: Problem) -> Closure:
    """A function adding to a set of objects what they need to be of use.

    For a scene-graph problem: the agents and the goal's objects (which every reduced
    problem keeps), and everything the scene graph says these and the given objects need
    (rules 2 and 3 of :mod:`sgkit.scenegraph.prune`): their ancestors, the doors on the way
    to their rooms, their class objects. For any other problem the set is returned as it is.

    Unlike SCRUB (:func:`sgkit.scenegraph.prune.prune`), it keeps only one of the resources
    of a kind tied to no scene object (the slots of a robot's bag), the first listed; the
    others are scored like any other object, so they join when the threshold reaches their
    score. Each slot multiplies the ground stow actions (a three-slot stow has slots cubed
    ground operators per item: 1,440 of the 1,507 ground operators of a Courier(10, 10)
    problem's first agenda step, ``taskographyv3tiny10bagslots10`` problem 35), while one
    slot (or, in Taskography, the robot's hand) carries one item at a time, which is all a
    plan needs.

    Of a goal of ground facts, only the facts not yet true bring what their objects need:
    the objects of a fact already true stay in the reduced problem (:meth:`Problem.restrict`
    keeps every goal object) but bare, so that a plan cannot undo the fact, and a later step
    of the goal agenda does not keep, for each fact the steps before it reached, every item
    and receptacle of a lifted goal's classes.
    """
    try:
        hierarchy = prune.hierarchy_of(domain)
    except PDDLError:
        return set
    # Rules 2 and 3 of sgkit.scenegraph.prune, applied to a given set instead of its seeds.
    parents = prune.parents_of(problem, hierarchy)
    needs = prune.needs_of(problem, hierarchy, parents)
    in_scene = prune.scene_nodes(parents)
    supertypes = domain.supertypes()
    agents = {o.name for o in problem.objects
              if any(hierarchy.agent_type in supertypes.get(t, (t,)) for t in o.types)}
    resources = prune.attribute_objects(set(), in_scene, problem)      # tied to nothing
    first_of_kind: dict[tuple[str, ...], str] = {}
    for o in problem.objects:
        if o.name in resources:
            first_of_kind.setdefault(o.types, o.name)
    facts, state = agenda(problem.goal), set(problem.init)
    open_goal = And(tuple(f for f in facts if not _holds(f, state))) if facts else problem.goal
    always = agents | goal_objects(open_goal) | set(first_of_kind.values())

    def closure(keep: set[str]) -> set[str]:
        kept = prune.reachable(set(keep) | always, needs)
        doors = prune.door_paths(kept, agents, parents, problem, hierarchy)
        kept = prune.reachable(kept | doors, needs)
        return kept | prune.attribute_objects(kept, in_scene, problem, untied=False)
    return closure


def _holds(literal: Formula, state: set[Atom]) -> bool:
    """Whether a ground literal (an atom or a negated atom) is true in ``state``."""
    return literal.formula not in state if isinstance(literal, Not) else literal in state


# --- one planning attempt --------------------------------------------------------------------

class _Attempts:
    """Plans on reduced problems, validates on the full one, and keeps the books."""

    def __init__(self, domain: Domain, problem: Problem, options: GuideOptions) -> None:
        self.domain, self.problem = domain, problem
        self.solver = options.solver or (lambda domain, reduced, left: solve(
            domain, reduced, options.strategy, options.heuristic, timeout=left,
            node_limit=options.node_limit))
        self.budget = Budget(options.timeout)
        self.result = GuidedResult(False, reason="failed", objects_total=len(problem.objects))
        self.tried: set[frozenset[str]] = set()

    def out_of_time(self) -> bool:
        return self.budget.out_of_time()

    def plan(self, keep: set[str], threshold: float) -> bool:
        """Try the problem on ``keep``; True once a plan valid on the full problem is found.

        A set tried before is not tried again.
        """
        key = frozenset(keep)
        if key in self.tried:
            return False
        if self.out_of_time():
            self.result.reason = "timeout"
            return False
        self.tried.add(key)
        reduced = self.problem.restrict(keep, self.domain)
        found = self.solver(self.domain, reduced, self.budget.remaining())
        self.result.add_attempt(found, threshold)
        self.result.objects_used = len(reduced.objects)
        self.result.kept = frozenset(o.name for o in reduced.objects)
        complete = len(reduced.objects) == len(self.problem.objects)
        accepted = self.result.accept(found, self.domain, self.problem, complete)
        outcome = ("valid plan" if accepted else "invalid plan" if found.solved
                   else f"no plan ({found.reason})")
        self.result.attempts.append((threshold, len(reduced.objects), outcome))
        return accepted


# --- the planners ----------------------------------------------------------------------------

#: What an attempt keeps of the problem: object names, or GNN AG's operator names.
Kept = TypeVar("Kept")

def threshold_sets(scores: dict[str, float], gamma: float, candidates: Iterable[str],
                   closure: Closure = set, always: Iterable[str] = ()
                   ) -> Iterator[tuple[float, set[str]]]:
    """``(threshold, objects kept)`` for the thresholds ``gamma, gamma**2, ...``, skipping
    those that add no object, until every candidate is kept (threshold 0 once the remaining
    objects all score 0). ``always`` joins every set; ``closure`` completes it."""
    if not 0 < gamma < 1:
        raise ValueError(f"gamma must lie strictly between 0 and 1, not {gamma}")
    candidates, always = list(candidates), set(always)
    k = 1
    while True:
        threshold = gamma ** k
        keep = closure(always | {o for o in candidates if scores.get(o, 0.0) >= threshold})
        yield threshold, keep
        rest = [scores.get(o, 0.0) for o in candidates if o not in keep]
        if not rest:
            return
        best = max(rest)
        if best <= 0:
            yield 0.0, closure(always | set(candidates))
            return
        k = max(k + 1, math.ceil(math.log(best) / math.log(gamma)))
        while gamma ** k > best:
            k += 1


def until_accepted(sets: Iterable[tuple[float, Kept]], attempt: Callable[[Kept, float], bool],
                   budget: Budget, result: GuidedResult) -> bool:
    """PLOI's incremental loop (thesis 2.4.2a), which every planner that lowers a threshold
    shares (:func:`incremental`, :func:`hierarchical`, GNN AG's
    :func:`~.actions.action_grounding`): ``attempt`` each ``(threshold, kept)`` of ``sets``
    in turn until one's plan is accepted on the full problem (True) or ``budget`` has run
    out before the next (False, with ``result.reason`` "timeout")."""
    for threshold, kept in sets:
        if budget.out_of_time():
            result.reason = "timeout"
            return False
        if attempt(kept, threshold):
            return True
    return False


def incremental(domain: Domain, problem: Problem, scores: dict[str, float],
                *, options: GuideOptions | None = None, **changes) -> GuidedResult:
    """PLOI: thresholds ``gamma ** k`` for k = 1, 2, ... until a plan valid on the full
    problem is found (or ``timeout`` seconds, over all attempts, run out)."""
    options = _options(options, changes)
    attempts = _Attempts(domain, problem, options)
    closure = support_closure(domain, problem)
    until_accepted(threshold_sets(scores, options.gamma, [o.name for o in problem.objects],
                                  closure), attempts.plan, attempts.budget, attempts.result)
    return attempts.result


def one_shot(domain: Domain, problem: Problem, scores: dict[str, float],
             *, options: GuideOptions | None = None, **changes) -> GuidedResult:
    """One attempt with the objects scoring at least ``threshold``; ``reason`` is "failed"
    if that reduced problem has no plan valid on the full one."""
    options = _options(options, changes)
    attempts = _Attempts(domain, problem, options)
    keep = support_closure(domain, problem)(
        {o.name for o in problem.objects if scores.get(o.name, 0.0) >= options.threshold})
    attempts.plan(keep, options.threshold)
    return attempts.result


def top_k(domain: Domain, problem: Problem, scores: dict[str, float],
          *, options: GuideOptions | None = None, **changes) -> GuidedResult:
    """One attempt with the goal's objects and the ``k`` best-scoring others (ties go to
    the object listed first); the threshold recorded is the k-th best score."""
    options = _options(options, changes)
    if options.k < 0:
        raise ValueError(f"k must be at least 0, not {options.k}")
    goal = goal_objects(problem.goal)
    others = [o.name for o in problem.objects if o.name not in goal]
    ranked = sorted(others, key=lambda name: -scores.get(name, 0.0))[:options.k]
    threshold = scores.get(ranked[-1], 0.0) if ranked else 1.0
    attempts = _Attempts(domain, problem, options)
    attempts.plan(support_closure(domain, problem)(set(ranked) | goal), threshold)
    return attempts.result


def room_members(domain: Domain, problem: Problem,
                 scene: SceneGraph | None = None) -> dict[str, list[str]]:
    """Each room with the problem's objects in it (the room itself too, if it is one), in
    problem order.

    The rooms are ``scene``'s (whose node names are the problem's object names, as in the
    scene graph a problem was written from) or else the problem's objects of type ``room``
    (the house domain); an SGPlan problem alone has none.
    """
    names = [o.name for o in problem.objects]
    if scene is not None:
        inside = {room: {room, *scene.descendants(room)} for room in scene.nodes("room")}
        return {room: [n for n in names if n in inside[room]] for room in inside}
    parents = prune.parents_of(problem, prune.hierarchy_of(domain))
    supertypes = domain.supertypes()
    rooms = [o.name for o in problem.objects
             if any("room" in supertypes.get(t, (t,)) for t in o.types)]
    above = {n: prune.reachable({n}, parents) for n in names}
    return {room: [n for n in names if room in above[n]] for room in rooms}


def hierarchical(domain: Domain, problem: Problem, scores: dict[str, float],
                 *, options: GuideOptions | None = None, **changes) -> GuidedResult:
    """Rooms first: rooms are ranked by their best object's score and taken in that order;
    the incremental planner runs over the objects of each new room, with the rooms before
    it kept whole. Objects in no room (the robot, the slots of its bag, the class objects)
    join through :func:`support_closure` only, which keeps the robot and the classes of
    the kept objects: keeping every class would multiply the ground ``place`` actions.
    The rooms are those of :func:`room_members`; a problem without any is one room, and
    this is then :func:`incremental`. Needs a scene-graph problem."""
    options = _options(options, changes)
    if not is_scene_problem(domain):
        raise ValueError(f"domain '{domain.name}' writes no scene graph: hierarchical "
                         "guidance needs rooms (use incremental)")
    members = (room_members(domain, problem, options.scene)
               or {problem.name: [o.name for o in problem.objects]})
    ranked = sorted(members, key=lambda room: -max((scores.get(o, 0.0) for o in members[room]),
                                                   default=0.0))
    base: set[str] = set()
    attempts = _Attempts(domain, problem, options)
    closure = support_closure(domain, problem)
    for room in ranked:
        sets = threshold_sets(scores, options.gamma, members[room], closure, base)
        if until_accepted(sets, attempts.plan, attempts.budget, attempts.result) \
                or attempts.out_of_time():
            break
        base |= set(members[room])
    return attempts.result


def agenda(goal: Formula) -> list[Formula]:
    """The goal as a list of ground literals to reach one after another, or ``[]`` when it
    is not a conjunction of ground atoms and negated ground atoms (SGPlan's existential
    goals are not: no one fact of them can be planned for alone)."""
    parts = list(goal.parts) if isinstance(goal, And) else [goal]
    for part in parts:
        atom = part.formula if isinstance(part, Not) else part
        if not isinstance(atom, Atom) or any(is_variable(a) for a in atom.args):
            return []
    return parts


def goal_agenda(domain: Domain, problem: Problem, scorer: Scorer,
                *, options: GuideOptions | None = None, **changes) -> GuidedResult:
    """Goal facts one at a time, each with PLOI's incremental planner.

    A rearrangement goal is a conjunction of facts that hardly interact (this item there,
    that one elsewhere), and FF's *goal agenda* (Koehler and Hoffmann 2000) plans for such
    facts in turn: step i plans for the first i facts from the state the steps before it
    reached, so each search is short, and its problem, the objects ``scorer`` rates for
    *that step's* goal with their support closure, is small. The scorer is called once
    per step, since object importance depends on the goal (its time is ``inference_time``).
    The step plans together are validated on the full problem. A goal that is no
    :func:`agenda`, a step that fails or a whole plan that is invalid falls back to
    :func:`incremental` on the whole problem for the time left, so the planner stays
    complete in the limit. The steps' plans are chained as operators, so the steps are
    planned by sgkit's planner, never by an external ``solver``.
    """
    options = _options(options, changes)
    if options.solver is not None:
        raise ValueError("the goal agenda chains sgkit's plans: it takes no solver")
    budget = Budget(options.timeout)
    total = GuidedResult(False, reason="failed", objects_total=len(problem.objects))
    facts = agenda(problem.goal)
    if len(facts) > 1:
        plan = _step_by_step(domain, problem, facts, scorer, options, budget, total)
        if plan is not None:
            total.plan = plan
            if validate_plan(domain, problem, total.actions).valid:
                total.solved, total.reason = True, "solved"
                return total
            total.invalid_plans += 1
    found = _scored(domain, problem, scorer, options, budget, total)
    total.solved, total.plan, total.reason = found.solved, found.plan, found.reason
    return total


def _step_by_step(domain: Domain, problem: Problem, facts: list[Formula], scorer: Scorer,
                  options: GuideOptions, budget: Budget,
                  total: GuidedResult) -> list[Operator] | None:
    """The steps of :func:`goal_agenda`: their plans one after the other, or None as soon
    as a step finds no plan."""
    state, plan = problem, []
    for i in range(1, len(facts) + 1):
        step = replace(state, goal=And(tuple(facts[:i])))
        found = _scored(domain, step, scorer, options, budget, total)
        if not found.solved:
            return None
        plan += found.plan
        state = _progressed(domain, step, found)
    return plan


def _scored(domain: Domain, problem: Problem, scorer: Scorer, options: GuideOptions,
            budget: Budget, total: GuidedResult) -> GuidedResult:
    """Score ``problem``, run :func:`incremental` in what is left of ``budget``, add up the
    books."""
    start = time.perf_counter()
    scores = scorer(domain, problem)
    total.inference_time += time.perf_counter() - start
    found = incremental(domain, problem, scores, options=options.within(budget))
    total.add_run(found)
    return found


def _progressed(domain: Domain, problem: Problem, found: GuidedResult) -> Problem:
    """``problem`` starting where ``found``'s plan ends: the facts still true in their
    order, then the new ones sorted (so that the next step's search is deterministic)."""
    final = validate_plan(domain, problem, found.actions).final_state
    kept = [atom for atom in problem.init if atom in final]
    new = sorted(final - set(problem.init), key=lambda atom: (atom.predicate, atom.args))
    return replace(problem, init=tuple(kept + new))


# --- from the command line -------------------------------------------------------------------

PLANNERS = {"incremental": incremental, "one-shot": one_shot, "top-k": top_k,
            "hierarchical": hierarchical}      # the modes that plan over one set of scores


def guided_plan(domain: Domain, problem: Problem, guidance: str, model_path: str | None = None,
                mode: str = DEFAULT_MODE, seed: int = 0, *,
                options: GuideOptions | None = None, **changes) -> GuidedResult:
    """Score with ``guidance`` (:func:`~.guidance.make_scorer`) and plan in ``mode``.

    The options' ``timeout`` covers scoring and planning together. The agenda planner
    (:func:`goal_agenda`) is given the scorer itself, since it scores each step's goal anew.
    """
    if mode not in MODES:
        raise ValueError(f"unknown mode '{mode}': choose one of {', '.join(MODES)}")
    options = _options(options, changes)
    budget = Budget(options.timeout)
    scorer = make_scorer(guidance, model_path, seed)
    if mode == "agenda":        # it records its own inference time, summed over the steps
        result = goal_agenda(domain, problem, scorer, options=options.within(budget))
    else:
        scored = time.perf_counter()
        scores = scorer(domain, problem)
        inference_time = time.perf_counter() - scored
        result = PLANNERS[mode](domain, problem, scores, options=options.within(budget))
        result.inference_time = inference_time
    result.total_time = budget.elapsed()
    return result
