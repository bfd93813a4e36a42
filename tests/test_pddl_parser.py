"""The PDDL parser and writer: every feature, every real file, every kind of bad input."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from sgkit import PDDLError, UnsupportedFeature
from sgkit.pddl import (And, Atom, Exists, Forall, ForallEffect, Increase, Literal, Not, Or,
                        TypedName, When, load_domain, load_problem, parse_domain,
                        parse_problem, undeclared_constants, write_domain, write_problem)
from sgkit.grounding import ground
from sgkit.pddl.lexer import read_sexpr
from sgkit.pddl.parser import Parser

ADL_DOMAIN = """
; A domain that uses every feature sgkit supports.
(define (domain Kitchen)
  (:requirements :adl :action-costs)
  (:types appliance tool - object  fridge microwave - appliance  knife - tool
          thing - (either appliance tool))
  (:constants Home - object)
  (:predicates (at ?x - object ?where - object) (open ?f - fridge) (hot ?x)
               (held ?x) (handsfree) (on ?a - appliance))
  (:functions (distance ?a ?b) (total-cost) - number)
  (:action Open
    :parameters (?f - fridge)
    :precondition (and (not (open ?f)) (or (handsfree) (exists (?k - knife) (held ?k))))
    :effect (and (open ?f) (increase (total-cost) 2)))
  (:action heat-all
    :parameters (?m - microwave)
    :precondition (and (forall (?x - tool) (imply (held ?x) (not (= ?x ?m)))))
    :effect (and (forall (?x - tool) (when (held ?x) (hot ?x)))
                 (when (not (on ?m)) (on ?m))
                 (increase (total-cost) (distance ?m Home)))))
"""

ADL_PROBLEM = """
(define (problem warm-up) (:domain kitchen)
  (:objects f1 - fridge m1 - microwave k1 k2 - knife)
  (:init (handsfree) (held k1) (AT k2 home)
         (= (distance m1 home) 3))
  (:goal (and (open f1) (hot k1) (not (held k2))))
  (:metric minimize (total-cost)))
"""


def test_every_feature_is_read_into_the_model():
    domain = parse_domain(ADL_DOMAIN)
    assert domain.name == "kitchen"                      # names are case-insensitive
    assert domain.constants == (TypedName("home", ("object",)),)
    assert TypedName("thing", ("appliance", "tool")) in domain.types
    assert domain.supertypes()["knife"] == ("knife", "tool", "object")
    open_action = domain.action("open")
    assert open_action.precondition == And((
        Not(Atom("open", ("?f",))),
        Or((Atom("handsfree"), Exists((TypedName("?k", ("knife",)),), Atom("held", ("?k",)))))))
    heat = domain.action("heat-all")
    assert isinstance(heat.precondition.parts[0], Forall)
    forall_effect, when_effect, cost = heat.effect.parts
    assert forall_effect == ForallEffect((TypedName("?x", ("tool",)),),
                                         When(Atom("held", ("?x",)), Literal(Atom("hot", ("?x",)))))
    assert when_effect.condition == Not(Atom("on", ("?m",)))
    assert cost == Increase(Atom("distance", ("?m", "home")))
    problem = parse_problem(ADL_PROBLEM, domain)
    assert Atom("at", ("k2", "home")) in problem.init
    assert problem.numeric_init == ((Atom("distance", ("m1", "home")), 3.0),)
    assert problem.metric == "minimize (total-cost)"


def test_writer_round_trips_the_feature_domain():
    domain = parse_domain(ADL_DOMAIN)
    problem = parse_problem(ADL_PROBLEM, domain)
    assert parse_domain(write_domain(domain)) == domain
    assert parse_problem(write_problem(problem), domain) == problem


# --- real files ------------------------------------------------------------------------

# PDDLGym files that sgkit must refuse, and why: each is either malformed or uses a feature
# outside sgkit's list (probabilistic effects).
REFUSED = {
    "easygripper": (PDDLError, "expected a variable"),        # '?obj -ball': a typo in the file
    "explodingblocks": (UnsupportedFeature, "probabilistic"),
    "manyexplodingblockssmallpiles": (UnsupportedFeature, "probabilistic"),
    "manytireworld": (UnsupportedFeature, ":probabilistic-effects"),
    "river": (UnsupportedFeature, ":probabilistic-effects"),
    "tireworld": (UnsupportedFeature, ":probabilistic-effects"),
    "navigation1": (UnsupportedFeature, ":probabilistic-effects"),
    **{f"navigation{i}": (PDDLError, "never closed") for i in range(2, 11)},  # unbalanced files
}


def _domains(root: Path) -> list[Path]:
    return sorted(root.glob("*.pddl"))


def _check_pddlgym(root: Path, problems_per_folder: int | None) -> tuple[int, int]:
    """Parse and round-trip every domain and (a sample of, or all) its problems."""
    parsed_domains = parsed_problems = 0
    for domain_file in _domains(root):
        name = domain_file.stem
        if name in REFUSED:
            error_type, words = REFUSED[name]
            with pytest.raises(error_type, match=words):
                load_domain(domain_file)
            continue
        domain = load_domain(domain_file)
        assert parse_domain(write_domain(domain)) == domain, name
        parsed_domains += 1
        for folder in (root / name, root / f"{name}_test"):
            files = sorted(folder.glob("*.pddl"))
            if problems_per_folder is not None:    # the first few and the largest
                files = sorted(set(files[:problems_per_folder]) |
                               set(sorted(files, key=lambda f: f.stat().st_size)[-1:]))
            for problem_file in files:
                problem = load_problem(problem_file, domain)
                assert parse_problem(write_problem(problem), domain) == problem, problem_file
                parsed_problems += 1
    return parsed_domains, parsed_problems


def test_every_pddlgym_domain_and_sample_problems_parse_and_round_trip(pddlgym_dir):
    domains, problems = _check_pddlgym(pddlgym_dir, problems_per_folder=3)
    assert domains == 71 and problems > 300


@pytest.mark.slow
def test_every_pddlgym_problem_parses_and_round_trips(pddlgym_dir):
    domains, problems = _check_pddlgym(pddlgym_dir, problems_per_folder=None)
    accepted = [d.stem for d in _domains(pddlgym_dir) if d.stem not in REFUSED]
    shipped = sum(len(list((pddlgym_dir / folder).glob("*.pddl")))
                  for name in accepted for folder in (name, f"{name}_test"))
    assert domains == 71 and problems == shipped > 2800


def test_alfred_domain_names_undeclared_constants_resolved_by_problems(alfred_file):
    domain = load_domain(alfred_file)
    assert {"sinkbasintype", "microwavetype", "fridgetype", "knifetype",
            "butterknifetype"} == undeclared_constants(domain)
    assert parse_domain(write_domain(domain)) == domain
    objects = "agent1 - agent loc1 - location sink1 - receptacle apple1 - object " \
              "SinkBasinType MicrowaveType FridgeType - rtype KnifeType ButterKnifeType - otype"
    problem_text = f"""(define (problem p) (:domain alfred) (:objects {objects})
        (:init (atLocation agent1 loc1) (receptacleAtLocation sink1 loc1)
               (receptacleType sink1 SinkBasinType) (holds agent1 apple1) (cleanable apple1))
        (:goal (isClean apple1)))"""
    problem = parse_problem(problem_text, domain)
    assert len(problem.objects) == 9
    missing = problem_text.replace("KnifeType ButterKnifeType - otype", "")
    with pytest.raises(PDDLError, match="butterknifetype, knifetype"):
        parse_problem(missing, domain, file="p.pddl")


# --- errors ----------------------------------------------------------------------------

BLOCKS = """(define (domain b) (:requirements :strips :typing) (:types block)
  (:predicates (on ?x - block ?y - block) (clear ?x - block))
  (:action move :parameters (?x - block ?y - block)
     :precondition (and (clear ?x) (clear ?y))
     :effect (and (on ?x ?y) (not (clear ?y)))))"""


@pytest.mark.parametrize("text, words, line, column", [
    (BLOCKS.replace("(clear ?x) (clear ?y)", "(clear ?x ?y) (clear ?y)"),
     "wrong arity: 'clear' takes 1 argument", 4, 26),
    (BLOCKS.replace("(clear ?x) (clear", "(clean ?x) (clear"), "unknown predicate 'clean'", 4, 26),
    (BLOCKS.replace("(on ?x ?y) (not", "(on ?x ?z) (not"), "unknown variable '\\?z'", 5, 26),
    (BLOCKS.replace("?x - block ?y - block)\n", "?x - blok ?y - block)\n"), "unknown type 'blok'", 3, 35),
    (BLOCKS.replace("(clear ?x - block))", "(clear ?x - block) (on ?a ?b))"),
     "duplicate predicate 'on'", 2, 63),
    (BLOCKS.replace(":effect", ":effects"), "unknown field ':effects'", 5, 6),
    (BLOCKS[:-1], "never closed", 5, None),
    (BLOCKS + ")", "unbalanced", 5, None),
    (BLOCKS.replace("(define (domain b)", "(define (problem b)"), "expected '\\(domain name\\)'", 1, 9),
    ("", "empty input", 1, 1),
    ("\x00\x01garbage", "binary data", 1, 1),
    (BLOCKS.replace("(clear ?x) (clear", "(clear ?x)\x00(clear"), "binary data", 4, 35),
    ("hello", "expected '\\('", 1, 1),
    ("(" * 50_000, "nested more than 200 levels deep", 1, 201),
    (BLOCKS.replace("(domain b)", "(domain ?b)"), "the variable '\\?b'", 1, 17),
    (BLOCKS.replace(":action move", ":action ?move"), "the variable '\\?move'", 3, 12),
])
def test_malformed_domains_give_located_errors(text, words, line, column):
    assert parse_domain(BLOCKS).name == "b"       # the unmodified text parses
    with pytest.raises(PDDLError, match=words) as caught:
        parse_domain(text, file="bad.pddl")
    assert caught.value.file == "bad.pddl"
    assert caught.value.line == line
    if column is not None:
        assert caught.value.column == column
    assert str(caught.value).startswith(f"bad.pddl:{line}:")


def test_problem_errors_name_unknown_objects_and_duplicates():
    domain = parse_domain(BLOCKS)
    good = "(define (problem p) (:domain b) (:objects a c - block) (:init (clear a)) (:goal (on a c)))"
    assert parse_problem(good, domain).goal == Atom("on", ("a", "c"))
    cases = {
        good.replace("(on a c)", "(on a d)"): "unknown object 'd'",
        good.replace("a c - block", "a a - block"): "duplicate name 'a'",
        good.replace("(:domain b)", "(:domain other)"): "domain 'other'",
        good.replace("(:goal (on a c))", ""): "missing '\\(:goal",
        good.replace("(clear a)", "(clear a c)"): "wrong arity",
        good.replace("- block", "- rock"): "unknown type 'rock'",
    }
    for text, words in cases.items():
        with pytest.raises(PDDLError, match=words):
            parse_problem(text, domain, file="p.pddl")


@pytest.mark.parametrize("construct, text", [
    ("numeric comparison", "(define (domain d) (:predicates (p)) (:functions (fuel))"
     " (:action a :parameters () :precondition (> (fuel) 1) :effect (p)))"),
    ("decrease", "(define (domain d) (:predicates (p)) (:functions (fuel))"
     " (:action a :parameters () :precondition (p) :effect (decrease (fuel) 1)))"),
    (":durative-action", "(define (domain d) (:durative-action a))"),
    (":numeric-fluents", "(define (domain d) (:requirements :numeric-fluents))"),
])
def test_unsupported_constructs_are_named(construct, text):
    with pytest.raises(UnsupportedFeature, match=construct):
        parse_domain(text)


def test_undeclared_requirements_warn_and_strict_mode_refuses():
    text = BLOCKS.replace("(and (clear ?x) (clear ?y))", "(or (clear ?x) (not (clear ?y)))")
    parser = Parser("w.pddl")
    parser.domain(read_sexpr(text, "w.pddl"))
    assert any(":disjunctive-preconditions" in w for w in parser.warnings)
    assert any(":negative-preconditions" in w for w in parser.warnings)
    with pytest.raises(PDDLError, match="does not declare it"):
        parse_domain(text, strict=True)
    assert parse_domain(BLOCKS, strict=True).name == "b"


# IPC logistics00 (2000) declares `(in ?obj ?obj)`; this is a small domain of the same kind.
REPEATED = """(define (domain lift) (:requirements :strips)
  (:predicates (box ?obj) (in ?obj ?obj) (at ?obj ?loc))
  (:action load :parameters (?b ?t ?l)
     :precondition (and (box ?b) (at ?b ?l) (at ?t ?l))
     :effect (and (in ?b ?t) (not (at ?b ?l)))))"""


def test_a_declaration_may_repeat_a_parameter_name_with_a_warning():
    parser = Parser("lift.pddl")
    domain = parser.domain(read_sexpr(REPEATED, "lift.pddl"))
    assert domain.predicate("in").arity == 2
    assert parser.warnings == ["lift.pddl:2:36: warning: repeated name '?obj' in the "
                               "parameters of 'in' (a declaration only counts its arguments)"]
    # Written back, the repeated name is made distinct (strict readers refuse it); the
    # declaration keeps its arity and types, and everything else round-trips.
    written = parse_domain(write_domain(domain))
    assert "(in ?obj ?obj-2)" in write_domain(domain)
    assert ([p.types for p in written.predicate("in").parameters]
            == [p.types for p in domain.predicate("in").parameters])
    assert written.actions == domain.actions and written.types == domain.types
    problem = parse_problem("""(define (problem p) (:domain lift) (:objects b t l)
        (:init (box b) (at b l) (at t l)) (:goal (in b t)))""", domain)
    assert ground(domain, problem).operators


@pytest.mark.parametrize("old, new, line, column", [
    ("(?b ?t ?l)", "(?b ?t ?b)", 3, 36),                                # action parameters
    ("(at ?t ?l))", "(exists (?x ?x) (at ?x ?l)))", 4, 57),           # a quantifier
])
def test_names_that_bind_must_still_be_distinct(old, new, line, column):
    with pytest.raises(PDDLError, match="duplicate name") as caught:
        parse_domain(REPEATED.replace(old, new), file="lift.pddl")
    assert (caught.value.line, caught.value.column) == (line, column)


def test_comments_case_and_commas_are_read_like_fast_downward():
    text = BLOCKS.replace("(clear ?x) (clear ?y)", "(CLEAR ?X) ; a comment (\n (clear ?y)")
    assert parse_domain(text) == parse_domain(BLOCKS)
    assert read_sexpr("(a, b)") == ["a", "b"]


def test_corrupted_real_files_only_ever_raise_pddl_errors(pddlgym_dir):
    """Truncations and random byte damage of real files: a PDDLError or a parse, nothing else."""
    rng = random.Random(7)
    files = [pddlgym_dir / "blocks.pddl", pddlgym_dir / "gripper.pddl",
             pddlgym_dir / "sokoban.pddl", pddlgym_dir / "manylogistics.pddl"]
    outcomes = {"parsed": 0, "error": 0}
    for path in files:
        text = path.read_text()
        for _ in range(60):
            cut = rng.randrange(len(text))
            damaged = [text[:cut],                                      # truncated
                       text[:cut] + rng.choice("()?-;\x00é") + text[cut + 1:],  # one byte changed
                       text[:cut] + text[cut + rng.randrange(1, 40):]]  # a chunk removed
            for variant in damaged:
                try:
                    parse_domain(variant, file=str(path))
                    outcomes["parsed"] += 1
                except PDDLError as error:
                    assert error.line is None or error.line >= 1
                    outcomes["error"] += 1
    assert outcomes["error"] > 100      # the damage was real


def test_invalid_utf8_is_located_by_line_and_column(tmp_path):
    path = tmp_path / "latin1.pddl"
    text = BLOCKS.replace("(on ?x ?y) (not", "(on ?x ?y) (not ; caf\xe9")
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(PDDLError, match="not a text file") as caught:
        load_domain(path)
    assert (caught.value.line, caught.value.column) == (5, 40)


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.pddl"
    path.write_bytes(b"\xef\xbb\xbf" + BLOCKS.encode())
    assert load_domain(path).name == "b"
    with pytest.raises(PDDLError) as caught:           # columns still count from 1
        parse_domain("\ufeff" + BLOCKS.replace(":effect", ":effects"))
    assert (caught.value.line, caught.value.column) == (5, 6)


def test_unreadable_files_are_pddl_errors(tmp_path):
    binary = tmp_path / "garbage.pddl"
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(PDDLError, match="not a text file"):
        load_domain(binary)
    with pytest.raises(PDDLError, match="cannot read file"):
        load_domain(tmp_path / "missing.pddl")
