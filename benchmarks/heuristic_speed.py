"""h_FF evaluations per CPU second: the numpy sweep against the loops in both tiers (issue 12).

``planner_speed.py`` times whole processes by the wall clock, which a busy machine
inflates; this script isolates the heuristic. On the states of random walks from the
initial state of a few tasks (make demo's 12-block problem, Blocks 100, gripper,
logistics-large and a Taskography building), it calls ``HFF.evaluate`` (the value and the
preferred operators, what lazy greedy search asks for) of the numpy version (loaded from
the git history, as in ``relaxation_equivalence.py``) and of the loops of
``sgkit.heuristics.propagation`` in each tier: plain Python on lists, and compiled by numba
on arrays (warmed up first: compiled, or loaded from numba's cache). Each rate is the
evaluations done divided by the process CPU time they took, over at least ``--repeat``
passes over the states or ``--seconds`` of CPU, whichever comes first after one pass.
Prints a Markdown table.

Run: ``python benchmarks/heuristic_speed.py [--walks N] [--steps N] [--repeat N]
[--seconds S]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from relaxation_equivalence import (PDDLGYM, TASKOGRAPHY, header, numpy_version,  # noqa: E402
                                    walk_states)
from sgkit.domains import blocks  # noqa: E402
from sgkit.pddl import load  # noqa: E402
from sgkit.grounding import Task, ground  # noqa: E402
from sgkit.heuristics import relaxation  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def tasks() -> list[tuple[str, str, Task]]:
    """(group, problem, task): make demo's problem and the groups issue 12 names."""
    found = [("blocks-12 (make demo)", "demo", ground(*load(
        ROOT / "sgkit" / "data" / "blocks" / "domain.pddl",
        ROOT / "sgkit" / "data" / "blocks" / "demo.pddl")))]
    found += [("blocks-100", f"blocks-100-{seed}",
               ground(blocks.blocks_domain(), blocks.generate(100, 20, seed))) for seed in (0, 1)]
    for group, stem, folder, name in (("gripper", "gripper", "gripper_test", "prob10"),
                                      ("logistics-large", "manylogistics",
                                       "manylogistics_test", "problem40")):
        problem = PDDLGYM / folder / f"{name}.pddl"
        found.append((group, name, ground(*load(PDDLGYM / f"{stem}.pddl", problem))))
    building = TASKOGRAPHY / "taskographyv2tiny10"
    found.append(("taskography v2tiny10", "problem0", ground(*load(
        building / "domain.pddl", building / "train" / "problem0.pddl"))))
    return found


def rate(heuristic: object, states: list[frozenset], repeat: int, seconds: float) -> float:
    """Evaluations per CPU second of ``heuristic.evaluate`` over ``states``."""
    heuristic.evaluate(states[0])
    start, done = time.process_time(), 0
    for _ in range(repeat):
        for state in states:
            heuristic.evaluate(state)
        done += len(states)
        if time.process_time() - start > seconds:
            break
    return done / (time.process_time() - start)


def loops(task: Task, tier: str) -> relaxation.HFF:
    """The loops' h_FF held in one tier ("plain" or "compiled")."""
    relaxation.JIT = "0" if tier == "plain" else "1"
    return relaxation.HFF(task)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--walks", type=int, default=5, help="random walks per task")
    parser.add_argument("--steps", type=int, default=20, help="steps per walk")
    parser.add_argument("--repeat", type=int, default=3, help="most passes over the states")
    parser.add_argument("--seconds", type=float, default=10.0,
                        help="CPU seconds after which no further pass starts")
    args = parser.parse_args(argv)
    old = numpy_version()
    print(header("heuristic_speed.py", argv))
    print("| group | problem | operators | states | numpy sweep evaluations/s | "
          "plain Python loops | compiled loops | plain / numpy | compiled / numpy |\n"
          "|---|---|---|---|---|---|---|---|---|")
    for group, name, task in tasks():
        states = walk_states(task, args.walks, args.steps, seed=0)
        numpy_rate = rate(old.HFF(task), states, args.repeat, args.seconds)
        plain, compiled = (rate(loops(task, tier), states, args.repeat, args.seconds)
                           for tier in ("plain", "compiled"))
        print(f"| {group} | {name} | {len(task.operators)} | {len(states)} | "
              f"{numpy_rate:.0f} | {plain:.0f} | {compiled:.0f} | "
              f"{plain / numpy_rate:.2f}x | {compiled / numpy_rate:.1f}x |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
