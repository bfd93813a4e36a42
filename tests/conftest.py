"""Shared test fixtures: where the imported public PDDL files live."""

from __future__ import annotations

from pathlib import Path

import pytest

EXTERNAL = Path(__file__).parent / "data" / "external"
PDDLGYM = EXTERNAL / "pddlgym" / "pddl"
ALFRED = EXTERNAL / "alfworld" / "alfred.pddl"


@pytest.fixture(scope="session")
def pddlgym_dir() -> Path:
    if not PDDLGYM.is_dir():
        pytest.fail("PDDLGym files missing: run `make test` (scripts/fetch_test_data.py)")
    return PDDLGYM


@pytest.fixture(scope="session")
def alfred_file() -> Path:
    if not ALFRED.is_file():
        pytest.fail("alfred.pddl missing: run `make test` (scripts/fetch_test_data.py)")
    return ALFRED
