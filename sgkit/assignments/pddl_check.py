"""Grading assignment 4: a small domain modelled in PDDL, solved and validated (thesis 2.1.2).

The student writes a domain from rules stated in English (its types, predicates and actions
are named, so that plans can be compared). A model is right when it allows exactly what the
rules allow, and that is what ``check_pddl_model`` tests on each problem, with sgkit's
breadth-first search (shortest plans) in both the student's domain and the instructor's
reference domain:

* the student's shortest plan must be **valid under the rules** (the reference domain): a
  plan the rules reject means the model allows too much (a missing precondition or delete);
* it must be **as short** as the rules' shortest, and the rules' shortest plan must be
  valid in the student's model: otherwise the model forbids too much;
* a problem the rules cannot solve must have no plan in the model either.

Without a reference domain (a student's practice run) each problem only has to parse, be
solved, and have its plan replayed by :func:`sgkit.validate.validate_plan`. The reference
domain and the graded problems are the instructor's files (:func:`.problems.instructor`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from ..errors import PDDLError
from ..pddl import Domain, parse_domain, parse_problem
from ..planner import solve
from ..search.result import PlanResult
from ..validate import validate_plan
from .report import Report

TIMEOUT = 30.0          # seconds per breadth-first search; the graded problems need far less
TOO_MUCH = ("your model allows what the rules forbid: a precondition or a delete is missing "
            "(the validator names the step)")
TOO_LITTLE = ("your model forbids what the rules allow: a precondition too many, or an effect "
              "(an add or a delete) missing")


def _read(source: str) -> tuple[str, str]:
    """(text, name) of a PDDL source given as text or as the path of a ``.pddl`` file."""
    if source.strip().endswith(".pddl") and "\n" not in source.strip():
        return Path(source).read_text(), Path(source).name
    return source, "<problem>"


def _plan(result: PlanResult) -> str:
    return f"{len(result.actions)} steps" if result.solved else f"no plan ({result.reason})"


def _practice(report: Report, name: str, domain: Domain, text: str) -> None:
    """Practice: the problem parses, sgkit solves it, and the plan replays in the model."""
    problem = parse_problem(text, domain, name)
    found = solve(domain, problem, "bfs", timeout=TIMEOUT)
    if not found.solved:
        report.add(name, "a plan", _plan(found), False, TOO_LITTLE)
        return
    replay = validate_plan(domain, problem, found.actions)
    report.add(name, "a plan the validator accepts", _plan(found) if replay.valid
               else f"invalid: {replay.failure}", replay.valid,
               "the goal must hold after the plan: check the effects")


def _graded(report: Report, name: str, domain: Domain, text: str, rules: Domain) -> None:
    """Graded: the model's shortest plans are the rules' shortest plans."""
    mine, theirs = parse_problem(text, domain, name), parse_problem(text, rules, name)
    found = solve(domain, mine, "bfs", timeout=TIMEOUT)
    expected = solve(rules, theirs, "bfs", timeout=TIMEOUT)
    if not expected.solved:
        report.add(name, "no plan (the rules allow none)", _plan(found), not found.solved,
                   TOO_MUCH)
        return
    wanted = f"a valid plan of {len(expected.actions)} steps"
    if not found.solved:
        report.add(name, wanted, _plan(found), False, TOO_LITTLE)
        return
    under_rules = validate_plan(rules, theirs, found.actions)
    accepts_theirs = validate_plan(domain, mine, expected.actions)
    if not under_rules.valid:
        report.add(name, wanted, f"invalid under the rules: {under_rules.failure}", False,
                   TOO_MUCH)
    elif not accepts_theirs.valid:
        report.add(name, wanted, f"your model rejects the rules' plan: {accepts_theirs.failure}",
                   False, TOO_LITTLE)
    else:
        same = len(found.actions) == len(expected.actions)
        report.add(name, wanted, f"a valid plan of {len(found.actions)} steps", same,
                   TOO_LITTLE)


def check_pddl_model(domain_text: str, problems: Sequence[str],
                     reference: str | None = None) -> Report:
    """Grade a PDDL domain (text) on ``problems`` (texts or ``.pddl`` paths), against the
    ``reference`` domain (text or path) if given; display the report."""
    report = Report("a domain in PDDL (assignment 4)")
    try:
        domain = parse_domain(domain_text, "<your domain>")
    except PDDLError as error:
        report.add("your domain parses", "a domain", str(error), False,
                   "fix the PDDL at the line and column the message names")
        for source in problems:
            report.add(_read(source)[1], "a plan", "not tried: the domain does not parse", False)
        return report
    report.add("your domain parses", "a domain", f"{len(domain.actions)} actions", True)
    rules = None if reference is None else parse_domain(*_read(reference))
    for source in problems:
        text, name = _read(source)
        try:
            if rules is None:
                _practice(report, name, domain, text)
            else:
                _graded(report, name, domain, text, rules)
        except PDDLError as error:
            report.add(name, "the problem parses with your domain", str(error), False,
                       "use exactly the types, predicates and action names the rules give")
    return report
