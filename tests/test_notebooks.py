"""Notebooks are tests too: each one must run top to bottom, and be committed stripped."""

from __future__ import annotations

import json
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

#: The executed ``00_start_here`` with its outputs stays under this (0.98 MB now; 2.1 MB
#: when it embedded meshcat's 1.2 MB viewer by default).
LIGHT_START_BYTES = 1_200_000
NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))


def test_there_are_notebooks():
    assert NOTEBOOKS, "notebooks/ holds no notebook"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_committed_without_outputs(path):
    notebook = json.loads(path.read_text())      # as written: nbformat.read would add ids
    for cell in notebook["cells"]:
        assert cell.get("id"), f"{path.name}: a cell without an id (nbformat 4.5 needs one)"
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None, \
                f"{path.name}: strip outputs before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_top_to_bottom(path, tmp_path):
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()      # raises CellExecutionError naming the failing cell
    errors = [output for cell in notebook.cells if cell.cell_type == "code"
              for output in cell.outputs if output.output_type == "error"]
    assert errors == []
    if path.stem == "00_start_here":      # students save it run: no 1.2 MB 3D viewer inside
        assert len(nbformat.writes(notebook)) < LIGHT_START_BYTES
