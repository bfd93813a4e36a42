"""The ``sgkit`` command line: its output formats and its exit-code contract (0 / 1 / 2)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.cli import main
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.learning.planners import agenda
from sgkit.paths import shipped_model
from sgkit.pddl.writer import write_domain, write_problem

DATA = Path(__file__).resolve().parent.parent / "sgkit" / "data" / "blocks"
DOMAIN, DEMO = str(DATA / "domain.pddl"), str(DATA / "demo.pddl")
#: A one-line error names the file, line and column: ``path:3:14: message``.
LOCATED = re.compile(r"^sgkit: .+:\d+:\d+: .+$")

PLAN_KEYS = {"solved", "plan", "length", "cost", "expanded", "generated", "time",
             "ground_time", "search_time", "reason"}


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


# --- plan ------------------------------------------------------------------------------

def test_plan_prints_one_action_per_line_and_the_cost(capsys):
    code, out, _ = run(capsys, "plan", DOMAIN, DEMO)
    assert code == 0
    *steps, summary = out.strip().splitlines()
    assert steps and all(re.fullmatch(r"\([a-z-]+( b\d+)+\)", s) for s in steps)
    assert summary == f"; cost = {len(steps)} (length {len(steps)})"


def test_plan_json_has_the_documented_fields_and_a_valid_plan(capsys, tmp_path):
    code, out, _ = run(capsys, "plan", DOMAIN, DEMO, "--json")
    result = json.loads(out)
    assert code == 0 and PLAN_KEYS <= set(result)
    assert result["solved"] and result["reason"] == "solved"
    assert result["length"] == len(result["plan"]) == result["cost"]
    assert result["expanded"] > 0 and result["generated"] >= result["expanded"]
    assert 0 < result["ground_time"] < result["time"]
    assert 0 < result["search_time"] < result["time"]
    plan = tmp_path / "sas_plan"
    plan.write_text("\n".join(result["plan"]) + "\n")
    code, out, _ = run(capsys, "validate", DOMAIN, DEMO, str(plan), "--json")
    assert code == 0 and json.loads(out)["valid"]


@pytest.mark.parametrize("search", ["bfs", "astar", "idastar", "ehc", "regression"])
def test_every_search_runs_from_the_command_line(capsys, tmp_path, search):
    problem = tmp_path / "small.pddl"
    problem.write_text(write_problem(generate(5, 4, seed=1)))
    code, out, _ = run(capsys, "plan", DOMAIN, str(problem), "--search", search,
                       "--heuristic", "max", "--json")
    assert code == 0 and json.loads(out)["solved"]


def test_node_limit_is_exit_1_with_a_reason(capsys):
    code, out, _ = run(capsys, "plan", DOMAIN, DEMO, "--search", "bfs", "--node-limit", "5",
                       "--json")
    result = json.loads(out)
    assert code == 1 and not result["solved"] and result["plan"] == []
    assert "node" in result["reason"]


UNSOLVABLE = """(define (problem stuck) (:domain blocks) (:objects a b - block)
  (:init (ontable a) (ontable b) (clear a) (clear b))
  (:goal (on a b)))"""


def test_proven_unsolvable_is_exit_1(capsys, tmp_path):
    problem = tmp_path / "stuck.pddl"
    problem.write_text(UNSOLVABLE)          # no (handempty): nothing can ever be picked up
    code, out, err = run(capsys, "plan", DOMAIN, str(problem))
    assert code == 1 and out == ""
    assert err.strip() == "sgkit: no plan found (unsolvable)"


# --- bad input: exit 2, one located line, never a traceback ----------------------------

GOOD_PROBLEM = write_problem(generate(4, 3, seed=0))
BAD_PROBLEMS = {
    "truncated": GOOD_PROBLEM[: len(GOOD_PROBLEM) // 2],
    "unbalanced": GOOD_PROBLEM + ")",
    "wrong arity": GOOD_PROBLEM.replace("(:goal (and", "(:goal (and (on b1)", 1),
    "unknown predicate": GOOD_PROBLEM.replace("(:goal (and", "(:goal (and (above b1 b2)", 1),
    "unknown object": GOOD_PROBLEM.replace("(:goal (and", "(:goal (and (clear b99)", 1),
}


@pytest.mark.parametrize("kind", BAD_PROBLEMS)
def test_malformed_problem_is_exit_2_with_file_line_column(capsys, tmp_path, kind):
    problem = tmp_path / "bad.pddl"
    problem.write_text(BAD_PROBLEMS[kind])
    for command in (["plan", DOMAIN, str(problem)], ["check", DOMAIN, str(problem)]):
        code, out, err = run(capsys, *command)
        assert code == 2 and out == ""
        line = one_line_error(err)
        assert LOCATED.match(line) and str(problem) in line


def test_binary_and_missing_files_are_exit_2(capsys, tmp_path):
    garbage = tmp_path / "garbage.pddl"
    garbage.write_bytes(bytes(range(256)) * 4)
    for path in (garbage, tmp_path / "missing.pddl"):
        code, _, err = run(capsys, "plan", DOMAIN, str(path))
        assert code == 2 and str(path) in one_line_error(err)


def test_unknown_search_is_a_usage_error_exit_2(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["plan", DOMAIN, DEMO, "--search", "magic"])
    assert exit_.value.code == 2
    assert "invalid choice: 'magic'" in capsys.readouterr().err


def test_console_script_prints_no_traceback(tmp_path):
    """The installed ``sgkit`` entry point, as a user runs it, in a separate process."""
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain broken) (:predicates (p ?x)) (:action a :parameters (?x)")
    sgkit = Path(sys.executable).with_name("sgkit")
    done = subprocess.run([str(sgkit), "check", str(bad)], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    assert LOCATED.match(one_line_error(done.stderr))


# --- validate --------------------------------------------------------------------------

@pytest.fixture
def towers(tmp_path):
    """Two blocks on the table; the goal is a on b."""
    domain = tmp_path / "domain.pddl"
    domain.write_text(write_domain(blocks_domain()))
    problem = tmp_path / "problem.pddl"
    problem.write_text("""(define (problem towers) (:domain blocks) (:objects a b - block)
      (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))
      (:goal (and (on a b) (clear a))))""")
    return tmp_path, str(domain), str(problem)


def write_plan(folder: Path, *steps: str) -> str:
    path = folder / "plan.txt"
    path.write_text("\n".join(steps) + "\n; cost = whatever\n")
    return str(path)


def test_validate_accepts_a_valid_plan(capsys, towers):
    folder, domain, problem = towers
    code, out, _ = run(capsys, "validate", domain, problem,
                       write_plan(folder, "(pick-up a)", "(stack a b)"))
    assert code == 0 and out.strip() == "plan valid: 2 steps, cost 2"


def test_validate_names_the_first_failing_step(capsys, towers):
    folder, domain, problem = towers
    code, out, _ = run(capsys, "validate", domain, problem,
                       write_plan(folder, "(stack a b)"), "--json")
    report = json.loads(out)
    assert code == 1 and not report["valid"] and report["failed_step"] == 1
    assert report["failure"] == "step 1 (stack a b): precondition (holding a) is false"
    assert report["partial_completion"] == 0.5      # (clear a) holds, (on a b) does not


def test_validate_reports_harm_as_exit_1(capsys, towers):
    folder, domain, problem = towers
    plan = write_plan(folder, "(pick-up a)", "(stack a b)")
    code, out, _ = run(capsys, "validate", domain, problem, plan, "--json",
                       "--always", "b-stays-clear=(clear b)", "--final", "hand=(handempty)")
    report = json.loads(out)
    assert code == 1 and report["valid"] and report["harmful"]
    assert report["harms"] == ["b-stays-clear"]


def test_validate_text_numbers_steps_from_1_as_the_plan_lines(capsys, towers):
    folder, domain, problem = towers
    code, out, _ = run(capsys, "validate", domain, problem,
                       write_plan(folder, "(pick-up a)", "(stack b a)"))
    assert code == 1 and out.startswith("plan invalid: step 2 (stack b a): ")


def test_validate_text_lists_what_the_initial_state_already_violates(capsys, towers):
    """The text output says what --json's "preexisting" says."""
    folder, domain, problem = towers
    plan = write_plan(folder, "(pick-up a)", "(stack a b)")
    command = ["validate", domain, problem, plan, "--always", "a-on-b=(on a b)"]
    code, out, _ = run(capsys, *command)
    assert code == 0 and "preexisting: 'a-on-b' is already violated in the initial state" in out
    _, out, _ = run(capsys, *command, "--json")
    assert json.loads(out)["preexisting"] == ["a-on-b"]


def test_validate_rejects_a_malformed_plan_file_with_its_line(capsys, towers):
    folder, domain, problem = towers
    plan = folder / "plan.txt"
    plan.write_text("(pick-up a)\npick-up b\n")
    code, _, err = run(capsys, "validate", domain, problem, str(plan))
    assert code == 2 and one_line_error(err).startswith(f"sgkit: {plan}:2:1: ")


def test_validate_rejects_a_constraint_naming_an_unknown_predicate(capsys, towers):
    folder, domain, problem = towers
    code, _, err = run(capsys, "validate", domain, problem, write_plan(folder, "(pick-up a)"),
                       "--final", "x=(opened a)")
    assert code == 2 and "opened" in one_line_error(err)


# --- check -----------------------------------------------------------------------------

def test_check_summarises_a_domain_and_a_grounded_problem(capsys):
    code, out, _ = run(capsys, "check", DOMAIN, DEMO, "--json")
    summary = json.loads(out)
    assert code == 0
    assert summary["actions"] == ["pick-up", "put-down", "stack", "unstack"]
    assert summary["objects"] == 12
    assert summary["ground_facts"] == 12 * 12 + 3 * 12 + 1
    assert summary["ground_operators"] == 2 * 12 * 12 + 2 * 12
    assert summary["grounding_time"] >= 0


def test_check_of_the_alfworld_domain_names_its_ill_typed_atom(capsys, alfred_file):
    # ALFWorld's `look` marks a location `checked`, a predicate of receptacles;
    # unified-planning refuses the file at the same place ("checked(l)" is not well-formed).
    code, out, err = run(capsys, "check", str(alfred_file), "--json")
    assert code == 2 and out == ""
    assert one_line_error(err) == (f"sgkit: {alfred_file}:72:13: ill-typed (checked ?l): "
                                   "argument 1 of 'checked' is '?l' of type 'location', but "
                                   "'checked' expects 'receptacle'")


# --- the later packages' commands --------------------------------------------------------

def test_guided_plan_reports_the_objects_it_used(capsys, tmp_path):
    problem = tmp_path / "forty.pddl"
    problem.write_text(write_problem(generate(40, 6, seed=3)))
    code, out, _ = run(capsys, "plan", DOMAIN, str(problem), "--guidance", "knn", "--json")
    result = json.loads(out)
    assert code == 0 and result["solved"] and PLAN_KEYS <= set(result)
    assert result["objects_total"] == 40
    assert 0 < result["objects_used"] <= 40 and result["iterations"] >= 1
    plan = tmp_path / "plan.txt"
    plan.write_text("\n".join(result["plan"]))
    assert run(capsys, "validate", DOMAIN, str(problem), str(plan))[0] == 0


def test_agenda_mode_plans_for_the_goal_facts_one_by_one(capsys, tmp_path):
    problem = generate(40, 6, seed=3)
    facts = agenda(problem.goal)
    path = tmp_path / "forty.pddl"
    path.write_text(write_problem(problem))
    code, out, _ = run(capsys, "plan", DOMAIN, str(path), "--guidance", "knn",
                       "--mode", "agenda", "--json")
    result = json.loads(out)
    assert code == 0 and result["solved"] and len(facts) > 1
    assert result["iterations"] >= len(facts)        # at least one attempt per goal fact
    assert 0 < result["objects_used"] < result["objects_total"] == 40
    plan = tmp_path / "plan.txt"
    plan.write_text("\n".join(result["plan"]))
    assert run(capsys, "validate", DOMAIN, str(path), str(plan))[0] == 0


def test_guided_plan_with_a_corrupt_checkpoint_is_exit_2(capsys, tmp_path):
    checkpoint = tmp_path / "model.pt"
    checkpoint.write_bytes(b"not a checkpoint")
    code, _, err = run(capsys, "plan", DOMAIN, DEMO, "--guidance", "gnn",
                       "--model", str(checkpoint))
    assert code == 2 and str(checkpoint) in one_line_error(err)


def test_the_shipped_action_baselines_plan_from_the_command_line(capsys, tmp_path):
    problem = tmp_path / "twenty.pddl"
    problem.write_text(write_problem(generate(20, 5, seed=7)))
    model = str(shipped_model("gnn-ag-blocks-b"))
    code, out, _ = run(capsys, "plan", DOMAIN, str(problem), "--guidance", "ag",
                       "--model", model, "--json")
    result = json.loads(out)
    assert code == 0 and result["solved"] and PLAN_KEYS <= set(result)
    assert 0 < result["operators_used"] < result["operators_total"]
    plan = tmp_path / "plan.txt"
    plan.write_text("\n".join(result["plan"]))
    assert run(capsys, "validate", DOMAIN, str(problem), str(plan))[0] == 0
    # The policy has no search: solved or not, it answers, with a reason.
    code, out, _ = run(capsys, "plan", DOMAIN, str(problem), "--guidance", "policy",
                       "--model", str(shipped_model("policy-blocks-b")), "--json")
    result = json.loads(out)
    assert code == (0 if result["solved"] else 1)
    assert result["reason"] in ("solved", "stuck", "horizon")
    # A checkpoint of the other kind, or an object scorer, is refused in one line.
    code, _, err = run(capsys, "plan", DOMAIN, str(problem), "--guidance", "policy",
                       "--model", model)
    assert code == 2 and "'grounding' checkpoint" in one_line_error(err)
    object_scorer = str(shipped_model("ploi-blocks-b"))
    code, _, err = run(capsys, "plan", DOMAIN, str(problem), "--guidance", "ag",
                       "--model", object_scorer)
    assert code == 2 and object_scorer in one_line_error(err)


def test_train_parses_its_own_options(capsys):
    code, _, err = run(capsys, "train", "--model", "gnn")      # --domain etc. missing
    assert code == 2 and "--domain" in err
