"""The problem suites of the learning experiments: train small, test large (thesis 3.2, 4.2).

PLOI's claim, and the thesis's, is about *generalisation in size*: a scorer trained on
problems a planner solves in milliseconds must guide the planner on problems several times
larger. The thesis uses two Blocks suites, rebuilt here with
:func:`sgkit.domains.blocks.generate` ("many blocks in small piles"):

=====  =====================================  ======================================  =========
suite  train                                  test                                    thesis
=====  =====================================  ======================================  =========
``a``  40 problems, 17-25 blocks, goals over  10 problems, 110-155 blocks, goals      Tables 7-8,
       2-6 blocks                             over 20-25 blocks                       Figure 19
``b``  40 problems, 10-15 blocks, goals over  10 problems, 15-55 blocks, goals over   Tables 9-11,
       3-6 blocks                             8-16 blocks                             Figure 20
=====  =====================================  ======================================  =========

The goal sizes of the training problems follow PDDLGym's ``manyblockssmallpiles`` (goals
over 2-6 blocks); those of suite ``b``'s test problems are chosen so that plans have the
26-64 steps of thesis Table 11. "Goals over g blocks" is the generator's ``goal_blocks``:
the blocks the goal towers are built from; a block left alone as a one-block tower is
named by no goal atom, so a goal may *mention* a few fewer blocks.

Every size and seed comes from a ``random.Random`` seeded with the suite's name, so a
suite is the same list of problems on every machine. :func:`load_folder` and
:func:`pddlgym_suite` read the same kind of suite from PDDLGym files instead;
:func:`ploi_suite` is PLOI's own, PDDLGym's ``manyblockssmallpiles``: the very problems of
thesis Table 7 (its ten test problems have the object counts of the table's ten rows).
Its domain is PDDLGym's four-operator Blocks, with a ``handfull`` fact beside
``handempty``, so a model trained on suite ``a`` does not know its names and it has its
own checkpoint.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, replace
from pathlib import Path

from ..domains import taskography
from ..domains.blocks import blocks_domain, generate
from ..domains.pddlgym import PDDLGYM_DIR, problem_files
from ..pddl import Domain, Problem, load, write_domain, write_problem


@dataclass(frozen=True)
class Suite:
    """A domain with its training and test problems."""

    name: str
    domain: Domain
    train: tuple[Problem, ...]
    test: tuple[Problem, ...]


@dataclass(frozen=True)
class SuiteSpec:
    """How many problems of which sizes: ``(low, high)`` ranges, both ends included."""

    train_count: int
    train_blocks: tuple[int, int]
    train_goal: tuple[int, int]
    test_count: int
    test_blocks: tuple[int, int]
    test_goal: tuple[int, int]


SUITES: dict[str, SuiteSpec] = {
    "a": SuiteSpec(40, (17, 25), (2, 6), 10, (110, 155), (20, 25)),
    "b": SuiteSpec(40, (10, 15), (3, 6), 10, (15, 55), (8, 16)),
}
TEST_SEED_OFFSET = 1000     # test problems never share a generator seed with training ones
PLOI_SUITE = "manyblockssmallpiles"     # PDDLGym's suite of PLOI's paper and thesis Table 7


def _problems(suite: str, split: str, count: int, blocks: tuple[int, int],
              goal: tuple[int, int], first_seed: int) -> tuple[Problem, ...]:
    rng = random.Random(f"suite-{suite}-{split}")
    problems = []
    for index in range(count):
        n, goal_blocks = rng.randint(*blocks), rng.randint(*goal)
        problem = generate(n, goal_blocks, seed=first_seed + index)
        problems.append(replace(problem, name=f"suite-{suite}-{split}-{index:02d}-{n}"))
    return tuple(problems)


def blocks_suite(name: str) -> Suite:
    """Suite ``"a"`` or ``"b"`` of the table above, generated afresh (a second or less)."""
    if name not in SUITES:
        raise ValueError(f"unknown suite '{name}': choose one of {', '.join(SUITES)}")
    spec = SUITES[name]
    return Suite(
        name, blocks_domain(),
        _problems(name, "train", spec.train_count, spec.train_blocks, spec.train_goal, 0),
        _problems(name, "test", spec.test_count, spec.test_blocks, spec.test_goal,
                  TEST_SEED_OFFSET))


def write_suite(suite: Suite, out: str | Path) -> list[Path]:
    """Write ``suite`` as files (what ``sgkit blocks generate`` does), so that ``sgkit
    train`` and ``sgkit plan`` can read it: ``domain.pddl`` and ``train/`` and ``test/``
    folders of ``problemNN.pddl`` files, in the suite's order. The written paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "domain.pddl"]
    written[0].write_text(write_domain(suite.domain))
    for split, problems in (("train", suite.train), ("test", suite.test)):
        (out / split).mkdir(exist_ok=True)
        for index, problem in enumerate(problems):
            path = out / split / f"problem{index:02d}.pddl"
            path.write_text(write_problem(problem))
            written.append(path)
    return written


def load_folder(folder: str | Path, domain_file: str | Path | None = None
                ) -> tuple[Domain, tuple[Problem, ...]]:
    """The domain and problems of a PDDLGym-format folder, problems in numeric order.

    The folder holds ``domain.pddl`` and the problem files; a domain kept elsewhere (as in
    PDDLGym's own layout, see :func:`pddlgym_suite`) is given as ``domain_file``. PDDLGym's
    action predicates are removed (:mod:`sgkit.domains.pddlgym`). Problems are told apart
    by name (seeds and reports use it), so when the files share one problem name, as
    PDDLGym's ``manyblockssmallpiles`` do, each gets its file's stem appended.
    """
    folder = Path(folder)
    domain_path = Path(domain_file) if domain_file is not None else folder / "domain.pddl"
    if not domain_path.is_file():
        raise FileNotFoundError(f"no domain file {domain_path}")
    files = [f for f in problem_files(folder) if f.resolve() != domain_path.resolve()]
    if not files:
        raise FileNotFoundError(f"no problem files in {folder}")
    loaded = [load(domain_path, f) for f in files]
    problems = [problem for _, problem in loaded]
    if len({p.name for p in problems}) < len(problems):
        problems = [replace(p, name=f"{p.name}-{f.stem}") for p, f in zip(problems, files)]
    return loaded[0][0], tuple(problems)


def pddlgym_suite(pddl_dir: str | Path, name: str) -> Suite:
    """A suite in PDDLGym's layout: ``<name>.pddl``, ``<name>/`` (train), ``<name>_test/``.

    ``pddlgym_suite(dir, "manyblockssmallpiles")`` is the suite PLOI was evaluated on.
    """
    pddl_dir = Path(pddl_dir)
    domain_file = pddl_dir / f"{name}.pddl"
    domain, train = load_folder(pddl_dir / name, domain_file)
    _, test = load_folder(pddl_dir / f"{name}_test", domain_file)
    return Suite(name, domain, train, test)


def ploi_suite(pddl_dir: str | Path = PDDLGYM_DIR) -> Suite:
    """PDDLGym's ``manyblockssmallpiles``: 40 training problems of 13-34 blocks (goals naming
    2-6 of them), and the 10 test problems of 112-152 blocks (goals naming 11-25) whose
    object counts are the rows of thesis Table 7.

    A FileNotFoundError names the missing file when PDDLGym's files are not there
    (``scripts/fetch_test_data.py`` puts them in :data:`~sgkit.domains.pddlgym.PDDLGYM_DIR`).
    """
    return pddlgym_suite(pddl_dir, PLOI_SUITE)


#: Taskography problems a model trains on: the first 30 of a domain's train split (in
#: numeric order); the other 10 are its test problems, which no model of it has seen.
TASKOGRAPHY_TRAIN = 30


def taskography_suite(name: str, train_count: int = TASKOGRAPHY_TRAIN) -> Suite:
    """One imported Taskography domain (:mod:`sgkit.domains.taskography`) as a suite: its
    train split cut in two, since only the train splits ship (the public test splits
    import with ``scripts/import_taskography.py``)."""
    folder = taskography.domain_path(name).parent / "train"
    domain, problems = load_folder(folder, taskography.domain_path(name))
    return Suite(name, domain, problems[:train_count], problems[train_count:])
