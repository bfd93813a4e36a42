"""Tests for sgkit.viz: layered scene graph drawings, meshcat 3D pages, diagnostics plots.

Two scenes: a small hand-built one with two rooms and a door, a bowl holding an egg and a
held mug, whose drawing can be checked node by node; and a real SGPlan task (a bathroom,
"put a SprayBottle in a Cabinet") with its plan, for the 3D page and the animation.
"""

from __future__ import annotations

import base64
import json
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
import umsgpack  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

from sgkit.domains.blocks import blocks_domain, generate  # noqa: E402
from sgkit.domains.sgplan import make_spec, sgplan_domain, task_problem, task_scene  # noqa: E402
from sgkit.planner import solve  # noqa: E402
from sgkit.scenegraph import LAYERS, SceneGraph, load_room  # noqa: E402
from sgkit.scenegraph.pddl import AGENT_AT, hold, plan_scenes, problem_scene  # noqa: E402
from sgkit.search.result import PlanResult  # noqa: E402
from sgkit.viz import graphs, plots, scene3d  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.fixture
def small():
    """Two rooms joined by a door; a fridge with an apple, a table with a bowl (holding an
    egg), a sofa; the robot at the table holding a mug."""
    g = SceneGraph("small")
    g.add_building()
    g.add_room("kitchen", "Kitchen", "building")
    g.add_room("hall", "LivingRoom", "building")
    g.connect_rooms("kitchen", "hall")
    g.add_place("p_fridge", "kitchen", (1.0, 0.0, 0.0))
    g.add_place("p_table", "kitchen", (-1.0, 0.0, 0.0))
    g.add_place("p_sofa", "hall", (0.0, 0.0, 3.0))
    g.add_receptacle("fridge_1", "Fridge", "p_fridge", (1.5, 0.0, 0.0))
    g.add_receptacle("table_1", "DiningTable", "p_table", (-1.5, 0.0, 0.0), size=(2.0, 0.8, 1.0))
    g.add_receptacle("sofa_1", "Sofa", "p_sofa", (0.0, 0.0, 3.5))
    g.add_object("apple_1", "Apple", "fridge_1")
    g.add_object("bowl_1", "Bowl", "table_1")
    g.add_object("egg_1", "Egg", "bowl_1")
    g.add_object("mug_1", "Mug", "table_1")
    g.graph.graph[AGENT_AT] = "p_table"
    hold(g, "mug_1")
    return g


@pytest.fixture(scope="module")
def task():
    """A real SGPlan task, its problem, its plan and the scenes the plan passes through."""
    spec = make_spec(0, "train", "PaP", 0)
    scene = task_scene(spec)
    problem = task_problem(spec, scene)
    result = solve(sgplan_domain(), problem)
    assert result.solved
    steps = plan_scenes(sgplan_domain(), problem, result.actions, scene)
    return scene, problem, result, steps


# --- graphs ----------------------------------------------------------------------------------

def test_every_layer_is_drawn_in_its_band_with_all_its_nodes(small):
    drawing = graphs.draw_scene_graph(small)
    for layer, nodes in small.layers():
        offsets = drawing.layers[layer].get_offsets()
        assert len(offsets) == len(nodes)
        assert np.allclose(offsets, [drawing.positions[n] for n in nodes])
    band = {layer: len(LAYERS) - 1 - i for i, layer in enumerate(LAYERS)}
    for node in small.nodes():
        nested = node == "egg_1"          # in a bowl: drawn a little below the object band
        y = drawing.positions[node][1]
        assert (y < band["object"]) if nested else (y == band[small.layer_of(node)])
    assert [t.get_text() for t in drawing.axes.get_yticklabels()] == list(LAYERS)


def test_parents_sit_above_their_children_and_leaves_do_not_overlap(small):
    positions = graphs.draw_scene_graph(small).positions
    for node in small.nodes():
        xs = [positions[c][0] for c in small.children(node)]
        if xs:
            assert min(xs) <= positions[node][0] <= max(xs)
    leaves = [positions[n][0] for n in small.nodes() if not small.children(n)]
    assert len(set(leaves)) == len(leaves)


def test_the_door_is_a_dashed_bracket_above_the_rooms(small):
    drawing = graphs.draw_scene_graph(small)
    dashed = [line for line in drawing.axes.get_lines() if line.get_linestyle() == "--"]
    assert len(dashed) == 1
    xs, ys = dashed[0].get_data()
    room_y = drawing.positions["kitchen"][1]
    assert sorted({xs[0], xs[-1]}) == sorted(drawing.positions[r][0] for r in ("kitchen", "hall"))
    assert max(ys) > room_y and ys[0] == ys[-1] == room_y


def test_colouring_by_score_maps_each_score_through_the_colour_map(small):
    scores = {"apple_1": 0.1, "bowl_1": 0.9, "egg_1": 0.5, "mug_1": 0.3}
    drawing = graphs.draw_scene_graph(small, scores=scores, score_range=(0.0, 1.0),
                                      cmap="viridis", score_label="importance")
    colours = drawing.layers["object"].get_facecolors()
    for node, colour in zip(small.nodes("object"), colours):
        assert np.allclose(colour, plt.get_cmap("viridis")(scores[node]))
    for colour in drawing.layers["receptacle"].get_facecolors():
        assert np.allclose(colour, to_rgba(graphs.UNSCORED))
    assert drawing.colorbar is not None
    assert (drawing.colorbar.norm.vmin, drawing.colorbar.norm.vmax) == (0.0, 1.0)
    assert drawing.colorbar.ax.get_ylabel() == "importance"


def test_without_scores_nodes_take_their_layers_colour(small):
    drawing = graphs.draw_scene_graph(small)
    assert drawing.colorbar is None
    for layer, collection in drawing.layers.items():
        assert np.allclose(collection.get_facecolors(), to_rgba(graphs.LAYER_COLOURS[layer]))


def test_highlighted_nodes_are_ringed_and_the_rest_fade(small):
    kept = {"egg_1", "bowl_1", "table_1"}
    drawing = graphs.draw_scene_graph(small, highlight=kept)
    ringed = {tuple(p) for p in drawing.highlight.get_offsets()}
    assert ringed == {drawing.positions[n] for n in kept}
    for layer, collection in drawing.layers.items():
        alphas = collection.get_facecolors()[:, 3]
        expected = [1.0 if n in kept else graphs.FADED_ALPHA for n in small.nodes(layer)]
        assert np.allclose(alphas, expected)


def test_names_the_scene_does_not_have_are_refused(small):
    with pytest.raises(ValueError, match="pear_1"):
        graphs.draw_scene_graph(small, highlight={"pear_1"})
    with pytest.raises(ValueError, match="pear_1"):
        graphs.draw_scene_graph(small, scores={"pear_1": 1.0})


def test_plan_nodes_are_the_arguments_that_are_nodes(task):
    scene, _, result, _ = task
    touched = graphs.plan_nodes(result.actions, scene)
    assert "robot" not in touched
    assert any(n.startswith("spraybottle_") for n in touched)      # the goal's classes
    assert any(n.startswith("cabinet_") for n in touched)
    assert all(n in scene for n in touched)
    with pytest.raises(ValueError, match="not a plan step"):
        graphs.plan_nodes(["pick up the apple"], scene)


def test_a_house_of_three_real_rooms_draws_every_room(small):
    house = load_room(1, prefix="k_")
    load_room(201, house, prefix="l_")
    load_room(301, house, prefix="b_")
    house.connect_rooms("k_floorplan1", "l_floorplan201")
    house.connect_rooms("l_floorplan201", "b_floorplan301")
    drawing = graphs.draw_scene_graph(house, labels=("room",))
    assert len(drawing.layers["room"].get_offsets()) == 3
    assert len(drawing.layers["receptacle"].get_offsets()) == len(house.nodes("receptacle"))
    assert len([line for line in drawing.axes.get_lines() if line.get_linestyle() == "--"]) == 2


# --- scene3d ---------------------------------------------------------------------------------

def page_commands(page: str) -> list[dict]:
    """The drawing commands a page replays, decoded."""
    encoded = re.search(r"for \(const command of (\[.*?\])\)", page, re.S).group(1)
    return [umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(encoded)]


def test_static_html_is_one_self_contained_page(task):
    scene, _, _, steps = task
    page = scene3d.static_html(steps)
    assert page.lstrip().startswith("<!DOCTYPE html>") and "<html>" in page
    bundle = scene3d.viewer_bundle()
    assert bundle[:2000] in page and "MeshCat.Viewer" in page
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=|<iframe", page)
    assert not re.search(r"https?://(?!www\.w3\.org/1999/xhtml)", page)   # three.js's namespace
    drawn = {c["path"] for c in page_commands(page) if c["type"] == "set_object"}
    for node in scene.nodes("object") + scene.nodes("receptacle"):
        layer = scene.layer_of(node)
        assert f"/meshcat/sgkit/{layer}s/{node}/box" in drawn
        assert f"/meshcat/sgkit/{layer}s/{node}/label" in drawn
    assert "/meshcat/sgkit/agent/body" in drawn


@pytest.mark.slow
def test_a_live_meshcat_server_takes_the_same_drawing_and_its_page_embeds_the_viewer(small):
    import meshcat

    vis = meshcat.Visualizer()           # starts meshcat's own server on 127.0.0.1
    try:
        page = scene3d.static_html(small, vis=vis)
    finally:
        vis.window.server_proc.kill()
        vis.window.server_proc.wait()
    assert scene3d.viewer_bundle()[:2000] in page
    assert not re.search(r"<script[^>]+src=", page)


def test_the_animation_has_one_keyframe_per_state(task):
    _, _, result, steps = task
    assert len(steps) == result.length + 1
    vis = scene3d.draw_scene(steps[0])
    animation = scene3d.animate_plan(steps, vis, frames_per_step=10)
    clips = {path.lower(): clip for path, clip in animation.clips.items()}
    agent = clips["/meshcat/sgkit/agent"].tracks["position"]
    assert agent.frames == [10 * k for k in range(result.length + 1)]
    stops = [scene3d.to_meshcat(scene3d.layout(s)["agent"]) for s in steps]
    assert np.allclose(agent.values, stops)
    [moved] = [o for o in steps[0].nodes("object")
               if steps[0].parent(o) != steps[-1].parent(o)]
    carried = clips[f"/meshcat/sgkit/objects/{moved}"].tracks["position"]
    assert len(carried.frames) == result.length + 1
    kinds = [c["type"] for c in page_commands(vis.static_html())]
    assert kinds.count("set_animation") == 1


def test_objects_rest_on_or_in_their_supports_and_ride_on_the_robot(small):
    centres = scene3d.layout(small)
    table_top = centres["table_1"][1] + small["table_1"]["size"][1] / 2
    bowl = scene3d.box_size(small, "bowl_1")
    assert centres["table_1"][1] == pytest.approx(0.4)          # lifted onto the floor
    assert centres["bowl_1"][1] == pytest.approx(table_top + bowl[1] / 2)
    assert centres["egg_1"] == pytest.approx(centres["bowl_1"])   # in the bowl
    assert centres["apple_1"] == pytest.approx(centres["fridge_1"])
    assert centres["mug_1"][1] > scene3d.AGENT_HEIGHT           # held: on top of the robot
    assert centres["agent"][0::2] == pytest.approx(centres["p_table"][0::2])


def test_sizes_come_from_the_node_then_the_class_then_the_layer(small):
    assert scene3d.box_size(small, "table_1") == (2.0, 0.8, 1.0)
    assert scene3d.box_size(small, "fridge_1") == scene3d.SIZES["Fridge"]
    assert scene3d.box_size(small, "apple_1") == scene3d.DEFAULT_SIZES["object"]


def test_a_scene_without_positions_cannot_be_drawn_in_3d(task):
    _, problem, _, _ = task
    with pytest.raises(ValueError, match="no position"):
        scene3d.static_html(problem_scene(problem))


def test_show_scene_gives_a_notebook_an_iframe_of_the_page(small):
    shown = scene3d.show_scene(small, height=300)
    assert "<iframe srcdoc=" in shown.data and "height: 300px" in shown.data
    assert "&lt;html&gt;" in shown.data


def test_scene_picture_is_the_light_view_with_a_box_per_item(small):
    """One box per receptacle, object and the robot, the highlighted one red, as a picture
    of a few tens of KB (a show_scene view carries meshcat's 1.2 MB viewer)."""
    import io

    ax = scene3d.scene_picture(small, highlight=["apple_1"])
    items = len(small.nodes("receptacle")) + len(small.nodes("object")) + 1
    assert len(ax.collections) == items
    reds = [c for c in ax.collections                 # shaded, but red above all
            if (lambda r, g, b, a: r > 2 * g and r > 2 * b)(*c.get_facecolor()[0])]
    assert len(reds) == 1
    picture = io.BytesIO()
    ax.figure.savefig(picture, format="png")
    assert len(picture.getvalue()) < 200_000


def test_importing_sgkit_viz_does_not_import_matplotlib_or_meshcat():
    code = ("import sys, sgkit.viz; heavy = [m for m in ('matplotlib', 'meshcat') "
            "if m in sys.modules]; assert not heavy, heavy; sgkit.viz.static_html; "
            "assert 'meshcat' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


# --- plots -----------------------------------------------------------------------------------

def test_expansions_chart_has_one_bar_per_heuristic():
    problem = generate(5, seed=1)
    results = {h: solve(blocks_domain(), problem, strategy="astar", heuristic=h)
               for h in ("blind", "max")}
    results["timed out"] = PlanResult(False, reason="timeout", expanded=40)
    ax = plots.expansions_chart(results)
    bars = ax.patches
    assert [b.get_height() for b in bars] == [max(r.expanded, 1) for r in results.values()]
    assert [t.get_text() for t in ax.get_xticklabels()] == list(results)
    assert [b.get_hatch() for b in bars] == [None, None, plots.FAILED_HATCH]
    assert ax.get_yscale() == "log"
    assert results["blind"].expanded >= results["max"].expanded


def test_plan_time_chart_draws_points_in_order_of_objects_kept():
    ax = plots.plan_time_chart([30, 10, 20], [3.0, 1.0, 2.0], label="PLOI")
    plots.plan_time_chart([10, 20, 30], [2.0, 4.0, 8.0], ax=ax, label="full")
    first, second = ax.get_lines()
    assert list(first.get_xdata()) == [10, 20, 30] and list(first.get_ydata()) == [1.0, 2.0, 3.0]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["PLOI", "full"]
    with pytest.raises(ValueError):
        plots.plan_time_chart([1, 2], [1.0])


def test_training_curves_have_one_line_per_series():
    history = {"train": [1.0, 0.6, 0.4, 0.3], "validation": [1.1, 0.8, 0.7, 0.7]}
    ax = plots.training_curves(history)
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == ["train", "validation"]
    assert list(lines[0].get_xdata()) == [1, 2, 3, 4]
    assert list(lines[1].get_ydata()) == history["validation"]


def test_grouped_bars_aggregate_each_category_and_group():
    runs = pd.DataFrame({"task": ["PaP", "PaP", "PaP", "SaP", "SaP", "SaP"],
                         "planner": ["sgkit", "sgkit", "fd", "sgkit", "fd", "fd"],
                         "time": [1.0, 3.0, 0.5, 4.0, 1.0, 2.0]})
    ax = plots.grouped_bars(runs, "task", "planner", "time")
    heights = [b.get_height() for b in ax.patches]
    assert heights == [2.0, 4.0, 0.5, 1.5]           # sgkit's PaP, SaP, then fd's
    assert [t.get_text() for t in ax.get_xticklabels()] == ["PaP", "SaP"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["sgkit", "fd"]
    with pytest.raises(ValueError, match="no column 'seconds'"):
        plots.grouped_bars(runs, "task", "planner", "seconds")


def learning_rows() -> pd.DataFrame:
    """Runs as sgkit.bench.experiments.run writes them: two problems, top-K and Table 7."""
    rows = []
    for problem, size in (("p1", 120), ("p2", 130)):
        for k, gnn, rand in ((25, False, False), (55, True, False)):
            for method, solved in ((f"top-{k} GNN", gnn), (f"top-{k} random", rand)):
                rows.append({"method": method, "problem": problem, "objects_total": size,
                             "solved": solved, "time_s": 0.5, "plan_length": 30.0,
                             "objects_used": k})
        for method, seconds in (("plain", 5.0), ("random", 20.0), ("PLOI", 0.4)):
            rows.append({"method": method, "problem": problem, "objects_total": size,
                         "solved": True, "time_s": seconds, "plan_length": 30.0,
                         "objects_used": size})
    return pd.DataFrame(rows)


def test_figure_19_draws_a_success_rate_line_per_scorer_and_the_thesis_points():
    ax = plots.figure_19(learning_rows())
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert list(lines["GNN (sgkit)"].get_xdata()) == [25, 55]
    assert list(lines["GNN (sgkit)"].get_ydata()) == [0.0, 1.0]
    assert list(lines["random (sgkit)"].get_ydata()) == [0.0, 0.0]
    assert list(lines["GNN (thesis, text)"].get_xdata()) == [30, 50]


def test_table_7_times_has_a_point_per_problem_and_method_on_a_log_axis():
    rows = learning_rows()
    ax = plots.table_7_times(rows[~rows["method"].str.startswith("top-")])
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert set(lines) == {"plain", "random", "PLOI"} and ax.get_yscale() == "log"
    assert list(lines["PLOI"].get_xdata()) == [120, 130]
    assert list(lines["random"].get_ydata()) == [20.0, 20.0]


def test_figure_20_puts_our_methods_and_the_thesis_rows_side_by_side():
    rows = learning_rows()
    left, right = plots.figure_20(rows[~rows["method"].str.startswith("top-")])
    legend = [text.get_text() for text in right.get_legend().get_texts()]
    assert legend == ["plain", "random", "PLOI"]
    names = {text.get_text() for text in right.texts}
    assert {"FD", "PLOI", "GAT-REGR"} <= names       # thesis Table 9's rows, annotated
    assert left.get_yscale() == right.get_yscale() == "log"
