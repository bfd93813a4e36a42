"""The course book (``make book``): built from executed notebooks without a warning, and read
in Chromium with its figures.

Slow: building executes every notebook of the course (the outputs go to the build folder
only; the test also checks that the repository's notebooks stay stripped). The browser part
opens two chapters from the file system and checks that their figures are there and
decoded, and that widgets and maths are drawn with every request off the machine refused.
Needs Debian's chromium at /usr/bin/chromium for that part, and the book's JavaScript,
fetched by ``scripts/fetch_book_assets.py`` (``make book`` and ``make test-slow`` run it).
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
ASSETS = ROOT / ".cache" / "book-static" / ".fetched"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def book(tmp_path_factory) -> Path:
    """The book built as ``make book`` builds it, warnings turned into errors."""
    if not ASSETS.is_file():
        pytest.fail("the book's JavaScript is missing: run scripts/fetch_book_assets.py "
                    "(make book and make test-slow do)")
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


@pytest.mark.skipif(not browser.CHROMIUM.exists(), reason=browser.MISSING_CHROMIUM)
def test_widgets_and_maths_render_with_no_request_leaving_the_machine(book):
    """02's two SearchExplorers are drawn from their saved state and 03's equations typeset
    by the book's own copies of the JavaScript: every request for anything but a local file
    is refused and recorded, and there must be none."""
    with browser.chromium() as page:
        refused = browser.open_offline(page, book / "notebooks" / "02_search.html")
        widgets = page.locator("div.cell_output .jupyter-widgets")
        widgets.first.wait_for(timeout=30_000)
        buttons = page.locator("div.cell_output button.widget-button").all_inner_texts()
        assert buttons.count("Step") == 2, buttons
        summaries = page.locator("div.cell_output .widget-html").filter(has_text="expanded")
        assert summaries.count() >= 4               # two panes in each explorer
        assert page.locator("div.cell_output .jupyter-widgets img").count() >= 4
        browser.images_loaded(page.locator("div.body"))
        refused += browser.open_offline(page, book / "notebooks" / "03_heuristics.html")
        page.locator("div.body mjx-container").first.wait_for(timeout=30_000)
    assert refused == []
