"""Command-line options, parsed the same way by every ``sgkit`` subcommand.

The command line promises one line on stderr and exit code 2 for bad input. argparse's own
error prints the whole usage block first (nine lines for a misspelt ``--search``), so every
parser of sgkit (``sgkit.cli``'s, each of its subcommands', ``sgkit bench``'s among them,
and ``sgkit train``'s) is a :class:`Parser`, whose error is one line that names the option
(argparse's messages start with ``argument --name:``). The option types here keep the checks in one place: a limit must be
positive, and an ``--out`` path gets its parent folders created (one behaviour for every
``--out``: the same as ``mkdir -p``), or a one-line error when they cannot be. The exit
codes and the limit options (:func:`add_limits`) are here too, so that every command
states them one way.

This module imports only :mod:`sgkit.limits`, which imports nothing of sgkit, so any layer
may use it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .limits import DEFAULT_MEMORY_MB, MIN_MEMORY_MB

#: The exit codes of every ``sgkit`` command, a contract other tools rely on: 0 done (a
#: plan found, a plan valid, a file parses), 1 the answer is "no" (no plan, an invalid
#: plan, a limit reached), 2 bad input or usage, 3 a bug in sgkit, 130 interrupted.
EXIT_OK, EXIT_NO, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr and exit code 2."""

    def error(self, message: str) -> None:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def add_limits(parser: argparse.ArgumentParser, seconds: float | None,
               flag: str = "--timeout", memory_flag: str = "--memory") -> None:
    """The limit options of a command: a wall-clock limit (``args.time_limit``) and a memory
    bound (``args.memory_limit``), enforced by :func:`sgkit.limits.bounded` around the whole
    command. ``seconds=None``: no wall-clock limit unless one is given (long commands:
    ``bench run``, ``train``, ``sgplan generate``). A command whose work runs in child
    processes with limits of their own (``bench run --timeout/--memory``, per run) names its
    whole-command limits otherwise: ``--total-timeout``, ``--total-memory``."""
    default = "none" if seconds is None else f"{seconds:g} s"
    parser.add_argument(flag, dest="time_limit", type=positive_float, default=seconds,
                        metavar="SECONDS",
                        help="wall-clock limit of the whole command, reading, parsing and "
                             f"grounding included (default: {default}); reached: exit 1 "
                             "with the reason")
    parser.add_argument(memory_flag, dest="memory_limit", type=megabytes,
                        default=DEFAULT_MEMORY_MB, metavar="MB",
                        help="memory the command may add to its address space (default "
                             f"{DEFAULT_MEMORY_MB} MB); reached: exit 1 with the reason")


def positive_int(text: str) -> int:
    """A count (workers, tasks, nodes): 1 or more."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
    return value


def megabytes(text: str) -> int:
    """A memory bound in MB: at least :data:`~sgkit.limits.MIN_MEMORY_MB`."""
    value = positive_int(text)
    if value < MIN_MEMORY_MB:
        raise argparse.ArgumentTypeError(f"expected at least {MIN_MEMORY_MB} MB, got {text}")
    return value


def positive_float(text: str) -> float:
    """A limit in seconds: more than 0 (a zero or negative limit cannot be met)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text}")
    return value


def output_file(text: str) -> Path:
    """A file to write; its folder is created if missing."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder, expected a file name")
    _make_folder(path.parent)
    return path


def output_folder(text: str) -> Path:
    """A folder to write into, created if missing."""
    path = Path(text)
    _make_folder(path)
    return path


def _make_folder(path: Path) -> None:
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        reason = error.strerror or type(error).__name__
        raise argparse.ArgumentTypeError(f"cannot create folder {path}: {reason}") from None


def os_error_line(error: OSError) -> str:
    """An OSError as "path: reason", without Python's ``[Errno 2]`` prefix."""
    reason = error.strerror or str(error)
    return f"{error.filename}: {reason}" if error.filename else reason
