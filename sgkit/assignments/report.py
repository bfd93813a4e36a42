"""What a checker hands back to a student: one row per case, and a verdict.

A grade is only useful if it says *what* went wrong. Each :class:`Case` records what sgkit's
own implementation gives (``expected``), what the student's gives (``got``), whether they
agree, and a hint for the most likely mistake. A :class:`Report` prints them as a table,
in the notebook (HTML) and as plain text, and ``report.passed`` is the overall verdict.

For a course, :meth:`Report.grade` turns the cases into points, partial credit per case
(``points`` times the share of cases passed), writes the report as JSON beside the notebook
(``<key>.grade.json``, what an autograder such as Gradescope reads) and returns the points:
the last value of an nbgrader test cell, which nbgrader takes as that cell's partial grade.

A student's code that raises is not a crash of the checker but a failed case: :func:`attempt`
turns the exception into a one-line message for the ``got`` column, so the other cases
still run and the student sees all problems at once.
"""

from __future__ import annotations

import html
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from types import FunctionType
from typing import Any, Callable, Sequence

from IPython.display import display

from .guard import ForbiddenCall, forbid

REFUSED = "refused:"            # how a case that called sgkit's own implementation begins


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
        if got.startswith(REFUSED):
            hint = ("sgkit's own implementation is blocked while your code is graded: "
                    "write the function yourself")
        self.cases.append(Case(name, expected, got, passed, "" if passed else hint))

    @property
    def passed(self) -> bool:
        return bool(self.cases) and all(case.passed for case in self.cases)

    @property
    def failed(self) -> list[Case]:
        return [case for case in self.cases if not case.passed]

    def score(self, points: float) -> float:
        """Partial credit: ``points`` times the share of cases passed (0 without cases)."""
        if not self.cases:
            return 0.0
        return round(points * (len(self.cases) - len(self.failed)) / len(self.cases), 2)

    def to_json(self, points: float) -> str:
        """The verdict, the score out of ``points`` and every case, for an autograder."""
        return json.dumps({"title": self.title, "passed": self.passed,
                           "score": self.score(points), "max_score": points,
                           "cases": [asdict(case) for case in self.cases]}, indent=1)

    def grade(self, points: float, key: str, folder: str | Path = ".") -> float:
        """Show the table, write ``<key>.grade.json`` in ``folder`` and return the score."""
        display(self)                       # the HTML table in a notebook, text elsewhere
        Path(folder, f"{key}.grade.json").write_text(self.to_json(points) + "\n")
        return self.score(points)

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


def attempt(call: Callable[[], Any],
            forbidden: Sequence[FunctionType] = ()) -> tuple[Any, str | None]:
    """Run a student's code: (its result, None), or (None, the exception in one line).

    While it runs, the ``forbidden`` functions (sgkit's own version of the graded one,
    :mod:`.guard`) refuse to run; a call to one fails the case even if the student's code
    caught the refusal.
    """
    with forbid(forbidden) as trips:
        try:
            outcome = call(), None
        except ForbiddenCall:
            outcome = None, None
        except Exception as error:      # any mistake in student code is that case's failure
            outcome = None, one_line(error)
    if trips:
        return None, f"{REFUSED} it calls {trips[0]}"
    return outcome
