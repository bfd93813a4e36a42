"""Tests for sgkit.pddl.typecheck: every atom's arguments have the types its predicate takes.

The domain is a small one of our own with a type hierarchy, an ``either`` parameter, a
constant, an untyped (``object``) parameter and every place an atom can stand: init, goal,
precondition, quantifier, effect, effect condition, universal effect and a cost function.
"""

from __future__ import annotations

import pytest

from sgkit import PDDLError
from sgkit.cli import main
from sgkit.pddl import load, parse_domain, parse_problem, typecheck

SHOP = """(define (domain shop)
  (:requirements :typing :adl :action-costs)
  (:types fruit tool - item apple - fruit item place - object)
  (:constants knife - tool)
  (:predicates (at ?i - item ?p - place) (ripe ?f - fruit) (sharp ?t - tool)
               (near ?x ?y) (held ?i - (either fruit tool)))
  (:functions (total-cost) - number (walk ?from ?to - place) - number)
  (:action cut
    :parameters (?f - apple ?p - place)
    :precondition (and (ripe ?f) (at ?f ?p) (sharp knife)
                       (exists (?t - tool) (at ?t ?p)))
    :effect (and (not (ripe ?f))
                 (when (held knife) (held ?f))
                 (forall (?t - tool) (not (sharp ?t)))
                 (increase (total-cost) (walk ?p ?p)))))"""

MARKET = """(define (problem market) (:domain shop)
  (:objects a1 - apple pear - fruit saw - tool stall road - place)
  (:init (ripe a1) (ripe pear) (at a1 stall) (sharp saw) (near a1 road)
         (= (walk stall road) 2) (= (walk stall stall) 0) (= (walk road road) 0))
  (:goal (and (held a1) (at saw road))))"""


def test_a_well_typed_domain_and_problem_pass():
    domain = parse_domain(SHOP, "shop.pddl")
    typecheck.check(domain)
    typecheck.check(domain, parse_problem(MARKET, domain, "market.pddl"))


@pytest.mark.parametrize("old, new, where, words", [
    # init: a place is no fruit
    ("(ripe pear)", "(ripe road)", (3, 20),
     "(ripe road): argument 1 of 'ripe' is 'road' of type 'place', but 'ripe' expects 'fruit'"),
    # the goal: argument 2 of at must be a place
    ("(at saw road)", "(at saw pear)", (5, 25), "argument 2 of 'at' is 'pear' of type 'fruit'"),
    # a numeric fact's function arguments
    ("(= (walk stall road) 2)", "(= (walk stall saw) 2)", (4, 13),
     "argument 2 of 'walk' is 'saw' of type 'tool', but 'walk' expects 'place'"),
])
def test_problem_atoms_of_the_wrong_type_are_located(old, new, where, words):
    domain = parse_domain(SHOP, "shop.pddl")
    problem = parse_problem(MARKET.replace(old, new), domain, "market.pddl")
    with pytest.raises(PDDLError) as caught:
        typecheck.check(domain, problem)
    error = caught.value
    assert (error.file, error.line, error.column) == ("market.pddl", *where)
    assert words in error.message and error.message.startswith("ill-typed ")


@pytest.mark.parametrize("old, new, where, words", [
    # a precondition: a constant of the wrong type
    ("(sharp knife)", "(ripe knife)", (10, 45), "'knife' of type 'tool', but 'ripe' expects 'fruit'"),
    # inside a quantifier: the quantified variable's type counts
    ("(exists (?t - tool) (at ?t ?p))", "(exists (?t - tool) (ripe ?t))", (11, 44),
     "'?t' of type 'tool'"),
    # an effect
    ("(not (ripe ?f))", "(not (sharp ?f))", (12, 23), "'?f' of type 'apple', but 'sharp'"),
    # a universal effect
    ("(not (sharp ?t))", "(not (ripe ?t))", (14, 43), "'?t' of type 'tool', but 'ripe'"),
    # a conditional effect's condition: an object parameter is too general for fruit
    ("(when (held knife)", "(when (ripe ?p)", (13, 24), "'?p' of type 'place'"),
    # the cost function's arguments
    ("(walk ?p ?p)", "(walk ?f ?p)", (15, 41), "argument 1 of 'walk' is '?f' of type 'apple'"),
])
def test_action_atoms_of_the_wrong_type_are_located(old, new, where, words):
    domain = parse_domain(SHOP.replace(old, new), "shop.pddl")
    with pytest.raises(PDDLError, match="ill-typed") as caught:
        typecheck.check(domain)
    assert (caught.value.file, caught.value.line, caught.value.column) == ("shop.pddl", *where)
    assert words in caught.value.message


def test_subtypes_either_and_object_follow_the_declared_hierarchy():
    supertypes = parse_domain(SHOP).supertypes()
    assert typecheck.fits(("apple",), ("item",), supertypes)          # apple < fruit < item
    assert typecheck.fits(("apple",), ("object",), supertypes)        # object takes all
    assert not typecheck.fits(("item",), ("fruit",), supertypes)      # not the other way
    assert typecheck.fits(("tool",), ("fruit", "tool"), supertypes)   # either: one suffices
    assert typecheck.fits(("apple", "tool"), ("item",), supertypes)   # either argument: all
    assert not typecheck.fits(("apple", "place"), ("item",), supertypes)
    assert not typecheck.fits(("object",), ("place",), supertypes)


def test_either_parameters_and_untyped_ones_accept_what_they_declare():
    domain = parse_domain(SHOP)
    for goal in ("(held saw)", "(held a1)", "(near saw stall)"):
        typecheck.check(domain, parse_problem(MARKET.replace("(held a1)", goal), domain))
    with pytest.raises(PDDLError, match="expects '\\(either fruit tool\\)'"):
        typecheck.check(domain, parse_problem(MARKET.replace("(held a1)", "(held road)"), domain))


def test_loading_and_sgkit_check_refuse_an_ill_typed_problem(tmp_path, capsys):
    domain_file, problem_file = tmp_path / "shop.pddl", tmp_path / "market.pddl"
    domain_file.write_text(SHOP)
    problem_file.write_text(MARKET.replace("(ripe pear)", "(ripe road)"))
    with pytest.raises(PDDLError, match=f"^{problem_file}:3:20: ill-typed \\(ripe road\\)"):
        load(domain_file, problem_file)
    assert main(["check", str(domain_file), str(problem_file)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"sgkit: {problem_file}:3:20: ill-typed (ripe road)")
    problem_file.write_text(MARKET)
    assert main(["check", str(domain_file), str(problem_file)]) == 0
