"""The from-scratch graph learning layers of sgkit.learning.layers (thesis 2.4.1)."""

from __future__ import annotations

import networkx as nx
import pytest
import torch

from sgkit.learning.layers import (GATLayer, GCNLayer, MessagePassingLayer, RGCNLayer,
                                   ShallowEmbedding, Stack, aggregate, from_networkx,
                                   message_passing, normalized_adjacency, random_walks,
                                   train_node_classifier, undirected, walk_pairs)
from sgkit.learning.threads import one_torch_thread


@pytest.fixture(autouse=True)
def one_thread():
    """Tiny tensors: torch's thread pool only costs time on a busy machine."""
    with one_torch_thread():
        yield


def path(n: int) -> torch.Tensor:
    """The undirected path 0 - 1 - ... - n-1."""
    return undirected(torch.tensor([list(range(n - 1)), list(range(1, n))]))


def dense(edge_index: torch.Tensor, nodes: int) -> torch.Tensor:
    """A[receiver, sender] = number of edges."""
    matrix = torch.zeros(nodes, nodes)
    return matrix.index_put_((edge_index[1], edge_index[0]), torch.ones(edge_index.shape[1]),
                             accumulate=True)


# --- graphs as tensors -----------------------------------------------------------------------

def test_from_networkx_undirected_lists_every_edge_both_ways():
    nodes, edge_index, edge_type, relations = from_networkx(nx.path_graph(["a", "b", "c"]))
    assert nodes == ["a", "b", "c"]
    assert sorted(map(tuple, edge_index.T.tolist())) == [(0, 1), (1, 0), (1, 2), (2, 1)]
    assert relations == ["edge"] and edge_type.tolist() == [0, 0, 0, 0]


def test_from_networkx_directed_gives_reversed_edges_their_own_relation():
    graph = nx.DiGraph()
    graph.add_edge("fridge", "apple", relation="in")
    graph.add_edge("table", "cup", relation="on")
    nodes, edge_index, edge_type, relations = from_networkx(graph, relation="relation")
    assert relations == ["in", "on", "in (reversed)", "on (reversed)"]
    named = {(nodes[s], nodes[r]): relations[t]
             for (s, r), t in zip(edge_index.T.tolist(), edge_type.tolist())}
    assert named == {("fridge", "apple"): "in", ("table", "cup"): "on",
                     ("apple", "fridge"): "in (reversed)", ("cup", "table"): "on (reversed)"}


def test_from_networkx_of_a_scene_graph_keeps_its_relations():
    from sgkit.scenegraph import load_room

    room = load_room(1)
    nodes, edge_index, edge_type, relations = from_networkx(room.graph, relation="relation")
    assert len(nodes) == len(room)
    assert edge_index.shape == (2, 2 * room.graph.number_of_edges())
    assert {"at", "in room", "at (reversed)"} <= set(relations)


# --- shallow embeddings ------------------------------------------------------------------------

def test_random_walks_follow_edges_and_have_the_asked_length():
    graph = nx.karate_club_graph()
    walks = random_walks(graph, walks_per_node=3, length=6, seed=1)
    assert len(walks) == 3 * graph.number_of_nodes()
    assert all(len(walk) == 6 for walk in walks)
    assert all(graph.has_edge(u, v) for walk in walks for u, v in zip(walk, walk[1:]))
    assert walks == random_walks(graph, walks_per_node=3, length=6, seed=1)


def test_a_walk_stops_at_a_node_without_neighbours():
    graph = nx.Graph()
    graph.add_nodes_from([0, 1])
    assert random_walks(graph, walks_per_node=1, length=5) == [[0], [1]]


def test_walk_pairs_are_the_co_occurrences_within_the_window():
    pairs = walk_pairs([[0, 1, 2, 3]], window=2)
    assert sorted(map(tuple, pairs.tolist())) == [(0, 1), (0, 2), (1, 2), (1, 3), (2, 3)]


def test_shallow_embeddings_learn_to_reconstruct_the_adjacency_matrix():
    graph = nx.karate_club_graph()
    adjacency = torch.tensor(nx.to_numpy_array(graph), dtype=torch.float32)
    embedding = ShallowEmbedding(len(graph), dimensions=8, seed=0)
    before = embedding.factorization_loss(adjacency).item()
    optimizer = torch.optim.Adam(embedding.parameters(), lr=0.05)
    for _ in range(200):
        optimizer.zero_grad()
        loss = embedding.factorization_loss(adjacency)
        loss.backward()
        optimizer.step()
    assert loss.item() < 0.5 * before


def test_random_walk_loss_prefers_embeddings_that_put_walk_neighbours_close():
    pairs = torch.tensor([[0, 1], [1, 0], [2, 3], [3, 2]])
    embedding = ShallowEmbedding(4, dimensions=2)
    with torch.no_grad():
        embedding.z.copy_(torch.tensor([[3.0, 0], [3.0, 0], [0, 3.0], [0, 3.0]]))
    aligned = embedding.random_walk_loss(pairs).item()
    with torch.no_grad():
        embedding.z.copy_(torch.tensor([[3.0, 0], [0, 3.0], [3.0, 0], [0, 3.0]]))
    assert aligned < embedding.random_walk_loss(pairs).item()


# --- message passing ---------------------------------------------------------------------------

def test_aggregations_on_a_star():
    # leaves 1, 2, 3 send to the centre 0; node 4 receives nothing
    receivers = torch.tensor([0, 0, 0])
    messages = torch.tensor([[1.0], [2.0], [6.0]])
    assert aggregate(messages, receivers, 5, "sum")[:, 0].tolist() == [9.0, 0, 0, 0, 0]
    assert aggregate(messages, receivers, 5, "mean")[:, 0].tolist() == [3.0, 0, 0, 0, 0]
    assert aggregate(messages, receivers, 5, "max")[:, 0].tolist() == [6.0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match="unknown aggregation 'median'"):
        aggregate(messages, receivers, 5, "median")


@pytest.mark.parametrize("how", ["sum", "mean", "max"])
def test_aggregation_ignores_the_order_of_the_edges(how):
    edge_index = path(6)
    h = torch.randn(6, 3, generator=torch.Generator().manual_seed(0))
    order = torch.randperm(edge_index.shape[1], generator=torch.Generator().manual_seed(1))
    assert torch.allclose(message_passing(h, edge_index, how=how),
                          message_passing(h, edge_index[:, order], how=how))


def test_k_rounds_of_message_passing_reach_exactly_k_hops():
    edge_index = path(7)
    h = torch.zeros(7, 1)
    h[0] = 1.0                                   # a signal at one end of the path
    for k in range(1, 4):
        h = h + message_passing(h, edge_index)
        assert (h[:, 0] > 0).nonzero().flatten().tolist() == list(range(k + 1))


def test_message_passing_layer_is_the_primitive_gnn_equation():
    torch.manual_seed(0)
    edge_index = undirected(torch.tensor([[0, 0, 1], [1, 2, 3]]))
    h = torch.randn(4, 3)
    layer = MessagePassingLayer(3, 2)
    adjacency = dense(edge_index, 4)
    expected = (h @ layer.self_weight.weight.T + adjacency @ h @ layer.neighbour_weight.weight.T
                + layer.self_weight.bias)
    assert torch.allclose(layer(h, edge_index), expected, atol=1e-6)
    with pytest.raises(ValueError, match="unknown aggregation"):
        MessagePassingLayer(3, 2, how="median")


def test_normalized_adjacency_of_a_path():
    matrix = normalized_adjacency(path(3), 3)
    # degrees with self-loops: 2, 3, 2
    expected = torch.tensor([[1 / 2, 6 ** -0.5, 0], [6 ** -0.5, 1 / 3, 6 ** -0.5],
                             [0, 6 ** -0.5, 1 / 2]])
    assert torch.allclose(matrix, expected)


def test_gcn_layer_equals_the_matrix_formula():
    torch.manual_seed(0)
    graph = nx.karate_club_graph()
    _, edge_index, _, _ = from_networkx(graph)
    h = torch.randn(len(graph), 5)
    layer = GCNLayer(5, 3)
    with torch.no_grad():
        layer.bias.fill_(0.25)
    expected = normalized_adjacency(edge_index, len(graph)) @ h @ layer.weight.weight.T + 0.25
    assert torch.allclose(layer(h, edge_index), expected, atol=1e-5)


def test_gcn_output_does_not_grow_with_the_degree():
    """Same features everywhere: the primitive sum grows with the degree (10 times at the
    centre of a 10-star), GCN's normalised sum much less (here about sqrt(11 / 2) times)."""
    star = undirected(torch.tensor([[0] * 10, list(range(1, 11))]))
    h = torch.ones(11, 1)
    summed = message_passing(h, star)
    assert summed[0].item() == 10 * summed[1].item()
    layer = GCNLayer(1, 1)
    with torch.no_grad():
        layer.weight.weight.fill_(1.0)
    out = layer(h, star)[:, 0]
    assert out[0].item() / out[1].item() < 3.5


def test_rgcn_with_one_relation_is_self_plus_mean_of_neighbours():
    torch.manual_seed(0)
    edge_index = path(4)
    edge_type = torch.zeros(edge_index.shape[1], dtype=torch.long)
    h = torch.randn(4, 3)
    layer = RGCNLayer(3, 2, relations=1)
    mean = message_passing(h, edge_index, how="mean")
    expected = layer.self_weight(h) + mean @ layer.relation_weights()[0]
    assert torch.allclose(layer(h, edge_index, edge_type), expected, atol=1e-6)


def test_rgcn_tells_relations_apart():
    torch.manual_seed(0)
    edge_index = torch.tensor([[1, 2], [0, 0]])           # 1 -> 0 and 2 -> 0
    h = torch.randn(3, 4)
    layer = RGCNLayer(4, 2, relations=2)
    same = layer(h, edge_index, torch.tensor([0, 0]))
    mixed = layer(h, edge_index, torch.tensor([0, 1]))
    assert not torch.allclose(same[0], mixed[0])
    assert torch.allclose(same[1:], mixed[1:])           # nodes 1 and 2 receive nothing


def test_rgcn_bases_combine_shared_matrices():
    layer = RGCNLayer(4, 3, relations=5, bases=2)
    weights = layer.relation_weights()
    assert weights.shape == (5, 4, 3)
    assert torch.allclose(weights[3], layer.coefficients[3, 0] * layer.basis[0]
                          + layer.coefficients[3, 1] * layer.basis[1], atol=1e-6)
    assert sum(p.numel() for p in layer.parameters()) < sum(
        p.numel() for p in RGCNLayer(4, 3, relations=5).parameters())


def test_gat_attention_is_a_distribution_over_each_nodes_neighbours():
    torch.manual_seed(0)
    graph = nx.karate_club_graph()
    _, edge_index, _, _ = from_networkx(graph)
    layer = GATLayer(6, 8, heads=2)
    alpha = layer.attention(torch.randn(len(graph), 6), edge_index)
    assert alpha.shape == (edge_index.shape[1], 2)
    assert (alpha > 0).all()
    totals = aggregate(alpha, edge_index[1], len(graph), "sum")
    assert torch.allclose(totals, torch.ones(len(graph), 2), atol=1e-5)


def test_gat_with_flat_attention_is_mean_aggregation():
    torch.manual_seed(0)
    edge_index = path(5)
    h = torch.randn(5, 3)
    layer = GATLayer(3, 4)
    with torch.no_grad():
        layer.score.zero_()                             # every score 0: uniform weights
    expected = (layer.self_weight(h)
                + message_passing(layer.neighbour_weight(h), edge_index, how="mean"))
    assert torch.allclose(layer(h, edge_index), expected, atol=1e-6)


def test_gat_heads_must_divide_the_outputs():
    with pytest.raises(ValueError, match="cannot be split over 3 heads"):
        GATLayer(4, 8, heads=3)


# --- training ----------------------------------------------------------------------------------

def karate() -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    graph = nx.karate_club_graph()
    nodes, edge_index, edge_type, _ = from_networkx(graph)
    labels = torch.tensor([graph.nodes[u]["club"] == "Officer" for u in nodes]).long()
    train = torch.zeros(len(nodes), dtype=torch.bool)
    train[[0, 33]] = True                                # one labelled member per club
    return edge_index, edge_type, labels, train


@pytest.mark.parametrize("name", ["gcn", "gat", "rgcn", "sum"])
def test_two_layers_learn_the_karate_club_split_from_two_labels(name):
    edge_index, edge_type, labels, train = karate()
    nodes = len(labels)
    torch.manual_seed(0)
    layers = {"gcn": lambda a, b: GCNLayer(a, b), "gat": lambda a, b: GATLayer(a, b),
              "rgcn": lambda a, b: RGCNLayer(a, b, relations=1),
              "sum": lambda a, b: MessagePassingLayer(a, b)}[name]
    model = Stack(layers(nodes, 16), layers(16, 2))
    graph = (edge_index, edge_type) if name == "rgcn" else (edge_index,)
    features = torch.eye(nodes)
    losses = train_node_classifier(model, features, graph, labels, train, epochs=60)
    assert len(losses) == 60 and losses[-1] < 0.1 * losses[0]
    predicted = model(features, *graph).argmax(1)
    assert (predicted[train] == labels[train]).all()
    assert (predicted == labels)[~train].float().mean() >= 0.75


def test_gradients_reach_every_parameter():
    torch.manual_seed(0)
    edge_index, edge_type, _, _ = karate()
    h = torch.randn(34, 4)
    for layer, graph in ((GCNLayer(4, 3), (edge_index,)), (GATLayer(4, 4, heads=2), (edge_index,)),
                         (RGCNLayer(4, 3, relations=1, bases=1), (edge_index, edge_type)),
                         (MessagePassingLayer(4, 3, "mean"), (edge_index,))):
        layer(h, *graph).pow(2).sum().backward()
        assert all(p.grad is not None and p.grad.abs().sum() > 0 for p in layer.parameters()), \
            type(layer).__name__
