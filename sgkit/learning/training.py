"""Training object scorers: PLOI's GNN and the GAT (thesis 2.4.2a, 3.2.2).

An object scorer learns object importance as binary node classification: an object is
positive when it belongs to the problem's label set (a sufficient object set, the objects of
a plan, ...; :mod:`.labels`), with the thesis's weighted cross-entropy (:mod:`.loss`); the
GAT adds the same loss over its relation logits. Training is :mod:`.scorer`'s recipe, which
action scorers share: Adam on mini-batches of whole problems, with early stopping on a
held-out validation split (the weights kept are those of the epoch with the lowest
validation loss).

A checkpoint (:meth:`TrainedModel.save`, :mod:`.scorer`) stores the config, the
:class:`~sgkit.learning.graphs.Vocabulary`, the weights and the loss history, so it knows
which domain's names it was trained on; :mod:`.checkpoints` adds the digest of its weights.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Union

import torch
from torch import nn

from ..pddl import Domain, Problem
from ..pddl.model import is_variable
from .graphs import ObjectGraph, Vocabulary, object_graph
from .inference import CHECKPOINT_FORMAT
from .loss import weighted_bce
from .models import make_model
from .scorer import Sample, ScorerModel, TrainConfig, joined, learn, vocabulary_for
from .threads import one_torch_thread

Relation = tuple[str, str, str]                       # (sender, receiver, predicate)
Example = Union[tuple[Domain, Problem, set[str]],
                tuple[Domain, Problem, set[str], set[Relation]]]


@dataclass
class _Sample(Sample):
    """One problem ready for the network: a 0/1 target per node and one per edge."""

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
    return _Sample(*joined(samples), torch.cat([s.edge_targets for s in samples]))


def _loss(network: nn.Module, batch: _Sample, config: TrainConfig) -> torch.Tensor:
    if config.model == "gat":
        objects, relations = network(batch.graph)
        loss = weighted_bce(objects, batch.targets, config.positive_weight)
        if relations.numel():
            loss = loss + weighted_bce(relations, batch.edge_targets, config.positive_weight)
        return loss
    return weighted_bce(network(batch.graph), batch.targets, config.positive_weight)


# --- The trained model ----------------------------------------------------------------------

def _network(config: TrainConfig, vocabulary: Vocabulary) -> nn.Module:
    return make_model(config.model, len(vocabulary.node_feature_names(config.spatial)),
                      len(vocabulary.edge_feature_names(config.spatial)),
                      config.hidden, config.steps, config.heads)


@dataclass
class TrainedModel(ScorerModel):
    """An object scorer: a network with its config and vocabulary."""

    FORMAT = CHECKPOINT_FORMAT
    KIND = "checkpoint"

    @classmethod
    def _restore(cls, data: dict, config: TrainConfig, vocabulary: Vocabulary
                 ) -> "TrainedModel":
        return cls(config, vocabulary, _network(config, vocabulary),
                   list(data.get("history", [])))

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


# --- Training -------------------------------------------------------------------------------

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
    vocabulary = vocabulary_for(examples[0][0], (example[1] for example in examples))
    samples = [_sample(example, vocabulary, config.spatial) for example in examples]
    network, history = learn(lambda: _network(config, vocabulary), samples, _batch,
                             lambda net, batch: _loss(net, batch, config), config,
                             f"training {config.model}", progress)
    return TrainedModel(config, vocabulary, network, history)
