"""Copy the eight IPC domains of the shared folder into tests/data/ipc/, unchanged.

The files come from the public Fast Downward benchmark collection
(github.com/aibasel/downward-benchmarks, commit e21d49c), one domain and one problem each,
with the README that credits them. Users and CI have no shared folder, so the copy is
committed; this script is how it was made and how to refresh it:

    .venv/bin/python scripts/import_ipc.py [--source DIR]
"""
import argparse
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "data" / "ipc"
DOMAINS = ["airport-adl", "assembly", "barman-sat11-strips", "elevators-sat08-strips",
           "logistics00", "miconic-fulladl", "optical-telegraphs", "visitall-sat11-strips"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=ROOT.parent.parent / "shared" / "ipc")
    args = parser.parse_args()
    missing = [d for d in DOMAINS if not (args.source / d / "domain.pddl").is_file()]
    if missing:
        sys.exit(f"import_ipc: {args.source} lacks {', '.join(missing)}")
    OUT.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(args.source / "README.md", OUT / "README.md")
    for name in DOMAINS:
        target = OUT / name
        target.mkdir(exist_ok=True)
        for file in sorted((args.source / name).glob("*.pddl")):
            shutil.copyfile(file, target / file.name)
    print(f"copied {len(DOMAINS)} domains from {args.source} to {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
