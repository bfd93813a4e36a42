"""The meshcat page of sgkit.viz.scene3d in a real browser: headless Chromium via Playwright.

The page is opened from a file with every network request refused, so it passes only if it
is truly self-contained: the 3D canvas must draw (WebGL through Chromium's software
rasteriser), with no script error, and the plan's animation must end with the robot where
the plan leaves it. Needs Debian's chromium at /usr/bin/chromium (CI installs it).
"""

from __future__ import annotations

import math

import pytest
from PIL import Image

from sgkit.domains.sgplan import make_spec, sgplan_domain, task_problem, task_scene
from sgkit.planner import solve
from sgkit.scenegraph.pddl import plan_scenes
from sgkit.viz import scene3d
from sgkit.viz.browser import CHROMIUM, MISSING_CHROMIUM, chromium, open_offline

VIEWPORT = {"width": 900, "height": 600}

pytestmark = pytest.mark.skipif(not CHROMIUM.exists(), reason=MISSING_CHROMIUM)


@pytest.fixture(scope="module")
def steps():
    spec = make_spec(0, "train", "PaP", 0)
    scene = task_scene(spec)
    problem = task_problem(spec, scene)
    result = solve(sgplan_domain(), problem)
    return plan_scenes(sgplan_domain(), problem, result.actions, scene)


@pytest.fixture(scope="module")
def opened(steps, tmp_path_factory):
    """The page of the plan's scenes, open in headless Chromium, with what it tried to
    fetch and the script errors it raised."""
    folder = tmp_path_factory.mktemp("viz_browser")
    page_file = folder / "scene.html"
    page_file.write_text(scene3d.static_html(steps, frames_per_step=6), encoding="utf-8")
    with chromium(VIEWPORT) as page:
        errors: list[str] = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        fetched = open_offline(page, page_file)
        page.wait_for_selector("canvas")
        page.wait_for_timeout(800)
        yield page, errors, fetched, folder


def test_the_page_loads_offline_without_errors(opened):
    page, errors, fetched, _ = opened
    assert errors == []
    assert fetched == []
    assert page.evaluate("typeof MeshCat") == "object"


def test_the_canvas_draws_the_scene(opened):
    page, _, _, folder = opened
    width, height = page.evaluate("(() => { const c = document.querySelector('canvas');"
                                  " return [c.width, c.height]; })()")
    assert width > 0 and height > 0
    assert page.evaluate("viewer.renderer.getContext() !== null")
    shot = folder / "scene.png"
    page.screenshot(path=str(shot))
    image = Image.open(shot).convert("RGB")
    assert image.size == (VIEWPORT["width"], VIEWPORT["height"])
    colours = image.getcolors(maxcolors=1 << 20)
    assert len(colours) > 100           # boxes, labels, grid and shading, not one flat colour
    orange = sum(n for n, (r, g, b) in colours if r > 150 and 60 < g < 190 and b < 120)
    assert orange > 500                 # the receptacles' boxes are on screen


def test_the_animation_ends_with_the_robot_where_the_plan_leaves_it(opened, steps):
    page, _, _, _ = opened
    page.evaluate("viewer.animator.pause(); viewer.animator.seek(viewer.animator.duration);")
    x, y, z = page.evaluate("(() => { const p = viewer.scene_tree.find("
                            "['meshcat', 'sgkit', 'agent']).object.position;"
                            " return [p.x, p.y, p.z]; })()")
    expected = scene3d.to_meshcat(scene3d.layout(steps[-1])["agent"])
    assert all(math.isclose(a, b, abs_tol=1e-4) for a, b in zip((x, y, z), expected))
    fps = 30
    assert page.evaluate("viewer.animator.duration") == pytest.approx(6 * (len(steps) - 1) / fps)
