"""PLOI's object graph: a planning problem as the input of a graph neural network.

Thesis 2.4.2a (Figure 9) after Silver, Chitnis et al. (2021): each object is a node and each
binary fact an edge, so that a GNN can score objects by what the problem says about them.

* Node features: a one-hot of the object's type *and its supertypes* (so a model trained on
  ``block`` still recognises a subtype), then one slot per unary predicate true of the object
  in the initial state, then one slot per unary predicate asked of it by the goal. Nullary
  facts (Blocks' ``handempty``) belong to no object, so they are broadcast to every node.
* Edges: one directed edge ``first argument -> second argument`` per binary fact of the
  initial state and one per binary fact of the goal. The edge features say which predicate
  and whether the fact is in the init or in the goal: the goal enters the graph as edges,
  which is how the network is conditioned on the task.
* Spatial attributes (thesis 3.2.4, Figure 15), for Blocks only: every block's pile and
  height in the initial state become two more node features, and every goal edge gets the
  Manhattan distance between its two blocks in that (pile, height) grid. Init edges get 0
  there: an init ``on`` joins neighbours of one pile, always distance 1, which says nothing.
  Pile numbers are scaled to [0, 1) so that they mean the same in small and large problems
  (:func:`pile_positions`).

Facts of arity three or more have no place in this graph (PLOI's graph has no hyperedges)
and are left out; goals contribute their positive atoms.

* Goal variables (beyond the thesis, for SGPlan): an SGPlan goal is existential, "some egg,
  cool, in some countertop", and its atoms name variables, not objects, so a graph of
  objects alone shows the network no goal at all. With a vocabulary that has
  ``variables`` set, each existentially quantified goal variable becomes a node of its own
  (named as in the goal, ``?o``; a ``variable`` flag among its features, its declared type
  one-hot, its unary goal facts), the goal's atoms over it become goal edges, and a
  ``goal:candidate`` edge joins it to every object of its type: the objects that could
  stand for it. The network then reads "an egg must be cooled" on every egg. Variable
  nodes are never scored as objects (:func:`is_variable`).

The graph is built once, as numpy arrays (:func:`graph_arrays`); :func:`object_graph` gives
the same arrays as torch tensors for training, while ``sgkit plan`` scores the arrays
without importing torch (:mod:`.inference`).

A :class:`Vocabulary` fixes the feature layout: the types and predicates of the domain a
model was trained on. A model only makes sense on domains with those names, which
:meth:`Vocabulary.check` enforces with an error that says which names are new.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..pddl.model import (And, Atom, Domain, Exists, Forall, Formula, Problem, TypedName,
                          is_variable)
from ..pddl.walk import walk

if TYPE_CHECKING:
    import torch

INIT, GOAL = "init", "goal"
VARIABLE, CANDIDATE = "variable", f"{GOAL}:candidate"


# --- The vocabulary: which names the features are about ----------------------------------

@dataclass(frozen=True)
class Vocabulary:
    """The types and predicates (by arity) that give the feature vectors their meaning.

    Everything is sorted, so two domains that declare the same names in another order get
    the same layout, and a checkpoint can store the vocabulary as plain lists.
    """

    domain: str
    types: tuple[str, ...]
    nullary: tuple[str, ...]
    unary: tuple[str, ...]
    binary: tuple[str, ...]
    variables: bool = False          # goal variables as nodes (see the module docstring)

    @classmethod
    def from_domain(cls, domain: Domain, variables: bool = False) -> "Vocabulary":
        by_arity: dict[int, list[str]] = {0: [], 1: [], 2: []}
        for predicate in domain.predicates:
            if predicate.arity in by_arity:
                by_arity[predicate.arity].append(predicate.name)
        return cls(domain.name, tuple(sorted(domain.supertypes())),
                   *(tuple(sorted(by_arity[arity])) for arity in (0, 1, 2)), variables)

    def check(self, domain: Domain) -> None:
        """Raise ValueError when ``domain`` uses a type or predicate this vocabulary lacks.

        Names the vocabulary has and the domain lacks are harmless (their slots stay 0); new
        names are not, because the model has no input slot for them.
        """
        other = Vocabulary.from_domain(domain)
        new_types = sorted(set(other.types) - set(self.types))
        new_predicates = [f"{name}/{arity}"
                          for arity, mine, theirs in ((0, self.nullary, other.nullary),
                                                      (1, self.unary, other.unary),
                                                      (2, self.binary, other.binary))
                          for name in theirs if name not in mine]
        if new_types or new_predicates:
            unknown = ", ".join([f"type {t}" for t in new_types]
                                + [f"predicate {p}" for p in new_predicates])
            raise ValueError(f"domain '{domain.name}' does not match the vocabulary the model "
                             f"was trained on (domain '{self.domain}'): unknown {unknown}")

    def node_feature_names(self, spatial: bool = False) -> list[str]:
        names = [f"type:{t}" for t in self.types]
        names += [f"{INIT}:{p}" for p in self.unary] + [f"{GOAL}:{p}" for p in self.unary]
        names += [f"{INIT}:{p}" for p in self.nullary] + [f"{GOAL}:{p}" for p in self.nullary]
        names += [VARIABLE] if self.variables else []
        return names + (["pile", "height"] if spatial else [])

    def edge_feature_names(self, spatial: bool = False) -> list[str]:
        names = [f"{INIT}:{p}" for p in self.binary] + [f"{GOAL}:{p}" for p in self.binary]
        names += [CANDIDATE] if self.variables else []
        return names + (["distance"] if spatial else [])

    def to_dict(self) -> dict[str, object]:
        names = {"domain": self.domain, "types": list(self.types),
                 "nullary": list(self.nullary), "unary": list(self.unary),
                 "binary": list(self.binary)}
        return names | {"variables": True} if self.variables else names

    @classmethod
    def from_dict(cls, data: dict) -> "Vocabulary":
        return cls(str(data["domain"]), *(tuple(data[key]) for key in
                                          ("types", "nullary", "unary", "binary")),
                   bool(data.get("variables", False)))     # older checkpoints: none


# --- The graph ------------------------------------------------------------------------------

@dataclass
class ObjectGraph:
    """One problem as arrays; row ``i`` of ``node_features`` is ``objects[i]``.

    ``edge_index[:, k]`` is (sender, receiver) of edge ``k`` and ``relations[k]`` names the
    fact behind it as (sender, receiver, predicate); init or goal is in its features.
    :func:`graph_arrays` builds it with numpy arrays, which ``sgkit plan`` scores as they
    are (:mod:`.inference`), so torch is never imported just to plan; :func:`object_graph`
    gives the same graph as torch tensors (:meth:`tensors`), what the networks train on.
    """

    objects: list[str]
    node_features: np.ndarray | torch.Tensor       # [N, F] float32
    edge_index: np.ndarray | torch.Tensor          # [2, E] int64
    edge_features: np.ndarray | torch.Tensor       # [E, D] float32
    relations: list[tuple[str, str, str]]
    vocabulary: Vocabulary
    spatial: bool = False

    @property
    def num_nodes(self) -> int:
        return len(self.objects)

    def tensors(self) -> "ObjectGraph":
        """The same graph with torch tensors (sharing the arrays' memory)."""
        import torch      # here, not at the top: sgkit plan builds graphs without torch

        return replace(self, node_features=torch.from_numpy(self.node_features),
                       edge_index=torch.from_numpy(self.edge_index),
                       edge_features=torch.from_numpy(self.edge_features))


def goal_atoms(formula: Formula, variables: frozenset[str] = frozenset()) -> list[Atom]:
    """The atoms a goal asks to be true (in conjunctions and quantifier bodies) whose
    arguments are objects or the given ``variables``."""
    # Negations and disjunctions are not entered: they ask for no fact to draw.
    return [atom for atom in walk(formula, into=(And, Exists, Forall))
            if isinstance(atom, Atom) and atom.predicate != "="
            and all(not is_variable(a) or a in variables for a in atom.args)]


def goal_variables(formula: Formula) -> list[TypedName]:
    """The existentially quantified variables of a goal, outside negations, in order."""
    return [v for part in walk(formula, into=(And, Exists)) if isinstance(part, Exists)
            for v in part.variables]


def object_graph(domain: Domain, problem: Problem, spatial: bool = False,
                 vocabulary: Vocabulary | None = None) -> ObjectGraph:
    """The object graph of ``problem`` (Figure 9) as tensors: :func:`graph_arrays`'s."""
    return graph_arrays(domain, problem, spatial, vocabulary).tensors()


def graph_arrays(domain: Domain, problem: Problem, spatial: bool = False,
                 vocabulary: Vocabulary | None = None) -> ObjectGraph:
    """The object graph of ``problem`` (Figure 9), with spatial attributes if asked (3.2.4).

    Nodes are the problem's objects in declaration order, then the domain's constants; edges
    are the init's binary facts in order, then the goal's.
    """
    if vocabulary is None:
        vocabulary = Vocabulary.from_domain(domain)
    else:
        vocabulary.check(domain)
    declared = {o.name for o in problem.objects}
    typed = list(problem.objects) + [c for c in domain.constants if c.name not in declared]
    variables = list({v.name: v for v in goal_variables(problem.goal)}.values()
                     if vocabulary.variables else [])
    objects = [o.name for o in typed + variables]
    index = {name: i for i, name in enumerate(objects)}
    facts = {INIT: list(dict.fromkeys(problem.init)),
             GOAL: list(dict.fromkeys(goal_atoms(problem.goal,
                                                 frozenset(v.name for v in variables))))}
    edges = [(where, atom) for where in (INIT, GOAL) for atom in facts[where]
             if len(atom.args) == 2]
    edges += [(CANDIDATE, Atom(CANDIDATE, (v, o))) for v, o in candidates(typed, variables, domain)]

    nodes = _node_features(typed + variables, index, facts, domain, vocabulary, spatial)
    if variables:
        nodes[len(typed):, vocabulary.node_feature_names(spatial).index(VARIABLE)] = 1.0
    edge_layout = {name: i for i, name in enumerate(vocabulary.edge_feature_names(spatial))}
    edge_features = np.zeros((len(edges), len(edge_layout)), np.float32)
    for k, (where, atom) in enumerate(edges):
        slot = CANDIDATE if where == CANDIDATE else f"{where}:{atom.predicate}"
        edge_features[k, edge_layout[slot]] = 1.0
    edge_index = np.array([[index[a.args[0]] for _, a in edges],
                           [index[a.args[1]] for _, a in edges]], dtype=np.int64)
    if spatial:
        grid = pile_positions(objects, facts[INIT])
        nodes[:, -2:] = grid                                    # pile, height
        for k, (where, _) in enumerate(edges):
            if where == GOAL:
                sender, receiver = edge_index[:, k]
                distance = np.abs(grid[sender] - grid[receiver]).sum()
                edge_features[k, edge_layout["distance"]] = distance
    relations = [(a.args[0], a.args[1], a.predicate) for _, a in edges]
    return ObjectGraph(objects, nodes, edge_index, edge_features, relations, vocabulary, spatial)


def candidates(typed: list[TypedName], variables: list[TypedName],
               domain: Domain) -> list[tuple[str, str]]:
    """``(variable, object)`` for every object whose type (or a supertype) is the variable's:
    the objects a goal variable could be bound to."""
    supertypes = domain.supertypes()
    kinds = {o.name: {a for t in o.types for a in supertypes.get(t, (t,))} for o in typed}
    return [(v.name, o.name) for v in variables for o in typed
            if kinds[o.name] & set(v.types)]


def _node_features(typed: list[TypedName], index: dict[str, int], facts: dict[str, list[Atom]],
                   domain: Domain, vocabulary: Vocabulary, spatial: bool) -> np.ndarray:
    """Types with supertypes, unary facts of init and goal, nullary facts on every node.

    The two spatial columns, when asked for, are left at 0 for the caller to fill.
    """
    supertypes = domain.supertypes()
    layout = {name: i for i, name in enumerate(vocabulary.node_feature_names(spatial))}
    nodes = np.zeros((len(typed), len(layout)), np.float32)
    for row, obj in enumerate(typed):
        for type_name in obj.types:
            for ancestor in supertypes[type_name]:
                nodes[row, layout[f"type:{ancestor}"]] = 1.0
    for where, atoms in facts.items():
        for atom in atoms:
            if len(atom.args) == 1:
                nodes[index[atom.args[0]], layout[f"{where}:{atom.predicate}"]] = 1.0
            elif not atom.args:
                nodes[:, layout[f"{where}:{atom.predicate}"]] = 1.0
    return nodes


def pile_positions(objects: list[str], init: list[Atom]) -> np.ndarray:
    """Each block's (pile, height) in a Blocks initial state; (-1, -1) off the piles.

    Piles are numbered in the order of their bottom blocks among ``objects`` and the number
    is divided by the count of piles, so ``pile`` lies in [0, 1) whatever the problem's size;
    heights count the blocks beneath (0 on the table). Why scale: a model trained on 20-block
    problems (about 10 piles) never sees the pile numbers 50-70 of a 150-block problem, and
    with raw numbers its scores there collapsed (measured on the thesis's suite: some needed
    blocks scored 0.000); scaled, they all scored 0.59 or more.
    """
    on_table = {a.args[0] for a in init if a.predicate == "ontable" and len(a.args) == 1}
    above = {a.args[1]: a.args[0] for a in init if a.predicate == "on" and len(a.args) == 2}
    if not on_table and not above:
        raise ValueError("spatial attributes need a Blocks state (ontable and on facts)")
    bottoms = [o for o in objects if o in on_table]
    position = {}
    for pile, bottom in enumerate(bottoms):
        block, height = bottom, 0
        while block is not None and block not in position:
            position[block] = (pile / len(bottoms), height)
            block, height = above.get(block), height + 1
    return np.array([position.get(o, (-1, -1)) for o in objects], dtype=np.float32)


def disjoint_union(graphs: list[ObjectGraph]) -> ObjectGraph:
    """Many graphs as one with no edges between them: how a GNN trains on a mini-batch.

    Message passing never crosses between components, so each problem's scores are exactly
    what it would get alone; only the node indices of the edges need shifting.
    """
    import torch      # here, not at the top: sgkit plan builds graphs without torch

    offsets = [0]
    for graph in graphs[:-1]:
        offsets.append(offsets[-1] + graph.num_nodes)
    return ObjectGraph(
        objects=[name for g in graphs for name in g.objects],
        node_features=torch.cat([g.node_features for g in graphs]),
        edge_index=torch.cat([g.edge_index + offset for g, offset in zip(graphs, offsets)], dim=1),
        edge_features=torch.cat([g.edge_features for g in graphs]),
        relations=[relation for g in graphs for relation in g.relations],
        vocabulary=graphs[0].vocabulary,
        spatial=graphs[0].spatial)
