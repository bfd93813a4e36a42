"""The benchmark harness (issue 4): registry, isolated runs, store, resume, Dask, reports.

The runs are real: sgkit and Fast Downward plan six small SGPlan tasks, and fake planners
(``Command`` entries running a line of Python) sleep, crash, exhaust memory or print a
wrong plan, to show each is recorded as such. No test asserts a speed.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sgkit.bench import (PLANNERS, BenchTask, Run, Store, load_tasks, local_results,
                         plan_runs, reports, run_benchmark, run_one, select,
                         stratified_sample)
from sgkit.bench.harm import lit_by_goal, sgplan_constraints
from sgkit.bench.page import session_lines
from sgkit.bench.planners import Command, planners
from sgkit.bench.store import StoreError
from sgkit.bench.tasks import shares
from sgkit.cli import main
from sgkit.planner import DEFAULT_SEARCH
from sgkit.domains import blocks
from sgkit.domains.sgplan import SPLITS, TASK_COUNTS, TASK_TYPES, write_tasks
from sgkit.pddl import load_domain, load_problem, write_domain, write_problem

PLANNED = ["classic", "ehc", "fd-lama-first"]
FILTERS = {"splits": ["train", "test-unseen"], "task_types": ["LoiL", "PaP", "PClP"]}
# What must agree between two runs of the same benchmark (times may not).
VERDICT = ("reason", "solved", "valid", "length", "cost", "harms", "partial_completion")


def python(code: str, name: str) -> Command:
    """A fake planner: one line of Python run as the planner's process."""
    return Command(name, f"fake: {code}", (sys.executable, "-c", code))


def verdicts(records: list[dict]) -> dict[tuple[str, str], tuple]:
    return {(r["planner"], r["task"]): tuple(json.dumps(r[f]) for f in VERDICT)
            for r in records}


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """One SGPlan task of each split and type (27 tasks), as ``sgkit sgplan generate``."""
    out = tmp_path_factory.mktemp("sgplan")
    write_tasks(out, seed=0, limit=1)
    return out


@pytest.fixture(scope="module")
def tasks(folder) -> list[BenchTask]:
    return select(load_tasks(folder), **FILTERS)


@pytest.fixture(scope="module")
def reference(tasks, tmp_path_factory) -> Store:
    """Three planners on the six tasks, two at a time: the run other tests compare with."""
    store = Store(tmp_path_factory.mktemp("runs") / "reference.jsonl")
    runs, _ = plan_runs(tasks, planners(PLANNED))
    run_benchmark(runs, store, lambda todo: local_results(todo, jobs=2), progress=False)
    return store


# --- registry and tasks --------------------------------------------------------------------

def test_registry_has_one_name_per_configuration():
    assert list(PLANNERS) == ["classic", "lama", "cea", "dijkstra", "ehc", "astar-max",
                              "regression", "ploi", "ploi-agenda", "ploi-hierarchical",
                              "fd-lama-first", "fd-classic", "fd-cea", "fd-dijkstra",
                              "pyperplan-gbf-hff"]
    assert all(name == planner.name for name, planner in PLANNERS.items())
    with pytest.raises(ValueError, match="unknown planner.*nope"):
        planners(["classic", "nope"])


def test_sgkit_configurations_mirror_the_thesis_rows():
    assert (PLANNERS["classic"].search, PLANNERS["classic"].heuristic) == ("lazy-gbfs", "ff")
    assert PLANNERS["lama"].search == DEFAULT_SEARCH == "lama"
    assert PLANNERS["dijkstra"].search == "ucs"
    assert (PLANNERS["ehc"].search, PLANNERS["ehc"].heuristic) == ("ehc", "ff")
    assert PLANNERS["fd-dijkstra"].after == ("--search", "astar(blind())")


def test_filters_and_limit(folder):
    everything = load_tasks(folder)
    assert len(everything) == 27            # validation has no SaP task
    assert {t.split for t in select(everything, splits=["validation"])} == {"validation"}
    assert len(select(everything, task_types=["SaP"])) == 3
    with pytest.raises(ValueError, match="no split nowhere"):
        select(everything, splits=["nowhere"])


def test_shares_are_even_and_capped():
    assert shares(50, [692, 19, 29, 54]) == [13, 13, 12, 12]
    assert shares(10, [2, 100, 100]) == [2, 4, 4]
    assert shares(10, [1, 2]) == [1, 2]


def test_stratified_sample_counts():
    grid = [BenchTask(f"{split}-{code}-{i}", split, code, "d.pddl", "p.pddl")
            for split in SPLITS for code in TASK_TYPES for i in range(TASK_COUNTS[split][code])]
    sample = stratified_sample(grid, 50, seed=0)
    assert len(sample) == 350
    for code in TASK_TYPES:
        mine = [t for t in sample if t.task_type == code]
        per_split = sorted(sum(t.split == s for t in mine) for s in SPLITS
                           if TASK_COUNTS[s][code])
        assert len(mine) == 50
        assert per_split == ([16, 17, 17] if code == "SaP" else [12, 12, 13, 13])
    assert stratified_sample(grid, 50, seed=0) == sample
    assert stratified_sample(grid, 50, seed=1) != sample
    assert [t.id for t in sample] == [t.id for t in grid if t in sample]   # index order


# --- real runs -----------------------------------------------------------------------------

def test_planners_solve_and_every_plan_is_validated(reference, tasks):
    results = reference.results()
    assert len(results) == len(tasks) * len(PLANNED)
    for record in results:
        assert record["reason"] == "solved", record
        assert record["solved"] and record["valid"] is True
        assert record["length"] >= 1 and record["cost"] >= 1
        assert record["partial_completion"] == 1.0
        assert record["ill_posed"] == []
        assert record["wall_time"] > 0 and record["sgkit_version"]
    assert sum(r["harm_checks"] for r in results) > 0
    # Placing into a closed drawer or cabinet means opening it, and no plan closes it again.
    assert any(h.startswith("left-open") for r in results for h in r["harms"])
    [session, end] = reference.sessions()
    assert session["todo"] == len(results) and end["ran"] == len(results)


def test_pyperplan_runs_on_strips_only(tmp_path, tasks):
    _, notes = plan_runs(tasks[:1], planners(["pyperplan-gbf-hff"]))
    assert notes and "pyperplan-gbf-hff skipped" in notes[0]
    (tmp_path / "domain.pddl").write_text(write_domain(blocks.blocks_domain()))
    rows = ["id,split,task_type,problem"]
    for seed in range(2):
        (tmp_path / f"b{seed}.pddl").write_text(write_problem(blocks.generate(6, 4, seed)))
        rows.append(f"blocks-{seed},train,blocks,b{seed}.pddl")
    (tmp_path / "tasks.csv").write_text("\n".join(rows) + "\n")
    runs, notes = plan_runs(load_tasks(tmp_path), planners(["pyperplan-gbf-hff"]))
    assert not notes
    for record in map(run_one, runs):
        assert record["solved"] and record["valid"] and record["expansions"] is not None
        assert record["harm_checks"] == 0        # Blocks has nothing to leave open


def test_an_invalid_plan_is_a_failure(tasks):
    task = tasks[0]
    wrong = run_one(Run(python("print('(go-to-location robot nowhere place_x sofa_9)')",
                               "liar"), task))
    assert wrong["reason"] == "invalid" and wrong["solved"] is False
    assert wrong["valid"] is False and "step 1" in wrong["failure"]
    garbage = run_one(Run(python("print('not a plan')", "babbler"), task))
    assert garbage["reason"] == "invalid" and garbage["solved"] is False


def test_hang_crash_and_memory_are_recorded(tasks):
    task = tasks[0]
    slow = run_one(Run(python("import time; time.sleep(60)", "sleeper"), task, timeout=1))
    assert slow["reason"] == "timeout" and 1 <= slow["wall_time"] < 10
    crash = run_one(Run(python("import os; os._exit(3)", "crasher"), task))
    assert crash["reason"] == "crash" and "exit code 3" in crash["failure"]
    segfault = run_one(Run(python("import os, signal; os.kill(os.getpid(), signal.SIGSEGV)",
                                  "segfault"), task))
    assert segfault["reason"] == "crash" and "signal 11" in segfault["failure"]
    hog = run_one(Run(python("x = bytearray(4 * 2**30)", "hog"), task, memory_mb=512))
    assert hog["reason"] == "memory"
    for record in (slow, crash, segfault, hog):
        assert record["solved"] is False and record["valid"] is None


def test_lamps_the_goal_needs_on_are_not_harm(folder):
    domain = load_domain(folder / "domain.pddl")
    problem = load_problem(folder / "train" / "train-loil-0000.pddl", domain)
    lit = lit_by_goal(problem)
    assert lit == {"floorlamp"}
    lamps = {o.name for o in problem.objects if "floorlamp" in o.types}
    names = {c.name for c in sgplan_constraints(problem)}
    assert lamps and not any(f"left-on {lamp}" in names for lamp in lamps)
    assert any(name.startswith("left-open") for name in names)


# --- the store and resuming ----------------------------------------------------------------

def test_store_ignores_a_half_written_last_line(tmp_path):
    store = Store(tmp_path / "s.jsonl")
    store.append({"kind": "result", "planner": "p", "task": "t1", "solved": True})
    with open(store.path, "a") as stream:
        stream.write('{"kind": "result", "planner": "p", "ta')
    assert [r["task"] for r in Store(store.path).results()] == ["t1"]
    resumed = Store(store.path)
    resumed.append({"kind": "result", "planner": "p", "task": "t2", "solved": False})
    assert [r["task"] for r in Store(store.path).results()] == ["t1", "t2"]
    assert store.path.read_text().endswith("}\n")
    store.path.write_text('{"kind": "result"}\nnot json\n{"kind": "result"}\n')
    with pytest.raises(StoreError, match=":2: not a JSON line"):
        Store(store.path).results()


def test_resume_skips_what_is_done(tmp_path, tasks):
    store = Store(tmp_path / "s.jsonl")
    silent = python("pass", "silent")      # exits at once without a plan: "failed"
    first, _ = plan_runs(tasks[:3], [silent])
    assert run_benchmark(first, store, progress=False)["ran"] == 3
    every, _ = plan_runs(tasks, [silent])
    summary = run_benchmark(every, store, progress=False)
    assert summary == {"runs": 6, "skipped": 3, "ran": 3, "solved": 0}
    assert sorted(r["task"] for r in store.results()) == sorted(t.id for t in tasks)
    assert {r["reason"] for r in store.results()} == {"failed"}


def bench_command(store: Path, folder: Path) -> list[str]:
    return [sys.executable, "-m", "sgkit.cli", "bench", "run", "--out", str(store),
            "--tasks", str(folder), "--planners", ",".join(PLANNED), "--split",
            ",".join(FILTERS["splits"]), "--task-type", ",".join(FILTERS["task_types"]),
            "--jobs", "2", "--quiet"]


def test_sigkill_then_resume_gives_the_uninterrupted_table(tmp_path, folder, reference):
    store = Store(tmp_path / "killed.jsonl")
    process = subprocess.Popen(bench_command(store.path, folder), start_new_session=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while len(store.results()) < 4 and time.monotonic() < deadline:
        assert process.poll() is None, process.stderr.read().decode()
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)
    assert process.wait() == -signal.SIGKILL
    done = len(store.results())
    assert 4 <= done < len(reference.results())
    with open(store.path, "a") as stream:          # as if killed in the middle of a write
        stream.write('{"kind": "result", "planner": "classic", "task": "tr')
    finished = subprocess.run(bench_command(store.path, folder), capture_output=True,
                              text=True)
    assert finished.returncode == 0, finished.stderr
    assert f"{done} already in" in finished.stdout
    assert verdicts(store.results()) == verdicts(reference.results())
    ours, theirs = (reports.completion(reports.results_frame(s.results()))
                    for s in (store, reference))
    assert ours.equals(theirs)


def test_dask_local_cluster_gives_the_same_records(tmp_path, tasks, reference):
    pytest.importorskip("distributed")
    from sgkit.bench.cluster import dask_results

    store = Store(tmp_path / "dask.jsonl")
    runs, _ = plan_runs(tasks[:3], planners(["classic", "fd-lama-first"]))
    run_benchmark(runs, store, lambda todo: dask_results(todo, workers=2), progress=False)
    expected = {k: v for k, v in verdicts(reference.results()).items()
                if k in {run.key for run in runs}}
    assert verdicts(store.results()) == expected


# --- reports -------------------------------------------------------------------------------

def test_report_tables_have_the_thesis_shape(reference):
    df = reports.results_frame(reference.results())
    table5 = reports.completion(df, "task_type")
    assert list(table5.index) == PLANNED
    assert list(table5.columns) == ["LoiL", "PaP", "PClP", "μ", "σ"]
    assert (table5["μ"] == 1.0).all() and (table5["σ"] == 0.0).all()
    assert list(reports.completion(df, "split").columns) == ["train", "test-unseen"]
    table13 = reports.time_length(df)
    assert list(table13.columns) == [(t, m) for t in ("LoiL", "PaP", "PClP") for m in "TL"]
    table6 = reports.ablation(df, "classic")
    assert list(table6.index) == ["LoiL", "PaP", "PClP"]
    assert list(table6.columns) == [(s, m) for s in ("train", "test-unseen")
                                    for m in ("TC", "T", "L")]
    assert reports.outcomes(df)["solved"].tolist() == [6, 6, 6]
    assert (reports.rate(df, "timeout") == 0).all().all()
    metrics = reports.future_metrics(df)
    assert metrics.loc["classic", "valid plans"] == 6
    beside = reports.with_thesis(table5, reports.thesis_completion())
    assert beside.loc["FD-Dijkstra's (thesis)", "μ"] == 0.88


def test_report_command_writes_the_page_and_figures(reference, tmp_path):
    assert main(["bench", "report", "--store", str(reference.path),
                 "--out", str(tmp_path)]) == 0
    page = (tmp_path / "reference.md").read_text()
    for heading in ("Table 5", "Table 12", "Table 13", "Table 6", "Figure 18", "Figure 22",
                    "do no harm", "FD-Classic (thesis)", "sgkit bench run"):
        assert heading in page
    for name in ("figure17", "figure21", "figure22"):
        png = tmp_path / "figures" / f"reference-{name}.png"
        assert png.read_bytes()[:4] == b"\x89PNG"
        assert f"figures/reference-{name}.png" in page


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert main(["bench", "run", "--out", str(tmp_path / "s"), "--planners", "nope"]) == 2
    assert "unknown planner(s) nope" in capsys.readouterr().err
    assert main(["bench", "run", "--out", str(tmp_path / "s"), "--tasks",
                 str(tmp_path)]) == 2
    assert "no tasks.csv" in capsys.readouterr().err
    assert main(["bench", "report", "--store", str(tmp_path / "none.jsonl")]) == 2
    assert "no store" in capsys.readouterr().err


def test_run_says_its_plan_of_work_and_an_incomplete_last_line(tmp_path, folder, capsys):
    store = tmp_path / "s.jsonl"
    store.write_text('{"kind": "result", "planner": "classic", "task": "tr')
    argv = ["--out", str(store), "--tasks", str(folder), "--planners", "classic",
            "--split", "train", "--task-type", "LoiL,PaP", "--quiet", "--timeout", "30"]
    assert main(["bench", "run", *argv]) == 0
    err = capsys.readouterr().err
    assert f"{store}:1: an incomplete last line (a write was interrupted) is cut off" in err
    assert (f"2 runs (2 tasks x 1 planners: classic), 0 already in {store}; 2 to do, "
            "1 at a time, 30 s limit each: at most 60 s") in err
    assert main(["bench", "run", *argv]) == 0
    assert "0 to do" in capsys.readouterr().err


def test_a_second_run_on_a_store_in_use_is_refused(tmp_path, folder, capsys):
    """Two `bench run`s on one store would both do every missing run."""
    store = Store(tmp_path / "s.jsonl")
    with store.locked():
        code = main(["bench", "run", "--out", str(store.path), "--tasks", str(folder)])
    assert code == 2
    assert "another sgkit bench run is writing this store" in capsys.readouterr().err
    with store.locked():                      # released when the holder is done
        pass


def test_a_session_on_a_busy_machine_is_reported_as_loaded():
    start = {"kind": "session", "started": "t", "command": "c", "todo": 1, "runs": 1,
             "machine": "2 CPUs (x), Python 3", "load_average": [0.5, 0.4, 0.3]}
    quiet = {"kind": "session-end", "elapsed": 1.0, "ran": 1, "load_average": [1.5, 1, 1]}
    busy = dict(quiet, load_average=[6.0, 5.0, 4.0])
    assert "loaded" not in session_lines([start, quiet])[0]
    assert session_lines([start, busy])[0].endswith("; loaded: other work shared the CPUs")
    assert session_lines([start])[0].endswith(", interrupted")
