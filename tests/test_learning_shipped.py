"""The shipped PLOI checkpoints of suite a (data/models/ploi-blocks-a*.pt) work, and can be remade.

Notebooks and ``sgkit plan --guidance gnn`` use these files, so they must load, know the
Blocks domain and guide PLOI's incremental planner to a valid plan on every problem of the
large test split (110-155 blocks). ``benchmarks/learning_blocks_large.py --train`` made them;
retraining with its config must give a model as good as the shipped one. Solved counts and
object counts are asserted, never times: speed is what the benchmark reports.
"""

from __future__ import annotations

import csv

import pytest

from sgkit.learning.planners import incremental
from sgkit.learning.suites import blocks_suite
from sgkit.learning.training import TrainedModel, shipped_model


@pytest.fixture(scope="module")
def script(benchmark_script):
    return benchmark_script("learning_blocks_large")


@pytest.fixture(scope="module")
def suite_a():
    return blocks_suite("a")


def evaluate(model: TrainedModel, suite) -> list:
    """PLOI (incremental, gamma 0.9) with ``model`` on every test problem of ``suite``."""
    return [incremental(suite.domain, problem, model.scores(suite.domain, problem), 0.9,
                        timeout=60.0)
            for problem in suite.test]


def test_checkpoints_load_with_the_scripts_config(script, suite_a):
    for checkpoint in script.CHECKPOINTS:
        model = TrainedModel.load(shipped_model(checkpoint.name), suite_a.domain)
        assert model.config == script.CONFIG, checkpoint.name
        assert model.config.model == "gnn"
        assert model.vocabulary.domain == suite_a.domain.name


def test_shipped_ploi_solves_the_large_test_suite(suite_a):
    model = TrainedModel.load(shipped_model("ploi-blocks-a"), suite_a.domain)
    results = evaluate(model, suite_a)
    assert [r.solved for r in results] == [True] * 10
    for problem, result in zip(suite_a.test, results):
        assert result.objects_used < len(problem.objects) / 2, problem.name


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ploi-blocks-a-top50", "ploi-blocks-a-top100"])
def test_table8_models_solve_the_large_test_suite(suite_a, name):
    model = TrainedModel.load(shipped_model(name), suite_a.domain)
    assert [r.solved for r in evaluate(model, suite_a)] == [True] * 10


@pytest.mark.slow
def test_retraining_reaches_the_shipped_quality(script, suite_a):
    """Labels (seeded drop order, generous planner budgets) and training (seeded, one
    thread, deterministic kernels) are reproducible, so on this machine the retrained model
    is the shipped one. Another CPU or torch build may round differently and tip a
    borderline score across a threshold: the tolerance, 10% of the objects used (3-4 of
    the 30-40 kept), is about one pile more or less, while a worse model would keep dozens
    more or fail."""
    shipped = TrainedModel.load(shipped_model("ploi-blocks-a"), suite_a.domain)
    retrained, costs = script.train_checkpoint(suite_a, script.CHECKPOINTS[0], script.CONFIG)
    assert retrained.config == shipped.config
    before, after = evaluate(shipped, suite_a), evaluate(retrained, suite_a)
    assert sum(r.solved for r in after) == sum(r.solved for r in before) == 10
    used_before = sum(r.objects_used for r in before)
    used_after = sum(r.objects_used for r in after)
    assert abs(used_after - used_before) <= 0.1 * used_before
    assert costs["epochs"] == len(shipped.history)


def test_quick_run_writes_its_report(tmp_path, script):
    assert script.main(["--quick", "--repeat", "2", "--out", str(tmp_path)]) == 0
    page = (tmp_path / "learning_blocks_large.md").read_text()
    for heading in ("## Table 7", "## Figure 19", "## Table 8", "(thesis)"):
        assert heading in page
    assert (tmp_path / "figures" / "learning_blocks_large-figure19.png").stat().st_size > 0
    assert (tmp_path / "figures" / "learning_blocks_large-table7.png").stat().st_size > 0
    with open(tmp_path / "results" / "learning_blocks_large.csv") as handle:
        rows = list(csv.DictReader(handle))
    for column in ("method", "problem", "objects_total", "solved", "reason", "time_s",
                   "inference_s", "plan_length", "objects_used", "iterations"):
        assert column in rows[0]
    methods = {row["method"] for row in rows}
    assert {"plain", "random", "PLOI", "oracle (plan objects)", "plain FD", "PLOI over FD",
            "oracle over FD", "top-25 GNN", "top-55 random", "Trained with Top 100 Objects",
            "Trained with Top 50 Objects"} <= methods
    assert len(rows) == 2 * (7 + 2 + 2 * 2)          # problems x (Table 7, Table 8, top-K)
    fd = [row for row in rows if row["method"] in ("plain FD", "PLOI over FD")]
    assert all(row["solved"] == "True" for row in fd)
    assert "faster than plain FD" in page
    assert {row["repeats"] for row in rows if row["experiment"] != "figure19"} == {"2"}
    ploi = [row for row in rows if row["method"] == "PLOI"]
    assert all(row["solved"] == "True" for row in ploi)
