"""Each layer of sgkit imports only the layers below it (the README's layout table).

Every module's imports are read with :mod:`ast`, function-local ones and ``from . import``
included, resolved to the sgkit module they name and mapped to that module's layer. The
order, lowest first (one level may hold several packages, which may then import each other):

0. ``errors``, ``paths``, ``options``, ``progress``, ``limits``, ``lazy`` and the top
   package: shared by all, they import nothing of sgkit's (beyond ``errors``).
1. ``pddl``; 2. ``grounding``, ``validate``; 3. ``heuristics``; 4. ``search``;
5. ``planner``: the whole pipeline in one call, above the searches it picks;
6. ``domains``, ``scenegraph`` (the SGPlan generator plans with ``planner``);
7. ``learning``; 8. ``bench``: the experiment harness, which measures learning and search;
9. ``viz``, ``widgets``; 10. ``assignments``; 11. ``cli``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import sgkit

ROOT = Path(sgkit.__file__).parent

LAYERS = {
    "": 0, "errors": 0, "paths": 0, "options": 0, "progress": 0, "limits": 0, "lazy": 0,
    "pddl": 1,
    "grounding": 2, "validate": 2,
    "heuristics": 3,
    "search": 4,
    "planner": 5,
    "domains": 6, "scenegraph": 6,
    "learning": 7,
    "bench": 8,
    "viz": 9, "widgets": 9,
    "assignments": 10,
    "cli": 11,
}

# Known, owned and about to go: the PDDL file loader lives in domains/pddlgym.py and moves
# to sgkit.pddl (helper walker, issue 13). Nothing else may break the order.
KNOWN_LEAKS = {("sgkit.planner", "sgkit.domains.pddlgym")}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(tree: ast.AST, module: str, is_package: bool) -> list[tuple[int, str]]:
    """(line, sgkit module named) for every import anywhere in ``tree``."""
    package = module if is_package else module.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = ".".join(base[:len(base) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            # ``from X import name``: name may be a submodule of X (``from . import page``).
            found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
    return [(line, name) for line, name in found if name.split(".")[0] == "sgkit"]


def layer(name: str) -> int:
    """The layer of sgkit module (or attribute) ``name``: its first component's, the top
    package's for an attribute of ``sgkit`` itself (``sgkit.__version__``)."""
    parts = name.split(".")
    return LAYERS.get(parts[1] if len(parts) > 1 else "", LAYERS[""])


def violations(source: str, module: str, is_package: bool = False) -> list[str]:
    """The imports of ``source`` (module ``module``) that reach above its own layer."""
    own = layer(module)
    return [f"{module}:{line} imports {name}"
            for line, name in imported(ast.parse(source), module, is_package)
            if layer(name) > own
            and not any(module == a and name.startswith(b) for a, b in KNOWN_LEAKS)]


def modules() -> list[Path]:
    return sorted(ROOT.rglob("*.py"))


def test_every_package_has_a_layer():
    unplaced = {module_name(path).split(".")[1] for path in modules()
                if module_name(path) != "sgkit"} - set(LAYERS)
    assert not unplaced, f"give these a layer in LAYERS and the README: {sorted(unplaced)}"


def test_no_module_imports_a_layer_above_its_own():
    found = [v for path in modules()
             for v in violations(path.read_text(), module_name(path), path.name == "__init__.py")]
    assert not found, "\n".join(found)


def test_the_pipeline_does_not_reach_up_to_the_domains():
    path = ROOT / "planner.py"
    names = [name for _, name in imported(ast.parse(path.read_text()), "sgkit.planner", False)]
    assert not any(layer(name) > layer("sgkit.planner") for name in names)


# --- the checker itself ----------------------------------------------------------------------

def test_a_function_local_import_from_above_is_caught():
    source = "def f():\n    from ..learning import planners\n    return planners\n"
    assert violations(source, "sgkit.search.lazy") == [
        "sgkit.search.lazy:2 imports sgkit.learning.planners"]


def test_relative_imports_resolve_from_the_package():
    source = "from . import page\nfrom .. import viz\nimport sgkit.cli\n"
    assert [name for _, name in imported(ast.parse(source), "sgkit.bench", True)] == [
        "sgkit.bench.page", "sgkit.viz", "sgkit.cli"]
    assert violations(source, "sgkit.bench", is_package=True) == [
        "sgkit.bench:2 imports sgkit.viz", "sgkit.bench:3 imports sgkit.cli"]


def test_imports_downward_and_within_a_layer_pass():
    source = ("from ..pddl import Domain\nfrom ..scenegraph import prune\n"
              "from .guidance import Scorer\nimport sgkit\n")
    assert violations(source, "sgkit.domains.house.generate") == []
