"""PLOI's object graph (thesis Figure 9) and spatial attributes (3.2.4) on hand-made problems."""

from __future__ import annotations

import pytest
import torch

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.learning.graphs import (Vocabulary, disjoint_union, goal_atoms, object_graph,
                                   pile_positions)
from sgkit.pddl import load, parse_domain, parse_problem
from sgkit.pddl.model import Atom

# Piles: b on a (a on the table) and c alone. Goal: the tower a on c on b, a clear.
TINY = """(define (problem tiny) (:domain blocks) (:objects a b c - block)
  (:init (ontable a) (on b a) (clear b) (ontable c) (clear c) (handempty))
  (:goal (and (on a c) (on c b) (clear a))))"""


@pytest.fixture(scope="module")
def domain():
    return blocks_domain()


@pytest.fixture(scope="module")
def tiny(domain):
    return parse_problem(TINY, domain, "tiny.pddl")


def features(graph, names, row):
    """The named features of one node (or edge) row, as a dict."""
    return dict(zip(names, row.tolist()))


def test_vocabulary_of_blocks_is_sorted_by_arity(domain):
    vocabulary = Vocabulary.from_domain(domain)
    assert vocabulary.types == ("block", "object")
    assert vocabulary.nullary == ("handempty",)
    assert vocabulary.unary == ("clear", "holding", "ontable")
    assert vocabulary.binary == ("on",)
    assert Vocabulary.from_dict(vocabulary.to_dict()) == vocabulary


def test_node_features_of_a_tiny_problem(domain, tiny):
    graph = object_graph(domain, tiny)
    assert graph.objects == ["a", "b", "c"]
    names = graph.vocabulary.node_feature_names()
    assert names == ["type:block", "type:object", "init:clear", "init:holding", "init:ontable",
                     "goal:clear", "goal:holding", "goal:ontable", "init:handempty",
                     "goal:handempty"]
    expected = {
        "a": [1, 1, 0, 0, 1, 1, 0, 0, 1, 0],      # on the table; the goal wants it clear
        "b": [1, 1, 1, 0, 0, 0, 0, 0, 1, 0],      # clear, on a
        "c": [1, 1, 1, 0, 1, 0, 0, 0, 1, 0],      # clear and on the table
    }
    assert graph.node_features.dtype == torch.float32
    for row, name in enumerate(graph.objects):
        assert graph.node_features[row].tolist() == expected[name], name
    assert features(graph, names, graph.node_features[0])["init:handempty"] == 1.0  # broadcast


def test_edges_are_binary_facts_of_init_then_goal(domain, tiny):
    graph = object_graph(domain, tiny)
    assert graph.vocabulary.edge_feature_names() == ["init:on", "goal:on"]
    assert graph.relations == [("b", "a", "on"), ("a", "c", "on"), ("c", "b", "on")]
    assert graph.edge_index.tolist() == [[1, 0, 2], [0, 2, 1]]      # senders, receivers
    assert graph.edge_index.dtype == torch.long
    assert graph.edge_features.tolist() == [[1, 0], [0, 1], [0, 1]]


def test_a_fact_in_init_and_goal_gives_two_edges(domain):
    problem = parse_problem("""(define (problem p) (:domain blocks) (:objects a b - block)
      (:init (ontable b) (on a b) (clear a) (handempty)) (:goal (on a b)))""", domain)
    graph = object_graph(domain, problem)
    assert graph.relations == [("a", "b", "on"), ("a", "b", "on")]
    assert graph.edge_features.tolist() == [[1, 0], [0, 1]]


def test_spatial_attributes_pile_height_and_goal_distance(domain, tiny):
    graph = object_graph(domain, tiny, spatial=True)
    names = graph.vocabulary.node_feature_names(spatial=True)
    assert names[-2:] == ["pile", "height"]
    # Piles are numbered by their bottom blocks in object order, a's then c's, and scaled
    # by the number of piles (2): a's pile is 0, c's is 0.5.
    assert graph.node_features[:, -2:].tolist() == [[0, 0], [0, 1], [0.5, 0]]
    assert graph.vocabulary.edge_feature_names(spatial=True) == ["init:on", "goal:on", "distance"]
    # init on(b, a): no distance; goal on(a, c): |0-0.5| + |0-0| = 0.5; on(c, b): 0.5 + 1.
    assert graph.edge_features[:, -1].tolist() == [0, 0.5, 1.5]


def test_pile_positions_mark_a_held_block_off_the_piles():
    init = [Atom("ontable", ("a",)), Atom("on", ("b", "a")), Atom("holding", ("c",)),
            Atom("ontable", ("d",))]
    assert pile_positions(["a", "b", "c", "d"], init).tolist() == [[0, 0], [0, 1], [-1, -1],
                                                                   [0.5, 0]]
    with pytest.raises(ValueError, match="Blocks state"):
        pile_positions(["x"], [Atom("at", ("x",))])


def test_supertypes_are_one_hot_too():
    domain = parse_domain("""(define (domain shapes) (:requirements :typing)
      (:types block - object cube - block ball)
      (:predicates (on ?x - object ?y - object) (red ?x - object)))""")
    problem = parse_problem("""(define (problem p) (:domain shapes)
      (:objects k - cube s - ball) (:init (red k) (on k s)) (:goal (red s)))""", domain)
    graph = object_graph(domain, problem)
    names = graph.vocabulary.node_feature_names()
    cube, ball = (features(graph, names, row) for row in graph.node_features)
    assert [cube[f"type:{t}"] for t in ("ball", "block", "cube", "object")] == [0, 1, 1, 1]
    assert [ball[f"type:{t}"] for t in ("ball", "block", "cube", "object")] == [1, 0, 0, 1]
    assert (cube["init:red"], cube["goal:red"], ball["init:red"], ball["goal:red"]) == (1, 0, 0, 1)


def test_constants_are_nodes_after_the_objects():
    domain = parse_domain("""(define (domain rooms) (:requirements :typing)
      (:types room ball) (:constants hall - room)
      (:predicates (at ?b - ball ?r - room)))""")
    problem = parse_problem("""(define (problem p) (:domain rooms)
      (:objects kitchen - room b - ball) (:init (at b kitchen)) (:goal (at b hall)))""", domain)
    graph = object_graph(domain, problem)
    assert graph.objects == ["kitchen", "b", "hall"]
    assert graph.edge_index.tolist() == [[1, 1], [0, 2]]


def test_goal_atoms_skip_negations_and_variables(domain):
    problem = parse_problem("""(define (problem p) (:domain blocks) (:objects a b - block)
      (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))
      (:goal (and (on a b) (not (ontable a)) (exists (?x - block) (and (on ?x a) (clear b))))))""",
                            domain)
    assert goal_atoms(problem.goal) == [Atom("on", ("a", "b")), Atom("clear", ("b",))]


def test_goal_variables_become_nodes_joined_to_their_candidates(kitchen):
    domain, task = kitchen
    problem = task(eggs=2, apples=1, counters=2, wanted="egg", seed=0)
    plain = object_graph(domain, problem)
    assert plain.objects == ["e1", "e2", "a1", "f1", "c1", "c2"]
    assert [r[2] for r in plain.relations] == ["in"] * 3        # the init's: no goal in sight
    vocabulary = Vocabulary.from_domain(domain, variables=True)
    graph = object_graph(domain, problem, vocabulary=vocabulary)
    assert graph.objects == ["e1", "e2", "a1", "f1", "c1", "c2", "?o", "?r"]
    names = vocabulary.node_feature_names()
    o, r = (features(graph, names, row) for row in graph.node_features[-2:])
    assert (o["variable"], o["type:egg"], o["type:item"], o["goal:cool"]) == (1, 1, 1, 1)
    assert (r["variable"], r["type:counter"], r["goal:cool"]) == (1, 1, 0)
    assert features(graph, names, graph.node_features[0])["variable"] == 0
    # The goal's atom over the two variables, then each variable to the objects of its type.
    goal_edges = [rel for rel in graph.relations if "?o" in rel or "?r" in rel]
    assert goal_edges == [("?o", "?r", "in"), ("?o", "e1", "goal:candidate"),
                          ("?o", "e2", "goal:candidate"), ("?r", "c1", "goal:candidate"),
                          ("?r", "c2", "goal:candidate")]
    edge_names = vocabulary.edge_feature_names()
    first = features(graph, edge_names, graph.edge_features[graph.relations.index(goal_edges[0])])
    assert first["goal:in"] == 1 and first["goal:candidate"] == 0
    assert Vocabulary.from_dict(vocabulary.to_dict()) == vocabulary
    old = {k: v for k, v in vocabulary.to_dict().items() if k != "variables"}
    assert Vocabulary.from_dict(old).variables is False          # checkpoints before this


def test_goal_atoms_over_variables_only_when_asked(domain):
    problem = parse_problem("""(define (problem p) (:domain blocks) (:objects a b - block)
      (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))
      (:goal (exists (?x - block) (and (on ?x a) (clear b)))))""", domain)
    assert goal_atoms(problem.goal) == [Atom("clear", ("b",))]
    assert goal_atoms(problem.goal, frozenset({"?x"})) == [Atom("on", ("?x", "a")),
                                                          Atom("clear", ("b",))]


def test_vocabulary_check_names_the_unknown_names(domain, pddlgym_dir):
    vocabulary = Vocabulary.from_domain(domain)
    other, problem = load(pddlgym_dir / "blocks.pddl", pddlgym_dir / "blocks" / "problem1.pddl")
    with pytest.raises(ValueError) as error:
        vocabulary.check(other)
    message = str(error.value)
    assert "type robot" in message and "predicate handfull/1" in message
    assert "predicate handempty/1" in message          # nullary in sgkit's Blocks
    assert "\n" not in message
    with pytest.raises(ValueError, match="type robot"):
        object_graph(other, problem, vocabulary=vocabulary)
    vocabulary.check(domain)                           # its own domain passes


def test_graphs_are_deterministic(domain):
    problem = generate(30, 10, seed=4)
    first, second = object_graph(domain, problem, True), object_graph(domain, problem, True)
    assert first.objects == second.objects and first.relations == second.relations
    assert torch.equal(first.node_features, second.node_features)
    assert torch.equal(first.edge_index, second.edge_index)
    assert torch.equal(first.edge_features, second.edge_features)


def test_disjoint_union_shifts_edges(domain, tiny):
    other = generate(5, 3, seed=1)
    small, large = object_graph(domain, tiny), object_graph(domain, other)
    union = disjoint_union([small, large])
    assert union.num_nodes == small.num_nodes + large.num_nodes
    assert torch.equal(union.edge_index[:, :3], small.edge_index)
    assert torch.equal(union.edge_index[:, 3:], large.edge_index + small.num_nodes)
    assert torch.equal(union.node_features[3:], large.node_features)
