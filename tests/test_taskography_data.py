"""Tests for scripts/import_taskography.py, the committed data/taskography/ and its loader.

The fast tests rebuild a small PDDLGym folder (both layouts: the shared copy's train-only one
and a checkout's with ``_test`` folders) from committed files, import it twice and demand the
same bytes, and the same rows the committed index has. The slow test re-imports the shared
copy, when present, over all eight domains and compares with what is committed.
"""

from __future__ import annotations

import filecmp
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.domains import taskography
from sgkit.domains.taskography import DOMAINS

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "import_taskography.py"
SHARED = ROOT.parent / "shared" / "taskography"
TINY, MEDIUM = "taskographyv2tiny1", "taskographyv4medium5"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)


def _pddlgym_folder(folder: Path, domains: dict[str, tuple[int, ...]], test: tuple[int, ...] = ()
                    ) -> Path:
    """A PDDLGym folder made of committed files: the given train problems, and as a test
    split (when asked) some other committed train problems."""
    folder.mkdir(parents=True)
    shutil.copyfile(taskography.data_root() / "LICENSE-CC-BY", folder / "LICENSE-CC-BY")
    for name, numbers in domains.items():
        shutil.copyfile(taskography.domain_path(name), folder / f"{name}.pddl")
        for split, chosen in (("train", numbers), ("test", test)):
            if chosen:
                target = folder / (name if split == "train" else f"{name}_test")
                target.mkdir()
                for n in chosen:
                    shutil.copyfile(taskography.data_root() / name / "train" / f"problem{n}.pddl",
                                    target / f"problem{n}.pddl")
    return folder


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_committed_data_has_the_eight_train_splits():
    rows = taskography.read_index()
    for name in DOMAINS:
        assert taskography.domain_path(name).is_file()
        paths = taskography.problem_paths(name)
        assert len(paths) == 40
        assert [r["problem"] for r in rows if r["domain"] == name and r["split"] == "train"] \
            == [p.relative_to(taskography.data_root()).as_posix() for p in paths]
    assert len(rows) == 8 * 40
    assert all(r["scene"] and int(r["rooms"]) > 0 and int(r["ground_operators"]) > 0
               for r in rows)


def test_import_is_byte_identical_and_agrees_with_the_committed_index(tmp_path):
    source = _pddlgym_folder(tmp_path / "pddl", {TINY: (0, 2), MEDIUM: (1,)})
    first, second = tmp_path / "a" / "taskography", tmp_path / "b" / "taskography"
    for out in (first, second):
        result = _run("--from", str(source), "--domains", f"{TINY},{MEDIUM}", "--out", str(out))
        assert result.returncode == 0, result.stderr
    assert _tree(first.parent) == _tree(second.parent)
    for name in (TINY, MEDIUM):
        assert filecmp.cmp(first / name / "domain.pddl", taskography.domain_path(name), False)
    committed = {r["problem"]: r for r in taskography.read_index()}
    fresh = taskography.read_index(first)
    assert [r["problem"] for r in fresh] == [f"{TINY}/train/problem0.pddl",
                                             f"{TINY}/train/problem2.pddl",
                                             f"{MEDIUM}/train/problem1.pddl"]
    assert fresh == [committed[r["problem"]] for r in fresh]
    readme = (first.parent / "README.md").read_text()
    assert "Attribution 4.0 license" in readme and "taskography/LICENSE-CC-BY" in readme
    assert f"| `{TINY}` | 2 | 0 |" in readme


def test_test_split_of_a_checkout_is_added_to_the_train_rows(tmp_path):
    source = _pddlgym_folder(tmp_path / "pddl", {TINY: (0,)}, test=(3, 10))
    out = tmp_path / "data" / "taskography"
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "README.md").write_text("# data/\n\nother notes\n")
    assert _run("--from", str(source), "--domains", TINY, "--out", str(out)).returncode == 0
    result = _run("--from", str(source), "--domains", TINY, "--splits", "test", "--out", str(out))
    assert result.returncode == 0, result.stderr
    rows = taskography.read_index(out)
    assert [(r["split"], Path(r["problem"]).name) for r in rows] == [
        ("train", "problem0.pddl"), ("test", "problem3.pddl"), ("test", "problem10.pddl")]
    readme = (tmp_path / "data" / "README.md").read_text()
    assert "other notes" in readme and readme.count("## Taskography") == 1
    assert f"| `{TINY}` | 1 | 2 |" in readme


def test_missing_test_split_and_bad_pddl_are_one_line_errors(tmp_path):
    source = _pddlgym_folder(tmp_path / "pddl", {TINY: (0,)})
    out = tmp_path / "out" / "taskography"
    result = _run("--from", str(source), "--domains", TINY, "--splits", "test", "--out", str(out))
    assert result.returncode == 2 and "taskographyv2tiny1_test does not exist" in result.stderr
    problem = source / TINY / "problem0.pddl"
    problem.write_text(problem.read_text().replace("(:init", "(:init (nosuchpredicate robot)", 1))
    result = _run("--from", str(source), "--domains", TINY, "--out", str(out))
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    assert f"{problem}:" in result.stderr and "Traceback" not in result.stderr
    assert not out.exists(), "nothing is written before every file parses"


def test_loader_reads_a_problem_and_names_unknown_domains():
    domain, problem = taskography.load(TINY, taskography.problem_paths(TINY)[0])
    assert domain.name == TINY and any("room" in o.types for o in problem.objects)
    with pytest.raises(ValueError, match="unknown Taskography domain 'blocks'"):
        taskography.domain_path("blocks")
    with pytest.raises(FileNotFoundError, match="--splits test"):
        taskography.problem_paths(TINY, "test")


def test_scene_name_is_read_as_written():
    assert taskography.scene_name("(define (problem DardenTaskographyv2Tiny10Problem0)") == "Darden"
    assert taskography.scene_name("(define (problem p0)") == ""


@pytest.mark.slow
@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/taskography is not here")
def test_reimport_of_the_shared_copy_is_byte_identical_to_committed_data(tmp_path):
    out = tmp_path / "data" / "taskography"
    result = _run("--from", str(SHARED), "--out", str(out), "--jobs", "2")
    assert result.returncode == 0, result.stderr
    assert _tree(out) == _tree(taskography.data_root())


# --- sgkit check on every problem ------------------------------------------------------------

GROUNDING_LIMIT = 30.0     # seconds: the Taskography benchmark's whole planning time limit


def _check(name: str, path: Path, capsys) -> dict:
    from sgkit.cli import main

    assert main(["check", str(taskography.domain_path(name)), str(path), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _assert_checks(rows: list[dict], capsys) -> None:
    for row in rows:
        path = taskography.data_root() / row["problem"]
        summary = _check(row["domain"], path, capsys)
        assert summary["objects"] == int(row["objects"]), path
        assert summary["ground_operators"] == int(row["ground_operators"]), path
        assert summary["grounding_time"] < GROUNDING_LIMIT, path


def test_sgkit_check_grounds_the_first_problem_of_each_domain_as_indexed(capsys):
    rows = taskography.read_index()
    _assert_checks([next(r for r in rows if r["domain"] == name) for name in DOMAINS], capsys)


@pytest.mark.slow
def test_sgkit_check_grounds_every_committed_problem_as_indexed(capsys):
    _assert_checks(taskography.read_index(), capsys)
