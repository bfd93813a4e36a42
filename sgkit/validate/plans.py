"""Plan files: one ground action a line, the format Fast Downward and VAL use.

A plan file looks like::

    (unstack b1 b2)
    (put-down b1)
    ; cost = 2 (unit cost)

Blank lines and ``;`` comments are ignored and names are case-insensitive, as in PDDL. A
plan *step* is kept as the normalised string ``"(unstack b1 b2)"``, which is also what
:attr:`sgkit.search.result.PlanResult.actions` gives, so plans from files and from sgkit's
own planners are checked the same way.
"""

from __future__ import annotations

import re

from ..errors import PDDLError

_STEP = re.compile(r"\(\s*([^\s()]+(?:\s+[^\s()]+)*)\s*\)")


def read_step(text: str) -> tuple[str, tuple[str, ...]] | None:
    """``"(Stack b1 b2)"`` as ``("stack", ("b1", "b2"))``; None if it is not one step."""
    match = _STEP.fullmatch(text.strip())
    if match is None:
        return None
    name, *args = match.group(1).lower().split()
    return name, tuple(args)


def step_text(name: str, args: tuple[str, ...]) -> str:
    return "(" + " ".join((name,) + args) + ")"


def parse_plan(text: str, file: str | None = None) -> list[str]:
    """The steps of a plan file; a line that is not ``(action arg ...)`` is a PDDLError."""
    steps: list[str] = []
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.split(";", 1)[0].strip()
        if not content:
            continue
        step = read_step(content)
        if step is None:
            column = len(line) - len(line.lstrip()) + 1
            raise PDDLError(f"expected one action '(name arg ...)' on the line but found "
                            f"'{content}'", file, number, column)
        steps.append(step_text(*step))
    return steps
