"""Tests for sgkit.pddl.walk (the one walk over formulas and effects) and sgkit.pddl.files.

The formulas are small and hand-written so that each expected answer can be read off them;
the domain below has a formula of every kind (and, or, not, imply, exists, forall), a
derived predicate, and effects of every kind (when, forall, a cost by a function term).
"""

from __future__ import annotations

from sgkit.pddl import (And, Atom, Exists, Forall, Imply, Literal, Not, Or, TypedName, load,
                        parse_domain, planning_domain)
from sgkit.pddl.model import TRUE, ForallEffect, Increase, When
from sgkit.pddl.walk import (free_variables, goal_objects, map_atoms, quantified_types,
                             quantified_variables, scoped_atoms, signed_atoms, substitute, walk)

ROOM = """(define (domain room)
  (:requirements :typing :adl :derived-predicates :action-costs)
  (:types box place)
  (:constants door - place)
  (:predicates (at ?b - box ?p - place) (open ?p - place) (full ?p - place) (pickup ?b - box))
  (:functions (total-cost) - number (walk ?p ?q - place) - number)
  (:derived (full ?p - place) (forall (?b - box) (at ?b ?p)))
  (:action move
    :parameters (?b - box ?from ?to - place)
    :precondition (and (pickup ?b) (at ?b ?from) (imply (open door) (not (full ?to)))
                       (or (open ?to) (exists (?c - box) (at ?c ?to))))
    :effect (and (not (at ?b ?from)) (at ?b ?to)
                 (when (open ?to) (open door))
                 (forall (?c - box) (when (at ?c ?from) (not (open ?from))))
                 (increase (total-cost) (walk ?from ?to))))
  ; (:actions pickup)
)"""

PROBLEM = """(define (problem two) (:domain room)
  (:objects b1 b2 - box hall - place)
  (:init (at b1 hall) (pickup b1) (= (walk hall door) 3) (= (walk door hall) 3)
         (= (walk hall hall) 0) (= (walk door door) 0))
  (:goal (at b1 door)))"""


def at(*args: str) -> Atom:
    return Atom("at", args)


BOX = (TypedName("?b", ("box",)),)
#: (forall (?b - box) (and (at ?b ?p) (not (exists (?c - box) (imply (at ?c ?b) (at ?c k))))))
NESTED = Forall(BOX, And((at("?b", "?p"),
                          Not(Exists((TypedName("?c", ("crate", "box")),),
                                     Imply(at("?c", "?b"), at("?c", "k")))))))


def domain():
    return parse_domain(ROOM, "room.pddl")


def test_walk_visits_parents_first_in_written_order():
    kinds = [type(node).__name__ for node in walk(NESTED)]
    assert kinds == ["Forall", "And", "Atom", "Not", "Exists", "Imply", "Atom", "Atom"]
    assert [n for n in walk(NESTED) if isinstance(n, Atom)] == [
        at("?b", "?p"), at("?c", "?b"), at("?c", "k")]


def test_walk_into_stops_below_the_named_types():
    conjunction = And((at("a", "b"), And((Or((at("c", "d"),)),)), Not(at("e", "f"))))
    assert list(walk(conjunction, into=(And,))) == [
        conjunction, at("a", "b"), conjunction.parts[1], Or((at("c", "d"),)),
        Not(at("e", "f"))]
    assert list(walk(at("a", "b"), into=(And,))) == [at("a", "b")]


def test_walk_reads_every_kind_of_effect():
    effect = domain().action("move").effect
    kinds = {type(node) for node in walk(effect)}
    assert {Literal, When, ForallEffect, Increase, Atom} <= kinds
    atoms = [n for n in walk(effect) if isinstance(n, Atom)]
    # the literals, the when conditions (written before their effects) and the cost's term
    assert atoms == [at("?b", "?from"), at("?b", "?to"), Atom("open", ("?to",)),
                     Atom("open", ("door",)), at("?c", "?from"), Atom("open", ("?from",)),
                     Atom("walk", ("?from", "?to"))]


def test_scoped_atoms_know_the_types_of_the_variables_above_them():
    scoped = list(scoped_atoms(NESTED, {"?p": ("place",)}))
    assert [scope for _, scope in scoped] == [
        {"?p": ("place",), "?b": ("box",)},
        {"?p": ("place",), "?b": ("box",), "?c": ("crate", "box")},
        {"?p": ("place",), "?b": ("box",), "?c": ("crate", "box")}]
    effect = domain().action("move").effect
    in_forall = [scope for atom, scope in scoped_atoms(effect) if "?c" in atom.args]
    assert in_forall == [{"?c": ("box",)}]


def test_scoped_atoms_leave_the_callers_scope_alone():
    outer = {"?p": ("place",)}
    list(scoped_atoms(NESTED, outer))
    assert outer == {"?p": ("place",)}


def test_signed_atoms_flip_under_not_and_an_implications_condition():
    assert list(signed_atoms(NESTED)) == [
        (at("?b", "?p"), True), (at("?c", "?b"), True), (at("?c", "k"), False)]
    assert list(signed_atoms(Not(Not(at("a", "b"))))) == [(at("a", "b"), True)]


def test_signed_atoms_of_a_derived_rule_body():
    rule = domain().derived[0]
    assert list(signed_atoms(rule.body)) == [(at("?b", "?p"), True)]


def test_free_variables_in_order_once_each_without_the_quantified_ones():
    formula = And((at("?y", "?x"), Exists(BOX, at("?b", "?y")), at("?x", "?z"),
                   at("?z", "?z")))
    assert free_variables(formula) == ["?y", "?x", "?z"]
    assert free_variables(NESTED) == ["?p"]
    assert free_variables(at("a", "b")) == []


def test_a_quantifier_shadows_a_free_variable_of_the_same_name_only_inside_it():
    formula = And((at("?b", "x"), Forall(BOX, at("?b", "y"))))
    assert free_variables(formula) == ["?b"]


def test_quantified_variables_and_types_reach_through_every_connective():
    assert quantified_variables(NESTED) == [BOX[0], TypedName("?c", ("crate", "box"))]
    assert quantified_types(NESTED) == {"box", "crate"}
    assert quantified_types(Or((at("a", "b"), Imply(Exists(BOX, at("?b", "a")), TRUE)))) == {
        "box"}
    assert quantified_types(at("a", "b")) == set()


def test_substitute_replaces_free_variables_and_respects_shadowing():
    binding = {"?p": "hall", "?b": "b9", "?c": "c9"}
    assert substitute(NESTED, binding) == Forall(BOX, And((
        at("?b", "hall"),
        Not(Exists((TypedName("?c", ("crate", "box")),),
                   Imply(at("?c", "?b"), at("?c", "k")))))))
    assert substitute(Or((at("?b", "?p"), Not(at("?p", "?q")))), binding) == Or((
        at("b9", "hall"), Not(at("hall", "?q"))))


def test_substitute_grounds_a_derived_rule_body():
    rule = domain().derived[0]
    assert substitute(rule.body, {"?p": "hall"}) == Forall(BOX, at("?b", "hall"))


def test_map_atoms_drops_from_and_or_and_makes_true_elsewhere():
    def no_pickup(atom, _):
        return None if atom.predicate == "pickup" else atom

    pickup = Atom("pickup", ("?b",))
    formula = And((pickup, Or((pickup, at("?b", "x"))), Not(pickup), Forall(BOX, pickup)))
    assert map_atoms(formula, no_pickup) == And((Or((at("?b", "x"),)), Not(TRUE),
                                                 Forall(BOX, TRUE)))
    assert map_atoms(pickup, no_pickup) == TRUE


def test_map_atoms_tells_which_variables_are_bound():
    seen = []
    map_atoms(NESTED, lambda atom, bound: seen.append(bound) or atom)
    assert seen == [frozenset({"?b"}), frozenset({"?b", "?c"}), frozenset({"?b", "?c"})]


def test_goal_objects_are_the_names_that_are_not_variables():
    assert goal_objects(NESTED) == {"k"}
    assert goal_objects(And((at("a", "b"), Not(at("?x", "c"))))) == {"a", "b", "c"}


def test_load_drops_the_action_predicates_a_comment_declares(tmp_path):
    (tmp_path / "room.pddl").write_text(ROOM)
    (tmp_path / "two.pddl").write_text(PROBLEM)
    domain, problem = load(tmp_path / "room.pddl", tmp_path / "two.pddl")
    assert "pickup" not in {p.name for p in domain.predicates}
    assert not any(atom.predicate == "pickup" for atom in problem.init)
    assert not any(isinstance(n, Atom) and n.predicate == "pickup"
                   for n in walk(domain.action("move").precondition))
    assert planning_domain(tmp_path / "room.pddl") == domain
    written, kept = load(tmp_path / "room.pddl", tmp_path / "two.pddl",
                         keep_action_predicates=True)
    assert "pickup" in {p.name for p in written.predicates}
    assert Atom("pickup", ("b1",)) in kept.init
