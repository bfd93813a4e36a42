"""The suite-b experiment (thesis Tables 9-11, Figure 20) and its shipped checkpoints.

The script ``benchmarks/learning_blocks_gat.py`` runs in its ``--quick`` mode into a
temporary folder; the tests check the files it promises and that its tables have a row per
method. The shipped checkpoints are checked for what issue 5 asks of them on the suite's
test problems: every incremental model solves them all, GAT-Regr one-shot at least 8 of 10.
Nothing here is timed: speed is what the benchmark reports.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from sgkit.bench import blocks_gat, experiments
from sgkit.learning.suites import blocks_suite
from sgkit.learning.training import TrainedModel
from sgkit.paths import models_dir, shipped_model

NAME = "learning_blocks_gat"
# The plain FD row (Fast Downward) is there only where Fast Downward runs.
FD = [] if experiments.peer_missing("fd-classic") else ["plain FD"]
METHODS = ["plain planner", *FD, "random", "K-NN", "policy", "GNN AG", "PLOI", "PLOI one-shot",
           "GAT", "GAT-Regr (one-shot)", "GAT-Spatial", "GAT-Regr (incremental)"]
CHECKPOINTS = {"ploi-blocks-b.pt", "gat-blocks-b.pt", "gat-regr-blocks-b.pt",
               "gat-spatial-blocks-b.pt", "gnn-ag-blocks-b.pt", "policy-blocks-b.pt"}
CSV_COLUMNS = ["method", "problem", "blocks", "objects_total", "solved", "time_s",
               "inference_s", "plan_length", "objects_used", "iterations"]


def table_rows(page: str, heading: str) -> list[str]:
    """The first cell of each body row of the first table after ``heading``."""
    lines = page.split(heading, 1)[1].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append(line.strip("|").split("|")[0].strip())
    return rows


def check_outputs(out: Path, problems: int, must_solve: list[str]) -> None:
    page = (out / f"{NAME}.md").read_text()
    assert table_rows(page, "## Table 9") == METHODS
    assert "(thesis)" in page and "Command: `python benchmarks/" in page
    assert "load average" in page and "## The action baselines" in page
    for figure in ("figure20", "times"):
        assert (out / "figures" / f"{NAME}-{figure}.png").stat().st_size > 1000
    with open(out / "results" / f"{NAME}.csv") as file:
        rows = list(csv.DictReader(file))
    assert set(CSV_COLUMNS) <= set(rows[0])
    assert len(rows) == len(METHODS) * problems
    assert {row["method"] for row in rows} == set(METHODS)
    assert all(row["solved"] == "True" for row in rows if row["method"] in must_solve)


@pytest.mark.skipif(not all((models_dir() / name).is_file() for name in CHECKPOINTS),
                    reason="no shipped models")
def test_quick_run_with_the_shipped_models_writes_every_table(tmp_path, benchmark_script):
    assert benchmark_script(NAME).main(["--quick", "--out", str(tmp_path)]) == 0
    # one-shot ones included; the policy has no search to fall back on
    check_outputs(tmp_path, problems=2, must_solve=[m for m in METHODS if m != "policy"])


@pytest.mark.slow
def test_quick_run_trains_its_own_models(tmp_path, benchmark_script):
    models = tmp_path / "models"
    assert benchmark_script(NAME).main(["--quick", "--train", "--out", str(tmp_path),
                               "--models", str(models)]) == 0
    # models trained for 5 epochs may well fail one-shot; with recourse they cannot fail
    check_outputs(tmp_path, problems=2,
                  must_solve=[m for m in METHODS if "one-shot" not in m and m != "policy"])
    assert {p.name for p in models.iterdir()} == CHECKPOINTS
    with open(tmp_path / "results" / f"{NAME}-labels.csv") as file:
        labels = list(csv.DictReader(file))
    assert len(labels) == 6 and all(row["sufficient"] for row in labels)


@pytest.fixture(scope="module")
def suite_b():
    return blocks_suite("b")


def shipped(name: str) -> TrainedModel:
    try:
        return TrainedModel.load(shipped_model(name))
    except FileNotFoundError as missing:
        pytest.skip(str(missing))


@pytest.mark.parametrize("name", ["ploi-blocks-b", "gat-blocks-b", "gat-regr-blocks-b",
                                  "gat-spatial-blocks-b"])
def test_shipped_model_solves_the_test_suite_incrementally(name, suite_b):
    model = shipped(name)
    assert model.config.model == ("gnn" if name.startswith("ploi") else "gat")
    assert model.config.spatial == ("spatial" in name)
    method = {name: experiments.guided(model.scores, "incremental", gamma=0.9)}
    rows = experiments.run(method, suite_b.domain, suite_b.test, timeout=60, progress=False)
    assert rows["solved"].sum() == 10
    assert rows["objects_used"].sum() < rows["objects_total"].sum()    # it did prune


def test_shipped_gat_regr_one_shot_solves_at_least_8_of_10(suite_b):
    model = shipped("gat-regr-blocks-b")
    method = {"one-shot": experiments.guided(model.scores, "one-shot", threshold=0.5)}
    rows = experiments.run(method, suite_b.domain, suite_b.test, timeout=60, progress=False)
    assert rows["solved"].sum() >= 8


def test_shipped_gat_relation_head_keeps_the_goal_relations(suite_b):
    model = shipped("gat-blocks-b")
    problem = suite_b.test[0]
    kept = model.important_relations(suite_b.domain, problem)
    everything = model.relation_scores(suite_b.domain, problem)
    goal = {r for r in everything if r in blocks_gat.goal_relations(problem)}
    assert goal and goal <= kept < set(everything)
