"""Thesis Tables 9-11 and Figure 20 with sgkit: PLOI, GAT, GAT-Regr, GAT-Spatial and baselines.

Thesis 4.2.2 trains object scorers on 40 Blocks problems of 10-15 blocks and tests them on
10 problems of 15-55 (here :func:`sgkit.learning.suites.blocks_suite` ``("b")``). Its rows,
all run here on the same problems under the same time limit
(:func:`sgkit.bench.experiments.run`), every plan validated on the full problem:

* plain planners on the full problem, the thesis's FD column: sgkit's own (lazy greedy
  best-first, h_FF) and Fast Downward with the same search (``plain FD``,
  :func:`sgkit.bench.experiments.peer`; left out where Fast Downward is not installed);
* random guidance and K-NN guidance with PLOI's incremental planner (thesis 3.2.1, Table 9);
* the two action baselines of :mod:`sgkit.learning.actions`: a policy cloned from plans,
  followed without search (POLICY), and GNN action grounding, which searches with the
  best-scoring ground operators only (GNN AG);
* PLOI: the GNN trained on greedy sufficient object sets, incremental and one-shot;
* GAT: the graph attention network with its relation head (3.2.2), same labels;
* GAT-Regr: the GAT trained on regression-planner labels (3.2.3), one-shot as in the thesis
  (and incremental as an extra row);
* GAT-Spatial: the GAT with pile/height node attributes and goal-edge distances (3.2.4).

It also reports what the thesis only describes: how many relations the GAT's second head
keeps at its threshold, and whether the goal's relations are among them; and whether the
three labellers of :mod:`sgkit.learning.labels` agree on these problems (they did: see the
report's "Labels" section for why).

The experiment itself (checkpoints, training, methods, measurement, tables) is
:mod:`sgkit.bench.blocks_gat`, which a notebook can call; this script parses its arguments,
runs it and writes the report.

Usage::

    .venv/bin/python benchmarks/learning_blocks_gat.py --train   # label, train, then measure
    .venv/bin/python benchmarks/learning_blocks_gat.py           # measure the shipped models
    .venv/bin/python benchmarks/learning_blocks_gat.py --quick   # smoke test, benchmarks/out/quick/

``--train`` writes the six checkpoints to ``--models`` (default ``data/models/``) with fixed
seeds, and the labels to ``results/learning_blocks_gat-labels.csv``; regression labelling
gets ``--regression-timeout`` seconds a problem (10: at the library's default of 5 s, 6 of
the 40 regressions did not finish on this loaded machine); the two action scorers learn from
sgkit's plans of the training problems (:func:`sgkit.learning.actions.demonstrate`). Each
method runs ``--repeats`` times on each problem (default 3) and the run of median time
counts. The measurement writes ``learning_blocks_gat.md``, ``figures/learning_blocks_gat-*.png``
and ``results/learning_blocks_gat.csv`` under ``--out`` (default ``benchmarks/``; a
``--quick`` run, which would train its models for 5 epochs only, defaults to the git-ignored
``benchmarks/out/quick/``, and with ``--train`` it wants a ``--models`` folder of its own).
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

import pandas as pd

from sgkit.bench import experiments, reports, thesis_numbers
from sgkit.bench.blocks_gat import (FD, INCREMENTAL, action_baselines, load_models, measure,
                                    methods, per_problem, predictions, same_weights, suite,
                                    table9, train_all)
from sgkit.bench.runner import machine
from sgkit.learning.actions import ActionModel
from sgkit.learning.training import TrainedModel
from sgkit.paths import models_dir
from sgkit.viz.plots import figure_20, save_figure, table_10_times

ROOT = Path(__file__).resolve().parent.parent
# Tables of this report: the index's name heads its column, numbers to 3 places.
markdown = partial(reports.markdown, digits=3, corner=None)
NAME = "learning_blocks_gat"

WHY_IDENTICAL = """
Why the labels coincide. The code does not make them equal (three different searches), the
problems do: in these Blocks problems the blocks a plan must touch are forced. They are the
goal's blocks, every block piled above a block that must move or be built on (it must be
unstacked first), and the block each moved block stands on (its `unstack` names it; without
it the block has neither `ontable` nor `on` and cannot be picked up). Dropping any other
block changes nothing the goal's blocks can do, so the greedy sufficient-set search, which
gives every object its own try (`sgkit.learning.labels`), ends at exactly that set, and
neither the forward plan nor the regressed trajectory touches another block. The thesis's
labels differ here: its step 5 stops at the first object that cannot be dropped, which
leaves irrelevant objects labelled positive, the noise its regression labels removed.
"""


# --- the report -----------------------------------------------------------------------------

def labels_section(path: Path, models: dict[str, TrainedModel]) -> str:
    """How the labellers compared on the training problems, and what that did to GAT-Regr."""
    same = same_weights(models["gat-blocks-b"], models["gat-regr-blocks-b"])
    weights = ("The GAT and GAT-Regr checkpoints have **identical weights**: same labels, "
               "same config, same seed." if same else
               "The GAT and GAT-Regr checkpoints have different weights.")
    if not path.is_file():
        return f"No labels file: run with `--train` to label the training problems. {weights}\n"
    frame = pd.read_csv(path)
    same_sets = int(frame["identical"].sum())
    full = int(frame["regression_on_full_problem"].sum())
    sizes = {m: frame[m].fillna("").str.split().map(len) for m in
             ("sufficient", "regression", "plan")}
    return (f"Training problems labelled: {len(frame)}. The three labellers gave the same "
            f"positive set on **{same_sets} of {len(frame)}**. Mean positives: "
            + ", ".join(f"{m} {s.mean():.2f}" for m, s in sizes.items())
            + f" (goal objects {frame['goal_objects'].mean():.2f}, blocks "
            f"{frame['blocks'].mean():.2f}). The regression finished on the full problem for "
            f"{full} of {len(frame)}; the others fell back to the problem restricted to a "
            "plan's objects, where the labels are a subset of the plan labels by construction. "
            f"Sets per problem: `results/{NAME}-labels.csv`. {weights}\n"
            + (WHY_IDENTICAL if same_sets == len(frame) else ""))


def totals(frame: pd.DataFrame, title: str) -> str:
    """A per-problem frame summed over the test problems, one row per model."""
    summed = frame.drop(columns="problem").groupby("model", sort=False).sum()
    summed.index.name = title
    return markdown(summed.astype(int))


def report(args: argparse.Namespace, rows: pd.DataFrame, objects: pd.DataFrame,
           relations: pd.DataFrame, baselines: pd.DataFrame,
           models: dict[str, TrainedModel | ActionModel],
           training: list[dict], loads: tuple[tuple[float, ...], ...],
           out: Path, seconds: float) -> str:
    repeats = 1 if args.quick else args.repeats
    command = " ".join(shlex.quote(a) for a in [Path(sys.argv[0]).name, *sys.argv[1:]])
    first, measuring, end = (" ".join(f"{x:.2f}" for x in load) for load in loads)
    table = table9(rows)
    parts = [
        "# Blocks suite b: PLOI, GAT, GAT-Regr, GAT-Spatial and baselines "
        "(thesis Tables 9-11, Figure 20)",
        "",
        f"Command: `python benchmarks/{command}`  ",
        f"Date: {datetime.now().isoformat(timespec='seconds')}; machine: {machine()}; "
        "load average "
        f"{first} at start, {measuring} when measuring began, {end} at end; measuring "
        f"took {seconds:.0f} s.  ",
        f"Problems: `blocks_suite(\"b\")`, {len(set(rows.problem))} test problems of "
        f"{rows.objects_total.min()}-{rows.objects_total.max()} blocks; timeout "
        f"{args.timeout:g} s per method and problem, each run {repeats} time(s), "
        "the run of median time counting; incremental planners gamma "
        f"{args.gamma:g}, one-shot threshold {args.threshold:g}. Time is wall-clock around "
        "inference and every planning attempt; every plan is validated on the full problem.",
        "",
        "Thesis numbers are the thesis's own (Fast Downward, other hardware, other problems "
        "of the same sizes): compare shapes, not seconds. The thesis's FD column includes "
        "FD's translator, and so does our *plain FD* row (Fast Downward, lazy greedy "
        "best-first with h_FF, run end to end as a separate process); the *plain planner* "
        "row is sgkit's own planner with the same search. Both get the thesis's FD numbers "
        "beside them." + fd_note(),
        "",
        "## Table 9: model comparison",
        "",
        "Time is the mean (and population std) over all test problems, a failure counting "
        "the time it took; plan length is over solved problems. *Objects used* is the "
        "objects of the last reduced problem; for GNN AG, the objects named by the "
        "operators it last searched with; for the policy, which reads the whole problem, "
        "all of them.",
        "",
        markdown(table),
        "",
        "## Table 10: time per test problem (s)",
        "",
        "Mean and std over solved problems only, as in the thesis.",
        "",
        per_problem(rows, "time_s", thesis_numbers.TABLE_10, 3),
        "",
        "## Table 11: plan length per test problem",
        "",
        per_problem(rows, "plan_length", thesis_numbers.TABLE_11, 1),
        "",
        "## Figure 20",
        "",
        f"![Figure 20](figures/{NAME}-figure20.png)",
        "",
        f"![times](figures/{NAME}-times.png)",
        "",
        "## Targets: every method solves every problem, GAT-Regr one-shot at least 8/10",
        "",
        targets(table),
        "",
        "## The action baselines",
        "",
        "GNN AG searches the ground task with only the operators scoring at least "
        f"{args.gamma:g}^k, k = 1, 2, ... (skipping thresholds that add none): *searched* is "
        "how many of the ground operators its successful attempt kept. The policy applies, "
        "from the initial state, its best-scoring operator leading to a state not seen "
        "before, with no search: it ends *stuck* (every successor seen), at the *horizon* "
        "(4 steps per goal fact + 50) or solved. Its steps are beside the plain planner's "
        "plan length.",
        "",
        reports.markdown(baselines, digits=0, corner=None),       # counts only
        "",
        "## What the models predict",
        "",
        f"What the one-shot planner keeps (objects scoring at least {args.threshold:g}, and "
        "the goal's) against the objects a plan on the full problem acts on; *exact* counts "
        "the problems where the two sets are equal.",
        "",
        totals(objects, "model (sums over the test problems)"),
        "",
        "## The GAT's relation head",
        "",
        "Relations kept at the model's relation threshold (0.5). *goal*: the goal's binary "
        "facts; *needed*: init facts between two objects a plan on the full problem acts on; "
        "*other*: every other kept relation. The head is trained with a relation positive when "
        "both its objects are positive.",
        "",
        totals(relations, "model (sums over the test problems)"),
        "",
        "## Labels",
        "",
        labels_section(out / "results" / f"{NAME}-labels.csv", models),
    ]
    if training:
        lines = [f"| {t['checkpoint']} | {t['labels']} | {t['label_s']:.1f} | "
                 f"{t['train_s']:.1f} | {t['epochs']} | {t['load']:.2f} |" for t in training]
        parts += ["## Training (this run)", "",
                  "| checkpoint | labels | labelling (s) | training (s) | epochs | load |",
                  "|---|---|---|---|---|---|", *lines, "",
                  "Labelling time is shared by the checkpoints with the same labels."]
    return "\n".join(parts) + "\n"


def fd_note() -> str:
    """A sentence on why there is no plain FD row, if there is none."""
    missing = experiments.peer_missing(FD)
    return f" Fast Downward cannot run here ({missing}): no plain FD row." if missing else ""


def targets(table: pd.DataFrame) -> str:
    """Issue 5's targets for this suite, met or not, and PLOI's speed-ups in this run."""
    lines = []
    if {"PLOI", "plain planner", "random"} <= set(table.index):
        ploi = table.loc["PLOI", "time mean (s)"]
        fd = (f", {table.loc['plain FD', 'time mean (s)'] / ploi:.1f}x faster than plain FD"
              if "plain FD" in table.index else "")
        lines.append(f"- Mean time per problem: PLOI is "
                     f"{table.loc['plain planner', 'time mean (s)'] / ploi:.1f}x faster than the "
                     f"plain planner{fd} and {table.loc['random', 'time mean (s)'] / ploi:.1f}x "
                     "faster than random guidance (no target on this suite).")
    if "GAT-Regr (one-shot)" in table.index:
        line = table.loc["GAT-Regr (one-shot)"]
        lines.append(f"- GAT-Regr one-shot solves {int(line['solved'])}/"
                     f"{int(line['problems'])} (target: at least 8/10).")
    for method in INCREMENTAL:
        if method in table.index:
            line = table.loc[method]
            lines.append(f"- {method} solves {int(line['solved'])}/{int(line['problems'])} "
                         "with the incremental planner (target: all).")
    return "\n".join(lines)


# --- main -----------------------------------------------------------------------------------

def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--train", action="store_true",
                        help="label the training problems and (re)make the checkpoints first")
    parser.add_argument("--quick", action="store_true",
                        help="smoke test: 2 test problems (and 6 training problems, 5 epochs)")
    parser.add_argument("--models", type=Path, default=None,
                        help="folder of the checkpoints, read or written by --train "
                             "(default data/models/)")
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for the .md, figures/ and results/ (default benchmarks/, "
                             "or benchmarks/out/quick/ with --quick)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per run")
    parser.add_argument("--gamma", type=float, default=0.9, help="incremental decay")
    parser.add_argument("--threshold", type=float, default=0.5, help="one-shot threshold")
    parser.add_argument("--repeats", type=int, default=3,
                        help="runs per method and problem; the median-time run counts")
    parser.add_argument("--regression-timeout", type=float, default=10.0,
                        help="seconds for each regression labelling (--train)")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    first_load = os.getloadavg()
    data = suite(args.quick)
    if args.quick and args.train and args.models is None:
        sys.exit(f"{NAME}: --quick --train would overwrite the shipped checkpoints with "
                 "5-epoch ones; give them a folder with --models DIR")
    args.models = args.models or models_dir()
    if args.out is None:        # a quick run must not overwrite the committed results
        args.out = ROOT / "benchmarks" / ("out/quick" if args.quick else "")
    for folder in (args.out / "figures", args.out / "results"):
        folder.mkdir(parents=True, exist_ok=True)
    labels_csv = args.out / "results" / f"{NAME}-labels.csv"
    training = (train_all(data, args.models, labels_csv, args.quick, args.regression_timeout)
                if args.train else [])
    try:
        models = load_models(args.models)
    except FileNotFoundError as error:
        sys.exit(f"{NAME}: {error}; make them with --train")
    start_load, start = os.getloadavg(), time.perf_counter()
    repeats = 1 if args.quick else args.repeats
    rows = measure(methods(models, args.gamma, args.threshold), data, args.timeout, repeats)
    objects, relations = predictions(models, data, args.threshold)
    baselines = action_baselines(models, data, rows, args.gamma, args.timeout)
    seconds = time.perf_counter() - start
    loads = (first_load, start_load, os.getloadavg())
    rows.insert(2, "blocks", rows["objects_total"])
    rows.to_csv(args.out / "results" / f"{NAME}.csv", index=False)
    save_figure(figure_20(rows)[0].figure, args.out / "figures" / f"{NAME}-figure20.png", 110)
    save_figure(table_10_times(rows).figure, args.out / "figures" / f"{NAME}-times.png")
    text = report(args, rows, objects, relations, baselines, models, training, loads,
                  args.out, seconds)
    (args.out / f"{NAME}.md").write_text(text)
    print(markdown(table9(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
