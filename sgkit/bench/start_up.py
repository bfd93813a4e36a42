"""Cold and warm start of the compiled relaxed heuristics (issue 12), as whole processes.

The relaxed heuristics' loops are compiled by numba (:mod:`sgkit.heuristics.compiled`) once a
search has spent ``COMPILE_AFTER`` CPU seconds in them or the task has more than
``COMPILE_LARGER_THAN`` relaxed actions (:mod:`sgkit.heuristics.relaxation`).
``cache=True`` writes the machine code to disk, so only the first process to compile pays
for it: that is the *cold* start, the first plan after an install. Every later process
loads the cache: the *warm* start.

:func:`measure` times both with an empty cache of its own: numba writes to the folder
``NUMBA_CACHE_DIR`` names, before it looks beside the source, so pointing it at a fresh
temporary folder makes the first run cold and the same command run again warm, without
touching the cache the installed package already has. The tasks are ``make demo``'s
(which compiles nothing under the default tiers, and, as ``make venv`` runs it, with
``SGKIT_JIT=1``, so that it compiles) and problems large enough to compile by themselves.
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

import sgkit

from ..heuristics.relaxation import COMPILE_AFTER, COMPILE_LARGER_THAN
from .experiments import children_cpu_seconds
from .planners import sgkit_program
from .reports import markdown


@dataclass(frozen=True)
class StartUp:
    """One task planned by two processes sharing a fresh numba cache: the first compiles
    (``cold``), the second loads what it wrote (``warm``). Wall-clock seconds each, and the
    CPU seconds the process used (user and system), which other programs on a busy machine
    change far less."""

    name: str
    jit: str            # SGKIT_JIT: "" for the default tiers, "1" compiled from the start
    cold: float
    warm: float
    cold_cpu: float
    warm_cpu: float
    solved: bool


def demo_files() -> tuple[Path, Path]:
    """``make demo``'s task: the shipped Blocks domain and its demo problem."""
    blocks = Path(sgkit.__file__).parent / "data" / "blocks"
    return blocks / "domain.pddl", blocks / "demo.pddl"


def plan_once(domain: Path, problem: Path, env: dict[str, str]) -> tuple[float, float, bool]:
    """``sgkit plan --json`` as a whole process: its wall-clock and CPU seconds, and
    whether it solved the task."""
    start, cpu = time.perf_counter(), children_cpu_seconds()
    done = subprocess.run([*sgkit_program(), "plan", str(domain), str(problem), "--json"],
                          capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    return wall, children_cpu_seconds() - cpu, json.loads(done.stdout)["solved"]


def cold_and_warm(name: str, domain: Path, problem: Path, jit: str = "") -> StartUp:
    """Plan twice with a new, empty numba cache: cold, then warm."""
    with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
        env = os.environ | {"NUMBA_CACHE_DIR": cache}
        env.pop("SGKIT_JIT", None)
        if jit:
            env["SGKIT_JIT"] = jit
        cold, cold_cpu, first = plan_once(domain, problem, env)
        warm, warm_cpu, second = plan_once(domain, problem, env)
    return StartUp(name, jit, cold, warm, cold_cpu, warm_cpu, first and second)


def measure(tasks: list[tuple[str, Path, Path]]) -> list[StartUp]:
    """make demo's task under the default tiers and with ``SGKIT_JIT=1``, then ``tasks``
    (name, domain, problem), large enough to compile under the default tiers."""
    domain, problem = demo_files()
    return [cold_and_warm("make demo", domain, problem),
            cold_and_warm("make demo", domain, problem, jit="1"),
            *(cold_and_warm(*task) for task in tasks)]


def section(results: list[StartUp]) -> list[str]:
    """The report's lines on the cold and warm start."""
    table = pd.DataFrame([{"task": r.name, "SGKIT_JIT": r.jit or "(tiered)",
                           "cold (s)": r.cold, "warm (s)": r.warm,
                           "cold CPU (s)": r.cold_cpu, "warm CPU (s)": r.warm_cpu,
                           "compiling (CPU s)": r.cold_cpu - r.warm_cpu,
                           "solved": "yes" if r.solved else "no"} for r in results])
    return ["## Cold and warm start of the compiled heuristics",
            "",
            "Each task planned by `sgkit plan --json` twice, as whole processes, with "
            "`NUMBA_CACHE_DIR` set to a new empty folder: the first process compiles the "
            "relaxed heuristics' loops and caches them there (cold: the first plan after an "
            "install), the second loads that cache (warm: every later plan). Seconds are "
            "wall-clock, and CPU seconds of the process (user and system), which a busy "
            "machine changes less; their difference is the compilation. Under the "
            f"default tiers a search compiles after {COMPILE_AFTER} CPU s in the plain-Python "
            f"loops or from the start beyond {COMPILE_LARGER_THAN:,} relaxed actions; "
            "`SGKIT_JIT=1` compiles from the "
            "first call, as `make venv` does once on make demo's task.",
            "",
            markdown(table.set_index("task"), corner="task"),
            ""]
