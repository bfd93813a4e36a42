"""Thesis 4.2.2's experiment: object and action scorers on Blocks suite b (Tables 9-11).

The thesis trains object scorers on 40 Blocks problems of 10-15 blocks and tests them on 10
of 15-55 (:func:`sgkit.learning.suites.blocks_suite` ``("b")``): PLOI's GNN, the GAT with
its relation head (3.2.2), the GAT on regression labels (GAT-Regr, 3.2.3) and with spatial
attributes (GAT-Spatial, 3.2.4), beside plain planners, random and K-NN guidance and the two
action baselines of :mod:`sgkit.learning.actions`. This module holds the experiment, so a
notebook can run any part of it: the checkpoints and how each is trained
(:data:`CHECKPOINTS`, :func:`train_all`), Table 9's rows as methods (:func:`methods`), the
measurement (:func:`measure`), what the models predict (:func:`predictions`,
:func:`same_weights`) and the thesis's tables beside ours (:func:`table9`,
:func:`per_problem`).
``benchmarks/learning_blocks_gat.py`` runs it and writes the report.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path

import pandas as pd
import torch

from ..learning import actions, labels
from ..learning.actions import ActionModel
from ..learning.graphs import goal_atoms
from ..learning.guidance import knn_scorer, random_scorer
from ..learning.suites import Suite, blocks_suite
from ..learning.training import TrainConfig, TrainedModel, train
from ..pddl import Domain, Problem
from ..pddl.model import goal_objects
from ..progress import progress
from . import experiments, thesis_numbers
from .reports import cell


SEED = 0


@dataclass(frozen=True)
class Checkpoint:
    """A shipped model: which labels it learns from and how it is trained."""

    name: str                # file stem in data/models/
    labels: str              # a key of sgkit.learning.labels.LABELERS
    config: TrainConfig


CHECKPOINTS = (
    Checkpoint("ploi-blocks-b", "sufficient", TrainConfig(model="gnn", seed=SEED)),
    Checkpoint("gat-blocks-b", "sufficient", TrainConfig(model="gat", seed=SEED)),
    Checkpoint("gat-regr-blocks-b", "regression", TrainConfig(model="gat", seed=SEED)),
    Checkpoint("gat-spatial-blocks-b", "sufficient",
               TrainConfig(model="gat", spatial=True, seed=SEED)),
)
GAT_MODELS = ("gat-blocks-b", "gat-regr-blocks-b", "gat-spatial-blocks-b")


@dataclass(frozen=True)
class ActionCheckpoint:
    """A shipped action scorer (:mod:`sgkit.learning.actions`), learnt from sgkit's plans."""

    name: str
    kind: str                # actions.GROUNDING or actions.POLICY
    config: TrainConfig


ACTION_CHECKPOINTS = (
    ActionCheckpoint("gnn-ag-blocks-b", actions.GROUNDING,
                     replace(actions.GROUNDING_CONFIG, seed=SEED)),
    ActionCheckpoint("policy-blocks-b", actions.POLICY, TrainConfig(seed=SEED)),
)
FD = "fd-classic"            # the peer planner of the "plain FD" row

BASELINES = ("plain planner", "plain FD", "random", "K-NN", "policy", "GNN AG")
INCREMENTAL = ("random", "K-NN", "PLOI", "GAT", "GAT-Spatial", "GAT-Regr (incremental)")


# --- the suite ------------------------------------------------------------------------------

def suite(quick: bool) -> Suite:
    """Suite b; in quick mode 6 training problems and the 2 smallest test problems."""
    full = blocks_suite("b")
    if not quick:
        return full
    smallest = sorted(full.test, key=lambda p: len(p.objects))[:2]
    return replace(full, train=full.train[:6], test=tuple(smallest))


# --- training -------------------------------------------------------------------------------

def label_all(data: Suite, regression_timeout: float
              ) -> tuple[dict[str, dict[str, set[str]]], dict[str, float], set[str]]:
    """Every training problem labelled by all three labellers; seconds per labeller; the
    problems whose regression had to fall back (see :func:`regression_labels`).

    Plan labels are not trained on; they are computed to check whether the labellers agree.
    """
    fell_back: set[str] = set()

    def regression(problem: Problem) -> set[str]:
        positives, on_full_problem = regression_labels(data.domain, problem, regression_timeout)
        if not on_full_problem:
            fell_back.add(problem.name)
        return positives

    labellers = {"sufficient": lambda p: labels.sufficient_objects(data.domain, p, seed=SEED),
                 "regression": regression,
                 "plan": lambda p: labels.plan_objects(data.domain, p)}
    sets: dict[str, dict[str, set[str]]] = {}
    seconds: dict[str, float] = {}
    for method, labeller in labellers.items():
        start = time.perf_counter()
        sets[method] = {problem.name: labeller(problem) for problem in
                        progress(data.train, desc=f"{method} labels", unit="problem")}
        seconds[method] = time.perf_counter() - start
    return sets, seconds, fell_back


def regression_labels(domain: Domain, problem: Problem, timeout: float) -> tuple[set[str], bool]:
    """GAT-Regr labels, and whether the regression ran on the full problem.

    This is :func:`sgkit.learning.labels.regression_objects` with its fallback taken in two
    steps, to tell which problems needed it: a regression that does not finish in
    ``timeout`` seconds is run again on the problem restricted to a plan's objects, and its
    labels are then a subset of the plan labels *by construction*.
    """
    try:
        return labels.regression_objects(domain, problem, timeout, fallback=False), True
    except ValueError:
        reduced = problem.restrict(labels.plan_objects(domain, problem), domain)
        return labels.regression_objects(domain, reduced, timeout, fallback=False), False


def train_all(data: Suite, models: Path, labels_csv: Path, quick: bool,
              regression_timeout: float) -> list[dict]:
    """Label the training problems, train the six checkpoints, write them to ``models`` and
    the labels to ``labels_csv`` (:func:`write_labels`); ``quick`` trains for 5 epochs.

    Returns one line per checkpoint for the report: label and training seconds, epochs.
    """
    sets, label_seconds, fell_back = label_all(data, regression_timeout)
    write_labels(data, sets, fell_back, labels_csv)
    models.mkdir(parents=True, exist_ok=True)
    lines = []
    for checkpoint in CHECKPOINTS:
        config = replace(checkpoint.config, epochs=5) if quick else checkpoint.config
        examples = [(data.domain, p, sets[checkpoint.labels][p.name]) for p in data.train]
        load = os.getloadavg()[0]
        start = time.perf_counter()
        model = train(examples, config)
        seconds = time.perf_counter() - start
        model.save(models / f"{checkpoint.name}.pt")
        lines.append({"checkpoint": checkpoint.name, "labels": checkpoint.labels,
                      "label_s": label_seconds[checkpoint.labels], "train_s": seconds,
                      "epochs": len(model.history), "load": load})
    return lines + train_actions(data, models, quick)


def train_actions(data: Suite, models: Path, quick: bool) -> list[dict]:
    """The two action scorers, from one set of demonstrations (sgkit's plans)."""
    start = time.perf_counter()
    demonstrations = actions.demonstrate(data.domain, data.train)
    demonstrate_s = time.perf_counter() - start
    trainers = {actions.GROUNDING: actions.train_grounding, actions.POLICY: actions.train_policy}
    lines = []
    for checkpoint in ACTION_CHECKPOINTS:
        config = replace(checkpoint.config, epochs=5) if quick else checkpoint.config
        load = os.getloadavg()[0]
        start = time.perf_counter()
        model = trainers[checkpoint.kind](demonstrations, config)
        seconds = time.perf_counter() - start
        model.save(models / f"{checkpoint.name}.pt")
        lines.append({"checkpoint": checkpoint.name, "labels": f"plans ({checkpoint.kind})",
                      "label_s": demonstrate_s, "train_s": seconds,
                      "epochs": len(model.history), "load": load})
    return lines


def write_labels(data: Suite, sets: dict[str, dict[str, set[str]]], fell_back: set[str],
                 path: Path) -> None:
    """One row per training problem: the three label sets, whether they coincide, and
    whether the regression ran on the full problem."""
    rows = []
    for problem in data.train:
        named = {method: sets[method][problem.name] for method in sets}
        rows.append({"problem": problem.name, "blocks": len(problem.objects),
                     "goal_objects": len(goal_objects(problem.goal)),
                     **{method: " ".join(sorted(s)) for method, s in named.items()},
                     "identical": named["sufficient"] == named["regression"] == named["plan"],
                     "regression_on_full_problem": problem.name not in fell_back})
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(path, index=False)


# --- measuring ------------------------------------------------------------------------------

def load_models(folder: Path) -> dict[str, TrainedModel | ActionModel]:
    """The six checkpoints by name; FileNotFoundError naming a missing one."""
    loaded: dict[str, TrainedModel | ActionModel] = {}
    for checkpoint in CHECKPOINTS + ACTION_CHECKPOINTS:
        path = folder / f"{checkpoint.name}.pt"
        if not path.is_file():
            raise FileNotFoundError(f"no checkpoint {path}")
        reader = ActionModel if isinstance(checkpoint, ActionCheckpoint) else TrainedModel
        loaded[checkpoint.name] = reader.load(path)
    return loaded


def same_weights(first: TrainedModel, second: TrainedModel) -> bool:
    """Whether two checkpoints hold the same network, weight for weight (GAT and GAT-Regr
    do when their labels coincide: same labels, config and seed)."""
    a, b = first.network.state_dict(), second.network.state_dict()
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def methods(models: dict[str, TrainedModel | ActionModel], gamma: float,
            threshold: float) -> dict[str, experiments.Method]:
    """The rows of Table 9 in the thesis's order (and one extra: GAT-Regr with the
    incremental planner); "plain FD" only where Fast Downward runs."""
    def incremental(name: str) -> experiments.Method:
        return experiments.guided(models[name].scores, "incremental", gamma=gamma)

    def one_shot(name: str) -> experiments.Method:
        return experiments.guided(models[name].scores, "one-shot", threshold=threshold)

    policy, grounding = models["policy-blocks-b"], models["gnn-ag-blocks-b"]
    fd = {} if experiments.peer_missing(FD) else {"plain FD": experiments.peer(FD)}
    return {
        "plain planner": experiments.plain(),
        **fd,
        "random": experiments.guided(random_scorer(SEED), "incremental", gamma=gamma),
        "K-NN": experiments.guided(knn_scorer(), "incremental", gamma=gamma),
        "policy": lambda domain, problem, timeout: actions.follow_policy(
            domain, problem, policy, timeout=timeout),
        "GNN AG": lambda domain, problem, timeout: actions.action_grounding(
            domain, problem, grounding.operator_scores, gamma, timeout),
        "PLOI": incremental("ploi-blocks-b"),
        "PLOI one-shot": one_shot("ploi-blocks-b"),
        "GAT": incremental("gat-blocks-b"),
        "GAT-Regr (one-shot)": one_shot("gat-regr-blocks-b"),
        "GAT-Spatial": incremental("gat-spatial-blocks-b"),
        "GAT-Regr (incremental)": incremental("gat-regr-blocks-b"),
    }


def measure(chosen: dict[str, experiments.Method], data: Suite, timeout: float,
            repeats: int) -> pd.DataFrame:
    """Every method on every test problem ``repeats`` times (each time interleaved, see
    :func:`sgkit.bench.experiments.run`); per method and problem, the run of median time.

    The machine is shared, and one run of a 0.1 s planner can take ten times that when
    another process wakes up; the median of three keeps one such hiccup out of the tables.
    """
    runs = pd.concat([experiments.run(chosen, data.domain, data.test, timeout)
                      for _ in range(repeats)], ignore_index=True)
    median = runs.groupby(["method", "problem"], sort=False)["time_s"].apply(
        lambda times: times.sort_values().index[len(times) // 2])
    return runs.loc[median.values].reset_index(drop=True)


def predictions(models: dict[str, TrainedModel], data: Suite,
                threshold: float) -> tuple[pd.DataFrame, pd.DataFrame]:
    """What the models predict on each test problem, compared with a plan's objects.

    Objects: the objects scoring at least ``threshold`` and the goal's (what the one-shot
    planner keeps) against the objects a plan on the full problem acts on
    (:func:`sgkit.learning.labels.plan_objects`), for every model. Relations, for each GAT:
    the facts its relation head keeps at the model's relation threshold, among them the
    *goal* relations (the goal's binary facts) and the *needed* ones (init facts between
    two of the plan's objects).
    """
    objects, relations = [], []
    for problem in data.test:
        needed_objects = labels.plan_objects(data.domain, problem)
        for checkpoint in CHECKPOINTS:
            model = models[checkpoint.name]
            scores = model.scores(data.domain, problem)
            chosen = ({o for o, score in scores.items() if score >= threshold}
                      | goal_objects(problem.goal))
            objects.append({"model": checkpoint.name, "problem": problem.name,
                            "objects": len(scores), "plan objects": len(needed_objects),
                            "predicted": len(chosen), "missed": len(needed_objects - chosen),
                            "extra": len(chosen - needed_objects),
                            "exact": chosen == needed_objects})
        goal = goal_relations(problem)
        for name in GAT_MODELS:
            model = models[name]
            scores = model.relation_scores(data.domain, problem)
            kept = {r for r, s in scores.items() if s >= model.config.relation_threshold}
            needed = {r for r in scores if r not in goal
                      and r[0] in needed_objects and r[1] in needed_objects}
            relations.append({"model": name, "problem": problem.name,
                              "relations": len(scores), "kept": len(kept),
                              "goal": len(goal), "goal kept": len(goal & kept),
                              "needed": len(needed), "needed kept": len(needed & kept),
                              "other kept": len(kept - goal - needed)})
    return pd.DataFrame(objects), pd.DataFrame(relations)


def action_baselines(models: dict[str, TrainedModel | ActionModel], data: Suite,
                     rows: pd.DataFrame, gamma: float, timeout: float) -> pd.DataFrame:
    """Per test problem, what the two action baselines did beyond Table 9's columns: how
    many of the ground operators GNN AG searched when it found its plan and in how many
    attempts; how the policy's walk ended and after how many steps. Both are run once more
    here (they are deterministic), since the table's rows keep no operator counts."""
    plain = rows[rows.method == "plain planner"].set_index("problem")["plan_length"]
    lines = []
    for problem in data.test:
        grounded = actions.action_grounding(data.domain, problem,
                                            models["gnn-ag-blocks-b"].operator_scores, gamma,
                                            timeout)
        walked = actions.follow_policy(data.domain, problem, models["policy-blocks-b"],
                                       timeout=timeout)
        lines.append({"problem": problem.name, "blocks": len(problem.objects),
                      "ground operators": grounded.operators_total,
                      "GNN AG searched": grounded.operators_used,
                      "GNN AG attempts": grounded.iterations,
                      "GNN AG": grounded.reason, "policy": walked.reason,
                      "policy steps": walked.length,
                      "plain planner's plan": plain.get(problem.name)})
    return pd.DataFrame(lines).set_index("problem")


def goal_relations(problem: Problem) -> set[tuple[str, str, str]]:
    """The goal's binary facts as relations (sender, receiver, predicate)."""
    return {(a.args[0], a.args[1], a.predicate) for a in goal_atoms(problem.goal)
            if len(a.args) == 2}


# --- the tables -----------------------------------------------------------------------------

def table9(rows: pd.DataFrame) -> pd.DataFrame:
    """Our summary, with the thesis's time, time std and failure rate beside."""
    ours = experiments.summary(rows)
    ours.index.name = "method"
    thesis, names = thesis_numbers.TABLE_9, thesis_numbers.THESIS_NAMES
    for column, key in (("time (thesis)", "time"), ("time std (thesis)", "time_std"),
                        ("failure rate (thesis)", "fail")):
        ours[column] = [thesis.get(names.get(m, ""), {}).get(key, math.nan)
                        for m in ours.index]
    return ours


def per_problem(rows: pd.DataFrame, column: str, thesis: dict[str, dict[str, float]],
                digits: int) -> str:
    """Tables 10 and 11: one column per test problem, failures as "–", then mean and std
    over the solved problems (as the thesis computes them); the thesis's rows below."""
    problems = list(dict.fromkeys(rows["problem"]))
    short = [f"T{i + 1}" for i in range(len(problems))]
    header = "| model | " + " | ".join(short) + " | mean | std |"
    lines = [header, "|" + "---|" * (len(short) + 3)]
    for method, group in rows.groupby("method", sort=False):
        if method in BASELINES:             # the thesis's Tables 10-11 show models only
            continue
        values = [group[(group.problem == p) & group.solved][column] for p in problems]
        cells = [cell(float(v.iloc[0]), digits) if len(v) else cell(None) for v in values]
        solved = group[group.solved][column].astype(float)
        lines.append(f"| {method} | " + " | ".join(cells)
                     + f" | {cell(solved.mean(), digits)} | {cell(solved.std(ddof=0), digits)} |")
    for name, numbers in thesis.items():
        cells = [cell(numbers.get(t), digits) for t in short]
        lines.append(f"| {name} (thesis) | " + " | ".join(cells)
                     + f" | {cell(numbers.get('mean'), digits)} | "
                     f"{cell(numbers.get('std'), digits)} |")
    names = ", ".join(f"T{i + 1} = {p}" for i, p in enumerate(problems))
    return "\n".join(lines) + f"\n\nOur problems: {names}."
