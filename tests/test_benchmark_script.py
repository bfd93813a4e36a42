"""The planner benchmark script works: benchmarks/planner_speed.py (issue 2, "Performance").

These tests run the script in its tiny ``--quick`` mode and check the tables it writes have
the promised columns and one row per problem group and planner, and that the plans it
collects were validated. They do not assert speeds: speed is what the benchmark reports.
"""

from __future__ import annotations

import csv
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.bench.speed import ratio

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "benchmarks" / "planner_speed.py"
PLANNERS = ["sgkit", "sgkit-gbfs", "pyperplan", "fd-ff", "fd-lama-first"]
COLUMNS = ["group", "planner", "median time", "solved", "ground operators", "prep (median)",
           "search (median)", "evaluations/s", "mean plan length", "not solved"]
RATIO_COLUMNS = ["group", "pyperplan / sgkit", "fd-ff / sgkit", "fd-lama-first / sgkit",
                 "pyperplan / sgkit-gbfs"]


def markdown_tables(page: str) -> list[list[list[str]]]:
    """Each Markdown table on the page as rows of cells, the header row first."""
    tables, current = [], []
    for line in page.splitlines() + [""]:
        if line.startswith("|"):
            if not line.startswith("|---"):
                current.append([cell.strip() for cell in line.strip("|").split("|")])
        elif current:
            tables.append(current)
            current = []
    return tables


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory, pddlgym_dir) -> Path:
    """One ``--quick`` run: the planners that finish fast get 10 s, the eager ones 1 s."""
    out = tmp_path_factory.mktemp("bench")
    done = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--timeout", "10",
                           "--eager-timeout", "1", "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return out


def test_the_table_has_a_row_per_group_and_planner(quick_run):
    main, ratios = markdown_tables((quick_run / "planner_speed.md").read_text())
    assert main[0] == COLUMNS
    assert [(row[0], row[1]) for row in main[1:]] == [
        (group, planner) for group in ("blocks-20", "gripper") for planner in PLANNERS]
    assert ratios[0][:len(RATIO_COLUMNS)] == RATIO_COLUMNS
    assert [row[0] for row in ratios[1:]] == ["blocks-20", "gripper"]


def test_every_run_is_recorded_and_plans_are_validated(quick_run):
    with (quick_run / "runs.csv").open() as stream:
        runs = list(csv.DictReader(stream))
    assert len(runs) == 2 * len(PLANNERS)
    by_planner = {(run["group"], run["planner"]): run for run in runs}
    for group in ("blocks-20", "gripper"):
        for planner in ("sgkit", "fd-ff", "fd-lama-first"):
            run = by_planner[(group, planner)]
            assert run["status"] == "solved", run      # "invalid" if validation failed
            assert int(run["plan_length"]) > 0
            assert int(run["ground_operators"]) > 0
    assert {run["status"] for run in runs} <= {"solved", "timeout"}
    assert (quick_run / "planner_speed.csv").is_file()
    assert (quick_run / "blocks" / "domain.pddl").is_file()


def test_the_header_names_machine_and_command(quick_run):
    page = (quick_run / "planner_speed.md").read_text()
    assert "CPUs" in page and "Python 3." in page
    assert "benchmarks/planner_speed.py --quick --timeout 10" in page


def test_missing_test_data_exits_with_setup_hint(tmp_path, monkeypatch, capsys,
                                                 benchmark_script):
    script = benchmark_script("planner_speed")
    monkeypatch.setattr(script, "PDDLGYM", tmp_path / "missing")
    assert script.main(["--quick", "--out", str(tmp_path / "out")]) == script.EXIT_SETUP
    assert "run `make venv`" in capsys.readouterr().err


def test_ratios_turn_timeouts_into_bounds():
    assert ratio(3.0, 1.5, 60, 60) == "2.0x"
    assert ratio(math.inf, 2.0, 30, 60) == "> 15.0x"
    assert ratio(3.0, math.inf, 60, 60) == "< 0.05x"
    assert ratio(math.inf, math.inf, 60, 60) == "both time out"


def test_cold_and_warm_share_one_fresh_numba_cache(monkeypatch, tmp_path):
    """The cold run starts on an empty cache folder of its own, and the warm run reuses it;
    the report's table has a row per task. (No planner runs: plan_once is replaced.)"""
    from sgkit.bench import start_up

    seen = []

    def plan_once(domain, problem, env):
        cache = Path(env["NUMBA_CACHE_DIR"])
        seen.append((cache, list(cache.iterdir()), env.get("SGKIT_JIT")))
        (cache / f"run{len(seen)}").touch()            # what a compilation would leave
        return 1.0 + len(seen), 0.5, True
    monkeypatch.setattr(start_up, "plan_once", plan_once)
    monkeypatch.setenv("SGKIT_JIT", "0")
    result = start_up.cold_and_warm("demo", tmp_path / "d.pddl", tmp_path / "p.pddl", jit="1")
    (cold_cache, cold_files, jit), (warm_cache, warm_files, _) = seen
    assert cold_files == [] and warm_cache == cold_cache and len(warm_files) == 1
    assert jit == "1" and not cold_cache.exists()
    assert (result.cold, result.warm, result.solved) == (2.0, 3.0, True)
    lines = "\n".join(start_up.section([result])).splitlines()
    assert any(line.startswith("| demo | 1 | 2.00 | 3.00 |") for line in lines)


def test_the_readme_quotes_the_speed_reports_verbatim():
    """The README's speed tables are copied from the reports in benchmarks/ they name,
    between ``<!-- planner_speed.md -->`` and ``<!-- /planner_speed.md -->`` markers (or
    another report's name), so a rerun that is not copied over fails here."""
    readme = (ROOT / "README.md").read_text()
    quoted = re.findall(r"<!-- ([a-z_]+\.md) -->\n(.*?)\n<!-- /\1 -->", readme, re.S)
    assert "planner_speed.md" in {name for name, _ in quoted}
    for name, text in quoted:
        report = (ROOT / "benchmarks" / name).read_text()
        assert text.startswith("|") and text in report, (name, text[:200])


def test_a_load_above_the_cpu_count_marks_the_report_loaded():
    from sgkit.bench.speed import loaded

    busy = [os.cpu_count() + 1.0, 0.5, 0.5]
    assert "**loaded**" in loaded((busy, [0.1, 0.1, 0.1]))
    assert loaded(([0.1, 0.1, 0.1], [])) == ""


def test_a_planner_that_gives_up_is_unsolved_with_its_reason(monkeypatch, tmp_path):
    """sgkit's own reasons ("timeout while searching", "stuck"...) read as unsolved, named
    in the note; the whole-process time limit is a timeout. (No planner runs.)"""
    from sgkit.bench import speed
    from sgkit.bench.planners import Answer

    bench = speed.Benchmark("g", "p", tmp_path / "d.pddl", tmp_path / "p.pddl")
    for reason, status, note in (("timeout while searching", "unsolved",
                                  "timeout while searching"),
                                 ("unsolvable", "unsolved", "unsolvable"),
                                 ("timeout", "timeout", "")):
        monkeypatch.setattr(speed, "ask", lambda *args, **kw: (Answer(reason), 2.0))
        run = speed.measure(bench, "fd-ff", 10)
        assert (run.status, run.note, run.time) == (status, note, 2.0)
