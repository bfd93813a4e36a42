"""The course as an instructor runs it: nbgrader releases the assignments and grades them.

In a scratch copy of ``course/``, ``nbgrader generate_assignment`` makes the student
versions (which must be the ones committed in ``notebooks/assignments/``, without solutions
or the instructor's data), and ``nbgrader autograde`` grades submissions: the model answers
get full points, and specific wrong answers, the shortcuts of issue 15 among them, get less.
The README's nbgrader commands are run as written, through an exchange, from the release to
the student's feedback.
"""

from __future__ import annotations

import csv
import importlib.util
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
SPEC = importlib.util.spec_from_file_location("release_assignments",
                                              ROOT / "scripts" / "release_assignments.py")
release = importlib.util.module_from_spec(SPEC)
sys.modules[SPEC.name] = release
SPEC.loader.exec_module(release)

ASSIGNMENTS = release.assignments()
MARKERS = re.compile(r"^\s*### (BEGIN|END) SOLUTION\s*$\n?", re.MULTILINE)


@pytest.fixture(scope="module")
def course(tmp_path_factory, monkeypatch_module):
    """A scratch course folder in which every assignment has been generated."""
    folder = release.copy_course(tmp_path_factory.mktemp("course") / "course")
    monkeypatch_module.setenv("SGKIT_INSTRUCTOR", str(folder / "instructor"))
    release.generate(folder)
    return folder


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as patch:
        yield patch


def nbgrader_cells(path: Path) -> dict[str, nbformat.NotebookNode]:
    """The cells of a notebook that carry nbgrader metadata, by grade id."""
    cells = nbformat.read(path, as_version=4).cells
    return {c.metadata["nbgrader"]["grade_id"]: c for c in cells if "nbgrader" in c.metadata}


def answered(course: Path, assignment: str, released: Path, answers: dict[str, str],
             folder: Path) -> None:
    """Write into ``folder`` the ``released`` notebook with its solution cells filled in:
    the model answer (the source's solution region) where ``answers`` gives none."""
    source = nbgrader_cells(course / "source" / assignment / f"{assignment}.ipynb")
    notebook = nbformat.read(released, 4)
    for cell in notebook.cells:
        grading = cell.metadata.get("nbgrader", {})
        if grading.get("solution"):
            cell.source = answers.get(grading["grade_id"],
                                      MARKERS.sub("", source[grading["grade_id"]].source))
    folder.mkdir(parents=True, exist_ok=True)
    nbformat.write(notebook, folder / f"{assignment}.ipynb")


def submit(course: Path, assignment: str, student: str, answers: dict[str, str]) -> None:
    """A student's submission, put straight into ``submitted/`` (no exchange)."""
    answered(course, assignment, course / "release" / assignment / f"{assignment}.ipynb",
             answers, course / "submitted" / student / assignment)


def autograde(course: Path, assignment: str, submissions: dict[str, dict[str, str]]
              ) -> dict[str, dict[str, float]]:
    """Grade every submission with nbgrader; each student's points per graded cell."""
    from nbgrader.api import Gradebook
    api = release.nbgrader_api(course)
    for student, answers in submissions.items():
        submit(course, assignment, student, answers)
        result = api.autograde(assignment, student, force=True, create=True)
        assert result["success"], result["log"]
    points = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        for student in submissions:
            notebook = gradebook.find_submission_notebook(assignment, assignment, student)
            points[student] = {grade.name: grade.score for grade in notebook.grades
                               if grade.cell.max_score}
    return points


# --- the release -------------------------------------------------------------------------------

def test_there_are_five_assignments():
    assert [name.split("_")[0] for name in ASSIGNMENTS] == [f"assignment{i}" for i in range(1, 6)]


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_the_committed_release_is_what_nbgrader_generates(course, assignment):
    generated = nbformat.read(course / "release" / assignment / f"{assignment}.ipynb", 4)
    committed = nbformat.read(ROOT / "notebooks" / "assignments" / f"{assignment}.ipynb", 4)
    assert [(c.id, c.source, c.metadata) for c in committed.cells] == \
        [(c.id, c.source, c.metadata) for c in generated.cells], \
        "run .venv/bin/python scripts/release_assignments.py"


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_a_release_has_stubs_locked_cells_and_graded_cells_but_no_answers(assignment):
    path = ROOT / "notebooks" / "assignments" / f"{assignment}.ipynb"
    text = path.read_text()
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text
    assert "**instructor(" not in text and "48611" not in text     # the instructor's seed
    notebook = nbformat.read(path, 4)
    assert all(c.get("id") for c in notebook.cells)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None
    cells = nbgrader_cells(path).values()
    solutions = [c for c in cells if c.metadata.nbgrader["solution"]]
    graded = [c for c in cells if c.metadata.nbgrader["grade"]]
    assert solutions and all('raise NotImplementedError("your code here")' in c.source
                             for c in solutions)
    assert graded and all(c.metadata.nbgrader["locked"] and c.metadata.nbgrader["points"] > 0
                          for c in graded)
    assert sum(c.metadata.nbgrader["points"] for c in graded) == 10


# --- grading -------------------------------------------------------------------------------------

H_ADD_SHORTCUT = """from sgkit.heuristics.relaxation import HAdd

def h_add(task, state):
    return HAdd(task)(state)
"""

def test_nbgrader_grades_assignment_1(course, wrong_submission):
    """The model answer gets 10/10; calling sgkit's HAdd gets 0; h_max gets partial credit."""
    points = autograde(course, "assignment1_h_add", {
        "alice": {}, "bob": {"h_add": H_ADD_SHORTCUT},
        "carol": {"h_add": wrong_submission["h_max_mistake"]}})
    assert points["alice"] == {"grade-h_add": 10.0}
    assert points["bob"] == {"grade-h_add": 0.0}
    assert 0 < points["carol"]["grade-h_add"] < 10
    assert (course / "autograded" / "alice" / "assignment1_h_add" / "h_add.grade.json").is_file()


SEARCH_SHORTCUT = """from sgkit.search import greedy_best_first as sgkit_gbfs

def greedy_best_first(task, h):
    return sgkit_gbfs(task, h).plan
"""

LOSS_SHORTCUT = """from sgkit.learning.loss import weighted_bce

def ploi_loss(logits, targets, positive_weight):
    return weighted_bce(logits, targets, positive_weight)
"""

UNWEIGHTED_LOSS = """def ploi_loss(logits, targets, positive_weight):
    return torch.nn.functional.binary_cross_entropy_with_logits(logits, targets)
"""

SUM_LAYER = """class MessagePassingLayer(nn.Module):
    def __init__(self, hidden):
        super().__init__()
        self.update_edge = mlp(3 * hidden, hidden, hidden)
        self.update_node = mlp(2 * hidden, hidden, hidden)

    def forward(self, v, e, senders, receivers):
        e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
        total = v.new_zeros(v.shape[0], e.shape[1]).index_add_(0, receivers, e)
        return self.update_node(torch.cat([v, total], dim=1)), e
"""

PICK_WITHOUT_EMPTY_HAND = "(and (robot-at ?r) (at ?i ?r))"

PLOI_SHORTCUT = """from sgkit.learning.planners import incremental

def solved_on(domain, problem, keep):
    return None

def incremental_plan(domain, problem, scores, gamma):
    return incremental(domain, problem, scores, gamma=gamma).actions, []
"""

TRUSTING_LOOP = """def solved_on(domain, problem, keep):
    found = solve(domain, problem.restrict(keep, domain), timeout=10)
    return found.actions if found.solved else None

def incremental_plan(domain, problem, scores, gamma):
    keep = {name for name, score in scores.items() if score >= gamma}
    return solved_on(domain, problem, keep), [len(problem.restrict(keep, domain).objects)]
"""


def model_domain(course: Path) -> str:
    source = nbgrader_cells(course / "source" / "assignment4_pddl_model" /
                            "assignment4_pddl_model.ipynb")
    return MARKERS.sub("", source["domain"].source)


@pytest.mark.slow
def test_nbgrader_grades_assignments_2_to_5(course, wrong_submission):
    """Each assignment: the model answers get every point, each wrong answer fewer."""
    search = autograde(course, "assignment2_search", {
        "alice": {}, "bob": {"gbfs": SEARCH_SHORTCUT},
        "carol": {"gbfs": wrong_submission["blind_over_operators"]}})
    assert search["alice"] == {"grade-search": 10.0}
    assert search["bob"]["grade-search"] <= 5 and search["carol"]["grade-search"] < 10

    learning = autograde(course, "assignment3_message_passing_and_ploi_loss", {
        "alice": {}, "bob": {"ploi_loss": LOSS_SHORTCUT},
        "carol": {"ploi_loss": UNWEIGHTED_LOSS, "message_passing": SUM_LAYER}})
    assert learning["alice"] == {"grade-message_passing": 6.0, "grade-ploi_loss": 4.0}
    assert learning["bob"] == {"grade-message_passing": 6.0, "grade-ploi_loss": 0.0}
    assert learning["carol"]["grade-message_passing"] < 6
    assert learning["carol"]["grade-ploi_loss"] < 4

    loose = model_domain(course).replace("(and (robot-at ?r) (at ?i ?r) (hand-empty))",
                                         PICK_WITHOUT_EMPTY_HAND)
    pddl = autograde(course, "assignment4_pddl_model", {"alice": {}, "bob": {"domain": loose}})
    assert pddl["alice"] == {"grade-pddl_model": 10.0}
    assert 0 < pddl["bob"]["grade-pddl_model"] < 10

    ploi = autograde(course, "assignment5_ploi", {
        "alice": {}, "bob": {"incremental": PLOI_SHORTCUT}, "carol": {"incremental": TRUSTING_LOOP}})
    assert ploi["alice"] == {"grade-incremental": 6.0, "grade-sufficient": 4.0}
    assert ploi["bob"]["grade-incremental"] == 0.0
    assert ploi["carol"]["grade-incremental"] < 6


# --- the README's commands ---------------------------------------------------------------------

EXCHANGED = {"release_assignment", "fetch_assignment", "submit", "collect", "release_feedback",
             "fetch_feedback"}


def readme_commands(after: str) -> dict[str, str]:
    """The command lines of the README's code block that follows the text ``after``, by
    nbgrader subcommand, their comments dropped."""
    text = (ROOT / "README.md").read_text()
    block = text[text.index(after):].split("```")[1]
    lines = [line.split("#")[0].strip() for line in block.splitlines()]
    return {shlex.split(line)[1]: line for line in lines if line}


@pytest.mark.slow
def test_the_readme_commands_release_collect_grade_and_return_feedback(tmp_path):
    instructor = readme_commands("and from `course/`:")
    student = readme_commands("A student, in a folder of their own:")
    course = release.copy_course(tmp_path / "course")
    exchange, home = tmp_path / "exchange", tmp_path / "student"
    exchange.mkdir()
    home.mkdir()
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1",
           "SGKIT_INSTRUCTOR": str(course / "instructor"),
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}

    def run(commands: dict[str, str], step: str, cwd: Path) -> None:
        argv = shlex.split(commands.pop(step))
        if step in EXCHANGED:
            argv.append(f"--Exchange.root={exchange}")
        done = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=900)
        assert done.returncode == 0, (argv, done.stderr[-3000:])

    run(instructor, "generate_assignment", course)
    run(instructor, "release_assignment", course)
    run(student, "fetch_assignment", home)
    work = home / "assignment1_h_add"
    answered(course, "assignment1_h_add", work / "assignment1_h_add.ipynb", {}, work)
    run(student, "submit", home)
    for step in ("collect", "autograde", "export", "generate_feedback", "release_feedback"):
        run(instructor, step, course)
    run(student, "fetch_feedback", home)
    assert instructor == student == {}                  # every command of the README ran
    with open(course / "grades.csv") as grades:
        scores = [(row["assignment"], float(row["score"]), float(row["max_score"]))
                  for row in csv.DictReader(grades)]
    assert scores == [("assignment1_h_add", 10.0, 10.0)]
    assert list((work / "feedback").glob("*/assignment1_h_add.html"))
