"""Grading assignment 3: a message-passing layer and PLOI's loss (thesis 2.4.1b, 2.4.2a).

``check_message_passing(layer_class)`` grades one step of PLOI's graph network (thesis
3.2.2's first equations): ``layer_class(hidden)`` must build the two MLPs the notebook gives
(``update_edge``, ``update_node``), and ``layer(v, e, senders, receivers)`` must return the
new node and edge vectors. The checker loads the weights of a
:class:`sgkit.learning.models.PLOIGNN` into the student's layer and compares

* one step with the network's own update on random graphs (shapes, edge update, node update,
  a node nothing points to), and
* the whole network, encoders, three steps of the student's layer and the decoder, with
  ``PLOIGNN.forward`` on random graphs and on a Blocks object graph, values and gradients.

``check_ploi_loss(loss)`` grades ``loss(logits, targets, positive_weight)`` against
:func:`sgkit.learning.loss.weighted_bce`: values for several lambdas and targets, very
large logits (where ``log(sigmoid(z))`` underflows to ``-inf``), the scalar shape and the
gradient. A wrong value is matched against the usual mistakes (no weights, a sum instead of
a mean, the weights swapped) to give a hint.

The random graphs and tensors come from the checker's own generators, seeded with the
practice seed or the instructor's (:mod:`.problems`), so grading changes nothing in the
student's random state. While the student's code runs, sgkit's own versions refuse to run
(:mod:`.guard`): every function of :mod:`sgkit.learning.models` but ``mlp`` (which the given
constructor uses) for the layer, :mod:`sgkit.learning.loss` and
:mod:`sgkit.learning.training` for the loss.
"""

from __future__ import annotations

import math
from typing import Callable

import torch
from torch import nn
from torch.nn.functional import binary_cross_entropy_with_logits

from ..domains.blocks import blocks_domain, generate
from ..learning.graphs import ObjectGraph, Vocabulary, object_graph
from ..learning.models import PLOIGNN, arcs, mean_incoming, sum_incoming
from ..learning.loss import weighted_bce
from .guard import forbidden_functions
from .problems import PRACTICE_SEED
from .report import Report, attempt

NODE_FEATURES, EDGE_FEATURES, HIDDEN = 5, 3, 16
TOLERANCE = 1e-5
LayerClass = Callable[[int], nn.Module]
Loss = Callable[[torch.Tensor, torch.Tensor, float], torch.Tensor]
Aggregate = Callable[[torch.Tensor, torch.Tensor, int], torch.Tensor]


def sgkit_layers() -> tuple:
    """What a student's layer may not call: sgkit's message passing (``mlp`` is allowed)."""
    return forbidden_functions("sgkit.learning.models", "sgkit.learning.layers", allow=("mlp",))


# --- shared: comparing tensors -----------------------------------------------------------------

def compare(got: object, expected: torch.Tensor) -> tuple[bool, str]:
    """(equal within tolerance?, what the student's tensor looks like) for the report."""
    if not isinstance(got, torch.Tensor):
        return False, f"a {type(got).__name__}, not a tensor"
    if got.shape != expected.shape:
        return False, f"shape {list(got.shape)}"
    if torch.isnan(got).any():
        return False, "contains NaN"
    got, expected = got.detach().double(), expected.detach().double()
    difference = float((got - expected).abs().max()) if got.numel() else 0.0
    close = torch.allclose(got, expected, rtol=TOLERANCE, atol=TOLERANCE)
    return close, f"max |difference| {difference:.1e}"


# --- the message-passing layer ------------------------------------------------------------------

def random_graph(nodes: int, edges: int, generator: torch.Generator,
                 isolated: int = 0) -> ObjectGraph:
    """A random object graph; its last ``isolated`` nodes are on no edge at all."""
    ends = torch.randint(0, nodes - isolated, (2, edges), generator=generator)
    objects = [f"o{i}" for i in range(nodes)]
    return ObjectGraph(
        objects=objects,
        node_features=torch.rand(nodes, NODE_FEATURES, generator=generator),
        edge_index=ends,
        edge_features=(torch.rand(edges, EDGE_FEATURES, generator=generator) < 0.5).float(),
        relations=[(objects[s], objects[r], "related") for s, r in ends.t().tolist()],
        vocabulary=Vocabulary("random", (), (), (), ()))


def reference_network(graph: ObjectGraph, seed: int) -> PLOIGNN:
    """A PLOIGNN sized for ``graph``, its weights drawn from ``seed``."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        return PLOIGNN(graph.node_features.shape[1], graph.edge_features.shape[1], HIDDEN)


def student_layer(layer_class: LayerClass, network: PLOIGNN) -> nn.Module:
    """The student's layer carrying the network's core weights."""
    layer = layer_class(HIDDEN)
    layer.update_edge.load_state_dict(network.update_edge.state_dict())
    layer.update_node.load_state_dict(network.update_node.state_dict())
    return layer


def reference_step(network: PLOIGNN, v: torch.Tensor, e: torch.Tensor, senders: torch.Tensor,
                   receivers: torch.Tensor, aggregate: Aggregate = mean_incoming,
                   swap: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
    """One step of ``PLOIGNN.forward``; ``aggregate`` and ``swap`` make the usual mistakes."""
    ends = [v[senders], v[receivers]] if swap else [v[receivers], v[senders]]
    e = network.update_edge(torch.cat([e] + ends, dim=1))
    return network.update_node(torch.cat([v, aggregate(e, receivers, v.shape[0])], dim=1)), e


def encoded(network: PLOIGNN, graph: ObjectGraph) -> tuple[torch.Tensor, ...]:
    """The inputs of the first message-passing step: encoded v and e, senders, receivers."""
    senders, receivers, features = arcs(graph)
    return (network.encode_node(graph.node_features), network.encode_edge(features),
            senders, receivers)


def network_with(layer: nn.Module, network: PLOIGNN,
                 inputs: tuple[torch.Tensor, ...]) -> torch.Tensor:
    """``PLOIGNN.forward`` on :func:`encoded` inputs, the student's layer passing messages."""
    v, e, senders, receivers = inputs
    for _ in range(network.steps):
        v, e = layer(v, e, senders, receivers)
    return network.decode(v).squeeze(1)


def _step_hint(network: PLOIGNN, inputs: tuple[torch.Tensor, ...], v_got: torch.Tensor,
               e_got: torch.Tensor) -> str:
    """Name the mistake whose output the student's step reproduces."""
    senders = inputs[2]

    def at_senders(values: torch.Tensor, _: torch.Tensor, nodes: int) -> torch.Tensor:
        return mean_incoming(values, senders, nodes)

    if compare(e_got, reference_step(network, *inputs, swap=True)[1])[0]:
        return "the edge MLP reads [e, v_receiver, v_sender], in that order"
    if not compare(e_got, reference_step(network, *inputs)[1])[0]:
        return "update the edges first: e' = update_edge([e, v[receivers], v[senders]])"
    if compare(v_got, reference_step(network, *inputs, aggregate=sum_incoming)[0])[0]:
        return "that is the sum of the incoming edges: divide by how many arrive at each node"
    if compare(v_got, reference_step(network, *inputs, aggregate=at_senders)[0])[0]:
        return "average the edges at their receivers (index by receivers), not their senders"
    if torch.isnan(v_got).any():
        return "a node without incoming edges divides 0 by 0: count at least 1 (clamp)"
    return "v' = update_node([v, mean of the new e over each node's incoming arcs])"


def _check_step(report: Report, layer_class: LayerClass, graph: ObjectGraph, seed: int,
                isolated: int) -> None:
    """The three one-step cases: shapes, edge update, node update (and isolated nodes)."""
    network = reference_network(graph, seed)
    inputs = encoded(network, graph)
    v_ref, e_ref = reference_step(network, *inputs)
    out, error = attempt(lambda: student_layer(layer_class, network)(*inputs), sgkit_layers())
    shapes = f"v {list(v_ref.shape)}, e {list(e_ref.shape)}"
    if error is None and not (isinstance(out, tuple) and len(out) == 2):
        error = f"returned a {type(out).__name__}, not the pair (v, e)"
    if error:
        report.add("one step: output shapes", shapes, error, False,
                   "keep the notebook's __init__ and return (v, e)")
        return
    v_got, e_got = out
    got = ", ".join(f"{n} {list(t.shape) if isinstance(t, torch.Tensor) else type(t).__name__}"
                    for n, t in (("v", v_got), ("e", e_got)))
    report.add("one step: output shapes", shapes, got, got == shapes,
               "v' has a row per node, e' a row per arc, both of the hidden size")
    if got != shapes:
        return
    edges_ok, edges = compare(e_got, e_ref)
    nodes_ok, nodes = compare(v_got[:-isolated], v_ref[:-isolated])
    hint = "" if edges_ok and nodes_ok else _step_hint(network, inputs, v_got, e_got)
    report.add("one step: edge update", "same as PLOIGNN", edges, edges_ok, hint)
    report.add("one step: node update (mean)", "same as PLOIGNN", nodes, nodes_ok, hint)
    ok, text = compare(v_got[-isolated:], v_ref[-isolated:])
    report.add("one step: nodes without incoming arcs", "same as PLOIGNN (mean 0)", text, ok,
               "a node nothing points to gets the mean 0: count at least 1 when dividing")


def _check_network(report: Report, name: str, layer_class: LayerClass, graph: ObjectGraph,
                   seed: int, gradients: bool = False) -> None:
    """The whole network with the student's layer: logits (and gradients) as PLOIGNN's."""
    network = reference_network(graph, seed)
    expected = network(graph)
    layer, error = attempt(lambda: student_layer(layer_class, network), sgkit_layers())
    inputs = encoded(network, graph)
    got, error = (None, error) if error else attempt(
        lambda: network_with(layer, network, inputs), sgkit_layers())
    if error:
        report.add(name, "same logits as PLOIGNN", error, False, "run the one-step cases first")
        return
    ok, text = compare(got, expected)
    report.add(name, "same logits as PLOIGNN", text, ok,
               "pass the updated e on to the next step too")
    if gradients and ok:
        _check_gradients(report, network, layer, expected, got)


def _check_gradients(report: Report, network: PLOIGNN, layer: nn.Module,
                     expected: torch.Tensor, got: torch.Tensor) -> None:
    """Backpropagating the same loss gives the layer's weights PLOIGNN's gradients."""
    expected.square().sum().backward()
    reference = [p.grad.clone() for p in (*network.update_edge.parameters(),
                                          *network.update_node.parameters())]
    got.square().sum().backward()
    mine = [p.grad for p in (*layer.update_edge.parameters(), *layer.update_node.parameters())]
    if any(g is None for g in mine):
        report.add("gradients reach every weight", "same as PLOIGNN", "some .grad is None",
                   False, "use torch operations only (no .detach(), .item() or numpy)")
        return
    worst = max(float((g - r).abs().max()) for g, r in zip(mine, reference))
    ok = all(torch.allclose(g, r, rtol=1e-4, atol=1e-5) for g, r in zip(mine, reference))
    report.add("gradients reach every weight", "same as PLOIGNN",
               f"max |difference| {worst:.1e}", ok,
               "the forward pass is right but gradients differ: avoid in-place edits of inputs")


def check_message_passing(layer_class: LayerClass, seed: int = PRACTICE_SEED) -> Report:
    """Grade a message-passing layer class against PLOI's graph network."""
    report = Report("message-passing layer (assignment 3)")
    generator = torch.Generator().manual_seed(seed)
    _check_step(report, layer_class, random_graph(9, 14, generator, isolated=2), seed, 2)
    for index in range(2):
        graph = random_graph(12 + 5 * index, 30 + 10 * index, generator, isolated=1)
        _check_network(report, f"PLOIGNN, 3 steps: random graph {index + 1}", layer_class,
                       graph, seed + index, gradients=index == 1)
    blocks = object_graph(blocks_domain(), generate(7, 5, seed=seed))
    _check_network(report, "PLOIGNN, 3 steps: a Blocks object graph", layer_class, blocks, seed)
    return report


# --- PLOI's loss --------------------------------------------------------------------------------

FORMULA = "L = -mean(lambda p log sigmoid(z) + (1 - lambda)(1 - p) log(1 - sigmoid(z)))"


def _loss_hint(loss_value: float, logits: torch.Tensor, targets: torch.Tensor,
               weight: float) -> str | None:
    """Name the mistake whose value the student's loss reproduces."""
    mistakes = [
        (binary_cross_entropy_with_logits(logits, targets).item(),
         "the loss ignores lambda: weigh positives by lambda and negatives by 1 - lambda"),
        (weighted_bce(logits, targets, weight).item() * len(logits),
         "that is the sum over objects: sgkit averages (divide by the number of objects)"),
        (weighted_bce(logits, targets, 1 - weight).item(),
         "the weights are swapped: lambda multiplies the positive (target 1) term"),
        (-weighted_bce(logits, targets, weight).item(),
         "the sign: the loss is the *negative* weighted log-likelihood"),
    ]
    for value, hint in mistakes:
        if math.isclose(loss_value, value, rel_tol=1e-5, abs_tol=1e-7):
            return hint
    return None


def _check_value(report: Report, name: str, loss: Loss, logits: torch.Tensor,
                 targets: torch.Tensor, weight: float, hint: str | None = None) -> None:
    expected = weighted_bce(logits, targets, weight)
    shown = f"{expected.item():.6g}"
    got, error = attempt(lambda: loss(logits, targets, weight), sgkit_losses())
    if error:
        report.add(name, shown, error, False, "your loss raised")
        return
    ok, text = compare(got, expected)
    if ok:
        report.add(name, shown, f"{got.item():.6g}", True)
    elif isinstance(got, torch.Tensor) and got.shape == expected.shape:
        report.add(name, shown, f"{got.item():.6g}", False,
                   _loss_hint(got.item(), logits, targets, weight) or hint or FORMULA)
    else:
        report.add(name, shown, text, False,
                   "return a 0-dimensional tensor, the mean over objects (not a float)")


def sgkit_losses() -> tuple:
    """What a student's loss may not call: sgkit's losses and training code."""
    return forbidden_functions("sgkit.learning.loss", "sgkit.learning.training")


def check_ploi_loss(loss: Loss, seed: int = PRACTICE_SEED) -> Report:
    """Grade ``loss(logits, targets, positive_weight)`` against sgkit's weighted_bce."""
    report = Report("PLOI's weighted binary cross-entropy (assignment 3)")
    generator = torch.Generator().manual_seed(seed)
    logits = torch.randn(20, generator=generator) * 3
    targets = (torch.rand(20, generator=generator) < 0.3).float()
    _check_value(report, "20 objects, lambda 0.7", loss, logits, targets, 0.7)
    _check_value(report, "20 objects, lambda 0.9", loss, logits, targets, 0.9)
    _check_value(report, "no positives, lambda 0.7", loss, logits, torch.zeros(20), 0.7)
    extreme = torch.tensor([60.0, -60.0, 60.0, -60.0])
    _check_value(report, "logits of +-60", loss, extreme, torch.tensor([0.0, 1.0, 1.0, 0.0]),
                 0.7, "log(sigmoid(z)) underflows to -inf: use torch.nn.functional.logsigmoid, "
                      "and log(1 - sigmoid(z)) = logsigmoid(-z)")
    leaf = logits.clone().requires_grad_()
    got, error = attempt(lambda: loss(leaf, targets, 0.7), sgkit_losses())
    if error is None:
        got, error = attempt(lambda: torch.autograd.grad(got, leaf)[0])
    expected = torch.autograd.grad(weighted_bce(leaf, targets, 0.7), leaf)[0]
    ok, text = (False, error) if error else compare(got, expected)
    report.add("gradient w.r.t. the logits", "same as weighted_bce", text, ok,
               "the gradient follows the value: fix the value cases first, and build the loss "
               "from torch operations on the logits (no .item() or numpy)")
    return report
