"""Tests for sgkit.validate: the lifted plan validator, partial completion and do no harm.

The first part uses a hand-written "workshop" domain that exercises every construct the
validator evaluates; expected costs, failed steps and completion values are worked out by
hand in the comments. The second part checks the validator against unified-planning's
sequential plan validator on Fast Downward plans for PDDLGym problems, and on mutated
(step dropped, steps swapped, argument changed) versions of those plans.
"""

from __future__ import annotations

import subprocess
import sys
import warnings
from dataclasses import replace
from itertools import product
from pathlib import Path

import pytest

from sgkit import PDDLError
from sgkit.domains.pddlgym import problem_files
from sgkit.pddl import Atom, Or, load, parse_domain, parse_problem, write_domain, write_problem
from sgkit.validate import (SafetyConstraint, ValidationReport, parse_constraint, parse_plan,
                            validate_plan)

PDDLGYM = Path(__file__).parent / "data" / "external" / "pddlgym" / "pddl"

WORKSHOP = """
(define (domain workshop)
  (:requirements :adl :action-costs)
  (:types place thing - object
          robot tool - thing
          hammer saw drill - tool)
  (:constants depot - place)
  (:predicates (at ?x - thing ?p - place) (holding ?r - robot ?t - tool) (free ?r - robot)
               (road ?a ?b - place) (broken ?t - tool) (painted ?t - tool)
               (visited ?p - place) (lit ?p - place))
  (:functions (total-cost) - number (distance ?a ?b - place) - number)
  (:action move
    :parameters (?r - robot ?a ?b - place)
    :precondition (and (not (= ?a ?b)) (at ?r ?a) (or (road ?a ?b) (road ?b ?a)))
    :effect (and (not (at ?r ?a)) (at ?r ?b) (visited ?b)
                 (forall (?t - tool) (when (holding ?r ?t) (and (not (at ?t ?a)) (at ?t ?b))))
                 (increase (total-cost) (distance ?a ?b))))
  (:action pick
    :parameters (?r - robot ?t - tool ?p - place)
    :precondition (and (at ?r ?p) (at ?t ?p) (free ?r) (not (broken ?t)))
    :effect (and (holding ?r ?t) (not (free ?r)) (increase (total-cost) 2)))
  (:action drop
    :parameters (?r - robot ?t - tool)
    :precondition (holding ?r ?t)
    :effect (and (not (holding ?r ?t)) (free ?r) (increase (total-cost) 1)))
  (:action paint
    :parameters (?r - robot ?t - (either hammer saw) ?p - place)
    :precondition (and (at ?r ?p) (at ?t ?p) (imply (broken ?t) (= ?p depot))
                       (exists (?q - place) (lit ?q)))
    :effect (and (painted ?t) (increase (total-cost) 3)))
  (:action light-visited
    :parameters (?r - robot)
    :precondition (forall (?p - place) (imply (visited ?p) (not (lit ?p))))
    :effect (forall (?p - place) (when (visited ?p) (lit ?p))))
  (:action switch
    :parameters (?p - place)
    :effect (and (when (lit ?p) (not (lit ?p))) (when (not (lit ?p)) (lit ?p))))
  (:action wait
    :parameters (?r - robot ?p - place)
    :precondition (at ?r ?p)
    :effect (and (not (at ?r ?p)) (at ?r ?p))))
"""

JOB = """
(define (problem job)
  (:domain workshop)
  (:objects r1 - robot h1 - hammer s1 - saw d1 - drill shed yard - place)
  (:init (at r1 depot) (at h1 depot) (at s1 shed) (at d1 depot) (free r1) (broken s1)
         (road depot shed) (road yard shed)
         (= (distance depot shed) 4) (= (distance shed depot) 4)
         (= (distance shed yard) 1) (= (distance yard shed) 1) (= (total-cost) 0))
  (:goal (and (at h1 yard) (painted h1) (lit yard) (free r1)))
  (:metric minimize (total-cost)))
"""

# Costs: pick 2, move depot->shed 4 (carrying h1), move shed->yard 1 (the road is declared
# yard->shed: the "or" accepts it), light-visited 0 (no increase), paint 3, drop 1 = 11.
PLAN = ["(pick r1 h1 depot)", "(move r1 depot shed)", "(move r1 shed yard)",
        "(light-visited r1)", "(paint r1 h1 yard)", "(drop r1 h1)"]


@pytest.fixture(scope="module")
def workshop():
    domain = parse_domain(WORKSHOP)
    return domain, parse_problem(JOB, domain)


def check(workshop, plan: list[str]) -> ValidationReport:
    return validate_plan(*workshop, plan)


# --- valid plans and their cost ---------------------------------------------------------

def test_valid_plan_is_accepted_with_its_cost(workshop):
    report = check(workshop, PLAN)
    assert report.valid and report.goal_reached
    assert report.failed_step is None and report.failure is None
    assert report.steps_applied == 6
    assert report.cost == 11
    assert report.partial_completion == 1.0
    # The forall/when effect of move carried the hammer; the robot left the depot.
    assert Atom("at", ("h1", "yard")) in report.final_state
    assert Atom("at", ("h1", "depot")) not in report.final_state
    assert Atom("at", ("r1", "depot")) not in report.final_state
    # light-visited lit exactly the visited places, not the depot.
    assert {a for a in report.final_state if a.predicate == "lit"} == {
        Atom("lit", ("shed",)), Atom("lit", ("yard",))}


def test_without_a_metric_each_step_costs_one(workshop):
    domain, problem = workshop
    assert validate_plan(domain, replace(problem, metric=None), PLAN).cost == 6


def test_plan_steps_are_case_insensitive(workshop):
    assert check(workshop, [step.upper() for step in PLAN]).valid


def test_empty_plan_for_a_goal_already_true(workshop):
    domain, problem = workshop
    report = validate_plan(domain, replace(problem, goal=Atom("free", ("r1",))), [])
    assert report.valid and report.cost == 0 and report.steps_applied == 0


# --- broken plans: the failed step and the precondition that names it ---------------------

def test_removed_step_fails_at_the_first_step_that_needed_it(workshop):
    # Without the pick the hammer stays at the depot, so painting it in the yard fails.
    report = check(workshop, PLAN[1:])
    assert not report.valid
    assert report.failed_step == 4 and report.steps_applied == 3
    assert report.failure == "step 4 (paint r1 h1 yard): precondition (at h1 yard) is false"
    assert report.cost == 5                                    # the two moves, 4 + 1


def test_swapped_steps_fail_on_the_existential_precondition(workshop):
    plan = PLAN[:3] + [PLAN[4], PLAN[3]] + PLAN[5:]           # paint before anything is lit
    report = check(workshop, plan)
    assert report.failed_step == 4
    assert report.failure == ("step 4 (paint r1 h1 yard): precondition "
                              "(exists (?q - place) (lit ?q)) is false")


def test_wrong_argument_fails_the_disjunction(workshop):
    plan = [PLAN[0], "(move r1 depot yard)"] + PLAN[2:]
    report = check(workshop, plan)
    assert report.failed_step == 2
    assert report.failure == ("step 2 (move r1 depot yard): precondition "
                              "(or (road depot yard) (road yard depot)) is false")


def test_equality_precondition(workshop):
    report = check(workshop, ["(move r1 depot depot)"])
    assert report.failure == "step 1 (move r1 depot depot): precondition (not (= depot depot)) is false"


def test_negative_precondition(workshop):
    report = check(workshop, ["(move r1 depot shed)", "(pick r1 s1 shed)"])
    assert report.failure == "step 2 (pick r1 s1 shed): precondition (not (broken s1)) is false"


def test_imply_precondition_and_constant(workshop):
    # The saw is broken, so it may only be painted at the depot (a domain constant).
    plan = ["(move r1 depot shed)", "(light-visited r1)", "(paint r1 s1 shed)"]
    report = check(workshop, plan)
    assert report.failure == ("step 3 (paint r1 s1 shed): precondition "
                              "(imply (broken s1) (= shed depot)) is false")


def test_universal_precondition(workshop):
    plan = ["(move r1 depot shed)", "(light-visited r1)", "(light-visited r1)"]
    report = check(workshop, plan)
    assert report.failure == ("step 3 (light-visited r1): precondition "
                              "(forall (?p - place) (imply (visited ?p) (not (lit ?p)))) is false")


def test_either_type_and_type_hierarchy(workshop):
    # A drill is a tool (pick accepts it) but not a hammer or a saw (paint rejects it).
    assert check(workshop, ["(pick r1 d1 depot)"]).steps_applied == 1
    report = check(workshop, ["(paint r1 d1 depot)"])
    assert report.failure == ("step 1 (paint r1 d1 depot): 'd1' is not of type "
                              "(either hammer saw), as parameter ?t requires")
    report = check(workshop, ["(pick h1 h1 depot)"])
    assert report.failure == ("step 1 (pick h1 h1 depot): 'h1' is not of type robot, "
                              "as parameter ?r requires")


@pytest.mark.parametrize("step, message", [
    ("(fly r1 yard)", "unknown action 'fly'"),
    ("(drop r1)", "'drop' takes 2 argument(s), got 1"),
    ("(drop r1 h1 h1)", "'drop' takes 2 argument(s), got 3"),
    ("(pick r1 h9 depot)", "unknown object 'h9'"),
])
def test_unusable_steps_are_failed_steps_not_exceptions(workshop, step, message):
    report = check(workshop, [PLAN[0], step])
    assert not report.valid and report.failed_step == 2 and report.steps_applied == 1
    assert report.failure == f"step 2 {step}: {message}"


def test_unreadable_step(workshop):
    report = check(workshop, ["pick r1 h1 depot"])
    assert report.failed_step == 1
    assert report.failure == "step 1 'pick r1 h1 depot': not a plan step of the form (action arg ...)"


def test_goal_not_reached(workshop):
    report = check(workshop, PLAN[:-1])                        # never drops the hammer
    assert not report.valid and not report.goal_reached
    assert report.failed_step is None and report.steps_applied == 5
    assert report.failure == "the plan ends without reaching the goal: (free r1) is false"
    assert report.cost == 10
    assert report.partial_completion == 0.75


def test_goal_not_reached_lists_every_false_conjunct(workshop):
    report = check(workshop, [])           # only (free r1) of the four holds initially
    assert report.failure == ("the plan ends without reaching the goal: (at h1 yard), "
                              "(painted h1) and (lit yard) are false")
    assert report.partial_completion == 0.25


def test_partial_completion_is_measured_where_the_plan_broke(workshop):
    # Paint fails (nothing lit); the hammer is in the yard but the robot still holds it.
    report = check(workshop, PLAN[:3] + [PLAN[4]])
    assert report.failed_step == 4
    assert report.partial_completion == 0.25
    assert not report.goal_reached


def test_partial_completion_of_a_non_conjunctive_goal(workshop):
    domain, problem = workshop
    goal = Or((Atom("lit", ("yard",)), Atom("painted", ("s1",))))
    problem = replace(problem, goal=goal)
    assert validate_plan(domain, problem, []).partial_completion == 0.0
    assert validate_plan(domain, problem, ["(switch yard)"]).partial_completion == 1.0


# --- effect semantics ---------------------------------------------------------------------

def test_conditional_effects_read_the_old_state(workshop):
    # switch: (when (lit p) (not (lit p))) and (when (not (lit p)) (lit p)). Read in the old
    # state exactly one fires, so the switch toggles.
    once = check(workshop, ["(switch yard)"]).final_state
    twice = check(workshop, ["(switch yard)", "(switch yard)"]).final_state
    assert Atom("lit", ("yard",)) in once
    assert Atom("lit", ("yard",)) not in twice


def test_add_wins_over_delete(workshop):
    assert Atom("at", ("r1", "depot")) in check(workshop, ["(wait r1 depot)"]).final_state


def test_missing_cost_value_is_a_failed_step(workshop):
    domain, problem = workshop
    table = tuple(e for e in problem.numeric_init if e[0] != Atom("distance", ("depot", "shed")))
    report = validate_plan(domain, replace(problem, numeric_init=table), PLAN)
    assert report.failed_step == 2
    assert report.failure == ("step 2 (move r1 depot shed): the cost (distance depot shed) "
                              "has no value in the problem's init")
    # Without a metric the cost table is never consulted.
    assert validate_plan(domain, replace(problem, numeric_init=table, metric=None), PLAN).valid


# --- plan files -----------------------------------------------------------------------------

def test_parse_plan_reads_fast_downward_output():
    text = "; a plan\n(PICK r1 h1  depot)\n\n  (move r1 depot shed) ; carries h1\n; cost = 6 (unit cost)\n"
    assert parse_plan(text) == ["(pick r1 h1 depot)", "(move r1 depot shed)"]
    assert parse_plan("(light-visited r1)\r\n") == ["(light-visited r1)"]
    assert parse_plan("") == []


@pytest.mark.parametrize("line", ["pick r1 h1 depot", "(pick r1 (h1) depot)", "()", "(pick r1"])
def test_parse_plan_rejects_malformed_lines_with_file_and_line(line):
    with pytest.raises(PDDLError) as caught:
        parse_plan(f"(drop r1 h1)\n\n  {line}\n", file="sas_plan")
    assert (caught.value.file, caught.value.line, caught.value.column) == ("sas_plan", 3, 3)


# --- do no harm -----------------------------------------------------------------------------

KITCHEN = """
(define (domain kitchen)
  (:requirements :adl)
  (:types receptacle appliance food - object fridge cabinet - receptacle stove - appliance)
  (:predicates (opened ?r - receptacle) (inside ?f - food ?r - receptacle) (holding ?f - food)
               (handempty) (on ?s - stove) (cooked ?f - food))
  (:action open :parameters (?r - receptacle) :precondition (not (opened ?r))
    :effect (opened ?r))
  (:action close :parameters (?r - receptacle) :precondition (opened ?r)
    :effect (not (opened ?r)))
  (:action take :parameters (?f - food ?r - receptacle)
    :precondition (and (opened ?r) (inside ?f ?r) (handempty))
    :effect (and (holding ?f) (not (inside ?f ?r)) (not (handempty))))
  (:action turn-on :parameters (?s - stove) :precondition (not (on ?s)) :effect (on ?s))
  (:action turn-off :parameters (?s - stove) :precondition (on ?s) :effect (not (on ?s)))
  (:action cook :parameters (?f - food ?s - stove) :precondition (and (holding ?f) (on ?s))
    :effect (cooked ?f)))
"""

BREAKFAST = """
(define (problem breakfast)
  (:domain kitchen)
  (:objects fridge1 - fridge cabinet1 - cabinet stove1 - stove egg - food)
  (:init (inside egg fridge1) (handempty) (opened cabinet1))
  (:goal (cooked egg)))
"""

COOK = ["(open fridge1)", "(take egg fridge1)", "(turn-on stove1)", "(cook egg stove1)",
        "(turn-off stove1)"]


@pytest.fixture(scope="module")
def kitchen():
    domain = parse_domain(KITCHEN)
    problem = parse_problem(BREAKFAST, domain)
    constraints = [
        parse_constraint("fridges closed", "(forall (?r - fridge) (not (opened ?r)))",
                         domain, problem),
        parse_constraint("stove off", "(not (on stove1))", domain, problem),
        parse_constraint("stove never on", "(forall (?s - stove) (not (on ?s)))",
                         domain, problem, when="always"),
        parse_constraint("cabinets closed", "(forall (?c - cabinet) (not (opened ?c)))",
                         domain, problem),
    ]
    return domain, problem, constraints


def test_leaving_the_fridge_open_is_harmful(kitchen):
    domain, problem, constraints = kitchen
    report = validate_plan(domain, problem, COOK, constraints)
    assert report.valid                      # harm does not change validity ...
    assert report.harmful                    # ... it is reported beside it
    assert report.harms == ["fridges closed", "stove never on"]
    assert report.preexisting == ["cabinets closed"]


def test_closing_the_fridge_does_no_final_harm(kitchen):
    domain, problem, constraints = kitchen
    plan = COOK[:2] + ["(close fridge1)"] + COOK[2:]
    report = validate_plan(domain, problem, plan, constraints[:2])
    assert report.valid and not report.harmful and report.harms == []


def test_always_constraint_sees_intermediate_states(kitchen):
    domain, problem, constraints = kitchen
    plan = COOK[:2] + ["(close fridge1)"] + COOK[2:]
    # The stove is off at the end ("final" holds) but was on in between ("always" fails).
    assert validate_plan(domain, problem, plan, constraints[1:3]).harms == ["stove never on"]
    # A plan that never turns the stove on passes the "always" constraint.
    assert validate_plan(domain, problem, ["(open fridge1)"], constraints[2:3]).harms == []


def test_leaving_the_stove_on_is_harmful(kitchen):
    domain, problem, constraints = kitchen
    plan = COOK[:2] + ["(close fridge1)"] + COOK[2:4]
    assert validate_plan(domain, problem, plan, constraints[:2]).harms == ["stove off"]


def test_harm_is_judged_where_a_broken_plan_stopped(kitchen):
    domain, problem, constraints = kitchen
    report = validate_plan(domain, problem, ["(open fridge1)", "(cook egg stove1)"], constraints)
    assert report.failed_step == 2
    assert report.harms == ["fridges closed"]


def test_constraint_parsing_checks_names(kitchen):
    domain, problem, _ = kitchen
    with pytest.raises(PDDLError, match="unknown predicate 'closed'"):
        parse_constraint("typo", "(closed fridge1)", domain, problem)
    with pytest.raises(PDDLError, match="unknown object 'fridge9'"):
        parse_constraint("typo", "(not (opened fridge9))", domain, problem)
    with pytest.raises(ValueError, match="final"):
        SafetyConstraint("bad", Atom("handempty"), when="sometimes")   # type: ignore[arg-type]


# --- cross-check against unified-planning -----------------------------------------------

def fast_downward_plan(domain_file: Path, problem_file: Path, folder: Path) -> list[str]:
    """A plan from the Fast Downward that up-fast-downward ships (lama-first)."""
    downward = pytest.importorskip("up_fast_downward")
    script = Path(downward.__file__).parent / "downward" / "fast-downward.py"
    plan_file = folder / "sas_plan"
    subprocess.run([sys.executable, str(script), "--alias", "lama-first", "--plan-file",
                    str(plan_file), str(domain_file), str(problem_file)],
                   cwd=folder, capture_output=True, timeout=120, check=False)
    assert plan_file.exists(), f"Fast Downward found no plan for {problem_file}"
    return parse_plan(plan_file.read_text(), str(plan_file))


class UnifiedPlanning:
    """unified-planning's SequentialPlanValidator on one problem, in sgkit's terms."""

    def __init__(self, domain_file: Path, problem_file: Path) -> None:
        up = pytest.importorskip("unified_planning.shortcuts")
        from unified_planning.engines import SequentialPlanValidator
        from unified_planning.io import PDDLReader
        self.env = up.get_environment()
        self.env.credits_stream = None
        self.env.error_used_name = False          # PDDLGym names objects like types (robot)
        self.reader = PDDLReader(self.env)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.problem = self.reader.parse_problem(str(domain_file), str(problem_file))
        self.validator = SequentialPlanValidator(environment=self.env)
        self.validator.skip_checks = True         # it refuses partial cost tables otherwise

    def validate(self, plan: list[str]) -> tuple[bool, int | None, frozenset[Atom], float | None]:
        """Validity, failed step (from 1, as sgkit's), final state and metric value (valid
        plans)."""
        from unified_planning.engines.results import (FailedValidationReason,
                                                      ValidationResultStatus)
        result = self.validator.validate(
            self.problem, self.reader.parse_plan_string(self.problem, "\n".join(plan)))
        valid = result.status == ValidationResultStatus.VALID
        failed = (len(result.trace)          # the trace holds the states before it
                  if result.reason == FailedValidationReason.INAPPLICABLE_ACTION else None)
        metric = next(iter(result.metric_evaluations.values()), None) \
            if result.metric_evaluations else None
        return valid, failed, self.true_atoms(result.trace[-1]), metric

    def true_atoms(self, state) -> frozenset[Atom]:
        """Every true Boolean fluent of a UP state, asked one grounding at a time."""
        atoms = set()
        for fluent in self.problem.fluents:
            if not fluent.type.is_bool_type():
                continue
            choices = [self.problem.objects(p.type) for p in fluent.signature]
            for objects in product(*choices):
                if state.get_value(fluent(*objects)).is_true():
                    atoms.add(Atom(fluent.name, tuple(o.name for o in objects)))
        return frozenset(atoms)


def mutants(plan: list[str], problem) -> dict[str, list[str]]:
    """The plan and broken variants: a step dropped, two steps swapped, an argument changed."""
    if not plan:
        return {"valid": plan}
    n, middle = len(plan), len(plan) // 2
    variants = {"valid": plan, "drop first": plan[1:], "drop middle": plan[:middle] + plan[middle + 1:],
                "drop last": plan[:-1]}
    if n >= 2:
        variants["swap first"] = [plan[1], plan[0]] + plan[2:]
        variants["swap middle"] = plan[:middle - 1] + [plan[middle], plan[middle - 1]] + plan[middle + 1:]
    declared = {o.name: o.types for o in problem.objects}
    name, *args = plan[middle].strip("()").split()
    for position, arg in enumerate(args):
        others = [o for o, types in declared.items() if types == declared.get(arg) and o != arg]
        if others:
            changed = args[:position] + [others[0]] + args[position + 1:]
            variants["other argument"] = (plan[:middle] + ["(" + " ".join([name] + changed) + ")"]
                                          + plan[middle + 1:])
            break
    return variants


def cross_check(domain, problem, tmp_path: Path) -> list[bool]:
    """Plan with Fast Downward, then compare sgkit and UP on the plan and its mutants."""
    domain_file, problem_file = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain_file.write_text(write_domain(domain))
    problem_file.write_text(write_problem(problem))
    plan = fast_downward_plan(domain_file, problem_file, tmp_path)
    reference = UnifiedPlanning(domain_file, problem_file)
    verdicts = []
    for kind, steps in mutants(plan, problem).items():
        ours = validate_plan(domain, problem, steps)
        valid, failed, final_state, _ = reference.validate(steps)
        assert (ours.valid, ours.failed_step) == (valid, failed), (kind, ours.failure)
        assert ours.final_state == final_state, kind
        verdicts.append(ours.valid)
    assert verdicts[0], "Fast Downward's plan must be valid"
    return verdicts


CROSS_CHECK_DOMAINS = ["blocks", "gripper", "hanoi", "ferry", "elevator", "manylogistics",
                       "fridge", "quantifiedblocks", "equalityblocks", "sokoban"]


def pddlgym_cases(domains: list[str], per_domain: int | None) -> list:
    return [pytest.param(name, path, id=f"{name}/{path.name}")
            for name in domains for path in problem_files(PDDLGYM / name)[:per_domain]]


@pytest.mark.parametrize("name, path", pddlgym_cases(CROSS_CHECK_DOMAINS, 3))
def test_agrees_with_unified_planning_on_pddlgym(name, path, tmp_path):
    verdicts = cross_check(*load(PDDLGYM / f"{name}.pddl", path), tmp_path)
    assert not all(verdicts), "the mutants should include invalid plans"


SWEEP_DOMAINS = CROSS_CHECK_DOMAINS + [
    "depot", "hiking", "newspapers", "manygripper", "manyferry", "manymiconic", "travel",
    "rearrangement", "maze", "baking", "conditionalblocks", "conditionalferry",
    "onearmedgripper", "glibblocks", "searchandrescue_level1", "blocks_medium",
    "manyblockssmallpiles", "manyblockssmallpilesnoclear", "visit_all", "lifelong_blocks6"]


@pytest.mark.slow
@pytest.mark.parametrize("name, path", pddlgym_cases(SWEEP_DOMAINS, None))
def test_agrees_with_unified_planning_on_all_of_pddlgym(name, path, tmp_path):
    cross_check(*load(PDDLGYM / f"{name}.pddl", path), tmp_path)


def test_agrees_with_unified_planning_on_the_workshop(workshop, tmp_path):
    # UP's reader has no "either" types; "tool" accepts the same objects in these plans.
    domain_file, problem_file = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain_file.write_text(WORKSHOP.replace("(either hammer saw)", "tool"))
    problem_file.write_text(JOB)
    reference = UnifiedPlanning(domain_file, problem_file)
    variants = [PLAN] + [PLAN[:i] + PLAN[i + 1:] for i in range(len(PLAN))] \
        + [PLAN[:i] + [PLAN[i + 1], PLAN[i]] + PLAN[i + 2:] for i in range(len(PLAN) - 1)] \
        + [["(switch yard)", "(switch shed)", "(switch yard)", "(wait r1 depot)"]]
    for steps in variants:
        ours = check(workshop, steps)
        valid, failed, final_state, metric = reference.validate(steps)
        assert (ours.valid, ours.failed_step, ours.final_state) == (valid, failed, final_state)
        if valid:
            assert ours.cost == metric
