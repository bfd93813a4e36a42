"""The course assignments: their checkers grade right and wrong answers, their notebooks run.

(a) every checker passes sgkit's model answers (``sgkit.assignments.solutions``);
(b) every checker fails a typical wrong answer, on the right cases, with the right hint;
(c) every assignment notebook, with its stubs replaced by calls to the model answers, runs
    top to bottom and its grading cells report PASSED; and it is committed stripped.
"""

from __future__ import annotations

import ast
from pathlib import Path

import nbformat
import pytest
import torch
from nbclient import NotebookClient

from sgkit.assignments import (Report, check_h_add, check_message_passing, check_ploi_loss,
                               check_search, solutions)
from sgkit.assignments.heuristic_check import unit_cost
from sgkit.assignments.report import attempt
from sgkit.assignments.search_check import CountingTask, ExpansionLimit
from sgkit.heuristics.relaxation import HAdd, HMax
from sgkit.learning.models import mlp, sum_incoming
from sgkit.search.common import extract_plan

FOLDER = Path(__file__).resolve().parent.parent / "notebooks" / "assignments"
NOTEBOOKS = sorted(FOLDER.glob("*.ipynb"))
STUB = 'raise NotImplementedError("your code here")'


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

def test_h_add_checker_passes_the_model_answer_and_sgkit():
    assert check_h_add(solutions.h_add).passed
    assert check_h_add(lambda task, state: HAdd(task)(state)).passed


def test_h_add_checker_recognises_h_max():
    report = check_h_add(lambda task, state: HMax(task)(state))
    hints = failed(report)
    assert "blocks-6: 6 states" in hints and "h_max" in hints["blocks-6: 6 states"]
    # h_max agrees where h_add is 0 or infinite: those cases pass.
    assert "unreachable goal" not in hints and "blocks-6: a goal state" not in hints


def test_h_add_checker_recognises_ignored_costs():
    def unit_cost_h_add(task, state):
        return solutions.h_add(unit_cost(task), state)
    hints = failed(check_h_add(unit_cost_h_add))
    (sgplan,) = [name for name in hints if name.startswith("sgplan")]
    assert list(hints) == [sgplan]                 # only the task with real costs differs
    assert "costs are ignored" in hints[sgplan]


def test_h_add_checker_reports_an_exception_per_case():
    def crashes_on_big_tasks(task, state):
        if len(task.facts) > 100:
            raise ValueError("too many facts")
        return solutions.h_add(task, state)
    report = check_h_add(crashes_on_big_tasks)
    assert not report.passed
    got = {case.name: case.got for case in report.cases}
    assert got["blocks-10: 6 states"] == "ValueError: too many facts"
    assert "blocks-6: 6 states" not in failed(report)


# --- assignment 2: greedy best-first search and enforced hill-climbing ---------------------------

def test_search_checker_passes_the_model_answers():
    report = check_search(solutions.greedy_best_first, solutions.enforced_hill_climbing)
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
    report = check_search(late_gbfs, solutions.enforced_hill_climbing)
    assert report.passed, str(report)


def test_search_checker_fails_an_invalid_plan_clearly():
    def skips_a_step(task, h):
        plan = solutions.greedy_best_first(task, h)
        return plan[1:] if plan else plan
    report = check_search(skips_a_step, solutions.enforced_hill_climbing)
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
    report = check_search(solutions.greedy_best_first, breadth_first)
    hints = failed(report)
    assert "ehc: blocks-8" in hints and "smaller h" in hints["ehc: blocks-8"]
    assert not any(name.startswith("gbfs") for name in hints)


def test_search_checker_wants_none_when_no_plan_exists():
    report = check_search(lambda task, h: [], solutions.enforced_hill_climbing)
    hints = failed(report)
    assert "gbfs: blocks-3 unsolvable" in hints
    assert "gbfs: blocks-3 already solved" not in hints     # [] is right there


def test_counting_task_counts_each_state_once_and_stops_runaways():
    from sgkit.domains.blocks import blocks_domain, generate
    from sgkit.grounding import ground
    task = ground(blocks_domain(), generate(3, 3, seed=1))
    counting = CountingTask(task, limit=2)
    list(counting.applicable(task.init))
    list(counting.successors(task.init))
    assert counting.expanded == 1 and counting.goal == task.goal
    child = next(iter(task.successors(task.init)))[1]
    list(counting.successors(child))
    with pytest.raises(ExpansionLimit):
        counting.successors(task.init)


# --- assignment 3: message passing and PLOI's loss -----------------------------------------------

def test_message_passing_checker_passes_the_model_answer():
    report = check_message_passing(solutions.MessagePassingLayer)
    assert report.passed, str(report)


class SumLayer(solutions.MessagePassingLayer):
    """A typical mistake: the sum of the incoming edges instead of their mean."""

    def forward(self, v, e, senders, receivers):
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        return self.update_node(torch.cat([v, sum_incoming(e, receivers, len(v))], dim=1)), e


class NaNLayer(solutions.MessagePassingLayer):
    """Another: dividing by the count of incoming arcs without guarding against 0."""

    def forward(self, v, e, senders, receivers):
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        count = torch.bincount(receivers, minlength=len(v)).unsqueeze(1)
        mean = sum_incoming(e, receivers, len(v)) / count
        return self.update_node(torch.cat([v, mean], dim=1)), e


def test_message_passing_checker_recognises_a_sum():
    hints = failed(check_message_passing(SumLayer))
    assert "sum of the incoming edges" in hints["one step: node update (mean)"]
    assert "one step: edge update" not in hints and "one step: output shapes" not in hints


def test_message_passing_checker_recognises_swapped_ends():
    class Swapped(solutions.MessagePassingLayer):
        def forward(self, v, e, senders, receivers):
            return super().forward(v, e, receivers, senders)   # messages flow backwards
    hints = failed(check_message_passing(Swapped))
    assert "[e, v_receiver, v_sender]" in hints["one step: edge update"]


def test_message_passing_checker_reports_the_stub_itself():
    class Stub(solutions.MessagePassingLayer):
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
    class Wider(solutions.MessagePassingLayer):
        def __init__(self, hidden):
            super().__init__(hidden)
            self.update_node = mlp(2 * hidden, 2 * hidden, hidden)
    report = check_message_passing(Wider)
    assert not report.passed
    assert report.cases[0].got.startswith("RuntimeError: Error(s) in loading state_dict")


def test_ploi_loss_checker_passes_the_model_answer():
    assert check_ploi_loss(solutions.ploi_loss).passed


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


# --- the notebooks -----------------------------------------------------------------------------

def fill_stubs(source: str) -> str:
    """Replace each ``raise NotImplementedError("your code here")`` by a call to the model
    answer with the enclosing function's qualified name, passing its parameters on."""
    lines = source.splitlines()
    replaced = 0

    def visit(node: ast.AST, prefix: str) -> None:
        nonlocal replaced
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, ast.FunctionDef):
                name = prefix + child.name
                for statement in child.body:
                    if ast.get_source_segment(source, statement) == STUB:
                        indent = lines[statement.lineno - 1][:statement.col_offset]
                        lines[statement.lineno - 1] = \
                            f"{indent}return _solutions.{name}({_arguments(child.args)})"
                        replaced += 1
                visit(child, f"{name}.")
    visit(ast.parse(source), "")
    assert replaced, f"a solution-stub cell without {STUB}"
    return "import sgkit.assignments.solutions as _solutions\n" + "\n".join(lines)


def _arguments(args: ast.arguments) -> str:
    passed = [a.arg for a in args.posonlyargs + args.args]
    passed += [f"*{args.vararg.arg}"] if args.vararg else []
    passed += [f"{a.arg}={a.arg}" for a in args.kwonlyargs]
    passed += [f"**{args.kwarg.arg}"] if args.kwarg else []
    return ", ".join(passed)


def test_fill_stubs_calls_the_model_answer_by_qualified_name():
    source = ('class Layer:\n    def forward(self, v, *rest, flag=1):\n'
              '        """doc"""\n        # hint\n        ' + STUB + '\n')
    filled = fill_stubs(source)
    assert "        return _solutions.Layer.forward(self, v, *rest, flag=flag)" in filled
    ast.parse(filled)


def test_there_are_three_assignments():
    assert [p.stem.split("_")[0] for p in NOTEBOOKS] == ["assignment1", "assignment2",
                                                         "assignment3"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_assignment_is_committed_stripped_with_stubs_and_a_grader(path):
    notebook = nbformat.read(path, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, \
                f"{path.name}: strip outputs before committing"
    tags = [cell.metadata.get("tags", []) for cell in notebook.cells]
    stubs = [c for c, t in zip(notebook.cells, tags) if "solution-stub" in t]
    assert stubs and all(STUB in cell.source for cell in stubs)
    assert "checker" in tags[-1], "the last cell grades the student's work"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_assignment_runs_with_the_model_answers_and_passes(path):
    notebook = nbformat.read(path, as_version=4)
    for cell in notebook.cells:
        if "solution-stub" in cell.metadata.get("tags", []):
            cell.source = fill_stubs(cell.source)
    client = NotebookClient(notebook, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()                    # raises CellExecutionError naming the failing cell
    graded = [cell for cell in notebook.cells if "checker" in cell.metadata.get("tags", [])]
    for cell in graded:
        shown = "".join(output["data"]["text/plain"] for output in cell.outputs
                        if output.output_type == "execute_result")
        assert ": PASSED (" in shown.splitlines()[0], shown
