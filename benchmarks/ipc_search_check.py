"""Are sgkit's search timeouts on IPC visitall, barman and elevators a defect? (issue 11)

Issue 11 saw sgkit's default planner time out on visitall (5/5), barman (4/5) and
elevators (3/5), where Fast Downward's lama-first solves them in seconds, and asked whether
a wrong heuristic value or lost preferred operators was to blame. This script checks both
on the problems in ``--ipc DIR`` (default ``../shared/ipc``; layout ``<domain>/domain.pddl``
and one problem file), on states of random walks from the initial state:

* **Heuristic values against an independent implementation.** pyperplan's h_max, h_add and
  h_FF (Dijkstra-style propagation, written independently of sgkit) on the same states. It
  knows no action costs, so both run on the unit-cost task (costs stripped from the PDDL
  text for pyperplan, :func:`sgkit.search.lama.unit_cost` for sgkit). h_max and h_add are
  unique values and must agree exactly; h_FF depends on how ties between best supporters
  are broken, so it is compared as a rate of equal values, the largest difference and the
  mean difference (a supporter choice worse than pyperplan's would show as a positive one).
* **Preferred operators are not lost.** Every helpful action of sgkit's h_FF must be
  applicable and in its relaxed plan, every state with a finite h_FF above 0 must have at
  least one, and the relaxed plan, applied to the state ignoring deletes, must reach the
  goal.

Then it runs sgkit's ``lazy-gbfs`` (lazy greedy best-first with h_FF and preferred
operators) and ``lama`` on each problem with a node limit (``--node-limit``), and Fast
Downward's two configurations of the speed report (lazy greedy h_FF, lama-first):
expansions do not depend on how loaded the machine is, so this says which search needs
less work where the timeouts were, whatever the speed of one expansion.

Run ``python benchmarks/ipc_search_check.py``; it prints the two tables (``--markdown
FILE`` also writes them there).
"""

from __future__ import annotations

import argparse
import logging
import random
import re
import sys
import tempfile
from pathlib import Path

from pyperplan.heuristics.relaxation import hAddHeuristic, hFFHeuristic, hMaxHeuristic
from pyperplan.planner import _ground, _parse
from pyperplan.search.searchspace import make_root_node

from sgkit.bench.planners import last_number
from sgkit.bench.runner import ask
from sgkit.bench.speed import SPEED_PLANNERS
from sgkit.pddl import load
from sgkit.grounding import ground
from sgkit.heuristics.relaxation import HAdd, HFF, HMax, relaxed_effect
from sgkit.search import Budget, search
from sgkit.search.lama import unit_cost

ROOT = Path(__file__).resolve().parent.parent
FD_CONFIGS = ("fd-ff", "fd-lama-first")
DOMAINS = ("visitall-sat11-strips", "barman-sat11-strips", "elevators-sat08-strips")
COSTS = re.compile(r"\((?:increase|=|:functions|:metric)(?=[\s(])")


def without_costs(text: str) -> str:
    """PDDL text with action costs removed (pyperplan reads no numeric expressions)."""
    text = text.replace(":action-costs", "")
    while match := COSTS.search(text):
        depth, end = 0, match.start()
        for end in range(match.start(), len(text)):
            depth += {"(": 1, ")": -1}.get(text[end], 0)
            if depth == 0:
                break
        text = text[:match.start()] + text[end + 1:]
    return text


def pyperplan_heuristics(domain: Path, problem: Path):
    """pyperplan's task and its h_max, h_add, h_FF, on the cost-free PDDL text."""
    with tempfile.TemporaryDirectory() as folder:
        files = []
        for source in (domain, problem):
            files.append(Path(folder) / source.name)
            files[-1].write_text(without_costs(source.read_text()))
        task = _ground(_parse(*files))
    return task, {"max": hMaxHeuristic(task), "add": hAddHeuristic(task),
                  "ff": hFFHeuristic(task)}


def visited_states(task, count: int, seed: int) -> list[frozenset[int]]:
    """States on random walks from the initial state (restarting at dead ends)."""
    rng, states, state = random.Random(seed), [], task.init
    while len(states) < count:
        states.append(state)
        options = list(task.applicable(state))
        state = rng.choice(options).apply(state) if options else task.init
    return states


def relaxed_plan_reaches_goal(task, plan, state) -> bool:
    facts = set(state)
    for op in plan:
        if not op.pre <= facts:
            return False
        facts |= relaxed_effect(op, facts)
    return task.goal <= facts


def check(domain: Path, problem: Path, count: int, seed: int) -> dict[str, str]:
    task = ground(*load(domain, problem))
    unit, _ = unit_cost(task)
    mine = {"max": HMax(unit), "add": HAdd(unit), "ff": HFF(unit)}
    theirs_task, theirs = pyperplan_heuristics(domain, problem)
    statics = set(theirs_task.initial_state) - set(task.facts)
    equal = {name: 0 for name in mine}
    ff_diff, ff_sum, helpful_bad, no_helpful, plan_bad = 0.0, 0.0, 0, 0, 0
    states = visited_states(task, count, seed)
    for state in states:
        names = frozenset(task.facts[i] for i in state) | statics
        node = make_root_node(names & theirs_task.facts)
        for name, h in mine.items():
            value, other = h(state), theirs[name](node)
            equal[name] += value == other
            if name == "ff" and value != other:
                ff_diff = max(ff_diff, abs(value - other))
                ff_sum += value - other
        value, helpful = mine["ff"].evaluate(state)
        plan = mine["ff"].relaxed_plan(state)
        if value not in (0, float("inf")):
            no_helpful += not helpful
            helpful_bad += any(not op.applicable(state) or op not in plan for op in helpful)
            plan_bad += not relaxed_plan_reaches_goal(task, plan, state)
    n = len(states)
    return {"domain": domain.parent.name, "states": str(n),
            "uses costs": "yes" if task.uses_costs else "no",
            "h_max equal": f"{equal['max']}/{n}", "h_add equal": f"{equal['add']}/{n}",
            "h_FF equal": f"{equal['ff']}/{n}", "h_FF largest difference": f"{ff_diff:g}",
            "h_FF mean (sgkit - pyperplan)": f"{ff_sum / n:+.2f}",
            "states without helpful actions": str(no_helpful),
            "bad helpful actions": str(helpful_bad), "relaxed plans failing": str(plan_bad)}


def fast_downward(domain: Path, problem: Path, config: str, timeout: float
                  ) -> dict[str, str]:
    """One Fast Downward configuration of the speed report (``sgkit.bench.speed``), and
    what it answers."""
    with tempfile.TemporaryDirectory(prefix="downward-") as folder:
        answer, _ = ask(SPEED_PLANNERS[config], domain.resolve(), problem.resolve(),
                        Path(folder), timeout, None)
    solved = answer.reason == "solved"
    plan = answer.plan or ""
    steps = [line for line in plan.splitlines() if line.strip() and not line.startswith(";")]
    return {"domain": domain.parent.name, "search": config,
            "result": answer.reason if answer.reason in ("solved", "timeout") else "failed",
            "expanded": str(answer.expansions if answer.expansions is not None else "–"),
            "plan length": str(len(steps)) if solved else "–",
            "plan cost": str(last_number(r"cost = (\d+)", plan)) if solved else "–"}


def searches(domain: Path, problem: Path, node_limit: int) -> list[dict[str, str]]:
    """lazy-gbfs with h_FF and lama on one problem, within ``node_limit`` expansions."""
    task = ground(*load(domain, problem))
    rows = []
    for strategy in ("lazy-gbfs", "lama"):
        h = HFF(task) if strategy == "lazy-gbfs" else None
        result = search(task, strategy, h, Budget(node_limit=node_limit))
        rows.append({"domain": domain.parent.name, "search": strategy,
                     "result": result.reason, "expanded": str(result.expanded),
                     "plan length": str(result.length) if result.solved else "–",
                     "plan cost": f"{result.cost:g}" if result.solved else "–"})
    return rows


def markdown(rows: list[dict[str, str]]) -> str:
    columns = list(rows[0])
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    return "\n".join(lines + ["| " + " | ".join(row[c] for c in columns) + " |"
                              for row in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ipc", type=Path, default=ROOT.parent / "shared" / "ipc")
    parser.add_argument("--states", type=int, default=300, help="states per domain")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--node-limit", type=int, default=10000)
    parser.add_argument("--markdown", type=Path, default=None)
    parser.add_argument("--fd-timeout", type=float, default=100.0,
                        help="seconds for each Fast Downward run (no node limit there)")
    args = parser.parse_args(argv)
    logging.disable(logging.INFO)                 # pyperplan logs every grounding step
    checks, runs = [], []
    for name in DOMAINS:
        folder = args.ipc / name
        problem = next(p for p in sorted(folder.glob("*.pddl")) if p.name != "domain.pddl")
        checks.append(check(folder / "domain.pddl", problem, args.states, args.seed))
        runs += searches(folder / "domain.pddl", problem, args.node_limit)
        runs += [fast_downward(folder / "domain.pddl", problem, config, args.fd_timeout)
                 for config in FD_CONFIGS]
    command = " ".join(["python", "benchmarks/ipc_search_check.py", *(argv or sys.argv[1:])])
    page = (f"Written by `{command}`.\n\n{markdown(checks)}\n\n"
            f"Searches: sgkit within {args.node_limit} expansions, Fast Downward within "
            f"{args.fd_timeout:g} s:\n\n{markdown(runs)}\n")
    print(page)
    if args.markdown:
        args.markdown.write_text(page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
