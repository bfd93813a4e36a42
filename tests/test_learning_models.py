"""PLOI's GNN and the thesis's GAT: shapes, attention, training, determinism, checkpoints.

The training labels here are *plan labels*, written out in this file: the goal's objects
plus the objects a plan for the full problem acts on (sgkit.learning.labels owns the
library's labellers).
"""

from __future__ import annotations

from dataclasses import replace

import pytest
import torch

from sgkit.domains.blocks import DOMAIN_FILE, blocks_domain, generate
from sgkit.learning.graphs import object_graph
from sgkit.learning.models import GAT, PLOIGNN, make_model, softmax_incoming
from sgkit.cli import train as train_command
from sgkit.learning.loss import weighted_bce
from sgkit.learning.training import TrainConfig, TrainedModel, _sample, train
from sgkit.pddl import load, write_problem
from sgkit.pddl.model import goal_objects
from sgkit.planner import solve

FAST = dict(hidden=16, epochs=60, lr=3e-3)


def plan_labels(domain, problem) -> set[str]:
    result = solve(domain, problem)
    assert result.solved
    return goal_objects(problem.goal) | {arg for op in result.plan for arg in op.args}


@pytest.fixture(scope="module")
def domain():
    return blocks_domain()


@pytest.fixture(scope="module")
def examples(domain):
    """30 small problems (8-13 blocks, goals over 3-5): 24 to train on, 6 held out."""
    problems = [generate(8 + i % 6, 3 + i % 3, seed=i) for i in range(30)]
    return [(domain, p, plan_labels(domain, p)) for p in problems]


@pytest.fixture(scope="module")
def gnn(examples):
    return train(examples[:24], TrainConfig(model="gnn", seed=0, **FAST), progress=False)


@pytest.fixture(scope="module")
def gat(examples):
    return train(examples[:24], TrainConfig(model="gat", seed=0, **FAST), progress=False)


def separation(model, held_out) -> tuple[float, float]:
    """Mean predicted importance of the positive and of the negative objects."""
    positive, negative = [], []
    for domain, problem, labels in held_out:
        for name, score in model.scores(domain, problem).items():
            (positive if name in labels else negative).append(score)
    return sum(positive) / len(positive), sum(negative) / len(negative)


# --- Models ---------------------------------------------------------------------------------

def test_output_shapes(domain):
    graph = object_graph(domain, generate(12, 5, seed=2))
    nodes, edges = graph.node_features.shape[1], graph.edge_features.shape[1]
    assert PLOIGNN(nodes, edges)(graph).shape == (graph.num_nodes,)
    for heads in (1, 4):
        objects, relations = GAT(nodes, edges, hidden=16, heads=heads)(graph)
        assert objects.shape == (graph.num_nodes,)
        assert relations.shape == (graph.edge_index.shape[1],)


def test_a_graph_without_edges_still_gets_scores(domain):
    problem = replace(generate(4, 4, seed=0), init=())        # no facts, no edges in init
    problem = replace(problem, goal=replace(problem.goal, parts=()))
    graph = object_graph(domain, problem)
    assert graph.edge_index.shape == (2, 0)
    nodes, edges = graph.node_features.shape[1], graph.edge_features.shape[1]
    assert torch.isfinite(PLOIGNN(nodes, edges)(graph)).all()
    objects, relations = GAT(nodes, edges)(graph)
    assert torch.isfinite(objects).all() and relations.shape == (0,)


def test_scores_follow_the_objects_not_their_order(domain):
    """Message passing is permutation-equivariant: reordering objects reorders scores."""
    torch.manual_seed(0)
    problem = generate(10, 6, seed=3)
    reordered = replace(problem, objects=problem.objects[::-1])
    for name in ("gnn", "gat"):
        graph, other = object_graph(domain, problem), object_graph(domain, reordered)
        model = make_model(name, graph.node_features.shape[1], graph.edge_features.shape[1])
        first = model(graph)[0] if name == "gat" else model(graph)
        second = model(other)[0] if name == "gat" else model(other)
        assert torch.allclose(first, second.flip(0), atol=1e-6)


def test_attention_weights_sum_to_one_per_receiver():
    scores = torch.tensor([[1.0, 0.0], [3.0, -1.0], [50.0, 2.0], [-2.0, 0.5]])
    receivers = torch.tensor([0, 0, 1, 0])
    weights = softmax_incoming(scores, receivers, nodes=3)
    totals = torch.zeros(3, 2).index_add_(0, receivers, weights)
    assert torch.allclose(totals[:2], torch.ones(2, 2))
    assert torch.allclose(weights[2], torch.ones(2))              # a receiver's only arc
    assert weights[1, 0] > weights[0, 0] > weights[3, 0]


def test_gat_heads_must_divide_the_hidden_size():
    with pytest.raises(ValueError, match="divisible"):
        GAT(5, 2, hidden=10, heads=3)
    with pytest.raises(ValueError, match="unknown model"):
        make_model("transformer", 5, 2)


# --- Loss and configuration -----------------------------------------------------------------

def test_weighted_bce_is_the_thesis_loss():
    logits, targets = torch.tensor([0.0, 0.0, 2.0]), torch.tensor([1.0, 0.0, 0.0])
    lam = 0.8
    expected = -(lam * torch.log(torch.tensor(0.5)) + (1 - lam) * torch.log(torch.tensor(0.5))
                 + (1 - lam) * torch.log(1 - torch.sigmoid(torch.tensor(2.0)))) / 3
    assert torch.isclose(weighted_bce(logits, targets, lam), expected)


def test_config_rejects_bad_values():
    with pytest.raises(ValueError, match="unknown model"):
        TrainConfig(model="mlp")
    with pytest.raises(ValueError, match="lambda"):
        TrainConfig(positive_weight=1.5)


def test_edge_labels_default_to_both_ends_positive(domain, examples):
    _, problem, labels = examples[0]
    sample = _sample((domain, problem, labels), object_graph(domain, problem).vocabulary, False)
    graph = sample.graph
    expected = [float(s in labels and r in labels) for s, r, _ in graph.relations]
    assert sample.edge_targets.tolist() == expected
    chosen = {graph.relations[0]}
    explicit = _sample((domain, problem, labels, chosen), graph.vocabulary, False)
    assert explicit.edge_targets.tolist() == [1.0] + [0.0] * (len(graph.relations) - 1)
    with pytest.raises(ValueError, match="unknown objects"):
        _sample((domain, problem, {"nonexistent"}), graph.vocabulary, False)


# --- Training -------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["gnn", "gat"])
def test_training_separates_goal_relevant_objects(name, gnn, gat, examples):
    model = gnn if name == "gnn" else gat
    history = model.history
    assert history[-1]["train_loss"] < 0.5 * history[0]["train_loss"]
    assert all(h["val_loss"] is not None for h in history)         # 24 problems: 4 held out
    positive, negative = separation(model, examples[24:])
    # Measured on the 6 held-out problems with seed 0: a gap of 0.85 (gnn) and 0.87 (gat);
    # the smallest over seeds 0-2 and both models was 0.60.
    assert positive - negative > 0.5


def test_training_is_deterministic_and_leaves_global_rng_alone(examples):
    config = TrainConfig(hidden=8, epochs=4, seed=7)
    torch.manual_seed(123)
    expected_next = torch.rand(3)
    torch.manual_seed(123)
    first = train(examples[:10], config, progress=False)
    assert torch.equal(torch.rand(3), expected_next)
    second = train(examples[:10], config, progress=False)
    for key, value in first.network.state_dict().items():
        assert torch.equal(value, second.network.state_dict()[key]), key
    domain, problem, _ = examples[27]
    assert first.scores(domain, problem) == second.scores(domain, problem)
    other = train(examples[:10], replace(config, seed=8), progress=False)
    assert not torch.equal(other.network.state_dict()["decode.2.weight"],
                           first.network.state_dict()["decode.2.weight"])


def test_early_stopping_keeps_the_best_epoch(examples):
    model = train(examples[:10], TrainConfig(hidden=8, epochs=300, lr=0.05, patience=3),
                  progress=False)
    history = model.history
    assert len(history) < 300
    best = min(range(len(history)), key=lambda i: history[i]["val_loss"])
    assert best == len(history) - 1 - 3                 # then `patience` epochs without gain


def test_relation_scores_come_from_the_gat(gat, gnn, examples):
    domain, problem, _ = examples[25]
    relations = gat.relation_scores(domain, problem)
    assert set(relations) == set(object_graph(domain, problem).relations)
    assert all(0.0 <= score <= 1.0 for score in relations.values())
    assert gat.important_relations(domain, problem, threshold=0.0) == set(relations)
    assert gat.important_relations(domain, problem, threshold=1.01) == set()
    with pytest.raises(ValueError, match="'gat' model"):
        gnn.relation_scores(domain, problem)


def test_goal_variables_let_a_model_read_an_existential_goal(kitchen, tmp_path):
    """SGPlan's goals name a type, not an object: "some egg, cool, in some counter". Which
    items matter changes with the wanted type, so only a model that sees the goal variable
    can rank the eggs above the apples in one task and below them in the next."""
    domain, task = kitchen

    def example(seed: int):
        wanted = ("egg", "apple")[seed % 2]
        problem = task(eggs=1 + seed % 3, apples=1 + seed // 3 % 3, counters=1 + seed % 2,
                       wanted=wanted, seed=seed)
        prefix = wanted[0]
        return domain, problem, {o.name for o in problem.objects if o.name[0] == prefix
                                 or o.name.startswith("c")}
    examples = [example(seed) for seed in range(30)]
    model = train(examples[:24], TrainConfig(seed=0, **FAST), progress=False)
    assert model.vocabulary.variables
    for domain, problem, labels in examples[24:]:
        scores = model.scores(domain, problem)
        assert set(scores) == {o.name for o in problem.objects}    # no variable is scored
        items = [o.name for o in problem.objects if o.name[0] in "ea"]
        wanted = [scores[i] for i in items if i in labels]
        other = [scores[i] for i in items if i not in labels]
        assert min(wanted) > max(other), problem.name
    model.save(tmp_path / "kitchen.pt")
    assert TrainedModel.load(tmp_path / "kitchen.pt").vocabulary.variables


# --- Checkpoints ----------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["gnn", "gat"])
def test_checkpoint_round_trip(name, gnn, gat, examples, tmp_path):
    model = gnn if name == "gnn" else gat
    path = tmp_path / "models" / f"{name}.pt"
    model.save(path)
    loaded = TrainedModel.load(path)
    assert loaded.config == model.config and loaded.vocabulary == model.vocabulary
    assert loaded.history == model.history
    for domain, problem, _ in examples[24:]:
        assert loaded.scores(domain, problem) == model.scores(domain, problem)
    assert path.stat().st_size < 200_000                # models are small


def test_checkpoint_for_another_domain_is_refused(gnn, pddlgym_dir, tmp_path):
    path = tmp_path / "gnn.pt"
    gnn.save(path)
    other, problem = load(pddlgym_dir / "blocks.pddl", pddlgym_dir / "blocks" / "problem1.pddl")
    with pytest.raises(ValueError, match="unknown type robot"):
        TrainedModel.load(path, domain=other)
    with pytest.raises(ValueError, match="unknown type robot"):
        TrainedModel.load(path).scores(other, problem)


def test_unreadable_checkpoints_name_the_file(gnn, tmp_path):
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"\x00not a checkpoint at all" * 10)
    truncated = tmp_path / "truncated.pt"
    gnn.save(truncated)
    truncated.write_bytes(truncated.read_bytes()[:300])
    foreign = tmp_path / "foreign.pt"
    torch.save({"weights": torch.zeros(2)}, foreign)
    for path in (garbage, truncated, foreign, tmp_path / "missing.pt"):
        with pytest.raises(ValueError) as error:
            TrainedModel.load(path)
        assert str(path) in str(error.value) and "\n" not in str(error.value)


# --- sgkit train ----------------------------------------------------------------------------

def test_train_command_writes_a_checkpoint(tmp_path, capsys):
    pytest.importorskip("sgkit.learning.labels")
    for i in range(6):
        (tmp_path / f"problem{i}.pddl").write_text(write_problem(generate(6 + i, 3, seed=i)))
    out = tmp_path / "out" / "model.pt"
    code = train_command(["--domain", str(DOMAIN_FILE), "--problems", str(tmp_path),
                          "--labels", "plan", "--model", "gat", "--epochs", "3",
                          "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    model = TrainedModel.load(out, domain=blocks_domain())
    assert model.config.model == "gat" and len(model.history) == 3
    assert "wrote" in capsys.readouterr().out


def test_train_command_reports_bad_input(tmp_path, capsys):
    code = train_command(["--domain", str(DOMAIN_FILE), "--problems", str(tmp_path / "*.pddl"),
                          "--out", str(tmp_path / "m.pt")])
    assert code == 2
    assert "no problem files" in capsys.readouterr().err
    assert train_command(["--model", "nope"]) == 2
