"""Object importance scorers: what guides the planners of :mod:`.planners` (thesis 3.2.1, 4.2).

A *scorer* maps a problem to one importance score in [0, 1] per object; a planner keeps the
objects that score high (:mod:`.planners`). The learned scorers are PLOI's GNN and the
thesis's GAT (trained by :mod:`.training`); the baselines of thesis Table 9 tell what the
learning adds:

* :func:`random_scorer`: uniform random scores, the thesis's *Random Guidance* (3.2.1).
  With the incremental planner it amounts to PLOI's label generation run as a planner:
  objects join in random order until the problem is solvable.
* :func:`knn_scorer`: the *K-NN* baseline: an object scores ``1 / (1 + hops)``, where
  ``hops`` is its distance in the initial state's object graph (one edge per binary fact,
  such as ``(on b1 b2)``) to the nearest goal object. Blocks near the goal towers score
  high, which is often, not always, where the work is.
* :func:`model_scorer`: a trained GNN or GAT checkpoint's scores (computed without torch).
* :func:`label_scorer`: the *oracle*: 1 for the objects of a label set, 0 for the others;
  what a perfect scorer trained on those labels would say.
* :func:`pruning_scorer`: on scene graphs, Taskography's SCRUB rules as scores: 1 for the
  objects :mod:`sgkit.scenegraph.prune` keeps, 0 for the rest; the hand-written rival.

Every scorer is a plain function ``(domain, problem) -> {object: score}``.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from ..pddl import Domain, Problem
from ..pddl.walk import goal_objects, quantified_types
from ..scenegraph.prune import relevant_objects
from .inference import load_scorer
from .names import GUIDANCE

if TYPE_CHECKING:     # imported where used: a PLOI plan with a trained model needs none
    import networkx as nx

Scorer = Callable[[Domain, Problem], dict[str, float]]


def random_scorer(seed: int = 0) -> Scorer:
    """Uniform random scores; the same seed gives a problem the same scores every time."""
    def scores(domain: Domain, problem: Problem) -> dict[str, float]:
        rng = random.Random(f"random-guidance-{seed}-{problem.name}")
        return {o.name: rng.random() for o in problem.objects}
    return scores


def goal_anchors(domain: Domain, problem: Problem) -> set[str]:
    """The objects a goal is about: those it names, and, for a goal such as SGPlan's
    ``(exists (?o - apple ...) ...)``, every object of a quantified variable's type."""
    wanted = quantified_types(problem.goal)
    supertypes = domain.supertypes()
    typed = {o.name for o in problem.objects
             if any(wanted.intersection(supertypes.get(t, (t,))) for t in o.types)}
    return goal_objects(problem.goal) | typed


def init_graph(problem: Problem) -> nx.Graph:
    """The initial state's object graph: a node per object, an edge per binary fact.

    Domain constants named by facts (SGPlan's ``appletype``) are nodes too, so that the
    objects of one class are two hops apart.
    """
    import networkx as nx

    graph = nx.Graph()
    graph.add_nodes_from(o.name for o in problem.objects)
    graph.add_edges_from(atom.args for atom in problem.init if len(atom.args) == 2)
    return graph


def knn_scorer() -> Scorer:
    """Scores ``1 / (1 + hops to the nearest goal anchor)``; 0 for objects no path reaches."""
    def scores(domain: Domain, problem: Problem) -> dict[str, float]:
        import networkx as nx

        graph = init_graph(problem)
        anchors = [a for a in goal_anchors(domain, problem) if a in graph]
        layers = nx.bfs_layers(graph, anchors) if anchors else ()
        hops = {node: depth for depth, layer in enumerate(layers) for node in layer}
        return {o.name: 1.0 / (1 + hops[o.name]) if o.name in hops else 0.0
                for o in problem.objects}
    return scores


def label_scorer(positives: Iterable[str]) -> Scorer:
    """The oracle: 1.0 for the objects in ``positives``, 0.0 for every other object."""
    chosen = frozenset(positives)

    def scores(domain: Domain, problem: Problem) -> dict[str, float]:
        return {o.name: 1.0 if o.name in chosen else 0.0 for o in problem.objects}
    return scores


def pruning_scorer() -> Scorer:
    """1.0 for :func:`~sgkit.scenegraph.prune.relevant_objects` (rule-based pruning), 0.0
    for every other object: with a one-shot planner at threshold 1 this is "prune, then
    plan"; like every scorer it is conditioned on the goal it is given."""
    def scores(domain: Domain, problem: Problem) -> dict[str, float]:
        kept = relevant_objects(problem, domain)
        return {o.name: 1.0 if o.name in kept else 0.0 for o in problem.objects}
    return scores


def model_scorer(path: str, expected: str | None = None) -> Scorer:
    """A trained checkpoint's scores (a GNN or a GAT: the checkpoint knows which).

    With ``expected`` ("gnn" or "gat"), a checkpoint of the other network is refused rather
    than silently run in its place. The network runs on numpy (:mod:`.inference`): planning
    never imports torch, whose import alone takes seconds.
    """
    model = load_scorer(path)
    if expected is not None and model.model != expected:
        raise ValueError(f"{path}: a '{model.model}' checkpoint, not '{expected}' "
                         f"(use --guidance {model.model})")
    return model.scores


def make_scorer(guidance: str, model_path: str | None = None, seed: int = 0) -> Scorer:
    """The scorer called ``guidance`` (one of :data:`GUIDANCE`); gnn and gat need a model."""
    if guidance == "random":
        return random_scorer(seed)
    if guidance == "knn":
        return knn_scorer()
    if guidance in ("gnn", "gat"):
        if model_path is None:
            raise ValueError(f"guidance '{guidance}' needs a trained model (--model CKPT)")
        return model_scorer(model_path, guidance)
    raise ValueError(f"unknown guidance '{guidance}': choose one of {', '.join(GUIDANCE)}")
