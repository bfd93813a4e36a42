"""The losses object and action scorers train with (thesis 2.4.2a).

PLOI learns object importance as binary node classification: an object is positive when it
belongs to the problem's label set (a sufficient object set, the objects of a plan, ...).
Positives are rare and missing one is costly (the planner must retry with a lower
threshold), so the loss weighs the two classes, with the thesis's weighted cross-entropy

    L = -(1/N) sum_n [ lambda p_n log sigmoid(z_n) + (1 - lambda)(1 - p_n) log(1 - sigmoid(z_n)) ]

(averaged rather than summed over nodes, so the step size does not grow with the problem).
The GAT adds the same loss over its relation logits, GNN AG over ground actions
(:mod:`.actions`). A policy chooses one action among those applicable in a state, so it
learns with the cross-entropy of that choice instead (:func:`choice_loss`).
"""

from __future__ import annotations

import math

import torch
from torch.nn.functional import logsigmoid


def weighted_bce(logits: torch.Tensor, targets: torch.Tensor,
                 positive_weight: float) -> torch.Tensor:
    """The thesis's weighted binary cross-entropy (2.4.2a), averaged over the items."""
    per_item = (positive_weight * targets * logsigmoid(logits)
                + (1.0 - positive_weight) * (1.0 - targets) * logsigmoid(-logits))
    return -per_item.mean()


def choice_loss(logits: torch.Tensor, targets: torch.Tensor,
                segments: torch.Tensor) -> torch.Tensor:
    """Cross-entropy of a choice among each segment's rows, averaged over the segments.

    ``segments[i]`` says which choice (state) row ``i`` belongs to, ``targets`` is 1 on the
    row chosen in each segment. Per segment this is ``logsumexp(logits) - logit(chosen)``:
    the softmax over the applicable actions, written with each segment's largest logit
    subtracted first so that ``exp`` cannot overflow.
    """
    count = int(segments.max()) + 1
    largest = logits.new_full((count,), -math.inf).scatter_reduce(
        0, segments, logits, reduce="amax").detach()
    total = logits.new_zeros(count).index_add_(0, segments, torch.exp(logits - largest[segments]))
    chosen = logits.new_zeros(count).index_add_(0, segments, logits * targets)
    return (largest + torch.log(total) - chosen).mean()
