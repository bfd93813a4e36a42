"""Graph representation learning from scratch: shallow embeddings and GNN layers (thesis 2.4.1).

The models PLOI and the thesis train (:mod:`.models`) are built from a few ideas that this
module writes out one at a time, small enough to read in a notebook cell (notebook 06):

* **shallow embeddings** (thesis 2.4.1a): a look-up table with one vector ``z_u`` per node,
  trained so that a decoder of two vectors reconstructs a similarity: the adjacency matrix
  (matrix factorisation, :meth:`ShallowEmbedding.factorization_loss`) or co-occurrence on
  random walks (DeepWalk, :func:`random_walks`, :func:`walk_pairs` and
  :meth:`ShallowEmbedding.random_walk_loss`). Such a table is *transductive*: it has no
  vector for a node it was not trained on, which is why GNNs replaced it;
* **neural message passing** (thesis 2.4.1b), ``h_u' = Upd(h_u, Agg({h_v : v in N(u)}))``:
  :func:`aggregate` and :func:`message_passing` are the generic step, and
  :class:`MessagePassingLayer` its primitive form ``W_s h_u + W_n sum_v h_v + b``;
* :class:`GCNLayer`, Kipf and Welling's graph convolution ``D^-1/2 (A + I) D^-1/2 H W^T``,
  whose normalisation keeps high-degree nodes from dominating;
* :class:`RGCNLayer`, Schlichtkrull et al.'s relational GCN: one weight matrix per relation
  type (scene graphs and PLOI's object graphs are multi-relational), optionally a linear
  combination of a few shared basis matrices;
* :class:`GATLayer`, Velickovic et al.'s graph attention: neighbours weighted by
  ``alpha_uv``, a softmax over ``u``'s neighbours of ``LeakyReLU(a^T [W_a h_u, W_a h_v])``.

Graphs are given as an ``edge_index``, a ``[2, E]`` tensor of (sender, receiver) node
numbers: a message flows from ``edge_index[0, i]`` to ``edge_index[1, i]``, so an undirected
graph lists each edge both ways (:func:`undirected`); :func:`from_networkx` builds the
tensors from a networkx graph such as a :class:`~sgkit.scenegraph.SceneGraph`'s. Working on
edge lists rather than dense matrices keeps every layer ``O(E)``, as in :mod:`.models`, whose
scatter helpers (:func:`~.models.sum_incoming` and friends) are reused here.

The layers return pre-activations: the caller applies ``sigma`` (a ReLU between layers,
nothing after the last one, whose outputs are logits). :class:`Stack` does exactly that,
and :func:`train_node_classifier` fits one to a few labelled nodes.
"""

from __future__ import annotations

import random
from typing import Callable, Hashable, Sequence

import networkx as nx
import torch
from torch import nn
from torch.nn import functional

from .models import mean_incoming, softmax_incoming, sum_incoming
from .threads import one_torch_thread

AGGREGATIONS = ("sum", "mean", "max")


# --- graphs as tensors ------------------------------------------------------------------------

def undirected(edge_index: torch.Tensor) -> torch.Tensor:
    """Every edge in both directions, so messages flow both ways along it."""
    return torch.cat([edge_index, edge_index.flip(0)], dim=1)


def from_networkx(graph: nx.Graph, relation: str | None = None
                  ) -> tuple[list[Hashable], torch.Tensor, torch.Tensor, list[str]]:
    """``(nodes, edge_index, edge_type, relations)`` of a networkx graph.

    Nodes are numbered in the graph's order. An undirected graph gives each edge both ways.
    A directed graph gives each edge forwards and backwards too, but a backward edge is a
    relation of its own (``"in"`` and ``"in (reversed)"``): in a scene graph, what a
    receptacle learns from the apple in it is not what the apple learns from its
    receptacle. ``relation`` names the edge attribute holding the relation type (without
    it every edge has the type ``"edge"``); ``relations[edge_type[i]]`` is edge ``i``'s.
    """
    nodes = list(graph.nodes)
    number = {node: i for i, node in enumerate(nodes)}
    names = [str(data.get(relation, "edge")) if relation else "edge"
             for _, _, data in graph.edges(data=True)]
    pairs = [(number[u], number[v]) for u, v in graph.edges]
    if graph.is_directed():
        names += [f"{name} (reversed)" for name in names]
    else:
        names += names
    pairs += [(v, u) for u, v in pairs]
    relations = list(dict.fromkeys(names))
    type_of = {name: i for i, name in enumerate(relations)}
    edge_index = torch.tensor(pairs, dtype=torch.long).reshape(-1, 2).T.contiguous()
    edge_type = torch.tensor([type_of[name] for name in names], dtype=torch.long)
    return nodes, edge_index, edge_type, relations


# --- shallow embeddings (thesis 2.4.1a) ---------------------------------------------------------

def random_walks(graph: nx.Graph, walks_per_node: int = 10, length: int = 8,
                 seed: int = 0) -> list[list[int]]:
    """DeepWalk's data: uniform random walks from every node, as lists of node numbers
    (numbered in the graph's node order). A walk stops early at a node with no neighbour."""
    rng = random.Random(seed)
    nodes = list(graph.nodes)
    number = {node: i for i, node in enumerate(nodes)}
    neighbours = [[number[v] for v in graph.neighbors(u)] for u in nodes]
    walks = []
    for _ in range(walks_per_node):
        for start in range(len(nodes)):
            walk = [start]
            while len(walk) < length and neighbours[walk[-1]]:
                walk.append(rng.choice(neighbours[walk[-1]]))
            walks.append(walk)
    return walks


def walk_pairs(walks: Sequence[Sequence[int]], window: int = 2) -> torch.Tensor:
    """The training set D of DeepWalk: ``[P, 2]`` pairs (u, v) with v at most ``window``
    steps after u on some walk; each co-occurrence is one pair, so frequent ones weigh more."""
    pairs = [(walk[i], walk[j]) for walk in walks for i in range(len(walk))
             for j in range(i + 1, min(i + window + 1, len(walk)))]
    return torch.tensor(pairs, dtype=torch.long).reshape(-1, 2)


class ShallowEmbedding(nn.Module):
    """A look-up table of node embeddings ``z_u`` and the dot-product decoder
    ``Dec(z_u, z_v) = z_u . z_v``: the encoder of every method in thesis 2.4.1a."""

    def __init__(self, nodes: int, dimensions: int = 2, seed: int = 0) -> None:
        super().__init__()
        generator = torch.Generator().manual_seed(seed)
        self.z = nn.Parameter(0.1 * torch.randn(nodes, dimensions, generator=generator))

    def forward(self) -> torch.Tensor:
        """All pairwise decoder scores, ``Z Z^T``."""
        return self.z @ self.z.T

    def factorization_loss(self, similarity: torch.Tensor) -> torch.Tensor:
        """Matrix factorisation: the squared error of ``Z Z^T`` against ``S`` (e.g. ``A``)."""
        return ((self() - similarity) ** 2).mean()

    def random_walk_loss(self, pairs: torch.Tensor) -> torch.Tensor:
        """DeepWalk's objective, ``-log softmax_v(z_u . z_v)`` averaged over the pairs.

        The softmax runs over all nodes exactly, the ``O(|V|)`` denominator DeepWalk
        approximates with a hierarchical softmax; on a small graph that is affordable.
        """
        return functional.cross_entropy(self()[pairs[:, 0]], pairs[:, 1])


# --- message passing (thesis 2.4.1b) ----------------------------------------------------------

def aggregate(messages: torch.Tensor, receivers: torch.Tensor, nodes: int,
              how: str = "sum") -> torch.Tensor:
    """``Agg``: combine the messages arriving at each node (``sum``, ``mean`` or ``max``).

    Any of the three is *permutation invariant*: a node's neighbours have no order, so the
    result must not depend on the order of the edges. A node without messages gets 0.
    """
    if how == "sum":
        return sum_incoming(messages, receivers, nodes)
    if how == "mean":
        return mean_incoming(messages, receivers, nodes)
    if how == "max":
        index = receivers.unsqueeze(1).expand_as(messages)
        return messages.new_zeros(nodes, messages.shape[1]).scatter_reduce(
            0, index, messages, reduce="amax", include_self=False)
    raise ValueError(f"unknown aggregation '{how}': choose one of {', '.join(AGGREGATIONS)}")


Update = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]


def message_passing(h: torch.Tensor, edge_index: torch.Tensor, update: Update | None = None,
                    how: str = "sum") -> torch.Tensor:
    """One round of neural message passing: every node ``u`` gathers ``Agg`` of its
    neighbours' vectors and combines it with its own, ``Upd(h_u, Agg(...))``.

    ``update`` is a function of (own vectors, aggregated messages); by default the
    aggregate alone, so that ``k`` rounds spread information exactly ``k`` hops.
    """
    senders, receivers = edge_index
    gathered = aggregate(h[senders], receivers, h.shape[0], how)
    return gathered if update is None else update(h, gathered)


class MessagePassingLayer(nn.Module):
    """The primitive GNN layer: ``W_s h_u + W_n Agg({h_v : v in N(u)}) + b``.

    With ``how="sum"`` it is thesis 2.4.1b's first equation, ``H W_s^T + A H W_n^T``; its
    output grows with a node's degree, the bias :class:`GCNLayer` normalises away. With
    ``how="mean"`` it averages instead, as PLOI's aggregator does (:mod:`.models`).

    Assignment 3 has a ``MessagePassingLayer`` too (its solution is in
    ``course/source/assignment3_message_passing_and_ploi_loss/``), and it is a different
    layer on purpose: one step of PLOI's network, edge update then node update over the
    mean of incoming edges (the loop body of :meth:`.models.PLOIGNN.embed`), which students
    write and the grader compares with PLOIGNN's weights. This one is the textbook layer
    that notebook 06 starts from, on plain graphs without edge features.
    """

    def __init__(self, inputs: int, outputs: int, how: str = "sum") -> None:
        super().__init__()
        if how not in AGGREGATIONS:
            raise ValueError(f"unknown aggregation '{how}': choose one of "
                             f"{', '.join(AGGREGATIONS)}")
        self.how = how
        self.self_weight = nn.Linear(inputs, outputs)                     # W_s and b
        self.neighbour_weight = nn.Linear(inputs, outputs, bias=False)    # W_n

    def forward(self, h: torch.Tensor, edge_index: torch.Tensor) -> torch.Tensor:
        return message_passing(h, edge_index, lambda own, gathered: self.self_weight(own)
                               + self.neighbour_weight(gathered), self.how)


def gcn_norm(edge_index: torch.Tensor, nodes: int) -> tuple[torch.Tensor, torch.Tensor]:
    """GCN's edges with a self-loop per node, and each edge's weight ``1/sqrt(d_u d_v)``,
    where ``d`` counts a node's incoming edges, its self-loop included: the entries of
    ``D^-1/2 (A + I) D^-1/2``."""
    loops = torch.arange(nodes).repeat(2, 1)
    edges = torch.cat([edge_index, loops], dim=1)
    degree = torch.bincount(edges[1], minlength=nodes).float()
    senders, receivers = edges
    return edges, degree[senders].rsqrt() * degree[receivers].rsqrt()


def normalized_adjacency(edge_index: torch.Tensor, nodes: int) -> torch.Tensor:
    """The dense matrix ``D^-1/2 (A + I) D^-1/2`` (row = receiver), to print or check
    :class:`GCNLayer` against: the layer itself never builds it."""
    edges, weights = gcn_norm(edge_index, nodes)
    matrix = torch.zeros(nodes, nodes)
    return matrix.index_put_((edges[1], edges[0]), weights, accumulate=True)


class GCNLayer(nn.Module):
    """Kipf and Welling's graph convolution: ``D^-1/2 (A + I) D^-1/2 H W^T + b``.

    The self-loop (``+ I``) lets a node keep its own features with the *same* weights as
    its neighbours' (one matrix ``W`` instead of ``W_s`` and ``W_n``), and the symmetric
    normalisation divides each message by ``sqrt(d_u d_v)``: a hub's sum of ``d_u``
    messages is scaled down by ``sqrt(d_u)``, and a hub's message to each neighbour too,
    so hubs no longer dominate. ``edge_index`` should hold both directions of every edge.
    """

    def __init__(self, inputs: int, outputs: int) -> None:
        super().__init__()
        self.weight = nn.Linear(inputs, outputs, bias=False)
        self.bias = nn.Parameter(torch.zeros(outputs))

    def forward(self, h: torch.Tensor, edge_index: torch.Tensor) -> torch.Tensor:
        nodes = h.shape[0]
        edges, weights = gcn_norm(edge_index, nodes)
        messages = self.weight(h)[edges[0]] * weights.unsqueeze(1)
        return sum_incoming(messages, edges[1], nodes) + self.bias


class RGCNLayer(nn.Module):
    """Schlichtkrull et al.'s relational GCN, thesis 2.4.1b's RGCN equation:
    ``W_s h_u + sum_r sum_{v in N_r(u)} W_r h_v / |N_r(u)| + b``.

    Each relation type ``r`` has its own matrix, so a message along ``in`` is transformed
    differently from one along ``on``. (The thesis's extra ``W_n`` in front of the sum
    multiplies into the ``W_r`` and is left out.) With ``bases=B``, each ``W_r`` is a
    learned combination ``sum_i gamma_ri B_i`` of ``B`` shared matrices: ``B`` matrices and
    ``R x B`` numbers instead of ``R`` matrices, a saving when relations are many.
    """

    def __init__(self, inputs: int, outputs: int, relations: int,
                 bases: int | None = None) -> None:
        super().__init__()
        self.relations = relations
        self.self_weight = nn.Linear(inputs, outputs)                     # W_s and b
        count = relations if bases is None else bases
        self.basis = nn.Parameter(torch.empty(count, inputs, outputs))
        nn.init.xavier_uniform_(self.basis.view(count * inputs, outputs))
        self.coefficients = (None if bases is None else
                             nn.Parameter(torch.randn(relations, bases) / bases ** 0.5))

    def relation_weights(self) -> torch.Tensor:
        """``[R, inputs, outputs]``: every relation's ``W_r`` (from the bases, if any)."""
        if self.coefficients is None:
            return self.basis
        return torch.einsum("rb,bio->rio", self.coefficients, self.basis)

    def forward(self, h: torch.Tensor, edge_index: torch.Tensor,
                edge_type: torch.Tensor) -> torch.Tensor:
        nodes = h.shape[0]
        senders, receivers = edge_index
        messages = torch.einsum("ei,eio->eo", h[senders], self.relation_weights()[edge_type])
        # |N_r(u)|: how many edges of the same relation arrive at the same receiver.
        slot = receivers * self.relations + edge_type
        per_slot = torch.bincount(slot, minlength=nodes * self.relations).float()
        messages = messages / per_slot[slot].unsqueeze(1)
        return self.self_weight(h) + sum_incoming(messages, receivers, nodes)


class GATLayer(nn.Module):
    """Graph attention, thesis 2.4.1b: ``W_s h_u + W_n sum_v alpha_uv h_v + b`` with

    ``alpha_uv = softmax over v in N(u) of LeakyReLU(a^T [W_a h_u, W_a h_v])``.

    The LeakyReLU (Velickovic et al.) matters: without it the receiver's part of the
    score, ``a^T W_a h_u``, is the same for all of ``u``'s neighbours and cancels in the
    softmax, so attention could only look at the senders. With ``heads > 1`` each head has
    its own slice of ``W_a h`` and its own ``a``, and weighs its own slice of the messages
    ``W_n h_v`` (``outputs / heads`` numbers each).

    Why a second GAT besides :class:`.models.GAT`: this is the textbook layer of Velickovic
    et al. (thesis 2.4.1b), small enough to read in notebook 06 and stacked like the other
    layers here, on plain graphs. :class:`.models.GAT` is the thesis's own network (3.2.2)
    that sgkit trains and plans with: it reads object graphs with edge features, scores
    attention with an MLP, and decodes relations as well as objects.
    """

    def __init__(self, inputs: int, outputs: int, heads: int = 1) -> None:
        super().__init__()
        if outputs % heads:
            raise ValueError(f"{outputs} outputs cannot be split over {heads} heads")
        self.heads = heads
        self.self_weight = nn.Linear(inputs, outputs)                     # W_s and b
        self.neighbour_weight = nn.Linear(inputs, outputs, bias=False)    # W_n
        self.project = nn.Linear(inputs, outputs, bias=False)             # W_a
        self.score = nn.Parameter(torch.empty(heads, 2 * (outputs // heads)))   # a, per head
        nn.init.xavier_uniform_(self.score)

    def _split(self, values: torch.Tensor) -> torch.Tensor:
        """``[N, outputs]`` as ``[N, heads, outputs / heads]``."""
        return values.view(values.shape[0], self.heads, -1)

    def attention(self, h: torch.Tensor, edge_index: torch.Tensor) -> torch.Tensor:
        """``alpha``, ``[E, heads]``: each edge's weight among the edges into its receiver
        (for every head, the weights of the edges into a node sum to 1)."""
        senders, receivers = edge_index
        projected = self._split(self.project(h))
        half = projected.shape[2]
        scores = ((projected[receivers] * self.score[:, :half]).sum(-1)
                  + (projected[senders] * self.score[:, half:]).sum(-1))
        return softmax_incoming(functional.leaky_relu(scores, 0.2), receivers, h.shape[0])

    def forward(self, h: torch.Tensor, edge_index: torch.Tensor) -> torch.Tensor:
        senders, receivers = edge_index
        alpha = self.attention(h, edge_index)
        messages = self._split(self.neighbour_weight(h))[senders] * alpha.unsqueeze(2)
        return self.self_weight(h) + sum_incoming(messages.flatten(1), receivers, h.shape[0])


# --- putting layers together --------------------------------------------------------------------

class Stack(nn.Module):
    """Layers applied in turn with a ReLU between them (none after the last: logits).

    Every layer gets the node vectors and the same graph arguments: ``edge_index``, and
    ``edge_type`` too for :class:`RGCNLayer`.
    """

    def __init__(self, *layers: nn.Module) -> None:
        super().__init__()
        self.layers = nn.ModuleList(layers)

    def forward(self, h: torch.Tensor, *graph: torch.Tensor) -> torch.Tensor:
        for i, layer in enumerate(self.layers):
            h = layer(h, *graph)
            if i < len(self.layers) - 1:
                h = torch.relu(h)
        return h


def train_node_classifier(model: nn.Module, features: torch.Tensor,
                          graph: Sequence[torch.Tensor], labels: torch.Tensor,
                          train: torch.Tensor, epochs: int = 100,
                          lr: float = 0.01) -> list[float]:
    """Fit ``model(features, *graph)`` to ``labels`` on the nodes of the mask ``train``
    with Adam and cross-entropy; returns the loss of every epoch.

    This is semi-supervised node classification (Kipf and Welling): the loss sees only the
    labelled nodes, but message passing carries what they teach to the rest of the graph.
    (Seed torch before building the model to make a run reproducible.) It runs on one
    torch thread (:func:`~.threads.one_torch_thread`): on graphs this small, torch's
    default thread pool made it about 20x slower on a busy 2-core machine.
    """
    optimizer = torch.optim.Adam(model.parameters(), lr=lr)
    losses = []
    model.train()
    with one_torch_thread():
        for _ in range(epochs):
            optimizer.zero_grad()
            loss = functional.cross_entropy(model(features, *graph)[train], labels[train])
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
    model.eval()
    return losses
