"""The loop-based h_max, h_add and h_FF against the numpy version they replaced (issue 12).

Issue 12 replaced the numpy layer sweep of ``sgkit/heuristics/relaxation.py`` by
Dijkstra-style loops (:mod:`sgkit.heuristics.propagation`, plain Python or compiled by
numba), and asked that values and plans not change where the definitions agree. This script
checks that on thousands of states: it loads the numpy version from the git history (commit
``BEFORE``), walks random paths from the initial state of tasks from several domains
(Blocks, gripper, logistics, PDDLGym domains with conditional effects and disjunctive
goals, SGPlan kitchens, the IPC problems of ``tests/data/ipc`` including those with derived
predicates, Taskography buildings), and compares on every state h_max, h_add, h_FF, the
relaxed plan and the preferred operators, in the tier ``--tier`` names; then it compares
the plans lazy greedy search with preferred operators finds with each h_FF. It prints a
Markdown table, and exits 1 if anything differs.

Run: ``python benchmarks/relaxation_equivalence.py [--walks N] [--steps N] [--tier
plain|compiled] [--only PREFIXES] [--nodes N]`` (from a checkout with its git history).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import random
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from functools import partial
from datetime import datetime, timezone
from pathlib import Path

from sgkit.bench.runner import machine
from sgkit.domains import blocks, pddlgym
from sgkit.pddl import load
from sgkit.domains.sgplan import sgplan_domain
from sgkit.domains.sgplan.generate import make_spec, task_problem
from sgkit.grounding import Task, ground
from sgkit.heuristics import relaxation
from sgkit.search import Budget, search

ROOT = Path(__file__).resolve().parent.parent
BEFORE = "22d33e1"            # the last commit with the numpy version (with axioms)
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
PDDLGYM_TASKS = (             # (domain, problem folder, how many problems)
    ("gripper", "gripper", 3), ("gripper", "gripper_test", 2),
    ("manylogistics", "manylogistics", 3), ("manylogistics", "manylogistics_test", 1),
    ("quantifiedblocks", "quantifiedblocks", 2),
    ("equalityblocks", "equalityblocks", 2),                  # disjunctive goals
    ("hiking", "hiking", 2), ("travel", "travel", 2),         # dead ends, negative pre
    ("ferry", "ferry", 2), ("elevator", "elevator", 2), ("depot", "depot", 2),
    ("doors", "doors", 2), ("sokoban", "sokoban", 2),
)
SGPLAN_CODES = ("PClP", "P2P", "PHeP", "PCoP", "SaP")    # the SGPlan domain's conditional effects
IPC = ROOT / "tests" / "data" / "ipc"                     # incl. derived predicates
TASKOGRAPHY = ROOT / "data" / "taskography"
TASKOGRAPHY_TASKS = (("taskographyv2tiny10", 2), ("taskographyv3tiny10bagslots10", 1))


def header(script: str, argv: list[str] | None) -> str:
    """The first lines of a report: the command that wrote it, when, where, at what load."""
    command = " ".join(["python", f"benchmarks/{script}", *(sys.argv[1:] if argv is None
                                                             else argv)])
    return (f"Written by `{command}` on {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, "
            f"{machine()}; load average (1, 5, 15 min) "
            f"{[round(x, 2) for x in os.getloadavg()]} at the start.\n")


def numpy_version() -> object:
    """``sgkit.heuristics.relaxation`` as of commit ``BEFORE``, loaded under another name."""
    text = subprocess.run(["git", "-C", str(ROOT), "show",
                           f"{BEFORE}:sgkit/heuristics/relaxation.py"],
                          capture_output=True, text=True, check=True).stdout
    path = Path(tempfile.mkdtemp()) / "numpy_relaxation.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("sgkit.heuristics.numpy_relaxation", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def tasks() -> Iterator[tuple[str, Callable[[], Task]]]:
    """The tasks compared, by name, each grounded when asked (one at a time: a large
    logistics task takes memory)."""
    for n, seed in ((8, 0), (20, 1), (50, 2), (100, 0)):
        yield f"blocks-{n}-{seed}", partial(ground, blocks.blocks_domain(),
                                            blocks.generate(n, 20, seed))
    for stem, folder, count in PDDLGYM_TASKS:
        for file in pddlgym.problem_files(PDDLGYM / folder)[:count]:
            yield f"{folder}/{file.stem}", partial(
                lambda stem, file: ground(*load(PDDLGYM / f"{stem}.pddl", file)),
                stem, file)
    for code in SGPLAN_CODES:
        spec = make_spec(seed=0, split="train", code=code, index=0)
        yield f"sgplan/{code}", partial(lambda spec: ground(sgplan_domain(), task_problem(spec)),
                                        spec)
    for folder in sorted(path for path in IPC.iterdir() if path.is_dir()):
        problem = next(p for p in sorted(folder.glob("*.pddl")) if p.name != "domain.pddl")
        yield f"ipc/{folder.name}", partial(lambda d, p: ground(*load(d, p)),
                                            folder / "domain.pddl", problem)
    for name, count in TASKOGRAPHY_TASKS:
        for file in pddlgym.problem_files(TASKOGRAPHY / name / "train")[:count]:
            yield f"{name}/{file.stem}", partial(lambda d, p: ground(*load(d, p)),
                                                 TASKOGRAPHY / name / "domain.pddl", file)


def walk_states(task: Task, walks: int, steps: int, seed: int) -> list[frozenset]:
    """The states of ``walks`` random walks of up to ``steps`` steps from the start."""
    rng = random.Random(seed)
    states = {task.init}
    for _ in range(walks):
        state = task.init
        for _ in range(steps):
            successors = [child for _, child in task.successors(state)]
            if not successors:
                break
            state = rng.choice(successors)
            states.add(state)
    return sorted(states, key=sorted)


def new_heuristic(kind: type, task: Task, tier: str) -> relaxation.Relaxation:
    """A heuristic of ``kind`` in ``tier`` ("plain" or "compiled"; plain stays plain when
    ``relaxation.JIT`` is "0")."""
    heuristic = kind(task)
    if tier == "compiled":
        heuristic.propagation.compile()
    return heuristic


def compare(name: str, task: Task, old: object, walks: int, steps: int,
            tier: str, nodes: int) -> dict[str, object]:
    states = walk_states(task, walks, steps, seed=0)
    pairs = [(old.HMax(task), new_heuristic(relaxation.HMax, task, tier)),
             (old.HAdd(task), new_heuristic(relaxation.HAdd, task, tier))]
    old_ff, new_ff = old.HFF(task), new_heuristic(relaxation.HFF, task, tier)
    differ = {"h_max": 0, "h_add": 0, "h_FF": 0, "relaxed plan": 0, "preferred": 0}
    for state in states:
        for key, (a, b) in zip(("h_max", "h_add"), pairs):
            differ[key] += a(state) != b(state)
        (old_value, old_preferred), (new_value, new_preferred) = (old_ff.evaluate(state),
                                                                  new_ff.evaluate(state))
        differ["h_FF"] += old_value != new_value
        differ["preferred"] += old_preferred != new_preferred
        differ["relaxed plan"] += old_ff.relaxed_plan(state) != new_ff.relaxed_plan(state)
    # A node limit, not a time limit: both searches must stop at the same point.
    plans = [search(task, "lazy-gbfs", h, Budget(node_limit=nodes)) for h in (old_ff, new_ff)]
    same_plan = ([op.name for op in plans[0].plan] == [op.name for op in plans[1].plan]
                 and plans[0].expanded == plans[1].expanded)
    return {"task": name, "operators": len(task.operators), "axioms": len(task.axioms),
            "conditional": sum(bool(op.conditional) for op in task.operators),
            "states": len(states), **differ,
            "lazy-gbfs": f"{'same' if same_plan else 'DIFFERENT'} ({plans[1].reason}, "
                         f"{plans[1].expanded} expanded)"}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--walks", type=int, default=10, help="random walks per task")
    parser.add_argument("--steps", type=int, default=30, help="steps per walk")
    parser.add_argument("--only", default=None,
                        help="comma-separated name prefixes of the tasks to compare "
                             "(default: all), e.g. blocks,sgplan")
    parser.add_argument("--nodes", type=int, default=5000,
                        help="the node limit of the compared lazy-gbfs searches")
    parser.add_argument("--tier", choices=("plain", "compiled"), default="compiled",
                        help="the loops' tier compared with the numpy version")
    args = parser.parse_args(argv)
    relaxation.JIT = "0" if args.tier == "plain" else ""    # plain: never compile
    print(header("relaxation_equivalence.py", argv))
    old = numpy_version()
    rows = []
    prefixes = tuple(args.only.split(",")) if args.only else ("",)
    for name, task in tasks():
        if name.startswith(prefixes):
            rows.append(compare(name, task(), old, args.walks, args.steps, args.tier,
                                args.nodes))
            print(rows[-1], file=sys.stderr)
    columns = list(rows[0])
    print("| " + " | ".join(columns) + " |\n|" + "---|" * len(columns))
    for row in rows:
        print("| " + " | ".join(str(row[c]) for c in columns) + " |")
    total = sum(row["states"] for row in rows)
    differences = sum(row[k] for row in rows
                      for k in ("h_max", "h_add", "h_FF", "relaxed plan", "preferred"))
    plans_differ = sum("DIFFERENT" in row["lazy-gbfs"] for row in rows)
    print(f"\n{args.tier} tier: {total} states of {len(rows)} tasks: "
          f"{differences} differences; "
          f"{plans_differ} tasks where lazy-gbfs differs.")
    return 1 if differences or plans_differ else 0


if __name__ == "__main__":
    sys.exit(main())
