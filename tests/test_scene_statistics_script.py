"""benchmarks/scene_statistics.py writes the README's scene table (issue 3, "Done means")."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_the_script_writes_rooms_tasks_and_houses_tables(tmp_path):
    out = tmp_path / "stats.md"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "scene_statistics.py"),
                    "--sample", "1", "--out", str(out)], check=True, capture_output=True)
    page = out.read_text()
    for heading in ("## The 120 AI2-THOR rooms", "## SGPlan tasks", "## Houses"):
        assert heading in page
    for room in ("| Kitchen |", "| Bedroom |", "| LivingRoom |", "| Bathroom |"):
        assert page.count(room) == 2            # once among rooms, once among tasks
    assert "| 3437 |" in page                   # kitchen tasks of seed 0, all counted
    assert "| rearrangement-1 | 1 |" in page and "| courier-3-6 | 1 |" in page
