"""Limits that hold (issue 16): every command has a wall-clock limit and a memory bound,
both covering reading, parsing and grounding, and reaching one is exit 1 with a reason.

The cases are the issue's: a file of 5 MB that is hard to parse, a 400-block problem whose
grounding outlasts the limit, PDDLGym's ``fridge``. Each runs as a user runs it, in its own
process (:func:`conftest.run_sgkit`), and the process as a whole must end within the
limit plus :data:`sgkit.limits.EXIT_MARGIN` and stay under its bound. The limits are 5 s
(the issue's 10 s for ``fridge``), not less: the limit counts from the start of the
process, and on a busy machine the interpreter's start and imports alone can take 3 s.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path

import pytest

from conftest import PDDLGYM, START_MB, run_sgkit
from sgkit.cli import build_parser
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.limits import EXIT_MARGIN, LimitReached, bounded, deadline, phase
from sgkit.search import search
from sgkit.pddl.lexer import read_sexpr
from sgkit.pddl.writer import write_problem

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = str(ROOT / "sgkit" / "data" / "blocks" / "domain.pddl")


LIMIT = 5


@pytest.fixture(scope="module")
def big_problem(tmp_path_factory) -> str:
    """A Blocks problem of 15 MB: 7.5 million object names (more than 5 s to parse; the
    issue's 5 MB took 3 s per MB on a quiet machine)."""
    path = tmp_path_factory.mktemp("big") / "objects.pddl"
    path.write_text("(define (problem p) (:domain blocks) (:objects " + "a " * 7_500_000 +
                    "- block) (:init) (:goal (on a a)))")
    return str(path)


@pytest.fixture(scope="module")
def blocks_400(tmp_path_factory) -> str:
    """400 blocks: grounding alone takes over 10 s (320,000 operators)."""
    path = tmp_path_factory.mktemp("blocks") / "blocks-400.pddl"
    path.write_text(write_problem(generate(400, seed=0)))
    return str(path)


def assert_stopped(done, limit: float, reason: str, margin: float = EXIT_MARGIN) -> None:
    """Exit 1, the reason, one line of sgkit's own (progress lines aside), in time."""
    assert done.code == 1, done.stderr
    assert reason in done.stdout + done.stderr, done.stderr
    said = [line for line in done.stderr.splitlines() if line.startswith("sgkit")]
    assert "Traceback" not in done.stderr and len(said) <= 1, done.stderr
    assert done.wall <= limit + margin, f"{done.wall:.2f} s for a limit of {limit} s"


# --- the cases, whole processes -------------------------------------------------------

def test_a_file_of_5_mb_of_parentheses_is_refused_at_once(tmp_path):
    path = tmp_path / "parentheses.pddl"
    path.write_text("(" * 5_000_000)
    done = run_sgkit(["plan", str(path), DOMAIN, "--timeout", "5"])
    assert done.code == 2 and f"{path}:1:201: nested more than 200 levels" in done.stderr
    assert done.wall <= 5 + EXIT_MARGIN


@pytest.mark.parametrize("command", ["plan", "check"])
def test_parsing_a_big_problem_stops_at_the_timeout(big_problem, command):
    assert_stopped(run_sgkit([command, DOMAIN, big_problem, "--timeout", str(LIMIT)]), LIMIT,
                   "timeout while parsing")


def test_parsing_a_big_problem_stops_at_the_memory_bound(big_problem):
    done = run_sgkit(["plan", DOMAIN, big_problem, "--memory", "128"])
    assert_stopped(done, 600, "no plan found (memory while parsing)")
    assert done.peak_mb <= 128 + START_MB


def test_grounding_400_blocks_stops_at_the_timeout(blocks_400):
    done = run_sgkit(["plan", DOMAIN, blocks_400, "--timeout", str(LIMIT), "--json"])
    assert_stopped(done, LIMIT, '"reason": "timeout while grounding"')


def test_fridge_ends_within_the_timeout(pddlgym_dir):
    """PDDLGym's fridge problem1 (the issue: nothing printed at 20 s, 2.5 GB) is solved in
    a few seconds today; with the issue's 10 s it ends in time either way."""
    done = run_sgkit(["plan", str(pddlgym_dir / "fridge.pddl"),
                      str(pddlgym_dir / "fridge" / "problem1.pddl"), "--timeout", "10",
                      "--memory", "1024"])
    assert done.code in (0, 1) and "Traceback" not in done.stderr, done.stderr
    assert done.wall <= 10 + EXIT_MARGIN and done.peak_mb <= 1024 + START_MB


# house generate writes its 250 tasks in about 4.5 s on a quiet machine: it gets 1 s.
@pytest.mark.parametrize("argv, limit", [(["validate", DOMAIN, "{big}", DOMAIN], LIMIT),
                                         (["prune", DOMAIN, "{big}", "--out", "{tmp}/pruned.pddl"],
                                          LIMIT),
                                         (["sgplan", "generate", "--out", "{tmp}/sgplan"], LIMIT),
                                         (["house", "generate", "--out", "{tmp}/houses"], 1)],
                         ids=["validate", "prune", "sgplan generate", "house generate"])
def test_every_command_stops_at_its_timeout(big_problem, tmp_path, argv, limit):
    argv = [a.format(big=big_problem, tmp=tmp_path) for a in argv]
    done = run_sgkit([*argv, "--timeout", str(limit)])
    assert_stopped(done, limit, "sgkit: stopped: timeout while")
    assert f"(the limit is {limit} s)" in done.stderr


#: How late ``train`` may stop: it imports torch first, and loading torch's C library is
#: one C call that runs to its end before Python can stop at any limit (0.5 s on a quiet
#: machine; 15-40 s measured here with a load average of 11 on 2 cores).
TORCH_IMPORT = 60


def test_train_stops_at_its_timeout(big_problem, tmp_path):
    done = run_sgkit(["train", "--domain", DOMAIN, "--problems", big_problem, "--out",
                      str(tmp_path / "model.pt"), "--timeout", str(LIMIT)])
    assert_stopped(done, LIMIT, "sgkit: stopped: timeout while", TORCH_IMPORT)


# --- every command has both options ------------------------------------------------------------

def leaves(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    subparsers = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subparsers:
        yield path, parser
    for name, child in (subparsers[0].choices.items() if subparsers else ()):
        yield from leaves(child, path + (name,))


def test_every_command_has_a_time_limit_and_a_memory_bound():
    found = {}
    for path, parser in leaves(build_parser()):
        found[" ".join(path)] = {a.dest: a.option_strings[0] for a in parser._actions
                                 if a.option_strings}
    assert {"plan", "check", "validate", "prune", "sgplan generate", "house generate",
            "blocks generate", "train", "bench run", "bench report"} <= set(found)
    for name, dests in found.items():
        assert "time_limit" in dests, name
        assert "memory_limit" in dests, name
        if name != "bench run":
            assert dests["memory_limit"] == "--memory", name
    # bench run's --timeout and --memory are each run's, in the run's own process
    assert found["bench run"]["time_limit"] == "--total-timeout"
    assert found["bench run"]["memory_limit"] == "--total-memory"
    assert found["bench run"]["memory"] == "--memory"


# --- sgkit.limits itself ------------------------------------------------------------------------

def test_the_deadline_stops_the_lexer_and_names_the_phase():
    text = "(define " + "a " * 3_000_000 + ")"
    start = time.perf_counter()
    with pytest.raises(LimitReached, match="timeout while parsing") as stopped:
        with deadline(0.2):
            read_sexpr(text)
    assert time.perf_counter() - start < 2 and stopped.value.bound == "0.2 s"


def frame_in(module: str, call):
    """Call ``call`` from a function whose frame belongs to ``module`` (by ``__name__``)."""
    namespace = {"__name__": module, "call": call}
    exec("def inside():\n    return call()", namespace)
    return namespace["inside"]


@pytest.mark.parametrize("stack, expected", [
    (["sgkit.search.best_first", "sgkit.grounding.successors"], "searching"),
    (["sgkit.grounding.ground", "sgkit.pddl.model"], "grounding"),
    (["sgkit.learning.planners", "sgkit.search.lama", "sgkit.heuristics.landmarks"],
     "searching"),
    (["sgkit.learning.planners", "sgkit.learning.models"], "learning"),
    (["sgkit.validate.semantics", "sgkit.grounding.task"], "validating"),
    (["sgkit.cli"], "running"),
])
def test_the_phase_is_the_outermost_pipeline_step(stack, expected):
    """The search applies operators with the grounding's successor generator: a deadline that
    rings there is "timeout while searching" (it said "grounding" after 30 s of search)."""
    call = lambda: phase(sys._getframe())          # noqa: E731
    for module in reversed(stack):
        call = frame_in(module, call)
    assert call() == expected


def test_a_search_past_its_deadline_says_searching():
    task = ground(blocks_domain(), generate(40, seed=1))
    with pytest.raises(LimitReached, match="timeout while searching"):
        with deadline(0.5):
            search(task, "bfs")


def test_running_out_of_memory_is_a_limit_reached():
    with pytest.raises(LimitReached, match="memory while running") as stopped:
        with bounded(None, 128):
            bytearray(2**30)
    assert stopped.value.bound == "128 MB" and isinstance(stopped.value.__cause__, MemoryError)


def test_a_timer_set_outside_is_put_back():
    previous = signal.getsignal(signal.SIGALRM)
    signal.setitimer(signal.ITIMER_REAL, 100)
    try:
        with deadline(5):
            pass
        remaining, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 99 < remaining <= 100 and signal.getsignal(signal.SIGALRM) == previous
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
