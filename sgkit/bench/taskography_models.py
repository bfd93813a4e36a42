"""The PLOI checkpoints of the Taskography domains and how they are trained (thesis 5).

One checkpoint per domain, ``data/models/ploi-<domain>.pt``, trained on the first
:data:`~sgkit.learning.suites.TASKOGRAPHY_TRAIN` problems of its train split (a seeded fifth
of them held out for validation, as :func:`~sgkit.learning.training.train` does). Labels
are the objects of a plan found on the SCRUB-pruned problem one goal fact at a time and
checked on the full problem (``pruned-plan`` labels with ``agenda=True``): a Gibson
building is too large to label with the plain planner. Training is deterministic (one
thread, a fixed seed), so :func:`train_domain` on the committed data gives the shipped
file byte for byte; ``benchmarks/taskography.py --train`` writes the eight.
"""

from __future__ import annotations

import os
import time

from ..learning.labels import examples
from ..learning.suites import taskography_suite
from ..learning.training import TrainConfig, TrainedModel, train

CONFIG = TrainConfig(model="gnn", hidden=32, steps=3, epochs=200, patience=20, seed=0)
#: Seconds the labeller may plan one problem. A lifted goal ("some clock on some couch")
#: makes SCRUB keep every item of its classes, and a few such problems are not labelled
#: within it: they are left out (the "problems" figure says how many were used).
LABEL_TIMEOUT = 60.0


def train_domain(name: str) -> tuple[TrainedModel, dict]:
    """Label the training problems of one Taskography domain and train its checkpoint;
    the model and its figures (problems used, mean positives and objects, seconds)."""
    suite = taskography_suite(name)
    start = time.perf_counter()
    labelled = examples(suite.domain, suite.train, "pruned-plan", skip_unlabelled=True,
                        agenda=True, timeout=LABEL_TIMEOUT)
    labelled_at = time.perf_counter()
    model = train(labelled, CONFIG)
    return model, {"domain": name, "checkpoint": f"ploi-{name}.pt",
                   "problems": len(labelled),
                   "positives": sum(len(p) for _, _, p in labelled) / len(labelled),
                   "objects": sum(len(pr.objects) for _, pr, _ in labelled) / len(labelled),
                   "label_s": round(labelled_at - start, 1),
                   "train_s": round(time.perf_counter() - labelled_at, 1),
                   "epochs": len(model.history), "load": os.getloadavg()[0]}
