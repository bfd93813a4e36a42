"""Checkpoints cannot be silently damaged: a digest of the weights, one-line refusals, and
``weights_only`` loading that never runs code from a file."""

from __future__ import annotations

import os
import pickle
import subprocess
import tempfile
import warnings
from pathlib import Path

import pytest
import torch

from sgkit.cli import main
from sgkit.learning.actions import ActionModel
from sgkit.learning.checkpoints import unpickle_checkpoint
from sgkit.learning.inference import weights_digest
from sgkit.learning.training import TrainedModel
from sgkit.paths import models_dir, shipped_model

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = str(ROOT / "sgkit" / "data" / "blocks" / "domain.pddl")
DEMO = str(ROOT / "sgkit" / "data" / "blocks" / "demo.pddl")
SHIPPED = sorted(models_dir().glob("*.pt"))
ACTION_MODELS = {"gnn-ag-blocks-b.pt", "policy-blocks-b.pt"}


def reader(path: Path):
    return ActionModel if path.name in ACTION_MODELS else TrainedModel


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_checkpoint_has_its_digest_and_resaves_to_the_same_bytes(path):
    """The ordinary save path (the one training uses) reproduces the shipped file."""
    data = unpickle_checkpoint(path)
    assert data["digest"] == weights_digest(data["state_dict"])
    with tempfile.TemporaryDirectory() as folder:
        again = Path(folder) / path.name           # torch names the archive after the file
        reader(path).load(path).save(again)
        assert again.read_bytes() == path.read_bytes()


def damaged_copy(tmp_path: Path, change) -> Path:
    data = unpickle_checkpoint(shipped_model("ploi-blocks-b"))
    change(data)
    path = tmp_path / "damaged.pt"
    torch.save(data, path)
    return path


def flip_a_weight(data: dict) -> None:
    tensor = next(iter(data["state_dict"].values()))
    tensor.view(-1)[len(tensor.view(-1)) // 2] += 1452.0


def test_a_changed_weight_is_refused_in_one_line(tmp_path):
    path = damaged_copy(tmp_path, flip_a_weight)
    with pytest.raises(ValueError) as error:
        TrainedModel.load(path)
    assert str(error.value) == (f"{path}: damaged sgkit checkpoint "
                                "(its weights do not match their digest)")


def test_flipped_bytes_inside_the_file_are_refused(tmp_path):
    """Bytes flipped in the middle of a tensor's storage, as a bad disk or copy does."""
    path = tmp_path / "ploi-blocks-b.pt"
    raw = bytearray(shipped_model("ploi-blocks-b").read_bytes())
    start = raw.index(b"/data/0") + 200          # inside the first tensor's storage entry
    raw[start:start + 4] = bytes(b ^ 0xFF for b in raw[start:start + 4])
    path.write_bytes(bytes(raw))
    with pytest.raises(ValueError) as error:
        TrainedModel.load(path)
    assert str(path) in str(error.value) and "\n" not in str(error.value)


def test_a_checkpoint_without_digest_is_refused_with_the_fix(tmp_path):
    path = damaged_copy(tmp_path, lambda data: data.pop("digest"))
    with pytest.raises(ValueError, match="without a weights digest.*resave_checkpoints.py"):
        TrainedModel.load(path)


def test_the_cli_refuses_a_damaged_checkpoint_in_one_line(tmp_path, capsys):
    path = damaged_copy(tmp_path, flip_a_weight)
    code = main(["plan", DOMAIN, DEMO, "--guidance", "gnn", "--model", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "digest" in err


def test_a_raw_pickle_is_one_line_and_no_torch_warning(tmp_path):
    path = tmp_path / "raw.pt"
    path.write_bytes(pickle.dumps({"format": "sgkit-object-scorer-1"}, protocol=4))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(ValueError, match="not an sgkit checkpoint"):
            TrainedModel.load(path)
    assert caught == []
    done = subprocess.run([os.sys.executable, "-m", "sgkit.cli", "plan", DOMAIN, DEMO,
                           "--guidance", "gnn", "--model", str(path)],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr


class _Exploit:
    """A pickle that runs a command when loaded without ``weights_only``."""

    def __init__(self, call, *args):
        self.call, self.args = call, args

    def __reduce__(self):
        return self.call, self.args


@pytest.mark.parametrize("how", ["os.system", "subprocess", "exec", "raw pickle"])
def test_weights_only_never_runs_code_from_a_checkpoint(tmp_path, how):
    marker = tmp_path / "ran"
    command = f"touch {marker}"
    payload = {"os.system": _Exploit(os.system, command),
               "subprocess": _Exploit(subprocess.call, ["touch", str(marker)]),
               "exec": _Exploit(exec, f"open({str(marker)!r}, 'w').close()"),
               "raw pickle": _Exploit(os.system, command)}[how]
    path = tmp_path / "evil.pt"
    data = {"format": "sgkit-object-scorer-1", "config": payload}
    if how == "raw pickle":
        path.write_bytes(pickle.dumps(data))
    else:
        torch.save(data, path)
    with pytest.raises(ValueError, match="not an sgkit checkpoint"):
        TrainedModel.load(path)
    assert not marker.exists()


def test_checkpoints_are_found_in_the_data_folder_sgkit_data_names(tmp_path, monkeypatch):
    """An installed sgkit has no checkout beside it: $SGKIT_DATA names the data folder,
    and the shipped models are looked up there, not beside the package."""
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "ploi-x.pt").write_bytes(b"")
    monkeypatch.setenv("SGKIT_DATA", str(tmp_path))
    assert models_dir() == tmp_path / "models"
    assert shipped_model("ploi-x") == tmp_path / "models" / "ploi-x.pt"
    with pytest.raises(FileNotFoundError, match=r"no shipped checkpoint ploi-blocks-b\.pt in "):
        shipped_model("ploi-blocks-b")
