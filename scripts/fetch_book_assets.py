"""Fetch the JavaScript the course book loads, from the npm registry, so the built book
needs no network to show its widgets and its maths.

MyST-NB embeds each executed notebook's widget state in the page, and Sphinx writes the
maths for MathJax; both are drawn in the browser by JavaScript that the default settings
load from public CDNs. Offline, behind a firewall or from a file:// copy of the book, the
widgets would then stay blank and the equations raw. This script packs pinned releases of
``@jupyter-widgets/html-manager`` (the widget renderer for ipywidgets 8: its ``embed.js``
bundles the standard widgets and their fonts) and ``mathjax`` 3 (its ``es5`` folder, which
loads its own extensions and fonts relative to itself) with ``npm pack`` and unpacks them
into ``.cache/book-static/`` (git-ignored), which ``book/conf.py`` serves as ``_static/``.

Run by ``make book`` before Sphinx; ``tests/test_book.py`` expects it to have run.
"""
from __future__ import annotations

import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / ".cache" / "book-static"
STAMP = OUT / ".fetched"

# (npm package, version, folder inside its tarball, destination under OUT)
PACKAGES = [
    ("@jupyter-widgets/html-manager", "1.0.15", "package/dist/", "html-manager/"),
    ("mathjax", "3.2.2", "package/es5/", "mathjax/"),
]
SKIPPED = (".map", "-amd.js")        # source maps and the RequireJS builds are not loaded


def npm_pack(package: str, version: str, folder: Path) -> Path:
    """Download ``package@version`` from the npm registry as a tarball into ``folder``."""
    result = subprocess.run(["npm", "pack", f"{package}@{version}", "--silent",
                             "--pack-destination", str(folder)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        detail = (result.stderr.strip().splitlines() or ["npm pack failed"])[-1]
        sys.exit(f"fetch_book_assets: could not pack {package}@{version}: {detail}")
    return folder / result.stdout.strip().splitlines()[-1]


def extract(tarball: Path, prefix: str, dest: str) -> int:
    """Unpack the tarball's files under ``prefix`` to ``OUT/dest``; return how many."""
    count = 0
    with tarfile.open(tarball) as archive:
        for member in archive.getmembers():
            if (member.isfile() and member.name.startswith(prefix)
                    and not member.name.endswith(SKIPPED)):
                target = OUT / dest / member.name[len(prefix):]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(archive.extractfile(member).read())
                count += 1
    if count == 0:
        sys.exit(f"fetch_book_assets: {tarball.name} has no {prefix}")
    return count


def main() -> None:
    stamp_text = "".join(f"{package}@{version}\n" for package, version, _, _ in PACKAGES)
    if STAMP.exists() and STAMP.read_text() == stamp_text:
        print(f"book assets up to date in {OUT.relative_to(ROOT)}/")
        return
    with tempfile.TemporaryDirectory() as scratch:
        for package, version, prefix, dest in PACKAGES:
            count = extract(npm_pack(package, version, Path(scratch)), prefix, dest)
            print(f"{package}@{version}: {count} files in {(OUT / dest).relative_to(ROOT)}/")
    STAMP.write_text(stamp_text)


if __name__ == "__main__":
    main()
