"""The README's commands run as written: its `sgkit` synopsis matches the parsers, its quick
commands run (the slow ones under ``-m slow``), and the make targets and scripts it names
exist."""

from __future__ import annotations

import argparse
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.cli import build_parser
from sgkit.cli import train_parser

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"^```[a-z]*\n(.*?)^```", README, re.S | re.M)
INLINE = [" ".join(c.split()) for c in re.findall(r"`((?:sgkit|make|python) [^`]*)`", README)]
PLACEHOLDER = re.compile(r"\b[A-Z]{2,}\b|\[")       # DOMAIN, [--json]: a synopsis
PASSTHROUGH = {("train",): train_parser}
#: Concrete README commands that take minutes (the benchmark runs), run by no test here;
#: every other concrete command must be run by a test below.
LONG = ("sgkit bench run --out benchmarks/out/", "sgkit bench report --store benchmarks/out/")
SLOW = ("sgkit train ", "sgkit plan blocks-b/")      # run by the slow test, in order


def block_lines() -> list[str]:
    """Every line of the code blocks, continuation lines joined, comments dropped."""
    lines: list[str] = []
    for block in BLOCKS:
        for line in block.splitlines():
            if line.startswith(" ") and lines:
                lines[-1] += " " + line.strip()
            elif line.strip():
                lines.append(line.strip())
    return [re.sub(r"\s+#.*$", "", line) for line in lines]


def subcommand(words: list[str]) -> tuple[tuple[str, ...], argparse.ArgumentParser]:
    """The leaf parser a command line reaches, and the words naming it."""
    parser, path = build_parser(), ()
    for word in words:
        actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not actions or word not in actions[0].choices:
            break
        parser, path = actions[0].choices[word], path + (word,)
    return path, PASSTHROUGH[path]() if path in PASSTHROUGH else parser


SYNOPSIS = [line for line in block_lines() if line.startswith("sgkit ")
            and PLACEHOLDER.search(line)]
CONCRETE = [line for line in block_lines() + INLINE if line.startswith("sgkit ")
            and not PLACEHOLDER.search(line) and "..." not in line     # not a mere name:
            and len(subcommand(line.split()[1:])[0]) < len(line.split()) - 1]


@pytest.mark.parametrize("line", SYNOPSIS)
def test_the_synopsis_names_only_real_options_required_as_written(line):
    path, parser = subcommand(line.split()[1:])
    assert path, line
    options = {o: a for a in parser._actions for o in a.option_strings}
    depth = 0
    for token in re.findall(r"\[|\]|--[a-z][a-z-]*", line):
        if token in "[]":
            depth += 1 if token == "[" else -1
            continue
        assert token in options, f"{' '.join(path)} has no {token}"
        assert options[token].required == (depth == 0), f"{token} in: {line}"


def test_every_concrete_command_is_run_by_a_test():
    untested = [c for c in CONCRETE if not c.startswith(LONG + SLOW) and c not in QUICK]
    assert untested == []


QUICK = ["sgkit --help", "sgkit blocks generate --suite b --out blocks-b"]


def sgkit(command: str, folder: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    """Run a README command line in ``folder`` (the checkout's data linked in)."""
    for name in ("sgkit", "data", "benchmarks"):
        if not (folder / name).exists():
            (folder / name).symlink_to(ROOT / name)
    argv = [sys.executable, "-m", "sgkit.cli", *shlex.split(command)[1:]]
    return subprocess.run(argv, cwd=folder, capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"})


@pytest.mark.parametrize("command", QUICK)
def test_quick_commands_run_as_written(command, tmp_path):
    assert command in CONCRETE
    done = sgkit(command, tmp_path)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr


def test_make_demo_prints_a_plan(tmp_path):
    recipe = re.search(r"^demo:.*\n\t(.+)$", (ROOT / "Makefile").read_text(), re.M).group(1)
    done = sgkit(recipe.replace(".venv/bin/sgkit", "sgkit"), tmp_path)
    assert done.returncode == 0 and "; cost = " in done.stdout


@pytest.mark.slow
def test_the_training_example_runs_as_written(tmp_path):
    example = [c for c in CONCRETE if c.startswith(("sgkit blocks generate",) + SLOW)]
    assert len(example) == 3
    for command in example:
        done = sgkit(command, tmp_path, timeout=1800)
        assert done.returncode == 0, (command, done.stderr)
    assert "; cost = " in done.stdout


def test_make_targets_and_scripts_it_names_exist():
    makefile = (ROOT / "Makefile").read_text()
    targets = set(re.findall(r"^([a-z][a-z-]*)(?: [a-z.-]+)*:", makefile, re.M))
    named = {re.sub(r"^make (\w+=\S+ )*", "", c).split()[0]
             for c in INLINE + block_lines() if c.startswith("make ")}
    assert named and named <= targets
    scripts = {c.split()[1] for c in INLINE + block_lines() if c.startswith("python ")
               and not c.startswith("python -m")}
    assert scripts and all((ROOT / s).is_file() for s in scripts)


def test_it_says_how_to_call_sgkit():
    assert "source .venv/bin/activate" in block_lines()
