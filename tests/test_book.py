"""The course book (``make book``): built from executed notebooks without a warning, and read
in Chromium with its figures.

Slow: building executes every notebook of the course (the outputs go to the build folder
only; the test also checks that the repository's notebooks stay stripped). The browser part
opens two chapters from the file system and checks that their figures are there and
decoded. Needs Debian's chromium at /usr/bin/chromium for that part.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from sgkit.viz import browser

ROOT = Path(__file__).resolve().parent.parent
CHAPTERS = sorted(path.stem for path in (ROOT / "notebooks").glob("*.ipynb"))

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def book(tmp_path_factory) -> Path:
    """The book built as ``make book`` builds it, warnings turned into errors."""
    out = tmp_path_factory.mktemp("book")
    warnings = out / "warnings.txt"
    build = subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-c", "book", "-W",
                            "--keep-going", "-q", "-w", str(warnings), ".", str(out / "html")],
                           cwd=ROOT, capture_output=True, text=True, timeout=3600)
    assert build.returncode == 0, build.stderr[-4000:]
    assert warnings.read_text().strip() == ""       # the kernels' own chatter is not Sphinx's
    return out / "html"


def test_every_chapter_is_built_with_outputs_and_git_stays_stripped(book):
    for chapter in CHAPTERS:
        page = (book / "notebooks" / f"{chapter}.html").read_text()
        assert "cell_output" in page, f"{chapter}: no executed output in the book"
        notebook = nbformat.read(ROOT / "notebooks" / f"{chapter}.ipynb", 4)
        assert all(not cell.get("outputs") for cell in notebook.cells if cell.cell_type == "code")
    assert "references.html" in (book / "book" / "index.html").read_text()


@pytest.mark.skipif(not browser.CHROMIUM.exists(), reason=browser.MISSING_CHROMIUM)
@pytest.mark.parametrize("chapter", ["02_search", "08_ploi"])
def test_a_chapter_renders_with_its_figures_in_chromium(book, chapter):
    with browser.chromium() as page:
        page.goto((book / "notebooks" / f"{chapter}.html").resolve().as_uri())
        body = page.locator("div.body")
        assert body.locator("h1").first.is_visible()
        figures = body.locator("div.cell_output img")
        assert figures.count() >= 2, f"{chapter}: fewer than two figures"
        browser.images_loaded(body)
        widths = figures.evaluate_all("images => images.map(i => i.naturalWidth)")
        assert min(widths) > 100, widths
