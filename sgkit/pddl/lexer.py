"""Reading PDDL text into nested lists (s-expressions) that remember where they came from.

PDDL is Lisp syntax: parentheses, symbols and ``;`` comments. Every token and every list
keeps its line and column so that later checks (an unknown predicate, a wrong arity) can
point at the exact spot in the file. Commas are read as white space, because real files
(ALFWorld's ``alfred.pddl``) separate quantified variables with them.
"""

from __future__ import annotations

import bisect
import re

from ..errors import PDDLError

_TOKEN = re.compile(r"\(|\)|;[^\n]*|[^\s();,]+")
#: Deeper nesting than this is refused where it happens: the parser and the code after it
#: recurse once per level, and real PDDL files nest a few dozen levels at most.
MAX_DEPTH = 200


class _Lines:
    """Where each line of a text starts, to turn an offset into (line, column) on demand.

    Positions are computed only for the few tokens an error message needs, which keeps
    reading large problem files fast.
    """

    def __init__(self, text: str) -> None:
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def position(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.starts, offset)
        return line, offset - self.starts[line - 1] + 1


class Symbol(str):
    """A token: a name, variable or number, that knows where it stands in the file."""

    offset: int
    lines: _Lines

    def __new__(cls, text: str, offset: int, lines: _Lines) -> "Symbol":
        token = super().__new__(cls, text)
        token.offset, token.lines = offset, lines
        return token

    @property
    def line(self) -> int:
        return self.lines.position(self.offset)[0]

    @property
    def column(self) -> int:
        return self.lines.position(self.offset)[1]


class SList(list):
    """A parenthesised list, positioned at its opening parenthesis."""

    def __init__(self, offset: int = 0, lines: _Lines | None = None) -> None:
        super().__init__()
        self.offset, self.lines = offset, lines

    @property
    def line(self) -> int | None:
        return self.lines.position(self.offset)[0] if self.lines else None

    @property
    def column(self) -> int | None:
        return self.lines.position(self.offset)[1] if self.lines else None


def read_sexpr(text: str, file: str | None = None) -> SList:
    """Parse exactly one parenthesised expression (a whole domain or problem)."""
    lines = _Lines(text)

    def error(message: str, offset: int) -> PDDLError:
        return PDDLError(message, file, *lines.position(offset))

    if "\x00" in text:
        raise error("binary data (NUL byte) is not PDDL", text.index("\x00"))
    if text.startswith("\ufeff"):      # a UTF-8 byte-order mark: what some editors write
        text = " " + text[1:]           # (kept as one character so columns still count)
    stack: list[SList] = []
    result: SList | None = None
    for match in _TOKEN.finditer(text):
        token, start = match.group(), match.start()
        if token == "(":
            node = SList(start, lines)
            if stack:
                stack[-1].append(node)
            elif result is not None:
                raise error("unexpected text after the end of the definition", start)
            stack.append(node)
            if len(stack) > MAX_DEPTH:
                raise error(f"nested more than {MAX_DEPTH} levels deep", start)
        elif token == ")":
            if not stack:
                raise error("unbalanced ')': no '(' is open here", start)
            closed = stack.pop()
            if not stack:
                result = closed
        elif token[0] == ";":
            continue
        elif stack:
            stack[-1].append(Symbol(token.lower(), start, lines))
        else:
            shown = token if len(token) <= 30 else token[:30] + "..."
            raise error(f"expected '(' but found '{shown}'", start)
    if stack:
        opened = stack[-1]
        raise error(f"unexpected end of file: the '(' opened at line {opened.line}, "
                    f"column {opened.column} is never closed", len(text))
    if result is None:
        raise PDDLError("empty input: expected '(define ...)'", file, 1, 1)
    return result
