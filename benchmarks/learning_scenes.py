"""Learning to plan on scene graphs: PLOI on SGPlan test-unseen tasks and on houses (issue 5).

The thesis trained its object scorers on Blocks only (4.2) and left scene graphs, where most
objects of a room are irrelevant to a task, to future work (5). This experiment carries its
comparison over, with the rule-based pruning of Taskography (SCRUB,
:mod:`sgkit.scenegraph.prune`) as a further row, on two suites:

* **SGPlan test-unseen**: a stratified sample of the thesis's benchmark (3.1.2, Table 2),
  ``--per-type`` tasks of each of the 7 task types, in the floor plans no training task
  uses; 36-140 objects each.
* **Houses**: the building-scale scene graphs of :mod:`sgkit.domains.house` (200-400 items,
  450-600 PDDL objects), in the test houses (unseen floor plans): Taskography's
  Rearrangement(10) (ten items to move, a one-slot hand) and Courier(3, 6) (six items, a
  bag of three).

Rows: the plain planner on the full problem; SCRUB (prune, then plan once); the incremental
planner (thesis 2.4.2a) guided by random scores, by K-NN to the goal objects, and by PLOI's
GNN; PLOI's GNN with the hierarchical planner (rooms first); and the goal agenda
(:func:`sgkit.learning.planners.goal_agenda`: one goal fact at a time, each step planned
on the objects scored for its goal) with PLOI's scores and, as its control, with SCRUB's
rules. Every method uses sgkit's default planner (lazy greedy best-first, h_FF), every plan
found on a reduced problem is validated on the full one, and the time is wall-clock around
scoring and every attempt.

Checkpoints (``--train``, seeded): ``data/models/ploi-house.pt`` learns from the default
train tasks of the training houses (Rearrangement(1, 2, 5), Courier(2, 4), Courier(3, 6)),
``data/models/ploi-sgplan.pt`` from SGPlan train tasks (30 of each type); both use plan labels
(:func:`sgkit.learning.labels.plan_objects`). The house labels are the objects of a plan
found on the SCRUB-pruned problem and checked on the full one: the full problems take the
plain planner up to a minute each, the pruned ones a fraction of a second.

The suites, the training and the methods are :mod:`sgkit.bench.scenes`; this script runs
them and writes the report. Run ``python benchmarks/learning_scenes.py [--train]``;
``--quick`` is a smoke test. It
writes ``benchmarks/learning_scenes.md``, ``benchmarks/figures/learning_scenes-*.png`` and
``benchmarks/results/learning_scenes.csv``.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import time
from datetime import datetime
from functools import partial
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from sgkit.bench import experiments, reports  # noqa: E402
from sgkit.bench.runner import machine  # noqa: E402
from sgkit.bench.scenes import (CONFIG, SGPLAN_TRAIN_PER_TYPE, Scenes, house_suite,  # noqa: E402
                                measure, sgplan_suite, train_checkpoint)
from sgkit.domains import sgplan  # noqa: E402
from sgkit.learning.training import TrainedModel  # noqa: E402
from sgkit.paths import models_dir  # noqa: E402
from sgkit.viz.plots import save_figure  # noqa: E402

NAME = "learning_scenes"
ROOT = Path(__file__).resolve().parent.parent
# Tables of this report: the index's name heads its column, numbers to 3 places.
markdown = partial(reports.markdown, digits=3, corner=None)
CHECKPOINTS = {"house": "ploi-house.pt", "sgplan": "ploi-sgplan.pt"}
LEARNED = ("PLOI", "PLOI hierarchical", "PLOI goal agenda")


# --- the report -----------------------------------------------------------------------------

def tables(rows: pd.DataFrame) -> list[str]:
    """Per suite and task type: the thesis's columns (:func:`experiments.summary`)."""
    parts = []
    for (suite, kind), group in rows.groupby(["suite", "task_type"], sort=False):
        table = experiments.summary(group)
        table.index.name = "method"
        objects = group["objects_total"]
        parts += [f"### {suite}: {kind} ({table['problems'].iloc[0]} tasks, "
                  f"{objects.min()}-{objects.max()} objects)", "", markdown(table), ""]
    return parts


def target(rows: pd.DataFrame) -> str:
    """Issue 5's house target, checked on the Rearrangement rows."""
    tasks = rows[rows["task_type"].str.startswith("Rearrangement")]
    if tasks.empty:
        return "No Rearrangement tasks in this run."
    table = experiments.summary(tasks)
    learned = table.loc[[m for m in LEARNED if m in table.index]]
    best = learned.sort_values(["failure rate", "time mean (s)"]).index[0]
    line = table.loc[best]
    time_of = table["time mean (s)"]
    checks = {
        "solves every task": line["failure rate"] == 0.0,
        "mean time under 1 s": line["time mean (s)"] < 1.0,
        "faster than the plain planner": line["time mean (s)"] < time_of["plain"],
        "faster than SCRUB": line["time mean (s)"] < time_of["SCRUB"],
    }
    verdicts = "; ".join(f"{what}: {'yes' if ok else 'NO'}" for what, ok in checks.items())
    return (f"Best learned planner on {tasks['task_type'].iloc[0]}: **{best}**, "
            f"{int(line['solved'])}/{int(line['problems'])} solved, mean "
            f"{line['time mean (s)']:.3f} s (plain {time_of['plain']:.3f} s, SCRUB "
            f"{time_of['SCRUB']:.3f} s). {verdicts}.")


def sgplan_paragraph(rows: pd.DataFrame) -> str:
    """What the SGPlan rows say, in this run's numbers."""
    rooms = rows[rows["suite"] == "SGPlan test-unseen"]
    if rooms.empty:
        return ""
    table = experiments.summary(rooms)
    time_of = table["time mean (s)"]
    attempts = rooms[rooms["method"] == "PLOI"]["iterations"].mean()
    return (
        "An SGPlan goal is existential (\"some cloth in some garbage can\"): its atoms name "
        "variables, not objects, so the object graph (`sgkit.learning.graphs`) gives each "
        "goal variable a node of its own, joined to the objects that could stand for it; "
        "without them the GNN would see no goal at all. Over all SGPlan tasks here, PLOI "
        f"takes {time_of['PLOI']:.3f} s per task in {attempts:.1f} attempts, keeping "
        f"{table.loc['PLOI', 'objects used']:.1f} of {rooms['objects_total'].mean():.1f} "
        f"objects; the plain planner {time_of['plain']:.3f} s, K-NN {time_of['K-NN']:.3f} s, "
        f"SCRUB {time_of['SCRUB']:.3f} s with {table.loc['SCRUB', 'objects used']:.1f} "
        "objects. A single room is small and SCRUB's rules, which read the goal's quantified "
        "types, keep nearly exactly what a plan needs there. An existential goal has no "
        "agenda, so there the goal agenda rows are the incremental planner.")


def agenda_line(rows: pd.DataFrame) -> str:
    """The goal agenda with learned scores against the same agenda with SCRUB's rules."""
    lines = []
    for kind, group in rows.groupby("task_type", sort=False):
        table = experiments.summary(group)
        if {"PLOI goal agenda", "SCRUB goal agenda"} <= set(table.index):
            ploi, scrub = (table.loc[m] for m in ("PLOI goal agenda", "SCRUB goal agenda"))
            inference = group[group["method"] == "PLOI goal agenda"]["inference_s"].mean()
            lines.append(f"- {kind}: goal agenda with PLOI {ploi['time mean (s)']:.3f} s "
                         f"(of which inference {inference:.3f} s), with SCRUB's rules "
                         f"{scrub['time mean (s)']:.3f} s; solved {int(ploi['solved'])} and "
                         f"{int(scrub['solved'])} of {int(ploi['problems'])}.")
    return "\n".join(lines)


def times_figure(rows: pd.DataFrame, path: Path) -> None:
    """Mean time per method, one panel per suite and task type, log scale."""
    groups = list(rows.groupby(["suite", "task_type"], sort=False))
    columns = min(3, len(groups))
    lines = -(-len(groups) // columns)
    figure, axes = plt.subplots(lines, columns, figsize=(4.2 * columns, 3.8 * lines),
                                squeeze=False)
    for axis in axes.flat[len(groups):]:
        axis.set_visible(False)
    for axis, ((suite, kind), group) in zip(axes.flat, groups):
        table = experiments.summary(group)
        colours = ["tab:green" if m in LEARNED else "tab:grey" for m in table.index]
        axis.bar(table.index, table["time mean (s)"], yerr=table["time std (s)"],
                 color=colours, capsize=3)
        axis.set_yscale("log")
        axis.set_title(f"{suite}\n{kind}", fontsize=9)
        axis.set_ylabel("time per task (s)")
        axis.tick_params(axis="x", rotation=60, labelsize=8)
    save_figure(figure, path, dpi=110)


def objects_figure(rows: pd.DataFrame, path: Path) -> None:
    """Objects kept against time, one point per method and task: what pruning buys."""
    figure, axis = plt.subplots(figsize=(6, 4))
    for method, group in rows.groupby("method", sort=False):
        axis.scatter(group["objects_used"], group["time_s"], label=method, s=18, alpha=0.8)
    axis.set_xscale("log")
    axis.set_yscale("log")
    axis.set_xlabel("objects in the last problem planned on")
    axis.set_ylabel("time (s)")
    axis.legend(fontsize=7)
    save_figure(figure, path, dpi=110)


def report(args: argparse.Namespace, rows: pd.DataFrame, training: list[dict],
           loads: tuple[tuple[float, ...], tuple[float, ...]], seconds: float) -> str:
    command = " ".join(shlex.quote(a) for a in [Path(sys.argv[0]).name, *sys.argv[1:]])
    start, end = loads
    parts = [
        "# Learning to plan on scene graphs: SGPlan test-unseen and houses",
        "",
        f"Command: `python benchmarks/{command}`  ",
        f"Date: {datetime.now().isoformat(timespec='seconds')}; machine: {machine()}; "
        "load average "
        f"{start[0]:.2f} {start[1]:.2f} {start[2]:.2f} at start, "
        f"{end[0]:.2f} {end[1]:.2f} {end[2]:.2f} at end; measuring took {seconds:.0f} s.  ",
        f"Timeout {args.timeout:g} s per method and task; incremental and hierarchical "
        f"planners with gamma {args.gamma:g}; every method plans with sgkit's default planner "
        "(lazy greedy best-first, h_FF, preferred operators) and every plan of a reduced "
        "problem is validated on the full problem. Time is wall-clock around scoring "
        "(or pruning) and every planning attempt; plan length is over solved tasks, objects "
        "used is the size of the last problem planned on.",
        "",
        "The thesis has no numbers to print beside these: it stopped at Blocks (4.2) and "
        "named scene graphs as future work (5).",
        "",
        "## Target: houses, Rearrangement(10), every task solved, in under 1 s, faster than "
        "plain planning and SCRUB",
        "",
        target(rows),
        "",
        "## Reading the results",
        "",
        "On a scene graph every guided planner keeps, besides the objects it scores high, "
        "the support closure of the goal's objects (their receptacles, places and rooms, the "
        "doors between, the robot): that is SCRUB's cut, so PLOI's first attempt plans on "
        "SCRUB's problem or a larger one, and PLOI with the incremental or hierarchical "
        "planner cannot be faster than SCRUB by more than chance; it pays for inference on "
        "top. In a house, SCRUB's cut is nearly all a plan needs (what it keeps beyond the "
        "plan's objects is a class object or two), so the time left is the search on that "
        "problem, long for ten items. The goal agenda cuts that search into short ones on "
        "smaller problems; its SCRUB row shows how much of its gain is the agenda's and how "
        "much the scorer's.",
        "",
        sgplan_paragraph(rows),
        "",
        agenda_line(rows),
        "",
        "## Results",
        "",
        *tables(rows),
        f"![times](figures/{NAME}-times.png)",
        "",
        f"![objects](figures/{NAME}-objects.png)",
        "",
    ]
    if training:
        lines = [f"| {t['checkpoint']} | {t['problems']} | {t['label_s']:.1f} | "
                 f"{t['train_s']:.1f} | {t['epochs']} | {t['load']:.2f} |" for t in training]
        parts += ["## Training (this run)", "",
                  "| checkpoint | problems | labelling (s) | training (s) | epochs | load |",
                  "|---|---|---|---|---|---|", *lines, ""]
    return "\n".join(parts) + "\n"


# --- main -----------------------------------------------------------------------------------

def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--train", action="store_true",
                        help="label the training tasks and (re)make both checkpoints first")
    parser.add_argument("--quick", action="store_true",
                        help="smoke test: 2 SGPlan tasks, 1 small house task, 10 s timeout")
    parser.add_argument("--models", type=Path, default=models_dir(),
                        help="folder of the checkpoints (read, or written by --train)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks",
                        help="folder for the .md, figures/ and results/")
    parser.add_argument("--per-type", type=int, default=5,
                        help="SGPlan test-unseen tasks per task type")
    parser.add_argument("--rearrangements", type=int, default=10,
                        help="Rearrangement(10) tasks (over the 5 test houses)")
    parser.add_argument("--couriers", type=int, default=5, help="Courier(3, 6) tasks")
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds per run")
    parser.add_argument("--gamma", type=float, default=0.9, help="incremental decay")
    return parser.parse_args(argv)


def suites(args: argparse.Namespace) -> dict[str, Scenes]:
    if args.quick:
        return {"sgplan": sgplan_suite(1, 2, ("PaP", "PHeP")),
                "house": house_suite(1, 0, 1, k=2)}
    return {"sgplan": sgplan_suite(args.per_type, SGPLAN_TRAIN_PER_TYPE,
                                   tuple(sgplan.TASK_TYPES)),
            "house": house_suite(args.rearrangements, args.couriers, 8)}


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.quick:
        args.timeout = min(args.timeout, 10.0)
    for folder in (args.out / "figures", args.out / "results"):
        folder.mkdir(parents=True, exist_ok=True)
    scenes = suites(args)
    training = []
    if args.train:
        args.models.mkdir(parents=True, exist_ok=True)
        epochs = 5 if args.quick else CONFIG.epochs
        training = [train_checkpoint(scenes[key], args.models / CHECKPOINTS[key],
                                     key == "house", epochs) for key in CHECKPOINTS]
    models = {key: TrainedModel.load(args.models / name, scenes[key].domain)
              for key, name in CHECKPOINTS.items()}
    start_load, start = os.getloadavg(), time.perf_counter()
    rows = pd.concat([measure(scenes[key], models[key], args.gamma, args.timeout)
                      for key in CHECKPOINTS], ignore_index=True)
    seconds = time.perf_counter() - start
    loads = (start_load, os.getloadavg())
    rows.to_csv(args.out / "results" / f"{NAME}.csv", index=False)
    times_figure(rows, args.out / "figures" / f"{NAME}-times.png")
    objects_figure(rows, args.out / "figures" / f"{NAME}-objects.png")
    (args.out / f"{NAME}.md").write_text(report(args, rows, training, loads, seconds))
    print(target(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
