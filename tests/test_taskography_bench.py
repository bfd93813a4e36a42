"""The Taskography suite in the benchmark harness, its report, and the shipped PLOI models."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.bench import reports, thesis_numbers
from sgkit.bench.page import planner_line
from sgkit.bench.planners import PLANNERS, domain_model
from sgkit.bench.tasks import taskography_tasks
from sgkit.cli import main
from sgkit.domains import taskography
from sgkit.pddl import planning_domain
from sgkit.learning.suites import TASKOGRAPHY_TRAIN, taskography_suite

SMALL = "taskographyv2tiny1"       # Rearrangement(1), tiny: a few seconds a problem


def test_taskography_tasks_are_one_row_per_problem_with_the_domain_as_task_type():
    tasks = taskography_tasks([SMALL])
    assert len(tasks) == len(taskography.problem_paths(SMALL)) == 40
    assert {t.task_type for t in tasks} == {SMALL} and {t.split for t in tasks} == {"train"}
    assert len({t.id for t in tasks}) == 40
    unseen = taskography_tasks([SMALL], skip=TASKOGRAPHY_TRAIN)
    assert [t.id for t in unseen] == [t.id for t in tasks[TASKOGRAPHY_TRAIN:]]
    assert unseen[0].id == f"{SMALL}/train/problem30"


def test_the_suite_trains_on_problems_the_unseen_tasks_do_not_contain():
    suite = taskography_suite(SMALL)
    assert len(suite.train) == TASKOGRAPHY_TRAIN and len(suite.test) == 40 - TASKOGRAPHY_TRAIN
    assert not {p.name for p in suite.train} & {p.name for p in suite.test}


def test_published_table_has_every_domain_and_planner():
    table = reports.published_by_domain()
    assert list(table.index) == list(taskography.DOMAINS)
    assert table.loc["taskographyv2medium10", ("FD lama-first (published)", "success")] == 0.51
    assert pd_isna(table.loc["taskographyv2medium1", ("hierarchical (published)", "T")])
    assert set(thesis_numbers.TASKOGRAPHY) == set(taskography.DOMAINS)


def pd_isna(value) -> bool:
    import pandas as pd

    return bool(pd.isna(value))


@pytest.mark.parametrize("argv, message", [
    (["--domains", SMALL], "--domains and --unseen go with --suite taskography"),
    (["--suite", "taskography", "--tasks", "somewhere"], "--tasks: names an SGPlan task folder"),
    (["--suite", "taskography", "--domains", "taskographyv9"], "unknown Taskography domain"),
])
def test_bench_run_refuses_options_that_do_not_fit_the_suite(tmp_path, capsys, argv, message):
    assert main(["bench", "run", *argv, "--out", str(tmp_path / "s.jsonl")]) == 2
    assert message in capsys.readouterr().err


def test_a_taskography_run_is_stored_validated_and_reported_beside_the_published(tmp_path):
    store = tmp_path / "tg.jsonl"
    code = main(["bench", "run", "--suite", "taskography", "--domains", SMALL, "--unseen",
                 "--limit", "1", "--planners", "classic", "--quiet",
                 "--out", str(store)])
    assert code == 0
    records = [json.loads(line) for line in store.read_text().splitlines()]
    results = [r for r in records if r["kind"] == "result"]
    assert [r["task"] for r in results] == [f"{SMALL}/train/problem30"]
    assert results[0]["solved"] and results[0]["valid"] and results[0]["timeout"] == 30.0
    sessions = [r for r in records if r["kind"] == "session"]
    assert sessions[0]["suite"] == "taskography"
    assert main(["bench", "report", "--store", str(store), "--out", str(tmp_path)]) == 0
    page = (tmp_path / "tg.md").read_text()
    assert "# Taskography benchmark: tg" in page
    assert "FD lama-first (published) success" in page and "| 0.67 |" in page
    assert (tmp_path / "figures" / "tg-by_domain.png").stat().st_size > 10_000


def test_guided_planners_run_where_a_checkpoint_ships_for_the_domain():
    domain = planning_domain(taskography.domain_path(SMALL))
    assert domain_model(domain).name == f"ploi-{SMALL}.pt"
    assert PLANNERS["ploi"].supports(domain) == domain_model(domain).is_file()
    command = PLANNERS["ploi-hierarchical"].command(taskography.domain_path(SMALL),
                                                    Path("p.pddl"))
    assert command[-6:] == ["--guidance", "gnn", "--model", str(domain_model(domain)),
                            "--mode", "hierarchical"]
    assert "--model MODEL --mode agenda" in planner_line("ploi-agenda")     # the report's line


@pytest.mark.parametrize("name", taskography.DOMAINS)
def test_each_domain_checkpoint_plans_an_unseen_problem_with_a_valid_plan(name, tmp_path):
    """The shipped model of each domain, through the command line, on problem 30, as the
    benchmark's ploi-agenda runs it (the goal agenda, its steps planned by LAMA: on the
    lifted domains lazy greedy h_FF ran out of the limit)."""
    domain = taskography.domain_path(name)
    problem = taskography.problem_paths(name)[TASKOGRAPHY_TRAIN]
    done = subprocess.run(PLANNERS["ploi-agenda"].command(domain, problem) + ["--timeout", "60"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    answer = json.loads(done.stdout)
    assert answer["solved"] and answer["objects_used"] < answer["objects_total"]
    plan = tmp_path / "plan.txt"
    plan.write_text("\n".join(answer["plan"]) + "\n")
    validated = subprocess.run([sys.executable, "-m", "sgkit.cli", "validate",
                                str(domain), str(problem), str(plan)],
                               capture_output=True, text=True)
    assert validated.returncode == 0, validated.stdout + validated.stderr


@pytest.mark.parametrize("model, domain, problem", [
    ("ploi-blocks-a", "taskography", None),             # a Blocks model in a building
    (f"ploi-{SMALL}", "blocks", None),                  # a building's model on Blocks
])
def test_a_model_of_another_domain_is_refused_in_one_line(model, domain, problem):
    from sgkit.paths import shipped_model

    if domain == "taskography":
        files = [taskography.domain_path(SMALL), taskography.problem_paths(SMALL)[0]]
    else:
        data = Path(__file__).resolve().parent.parent / "sgkit" / "data" / "blocks"
        files = [data / "domain.pddl", data / "demo.pddl"]
    done = subprocess.run([sys.executable, "-m", "sgkit.cli", "plan", *map(str, files),
                           "--guidance", "gnn", "--model", str(shipped_model(model))],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "does not match the vocabulary" in lines[0], done.stderr


def test_retraining_a_domain_gives_the_shipped_checkpoint_byte_for_byte(tmp_path):
    """Labels and training are deterministic, so the committed data and code make the
    shipped file again (Rearrangement(1), medium: its 30 problems label in about a second;
    the other domains take minutes, ``benchmarks/taskography.py --train``)."""
    from sgkit.bench.taskography_models import train_domain
    from sgkit.paths import models_dir

    model, figures = train_domain("taskographyv2medium1")
    assert figures["problems"] == TASKOGRAPHY_TRAIN
    model.save(tmp_path / figures["checkpoint"])
    shipped = models_dir() / figures["checkpoint"]
    assert (tmp_path / figures["checkpoint"]).read_bytes() == shipped.read_bytes()
