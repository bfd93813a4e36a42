"""What switching the relaxed heuristics to the compiled tier costs, in one process (issue 12).

:class:`sgkit.heuristics.relaxation.Propagation` runs its loops as plain Python until a
search has spent ``COMPILE_AFTER`` CPU seconds in them, then switches to numba's compiled
code. The switch is paid once per process: importing numba (``Propagation.compile``) and,
at the first compiled call, loading the cached machine code, for which numba first loads
its typing registries (and with them whatever they import: scipy, to check for a BLAS,
and numpy's lazy submodules). This script times each part on one task, with the numba
cache already filled (run any ``SGKIT_JIT=1 sgkit plan`` once before), and writes
``benchmarks/tier_switch.md``.

Run ``python benchmarks/tier_switch.py [--domain D --problem P] [--calls N]`` in a fresh
process (the switch happens once per process, so it must not have happened before).
"""

from __future__ import annotations

import argparse
import sys
import time
from datetime import datetime
from pathlib import Path

from sgkit.bench.runner import load_average, machine
from sgkit.grounding import ground
from sgkit.heuristics.relaxation import COMPILE_AFTER, Propagation
from sgkit.pddl import load

ROOT = Path(__file__).resolve().parent.parent
TASKOGRAPHY = ROOT / "data" / "taskography" / "taskographyv4medium5"


def shown(path: Path) -> str:
    """``path`` relative to the repository when it lies inside it."""
    return str(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path)


def cpu_per_call(propagation: Propagation, state, calls: int) -> float:
    start = time.process_time()
    for _ in range(calls):
        propagation.explore(state, additive=True)
    return (time.process_time() - start) / calls


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=Path, default=TASKOGRAPHY / "domain.pddl")
    parser.add_argument("--problem", type=Path, default=TASKOGRAPHY / "train" / "problem30.pddl")
    parser.add_argument("--calls", type=int, default=20, help="explorations timed per tier")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "tier_switch.md")
    args = parser.parse_args(argv)
    if "numba" in sys.modules:
        parser.error("numba is already imported: run this in a fresh process")
    task = ground(*load(args.domain, args.problem))
    propagation = Propagation(task)
    plain = cpu_per_call(propagation, task.init, args.calls)
    start = time.process_time()
    propagation.compile()
    imported = time.process_time() - start
    had_scipy = "scipy.linalg" in sys.modules
    start = time.process_time()
    propagation.explore(task.init, additive=True)
    first = time.process_time() - start
    compiled = cpu_per_call(propagation, task.init, args.calls)
    rows = [("plain-Python exploration, per call", plain),
            ("importing numba and the compiled module (`compile()`)", imported),
            ("first compiled call (registries, cached code)", first),
            ("compiled exploration, per call", compiled)]
    scipy = ("scipy.linalg was imported during the first call" if "scipy.linalg" in sys.modules
             and not had_scipy else "scipy.linalg was not imported during the first call")
    lines = ["# The cost of switching to the compiled tier",
             "",
             f"Written by `benchmarks/tier_switch.py` on "
             f"{datetime.now().strftime('%Y-%m-%d %H:%M')}; {machine()}, load average "
             f"{', '.join(f'{v:.2f}' for v in load_average())}.",
             "",
             f"- Task: `{shown(args.problem)}` "
             f"({len(task.operators)} operators, {len(propagation.lists.cost)} relaxed actions)",
             f"- Switch after {COMPILE_AFTER} CPU s in the plain loops (`COMPILE_AFTER`); {scipy}.",
             "",
             "| step | CPU s |",
             "|---|---|",
             *[f"| {name} | {seconds:.4f} |" for name, seconds in rows],
             f"| **the switch** (import + first call) | **{imported + first:.3f}** |",
             "",
             f"The switch pays for itself after {(imported + first) / (plain - compiled):.0f} "
             f"explorations of this task ({(imported + first) / plain:.0f} plain calls' worth "
             "of CPU).",
             ""]
    args.out.write_text("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
