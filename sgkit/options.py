"""Command-line options, parsed the same way by every ``sgkit`` subcommand.

The command line promises one line on stderr and exit code 2 for bad input. argparse's own
error prints the whole usage block first (nine lines for a misspelt ``--search``), so every
parser of sgkit (``sgkit.cli``, ``sgkit.bench.cli``, ``sgkit train``) is a :class:`Parser`,
whose error is one line that names the option (argparse's messages start with
``argument --name:``). The option types here keep the checks in one place: a limit must be
positive, and an ``--out`` path gets its parent folders created (one behaviour for every
``--out``: the same as ``mkdir -p``), or a one-line error when they cannot be.

This module imports nothing of sgkit, so any layer may use it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXIT_BAD_INPUT = 2


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr and exit code 2."""

    def error(self, message: str) -> None:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def positive_int(text: str) -> int:
    """A count (workers, tasks, nodes): 1 or more."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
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
