"""The Taskography benchmark: planning problems in real Gibson buildings (thesis section 5).

The thesis ends with its next step, a benchmark on the 3D scene graphs of the Gibson
database big enough to challenge classical and learned planners alike; Taskography (Agia et
al., CoRL 2021) is that benchmark. Its problems are PDDLGym folders, so this module only says
where sgkit keeps them and reads them with :mod:`sgkit.domains.pddlgym`.

``scripts/import_taskography.py`` writes them, unchanged, to ``data/taskography/``:
``<domain>/domain.pddl``, ``<domain>/<split>/problemN.pddl`` and an index ``index.csv``
(domain, split, problem file, Gibson scene, objects, rooms, ground operators). The train
splits are committed; a test split is there once imported from a checkout of the public
repository. The data is CC BY 4.0 (``data/taskography/LICENSE-CC-BY``, ``data/README.md``).
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

from ..paths import data_dir
from .. import pddl
from ..pddl import Domain, Problem
from .pddlgym import problem_files

#: The eight domains sgkit imports: Rearrangement(1) and (10) and Courier(n=10, k=10) on the
#: tiny and medium Gibson splits, Lifted Rearrangement(5) and Lifted Courier(5, 5) on medium.
DOMAINS = ("taskographyv2tiny1", "taskographyv2medium1",
           "taskographyv2tiny10", "taskographyv2medium10",
           "taskographyv3tiny10bagslots10", "taskographyv3medium10bagslots10",
           "taskographyv4medium5", "taskographyv5medium5bagslots5")
SPLITS = ("train", "test")
INDEX_FIELDS = ("domain", "split", "problem", "scene", "objects", "rooms", "ground_operators")

# A problem is named after its building: (problem DardenTaskographyv2Tiny10Problem0).
_SCENE = re.compile(r"\(\s*problem\s+([A-Za-z]+?)taskography", re.IGNORECASE)


def data_root() -> Path:
    """The folder the importer writes: ``data/taskography/``."""
    return data_dir() / "taskography"


def _known(name: str) -> str:
    if name not in DOMAINS:
        raise ValueError(f"unknown Taskography domain '{name}'; the domains are "
                         f"{', '.join(DOMAINS)}")
    return name


def domain_path(name: str) -> Path:
    """The domain file of a Taskography domain."""
    return data_root() / _known(name) / "domain.pddl"


def problem_paths(name: str, split: str = "train") -> list[Path]:
    """A split's problem files in numeric order (problem2 before problem10)."""
    if split not in SPLITS:
        raise ValueError(f"unknown split '{split}'; the splits are {', '.join(SPLITS)}")
    folder = data_root() / _known(name) / split
    if not folder.is_dir():
        raise FileNotFoundError(
            f"{folder} does not exist: import it with `python scripts/import_taskography.py "
            f"--from CHECKOUT/pddlgym/pddl --splits {split}`")
    return problem_files(folder)


def load(name: str, problem_path: str | Path) -> tuple[Domain, Problem]:
    """A Taskography problem of domain ``name``, ready for a planner."""
    return pddl.load(domain_path(name), problem_path)


def scene_name(problem_text: str) -> str:
    """The Gibson building a problem is set in, from its name (``Darden``), as written."""
    match = _SCENE.search(problem_text)
    return match.group(1) if match else ""


def read_index(root: Path | None = None) -> list[dict[str, str]]:
    """The rows of ``index.csv``: one per imported problem, in domain, split, number order."""
    path = (root or data_root()) / "index.csv"
    with open(path, newline="", encoding="utf-8") as file:
        return list(csv.DictReader(file))
