"""Consistency checks for the build/test scaffolding (pyproject.toml, environment.yml, .ci/run)."""
import os
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def parse_requirements(lines):
    """Map normalized package name -> version specifier ('' if unpinned)."""
    deps = {}
    for line in lines:
        name, spec = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9._-]*)\s*(.*)", line.strip()).groups()
        deps[re.sub(r"[-_.]+", "-", name).lower()] = spec.replace(" ", "")
    return deps


def environment_yml_dependencies():
    """List items under `dependencies:` (including the nested `pip:` list), minus python and pip."""
    items, in_deps = [], False
    for line in (ROOT / "environment.yml").read_text().splitlines():
        line = line.split("#")[0].rstrip()
        if not line:
            continue
        if not line[0].isspace():
            in_deps = line == "dependencies:"
        elif in_deps and line.lstrip().startswith("- ") and not line.endswith(":"):
            item = line.lstrip()[2:]
            if not item.startswith("-"):            # pip options: an index, `-e .`
                items.append(item)
    deps = parse_requirements(items)
    del deps["python"], deps["pip"]
    return deps


CORE = parse_requirements(PROJECT["dependencies"])
TEST_EXTRA = parse_requirements(PROJECT["optional-dependencies"]["test"])
ENV = environment_yml_dependencies()


def test_environment_yml_matches_core_dependencies():
    assert {name: ENV.get(name) for name in CORE} == CORE
    assert set(ENV) - set(CORE) <= set(TEST_EXTRA), "environment.yml lists packages pyproject.toml does not"


def test_torch_pinned_exactly():
    assert CORE["torch"] == ENV["torch"] == "==2.13.0"


def test_ci_run_calls_make_test():
    ci_run = ROOT / ".ci" / "run"
    assert os.access(ci_run, os.X_OK)
    assert "make test" in [line.strip() for line in ci_run.read_text().splitlines()]


def test_torch_comes_from_the_cpu_index_everywhere():
    """`make` and conda both install the CPU build; one variable switches the Makefile."""
    cpu = "https://download.pytorch.org/whl/cpu"
    makefile = (ROOT / "Makefile").read_text()
    assert f"TORCH_INDEX ?= {cpu}" in makefile
    assert '--extra-index-url $(TORCH_INDEX) "torch==2.13.0"' in makefile
    assert f"- --extra-index-url {cpu}" in (ROOT / "environment.yml").read_text()


def test_conda_installs_sgkit_itself():
    assert "      - -e ." in (ROOT / "environment.yml").read_text().splitlines()


def test_lab_and_demo_do_not_fetch_the_test_data():
    """Only the tests need the PDDLGym and ALFWorld wheels; `make lab` runs offline."""
    rules = {}
    for line in (ROOT / "Makefile").read_text().splitlines():
        if ":" in line and not line.startswith(("\t", " ", "#")) and "=" not in line:
            target, _, prerequisites = line.partition(":")
            rules[target.strip()] = prerequisites.split()
    assert rules["lab"] == rules["demo"] == ["venv"] and rules["venv .venv"] == ["$(STAMP)"]
    assert "test-data" in rules["test"] and "test-data" in rules["test-slow"]


def test_lab_may_run_as_root():
    makefile = (ROOT / "Makefile").read_text()
    assert "LAB_FLAGS := $(if $(filter 0,$(shell id -u)),--allow-root,)" in makefile
    assert ".venv/bin/jupyter lab $(LAB_FLAGS) notebooks/" in makefile


def test_console_script_entry_point():
    assert PROJECT["scripts"]["sgkit"] == "sgkit.cli:main"
