"""PDDLGym's benchmark folders (the problems PLOI was evaluated on, thesis 3.2).

What is PDDLGym-specific is where its files are and how its problem folders are ordered;
reading them is :func:`sgkit.pddl.load`'s, which drops the *action predicates* PDDLGym's
domains declare (see :mod:`sgkit.pddl.files`).
"""

from __future__ import annotations

import re
from pathlib import Path

#: Where ``scripts/fetch_test_data.py`` unpacks PDDLGym 0.0.7's PDDL files (git-ignored, so
#: absent from an installed wheel): the folder tests, assignments and experiments read.
PDDLGYM_DIR = (Path(__file__).resolve().parents[2] / "tests" / "data" / "external" / "pddlgym"
               / "pddl")


def problem_files(folder: str | Path) -> list[Path]:
    """A PDDLGym problem folder's files, in numeric order (problem2 before problem10)."""
    def number(path: Path) -> tuple[int, str]:
        digits = re.findall(r"\d+", path.stem)
        return (int(digits[-1]) if digits else -1, path.name)
    return sorted(Path(folder).glob("*.pddl"), key=number)
