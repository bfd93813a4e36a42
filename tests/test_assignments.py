"""The course assignments' checkers: they pass the model answers and fail wrong ones.

(a) every checker passes the model answers, the solution cells of the source notebooks in
    ``course/source/`` (run here top to bottom, their small checks included);
(b) every checker fails a typical wrong answer, on the right cases, with the right hint, and
    refuses the shortcuts: calling sgkit's own h_add, search, loss or PLOI code;
(c) expansions are counted on the operators, missing data is an error, and a report turns
    into partial credit and JSON.

nbgrader itself (release, autograde) is tested in ``tests/test_course.py``.
"""

from __future__ import annotations

import contextlib
import io
import json
from functools import cache
from pathlib import Path

import nbformat
import pytest
import torch

from sgkit.assignments import (MissingData, Report, check_h_add, check_incremental,
                               check_message_passing, check_pddl_model, check_ploi_loss,
                               check_search, check_sufficient, instructor)
from sgkit.assignments import problems
from sgkit.assignments.guard import ForbiddenCall, forbid, forbidden_functions
from sgkit.assignments.heuristic_check import unit_cost
from sgkit.assignments.report import attempt
from sgkit.assignments.search_check import CountingTask, ExpansionLimit
from sgkit.heuristics.relaxation import HAdd
from sgkit.learning.models import mlp
from sgkit.search.common import extract_plan

COURSE = Path(__file__).resolve().parent.parent / "course"


@cache
def answers(assignment: str) -> dict:
    """The names the source notebook defines, running its code cells up to the practice
    check: the model answers, the given code, and its small checks passing on the way."""
    path = COURSE / "source" / assignment / f"{assignment}.ipynb"
    namespace: dict = {"display": lambda *shown: None}
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.metadata.get("nbgrader", {}).get("grade_id") == "practice-check":
            break
        if cell.cell_type == "code":
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(cell.source, f"{path.name}:{cell.id}", "exec"), namespace)
    return namespace


def h_add_answer(task, state):
    return answers("assignment1_h_add")["h_add"](task, state)


def search_answers():
    names = answers("assignment2_search")
    return names["greedy_best_first"], names["enforced_hill_climbing"]


def layer_answer():
    return answers("assignment3_message_passing_and_ploi_loss")["MessagePassingLayer"]


def loss_answer(logits, targets, weight):
    return answers("assignment3_message_passing_and_ploi_loss")["ploi_loss"](logits, targets,
                                                                             weight)


def failed(report: Report) -> dict[str, str]:
    """The failed cases by name, with their hints."""
    return {case.name: case.hint for case in report.cases if not case.passed}


# --- the report -------------------------------------------------------------------------------

def test_report_table_and_verdict():
    report = Report("demo")
    assert not report.passed                       # no cases: nothing was shown to work
    report.add("first", "1", "1", True)
    report.add("second", "2", "3", False, "add, do not multiply")
    text = str(report)
    assert text.splitlines()[0] == "demo: FAILED (1/2 cases)"
    assert "second" in text and "FAIL" in text and "add, do not multiply" in text
    assert "<table>" in report._repr_html_()
    assert not report.passed and [c.name for c in report.failed] == ["second"]


def test_a_student_exception_is_one_line():
    def broken():
        raise ValueError("no such fact\nsecond line")
    assert attempt(broken) == (None, "ValueError: no such fact")


# --- assignment 1: h_add ------------------------------------------------------------------------

def test_h_add_checker_passes_the_model_answer():
    assert check_h_add(h_add_answer).passed


def test_h_add_checker_refuses_sgkits_own_h_add():
    """The shortcut of the issue: HAdd(task)(state) is refused on every case, at run time."""
    report = check_h_add(lambda task, state: HAdd(task)(state))
    assert not any(case.passed for case in report.cases)
    assert all(case.got.startswith("refused: it calls sgkit.heuristics.") for case in report.cases)
    assert "write the function yourself" in report.cases[0].hint
    assert check_h_add(h_add_answer).passed         # the guard put HAdd's code back


def test_a_refusal_cannot_be_swallowed():
    def swallows(task, state):
        try:
            return HAdd(task)(state)
        except BaseException:
            return h_add_answer(task, state)
    report = check_h_add(swallows)
    assert not any(case.passed for case in report.cases)


def test_h_add_checker_recognises_h_max(wrong_submission, submitted):
    report = check_h_add(submitted(wrong_submission["h_max_mistake"], "h_add"))
    hints = failed(report)
    assert "blocks-6: 6 states" in hints and "h_max" in hints["blocks-6: 6 states"]
    # h_max agrees where h_add is 0 or infinite: those cases pass.
    assert "unreachable goal" not in hints and "blocks-6: a goal state" not in hints


def test_h_add_checker_recognises_ignored_costs():
    def unit_cost_h_add(task, state):
        return h_add_answer(unit_cost(task), state)
    hints = failed(check_h_add(unit_cost_h_add))
    (sgplan,) = [name for name in hints if name.startswith("sgplan")]
    assert list(hints) == [sgplan]                 # only the task with real costs differs
    assert "costs are ignored" in hints[sgplan]


def test_h_add_checker_reports_an_exception_per_case():
    def crashes_on_big_tasks(task, state):
        if len(task.facts) > 100:
            raise ValueError("too many facts")
        return h_add_answer(task, state)
    report = check_h_add(crashes_on_big_tasks)
    assert not report.passed
    got = {case.name: case.got for case in report.cases}
    assert got["blocks-10: 6 states"] == "ValueError: too many facts"
    assert "blocks-6: 6 states" not in failed(report)


# --- assignment 2: greedy best-first search and enforced hill-climbing ---------------------------

def test_search_checker_passes_the_model_answers():
    report = check_search(*search_answers())
    assert report.passed, str(report)


def test_search_checker_tolerates_another_tie_breaking_and_a_late_goal_test():
    """A correct GBFS that tests the goal at expansion and breaks ties by h only still passes."""
    from heapq import heappop, heappush
    from itertools import count

    def late_gbfs(task, h):
        parents, tie = {task.init: None}, count()
        frontier = [(h(task.init), -next(tie), task.init)]      # last in, first out
        while frontier:
            _, _, state = heappop(frontier)
            if task.is_goal(state):
                return extract_plan(parents, state)
            for op, child in task.successors(state):
                if child not in parents:
                    parents[child] = (state, op)
                    heappush(frontier, (h(child), -next(tie), child))
        return None
    report = check_search(late_gbfs, search_answers()[1])
    assert report.passed, str(report)


def test_search_checker_fails_an_invalid_plan_clearly():
    def skips_a_step(task, h):
        plan = search_answers()[0](task, h)
        return plan[1:] if plan else plan
    report = check_search(skips_a_step, search_answers()[1])
    hints = failed(report)
    assert "gbfs: blocks-6" in hints and "parent pointers" in hints["gbfs: blocks-6"]
    case = next(c for c in report.cases if c.name == "gbfs: blocks-6")
    assert case.got.startswith("invalid: step 1 ")      # the validator's message
    assert not any(name.startswith("ehc") for name in hints)


def test_search_checker_fails_a_search_that_forgets_visited_states():
    """Hill-climbing without memory wanders: the runaway limit stops it, it does not hang."""
    def breadth_first(task, h):                 # ignores h: correct plans, far too much work
        parents, frontier = {task.init: None}, [task.init]
        for state in frontier:
            if task.is_goal(state):
                return extract_plan(parents, state)
            for op, child in task.successors(state):
                if child not in parents:
                    parents[child] = (state, op)
                    frontier.append(child)
        return None
    report = check_search(search_answers()[0], breadth_first)
    hints = failed(report)
    assert "ehc: blocks-8" in hints and "smaller h" in hints["ehc: blocks-8"]
    assert not any(name.startswith("gbfs") for name in hints)


def test_search_checker_wants_none_when_no_plan_exists():
    report = check_search(lambda task, h: [], search_answers()[1])
    hints = failed(report)
    assert "gbfs: blocks-3 unsolvable" in hints
    assert "gbfs: blocks-3 already solved" not in hints     # [] is right there


def test_counting_task_counts_each_state_once_and_stops_runaways():
    from sgkit.domains.blocks import blocks_domain, generate
    from sgkit.grounding import ground
    task = ground(blocks_domain(), generate(3, 3, seed=1))
    counting = CountingTask.wrap(task, limit=2)
    list(counting.applicable(task.init))
    list(counting.successors(task.init))
    assert counting.expanded == 1 and counting.goal == task.goal
    child = next(iter(task.successors(task.init)))[1]
    list(counting.successors(child))
    with pytest.raises(ExpansionLimit):
        list(counting.successors(task.init))
    on_operators = CountingTask.wrap(task, limit=10)
    for op in on_operators.operators:          # a loop over the operators counts the same
        if op.applicable(task.init):
            op.apply(task.init)
    assert on_operators.expanded == 1


# --- assignment 3: message passing and PLOI's loss -----------------------------------------------

def test_message_passing_checker_passes_the_model_answer():
    report = check_message_passing(layer_answer())
    assert report.passed, str(report)


def summed(values, receivers, nodes):
    """The sum over incoming arcs, the student's own (sgkit's sum_incoming is blocked)."""
    return values.new_zeros(nodes, values.shape[1]).index_add_(0, receivers, values)


class SumLayer(layer_answer()):
    """A typical mistake: the sum of the incoming edges instead of their mean."""

    def forward(self, v, e, senders, receivers):
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        return self.update_node(torch.cat([v, summed(e, receivers, len(v))], dim=1)), e


class NaNLayer(layer_answer()):
    """Another: dividing by the count of incoming arcs without guarding against 0."""

    def forward(self, v, e, senders, receivers):
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        count = torch.bincount(receivers, minlength=len(v)).unsqueeze(1)
        mean = summed(e, receivers, len(v)) / count
        return self.update_node(torch.cat([v, mean], dim=1)), e


def test_message_passing_checker_recognises_a_sum():
    hints = failed(check_message_passing(SumLayer))
    assert "sum of the incoming edges" in hints["one step: node update (mean)"]
    assert "one step: edge update" not in hints and "one step: output shapes" not in hints


def test_message_passing_checker_recognises_swapped_ends():
    class Swapped(layer_answer()):
        def forward(self, v, e, senders, receivers):
            return super().forward(v, e, receivers, senders)   # messages flow backwards
    hints = failed(check_message_passing(Swapped))
    assert "[e, v_receiver, v_sender]" in hints["one step: edge update"]


def test_message_passing_checker_reports_the_stub_itself():
    class Stub(layer_answer()):
        def forward(self, v, e, senders, receivers):
            raise NotImplementedError("your code here")
    report = check_message_passing(Stub)
    assert report.cases[0].got == "NotImplementedError: your code here"
    assert not any(case.passed for case in report.cases)


def test_message_passing_checker_catches_nan_for_nodes_without_incoming_arcs():
    hints = failed(check_message_passing(NaNLayer))
    assert list(hints)[0] == "one step: nodes without incoming arcs"
    assert "one step: node update (mean)" not in hints


def test_message_passing_checker_reports_a_changed_architecture():
    class Wider(layer_answer()):
        def __init__(self, hidden):
            super().__init__(hidden)
            self.update_node = mlp(2 * hidden, 2 * hidden, hidden)
    report = check_message_passing(Wider)
    assert not report.passed
    assert report.cases[0].got.startswith("RuntimeError: Error(s) in loading state_dict")


def test_ploi_loss_checker_passes_the_model_answer():
    assert check_ploi_loss(loss_answer).passed


def test_ploi_loss_checker_fails_a_loss_without_weights():
    def unweighted(logits, targets, positive_weight):
        return torch.nn.functional.binary_cross_entropy_with_logits(logits, targets)
    hints = failed(check_ploi_loss(unweighted))
    assert "ignores lambda" in hints["20 objects, lambda 0.7"]


def test_ploi_loss_checker_fails_a_loss_that_overflows():
    def naive(logits, targets, positive_weight):
        p = torch.sigmoid(logits)
        return -(positive_weight * targets * torch.log(p)
                 + (1 - positive_weight) * (1 - targets) * torch.log(1 - p)).mean()
    hints = failed(check_ploi_loss(naive))
    assert list(hints) == ["logits of +-60"] and "logsigmoid" in hints["logits of +-60"]




def test_search_checker_counts_expansions_on_the_operators(wrong_submission, submitted):
    """A blind BFS that loops over task.operators (never task.successors) is counted too,
    and fails the efficiency bound (the issue: it used to report 0 expansions)."""
    blind = submitted(wrong_submission["blind_over_operators"], "greedy_best_first")
    report = check_search(blind, search_answers()[1])
    case = next(c for c in report.cases if c.name == "gbfs: blocks-6")
    assert not case.passed and int(case.got.split()[-2]) > 1000      # "..., N expansions"
    assert "order the frontier by h" in case.hint


def test_search_checker_refuses_sgkits_searches_however_reached():
    from sgkit.planner import solve_task
    from sgkit.search import greedy_best_first
    report = check_search(lambda task, h: greedy_best_first(task, h).plan,
                          lambda task, h: solve_task(task, "ehc", "ff").plan)
    assert not any(case.passed for case in report.cases)
    refused = {case.got.split()[3] for case in report.cases}
    assert "sgkit.search.best_first.greedy_best_first" in refused
    assert all(name.startswith("sgkit.search.") for name in refused)   # however it got there


def test_the_guard_restores_every_function():
    functions = forbidden_functions("sgkit.search", allow=("extract_plan",))
    codes = [f.__code__ for f in functions]
    with forbid(functions) as trips:
        from sgkit.search import breadth_first_search
        with pytest.raises(ForbiddenCall):
            breadth_first_search(None)
    assert trips == ["sgkit.search.uninformed.breadth_first_search"]
    assert [f.__code__ for f in functions] == codes
    assert extract_plan({1: None}, 1) == []


def test_learning_checkers_refuse_sgkits_own_layer_and_loss():
    from sgkit.learning.models import mean_incoming
    from sgkit.learning.loss import weighted_bce

    class Shortcut(layer_answer()):
        def forward(self, v, e, senders, receivers):
            e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
            return self.update_node(torch.cat([v, mean_incoming(e, receivers, len(v))], 1)), e
    layer = check_message_passing(Shortcut)
    assert layer.cases[0].got == "refused: it calls sgkit.learning.models.mean_incoming"
    loss = check_ploi_loss(weighted_bce)
    assert not any(case.passed for case in loss.cases)


# --- assignment 4: a domain in PDDL ---------------------------------------------------------------

FETCH = COURSE / "instructor" / "fetch"


def graded_pddl(domain_text: str) -> Report:
    settings = json.loads((COURSE / "instructor" / "held_out.json").read_text())["pddl_model"]
    return check_pddl_model(domain_text, [str(COURSE / "instructor" / p)
                                          for p in settings["problems"]],
                            str(COURSE / "instructor" / settings["reference"]))


def test_pddl_checker_passes_the_model_answer_against_the_rules():
    report = graded_pddl(answers("assignment4_pddl_model")["DOMAIN"])
    assert report.passed and len(report.cases) == 6, str(report)


def test_pddl_checker_catches_a_model_that_allows_too_much():
    domain = answers("assignment4_pddl_model")["DOMAIN"].replace(
        "(and (robot-at ?r) (at ?i ?r) (hand-empty))", "(and (robot-at ?r) (at ?i ?r))")
    hints = failed(graded_pddl(domain))
    assert set(hints) == {"two-items.pddl", "three-items.pddl"}
    assert all("allows what the rules forbid" in hint for hint in hints.values())


def test_pddl_checker_catches_a_missing_delete_and_a_precondition_too_many():
    answer = answers("assignment4_pddl_model")["DOMAIN"]
    no_delete = failed(graded_pddl(answer.replace("(not (at ?i ?r)) ", "")))
    assert list(no_delete) == ["tidy.pddl"] and "delete" in no_delete["tidy.pddl"]
    strict = answer.replace("(and (robot-at ?from) (door ?from ?to))",
                            "(and (robot-at ?from) (door ?from ?to) (hand-empty))")
    report = graded_pddl(strict)
    assert 0 < report.score(10) < 10 and "locked-out.pddl" not in failed(report)


def test_pddl_checker_reports_a_parse_error_with_its_place():
    report = graded_pddl(answers("assignment4_pddl_model")["DOMAIN"].replace("(:types", "(:typs"))
    assert report.cases[0].got.startswith("<your domain>:") and report.score(10) == 0


# --- assignment 5: PLOI -------------------------------------------------------------------------

def test_ploi_checkers_pass_the_model_answers():
    names = answers("assignment5_ploi")
    assert check_incremental(names["incremental_plan"]).passed
    assert check_sufficient(names["sufficient_objects"]).passed


def test_ploi_checker_fails_a_loop_that_does_not_validate_on_the_full_problem():
    from sgkit.planner import solve

    def trusting(domain, problem, scores, gamma):
        keep = {name for name, score in scores.items() if score >= gamma}
        found = solve(domain, problem.restrict(keep, domain))
        return found.actions, [len(problem.restrict(keep, domain).objects)]
    report = check_incremental(trusting)
    assert not report.passed and report.score(6) > 0
    assert any("validate each reduced plan" in hint for hint in failed(report).values())


def test_ploi_checkers_refuse_sgkits_own_ploi():
    from sgkit.learning.labels import sufficient_objects
    from sgkit.learning.planners import incremental
    loop = check_incremental(lambda d, p, s, g: (incremental(d, p, s, gamma=g).actions, []))
    assert all(c.got == "refused: it calls sgkit.learning.planners.incremental" for c in loop.cases)
    labels = check_sufficient(lambda d, p, order: sufficient_objects(d, p))
    assert not any(case.passed for case in labels.cases)


def test_sufficient_checker_wants_the_greedy_set_of_the_given_order():
    def keeps_everything(domain, problem, order):
        return {o.name for o in problem.objects}
    hints = failed(check_sufficient(keeps_everything))
    assert hints and all("in the order given" in hint for hint in hints.values())


# --- held-out data, partial credit, JSON ---------------------------------------------------------

def test_missing_pddlgym_data_is_an_error_naming_the_fix(monkeypatch, tmp_path):
    monkeypatch.setattr(problems, "PDDLGYM", tmp_path)
    with pytest.raises(MissingData, match="fetch_test_data.py"):
        check_h_add(h_add_answer, pddlgym=[("gripper", "prob03.pddl")])


def test_the_instructors_problems_need_the_instructors_folder(monkeypatch):
    monkeypatch.delenv(problems.INSTRUCTOR, raising=False)
    with pytest.raises(MissingData, match="nbgrader autograde"):
        instructor("h_add")
    monkeypatch.setenv(problems.INSTRUCTOR, str(COURSE / "instructor"))
    settings = instructor("pddl_model")
    assert Path(settings["reference"]).is_file() and len(settings["problems"]) == 5
    assert instructor("h_add")["seed"] != problems.PRACTICE_SEED


def test_held_out_problems_are_not_the_practice_ones(monkeypatch):
    monkeypatch.setenv(problems.INSTRUCTOR, str(COURSE / "instructor"))
    held_out = check_h_add(h_add_answer, **instructor("h_add"))
    practice = check_h_add(h_add_answer)
    assert held_out.passed and practice.passed
    assert [c.expected for c in held_out.cases] != [c.expected for c in practice.cases]
    assert any(c.name.startswith("manylogistics") for c in held_out.cases)


def test_a_report_grades_with_partial_credit_and_writes_json(tmp_path, wrong_submission,
                                                            submitted):
    report = check_h_add(submitted(wrong_submission["h_max_mistake"], "h_add"))
    passing = len(report.cases) - len(report.failed)
    assert 0 < passing < len(report.cases)
    score = report.grade(10, "h_add", tmp_path)
    assert score == round(10 * passing / len(report.cases), 2)
    written = json.loads((tmp_path / "h_add.grade.json").read_text())
    assert written["score"] == score and written["max_score"] == 10
    assert [c["passed"] for c in written["cases"]] == [c.passed for c in report.cases]
