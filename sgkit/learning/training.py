"""Training object scorers, and the checkpoints that carry them (thesis 2.4.2a, 3.2.2).

PLOI learns object importance as binary node classification: an object is positive when it
belongs to the problem's label set (a sufficient object set, the objects of a plan, ...).
Positives are rare and missing one is costly (the planner must retry with a lower
threshold), so the loss weighs the two classes, with the thesis's weighted cross-entropy

    L = -(1/N) sum_n [ lambda p_n log sigmoid(z_n) + (1 - lambda)(1 - p_n) log(1 - sigmoid(z_n)) ]

(averaged rather than summed over nodes, so the step size does not grow with the problem).
The GAT adds the same loss over its relation logits. Training is Adam on mini-batches of
whole problems, with early stopping on a held-out validation split: the weights kept are
those of the epoch with the lowest validation loss.

A checkpoint (:meth:`TrainedModel.save`) is a ``torch.save`` of plain data: the config, the
:class:`~sgkit.learning.graphs.Vocabulary`, the weights and the loss history, so it loads with
``weights_only=True`` and knows which domain's names it was trained on. It also stores a
SHA-256 digest of its weights (:func:`write_checkpoint`): torch reads a file whose tensor
bytes were damaged without complaint, and a scorer with a few wrong weights still plans,
just badly, so a damaged checkpoint would otherwise go unnoticed.
"""

from __future__ import annotations

import argparse
import glob
import math
import random
import re
import sys
import time
import warnings
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Iterator, Sequence, TypeVar, Union

import torch
from torch import nn
from torch.nn.functional import logsigmoid

from ..options import Parser, os_error_line, output_file, positive_int
from ..paths import data_dir
from ..progress import progress as progress_bar
from ..pddl import Domain, Problem
from ..pddl.model import is_variable
from .graphs import (ObjectGraph, Vocabulary, disjoint_union, goal_variables,
                     object_graph)
from .inference import CHECKPOINT_FORMAT, check_checkpoint, damaged_checkpoint, weights_digest
from .models import MODELS, make_model

Relation = tuple[str, str, str]                       # (sender, receiver, predicate)
Example = Union[tuple[Domain, Problem, set[str]],
                tuple[Domain, Problem, set[str], set[Relation]]]
Item = TypeVar("Item")            # what :func:`fit` trains on: a problem's sample(s)
Batch = TypeVar("Batch")          # ... and what a group of them becomes for the network
#: The checkpoints shipped with sgkit (``data/models/`` of the repository, with a README
#: saying which script made each): what notebooks, tests and experiment scripts load.
MODELS_DIR = data_dir() / "models"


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


@dataclass
class _Sample:
    """One problem ready for the network: its graph and a 0/1 target per node and edge."""

    graph: ObjectGraph
    node_targets: torch.Tensor
    edge_targets: torch.Tensor


def _sample(example: Example, vocabulary: Vocabulary, spatial: bool) -> _Sample:
    domain, problem, positives = example[:3]
    graph = object_graph(domain, problem, spatial, vocabulary)
    unknown = set(positives) - set(graph.objects)
    if unknown:
        raise ValueError(f"problem '{problem.name}': labels name unknown objects "
                         f"{', '.join(sorted(unknown))}")
    # A goal variable stands for a goal object, which every label set holds.
    nodes = torch.tensor([float(o in positives or is_variable(o)) for o in graph.objects])
    if len(example) > 3 and example[3] is not None:
        edges = [float(relation in example[3]) for relation in graph.relations]
    else:                                  # no relation labels: both ends important
        edges = [float(s in positives and r in positives) for s, r, _ in graph.relations]
    return _Sample(graph, nodes, torch.tensor(edges))


def _batch(samples: list[_Sample]) -> _Sample:
    return _Sample(disjoint_union([s.graph for s in samples]),
                   torch.cat([s.node_targets for s in samples]),
                   torch.cat([s.edge_targets for s in samples]))


def weighted_bce(logits: torch.Tensor, targets: torch.Tensor,
                 positive_weight: float) -> torch.Tensor:
    """The thesis's weighted binary cross-entropy (2.4.2a), averaged over the items."""
    per_item = (positive_weight * targets * logsigmoid(logits)
                + (1.0 - positive_weight) * (1.0 - targets) * logsigmoid(-logits))
    return -per_item.mean()


def _loss(network: nn.Module, batch: _Sample, config: TrainConfig) -> torch.Tensor:
    if config.model == "gat":
        objects, relations = network(batch.graph)
        loss = weighted_bce(objects, batch.node_targets, config.positive_weight)
        if relations.numel():
            loss = loss + weighted_bce(relations, batch.edge_targets, config.positive_weight)
        return loss
    return weighted_bce(network(batch.graph), batch.node_targets, config.positive_weight)


@contextmanager
def one_torch_thread() -> Iterator[None]:
    """Run torch on one thread, then give the caller back its setting.

    Object graphs are small (hundreds of rows), so each operation is too short to share:
    measured on this 2-core machine under load, a training step took 0.01 s on one thread
    and 0.3-0.5 s on two, which spent their time waiting for each other. So every torch
    loop over small graphs runs inside it: training and inference here, and
    :func:`sgkit.learning.layers.train_node_classifier`.
    """
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


@contextmanager
def reproducible(seed: int) -> Iterator[None]:
    """Seeded, deterministic and on one thread; the caller's settings come back after.

    The global random generator is forked, so training does not disturb the caller's.
    """
    deterministic = torch.are_deterministic_algorithms_enabled()
    torch.use_deterministic_algorithms(True)
    try:
        with one_torch_thread(), torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            yield
    finally:
        torch.use_deterministic_algorithms(deterministic)


# --- The trained model ----------------------------------------------------------------------

def _network(config: TrainConfig, vocabulary: Vocabulary) -> nn.Module:
    return make_model(config.model, len(vocabulary.node_feature_names(config.spatial)),
                      len(vocabulary.edge_feature_names(config.spatial)),
                      config.hidden, config.steps, config.heads)


@dataclass
class TrainedModel:
    """A network with what it needs to be used: its config and vocabulary."""

    config: TrainConfig
    vocabulary: Vocabulary
    network: nn.Module
    history: list[dict] = field(default_factory=list)    # one entry per epoch

    def graph(self, domain: Domain, problem: Problem) -> ObjectGraph:
        """The problem's object graph in this model's layout (checks the domain's names)."""
        return object_graph(domain, problem, self.config.spatial, self.vocabulary)

    def _logits(self, graph: ObjectGraph) -> tuple[torch.Tensor, torch.Tensor | None]:
        self.network.eval()
        with torch.no_grad(), one_torch_thread():
            output = self.network(graph)
        return output if self.config.model == "gat" else (output, None)

    def scores(self, domain: Domain, problem: Problem) -> dict[str, float]:
        """Each object's predicted importance, a probability."""
        graph = self.graph(domain, problem)
        objects, _ = self._logits(graph)
        scores = zip(graph.objects, torch.sigmoid(objects).tolist())
        return {name: score for name, score in scores if not is_variable(name)}

    def relation_scores(self, domain: Domain, problem: Problem) -> dict[Relation, float]:
        """Each binary fact's predicted importance (GAT only).

        A fact in both the init and the goal has two edges; it scores the higher of the two.
        """
        if self.config.model != "gat":
            raise ValueError(f"relation scores need a 'gat' model, this one is "
                             f"'{self.config.model}'")
        graph = self.graph(domain, problem)
        _, relations = self._logits(graph)
        result: dict[Relation, float] = {}
        for relation, score in zip(graph.relations, torch.sigmoid(relations).tolist()):
            result[relation] = max(score, result.get(relation, 0.0))
        return result

    def important_relations(self, domain: Domain, problem: Problem,
                            threshold: float | None = None) -> set[Relation]:
        """The facts scoring at least the relation threshold (the config's by default)."""
        cut = self.config.relation_threshold if threshold is None else threshold
        return {r for r, s in self.relation_scores(domain, problem).items() if s >= cut}

    def save(self, path: str | Path) -> None:
        write_checkpoint({"format": CHECKPOINT_FORMAT, "config": asdict(self.config),
                          "vocabulary": self.vocabulary.to_dict(),
                          "state_dict": self.network.state_dict(), "history": self.history},
                         path)

    @classmethod
    def load(cls, path: str | Path, domain: Domain | None = None) -> "TrainedModel":
        """Read a checkpoint; with ``domain``, also check the model knows its names."""
        data = read_checkpoint(path, CHECKPOINT_FORMAT, "checkpoint")
        with damaged_checkpoint(path):
            config = TrainConfig(**data["config"])
            vocabulary = Vocabulary.from_dict(data["vocabulary"])
            network = _network(config, vocabulary)
            network.load_state_dict(data["state_dict"])
        model = cls(config, vocabulary, network, list(data.get("history", [])))
        if domain is not None:
            vocabulary.check(domain)
        return model


def write_checkpoint(data: dict, path: str | Path) -> None:
    """``torch.save`` ``data`` (plain data with a ``"state_dict"``) and the digest of its
    weights, creating the folder. Every sgkit checkpoint is written here, so every one can
    be checked by :func:`read_checkpoint`; the same data gives the same bytes."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    plain = {key: value for key, value in data.items() if key != "digest"}
    torch.save({**plain, "digest": weights_digest(plain["state_dict"])}, path)


def read_checkpoint(path: str | Path, marker: str, kind: str) -> dict:
    """What a checkpoint file holds, or a one-line ValueError naming the file: missing, not
    a torch file, not an sgkit ``kind`` (its ``"format"`` entry is not ``marker``), or
    weights that do not match the digest :func:`write_checkpoint` stored."""
    return check_checkpoint(unpickle_checkpoint(path), path, marker, kind)


def unpickle_checkpoint(path: str | Path) -> object:
    """``torch.load`` with ``weights_only``: plain data only, never code (a pickle that
    would run code is refused). torch's warnings about foreign pickles are dropped: the
    one-line refusal says all there is to say."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return torch.load(path, map_location="cpu", weights_only=True)
    except FileNotFoundError:
        raise ValueError(f"{path}: no such checkpoint file") from None
    except Exception as error:     # any unpickling failure means: not a checkpoint
        raise ValueError(f"{path}: not an sgkit checkpoint "
                         f"(torch.load failed with {type(error).__name__})") from None


def shipped_model(name: str) -> Path:
    """The path of the shipped checkpoint ``name`` (a file stem such as ``"ploi-blocks-a"``).

    One place knows where the shipped models live, so notebooks (which run from
    ``notebooks/``), tests and scripts (from anywhere) find the same files.
    """
    path = MODELS_DIR / f"{name}.pt"
    if not path.is_file():
        raise FileNotFoundError(f"no shipped checkpoint {path.name} in {MODELS_DIR} "
                                "(see its README.md for the script that makes it)")
    return path


# --- Training -------------------------------------------------------------------------------

def hold_out(items: list[Item], config: TrainConfig) -> tuple[list[Item], list[Item]]:
    """A seeded hold-out: (training, validation), ``validation_fraction`` of the items (the
    problems) held out, none if that rounds to 0."""
    order = list(range(len(items)))
    random.Random(config.seed).shuffle(order)
    held = int(len(items) * config.validation_fraction)
    return [items[i] for i in order[held:]], [items[i] for i in order[:held]]


def train(examples: Sequence[Example], config: TrainConfig = TrainConfig(),
          progress: bool = True) -> TrainedModel:
    """Fit a scorer to labelled problems ``(domain, problem, positives[, relations])``.

    The vocabulary comes from the first example's domain; every other domain must fit it.
    Goal variables become nodes (:mod:`.graphs`) when some training goal has them.
    Without a validation split (too few examples), early stopping watches the training loss.
    ``progress`` shows a bar with one tick per epoch (:mod:`sgkit.progress`).
    """
    if not examples:
        raise ValueError("train needs at least one labelled problem")
    variables = any(goal_variables(example[1].goal) for example in examples)
    vocabulary = Vocabulary.from_domain(examples[0][0], variables)
    samples = [_sample(example, vocabulary, config.spatial) for example in examples]
    training, validation = hold_out(samples, config)
    with reproducible(config.seed):
        network = _network(config, vocabulary)
        history = fit(network, training, validation, _batch,
                      lambda net, batch: _loss(net, batch, config), config,
                      f"training {config.model}", progress)
    return TrainedModel(config, vocabulary, network, history)


def fit(network: nn.Module, training: list[Item], validation: list[Item],
        batch: Callable[[list[Item]], Batch], loss: Callable[[nn.Module, Batch], torch.Tensor],
        config: TrainConfig, description: str, progress: bool = True) -> list[dict]:
    """PLOI's recipe (2.4.2a) for any network and loss; the history, one dict per epoch.

    Adam, each epoch a fresh order of the ``training`` items (problems) in ``batch``-ed
    groups of ``config.batch_size``, and early stopping: after ``config.patience`` epochs
    without a better loss on the ``validation`` items (on the training loss if there are
    none) training stops and ``network`` is left with its best epoch's weights. Call it
    under :func:`reproducible`, after building the network, so that runs repeat exactly.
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


# --- sgkit train ----------------------------------------------------------------------------

LABELS = ("plan", "sufficient", "regression", "pruned-plan")   # labels.LABELERS keys


def problem_paths(spec: str, domain_file: str | Path) -> list[Path]:
    """A folder's or a glob's problem files in numeric order (problem2 before problem10),
    leaving out the domain file."""
    from ..domains.pddlgym import problem_files

    def natural(path: Path) -> list:
        return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", str(path))]

    folder = Path(spec)
    paths = problem_files(folder) if folder.is_dir() else sorted(map(Path, glob.glob(spec)),
                                                                 key=natural)
    domain = Path(domain_file).resolve()
    return [p for p in paths if p.resolve() != domain and p.name != "domain.pddl"]


def _train_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="sgkit train", description="Train an object scorer (PLOI's GNN or the GAT).")
    parser.add_argument("--domain", required=True, help="domain PDDL file")
    parser.add_argument("--problems", required=True, help="folder of problem files, or a glob")
    parser.add_argument("--labels", default="plan", choices=LABELS)
    parser.add_argument("--model", default="gnn", choices=sorted(MODELS))
    parser.add_argument("--spatial", action="store_true", help="pile/height attributes (Blocks)")
    parser.add_argument("--epochs", type=positive_int, default=TrainConfig.epochs)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", required=True, type=output_file, help="checkpoint file to write")
    return parser


def train_command(argv: list[str]) -> int:
    """``sgkit train``: label the problems, train, write the checkpoint. Exit code 0 or 2."""
    from ..pddl import load
    from ..errors import PDDLError

    try:
        args = _train_parser().parse_args(argv)
    except SystemExit as stop:                        # argparse already printed why
        return 0 if stop.code == 0 else 2
    try:
        labeler = _labeler(args.labels)
        paths = problem_paths(args.problems, args.domain)
        if not paths:
            raise ValueError(f"no problem files match {args.problems}")
        start = time.perf_counter()
        examples = []
        for path in progress_bar(paths, desc=f"{args.labels} labels", unit="problem"):
            domain, problem = load(args.domain, path)
            examples.append((domain, problem, set(labeler(domain, problem))))
        label_time = time.perf_counter() - start
        config = TrainConfig(model=args.model, spatial=args.spatial, epochs=args.epochs,
                             seed=args.seed)
        start = time.perf_counter()
        model = train(examples, config)
        model.save(args.out)
    except (PDDLError, ValueError) as error:
        print(f"sgkit: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"sgkit: {os_error_line(error)}", file=sys.stderr)
        return 2
    best = min(model.history, key=lambda h: h["val_loss"] if h["val_loss"] is not None
               else h["train_loss"])
    stopped = (f", stopped early: no better loss in {config.patience} epochs"
               if len(model.history) < config.epochs else "")
    print(f"labelled {len(examples)} problems in {label_time:.1f} s; trained {args.model} for "
          f"{len(model.history)} of {config.epochs} epochs in {time.perf_counter() - start:.1f} s "
          f"(best epoch {best['epoch']}{stopped}); wrote {args.out}")
    return 0


def _labeler(name: str):
    """The labeller ``name`` of sgkit.learning.labels, imported only when needed."""
    try:
        from .labels import LABELERS
    except ImportError as error:
        raise ValueError(f"--labels {name} needs sgkit.learning.labels, which could not be "
                         f"imported ({error})") from None
    if name not in LABELERS:
        raise ValueError(f"sgkit.learning.labels has no '{name}' labeller")
    return LABELERS[name]
