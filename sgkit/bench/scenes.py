"""Learning to plan on scene graphs: PLOI on SGPlan test-unseen tasks and on houses (issue 5).

The thesis trained its object scorers on Blocks only (4.2) and left scene graphs, where
most objects of a room are irrelevant to a task, to future work (5). This module holds that
experiment's parts a notebook can call: the two suites (:func:`sgplan_suite`,
:func:`house_suite`, with :func:`rearrangement` for Taskography's Rearrangement(k) beyond
the default house tasks), the checkpoints' training (:func:`train_checkpoint`), the methods
compared (:func:`methods`) and the measurement (:func:`measure`).
``benchmarks/learning_scenes.py`` runs them and writes the report.
"""

from __future__ import annotations

import os
import random
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..domains import house, sgplan
from ..domains.house.tasks import house_name, house_seed, shared_house, targets
from ..learning.guidance import knn_scorer, pruning_scorer, random_scorer
from ..learning.labels import plan_objects, pruned_plan_objects
from ..learning.training import TrainConfig, TrainedModel, train
from ..pddl import Domain, Problem
from ..progress import progress
from . import experiments

SEED = 0
CONFIG = TrainConfig(model="gnn", hidden=32, steps=3, epochs=200, patience=20, seed=SEED)
# SGPlan train tasks per task type. Labelling is fast (plans on rooms take milliseconds), and
# with 6 a type (42 tasks) PLOI needed 7.0 attempts on average; with 30 (210 tasks), 3.8.
SGPLAN_TRAIN_PER_TYPE = 30


# --- the problems ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Scenes:
    """One suite: a domain, its test problems with their task types, its training problems."""

    name: str
    domain: Domain
    test: list[Problem]
    task_type: dict[str, str]          # test problem name -> task type
    train: list[Problem]


def sgplan_suite(per_type: int, train_per_type: int, codes: tuple[str, ...]) -> Scenes:
    """Test-unseen: the first ``per_type`` tasks of each type; train: the first train ones."""
    def problems(split: str, count: int) -> list[tuple[str, Problem]]:
        specs = [sgplan.make_spec(SEED, split, code, i) for code in codes for i in range(count)]
        return [(spec.task_type, sgplan.task_problem(spec)) for spec in specs]
    test = problems("test-unseen", per_type)
    return Scenes("SGPlan test-unseen", sgplan.sgplan_domain(), [p for _, p in test],
                  {p.name: code for code, p in test},
                  [p for _, p in problems("train", train_per_type)])


def rearrangement(split: str, index: int, k: int) -> Problem:
    """Rearrangement(k) in house ``index`` (mod the split's houses) of ``split``.

    The default house task set stops at k = 5; this draws a start and k moves the way
    :func:`sgkit.domains.house.make_spec` does, from a seed string naming the task.
    """
    number = index % house.HOUSES[split]
    home = shared_house(house_name(split, number), split, house_seed(SEED, split, number))
    rng = random.Random(f"learning_scenes/{SEED}/{split}/rearrangement-{k}/{index}")
    start = rng.choice(home.nodes("place"))
    options = targets(home)
    items = rng.sample([i for i in home.nodes("object") if options[i]], k)
    moves = tuple((item, rng.choice(options[item])) for item in items)
    return house.house_problem(home, start, moves, 1,
                               f"{split}-rearrangement-{k}-{index:03d}")


def house_suite(rearrangements: int, couriers: int, train_per_type: int, k: int = 10,
                courier: str = "courier-3-6") -> Scenes:
    """Test houses: Rearrangement(k) tasks and default Courier tasks; train: the default
    train tasks of every type."""
    test = [(f"Rearrangement({k})", rearrangement("test", i, k)) for i in range(rearrangements)]
    test += [(house.TASK_TYPES[courier].title,
              house.task_problem(house.make_spec(SEED, "test", courier, i)))
             for i in range(couriers)]
    train_specs = [house.make_spec(SEED, "train", kind, i) for kind in house.TASK_TYPES
                   for i in range(train_per_type)]
    return Scenes("Houses", house.house_domain(), [p for _, p in test],
                  {p.name: kind for kind, p in test},
                  [house.task_problem(s) for s in train_specs])


# --- training -------------------------------------------------------------------------------

def label(domain: Domain, problem: Problem, via_pruning: bool) -> set[str]:
    """Plan labels (the objects a plan acts on, and the goal's); ``via_pruning`` finds the
    plan on the SCRUB-pruned problem and checks it on the full problem first."""
    return pruned_plan_objects(domain, problem) if via_pruning else plan_objects(domain, problem)


def train_checkpoint(scenes: Scenes, path: Path, via_pruning: bool, epochs: int) -> dict:
    """Label the suite's training problems, train PLOI's GNN, save it; the figures."""
    load = os.getloadavg()[0]
    start = time.perf_counter()
    examples = [(scenes.domain, p, label(scenes.domain, p, via_pruning))
                for p in progress(scenes.train, desc=f"labels for {path.name}",
                                   unit="problem")]
    labelled = time.perf_counter()
    config = TrainConfig(**{**CONFIG.__dict__, "epochs": epochs})
    model = train(examples, config)
    model.save(path)
    return {"checkpoint": path.name, "problems": len(examples),
            "label_s": labelled - start, "train_s": time.perf_counter() - labelled,
            "epochs": len(model.history), "load": load}


# --- the methods ----------------------------------------------------------------------------

def methods(model: TrainedModel, gamma: float) -> dict[str, experiments.Method]:
    """The rows of the comparison: plain, SCRUB, the incremental planner guided by random,
    K-NN and PLOI scores, PLOI hierarchical, and the goal agenda with PLOI's and SCRUB's."""
    return {
        "plain": experiments.plain(),
        "SCRUB": experiments.pruned(),
        "random": experiments.guided(random_scorer(SEED), gamma=gamma),
        "K-NN": experiments.guided(knn_scorer(), gamma=gamma),
        "PLOI": experiments.guided(model.scores, gamma=gamma),
        "PLOI hierarchical": experiments.guided(model.scores, "hierarchical", gamma=gamma),
        "PLOI goal agenda": experiments.agenda(model.scores, gamma=gamma),
        "SCRUB goal agenda": experiments.agenda(pruning_scorer(), gamma=gamma),
    }


def measure(scenes: Scenes, model: TrainedModel, gamma: float, timeout: float) -> pd.DataFrame:
    """Every method on every test problem of ``scenes``: one row each, with the suite, the
    task type, the problem's object count and the load average at the start."""
    load = os.getloadavg()[0]
    rows = experiments.run(methods(model, gamma), scenes.domain, scenes.test, timeout)
    rows.insert(0, "suite", scenes.name)
    rows.insert(2, "task_type", rows["problem"].map(scenes.task_type))
    rows.insert(4, "objects", rows["objects_total"])
    rows["load"] = load
    return rows
