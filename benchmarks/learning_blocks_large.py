"""Thesis Table 7, Figure 19 and Table 8 with sgkit: PLOI on Blocks problems of 110-155 blocks.

Thesis 4.2.1 trains PLOI's GNN on 40 Blocks problems and tests it on 10 problems with over
a hundred blocks, goals over 20-25 of them (here :func:`sgkit.learning.suites.blocks_suite`
``("a")``: train 17-25 blocks, test 110-155). Three experiments, each on the same test
problems under the same time limit, every plan validated on the full problem
(:mod:`sgkit.bench.experiments`):

* **Table 7**: time per problem of the plain planner on the full problem, of random guidance
  (uniform scores, PLOI's incremental planner: objects join in random order) and of PLOI
  (the GNN's scores, incremental, gamma 0.9), run problem by problem in one loop so that
  the machine's load touches all three alike. The thesis has no plain-planner column; it
  is here because issue 5 asks PLOI to beat it too. A fourth row, beyond the thesis, is an
  *oracle* keeping just the objects of a plan found beforehand: PLOI's floor with this
  planner. Wall-clock time is the thesis's measure; CPU time is reported beside it,
  because the machine is shared and a neighbour's load stretches the first, not the second.
  Three more rows (``--no-fd`` leaves them out) run Fast Downward (lazy greedy h_FF), the
  planner of the thesis: on the full problem, and planning PLOI's and the oracle's reduced
  problems (``solver=experiments.peer("fd-classic")``), FD's time counted end to end.
* **Figure 19**: the success rate of one planning attempt with the top K objects, for K
  from 25 to 135, ranked by the GNN or at random. As in the thesis, K counts every object
  kept, the goal's 17-20 included, so K = 25 leaves room for only a handful of others.
* **Table 8**: the effect of supervision size: the GNN trained on sufficient object sets cut
  short at the "top 100" and at the "top 50" objects. The thesis's training problems had
  on the order of a hundred objects; ours have 17-25, which a greedy search never cuts at
  50 or 100. So the cut keeps the same *share* of a problem as top-K does of the thesis's
  135-object problems (Figure 19's caption): top-100 stops at 100/135 of a problem's
  objects (about 16 of 21), top-50 at 50/135 (about 8; PLOI's own sets, not cut, hold 6).

The shipped PLOI model, ``data/models/ploi-blocks-a.pt`` (Table 7 and Figure 19), learns
PLOI's own labels: greedy sufficient sets run to the end (thesis 3.2.3, steps 1-5).

**Table 7 on the thesis's own problems.** The thesis's Table 7 rows are PDDLGym's
``manyblockssmallpiles`` test problems (:func:`sgkit.learning.suites.ploi_suite`: their
object counts are the table's). Their domain has a ``handfull`` fact suite a's lacks, so
they have their own checkpoint, ``data/models/ploi-manyblockssmallpiles.pt``: the same
labels, config and seed, trained on PDDLGym's 40 training problems (13-34 blocks). Its
section has the plain planner, random guidance, PLOI and Fast Downward (plain, and planning
PLOI's reduced problems), with the thesis's times for the same problems beside.
``--pddlgym-only`` runs that section alone (with ``--train``: trains only its checkpoint)
and puts it into the existing report in place of the old one, the rest left as it was.

The experiment itself (checkpoints, methods, measurement, tables) is
:mod:`sgkit.bench.blocks_large`, which a notebook can call; this script parses its
arguments, runs it and writes the report.

Usage::

    .venv/bin/python benchmarks/learning_blocks_large.py --train   # label, train, measure
    .venv/bin/python benchmarks/learning_blocks_large.py           # measure shipped models
    .venv/bin/python benchmarks/learning_blocks_large.py --quick --out /tmp/x   # smoke test
    .venv/bin/python benchmarks/learning_blocks_large.py --pddlgym-only [--train]

``--quick`` runs everything on two seeded problems of 40 and 45 blocks, K in (25, 55), with
the shipped models (or, with ``--train``, models trained for 5 epochs on 8 problems); its
PDDLGym section plans two of PDDLGym's training problems instead of the test ones.
``--train`` writes the three checkpoints to ``--models`` (default ``data/models/``) with a
fixed seed and ``results/learning_blocks_large-training.csv`` (the PDDLGym checkpoint:
``results/learning_blocks_large-pddlgym-training.csv``); the measurement writes
``learning_blocks_large.md``, ``figures/learning_blocks_large-*.png`` and
``results/learning_blocks_large.csv`` (the PDDLGym section's rows:
``results/learning_blocks_large-pddlgym.csv``) under ``--out`` (default ``benchmarks/``).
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

matplotlib.use("Agg")                       # files only, no display
import pandas as pd  # noqa: E402

from sgkit.bench import experiments, reports, thesis_numbers  # noqa: E402
from sgkit.bench.blocks_large import (CHECKPOINTS, CONFIG, FD_ORACLE, FD_PLAIN,  # noqa: E402
                                      FD_PLOI, KS, ORACLE, PDDLGYM_CHECKPOINT, PEER, QUICK_KS,
                                      load_models, measure, measure_pddlgym, pddlgym_checks,
                                      pddlgym_suite, per_problem, ratios, same_problems,
                                      suite, suite_a_checks, thesis_ratio, train_all,
                                      where_time_goes, with_cpu)
from sgkit.bench.runner import machine  # noqa: E402
from sgkit.learning.suites import PLOI_SUITE  # noqa: E402
from sgkit.paths import models_dir  # noqa: E402
from sgkit.viz.plots import figure_19, save_figure, table_7_times  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
# Tables of this report: the index's name heads its column, numbers to 3 places.
markdown = partial(reports.markdown, digits=3, corner=None)
NAME = "learning_blocks_large"
PDDLGYM_NAME = f"{NAME}-pddlgym"      # its results/ and figures/ files
PDDLGYM_HEADING = f"## Table 7 on PDDLGym's {PLOI_SUITE}: the thesis's own problems"


# --- the report -------------------------------------------------------------------------------

def check_table(title: str, checks: list[tuple[str, bool, str]]) -> str:
    lines = [f"| {title} | measured | met |", "|---|---|---|"]
    return "\n".join(lines + [f"| {name} | {value} | {'yes' if ok else 'no'} |"
                              for name, ok, value in checks])


def targets(summary: pd.DataFrame) -> tuple[str, pd.DataFrame]:
    """Issue 5's targets for PLOI, checked against this run: text and the ratios."""
    return check_table("target (PLOI on suite a)", suite_a_checks(summary)), ratios(summary)


def findings(rows: pd.DataFrame) -> str:
    """What bounds PLOI's speed-up over the plain planner, in this run's numbers."""
    table = where_time_goes(rows)
    if ORACLE not in table.index:
        return ""
    ploi, oracle, plain = table.loc["PLOI"], table.loc[ORACLE], table.loc["plain"]
    shrink = plain["objects used"] / ploi["objects used"]
    return (
        f"PLOI keeps {ploi['objects used']:.1f} objects on average in "
        f"{ploi['attempts']:.1f} attempts; a plan found beforehand on the full problem names "
        f"{oracle['objects used']:.1f}. Planning on the oracle's reduced problems, with "
        f"nothing superfluous kept, costs {oracle['CPU (s)']:.3f} s of CPU: "
        f"{plain['CPU (s)'] / oracle['CPU (s)']:.1f}x less than the plain planner "
        f"({plain['CPU (s)']:.3f} s); PLOI's reduced problems cost "
        f"{plain['CPU (s)'] / ploi['CPU (s)']:.1f}x less. The gain is set by the objects a "
        f"plan needs, not by the scorer. "
        f"PLOI's searches evaluate "
        f"{ploi['evaluations']:.0f} states per problem, the plain planner's "
        f"{plain['evaluations']:.0f}: the search is no shorter, only each h_FF evaluation "
        f"is cheaper, {ploi['ms per evaluation']:.2f} ms against "
        f"{plain['ms per evaluation']:.2f} ms, although the reduced problems have "
        f"{shrink:.1f}x fewer objects and so about {shrink ** 2:.0f}x fewer stack and "
        f"unstack operators: sgkit's h_FF is vectorised with numpy, and on small problems "
        f"its fixed cost per call dominates. Grounding shrinks by "
        f"{plain['grounding (s)'] / ploi['grounding (s)']:.0f}x, search by "
        f"{plain['search (s)'] / ploi['search (s)']:.0f}x." + fd_findings(table))


def fd_findings(table: pd.DataFrame) -> str:
    """The same bound for Fast Downward, from its three rows (none if FD did not run)."""
    if FD_PLAIN not in table.index:
        return ""
    fd, fd_ploi, fd_oracle = (table.loc[name, "time (s)"]
                              for name in (FD_PLAIN, FD_PLOI, FD_ORACLE))
    return (
        f" Fast Downward shows the same bound. Plain, it takes {fd:.3f} s per problem "
        f"end to end (most of it in its translator), {fd / table.loc['PLOI', 'time (s)']:.1f}"
        f"x PLOI's time with sgkit's planner. Planning PLOI's reduced problems instead, it "
        f"takes {fd_ploi:.3f} s ({fd / fd_ploi:.1f}x faster than plain FD), and the oracle's "
        f"{fd_oracle:.3f} s ({fd / fd_oracle:.1f}x): with the same planner on both sides, "
        f"keeping the objects of a plan (about {(table.loc['plain', 'objects used'] / table.loc[ORACLE, 'objects used']) ** 2:.0f}"
        f"x fewer operators) buys about that much, whichever the planner.")


def training_section(path: Path) -> str:
    if not path.is_file():
        return ("No training record next to this report: the models were trained by an "
                f"earlier `--train` run (`results/{path.name}`).")
    frame = pd.read_csv(path).set_index("model")
    return markdown(frame)


def run_line(args: argparse.Namespace, loads: tuple[tuple[float, ...], tuple[float, ...]],
             elapsed: float, rows: pd.DataFrame, run: str = "Run",
             timed: str = "Each time") -> str:
    """Command, date, machine, load at start and end, run time, repeats: a run's header
    (``run`` names the run's length, ``timed`` the times that are medians)."""
    command = "python benchmarks/learning_blocks_large.py " + shlex.join(args.argv)
    return (f"Command: `{command.strip()}`  \n"
            f"Date: {datetime.now():%Y-%m-%d %H:%M}  \n"
            f"Machine: {machine()}, torch on one thread  \n"
            f"Load average (1, 5, 15 min) at start: {', '.join(f'{x:.2f}' for x in loads[0])}; "
            f"at end: {', '.join(f'{x:.2f}' for x in loads[1])}  \n"
            f"{run}: {elapsed:.0f} s. Time limit per method and problem: "
            f"{args.timeout:.0f} s. {timed} is the median of "
            f"{int(rows['repeats'].max())} run(s) of the method on the problem.")


def pddlgym_section(args: argparse.Namespace, rows: pd.DataFrame, out: Path,
                    loads: tuple[tuple[float, ...], tuple[float, ...]], elapsed: float) -> str:
    """Table 7 on PDDLGym's manyblockssmallpiles: its heading, run, tables and checks."""
    summary = with_cpu(rows)
    checks = pddlgym_checks(summary)
    methods = list(rows["method"].unique())
    save_figure(table_7_times(rows, [m for m in methods if m != FD_PLOI]).figure,
                out / "figures" / f"{PDDLGYM_NAME}-table7.png")
    matched = same_problems(rows)
    mean = summary["time mean (s)"]
    return "\n\n".join([
        PDDLGYM_HEADING,
        run_line(args, loads, elapsed, rows),
        (f"Problems: PDDLGym's `{PLOI_SUITE}_test` (problem40-49, 112-152 blocks, goals "
         "naming 11-25), read by `sgkit.learning.suites.ploi_suite()`. "
         if not args.quick else
         f"Problems: `--quick`: two of PDDLGym's `{PLOI_SUITE}` training problems (a "
         "smoke test). ")
        + f"PLOI's model: `{PDDLGYM_CHECKPOINT.name}.pt`, trained on the suite's "
        "training problems (40 of 13-34 blocks; `--quick --train`: 8, 5 epochs) with suite "
        "a's labels, config and seed (below). "
        "Every time is wall-clock around the whole method, inference and every planning "
        "attempt included; every plan is replayed on the full problem by "
        "`sgkit.validate` (column *valid plans*). "
        + ("The thesis's columns are its times for these same problems: their object "
           "counts match its ten rows one to one. The two problems of 136 objects are "
           "set beside its two rows of 136 in file order (problem41, then problem45), "
           "which the thesis does not give."
           if matched else
           "These problems are not the thesis's (their object counts differ): its columns "
           "are set beside by rank of size, only their shape compares."),
        markdown(per_problem(rows, methods, thesis_numbers.TABLE_7,
                             ["Random Guidance", "PLOI"])),
        markdown(summary),
        f"Random guidance / PLOI in this run: {mean['random'] / mean['PLOI']:.1f}x; the "
        f"thesis's: {thesis_ratio('Mean'):.1f}x from its mean row, "
        f"{thesis_ratio(None):.1f}x from its ten times. PLOI's mean: {mean['PLOI']:.3f} s "
        f"(thesis: {thesis_numbers.TABLE_7['Mean']['PLOI']:.3f} s).",
        markdown(ratios(summary)),
        load_note(rows, args.timeout),
        check_table(f"target (issue 11, {PLOI_SUITE})", checks),
        "Where the time goes (means per problem; *other* is restricting, validating, "
        "Python):",
        markdown(where_time_goes(rows)),
        f"![Table 7 on {PLOI_SUITE}](figures/{PDDLGYM_NAME}-table7.png)",
        f"Training of `{PDDLGYM_CHECKPOINT.name}.pt`:",
        training_section(out / "results" / f"{PDDLGYM_NAME}-training.csv"),
    ])


def load_note(rows: pd.DataFrame, timeout: float) -> str:
    """How much the machine's load stretched wall-clock time in ``rows``, and which methods
    ran out of time (their mean is then a lower bound)."""
    stretch = rows["time_s"].sum() / rows["cpu_s"].sum()
    text = (f"Wall-clock time was {stretch:.1f}x CPU time over these runs (on a quiet "
            "machine the two are about equal, see suite a's summary above): the CPU "
            "columns say what the methods cost, the wall-clock ones what this run saw.")
    for method, group in rows[~rows["solved"].astype(bool)].groupby("method", sort=False):
        text += (f" {method} did not solve {', '.join(group['problem'])} within the "
                 f"{timeout:.0f} s limit (wall-clock), so its mean is a lower bound.")
    return text


def with_section(page: str, section: str) -> str:
    """``page`` (a report written earlier) with its PDDLGym section replaced by ``section``,
    or, if it has none, ``section`` put before Figure 19's; the rest stays as it was."""
    if not page:
        return f"# PLOI on large Blocks problems: thesis Table 7\n\n{section}\n"
    start = page.find(PDDLGYM_HEADING)
    if start >= 0:
        end = page.find("\n\n## ", start)
        return page[:start] + section + (page[end:] if end >= 0 else "\n")
    before = page.find("## Figure 19")
    if before >= 0:
        return page[:before] + section + "\n\n" + page[before:]
    return page.rstrip("\n") + "\n\n" + section + "\n"


def report(args: argparse.Namespace, rows: pd.DataFrame, out: Path,
           loads: tuple[tuple[float, ...], tuple[float, ...]], elapsed: float,
           pddlgym: str) -> str:
    """The whole report; ``pddlgym`` is :func:`pddlgym_section`'s text (or empty)."""
    table7_rows = rows[rows["experiment"] == "table7"]
    table8_rows = rows[rows["experiment"] == "table8"]
    summary7, summary8 = with_cpu(table7_rows), with_cpu(table8_rows)
    checks, speedups = targets(summary7)
    rates = experiments.top_k_success(rows)
    save_figure(figure_19(rows).figure, out / "figures" / f"{NAME}-figure19.png")
    plotted = [m for m in ("plain", "random", "PLOI", FD_PLAIN, FD_PLOI)
               if m in set(table7_rows["method"])]
    save_figure(table_7_times(table7_rows, plotted).figure,
                out / "figures" / f"{NAME}-table7.png")
    top8 = [c.row for c in CHECKPOINTS if c.top is not None]
    return "\n\n".join([
        "# PLOI on large Blocks problems: thesis Table 7, Figure 19, Table 8",
        run_line(args, loads, elapsed, rows, "Whole run", "Tables 7 and 8: each time"),
        ("Problems: `--quick`: two seeded problems of 40 and 45 blocks (a smoke test). "
         if args.quick else
         "Problems: `blocks_suite(\"a\")`, test split (110-155 blocks, goals over 20-25). ")
        + "Every time is wall-clock around the whole method: scoring, every planning "
        "attempt, validation on the full problem. The thesis's numbers are its own "
        "problems and hardware, set beside ours by rank of size: only their shape compares.",
        "## Table 7: plain planner, random guidance, PLOI (time per problem, s)",
        markdown(per_problem(table7_rows, list(table7_rows["method"].unique()),
                             thesis_numbers.TABLE_7, ["Random Guidance", "PLOI"])),
        markdown(summary7),
        "Ratios of mean time per problem, in this run. The thesis's random / PLOI is "
        f"{thesis_ratio('Mean'):.1f}x from its mean row, {thesis_ratio(None):.1f}x from "
        "its ten times (its mean row says 20.503 s for random guidance where its times "
        "average 30.50 s).",
        markdown(speedups),
        checks,
        findings(table7_rows),
        "Where the time goes (means per problem; *other* is restricting, validating, "
        "Python):",
        markdown(where_time_goes(table7_rows)),
        "![Table 7](figures/" + f"{NAME}-table7.png)",
        *([pddlgym] if pddlgym else []),
        "## Figure 19: success rate with the top K objects",
        "One planning attempt with the K best-scoring objects, the goal's objects counted "
        "in K (they are always kept, so K below the goal's 17-20 objects is not tried).",
        markdown(rates),
        "![Figure 19](figures/" + f"{NAME}-figure19.png)",
        "Thesis (read off its Figure 19): the GNN solves 50% with 30 objects and 100% "
        "from 50; random sampling solves nothing under 100.",
        "## Table 8: supervision size (time per problem, s)",
        "Sufficient object sets cut at 100/135 and 50/135 of each training problem's "
        "objects (see the script's docstring: our training problems have 17-25 objects, "
        "the thesis's about a hundred). Both models: same config and seed as PLOI's, "
        "incremental planner, gamma 0.9.",
        markdown(per_problem(table8_rows, top8, thesis_numbers.TABLE_8, top8)),
        markdown(summary8),
        "## Training",
        f"Config (all three models): `{CONFIG}`. Labels: "
        "`sgkit.learning.labels.sufficient_objects(seed=0, target=...)`.",
        training_section(out / "results" / f"{NAME}-training.csv"),
    ]) + "\n"


# --- main -------------------------------------------------------------------------------------

def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--train", action="store_true", help="label and train the models first")
    parser.add_argument("--quick", action="store_true",
                        help="2 test problems, 2 values of K (a smoke test)")
    parser.add_argument("--pddlgym-only", action="store_true",
                        help=f"only Table 7 on PDDLGym's {PLOI_SUITE} (and, with --train, "
                        "only its checkpoint), put into the existing report")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="seconds per method and problem (default 60)")
    parser.add_argument("--repeat", type=int, default=None,
                        help="runs of Tables 7 and 8, the median kept (default 3; --quick: 1)")
    parser.add_argument("--no-fd", dest="fd", action="store_false",
                        help="leave out Table 7's Fast Downward rows")
    parser.add_argument("--models", type=Path, default=models_dir(),
                        help="where the checkpoints are read (and written by --train)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks",
                        help="folder for the .md, figures/ and results/")
    args = parser.parse_args(argv)
    args.argv = sys.argv[1:] if argv is None else list(argv)
    return args


def run_suite_a(args: argparse.Namespace, repeat: int, peers: bool) -> pd.DataFrame:
    """Suite a's experiments (Tables 7 and 8, Figure 19), training first with ``--train``;
    their rows, also written to results/<name>.csv. A ValueError if a model is missing."""
    data = suite(args.quick)
    if args.train:
        train_all(data, CHECKPOINTS, args.models,
                  args.out / "results" / f"{NAME}-training.csv", args.quick)
    models = load_models(CHECKPOINTS, args.models, data.domain)
    rows = measure(data, models, QUICK_KS if args.quick else KS, args.timeout, repeat, peers)
    rows.to_csv(args.out / "results" / f"{NAME}.csv", index=False)
    return rows


def run_pddlgym(args: argparse.Namespace, repeat: int, peers: bool) -> str:
    """Table 7 on PDDLGym's problems, training first with ``--train``; its report section
    (its rows go to results/<name>-pddlgym.csv). FileNotFoundError without PDDLGym's
    files, ValueError if the model is missing."""
    start_load, start = os.getloadavg(), time.perf_counter()
    data = pddlgym_suite(args.quick)
    if args.train:
        train_all(data, (PDDLGYM_CHECKPOINT,), args.models,
                  args.out / "results" / f"{PDDLGYM_NAME}-training.csv", args.quick)
    model = load_models((PDDLGYM_CHECKPOINT,), args.models, data.domain)[PDDLGYM_CHECKPOINT.name]
    rows = measure_pddlgym(data, model, args.timeout, repeat, peers)
    rows.to_csv(args.out / "results" / f"{PDDLGYM_NAME}.csv", index=False)
    loads = (start_load, os.getloadavg())
    return pddlgym_section(args, rows, args.out, loads, time.perf_counter() - start)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    for folder in (args.out / "figures", args.out / "results", args.models):
        folder.mkdir(parents=True, exist_ok=True)
    start_load, start = os.getloadavg(), time.perf_counter()
    repeat = args.repeat or (1 if args.quick else 3)
    peers = args.fd and experiments.peer_missing(PEER) is None
    if args.fd and not peers:
        print(f"note: no Fast Downward rows: {experiments.peer_missing(PEER)}", file=sys.stderr)
    page = args.out / f"{NAME}.md"
    try:
        rows = None if args.pddlgym_only else run_suite_a(args, repeat, peers)
        section = run_pddlgym(args, repeat, peers)
    except ValueError as error:
        print(f"{error} (run with --train to make it)", file=sys.stderr)
        return 2
    except FileNotFoundError as error:
        print(f"{error} (PDDLGym's files: scripts/fetch_test_data.py)", file=sys.stderr)
        return 2
    if rows is None:
        text = with_section(page.read_text() if page.is_file() else "", section)
    else:
        loads = (start_load, os.getloadavg())
        text = report(args, rows, args.out, loads, time.perf_counter() - start, section)
    page.write_text(text)
    print(f"wrote {page}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
