"""Object scores without torch (sgkit.learning.inference): the numpy reader gives torch's
arrays, the numpy forward passes give torch's scores, and ``sgkit plan --guidance gnn``
never imports torch. No test here times anything: speed is benchmarks/plan_startup.py's."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch

from sgkit.cli import main
from sgkit.domains import house, sgplan, taskography
from sgkit.learning.graphs import Vocabulary, graph_arrays, object_graph
from sgkit.learning.inference import load_scorer, unpickle_weights, weights_digest
from sgkit.learning.suites import blocks_suite
from sgkit.learning.threads import reproducible
from sgkit.learning.training import TrainConfig, TrainedModel, _network
from sgkit.paths import models_dir, shipped_model

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(models_dir().glob("*.pt"))
DOMAIN = str(ROOT / "sgkit" / "data" / "blocks" / "domain.pddl")
DEMO = str(ROOT / "sgkit" / "data" / "blocks" / "demo.pddl")


def assert_same_data(mine: object, theirs: object) -> None:
    """Equal plain data, with numpy arrays where torch has tensors of the same dtype."""
    if isinstance(theirs, torch.Tensor):
        assert isinstance(mine, np.ndarray)
        expected = theirs.numpy()
        assert mine.dtype == expected.dtype and mine.shape == expected.shape
        assert np.array_equal(mine, expected)
    elif isinstance(theirs, dict):
        assert type(mine) is type(theirs) and list(mine) == list(theirs)
        for key in theirs:
            assert_same_data(mine[key], theirs[key])
    elif isinstance(theirs, (list, tuple)):
        assert type(mine) is type(theirs) and len(mine) == len(theirs)
        for a, b in zip(mine, theirs):
            assert_same_data(a, b)
    else:
        assert mine == theirs and type(mine) is type(theirs)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_the_numpy_reader_gives_what_torch_load_gives(path):
    mine = unpickle_weights(path)
    assert_same_data(mine, torch.load(path, map_location="cpu", weights_only=True))
    assert weights_digest(mine["state_dict"]) == mine["digest"]


def test_a_pickle_naming_another_global_is_refused_in_one_line(tmp_path):
    path = tmp_path / "evil.pt"
    torch.save({"format": "sgkit-object-scorer-1", "payload": Path("x")}, path)
    with pytest.raises(ValueError) as refused:
        load_scorer(path)
    assert str(refused.value) == (f"{path}: not an sgkit checkpoint "
                                  "(global 'pathlib.PosixPath' is not allowed)")


class RunsCode:
    def __reduce__(self):
        return (os.system, ("touch ran",))


def test_a_pickle_that_would_run_code_never_runs_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "evil.pt"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("evil/data.pkl", pickle.dumps({"x": RunsCode()}))
    with pytest.raises(ValueError, match="global 'posix.system' is not allowed"):
        unpickle_weights(path)
    assert not (tmp_path / "ran").exists()


@pytest.mark.parametrize("make,why", [
    (lambda p: p.write_text("not a zip"), "unpickling failed with BadZipFile"),
    (lambda p: zipfile.ZipFile(p, "w").close(), "not a torch archive: no data.pkl")],
    ids=["text", "empty-zip"])
def test_a_file_that_is_no_torch_archive_is_refused(tmp_path, make, why):
    path = tmp_path / "x.pt"
    make(path)
    with pytest.raises(ValueError) as refused:
        load_scorer(path)
    assert str(refused.value) == f"{path}: not an sgkit checkpoint ({why})"


def test_a_tensor_reaching_outside_its_storage_is_refused(tmp_path):
    """A forged size must not make numpy read memory beyond the stored bytes."""
    path = tmp_path / "forged.pt"
    torch.save({"w": torch.zeros(4)}, path)
    with zipfile.ZipFile(path) as archive:
        files = {name: archive.read(name) for name in archive.namelist()}
    pickled = next(name for name in files if name.endswith("data.pkl"))
    files[pickled] = files[pickled].replace(b"K\x04\x85", b"M\x00\x10\x85")   # size 4096
    with zipfile.ZipFile(path, "w") as archive:
        for name, data in files.items():
            archive.writestr(name, data)
    with pytest.raises(ValueError, match="a tensor reaches outside its storage"):
        unpickle_weights(path)


def test_damaged_weights_are_refused_as_torch_refuses_them(tmp_path):
    data = torch.load(shipped_model("ploi-blocks-b"), weights_only=True)
    tensor = next(iter(data["state_dict"].values()))
    tensor.view(-1)[3] += 1.0
    path = tmp_path / "damaged.pt"
    torch.save(data, path)
    with pytest.raises(ValueError) as numpy_error:
        load_scorer(path)
    with pytest.raises(ValueError) as torch_error:
        TrainedModel.load(path)
    assert str(numpy_error.value) == str(torch_error.value)
    assert "weights do not match their digest" in str(numpy_error.value)


# --- the same scores as torch --------------------------------------------------------------------

def assert_same_scores(path: Path, domain, problems) -> None:
    numpy_model, torch_model = load_scorer(path), TrainedModel.load(path)
    for problem in problems:
        mine, theirs = numpy_model.scores(domain, problem), torch_model.scores(domain, problem)
        assert list(mine) == list(theirs)
        assert np.allclose(list(mine.values()), list(theirs.values()), rtol=0, atol=1e-5)


@pytest.mark.parametrize("name,suite", [("ploi-blocks-a", "a"), ("ploi-blocks-a-top50", "a"),
                                        ("ploi-blocks-b", "b"), ("gat-blocks-b", "b"),
                                        ("gat-regr-blocks-b", "b"),
                                        ("gat-spatial-blocks-b", "b")])
def test_numpy_scores_equal_torch_scores_on_blocks(name, suite):
    problems = blocks_suite(suite)
    assert_same_scores(shipped_model(name), problems.domain, problems.test + problems.train[:5])


def test_numpy_scores_equal_torch_scores_on_sgplan_and_houses():
    domain = sgplan.sgplan_domain()
    problems = [sgplan.task_problem(sgplan.make_spec(0, split, code, 0))
                for split in ("test-seen", "test-unseen") for code in ("PaP", "PCoP", "LoiL")]
    assert_same_scores(shipped_model("ploi-sgplan"), domain, problems)
    problems = [house.task_problem(house.make_spec(0, "test", kind, index))
                for kind in ("rearrangement-1", "rearrangement-5") for index in range(2)]
    assert_same_scores(shipped_model("ploi-house"), house.house_domain(), problems)


def untrained(tmp_path: Path, domain, config: TrainConfig) -> Path:
    """A seeded untrained network in ``domain``'s vocabulary, saved as a checkpoint: no
    Taskography model ships yet, and a forward pass need not be trained to be checked."""
    vocabulary = Vocabulary.from_domain(domain, variables=True)
    with reproducible(config.seed):
        model = TrainedModel(config, vocabulary, _network(config, vocabulary))
    path = tmp_path / f"{config.model}.pt"
    model.save(path)
    return path


@pytest.mark.parametrize("name", taskography.DOMAINS)
def test_numpy_scores_equal_torch_scores_on_taskography(tmp_path, name):
    paths = taskography.problem_paths(name)[:3]
    loaded = [taskography.load(name, path) for path in paths]
    domain = loaded[0][0]
    for config in (TrainConfig(model="gnn", hidden=32), TrainConfig(model="gat", heads=2)):
        assert_same_scores(untrained(tmp_path, domain, config), domain,
                           [problem for _, problem in loaded])


def test_the_arrays_and_the_tensors_are_one_graph():
    suite = blocks_suite("b")
    arrays = graph_arrays(suite.domain, suite.test[0], spatial=True)
    tensors = object_graph(suite.domain, suite.test[0], spatial=True)
    assert tensors.objects == arrays.objects and tensors.relations == arrays.relations
    for field in ("node_features", "edge_index", "edge_features"):
        assert np.array_equal(getattr(tensors, field).numpy(), getattr(arrays, field))
    assert tensors.node_features.dtype == torch.float32
    assert tensors.edge_index.dtype == torch.long


# --- sgkit plan without torch ---------------------------------------------------------------

PLAN_WITHOUT_TORCH = """
import sys
from sgkit.cli import main
code = main(sys.argv[1:])
print("torch imported" if "torch" in sys.modules else "no torch", code)
"""


@pytest.mark.parametrize("guidance,model", [("gnn", "ploi-blocks-b"), ("gat", "gat-blocks-b")])
def test_sgkit_plan_with_a_model_never_imports_torch(guidance, model):
    run = subprocess.run([sys.executable, "-c", PLAN_WITHOUT_TORCH, "plan", DOMAIN, DEMO,
                          "--guidance", guidance, "--model", str(shipped_model(model)),
                          "--json"], capture_output=True, text=True, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert run.stdout.splitlines()[-1] == "no torch 0", run.stderr
    assert '"solved": true' in run.stdout


def test_a_model_of_another_domain_is_refused_in_one_line_exit_2(capsys):
    name = "taskographyv2tiny1"
    problem = taskography.problem_paths(name)[0]
    code = main(["plan", str(taskography.domain_path(name)), str(problem), "--guidance", "gnn",
                 "--model", str(shipped_model("ploi-blocks-b"))])
    error = capsys.readouterr().err.strip()
    assert code == 2 and len(error.splitlines()) == 1
    assert "does not match the vocabulary the model was trained on (domain 'blocks')" in error


@pytest.mark.slow
def test_the_startup_benchmark_writes_its_table_and_no_plan_imports_torch(
        benchmark_script, tmp_path):
    out = tmp_path / "plan_startup.md"
    assert benchmark_script("plan_startup").main(["--repeats", "1", "--out", str(out)]) == 0
    rows = [line for line in out.read_text().splitlines() if line.startswith("| `")]
    plans = [line for line in rows if line.startswith("| `sgkit plan`")]
    assert len(plans) == 3 and all(line.endswith("| no |") for line in plans)
    assert rows[-1].startswith('| `python -c "import torch"`') and rows[-1].endswith("| yes |")
    assert len([line for line in out.read_text().splitlines()
                if line.startswith("| taskography")]) == len(taskography.DOMAINS)
