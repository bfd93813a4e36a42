"""Where sgkit finds its data: the ``data/`` folder of the repository, checkpoints included.

``data/`` holds what committed scripts import from public sources (AI2-THOR scenes, the
Taskography problems) and the shipped checkpoints. It is too large to live inside the
package, so it sits beside it in a checkout (an editable install finds it there). A
non-editable install has no checkout beside it; ``SGKIT_DATA`` then names a copy of
``data/``. Every module asks these functions, so that override works everywhere.
"""

from __future__ import annotations

import os
from pathlib import Path

DATA_ENV = "SGKIT_DATA"


def data_dir() -> Path:
    """The data folder: ``$SGKIT_DATA`` if set, else ``data/`` next to the package."""
    override = os.environ.get(DATA_ENV)
    return Path(override) if override else Path(__file__).resolve().parents[1] / "data"


def models_dir() -> Path:
    """The shipped checkpoints: ``models/`` of the data folder (its README says which
    script made each), what notebooks, tests and experiment scripts load."""
    return data_dir() / "models"


def shipped_model(name: str) -> Path:
    """The path of the shipped checkpoint ``name`` (a file stem such as ``"ploi-blocks-a"``).

    One place knows where the shipped models live, so notebooks (which run from
    ``notebooks/``), tests and scripts (from anywhere) find the same files.
    """
    path = models_dir() / f"{name}.pt"
    if not path.is_file():
        raise FileNotFoundError(f"no shipped checkpoint {path.name} in {models_dir()} "
                                "(see its README.md for the script that makes it)")
    return path
