"""Mutation fuzzing of the command line over PDDL files the tests already have (slow).

Hundreds of seeded mutants (bytes deleted, duplicated, swapped, inserted: parentheses,
``?``, ``-``, NUL, invalid UTF-8, a byte-order mark; files cut short) of a few domains and
problems go through ``sgkit check`` and ``sgkit plan`` as a user would run them. Whatever
the damage, the answer is an exit code of 0, 1 or 2 and never a Python traceback; no run
goes past its ``--timeout`` (the whole process: within the limit plus
:data:`sgkit.limits.EXIT_MARGIN`), and none grows past its ``--memory`` (peak resident
memory at most the bound plus :data:`conftest.START_MB`).
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from conftest import START_MB, run_sgkit
from sgkit.limits import EXIT_MARGIN

ROOT = Path(__file__).resolve().parent.parent
PDDLGYM = ROOT / "tests" / "data" / "external" / "pddlgym" / "pddl"
#: (domain, problem) pairs: small enough that an unharmed plan takes well under a second.
SOURCES = [(ROOT / "sgkit" / "data" / "blocks" / "domain.pddl",
            ROOT / "sgkit" / "data" / "blocks" / "demo.pddl"),
           (PDDLGYM / "gripper.pddl", PDDLGYM / "gripper" / "prob01.pddl"),
           (PDDLGYM / "ferry.pddl", PDDLGYM / "ferry" / "problem1.pddl"),
           (PDDLGYM / "hanoi.pddl", PDDLGYM / "hanoi" / "problem1.pddl")]
MUTANTS_PER_FILE = 40          # x 4 pairs x 2 files (domain, problem) = 320 mutants
TIMEOUT = 10                   # seconds: --timeout of every run
MEMORY = 512                   # MB: --memory of every run (an unharmed run needs ~100)
INSERTS = [b"(", b")", b"?", b"-", b"\x00", b"\xff\xfe", b"\xef\xbb\xbf", b"?x", b" - ",
           b"(and", b"(not", b"(forall (?v) ", b"\n;", b":action", b"99999999999"]


def mutate(data: bytes, rng: random.Random) -> bytes:
    """One to three random edits of ``data``."""
    for _ in range(rng.randint(1, 3)):
        at = rng.randrange(len(data) + 1)
        span = rng.randint(1, 40)
        kind = rng.choice(["delete", "duplicate", "insert", "swap", "truncate"])
        if kind == "delete":
            data = data[:at] + data[at + span:]
        elif kind == "duplicate":
            data = data[:at] + data[at:at + span] * rng.randint(2, 50) + data[at:]
        elif kind == "insert":
            data = data[:at] + rng.choice(INSERTS) * rng.randint(1, 5) + data[at:]
        elif kind == "swap":
            other = rng.randrange(len(data) + 1)
            low, high = sorted((at, other))
            data = data[:low] + data[high:high + span] + data[low + span:high] + \
                data[low:low + span] + data[high + span:]
        else:
            data = data[:at]
    return data


def cases():
    for domain, problem in SOURCES:
        for role in ("domain", "problem"):
            for index in range(MUTANTS_PER_FILE):
                yield pytest.param(domain, problem, role, index,
                                   id=f"{domain.stem}-{role}-{index}")


@pytest.mark.slow
@pytest.mark.parametrize("domain, problem, role, index", list(cases()))
def test_a_mutant_is_answered_with_0_1_or_2_and_no_traceback(tmp_path, domain, problem,
                                                            role, index):
    if not problem.is_file():
        pytest.skip("needs the PDDLGym test data (make test-data)")
    rng = random.Random(f"{domain.stem}-{role}-{index}")
    original = domain if role == "domain" else problem
    mutant = tmp_path / original.name
    mutant.write_bytes(mutate(original.read_bytes(), rng))
    files = (mutant, problem) if role == "domain" else (domain, mutant)
    limits = ["--timeout", str(TIMEOUT), "--memory", str(MEMORY)]
    for command in (["check", *map(str, files), *limits], ["plan", *map(str, files), *limits]):
        done = run_sgkit(command, cap=10 * TIMEOUT)
        assert done.code in (0, 1, 2), (command, done.stderr)
        assert "Traceback" not in done.stderr, done.stderr
        assert done.wall <= TIMEOUT + EXIT_MARGIN, (command, done.wall)
        assert done.peak_mb <= MEMORY + START_MB, (command, done.peak_mb)
        if done.code == 2:
            assert len(done.stderr.strip().splitlines()) == 1, done.stderr
            break                  # plan reads the files as check does: the same refusal
