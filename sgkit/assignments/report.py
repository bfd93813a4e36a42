"""What a checker hands back to a student: one row per case, and a verdict.

A grade is only useful if it says *what* went wrong. Each :class:`Case` records what sgkit's
own implementation gives (``expected``), what the student's gives (``got``), whether they
agree, and a hint for the most likely mistake. A :class:`Report` prints them as a table,
in the notebook (HTML) and as plain text, and ``report.passed`` is the overall verdict.

A student's code that raises is not a crash of the checker but a failed case: :func:`attempt`
turns the exception into a one-line message for the ``got`` column, so the other cases
still run and the student sees all problems at once.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass
class Case:
    """One check: what was expected, what the student's code gave, and a hint if it failed."""

    name: str
    expected: str
    got: str
    passed: bool
    hint: str = ""


@dataclass
class Report:
    """The cases of one checker run; ``passed`` only if there were cases and all passed."""

    title: str
    cases: list[Case] = field(default_factory=list)

    def add(self, name: str, expected: str, got: str, passed: bool, hint: str = "") -> None:
        """Record a case; a hint is only kept for a failure."""
        self.cases.append(Case(name, expected, got, passed, "" if passed else hint))

    @property
    def passed(self) -> bool:
        return bool(self.cases) and all(case.passed for case in self.cases)

    @property
    def failed(self) -> list[Case]:
        return [case for case in self.cases if not case.passed]

    def summary(self) -> str:
        verdict = "PASSED" if self.passed else "FAILED"
        passing = len(self.cases) - len(self.failed)
        return f"{self.title}: {verdict} ({passing}/{len(self.cases)} cases)"

    def rows(self) -> list[tuple[str, str, str, str, str]]:
        return [(c.name, c.expected, c.got, "pass" if c.passed else "FAIL", c.hint)
                for c in self.cases]

    def __str__(self) -> str:
        header = ("case", "expected", "got", "result", "hint")
        rows = [header] + self.rows()
        # The hint comes last and is not padded: it is the long column.
        widths = [max(len(row[i]) for row in rows) for i in range(4)]
        lines = [self.summary()]
        for row in rows:
            cells = [text.ljust(width) for text, width in zip(row, widths)]
            lines.append("  ".join(cells + [row[4]]).rstrip())
        return "\n".join(lines)

    def __repr__(self) -> str:
        return str(self)

    def _repr_html_(self) -> str:
        """The table as HTML, failures in red, for Jupyter's rich display."""
        colour = "#1a7f37" if self.passed else "#cf222e"
        head = "".join(f"<th style='text-align:left'>{h}</th>"
                       for h in ("case", "expected", "got", "result", "hint"))
        body = []
        for row, case in zip(self.rows(), self.cases):
            style = "" if case.passed else " style='color:#cf222e'"
            body.append(f"<tr{style}>" + "".join(f"<td style='text-align:left'>"
                                                 f"{html.escape(text)}</td>" for text in row)
                        + "</tr>")
        return (f"<p><b style='color:{colour}'>{html.escape(self.summary())}</b></p>"
                f"<table><tr>{head}</tr>{''.join(body)}</table>")


def one_line(error: BaseException) -> str:
    """``TypeError: message``, cut to its first line: what a student's exception said."""
    message = str(error).strip().splitlines()
    return type(error).__name__ + (f": {message[0]}" if message else "")


def attempt(call: Callable[[], Any]) -> tuple[Any, str | None]:
    """Run a student's code: (its result, None), or (None, the exception in one line)."""
    try:
        return call(), None
    except Exception as error:          # any mistake in student code is that case's failure
        return None, one_line(error)
