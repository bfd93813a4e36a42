"""Shared test fixtures: where the imported public PDDL files live, and the benchmark scripts
as modules."""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest

BENCHMARKS = Path(__file__).resolve().parent.parent / "benchmarks"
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


def load_benchmark(name: str) -> ModuleType:
    """``benchmarks/<name>.py`` as a module, registered in ``sys.modules`` before it runs:
    the dataclasses of a script loaded from a path look their module up by name."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def benchmark_script() -> Callable[[str], ModuleType]:
    """A loader of benchmark scripts: ``benchmark_script("learning_scenes")`` is
    ``benchmarks/learning_scenes.py`` as a freshly run module (for its functions and main)."""
    return load_benchmark
