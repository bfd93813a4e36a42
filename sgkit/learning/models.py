"""The two object scorers: PLOI's graph network and the thesis's graph attention network.

Both read an :class:`~sgkit.learning.graphs.ObjectGraph` and return one logit per object;
``sigmoid(logit)`` is the object's predicted importance (thesis 2.4.2a). Both follow the
*encode-process-decode* pattern of Battaglia et al. (2018): MLPs encode node and edge
features into latent vectors, a core of message passing runs ``steps`` times (three, as in
PLOI: each node then summarises its 4-hop neighbourhood, thesis 3.2.4), and an MLP decodes.
The core's weights are shared between steps, as in Battaglia et al.'s encode-process-decode.

* :class:`PLOIGNN` is thesis 3.2.2's first set of equations: an edge update
  ``e' = NN_e([e, v_r, v_s])``, the mean of each node's incoming edges, a node update
  ``v' = NN_v([v, mean])``.
* :class:`GAT` is the second set: the edge update becomes a pair, an attention weight
  ``alpha = phi_a(v_r, v_s)`` and a message ``b = phi_u(v_s, e)``; a node receives the
  attention-weighted mean of its messages, ``sum(alpha * b) / sum(alpha)``. A second decoder
  scores every edge, so the network also predicts which *relations* matter (Figure 13).

Messages flow both ways along every fact. A fact ``on(x, y)`` is one edge ``x -> y`` in the
graph, but in Blocks the block ``x`` sitting on a goal block is exactly the object whose
importance depends on that fact; so each edge is used twice, forwards and backwards, with
one extra feature saying which (the *arcs* below).
"""

from __future__ import annotations

import torch
from torch import nn

from .graphs import ObjectGraph


def mlp(inputs: int, hidden: int, outputs: int, last_relu: bool = True) -> nn.Sequential:
    """Two linear layers with a ReLU between (and after, for latent vectors)."""
    layers: list[nn.Module] = [nn.Linear(inputs, hidden), nn.ReLU(), nn.Linear(hidden, outputs)]
    return nn.Sequential(*layers, nn.ReLU()) if last_relu else nn.Sequential(*layers)


def arcs(graph: ObjectGraph) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Every edge forwards then backwards: (senders, receivers, features + direction flag)."""
    senders, receivers = graph.edge_index
    count = graph.edge_features.shape[0]
    forward = torch.cat([graph.edge_features, torch.zeros(count, 1)], dim=1)
    backward = torch.cat([graph.edge_features, torch.ones(count, 1)], dim=1)
    return (torch.cat([senders, receivers]), torch.cat([receivers, senders]),
            torch.cat([forward, backward]))


def sum_incoming(values: torch.Tensor, receivers: torch.Tensor, nodes: int) -> torch.Tensor:
    """Row ``i``: the sum of ``values`` over the arcs whose receiver is node ``i``."""
    return values.new_zeros(nodes, values.shape[1]).index_add_(0, receivers, values)


def mean_incoming(values: torch.Tensor, receivers: torch.Tensor, nodes: int) -> torch.Tensor:
    """PLOI's aggregator rho: the mean over incoming arcs (0 for a node without any)."""
    count = torch.bincount(receivers, minlength=nodes).clamp(min=1)
    return sum_incoming(values, receivers, nodes) / count.unsqueeze(1)


def softmax_incoming(scores: torch.Tensor, receivers: torch.Tensor, nodes: int) -> torch.Tensor:
    """``exp(score)`` normalised over each receiver's incoming arcs, per column (head).

    Subtracting each receiver's largest score first changes nothing mathematically and
    keeps ``exp`` from overflowing.
    """
    index = receivers.unsqueeze(1).expand_as(scores)
    largest = scores.new_full((nodes, scores.shape[1]), -torch.inf)
    largest = largest.scatter_reduce(0, index, scores, reduce="amax").detach()
    weights = torch.exp(scores - largest[receivers])
    return weights / sum_incoming(weights, receivers, nodes)[receivers]


class PLOIGNN(nn.Module):
    """PLOI's encode-process-decode graph network: one importance logit per object."""

    def __init__(self, node_features: int, edge_features: int, hidden: int = 32,
                 steps: int = 3) -> None:
        super().__init__()
        self.steps = steps
        self.encode_node = mlp(node_features, hidden, hidden)
        self.encode_edge = mlp(edge_features + 1, hidden, hidden)    # + direction flag
        self.update_edge = mlp(3 * hidden, hidden, hidden)           # [e, v_receiver, v_sender]
        self.update_node = mlp(2 * hidden, hidden, hidden)           # [v, mean incoming e]
        self.decode = mlp(hidden, hidden, 1, last_relu=False)

    def embed(self, graph: ObjectGraph) -> torch.Tensor:
        """Each node's latent vector [N, hidden] after encoding and message passing: what
        the decoder reads (and what :mod:`.actions` decodes into action scores instead)."""
        senders, receivers, features = arcs(graph)
        nodes = graph.num_nodes
        v, e = self.encode_node(graph.node_features), self.encode_edge(features)
        for _ in range(self.steps):
            e = self.update_edge(torch.cat([e, v[receivers], v[senders]], dim=1))
            v = self.update_node(torch.cat([v, mean_incoming(e, receivers, nodes)], dim=1))
        return v

    def forward(self, graph: ObjectGraph) -> torch.Tensor:
        return self.decode(self.embed(graph)).squeeze(1)


class GAT(nn.Module):
    """The thesis's graph attention network (3.2.2): object logits and relation logits.

    ``phi_a`` is an MLP on ``[v_r, v_s]`` with one output per attention head. (The linear
    score ``a^T [W v_r, W v_s]`` of Velickovic et al., thesis 2.4.1b, is its one-layer special
    case; there the receiver's term is the same for all its arcs and cancels in the
    normalisation, so attention could only look at senders.) With several heads, each head
    weighs its own slice of the message vector.

    It is not a stack of :class:`.layers.GATLayer`, the textbook layer notebook 06 teaches:
    the thesis's network adds edge features and messages ``phi_u(v_s, e)``, an MLP for the
    attention, and a decoder of relations, which a layer over plain graphs has no place for.
    """

    def __init__(self, node_features: int, edge_features: int, hidden: int = 32,
                 steps: int = 3, heads: int = 1) -> None:
        super().__init__()
        if hidden % heads:
            raise ValueError(f"hidden size {hidden} is not divisible by {heads} heads")
        self.steps, self.heads = steps, heads
        self.encode_node = mlp(node_features, hidden, hidden)
        self.encode_edge = mlp(edge_features + 1, hidden, hidden)
        self.attention = mlp(2 * hidden, hidden, heads, last_relu=False)   # phi_a(v_r, v_s)
        self.message = mlp(2 * hidden, hidden, hidden)                     # phi_u(v_s, e)
        self.update_node = mlp(2 * hidden, hidden, hidden)                 # [v, weighted mean]
        self.decode_node = mlp(hidden, hidden, 1, last_relu=False)
        self.decode_edge = mlp(3 * hidden, hidden, 1, last_relu=False)     # [e, v_s, v_r]

    def forward(self, graph: ObjectGraph) -> tuple[torch.Tensor, torch.Tensor]:
        """Object logits [N] and relation logits [E], one per edge of ``graph``."""
        senders, receivers, features = arcs(graph)
        nodes = graph.num_nodes
        v, e = self.encode_node(graph.node_features), self.encode_edge(features)
        for _ in range(self.steps):
            alpha = softmax_incoming(self.attention(torch.cat([v[receivers], v[senders]], dim=1)),
                                     receivers, nodes)
            b = self.message(torch.cat([v[senders], e], dim=1))
            weighted = alpha.repeat_interleave(b.shape[1] // self.heads, dim=1) * b
            v = self.update_node(torch.cat([v, sum_incoming(weighted, receivers, nodes)], dim=1))
            e = b
        facts = graph.edge_index.shape[1]            # the forward arcs are the graph's edges
        forward_senders, forward_receivers = senders[:facts], receivers[:facts]
        relations = self.decode_edge(torch.cat([e[:facts], v[forward_senders],
                                                v[forward_receivers]], dim=1))
        return self.decode_node(v).squeeze(1), relations.squeeze(1)


MODELS = {"gnn": PLOIGNN, "gat": GAT}


def make_model(name: str, node_features: int, edge_features: int, hidden: int = 32,
               steps: int = 3, heads: int = 1) -> nn.Module:
    """A fresh model by name: ``gnn`` (PLOI) or ``gat`` (the thesis's)."""
    if name not in MODELS:
        raise ValueError(f"unknown model '{name}' (choose from {', '.join(MODELS)})")
    if name == "gat":
        return GAT(node_features, edge_features, hidden, steps, heads)
    return PLOIGNN(node_features, edge_features, hidden, steps)
