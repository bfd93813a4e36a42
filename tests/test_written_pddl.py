"""The PDDL files sgkit writes are read by unified-planning, a strict reader (issue 11).

unified-planning checks argument types and refuses a name used twice (a type and an action
both called ``place``), where Fast Downward and sgkit's own parser accept either. Each test
writes files the way a user would (the generators, ``sgkit house generate``, ``sgkit
prune``), reads them with unified-planning and compares what it read with sgkit's reading.
The SGPlan task set has its own tests in test_sgplan.py.
"""

from __future__ import annotations

from pathlib import Path

from conftest import read_strictly

from sgkit.cli import main
from sgkit.domains.blocks import DOMAIN_FILE, blocks_domain, generate
from sgkit.domains.house import read_index
from sgkit.domains.sgplan import generate_tasks, sgplan_domain, task_problem
from sgkit.pddl import load_domain, load_problem, write_domain, write_problem


def same_reading(domain_file: Path, problem_file: Path) -> None:
    """unified-planning reads the task, with the objects and initial facts sgkit reads."""
    read = read_strictly(domain_file, problem_file)
    domain = load_domain(domain_file)
    problem = load_problem(problem_file, domain)
    assert len(read.all_objects) == len(problem.objects) + len(domain.constants)
    costs = [f for f, _ in problem.numeric_init if f.predicate != "total-cost"]  # a metric to it
    assert len(read.explicit_initial_values) == len(problem.init) + len(costs)
    assert len(read.actions) == len(domain.actions)


def test_blocks_problems_and_the_written_blocks_domain(tmp_path):
    (tmp_path / "domain.pddl").write_text(write_domain(blocks_domain()))
    for n in (5, 30):
        problem_file = tmp_path / f"blocks-{n}.pddl"
        problem_file.write_text(write_problem(generate(n, min(n, 10), seed=n)))
        same_reading(DOMAIN_FILE, problem_file)
        same_reading(tmp_path / "domain.pddl", problem_file)


def test_house_generate_writes_files_unified_planning_reads(tmp_path, capsys):
    assert main(["house", "generate", "--out", str(tmp_path), "--limit", "1"]) == 0
    rows = [row for row in read_index(tmp_path) if row["split"] == "test"]
    assert len({row["task_type"] for row in rows}) == len(rows) >= 5     # one of each type
    for row in rows:
        same_reading(tmp_path / "domain.pddl", tmp_path / row["problem"])


def test_prune_writes_problems_unified_planning_reads(tmp_path, capsys):
    assert main(["house", "generate", "--out", str(tmp_path / "house"), "--limit", "1"]) == 0
    house = tmp_path / "house"
    task = next(row for row in read_index(house) if row["task_type"].startswith("courier"))
    sgplan = tmp_path / "sgplan"
    sgplan.mkdir()
    (sgplan / "domain.pddl").write_text(write_domain(sgplan_domain()))
    spec = next(s for s in generate_tasks(seed=0, limit=1) if s.task_type == "SaP")
    (sgplan / "problem.pddl").write_text(write_problem(task_problem(spec)))
    for folder, problem_file in ((house, house / task["problem"]), (sgplan, sgplan / "problem.pddl")):
        out = folder / "pruned.pddl"
        assert main(["prune", str(folder / "domain.pddl"), str(problem_file), "--out", str(out)]) == 0
        same_reading(folder / "domain.pddl", out)
