"""A Blocks world state drawn as text: towers standing on a table, and the hand.

A Blocks state is a set of facts, ``(on b1 b0)``, ``(ontable b0)``, ``(holding b3)``; a
student reads it far faster as the picture it describes. :func:`towers` rebuilds the
towers from the facts and :func:`towers_text` draws them bottom-up in columns, so that a
plan explorer can show each step of a plan as the blocks move.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..validate.plans import read_step


def towers(facts: Iterable[str]) -> tuple[list[list[str]], str | None]:
    """The towers, each listed bottom to top and ordered by their bottom block's name, and
    the block in the hand (None if it is empty)."""
    on_top_of: dict[str, str] = {}          # lower block -> the block on it
    bottoms, held = [], None
    for fact in facts:
        step = read_step(fact)
        if step is None:
            raise ValueError(f"not a ground fact: {fact!r}")
        predicate, args = step
        if predicate == "on":
            on_top_of[args[1]] = args[0]
        elif predicate == "ontable":
            bottoms.append(args[0])
        elif predicate == "holding":
            held = args[0]
    stacks = []
    for bottom in sorted(bottoms, key=_block_order):
        stack = [bottom]
        while stack[-1] in on_top_of:
            stack.append(on_top_of[stack[-1]])
        stacks.append(stack)
    return stacks, held


def towers_text(facts: Iterable[str]) -> str:
    """The towers as lines of text, top row first, a table line under them, then the hand::

        b2
        b1    b4
        b0    b3    b5
        ----------------
        hand: empty
    """
    stacks, held = towers(facts)
    width = max((len(b) for stack in stacks for b in stack), default=2) + 2
    height = max((len(stack) for stack in stacks), default=0)
    rows = []
    for level in range(height - 1, -1, -1):
        cells = [stack[level] if level < len(stack) else "" for stack in stacks]
        rows.append("".join(cell.ljust(width) for cell in cells).rstrip())
    rows.append("-" * max(width * len(stacks), 8))
    rows.append(f"hand: {held or 'empty'}")
    return "\n".join(rows)


def _block_order(name: str) -> tuple[int, str]:
    """``b2`` before ``b10``: blocks sort by their number where they have one."""
    digits = name.lstrip("abcdefghijklmnopqrstuvwxyz_")
    return (int(digits), name) if digits.isdigit() else (-1, name)
