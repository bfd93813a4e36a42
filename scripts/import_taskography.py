"""Import Taskography's PDDL problems (Gibson buildings) into data/taskography/.

Taskography (Agia et al., CoRL 2021) published its problems as PDDLGym folders in
github.com/taskography/pddlgym (folder ``pddlgym/pddl/``): ``<domain>.pddl``, the train
problems in ``<domain>/`` and the test problems in ``<domain>_test/``. The copy in
``../shared/taskography/`` (the default source) has the same layout with the train splits
only; a checkout of that repository gives the test splits too.

For each of the eight domains of :data:`sgkit.domains.taskography.DOMAINS` the files are
parsed and grounded with sgkit (a file that does not parse stops the import with its
file:line:column, exit 2) and copied byte for byte to ``<out>/<domain>/domain.pddl`` and
``<out>/<domain>/<split>/problemN.pddl``. ``<out>/index.csv`` gets one row per problem
(domain, split, problem file, Gibson scene, objects, rooms, ground operators); rows of splits
not imported this time are kept, so importing the test splits later adds to the train rows.
The CC BY 4.0 license goes to ``<out>/LICENSE-CC-BY`` and the attribution to the Taskography
section of ``<out>/../README.md``. Importing twice gives byte-identical files.

    python scripts/import_taskography.py [--from DIR] [--splits train,test] [--domains ...]
                                         [--out DIR] [--jobs N]
"""
from __future__ import annotations

import argparse
import csv
import io
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from sgkit.domains.pddlgym import problem_files  # noqa: E402
from sgkit.domains.taskography import (DOMAINS, INDEX_FIELDS, SPLITS,  # noqa: E402
                                       read_index, scene_name)
from sgkit.errors import PDDLError  # noqa: E402
from sgkit.pddl import load, planning_domain  # noqa: E402
from sgkit.grounding import ground  # noqa: E402

SOURCE = ROOT.parent / "shared" / "taskography"
OUT = ROOT / "data" / "taskography"
LICENSE = "LICENSE-CC-BY"
REPOSITORY = "github.com/taskography/pddlgym"
COMMIT = "7cf187d60539f0f8f56d05d3f0ca752715c56feb"
BEGIN, END = "<!-- taskography: written by scripts/import_taskography.py -->", "<!-- /taskography -->"


def source_folder(source: Path, domain: str, split: str) -> Path:
    """Where a split's problems are in a PDDLGym folder: ``<domain>/`` or ``<domain>_test/``."""
    folder = source / (domain if split == "train" else f"{domain}_{split}")
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder} does not exist (the test splits are in a checkout "
                                f"of {REPOSITORY}: --from CHECKOUT/pddlgym/pddl)")
    return folder


def describe(domain_file: Path, problem_file: Path) -> dict[str, str | int]:
    """Parse and ground one problem; its index row without the domain, split and file.

    A parse error comes back as a ValueError with the same one line, which (unlike a
    PDDLError) crosses from a worker process unchanged."""
    try:
        domain, problem = load(domain_file, problem_file)
    except PDDLError as error:
        raise ValueError(str(error)) from None
    rooms = sum(1 for o in problem.objects if "room" in o.types)
    return {"scene": scene_name(problem_file.read_text(encoding="utf-8")),
            "objects": len(problem.objects), "rooms": rooms,
            "ground_operators": len(ground(domain, problem).operators)}


def copy_split(source_files: list[Path], target: Path) -> None:
    """Copy a split's problem files unchanged; remove files the source no longer has."""
    target.mkdir(parents=True, exist_ok=True)
    for stale in set(target.glob("*.pddl")) - {target / f.name for f in source_files}:
        stale.unlink()
    for file in source_files:
        shutil.copyfile(file, target / file.name)


def index_rows(source: Path, out: Path, imported: dict[tuple[str, str], list[Path]],
               jobs: int) -> list[dict]:
    """The index: fresh rows for the imported splits (parsed and grounded from the source
    files, so nothing is written before every file parses), the old rows for the others."""
    work = [(source / f"{domain}.pddl", file, domain, split)
            for (domain, split), files in imported.items() for file in files]
    with ProcessPoolExecutor(jobs) if jobs > 1 else _Serial() as pool:
        described = list(pool.map(describe, [w[0] for w in work], [w[1] for w in work]))
    rows = [{"domain": domain, "split": split, "problem": f"{domain}/{split}/{file.name}",
             **row} for (_, file, domain, split), row in zip(work, described)]
    if (out / "index.csv").is_file():
        rows += [row for row in read_index(out) if (row["domain"], row["split"]) not in imported
                 and (out / row["problem"]).is_file()]

    def order(row: dict) -> tuple:
        number = int(Path(row["problem"]).stem.removeprefix("problem"))
        return DOMAINS.index(row["domain"]), SPLITS.index(row["split"]), number
    return sorted(rows, key=order)


class _Serial:
    """The one-process stand-in for a process pool (``--jobs 1``)."""

    def __enter__(self) -> "_Serial":
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    map = staticmethod(map)


def write_index(out: Path, rows: list[dict]) -> None:
    text = io.StringIO()
    writer = csv.DictWriter(text, INDEX_FIELDS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    (out / "index.csv").write_text(text.getvalue(), encoding="utf-8")


def copy_license(source: Path, out: Path) -> None:
    """The license file, from the source folder or one of its parents (a checkout's root)."""
    for folder in (source, *source.parents[:2]):
        if (folder / LICENSE).is_file():
            shutil.copyfile(folder / LICENSE, out / LICENSE)
            return
    if not (out / LICENSE).is_file():
        raise FileNotFoundError(f"no {LICENSE} in {source} or its parents: copy it from "
                                "../shared/taskography/")


def attribution(rows: list[dict]) -> str:
    """The data/README.md section: what the files are, whose they are, how many."""
    counts = {}
    for row in rows:
        counts.setdefault(row["domain"], {}).setdefault(row["split"], 0)
        counts[row["domain"]][row["split"]] += 1
    table = "\n".join(f"| `{d}` | " + " | ".join(str(counts.get(d, {}).get(s, 0)) for s in SPLITS)
                      + " |" for d in DOMAINS)
    return f"""{BEGIN}
## Taskography (`taskography/`)

The PDDL files under `taskography/` are problems of the Taskography benchmark (Agia et al.,
*Taskography: Evaluating robot task planning over large 3D scene graphs*, CoRL 2021), set in
buildings of the Gibson 3D Scene Graph database. They are copied unchanged from the public
repository `{REPOSITORY}` (folder `pddlgym/pddl/`, commit
`{COMMIT}`), which offers them under the Creative Commons
Attribution 4.0 license: see `taskography/{LICENSE}`. Credit the Taskography authors and
that repository wherever these files are used or redistributed.

`python scripts/import_taskography.py [--from DIR] [--splits train,test]` writes them, with
`taskography/index.csv` (domain, split, problem file, Gibson scene, objects, rooms, ground
operators as sgkit grounds them). Problems imported:

| domain | {' | '.join(SPLITS)} |
|---|{'---|' * len(SPLITS)}
{table}
{END}
"""


def write_readme(path: Path, section: str) -> None:
    """Replace the Taskography section of ``path`` (or append it), leaving the rest."""
    text = path.read_text(encoding="utf-8") if path.is_file() else "# data/\n\n"
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        text = head + section.rstrip("\n") + rest.split(END, 1)[1]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    path.write_text(text, encoding="utf-8")


def import_taskography(source: Path, out: Path, splits: list[str], domains: list[str],
                       jobs: int) -> list[dict]:
    for domain in domains:
        try:
            planning_domain(source / f"{domain}.pddl")
        except PDDLError as error:
            raise ValueError(str(error)) from None
    imported = {(domain, split): problem_files(source_folder(source, domain, split))
                for domain in domains for split in splits}
    rows = index_rows(source, out, imported, jobs)
    out.mkdir(parents=True, exist_ok=True)
    for domain in domains:
        (out / domain).mkdir(exist_ok=True)
        shutil.copyfile(source / f"{domain}.pddl", out / domain / "domain.pddl")
    for (domain, split), files in imported.items():
        copy_split(files, out / domain / split)
    write_index(out, rows)
    copy_license(source, out)
    write_readme(out.parent / "README.md", attribution(rows))
    return rows


def _names(text: str, known: tuple[str, ...], what: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"unknown {what} {', '.join(unknown) or '(none)'}; "
                                         f"choose from {', '.join(known)}")
    return names


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--from", dest="source", type=Path, default=SOURCE,
                        help="a PDDLGym folder with <domain>.pddl and <domain>[_test]/ "
                             f"(default {SOURCE})")
    parser.add_argument("--splits", type=lambda t: _names(t, SPLITS, "split"), default=["train"])
    parser.add_argument("--domains", type=lambda t: _names(t, DOMAINS, "domain"),
                        default=list(DOMAINS))
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--jobs", type=int, default=1, help="processes grounding problems")
    args = parser.parse_args(argv)
    try:
        rows = import_taskography(args.source, args.out, args.splits, args.domains, args.jobs)
    except (ValueError, OSError) as error:
        print(f"import_taskography: {error}", file=sys.stderr)
        return 2
    print(f"imported {len(rows)} problems of {len(args.domains)} domains into {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
