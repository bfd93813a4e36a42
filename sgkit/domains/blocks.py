"""Blocks world problems in the style of PLOI's "many blocks in small piles" (thesis 3.2).

The initial state scatters ``n`` blocks over piles of height 1-3; the goal builds a few
towers out of ``goal_blocks`` of them. Most blocks are irrelevant to the goal: exactly the
situation where predicting object importance pays (thesis 2.4.2a).
"""

from __future__ import annotations

import random
from importlib import resources
from pathlib import Path

from ..pddl import And, Atom, Domain, Problem, TypedName, parse_domain

DOMAIN_FILE = Path(str(resources.files("sgkit") / "data" / "blocks" / "domain.pddl"))


def blocks_domain() -> Domain:
    return parse_domain(DOMAIN_FILE.read_text(), str(DOMAIN_FILE))


def _towers(blocks: list[str], rng: random.Random, max_height: int) -> list[list[str]]:
    towers, index = [], 0
    while index < len(blocks):
        height = rng.randint(1, max_height)
        towers.append(blocks[index:index + height])
        index += height
    return towers


def generate(n: int, goal_blocks: int | None = None, seed: int = 0,
             max_height: int = 3) -> Problem:
    """A random problem: ``n`` blocks in piles of 1..``max_height``, towers over a subset."""
    rng = random.Random(f"blocks-{n}-{goal_blocks}-{seed}-{max_height}")
    blocks = [f"b{i}" for i in range(n)]
    shuffled = blocks[:]
    rng.shuffle(shuffled)
    init = [Atom("handempty")]
    for tower in _towers(shuffled, rng, max_height):
        init.append(Atom("ontable", (tower[0],)))
        init += [Atom("on", (upper, lower)) for lower, upper in zip(tower, tower[1:])]
        init.append(Atom("clear", (tower[-1],)))
    chosen = rng.sample(blocks, min(n, goal_blocks if goal_blocks is not None else n))
    goal = []
    for tower in _towers(chosen, rng, max_height + 1):
        goal += [Atom("on", (upper, lower)) for lower, upper in zip(tower, tower[1:])]
    if not goal:                            # a goal of single-block towers: ask for tables
        goal = [Atom("ontable", (b,)) for b in chosen]
    return Problem(f"blocks-{n}-{seed}", "blocks",
                   objects=tuple(TypedName(b, ("block",)) for b in blocks),
                   init=tuple(init), goal=And(tuple(goal)))
