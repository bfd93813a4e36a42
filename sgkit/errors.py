"""The exceptions users of sgkit catch: a PDDL input that cannot be used, a command line
that cannot be run, a grounding stopped at a limit.

Every problem with a PDDL file (bad syntax, unknown names, wrong arity, unsupported
features) is reported as a :class:`PDDLError` carrying the file, line and column, so that
the CLI can print one line a person can act on instead of a Python traceback. A command
line that asks for something impossible (a constraint not written NAME=FORMULA, an output
folder that is a file) is a :class:`UsageError`: the same exit code 2, but no PDDL file
is at fault.
"""

from __future__ import annotations


class PDDLError(Exception):
    """A PDDL file (or string) that sgkit cannot read, with where and why."""

    def __init__(self, message: str, file: str | None = None,
                 line: int | None = None, column: int | None = None) -> None:
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.file or "<string>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        return f"{where}: {self.message}"


class UsageError(Exception):
    """Command-line options that cannot be run as given; the message names the option."""


class UnsupportedFeature(PDDLError):
    """Valid PDDL that uses a construct sgkit does not implement (e.g. numeric fluents)."""


class GroundingLimit(Exception):
    """Grounding stopped at a time or memory limit; ``reason`` says which, for the result.

    Not a :class:`PDDLError`: the input is fine, the answer is "no plan within the limits".
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)
