"""What object scorers and action scorers share: samples, training, checkpoints (thesis 2.4.2a).

An object scorer (:mod:`.training`: PLOI's GNN, the GAT of 3.2.2) gives each object of a
problem, and the GAT each relation, a probability of mattering; an action scorer
(:mod:`.actions`: Table 9's GNN AG and POLICY) gives one to each ground action. Both read
PLOI's object graph, and apart from what they score they are the same, written once here:

* a :class:`Sample` is a problem's graph with a 0/1 target per item it scores; a batch of
  problems is one sample over the disjoint union of their graphs (:func:`joined`);
* :func:`learn` is the recipe both train with: Adam on mini-batches of whole problems, with
  early stopping on a held-out validation split (:func:`fit`, :func:`hold_out`), seeded so
  that runs repeat exactly; :class:`TrainConfig` is everything that decides it;
* a :class:`ScorerModel` is a trained network with its config and the
  :class:`~sgkit.learning.graphs.Vocabulary` of the domain it was trained on: it writes
  and reads its checkpoint (:mod:`.checkpoints`: plain data and the SHA-256 digest of the
  weights) and refuses a domain whose names it does not know.
"""

from __future__ import annotations

import math
import random
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import ClassVar, TypeVar

import torch
from torch import nn

from ..pddl import Domain, Problem
from ..progress import progress as progress_bar
from .checkpoints import read_checkpoint, write_checkpoint
from .graphs import ObjectGraph, Vocabulary, disjoint_union, goal_variables, object_graph
from .inference import damaged_checkpoint
from .models import MODELS
from .threads import reproducible

Item = TypeVar("Item")            # what :func:`fit` trains on: a problem's sample(s)
Batch = TypeVar("Batch")          # ... and what a group of them becomes for the network
Model = TypeVar("Model", bound="ScorerModel")


@dataclass(frozen=True)
class TrainConfig:
    """Everything that decides a trained model; stored in its checkpoint."""

    model: str = "gnn"                 # "gnn" (PLOI) or "gat" (thesis 3.2.2)
    spatial: bool = False              # thesis 3.2.4's pile/height attributes (Blocks)
    hidden: int = 32
    steps: int = 3                     # message-passing steps
    heads: int = 1                     # attention heads (GAT)
    lr: float = 1e-3
    epochs: int = 300
    batch_size: int = 8                # problems per Adam step
    patience: int = 30                 # epochs without a better validation loss
    validation_fraction: float = 0.2
    positive_weight: float = 0.7       # lambda: 0.7 balances 3 positives in 10 objects
    relation_threshold: float = 0.5    # GAT: relations scoring below this can be dropped
    seed: int = 0

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ValueError(f"unknown model '{self.model}' (choose from {', '.join(MODELS)})")
        if min(self.epochs, self.batch_size, self.patience, self.hidden, self.steps) < 1:
            raise ValueError("epochs, batch_size, patience, hidden and steps must be at least 1")
        if not 0.0 < self.positive_weight < 1.0:
            raise ValueError(f"positive_weight is lambda in (0, 1), got {self.positive_weight}")
        if not 0.0 <= self.validation_fraction < 1.0:
            raise ValueError(f"validation_fraction must be in [0, 1), got "
                             f"{self.validation_fraction}")


# --- Samples --------------------------------------------------------------------------------

@dataclass
class Sample:
    """A problem's graph ready for a network and a 0/1 target per item it scores (a batch:
    the disjoint union of many graphs and their targets in the same order)."""

    graph: ObjectGraph
    targets: torch.Tensor


def joined(samples: list[Sample]) -> tuple[ObjectGraph, torch.Tensor]:
    """The samples' graphs as one graph and their targets, for a batch."""
    return (disjoint_union([s.graph for s in samples]),
            torch.cat([s.targets for s in samples]))


def vocabulary_for(domain: Domain, problems: Iterable[Problem]) -> Vocabulary:
    """The vocabulary of ``domain``; goal variables become nodes (:mod:`.graphs`) when some
    training goal has them."""
    return Vocabulary.from_domain(domain, any(goal_variables(p.goal) for p in problems))


# --- Training -------------------------------------------------------------------------------

def hold_out(items: list[Item], config: TrainConfig) -> tuple[list[Item], list[Item]]:
    """A seeded hold-out: (training, validation), ``validation_fraction`` of the items (the
    problems) held out, none if that rounds to 0."""
    order = list(range(len(items)))
    random.Random(config.seed).shuffle(order)
    held = int(len(items) * config.validation_fraction)
    return [items[i] for i in order[held:]], [items[i] for i in order[:held]]


def learn(network: Callable[[], nn.Module], items: list[Item],
          batch: Callable[[list[Item]], Batch], loss: Callable[[nn.Module, Batch], torch.Tensor],
          config: TrainConfig, description: str, progress: bool = True
          ) -> tuple[nn.Module, list[dict]]:
    """A network built by ``network`` and :func:`fit` on a :func:`hold_out` of the items,
    seeded by the config: the trained network and its history, one dict per epoch."""
    training, validation = hold_out(items, config)
    with reproducible(config.seed):
        built = network()
        history = fit(built, training, validation, batch, loss, config, description, progress)
    return built, history


def fit(network: nn.Module, training: list[Item], validation: list[Item],
        batch: Callable[[list[Item]], Batch], loss: Callable[[nn.Module, Batch], torch.Tensor],
        config: TrainConfig, description: str, progress: bool = True) -> list[dict]:
    """PLOI's recipe (2.4.2a) for any network and loss; the history, one dict per epoch.

    Adam, each epoch a fresh order of the ``training`` items (problems) in ``batch``-ed
    groups of ``config.batch_size``, and early stopping: after ``config.patience`` epochs
    without a better loss on the ``validation`` items (on the training loss if there are
    none) training stops and ``network`` is left with its best epoch's weights. Call it
    under :func:`~.threads.reproducible`, after building the network, so that runs repeat
    exactly (:func:`learn` does both). ``progress`` shows a bar with one tick per epoch.
    """
    held_out = batch(validation) if validation else None
    optimizer = torch.optim.Adam(network.parameters(), lr=config.lr)
    shuffle = torch.Generator().manual_seed(config.seed)
    history: list[dict] = []
    best_loss, best_state, best_epoch, stale = math.inf, None, 0, 0
    bar = progress_bar(total=config.epochs, desc=description, unit="epoch",
                       disable=not progress)
    for epoch in range(1, config.epochs + 1):
        network.train()
        order = torch.randperm(len(training), generator=shuffle).tolist()
        losses = []
        for start in range(0, len(order), config.batch_size):
            group = [training[i] for i in order[start:start + config.batch_size]]
            step = loss(network, batch(group))
            optimizer.zero_grad()
            step.backward()
            optimizer.step()
            losses.append(step.item())
        train_loss = sum(losses) / len(losses)
        network.eval()
        with torch.no_grad():
            val_loss = loss(network, held_out).item() if held_out is not None else None
        history.append({"epoch": epoch, "train_loss": train_loss, "val_loss": val_loss})
        watched = train_loss if val_loss is None else val_loss
        bar.set_postfix(loss=f"{train_loss:.4f}", refresh=False,
                        val=f"{val_loss:.4f}" if val_loss is not None else "-")
        bar.update()
        if watched < best_loss - 1e-6:
            best_loss, best_epoch, stale = watched, epoch, 0
            best_state = {k: v.clone() for k, v in network.state_dict().items()}
        else:
            stale += 1
            if stale >= config.patience:      # end the bar at 100% of what ran, and say why
                bar.total = epoch
                bar.set_postfix_str(f"stopped early: no better loss in {config.patience} "
                                    f"epochs; kept epoch {best_epoch}", refresh=False)
                break
    bar.close()
    network.load_state_dict(best_state)
    return history


# --- The trained model ----------------------------------------------------------------------

@dataclass
class ScorerModel(ABC):
    """A trained network with what it needs to be used: its config and vocabulary.

    A subclass names its checkpoint format (``FORMAT``, ``KIND`` for messages), rebuilds
    its network from a checkpoint's data (:meth:`_restore`) and may add entries to the
    checkpoint (:meth:`_header`, before the config; :meth:`_layout`, before the weights).
    """

    FORMAT: ClassVar[str]
    KIND: ClassVar[str]

    config: TrainConfig
    vocabulary: Vocabulary
    network: nn.Module
    history: list[dict] = field(default_factory=list)    # one entry per epoch

    def graph(self, domain: Domain, problem: Problem) -> ObjectGraph:
        """The problem's object graph in this model's layout (checks the domain's names)."""
        return object_graph(domain, problem, self.config.spatial, self.vocabulary)

    def check(self, domain: Domain) -> None:
        """Raise ValueError when ``domain`` has a type or predicate this model lacks."""
        self.vocabulary.check(domain)

    def _header(self) -> dict:
        return {}

    def _layout(self) -> dict:
        return {}

    def save(self, path: str | Path) -> None:
        write_checkpoint({"format": self.FORMAT, **self._header(), "config": asdict(self.config),
                          "vocabulary": self.vocabulary.to_dict(), **self._layout(),
                          "state_dict": self.network.state_dict(), "history": self.history},
                         path)

    @classmethod
    @abstractmethod
    def _restore(cls: type[Model], data: dict, config: TrainConfig,
                 vocabulary: Vocabulary) -> Model:
        """The model a checkpoint's ``data`` describes, with a freshly built network."""

    @classmethod
    def load(cls: type[Model], path: str | Path, domain: Domain | None = None) -> Model:
        """Read a checkpoint; with ``domain``, also check the model knows its names.

        Every error is one line naming the file (:func:`~.checkpoints.read_checkpoint`).
        """
        data = read_checkpoint(path, cls.FORMAT, cls.KIND)
        with damaged_checkpoint(path):
            model = cls._restore(data, TrainConfig(**data["config"]),
                                 Vocabulary.from_dict(data["vocabulary"]))
            model.network.load_state_dict(data["state_dict"])
        if domain is not None:
            model.check(domain)
        return model
