"""Plan validation, partial task completion and "do no harm" (thesis 3.1.1 and 4.1).

A planner's answer should be checked by something that does not share its code. This
package replays a plan on the *lifted* PDDL domain, without :mod:`sgkit.grounding`, and
reports whether each step is applicable and the goal is reached, what the plan costs, and
where and why it fails. Thesis 4.1 asks for two richer metrics for comparing planners and
learned planners on SGPlan, and 3.1.1 concludes that the second needs a plan validator:

* *partial task completion*: the fraction of the goal's subgoals the plan achieves;
* *do no harm*: whether the plan violates safety constraints such as "every fridge is
  closed at the end" (the Rearrangement challenge of thesis 2.1.3).

Typical use::

    plan = parse_plan(Path("sas_plan").read_text(), "sas_plan")
    closed = parse_constraint("fridges closed", "(forall (?f - fridge) (not (opened ?f)))",
                              domain, problem)
    report = validate_plan(domain, problem, plan, [closed])
    report.valid, report.failure, report.partial_completion, report.harms

Modules: ``semantics`` (what formulas and effects mean on a set of ground atoms), ``plans``
(plan files), ``safety`` (constraints) and ``validator`` (the replay and its report).
"""

from .plans import parse_plan
from .safety import SafetyConstraint, parse_constraint
from .validator import ValidationReport, validate_plan

__all__ = ["SafetyConstraint", "ValidationReport", "parse_constraint", "parse_plan",
           "validate_plan"]
