"""Release the course assignments: nbgrader's student versions into notebooks/assignments/.

``course/source/<id>/<id>.ipynb`` holds each assignment with its solutions and hidden tests;
``nbgrader generate_assignment`` (run here in a scratch copy of ``course/``, so that no
gradebook lands in the checkout) strips both and locks the given cells. The student versions
are committed in ``notebooks/assignments/`` so that the course repository has them; a test
checks that they are exactly what this script writes.

    .venv/bin/python scripts/release_assignments.py
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COURSE = ROOT / "course"
RELEASED = ROOT / "notebooks" / "assignments"


def assignments(course: Path = COURSE) -> list[str]:
    """The assignment ids: the folders of ``course/source``."""
    return sorted(path.name for path in (course / "source").iterdir() if path.is_dir())


def copy_course(target: Path) -> Path:
    """A scratch copy of the course folder (config, sources, instructor data)."""
    shutil.copytree(COURSE, target, ignore=shutil.ignore_patterns(
        "release", "submitted", "autograded", "feedback", "gradebook.db"))
    return target


def nbgrader_api(course: Path):
    """nbgrader's API on ``course``, configured by its ``nbgrader_config.py``.

    nbgrader runs ``alembic`` as a command, so the virtualenv's scripts must be on PATH.
    """
    from nbgrader.apps import NbGraderAPI
    from traitlets.config.loader import PyFileConfigLoader
    os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    config = PyFileConfigLoader("nbgrader_config.py", path=str(course)).load_config()
    config.CourseDirectory.root = str(course)
    return NbGraderAPI(config=config)


def generate(course: Path) -> dict[str, Path]:
    """Run ``generate_assignment`` on every assignment; the released notebook of each."""
    api = nbgrader_api(course)
    released = {}
    for name in assignments(course):
        result = api.generate_assignment(name, force=True)
        if not result["success"]:
            raise RuntimeError(f"nbgrader generate_assignment {name} failed:\n{result['log']}")
        released[name] = course / "release" / name / f"{name}.ipynb"
    return released


def main() -> None:
    with tempfile.TemporaryDirectory() as scratch:
        for name, path in generate(copy_course(Path(scratch) / "course")).items():
            shutil.copyfile(path, RELEASED / f"{name}.ipynb")
            print(f"released {RELEASED / name}.ipynb")


if __name__ == "__main__":
    main()
