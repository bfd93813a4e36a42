"""Where sgkit finds its data: the ``data/`` folder of the repository.

``data/`` holds what committed scripts import from public sources (AI2-THOR scenes, the
Taskography problems) and the shipped checkpoints. It is too large to live inside the
package, so it sits beside it in a checkout (an editable install finds it there). A
non-editable install has no checkout beside it; ``SGKIT_DATA`` then names a copy of
``data/``. Every module asks this one function, so that override works everywhere.
"""

from __future__ import annotations

import os
from pathlib import Path

DATA_ENV = "SGKIT_DATA"


def data_dir() -> Path:
    """The data folder: ``$SGKIT_DATA`` if set, else ``data/`` next to the package."""
    override = os.environ.get(DATA_ENV)
    return Path(override) if override else Path(__file__).resolve().parents[1] / "data"
