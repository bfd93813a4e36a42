"""The shipped PLOI checkpoints of Table 7 and 8 (data/models/ploi-blocks-a*.pt, and
ploi-manyblockssmallpiles.pt for PDDLGym's own problems) work, and can be remade.

Notebooks and ``sgkit plan --guidance gnn`` use these files, so they must load, know the
Blocks domain and guide PLOI's incremental planner to a valid plan on the large test
problems (110-155 blocks). ``benchmarks/learning_blocks_large.py --train`` made them;
retraining with its config must give a model as good as the shipped one (for the PDDLGym
checkpoint: the same file, byte for byte). Solved counts and object counts are asserted,
never times: speed is what the benchmark reports.
"""

from __future__ import annotations

import csv

import pytest
import torch

from sgkit.bench import blocks_large
from sgkit.learning.planners import incremental
from sgkit.learning.suites import blocks_suite, ploi_suite
from sgkit.learning.training import TrainedModel
from sgkit.paths import shipped_model
from sgkit.validate import validate_plan


@pytest.fixture(scope="module")
def script(benchmark_script):
    return benchmark_script("learning_blocks_large")


@pytest.fixture(scope="module")
def suite_a():
    return blocks_suite("a")


@pytest.fixture(scope="module")
def manyblocks(pddlgym_dir):
    return ploi_suite(pddlgym_dir)


def evaluate(model: TrainedModel, suite) -> list:
    """PLOI (incremental, gamma 0.9) with ``model`` on every test problem of ``suite``."""
    return [incremental(suite.domain, problem, model.scores(suite.domain, problem), gamma=0.9,
                        timeout=60.0)
            for problem in suite.test]


def test_checkpoints_load_with_the_experiment_s_config(suite_a):
    for checkpoint in blocks_large.CHECKPOINTS:
        model = TrainedModel.load(shipped_model(checkpoint.name), suite_a.domain)
        assert model.config == blocks_large.CONFIG, checkpoint.name
        assert model.config.model == "gnn"
        assert model.vocabulary.domain == suite_a.domain.name


def test_shipped_ploi_solves_the_large_test_suite(suite_a):
    model = TrainedModel.load(shipped_model("ploi-blocks-a"), suite_a.domain)
    results = evaluate(model, suite_a)
    assert [r.solved for r in results] == [True] * 10
    for problem, result in zip(suite_a.test, results):
        assert result.objects_used < len(problem.objects) / 2, problem.name


def test_suite_a_model_refuses_pddlgyms_blocks_so_it_has_its_own(manyblocks):
    with pytest.raises(ValueError, match="unknown predicate handfull/0"):
        TrainedModel.load(shipped_model("ploi-blocks-a"), manyblocks.domain)


def test_shipped_manyblockssmallpiles_model_plans_a_test_problem(manyblocks):
    name = blocks_large.PDDLGYM_CHECKPOINT.name
    assert name == "ploi-manyblockssmallpiles"
    model = TrainedModel.load(shipped_model(name), manyblocks.domain)
    assert model.config == blocks_large.CONFIG
    problem = min(manyblocks.test, key=lambda p: len(p.objects))      # problem47
    assert (problem.name, len(problem.objects)) == ("manyblockssmallpiles-problem47", 112)
    result = incremental(manyblocks.domain, problem,
                         model.scores(manyblocks.domain, problem), gamma=0.9, timeout=60.0)
    assert result.solved
    assert validate_plan(manyblocks.domain, problem, result.actions).valid
    assert result.objects_used < len(problem.objects) / 2


@pytest.mark.slow
def test_shipped_manyblockssmallpiles_model_solves_its_test_suite(manyblocks):
    model = TrainedModel.load(shipped_model(blocks_large.PDDLGYM_CHECKPOINT.name), manyblocks.domain)
    results = evaluate(model, manyblocks)
    assert [r.solved for r in results] == [True] * 10
    for problem, result in zip(manyblocks.test, results):
        assert validate_plan(manyblocks.domain, problem, result.actions).valid, problem.name


@pytest.mark.slow
def test_retraining_manyblockssmallpiles_gives_the_shipped_file(manyblocks, tmp_path):
    """Seeded labels and seeded, deterministic, one-thread training: on this CPU and torch
    build the retrained checkpoint is the shipped file, byte for byte (torch names a
    checkpoint's archive after its file, hence the same file name)."""
    checkpoint = blocks_large.PDDLGYM_CHECKPOINT
    retrained, costs = blocks_large.train_checkpoint(manyblocks, checkpoint, blocks_large.CONFIG)
    path = tmp_path / f"{checkpoint.name}.pt"
    retrained.save(path)
    shipped = TrainedModel.load(shipped_model(checkpoint.name), manyblocks.domain)
    assert costs["epochs"] == len(shipped.history)
    for key, value in shipped.network.state_dict().items():
        assert torch.equal(value, retrained.network.state_dict()[key]), key
    assert path.read_bytes() == shipped_model(checkpoint.name).read_bytes()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ploi-blocks-a-top50", "ploi-blocks-a-top100"])
def test_table8_models_solve_the_large_test_suite(suite_a, name):
    model = TrainedModel.load(shipped_model(name), suite_a.domain)
    assert [r.solved for r in evaluate(model, suite_a)] == [True] * 10


@pytest.mark.slow
def test_retraining_reaches_the_shipped_quality(suite_a):
    """Labels (seeded drop order, generous planner budgets) and training (seeded, one
    thread, deterministic kernels) are reproducible, so on this machine the retrained model
    is the shipped one. Another CPU or torch build may round differently and tip a
    borderline score across a threshold: the tolerance, 10% of the objects used (3-4 of
    the 30-40 kept), is about one pile more or less, while a worse model would keep dozens
    more or fail."""
    shipped = TrainedModel.load(shipped_model("ploi-blocks-a"), suite_a.domain)
    retrained, costs = blocks_large.train_checkpoint(suite_a, blocks_large.CHECKPOINTS[0], blocks_large.CONFIG)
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
    assert all(row["valid"] == "True" for row in rows if row["solved"] == "True")
    # Table 7 on PDDLGym's manyblockssmallpiles: its own section (before Figure 19), CSV, plot
    assert page.index(script.PDDLGYM_HEADING) < page.index("## Figure 19")
    assert "x CPU time over these runs" in page
    assert (tmp_path / "figures" / "learning_blocks_large-pddlgym-table7.png").stat().st_size > 0
    with open(tmp_path / "results" / "learning_blocks_large-pddlgym.csv") as handle:
        pddlgym = list(csv.DictReader(handle))
    assert {row["method"] for row in pddlgym} == {"plain", "random", "PLOI", "plain FD",
                                                  "PLOI over FD"}
    assert len(pddlgym) == 2 * 5
    assert all(row["solved"] == row["valid"] == "True" for row in pddlgym)


def test_pddlgym_section_replaces_its_old_self_and_nothing_else(script):
    heading = script.PDDLGYM_HEADING
    page = "# Report\n\n## Table 7\n\nold table 7\n\n## Figure 19\n\nK\n"
    added = script.with_section(page, f"{heading}\n\nfirst")
    assert added == (f"# Report\n\n## Table 7\n\nold table 7\n\n{heading}\n\nfirst\n\n"
                     "## Figure 19\n\nK\n")
    replaced = script.with_section(added, f"{heading}\n\nsecond")
    assert replaced == added.replace("first", "second")
    assert script.with_section(page.replace("## Figure 19", "## Training"),
                               f"{heading}\n\nx").endswith(f"K\n\n{heading}\n\nx\n")
