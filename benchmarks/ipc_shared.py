"""Issue 11's targets on the eight IPC problems of tests/data/ipc/ and PDDLGym's derived ones.

For each problem, as whole processes: ``sgkit check`` (parse and ground; its grounding time)
and ``sgkit plan --timeout 60 --json --search S`` for each search S asked for (by default
``lama``, LAMA-first's search and the default planner, and ``lazy-gbfs``, lazy greedy search
with h_FF and preferred operators, the default before it). Every plan is replayed by :mod:`sgkit.validate` and, when its
reader can read the domain (it has no ``:derived``), by unified-planning's validator.
Writes ``benchmarks/ipc_shared.md``:

    .venv/bin/python benchmarks/ipc_shared.py [--timeout 60] [--searches lama,lazy-gbfs]
        [--out benchmarks/ipc_shared.md]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
import warnings
from datetime import datetime, timezone
from pathlib import Path

from sgkit.bench.runner import load_average, machine
from sgkit.pddl import load, write_domain
from sgkit.validate import validate_plan

ROOT = Path(__file__).resolve().parent.parent
IPC = ROOT / "tests" / "data" / "ipc"
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
SGKIT = [sys.executable, "-m", "sgkit.cli"]


def problems() -> list[tuple[str, Path, Path]]:
    cases = []
    for folder in sorted(p for p in IPC.iterdir() if p.is_dir()):
        problem = next(p for p in sorted(folder.glob("*.pddl")) if p.name != "domain.pddl")
        cases.append((folder.name, folder / "domain.pddl", problem))
    for name, problem in (("derivedblocks", "problem0.pddl"), ("fridge", "problem1.pddl"),
                          ("fridge", "problem9.pddl")):
        cases.append((f"pddlgym {name}", PDDLGYM / f"{name}.pddl", PDDLGYM / name / problem))
    return cases


def run(command: list[str], limit: float) -> tuple[int | None, str, float]:
    start = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return None, "", time.perf_counter() - start
    return done.returncode, done.stdout, time.perf_counter() - start


def unified_planning_verdict(domain: Path, problem: Path, plan: list[str]) -> str:
    """unified-planning's verdict on the plan, reading the domain as sgkit writes it: its
    reader misreads a declaration with a repeated name (logistics00's ``(in ?obj ?obj)``),
    which sgkit writes with distinct names."""
    from unified_planning.engines import SequentialPlanValidator
    from unified_planning.engines.results import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import get_environment

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False
    reader = PDDLReader(env)
    with tempfile.TemporaryDirectory() as folder, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        written = Path(folder) / "domain.pddl"
        written.write_text(write_domain(load(domain, problem)[0]))
        parsed = reader.parse_problem(str(written), str(problem))
        validator = SequentialPlanValidator(environment=env)
        validator.skip_checks = True
        result = validator.validate(parsed, reader.parse_plan_string(parsed, "\n".join(plan)))
    return "valid" if result.status == ValidationResultStatus.VALID else "INVALID"


def measure(name: str, domain: Path, problem: Path, timeout: float,
            searches: list[str]) -> dict:
    row = {"problem": f"{name} ({problem.name})"}
    code, out, wall = run([*SGKIT, "check", str(domain), str(problem), "--json",
                           "--timeout", str(timeout)], timeout + 30)
    check = json.loads(out) if out else {}
    row["check"] = ("refused" if code == 2 else check.get("limit") or
                    f"{check.get('ground_operators')} ops, {check.get('axioms')} axioms")
    row["grounding (s)"] = check.get("grounding_time", "")
    row["check wall (s)"] = round(wall, 2)
    for search in searches:
        code, out, wall = run([*SGKIT, "plan", str(domain), str(problem), "--json",
                               "--search", search, "--timeout", str(timeout)], timeout + 30)
        result = json.loads(out) if out else {}
        solved = result.get("solved")
        row[f"{search}: plan wall (s)"] = round(wall, 2)
        row[f"{search}: solved"] = "yes" if solved else (result.get("reason") or
                                                         ("refused" if code == 2 else "killed"))
        row[f"{search}: length"] = result.get("length", "") if solved else ""
        row[f"{search}: sgkit validate"] = row[f"{search}: unified-planning"] = ""
        if solved:
            parsed_domain, parsed_problem = load(domain, problem)
            row[f"{search}: sgkit validate"] = (
                "valid" if validate_plan(parsed_domain, parsed_problem, result["plan"]).valid
                else "INVALID")
            row[f"{search}: unified-planning"] = (
                "cannot read :derived" if parsed_domain.derived else
                unified_planning_verdict(domain, problem, result["plan"]))
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--searches", default="lama,lazy-gbfs",
                        help="comma-separated sgkit searches to plan with (default: lama, "
                             "the default search, and lazy-gbfs)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "ipc_shared.md")
    args = parser.parse_args()
    searches = args.searches.split(",")
    load_before = load_average()
    rows = []
    for name, domain, problem in problems():
        rows.append(measure(name, domain, problem, args.timeout, searches))
        print(rows[-1], flush=True)
    columns = list(rows[0])
    lines = [
        "# IPC problems of tests/data/ipc and PDDLGym's derived-predicate domains",
        "",
        f"`python benchmarks/ipc_shared.py --timeout {args.timeout:g} --searches "
        f"{args.searches}`, "
        f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {machine()}, load average "
        f"{load_before} before and {load_average()} after (a shared machine: wall times "
        "include waiting for a core).",
        "",
        "| " + " | ".join(columns) + " |",
        "|" + "---|" * len(columns),
        *("| " + " | ".join(str(row[c]) for c in columns) + " |" for row in rows),
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
