"""sgkit against Fast Downward lama-first on IPC domains in general (issue 11's target).

Issue 11 asks that sgkit solve as many IPC problems as Fast Downward's lama-first within 60 s.
The public IPC collection is not on this machine, but PDDLGym's PDDL files are, and most of
its domains are IPC domains or classic ones written the IPC way (blocks, depot, elevator
(miconic), ferry, grid, gripper, hanoi, hiking, logistics, sokoban, spanner, tsp,
visitall). This script takes, from each, the problems the issue's own measurement took:
the first four and one from the middle of its test split (its train split when it has no test
split), plus the eight problems of ``tests/data/ipc``. Every planner runs as a whole process
under the same wall-clock and memory limits (:func:`sgkit.bench.runner.ask`), and every plan
is replayed by :mod:`sgkit.validate` on the files the planner read: an invalid plan counts as
unsolved and is reported.

    .venv/bin/python benchmarks/ipc_general.py [--timeout 60] [--planners sgkit,sgkit-lama,fd-lama-first]

writes ``benchmarks/ipc_general.md`` (a per-domain table and the totals) and
``benchmarks/results/ipc_general.csv`` (one line per run).
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import sys
import tempfile
from collections import defaultdict
from datetime import datetime, timezone
from pathlib import Path

from sgkit.bench.planners import Planner, Sgkit, planners
from sgkit.bench.runner import ask, load_average, machine
from sgkit.errors import PDDLError
from sgkit.pddl import load, write_domain, write_problem
from sgkit.validate import parse_plan, validate_plan

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
IPC = ROOT / "tests" / "data" / "ipc"
# PDDLGym's domains of IPC (or classic IPC-style) origin; the many* ones are its larger
# generated versions of blocks, ferry, grid, gripper, logistics and miconic.
# (PDDLGym's tireworld is the probabilistic IPC domain, which no classical planner reads.)
PDDLGYM_DOMAINS = ("depot", "elevator", "hanoi", "hiking", "manyblockssmallpiles", "manyferry",
                   "manygrid", "manygripper", "manylogistics", "manymiconic", "sokoban",
                   "spannerlearning", "tsp", "visit_all")
SGKIT_PLANNERS = {"sgkit": Sgkit("sgkit",
                                "sgkit: lazy greedy best-first, h_FF (--search lazy-gbfs)"),
                  "sgkit-lama": Sgkit("sgkit-lama", "sgkit: LAMA-first's search", search="lama")}
MEMORY_MB = 4096
FIELDS = ["domain", "problem", "planner", "reason", "valid", "solved", "wall", "length"]


def commit() -> str:
    """The sgkit commit measured (with ``+`` if the work tree has changes)."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True,
                              text=True).stdout.strip()
    changed = "+" if git("status", "--porcelain", "sgkit") else ""
    return (git("rev-parse", "--short", "HEAD") or "unknown") + changed


def shown(path: Path) -> str:
    """A path as a report names it: relative to the repository when inside it."""
    return str(path.resolve().relative_to(ROOT)) if path.resolve().is_relative_to(ROOT) else str(path)


def natural_key(path: Path) -> list:
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name)]


def sample(problems: list[Path]) -> list[Path]:
    """The first four problems and one from the middle of the others, as the issue's
    measurement took (the middle of them all would be one of the first four below 8)."""
    rest = problems[4:]
    return problems[:4] + ([rest[len(rest) // 2]] if rest else [])


def cases() -> list[tuple[str, Path, Path]]:
    """(domain name, domain file, problem file) for every problem measured."""
    found = []
    for name in PDDLGYM_DOMAINS:
        folder = PDDLGYM / f"{name}_test"
        if not folder.is_dir():
            folder = PDDLGYM / name
        problems = sorted(folder.glob("*.pddl"), key=natural_key)
        found += [(name, PDDLGYM / f"{name}.pddl", problem) for problem in sample(problems)]
    for folder in sorted(p for p in IPC.iterdir() if p.is_dir()):
        problems = sorted((p for p in folder.glob("*.pddl") if p.name != "domain.pddl"),
                          key=natural_key)
        found += [(folder.name, folder / "domain.pddl", problem) for problem in problems]
    return found


def plain_files(domain: Path, problem: Path, folder: Path) -> tuple[Path, Path]:
    """The two files every planner reads: PDDLGym's action predicates removed (by
    :func:`sgkit.pddl.load`) and written back as plain PDDL."""
    parsed_domain, parsed_problem = load(domain, problem)
    domain_out, problem_out = folder / "domain.pddl", folder / "problem.pddl"
    domain_out.write_text(write_domain(parsed_domain))
    problem_out.write_text(write_problem(parsed_problem))
    return domain_out, problem_out


def read_rows(path: Path) -> list[dict]:
    """The runs of an earlier (perhaps interrupted) run's CSV, typed as :func:`measure`'s."""
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    for row in rows:
        row["solved"] = row["solved"] == "True"
        row["wall"] = float(row["wall"])
    return rows


def measure(planner: Planner, domain: Path, problem: Path, timeout: float) -> dict:
    with tempfile.TemporaryDirectory(prefix="sgkit-ipc-") as name:
        folder = Path(name)
        try:
            domain_file, problem_file = plain_files(domain, problem, folder)
        except PDDLError as error:           # a file sgkit cannot read: no planner is asked
            return {"planner": planner.name, "reason": "unreadable", "valid": str(error),
                    "solved": False, "wall": 0.0, "length": ""}
        answer, wall = ask(planner, domain_file, problem_file, folder, timeout, MEMORY_MB)
        verdict, steps = "", []
        if answer.reason == "solved":
            steps = parse_plan(answer.plan, f"{planner.name}'s plan")
            parsed = load(domain_file, problem_file)
            verdict = "valid" if validate_plan(*parsed, steps).valid else "INVALID"
    solved = answer.reason == "solved" and verdict == "valid"
    return {"planner": planner.name, "reason": answer.reason, "valid": verdict,
            "solved": solved, "wall": round(wall, 3), "length": len(steps) if solved else ""}


def table(rows: list[dict], names: list[str]) -> list[str]:
    by_domain: dict[str, dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        by_domain[row["domain"]][row["planner"]].append(row)
    lines = ["| domain | problems | " + " | ".join(f"{n} solved" for n in names) + " | "
             + " | ".join(f"{n} mean wall (s), solved" for n in names) + " |",
             "|---|---|" + "---|" * (2 * len(names))]
    totals = defaultdict(int)
    for domain, runs in by_domain.items():
        count = len(runs[names[0]])
        solved = {n: [r for r in runs[n] if r["solved"]] for n in names}
        for n in names:
            totals[n] += len(solved[n])
        means = [f"{sum(r['wall'] for r in solved[n]) / len(solved[n]):.2f}" if solved[n] else "–"
                 for n in names]
        lines.append(f"| {domain} | {count} | "
                     + " | ".join(str(len(solved[n])) for n in names) + " | "
                     + " | ".join(means) + " |")
    problems = len({(r["domain"], r["problem"]) for r in rows})
    lines.append(f"| **all** | {problems} | "
                 + " | ".join(f"**{totals[n]}**" for n in names) + " |" + " |" * len(names))
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--planners", default="sgkit,sgkit-lama,fd-lama-first",
                        help=f"comma-separated, among {', '.join(SGKIT_PLANNERS)} and "
                             "the harness's planners (fd-lama-first, fd-classic, ...)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "ipc_general.md")
    parser.add_argument("--csv", type=Path,
                        default=ROOT / "benchmarks" / "results" / "ipc_general.csv")
    parser.add_argument("--resume", action="store_true",
                        help="keep the runs already in --csv and measure only the others")
    args = parser.parse_args()
    names = args.planners.split(",")
    try:
        chosen = [SGKIT_PLANNERS.get(n) or planners([n])[0] for n in names]
    except ValueError as error:
        parser.error(str(error))
    if not PDDLGYM.is_dir():
        parser.error(f"{PDDLGYM} is missing: run `python scripts/fetch_test_data.py`")
    started, load_before, measured = datetime.now(timezone.utc), load_average(), commit()
    done = {} if not args.resume else {
        (row["domain"], row["problem"], row["planner"]): row for row in read_rows(args.csv)}
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with args.csv.open("a" if args.resume else "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=FIELDS)
        if not done:
            writer.writeheader()
        for domain_name, domain, problem in cases():
            for planner in chosen:
                key = (domain_name, problem.name, planner.name)
                if key in done:
                    rows.append(done[key])
                    continue
                row = {"domain": domain_name, "problem": problem.name,
                       **measure(planner, domain, problem, args.timeout)}
                rows.append(row)
                writer.writerow(row)
                handle.flush()              # a run measured is a run kept, whatever follows
                print(f"{domain_name:22} {problem.name:28} {planner.name:14} {row['reason']:8} "
                      f"{row['valid']:7} {row['wall']:7.2f} s", flush=True)
    invalid = [r for r in rows if r["valid"] == "INVALID"]
    command = f"python benchmarks/ipc_general.py --timeout {args.timeout:g} --planners {args.planners}"
    lines = ["# IPC domains in general: sgkit and Fast Downward lama-first", "",
             f"`{command}` on sgkit {measured}, {started:%Y-%m-%d %H:%M} UTC, {machine()}, load average "
             f"{load_before} before and {load_average()} after. Whole processes, "
             f"{args.timeout:g} s and {MEMORY_MB} MB each, one at a time; every plan replayed "
             "by sgkit's validator (a plan it refuses counts as unsolved).", "",
             "Problems: the first four and one middle problem of the test split of each of "
             "PDDLGym's IPC-origin domains, and the eight problems of `tests/data/ipc`.", "",
             *table(rows, names), "",
             f"Invalid plans: {len(invalid)}" + (": " + ", ".join(
                 f"{r['planner']} on {r['domain']} {r['problem']}" for r in invalid)
                 if invalid else "."),
             "", f"One line per run: `{shown(args.csv)}`."]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
