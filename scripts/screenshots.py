"""Take the README's screenshots: the three explorers in JupyterLab and a kitchen plan in 3D.

    .venv/bin/python scripts/screenshots.py            # writes docs/images/*.png
    .venv/bin/python scripts/screenshots.py --out DIR

The widgets are shown as a student sees them: a notebook of three cells (a PlanExplorer
walking the kitchen task of ``00_start_here``, a SearchExplorer comparing BFS and A* on
Blocks, an ImportanceExplorer pruning a task in the same kitchen by K-NN scores) is run
from JupyterLab's Run menu in headless Chromium, and each cell's output is photographed.
The 3D view is the :func:`sgkit.viz.scene3d.static_html` page of the kitchen plan, opened
offline. The browser and server machinery is :mod:`sgkit.viz.browser`, which the browser
tests use too. Needs Debian's chromium at /usr/bin/chromium.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import nbformat

from sgkit.domains.sgplan import make_spec, sgplan_domain, task_problem, task_scene
from sgkit.planner import solve
from sgkit.scenegraph import load_room
from sgkit.scenegraph.pddl import plan_scenes
from sgkit.viz import browser, scene3d

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "images"
VIEWPORT = {"width": 1400, "height": 1000}
SCENE_VIEWPORT = {"width": 1200, "height": 700}
KITCHEN = {"seed": 0, "split": "test-unseen", "code": "PHeP", "index": 0}
NOTEBOOK = "screenshots.ipynb"

SETUP = f"""from sgkit.domains.sgplan import make_spec
from sgkit.widgets import ImportanceExplorer, PlanExplorer, SearchExplorer

spec = make_spec(**{KITCHEN!r})

def choose_kitchen(picker, task_type=spec.task_type):
    picker.split.value, picker.task_type.value = spec.split, task_type
    picker.scene.value = spec.scene"""

# image name -> the cell whose output it shows
WIDGETS = {
    "plan_explorer.png": """explorer = PlanExplorer(kind="SGPlan")
choose_kitchen(explorer.picker)
explorer.run(wait=True)
explorer.slider.value = 4
explorer""",
    "search_explorer.png": """search = SearchExplorer(blocks=3, left="bfs", right="astar")
search.step(12)
search""",
    "importance_explorer.png": """importance = ImportanceExplorer(kind="SGPlan", guidance="knn")
choose_kitchen(importance.picker, "PaP")     # knn's scores keep enough for this type
importance.score()
importance.plan()
importance""",
}


def write_notebook(folder: Path) -> Path:
    cells = [nbformat.v4.new_code_cell(SETUP)]
    cells += [nbformat.v4.new_code_cell(source) for source in WIDGETS.values()]
    notebook = nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})
    path = folder / NOTEBOOK
    nbformat.write(notebook, path)
    return path


def widget_screenshots(out: Path) -> list[Path]:
    """Run the widgets' notebook in JupyterLab and photograph each widget."""
    written = []
    with tempfile.TemporaryDirectory(prefix="sgkit-shots-") as folder:
        write_notebook(Path(folder))
        with browser.jupyter_lab(Path(folder)) as lab, browser.chromium(VIEWPORT) as page:
            browser.open_notebook(page, lab, NOTEBOOK)
            browser.hide_left_sidebar(page)
            prompts = browser.run_all_cells(page)
            if browser.failed_cells(prompts):
                raise RuntimeError(f"the widgets' notebook failed: prompts {prompts}")
            for name, source in WIDGETS.items():
                output = browser.cell_output(page, source.splitlines()[0]).locator(
                    ".jp-OutputArea-output").first       # the widget, without its prompt
                output.scroll_into_view_if_needed()
                browser.images_loaded(output)
                output.screenshot(path=str(out / name))
                written.append(out / name)
    return written


def scene_screenshot(out: Path) -> Path:
    """The kitchen plan's 3D page, with the robot part-way through the plan."""
    spec = make_spec(**KITCHEN)
    scene = task_scene(spec)
    problem = task_problem(spec, scene)
    domain = sgplan_domain()
    result = solve(domain, problem)
    steps = plan_scenes(domain, problem, result.actions, room=load_room(spec.floor_plan))
    tomatoes = [n for n in scene.nodes("object") if scene[n]["cls"] == "Tomato"]
    path = out / "scene3d.png"
    with tempfile.TemporaryDirectory(prefix="sgkit-scene-") as folder:
        page_file = Path(folder) / "scene.html"
        page_file.write_text(scene3d.static_html(steps, highlight=tomatoes), encoding="utf-8")
        with browser.chromium(SCENE_VIEWPORT) as page:
            refused = browser.open_offline(page, page_file)
            page.wait_for_selector("canvas")
            # stop the animation where the robot carries the hot tomato to the countertop
            page.evaluate("viewer.animator.pause();"
                          " viewer.animator.seek(0.8 * viewer.animator.duration);"
                          " document.querySelectorAll('.dg.main').forEach(g => g.remove());")
            page.wait_for_timeout(800)
            page.screenshot(path=str(path))
    if refused:
        raise RuntimeError(f"the 3D page is not self-contained: it asked for {refused[0]}")
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help=f"folder (default {OUT})")
    args = parser.parse_args(argv)
    if not browser.CHROMIUM.exists():
        print(f"screenshots: {browser.MISSING_CHROMIUM}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    for path in [*widget_screenshots(args.out), scene_screenshot(args.out)]:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
