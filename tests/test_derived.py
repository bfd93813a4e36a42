"""Derived predicates (PDDL 2.2) and conditions compiled into axioms, end to end.

Small domains of our own for each construct, then PDDLGym's derived-predicate domains and
the IPC domains of tests/data/ipc/. The central check compares two independent readings:
the ground task's axioms (``Task.close``) and successor generator against the validator's
lifted semantics (``sgkit.validate.semantics.derive`` and ``holds``), state by state along
random walks.
"""

from __future__ import annotations

import random
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import START_MB, run_sgkit
from sgkit.cli import main
from sgkit.errors import GroundingLimit, PDDLError
from sgkit.grounding import ground
from sgkit.grounding.axioms import DNF_LIMIT, negated_conditions
from sgkit.grounding.ground import Grounder
from sgkit.heuristics import HEURISTICS, make_heuristic
from sgkit.limits import EXIT_MARGIN
from sgkit.pddl import Atom, load, parse_domain, parse_problem, write_domain
from sgkit.planner import solve, solve_task
from sgkit.validate import validate_plan
from sgkit.validate.semantics import World, derive, holds, strata

DATA = Path(__file__).parent / "data"
IPC = DATA / "ipc"
PDDLGYM = DATA / "external" / "pddlgym" / "pddl"

PATHS = """
(define (domain paths)
  (:requirements :strips :typing :negative-preconditions :derived-predicates
                 :disjunctive-preconditions :existential-preconditions
                 :universal-preconditions)
  (:types node)
  (:predicates (edge ?a ?b - node) (open ?a ?b - node) (reach ?a ?b - node)
               (isolated ?a - node) (done))
  ; transitive closure (positive recursion), then its negation one stratum up
  (:derived (reach ?a ?b)
    (or (open ?a ?b) (exists (?c - node) (and (open ?a ?c) (reach ?c ?b)))))
  (:derived (isolated ?a) (forall (?b - node) (not (reach ?b ?a))))
  (:action build
    :parameters (?a ?b - node)
    :precondition (and (edge ?a ?b) (not (open ?a ?b)))
    :effect (open ?a ?b))
  (:action cut
    :parameters (?a ?b - node)
    :precondition (and (open ?a ?b) (not (isolated ?a)))
    :effect (not (open ?a ?b)))
  (:action finish
    :parameters ()
    :precondition (forall (?b - node) (or (isolated ?b) (reach ?b ?b) (exists (?c - node) (reach ?c ?b))))
    :effect (done)))
"""

PATHS_PROBLEM = """
(define (problem paths-4) (:domain paths)
  (:objects n1 n2 n3 n4 - node)
  (:init (edge n1 n2) (edge n2 n3) (edge n3 n4) (edge n4 n1) (open n4 n1))
  (:goal (and (reach n2 n4) (isolated n1) (done))))
"""


def paths():
    domain = parse_domain(PATHS, "paths.pddl")
    return domain, parse_problem(PATHS_PROBLEM, domain, "paths-4.pddl")


def wide(n: int) -> tuple:
    """An action whose precondition is a forall over a disjunction: a DNF of 2^n parts."""
    domain = parse_domain("""
    (define (domain wide) (:requirements :adl)
      (:predicates (p ?x) (q ?x) (done))
      (:action flip :parameters (?x) :precondition (not (p ?x)) :effect (p ?x))
      (:action finish :parameters ()
        :precondition (forall (?x) (or (p ?x) (q ?x)))
        :effect (done)))""")
    objects = " ".join(f"o{i}" for i in range(n))
    init = " ".join(f"(q o{i})" for i in range(0, n, 2))
    problem = parse_problem(f"(define (problem wide-{n}) (:domain wide) (:objects {objects}) "
                            f"(:init {init}) (:goal (done)))", domain)
    return domain, problem


def ipc_files(name: str) -> tuple[Path, Path]:
    folder = IPC / name
    return folder / "domain.pddl", next(p for p in sorted(folder.glob("*.pddl"))
                                         if p.name != "domain.pddl")


# --- parsing and writing --------------------------------------------------------------

def test_derived_rules_parse_and_round_trip():
    domain, _ = paths()
    assert [r.name for r in domain.derived] == ["reach", "isolated"]
    assert domain.derived_predicates == {"reach", "isolated"}
    assert parse_domain(write_domain(domain)) == domain


def test_untyped_head_parameters_take_the_declared_types():
    domain, _ = load(PDDLGYM / "derivedblocks.pddl", PDDLGYM / "derivedblocks" / "problem0.pddl")
    above = next(r for r in domain.derived if r.name == "above")
    assert [p.types for p in above.parameters] == [("block",), ("block",)]


@pytest.mark.parametrize("text, words", [
    ("(:derived (nothere ?a) (open ?a ?a))", r"paths.pddl:\d+:\d+: unknown predicate 'nothere'"),
    ("(:derived (reach ?a) (open ?a ?a))", r"paths.pddl:\d+:\d+: wrong arity"),
    ("(:action bad :parameters (?a - node) :precondition (and) :effect (isolated ?a))",
     r"paths.pddl:\d+:\d+: action 'bad' changes the derived predicate 'isolated'"),
])
def test_bad_derived_rules_are_located_errors(text, words):
    with pytest.raises(PDDLError, match=words):
        parse_domain(PATHS.rstrip()[:-1] + text + ")", "paths.pddl")


def test_a_derived_predicate_cannot_be_an_initial_fact():
    domain, _ = paths()
    with pytest.raises(PDDLError, match=r"p.pddl:\d+:\d+: 'reach' is a derived predicate"):
        parse_problem(PATHS_PROBLEM.replace("(open n4 n1)", "(open n4 n1) (reach n1 n1)"),
                      domain, "p.pddl")


def test_rules_through_their_own_negation_are_refused_by_grounder_and_validator():
    domain = parse_domain(PATHS.replace("(forall (?b - node) (not (reach ?b ?a)))",
                                        "(not (isolated ?a))"))
    problem = parse_problem(PATHS_PROBLEM, domain)
    with pytest.raises(PDDLError, match="not stratified"):
        ground(domain, problem)
    with pytest.raises(PDDLError, match="not stratified"):
        strata(domain)


# --- grounding: axioms, layers, closure -------------------------------------------------

def test_closure_derives_the_transitive_closure_and_its_negation():
    domain, problem = paths()
    task = ground(domain, problem)
    true = set(task.describe(task.init))
    assert {"(reach n4 n1)", "(isolated n2)", "(isolated n3)", "(isolated n4)"} <= true
    assert "(isolated n1)" not in true and "(reach n1 n4)" not in true
    assert max(a.layer for a in task.axioms) >= 1           # isolated is above reach
    build = next(op for op in task.operators if op.name == "(build n1 n2)")
    after = set(task.describe(task.apply(build, task.init)))
    assert {"(reach n4 n2)", "(reach n1 n2)"} <= after and "(isolated n2)" not in after


def test_negated_conditions_multiply_out_small_and_refuse_big_ones():
    a, b, c = 0, 1, 2
    assert negated_conditions([]) == [(frozenset(), frozenset())]          # never derived
    assert negated_conditions([(frozenset(), frozenset())]) == []          # always derived
    assert sorted(negated_conditions([(frozenset({a}), frozenset({b})), (frozenset({c}),
                                                                         frozenset())]),
                  key=str) == sorted([(frozenset({b}), frozenset({c})),
                                      (frozenset(), frozenset({a, c}))], key=str)
    many = [(frozenset({i, i + 100}), frozenset()) for i in range(DNF_LIMIT)]
    assert negated_conditions(many) is None


def test_forall_over_or_is_compiled_not_multiplied_out():
    domain, problem = wide(40)                   # a DNF would have 2^40 disjuncts
    task = ground(domain, problem)
    assert [op.name for op in task.operators if op.action == "finish"] == ["(finish)"]
    assert task.axioms
    result = solve_task(task, "gbfs", "ff")
    assert result.solved and result.length >= 21                 # 20 flips and finish
    assert validate_plan(domain, problem, result.actions).valid


def test_a_small_disjunction_stays_a_dnf():
    domain, problem = wide(2)
    task = ground(domain, problem)
    assert not task.axioms and not task.derived
    # four disjuncts; the two needing (q o1), statically false, are dropped
    assert len([op for op in task.operators if op.action == "finish"]) == 2


def _lifted(task, grounder: Grounder, state) -> frozenset[Atom]:
    """A ground state as the validator's atoms: its named facts plus the static init."""
    atoms = {Atom(p, a) for p, a in grounder.init if p in grounder.static}
    for fact in task.describe(state):
        name, *args = fact[1:-1].split()
        if name in grounder.domain.derived_predicates or name in grounder.static or \
                name in {p.name for p in grounder.domain.predicates}:
            atoms.add(Atom(name, tuple(args)))          # not a twin, @derived or goal-reached
    return frozenset(atoms)


WALK_CASES = {
    "paths": paths,
    "wide": lambda: wide(6),
    "derivedblocks": lambda: load(PDDLGYM / "derivedblocks.pddl",
                                  PDDLGYM / "derivedblocks" / "problem0.pddl"),
    "fridge": lambda: load(PDDLGYM / "fridge.pddl", PDDLGYM / "fridge" / "problem1.pddl"),
    **{name: (lambda name=name: load(*ipc_files(name)))
       for name in ("optical-telegraphs", "assembly", "airport-adl", "miconic-fulladl")},
}


@pytest.mark.parametrize("name", WALK_CASES)
def test_ground_task_agrees_with_lifted_semantics_along_random_walks(name):
    """In every state of two random walks: the same derived atoms, and each ground
    operator applicable exactly when its lifted precondition holds."""
    domain, problem = WALK_CASES[name]()
    grounder = Grounder(domain, problem)
    task = ground(domain, problem)
    world = World(domain, problem)
    layers = strata(domain)
    actions = {a.name: a for a in domain.actions}
    derived = domain.derived_predicates
    rng = random.Random(0)
    for _ in range(2):
        state = task.init
        for _ in range(15):
            lifted = _lifted(task, grounder, state)
            closed = derive(lifted, domain, world, layers)
            assert {a for a in closed if a.predicate in derived} == \
                {a for a in lifted if a.predicate in derived}, task.describe(state)
            applicable = list(task.applicable(state))
            names = {op.name for op in applicable}       # a DNF may give several variants
            for op in task.operators:
                if op.is_goal_test:
                    continue
                action = actions[op.action]
                binding = {p.name: arg for p, arg in zip(action.parameters, op.args)}
                assert holds(action.precondition, closed, binding, world) == \
                    (op.name in names), op.name
            real = [op for op in applicable if not op.is_goal_test]
            if not real:
                break
            state = task.apply(rng.choice(real), state)


# --- heuristics and search --------------------------------------------------------------

def test_every_heuristic_sees_the_axioms():
    domain, problem = paths()
    task = ground(domain, problem)
    optimal = solve_task(task, "ucs")
    assert optimal.solved
    goal_state = task.init
    for op in optimal.plan:
        goal_state = task.apply(op, goal_state)
    assert task.is_goal(goal_state)
    for name in HEURISTICS:
        h = make_heuristic(name, task)
        value, preferred = h.evaluate(task.init)
        assert 0 < value < float("inf"), name
        assert set(preferred) <= set(task.operators), name        # never an axiom
        assert h(goal_state) == 0, name
    assert make_heuristic("max", task)(task.init) <= optimal.cost


@pytest.mark.parametrize("strategy", ["bfs", "ucs", "astar", "wastar", "gbfs", "lazy-gbfs",
                                      "ehc", "hc", "idastar"])
def test_searches_solve_a_derived_task_with_valid_plans(strategy):
    domain, problem = paths()
    result = solve(domain, problem, strategy, "ff", timeout=30)
    assert result.solved, result.reason
    assert validate_plan(domain, problem, result.actions).valid


def test_regression_declines_tasks_with_axioms():
    domain, problem = paths()
    assert solve(domain, problem, "regression").reason == "failed"


def _fast_downward_hff(domain_file: Path, problem_file: Path, workdir: Path) -> float:
    """Fast Downward's h_FF of the initial state, from its first 'New best heuristic' line."""
    pytest.importorskip("up_fast_downward")
    import up_fast_downward
    driver = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    run = subprocess.run([sys.executable, str(driver), "--search-time-limit", "1",
                          str(domain_file), str(problem_file), "--evaluator", "h=ff()",
                          "--search", "lazy_greedy([h], preferred=[h])"],
                         capture_output=True, text=True, cwd=workdir, timeout=120)
    return float(re.search(r"New best heuristic value for ff: (\d+)", run.stdout).group(1))


@pytest.mark.parametrize("name", ["optical-telegraphs", "visitall-sat11-strips",
                                  "barman-sat11-strips", "elevators-sat08-strips"])
def test_initial_hff_equals_fast_downwards(name, tmp_path):
    """h_FF (with its tie-breaking, any value) agrees with Fast Downward's on these: the
    derived goal of optical-telegraphs is no longer free, and the STRIPS domains where
    sgkit runs out of time are not misjudged by the heuristic."""
    domain_file, problem_file = ipc_files(name)
    task = ground(*load(domain_file, problem_file))
    assert make_heuristic("ff", task)(task.init) == _fast_downward_hff(domain_file,
                                                                       problem_file, tmp_path)


# --- the IPC targets ----------------------------------------------------------------------

def _unified_planning_accepts(domain_file: Path, problem_file: Path, plan: list[str]) -> bool:
    up = pytest.importorskip("unified_planning.shortcuts")
    from unified_planning.engines import SequentialPlanValidator
    from unified_planning.engines.results import ValidationResultStatus
    from unified_planning.io import PDDLReader
    env = up.get_environment()
    env.credits_stream = None
    env.error_used_name = False
    reader = PDDLReader(env)
    problem = reader.parse_problem(str(domain_file), str(problem_file))
    validator = SequentialPlanValidator(environment=env)
    validator.skip_checks = True
    result = validator.validate(problem, reader.parse_plan_string(problem, "\n".join(plan)))
    return result.status == ValidationResultStatus.VALID


IPC_SOLVED = ["airport-adl", "assembly", "miconic-fulladl", "optical-telegraphs",
              "elevators-sat08-strips", "logistics00"]


@pytest.mark.parametrize("name", IPC_SOLVED)
def test_ipc_problem_is_solved_with_a_plan_both_validators_accept(name, tmp_path):
    domain_file, problem_file = ipc_files(name)
    domain, problem = load(domain_file, problem_file)
    result = solve(domain, problem, timeout=60)
    assert result.solved, result.reason
    assert validate_plan(domain, problem, result.actions).valid
    if name == "logistics00":
        # unified-planning misreads the official `(in ?obj ?obj)` (one parameter); it reads
        # the domain as sgkit writes it, with the repeated name made distinct.
        domain_file = tmp_path / "domain.pddl"
        domain_file.write_text(write_domain(domain))
    if not domain.derived:            # unified-planning's reader has no :derived
        assert _unified_planning_accepts(domain_file, problem_file, result.actions)


def test_the_ipc_copy_is_what_the_import_script_writes():
    names = sorted(p.name for p in IPC.iterdir() if p.is_dir())
    from importlib.util import module_from_spec, spec_from_file_location
    spec = spec_from_file_location("import_ipc", DATA.parent.parent / "scripts" / "import_ipc.py")
    script = module_from_spec(spec)
    spec.loader.exec_module(script)
    assert names == sorted(script.DOMAINS) and (IPC / "README.md").is_file()


# --- limits: a problem whose grounding explodes -------------------------------------------

EXPLODE = """
(define (domain explode) (:requirements :strips)
  (:predicates (p ?a ?b ?c ?d ?e) (goal))
  (:action spread :parameters (?a ?b ?c ?d ?e) :precondition (and) :effect (p ?a ?b ?c ?d ?e))
  (:action finish :parameters () :precondition (and) :effect (goal)))
"""


@pytest.fixture
def explode(tmp_path) -> tuple[str, str]:
    """40 objects: 10^8 instances of ``spread``, each relaxed-reachable."""
    domain, problem = tmp_path / "explode.pddl", tmp_path / "explode-40.pddl"
    domain.write_text(EXPLODE)
    objects = " ".join(f"o{i}" for i in range(40))
    problem.write_text(f"(define (problem explode-40) (:domain explode) (:objects {objects}) "
                       "(:init) (:goal (goal)))")
    return str(domain), str(problem)


def test_grounding_stops_at_its_timeout(explode):
    with pytest.raises(GroundingLimit, match="timeout while grounding"):
        ground(*load(*explode), timeout=0.5)


def test_check_never_runs_past_its_timeout(explode):
    """The whole process, as a user runs it, ends within the limit and its stated margin
    (5 s: the limit counts the interpreter's start, seconds on a busy machine)."""
    done = run_sgkit(["check", *explode, "--timeout", "5", "--json"])
    assert done.code == 1 and done.wall <= 5 + EXIT_MARGIN, done
    assert '"limit": "timeout while grounding"' in done.stdout


def test_check_reports_running_out_of_memory(explode):
    """In a process of its own: running out of memory on purpose inside pytest's process
    could hit an allocation Python cannot recover from."""
    done = run_sgkit(["check", *explode, "--memory", "200", "--timeout", "120", "--json"])
    assert done.code == 1 and done.peak_mb <= 200 + START_MB, done
    assert '"limit": "memory while grounding"' in done.stdout


def test_plan_reports_a_grounding_timeout_with_exit_1(explode, capsys):
    assert main(["plan", *explode, "--timeout", "1", "--json"]) == 1
    assert '"reason": "timeout while grounding"' in capsys.readouterr().out


@pytest.mark.slow
def test_plan_reports_running_out_of_memory_while_grounding(explode):
    """A whole process, as a user runs it: exit 1 and the reason, never exit 3."""
    run = subprocess.run([sys.executable, "-m", "sgkit.cli", "plan", *explode, "--memory", "200",
                          "--json"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 1, run.stderr
    assert '"reason": "memory while grounding"' in run.stdout


def test_check_reports_derived_predicates_and_axioms(capsys):
    domain_file, problem_file = ipc_files("optical-telegraphs")
    assert main(["check", str(domain_file), str(problem_file), "--json"]) == 0
    out = capsys.readouterr().out
    assert '"derived_predicates": ["blocked", "blocked-trans"]' in out
    assert re.search(r'"axioms": [1-9]\d*', out) and re.search(r'"derived_facts": [1-9]', out)


def test_a_recursive_fact_needed_false_is_exact_on_a_cycle():
    """n2 and n3 reach each other but not n1: (isolated n1) holds, though (reach n2 n1)
    and (reach n3 n1) are each false only because the other is (a twin of a recursive
    fact would wrongly stay underivable here)."""
    domain, _ = paths()
    problem = parse_problem(PATHS_PROBLEM.replace(
        "(open n4 n1)", "(edge n3 n2) (open n2 n3) (open n3 n2)"), domain)
    task = ground(domain, problem)
    assert "(isolated n1)" in task.describe(task.init)
    cut = next(op for op in task.operators if op.name == "(cut n2 n3)")
    assert cut.applicable(task.init)          # (not (isolated n2)): n3 reaches n2
