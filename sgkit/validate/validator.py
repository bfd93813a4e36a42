"""Plan validation: replay a plan on the lifted domain and say where it breaks (thesis 4.1).

A plan is valid when every step is applicable in the state the steps before it produced and
the state it ends in satisfies the goal (thesis 2.1.1). :func:`validate_plan` checks exactly
that, in the spirit of VAL (Howey, Long and Fox 2004), the validator of the planning
competitions, and explains a failure in one sentence a student can act on: which step, which
action, which part of the precondition is false.

It is *independent* of the planner: it never uses :mod:`sgkit.grounding`. Each step is bound
to its lifted :class:`~sgkit.pddl.model.Action` and evaluated with :mod:`.semantics`, so a
grounding bug shows up as a disagreement instead of being replayed. The tests also check it
against unified-planning's validator on PDDLGym's problems.

Beyond valid/invalid it measures the two things thesis 4.1 asks of a benchmark:

* **partial task completion**: the fraction of the goal's conjuncts true where the plan
  ends (or where it broke), so a plan that achieves 4 of 5 subgoals scores 0.8, not 0;
* **do no harm**: which :class:`~.safety.SafetyConstraint` the plan violated (see
  :mod:`.safety` for why a constraint false from the start is not counted).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..pddl.model import Action, Domain, Formula, Problem
from ..pddl.walk import substitute
from ..pddl.writer import formula as formula_text
from .plans import read_step, step_text
from .safety import SafetyConstraint
from .semantics import (Binding, Changes, State, UndefinedValue, World, collect, conjuncts,
                        derive, holds, strata)


class StepError(Exception):
    """Why one plan step cannot be applied; the message completes "step i (...): "."""


@dataclass
class ValidationReport:
    """What replaying a plan found. ``failed_step`` numbers the plan's steps from 1, as
    its lines are numbered (``steps_applied`` steps ran before it).

    ``failure`` explains an invalid plan: the step that could not be applied or, when all
    steps applied, the goal conjuncts left false. Do-no-harm is reported separately from
    validity (``harms``, ``harmful``); a benchmark that wants harm to invalidate a plan, as
    thesis 4.1 suggests, accepts ``report.valid and not report.harmful``.
    """

    valid: bool
    goal_reached: bool
    steps_applied: int
    failed_step: int | None
    failure: str | None
    cost: float
    final_state: State = field(repr=False)
    partial_completion: float
    harms: list[str]
    preexisting: list[str]

    @property
    def harmful(self) -> bool:
        return bool(self.harms)


def bind(step: str, actions: dict[str, Action], world: World) -> tuple[Action, Binding]:
    """The lifted action a step names and its parameters bound to the step's objects."""
    parsed = read_step(step)
    if parsed is None:
        raise StepError("not a plan step of the form (action arg ...)")
    name, args = parsed
    action = actions.get(name)
    if action is None:
        raise StepError(f"unknown action '{name}'")
    if len(args) != len(action.parameters):
        raise StepError(f"'{name}' takes {len(action.parameters)} argument(s), got {len(args)}")
    for parameter, arg in zip(action.parameters, args):
        if arg not in world.types:
            raise StepError(f"unknown object '{arg}'")
        if not world.is_a(arg, parameter.types):
            wanted = (parameter.types[0] if len(parameter.types) == 1
                      else "(either " + " ".join(parameter.types) + ")")
            raise StepError(f"'{arg}' is not of type {wanted}, as parameter "
                            f"{parameter.name} requires")
    return action, {p.name: arg for p, arg in zip(action.parameters, args)}


def false_part(precondition: Formula, state: State, binding: Binding,
               world: World) -> Formula | None:
    """The first conjunct of the precondition that is false, or None if it holds."""
    return next((part for part in conjuncts(precondition)
                 if not holds(part, state, binding, world)), None)


def apply_step(step: str, state: State, actions: dict[str, Action],
               world: World) -> Changes:
    """The changes a step makes in ``state``, or a StepError saying why it is inapplicable."""
    action, binding = bind(step, actions, world)
    failed = false_part(action.precondition, state, binding, world)
    if failed is not None:
        raise StepError(f"precondition {formula_text(substitute(failed, binding))} is false")
    changes = Changes()
    try:
        collect(action.effect, state, binding, world, changes)
    except UndefinedValue as error:
        raise StepError(str(error)) from None
    return changes


def validate_plan(domain: Domain, problem: Problem, plan: list[str],
                  constraints: tuple[SafetyConstraint, ...] | list[SafetyConstraint] = ()
                  ) -> ValidationReport:
    """Replay ``plan`` from the initial state and report validity, cost and the metrics.

    The cost is the sum of the ``(increase (total-cost) ...)`` effects when the problem has
    a metric and the number of steps otherwise, as in Fast Downward. Derived predicates
    are recomputed in every state (:func:`~.semantics.derive`). An unknown action or
    object, a wrong arity or a false precondition ends the replay at that step; the goal,
    partial completion and "final" constraints are then judged in the last state reached.
    """
    world = World(domain, problem)
    actions = {action.name: action for action in domain.actions}
    layers = strata(domain)
    state: State = derive(frozenset(problem.init), domain, world, layers)
    judged = [c for c in constraints if holds(c.formula, state, {}, world)]
    always = [c for c in judged if c.when == "always"]
    violated: set[str] = set()
    cost, failed_step, failure = 0.0, None, None
    for index, step in enumerate(plan):
        try:
            changes = apply_step(step, state, actions, world)
        except StepError as error:
            parsed = read_step(step)
            shown = step_text(*parsed) if parsed else repr(step)
            failed_step, failure = index + 1, f"step {index + 1} {shown}: {error}"
            break
        state = derive(changes.applied_to(state), domain, world, layers)
        cost += changes.cost if world.counts_costs else 1.0
        violated |= {c.name for c in always if not holds(c.formula, state, {}, world)}
    violated |= {c.name for c in judged
                 if c.when == "final" and not holds(c.formula, state, {}, world)}
    goal_parts = conjuncts(problem.goal)
    unmet = [part for part in goal_parts if not holds(part, state, {}, world)]
    if failure is None and unmet:
        failure = f"the plan ends without reaching the goal: {_false_listing(unmet)}"
    return ValidationReport(
        valid=failure is None,
        goal_reached=not unmet,
        steps_applied=len(plan) if failed_step is None else failed_step - 1,
        failed_step=failed_step,
        failure=failure,
        cost=cost,
        final_state=state,
        partial_completion=1 - len(unmet) / len(goal_parts) if goal_parts else 1.0,
        harms=[c.name for c in judged if c.name in violated],
        preexisting=[c.name for c in constraints if c not in judged],
    )


def _false_listing(parts: list[Formula]) -> str:
    """``(on a b) is false`` or ``(on a b) and (on b c) are false``."""
    texts = [formula_text(part) for part in parts]
    if len(texts) == 1:
        return f"{texts[0]} is false"
    return f"{', '.join(texts[:-1])} and {texts[-1]} are false"
