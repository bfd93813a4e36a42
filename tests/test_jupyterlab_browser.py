"""The course as a student meets it: JupyterLab in headless Chromium, ``00_start_here`` run
from the Run menu, and its widgets and 3D view used in the page.

A copy of ``notebooks/`` is served (the repository's notebooks stay stripped of outputs)
by a private JupyterLab (:func:`sgkit.viz.browser.jupyter_lab`), which is stopped however
the tests end. What the page must show: every cell run without a traceback; the
PlanExplorer answering its slider (the slider's new value goes to the kernel, which sends
back the step's text); and the meshcat view drawing its 3D canvas inside the notebook.
The exported page opened on its own, offline, is tested by ``tests/test_viz_browser.py``.

A screenshot of the notebook goes to pytest's temporary folder, and also to the folder
``$SGKIT_SCREENSHOTS`` names, if set. Needs Debian's chromium at /usr/bin/chromium (CI
installs it).
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest
from PIL import Image
from playwright.sync_api import expect

from sgkit.viz import browser

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
START = "00_start_here.ipynb"

pytestmark = pytest.mark.skipif(not browser.CHROMIUM.exists(), reason=browser.MISSING_CHROMIUM)


@pytest.fixture(scope="module")
def notebook(tmp_path_factory):
    """``00_start_here`` open in JupyterLab after Run All Cells: the page, the server,
    the cells' prompts, and a folder for screenshots."""
    root = tmp_path_factory.mktemp("lab") / "notebooks"
    shutil.copytree(NOTEBOOKS, root, ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    start = root / START                  # the interactive 3D view is off by default (light)
    assert "INTERACTIVE = False" in start.read_text()
    start.write_text(start.read_text().replace("INTERACTIVE = False", "INTERACTIVE = True"))
    with browser.jupyter_lab(root) as lab, browser.chromium() as page:
        browser.open_notebook(page, lab, START)
        prompts = browser.run_all_cells(page, timeout=300)
        yield page, lab, prompts, root.parent


def save_screenshot(target, name: str, folder: Path) -> Path:
    """Screenshot ``target`` (a page or an element) into ``folder`` and, when
    ``$SGKIT_SCREENSHOTS`` is set, into that folder too."""
    path = folder / name
    target.screenshot(path=str(path))
    if os.environ.get("SGKIT_SCREENSHOTS"):
        extra = Path(os.environ["SGKIT_SCREENSHOTS"])
        extra.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, extra / name)
    return path


def test_every_cell_runs_without_a_traceback(notebook):
    page, _, prompts, _ = notebook
    assert prompts, "the notebook showed no code cell"
    assert browser.failed_cells(prompts) == [], f"prompts after Run All: {prompts}"
    outputs = " ".join(page.locator(".jp-OutputArea-output").all_inner_texts())
    assert "Traceback" not in outputs


def test_the_plan_explorer_follows_its_slider(notebook):
    """Arrow keys on the step slider: the kernel must answer with the step's action, its
    effects and a new scene-graph picture."""
    page, lab, _, folder = notebook
    output = browser.cell_output(page, "PlanExplorer(")
    slider = output.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=re.compile(r"^step$")))
    shown = output.locator(".widget-html", has_text=re.compile(r"^(initial state|step \d+ of)"))
    added = output.locator(".widget-html", has_text=re.compile(r"^added:"))
    picture = output.locator(".widget-output img")
    expect(shown).to_have_text(re.compile(r"^initial state"))
    steps = int(re.search(r"the plan has (\d+) steps", shown.inner_text())[1])
    assert steps > 2
    initial_picture = picture.get_attribute("src")

    slider.scroll_into_view_if_needed()
    browser.press_slider(slider, "ArrowRight", times=2)
    expect(shown).to_have_text(re.compile(rf"^step 2 of {steps}: \("), timeout=20_000)
    expect(slider.locator(".widget-readout")).to_have_text("2")
    assert added.inner_text() != "added: none"      # the action's effects, from the kernel
    browser.wait_until_idle(page, lab, START)
    assert picture.get_attribute("src") != initial_picture

    browser.press_slider(slider, "ArrowLeft")
    expect(shown).to_have_text(re.compile(rf"^step 1 of {steps}: \("), timeout=20_000)
    browser.wait_until_idle(page, lab, START)      # the scene graph of step 1 drawn too
    browser.images_loaded(output)
    save_screenshot(page, "jupyterlab_00_start_here.png", folder)


def test_the_3d_view_draws_in_the_notebook(notebook):
    page, _, _, folder = notebook
    view = browser.cell_output(page, "show_scene(").locator("iframe")
    view.scroll_into_view_if_needed()
    frame = view.element_handle().content_frame()
    frame.locator("canvas").wait_for(timeout=30_000)
    frame.wait_for_function("() => typeof viewer === 'object' &&"
                            " viewer.renderer.getContext() !== null", timeout=30_000)
    page.wait_for_timeout(800)                      # a few frames drawn
    image = Image.open(save_screenshot(view, "jupyterlab_scene3d.png", folder)).convert("RGB")
    assert len(image.getcolors(maxcolors=1 << 20)) > 100   # shaded boxes, not a blank canvas
