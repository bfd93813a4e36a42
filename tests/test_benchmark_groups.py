"""benchmarks/planner_speed.py's problem groups (issue 12): --groups, both Taskography
layouts (:mod:`sgkit.bench.speed`), and the per-problem comparison with lama-first. No
planner runs here."""

from __future__ import annotations

from pathlib import Path

import pytest

from sgkit.bench.speed import TASKOGRAPHY, SetupError, SpeedRun, lama_first_row
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.pddl import write_domain, write_problem


@pytest.fixture(scope="module")
def speed(benchmark_script):
    """The script, for its options and the problems it picks."""
    return benchmark_script("planner_speed")


def fill(root: Path, names: tuple[str, ...], data_layout: bool) -> None:
    """Blocks files standing in for the Taskography domains, in one of the two layouts."""
    for name in names:
        domain = root / name / "domain.pddl" if data_layout else root / f"{name}.pddl"
        problems = root / name / "train" if data_layout else root / name
        problems.mkdir(parents=True, exist_ok=True)
        domain.write_text(write_domain(blocks_domain()))
        for seed in range(3):
            (problems / f"problem{seed}.pddl").write_text(write_problem(generate(4, 2, seed)))


@pytest.mark.parametrize("data_layout", [True, False])
def test_taskography_groups_read_either_layout(speed, tmp_path, data_layout):
    fill(tmp_path / "tg", TASKOGRAPHY, data_layout)
    args = speed.parse_arguments(["--groups", "taskography,blocks-20", "--seeds", "1",
                                  "--limit", "2", "--taskography", str(tmp_path / "tg"),
                                  "--out", str(tmp_path / "out")])
    benchmarks = speed.chosen_benchmarks(args)
    assert [(b.group, b.name) for b in benchmarks] == [("blocks-20", "blocks-20-0")] + [
        (name, f"problem{i}") for name in TASKOGRAPHY for i in range(2)]
    assert all(b.problem.is_file() and b.domain.is_file() for b in benchmarks)


def test_missing_taskography_folder_is_a_setup_error(speed, tmp_path):
    args = speed.parse_arguments(["--groups", "taskographyv2tiny10", "--taskography",
                                  str(tmp_path), "--out", str(tmp_path / "out")])
    with pytest.raises(SetupError, match="taskographyv2tiny10 not found"):
        speed.chosen_benchmarks(args)


def test_default_groups_are_the_earlier_ones_and_unknown_groups_are_refused(speed, capsys):
    assert speed.parse_arguments([]).groups == [
        "blocks-20", "blocks-50", "blocks-100", "blocks-150", "gripper", "logistics",
        "logistics-large"]
    with pytest.raises(SystemExit):
        speed.parse_arguments(["--groups", "sokoban"])
    assert "unknown group(s) sokoban" in capsys.readouterr().err


def test_the_lama_first_target_is_per_problem():
    def run(planner, problem, status, seconds):
        return SpeedRun(planner, "g", problem, status, seconds)
    runs = [run("sgkit", "a", "solved", 1.0), run("fd-lama-first", "a", "solved", 2.0),
            run("sgkit", "b", "solved", 3.0), run("fd-lama-first", "b", "timeout", 30.0),
            run("sgkit", "c", "timeout", 30.0), run("fd-lama-first", "c", "timeout", 30.0)]
    row = lama_first_row("g", "sgkit", runs)
    assert (row["solved"], row["lama-first solved"], row["both solved"]) == ("2/3", "1/3", "1")
    assert (row["slower than lama-first on"], row["target"]) == ("0", "met")
    runs[0] = run("sgkit", "a", "solved", 2.5)           # slower on a problem both solve
    assert lama_first_row("g", "sgkit", runs)["target"] == "missed"
    assert lama_first_row("g", "sgkit-lama", runs) is None
