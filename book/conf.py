"""Sphinx + MyST-NB configuration of the course book (``make book``).

The source folder is the repository itself (``sphinx-build -c book . build/book``), so that
the notebooks execute in ``notebooks/``, where they find the repository as they do in
JupyterLab; only ``book/*.md`` and ``notebooks/*.ipynb`` are read. Every notebook is executed
at build time: the outputs, figures and widget states live in the built site only, and
git keeps the notebooks stripped.

The widgets' saved state and the maths are drawn in the browser by JavaScript that MyST-NB
and Sphinx would load from public CDNs; the book serves its own copies instead
(``scripts/fetch_book_assets.py`` fetches them from the npm registry into
``.cache/book-static/``, which becomes ``_static/``), so that it reads the same offline.
"""

from pathlib import Path

STATIC = Path(__file__).resolve().parent.parent / ".cache" / "book-static"
if not (STATIC / ".fetched").is_file():
    raise RuntimeError(f"the book's JavaScript is missing from {STATIC}: run "
                       "`python scripts/fetch_book_assets.py` first (make book does)")

project = "sgkit: task planning over 3D scene graphs"
author = "the sgkit authors"
extensions = ["myst_nb"]
root_doc = "book/index"
include_patterns = ["book/*.md", "notebooks/*.ipynb"]
exclude_patterns = [".venv", "build", "dist", ".cache", "tests", "benchmarks", "data", "course",
                    "notebooks/assignments", "**/.ipynb_checkpoints"]
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
nb_execution_mode = "force"             # outputs come from running, never from git
nb_execution_timeout = 1200
nb_execution_raise_on_error = True
nb_execution_show_tb = True
html_static_path = [str(STATIC)]
nb_ipywidgets_js = {"html-manager/embed.js": {}}     # bundles the standard widgets
mathjax_path = "mathjax/tex-chtml.js"
html_theme = "alabaster"
html_title = project
html_theme_options = {"page_width": "1200px", "sidebar_width": "240px"}
