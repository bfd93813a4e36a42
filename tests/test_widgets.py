"""Tests for sgkit.widgets, driven the way a user drives them, without a browser.

Each test builds a widget, sets its controls' values, calls what a button calls (``run``,
``stop``, ``step``), moves sliders, and checks the texts, images and state the widget
shows against what the library computes directly.
"""

from __future__ import annotations

import time

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.heuristics import make_heuristic
from sgkit.learning.guidance import knn_scorer
from sgkit.learning.planners import one_shot
from sgkit.pddl.model import goal_objects
from sgkit.planner import solve
from sgkit.domains import house
from sgkit.scenegraph import SceneGraph
from sgkit.scenegraph.pddl import AGENT_AT, HELD
from sgkit.search import search
from sgkit.validate import validate_plan
from sgkit.heuristics.relaxation import HFF, HMax
from sgkit.widgets import GammaExplorer, ImportanceExplorer, PlanExplorer, SearchExplorer
from sgkit.widgets.background import StoppableBudget
from sgkit.widgets.problems import (HOUSE, SGPLAN, ProblemPicker, house_state_scene,
                                    sgplan_scenes)
from sgkit.widgets.towers import towers, towers_text


def png_of(output) -> str:
    """The PNG an Output widget shows (base64), failing if it shows anything else."""
    (shown,) = output.outputs
    return shown["data"]["image/png"]


# --- towers -------------------------------------------------------------------------------

def test_towers_text_draws_the_stacks_bottom_up():
    facts = ["(ontable b0)", "(on b1 b0)", "(on b2 b1)", "(ontable b10)", "(ontable b3)",
             "(clear b2)", "(clear b10)", "(clear b3)", "(holding b4)"]
    assert towers(facts) == ([["b0", "b1", "b2"], ["b3"], ["b10"]], "b4")
    assert towers_text(facts).splitlines() == [
        "b2", "b1", "b0   b3   b10", "-" * 15, "hand: b4"]


def test_towers_refuse_what_is_no_fact():
    with pytest.raises(ValueError, match="not a ground fact"):
        towers(["ontable b0"])


# --- the problem picker -------------------------------------------------------------------

def test_picker_offers_the_task_types_and_scenes_of_a_split():
    picker = ProblemPicker(kind=SGPLAN, split="validation", task_type="SaP")
    assert "SaP" not in picker.task_type.options        # validation has no SaP task
    assert picker.scene.value == picker.scene.options[0]
    picker.split.value = "test-unseen"
    picker.task_type.value = "PHeP"
    picker.scene.value = picker.scene.options[-1]
    chosen = picker.load()
    assert chosen.kind == SGPLAN and isinstance(chosen.scene, SceneGraph)
    assert chosen.problem.name.startswith("test-unseen-phep-")
    assert picker.scene.value in chosen.title
    first = sgplan_scenes("test-unseen", "PHeP")[picker.scene.value]
    assert chosen.problem.name == f"test-unseen-phep-{first:04d}"


def test_picker_shows_the_controls_of_the_chosen_kind():
    picker = ProblemPicker()
    assert picker.sgplan_box.layout.display == picker.house_box.layout.display == "none"
    picker.kind.value = SGPLAN
    assert picker.blocks_box.layout.display == picker.house_box.layout.display == "none"
    assert picker.sgplan_box.layout.display is None
    picker.kind.value = HOUSE
    picker.house_split.value = "test"
    assert picker.house_task.max == house.TASKS["test"] - 1


def test_picker_keeps_the_goal_within_the_blocks():
    picker = ProblemPicker(blocks=8, goal_blocks=3)
    picker.blocks.value = 2
    assert picker.goal_blocks.value == picker.goal_blocks.max == 2
    picker.blocks.value = 6                         # all blocks in the goal, still
    assert picker.goal_blocks.value == 6
    assert "6 blocks (6 in the goal)" in picker.load().title


def test_a_house_state_moves_the_items_and_the_robot():
    spec = house.make_spec(0, "train", "rearrangement-2", 0)
    home = house.task_house(spec)
    (first, target), (second, _) = spec.moves
    place = home.nodes("place")[3]
    scene = house_state_scene(home, [f"(agent-at robot {place})", f"(in {first} {target})",
                                     f"(in-slot {second} slot1)"])
    assert scene.parent(first) == target and scene.graph.graph[AGENT_AT] == place
    assert scene.parent(second) == place and scene.relation(place, second) == HELD
    assert home.parent(first) != target                 # the shared house is untouched


# --- PlanExplorer -------------------------------------------------------------------------

def test_plan_explorer_walks_a_blocks_plan_step_by_step():
    explorer = PlanExplorer()
    explorer.picker.blocks.value, explorer.picker.seed.value = 4, 1
    explorer.strategy.value, explorer.heuristic.value = "astar", "max"
    explorer.run(wait=True)
    expected = solve(blocks_domain(), generate(4, seed=1), "astar", "max")
    result, task = explorer.result, explorer.task
    assert result.solved and result.actions == expected.actions
    assert explorer.slider.max == result.length == len(explorer.steps)
    assert "a plan of 8 steps" in explorer.status.value
    assert f"<td>expanded</td><td style='text-align:right'>{expected.expanded:,}</td>" \
        in explorer.stats.value
    assert "the plan has 8 steps" in explorer.step_text.value
    for k in range(1, explorer.slider.max + 1):
        explorer.slider.value = k
        before, after = explorer.states[k - 1], explorer.states[k]
        assert f"step {k} of 8" in explorer.step_text.value
        assert result.actions[k - 1] in explorer.step_text.value
        for fact in task.describe(after - before):
            assert fact in explorer.added.value
        for fact in task.describe(before - after):
            assert fact in explorer.deleted.value
        assert towers_text(task.describe(after)) in explorer.towers.value
    assert task.is_goal(explorer.states[-1])
    explorer.slider.value = 0
    assert "initial state" in explorer.step_text.value
    assert explorer.added.value == "<b>added</b>: none"


def test_plan_explorer_tabulates_heuristic_values_along_the_plan():
    explorer = PlanExplorer(blocks=4, seed=1, strategy="astar", heuristic="max",
                            heuristics=("max", "ff"))
    explorer.run(wait=True)
    task, states = explorer.task, explorer.states
    assert explorer.h_values["max"] == [HMax(task)(s) for s in states]
    assert explorer.h_values["ff"] == [HFF(task)(s) for s in states]
    assert explorer.h_values["max"][-1] == 0 and explorer.h_values["max"][0] <= 8
    explorer.slider.value = 3
    row = explorer.h_text.value.split("<th style='text-align:left'>h_ff</th>")[1].split("</tr>")[0]
    assert f"<b>[{explorer.h_values['ff'][3]:g}]</b>" in row         # state 3 is marked
    assert "<b>[5]</b>" in explorer.h_text.value                     # 8 - 3 steps left
    assert PlanExplorer().h_text.value == ""                         # off unless asked for


def test_strategies_without_a_heuristic_grey_it_out():
    explorer = PlanExplorer(strategy="bfs")
    assert explorer.heuristic.disabled
    explorer.strategy.value = "gbfs"
    assert not explorer.heuristic.disabled


def test_stop_ends_a_search_that_would_run_for_long():
    explorer = PlanExplorer(blocks=14, strategy="bfs", time_limit=600)
    explorer.run()
    assert explorer.running and not explorer.stop_button.disabled
    with pytest.raises(RuntimeError, match="already running"):
        explorer.run()
    deadline = time.monotonic() + 30
    while not explorer.status.value.startswith("searching:") and time.monotonic() < deadline:
        time.sleep(0.05)                            # until the search reports progress
    explorer.stop()
    assert explorer.wait(timeout=30)
    assert not explorer.result.solved and explorer.result.reason == "stopped"
    assert explorer.result.expanded > 0
    assert "no plan (stopped)" in explorer.status.value
    assert explorer.stop_button.disabled and not explorer.run_button.disabled
    assert explorer.slider.disabled and "no plan was found" in explorer.step_text.value


def test_budget_reports_progress_and_stops():
    reports = []
    budget = StoppableBudget(on_progress=lambda n, t: reports.append(n), every=0.0)
    assert budget.exceeded(10) is None and reports == [10]
    budget.stop()
    assert budget.exceeded(11) == "stopped"


def test_plan_explorer_shows_an_sgplan_task_as_a_scene_graph():
    explorer = PlanExplorer(kind=SGPLAN)
    explorer.picker.split.value = "test-seen"
    explorer.picker.task_type.value = "PaP"
    explorer.run(wait=True)
    assert explorer.error is None and explorer.result.solved
    report = validate_plan(explorer.chosen.domain, explorer.chosen.problem,
                           explorer.result.actions)
    assert report.valid
    assert png_of(explorer.picture)
    last = explorer.slider.max
    explorer.slider.value = last
    action = explorer.result.actions[-1]
    assert action in explorer.step_text.value
    named = {arg for arg in action.strip("()").split()[1:]}
    drawn = explorer.drawing.positions
    ringed = {tuple(xy) for xy in explorer.drawing.highlight.get_offsets()}
    assert ringed == {drawn[n] for n in named if n in drawn}


def test_plan_explorer_carries_out_a_house_task():
    explorer = PlanExplorer(kind=HOUSE)
    explorer.picker.house_type.value = "rearrangement-1"
    explorer.run(wait=True)
    assert explorer.error is None and explorer.result.solved
    spec = house.make_spec(0, "train", "rearrangement-1", 0)
    assert explorer.chosen.problem.name == spec.id
    picks = [k for k, op in enumerate(explorer.steps, start=1) if op.action == "pick"]
    (item, target), = spec.moves
    explorer.slider.value = picks[0]
    held = explorer.chosen.state_scene(explorer.task.describe(explorer.states[picks[0]]))
    assert held.relation(held.parent(item), item) == HELD
    assert png_of(explorer.picture)
    explorer.slider.value = explorer.slider.max
    done = explorer.chosen.state_scene(explorer.task.describe(explorer.states[-1]))
    assert done.parent(item) == target


def test_guided_planning_reports_the_objects_kept():
    explorer = PlanExplorer(blocks=8)
    explorer.picker.goal_blocks.value = 3               # most blocks are irrelevant
    explorer.guidance.value = "knn"
    explorer.run(wait=True)
    result = explorer.result
    assert result.solved and explorer.task.is_goal(explorer.states[-1])
    assert f"{result.objects_used} of 8" in explorer.stats.value
    assert result.objects_used < 8


def test_errors_are_shown_in_one_line():
    explorer = PlanExplorer(blocks=3)
    explorer.guidance.value = "gnn"
    assert explorer.model_path.layout.display is None
    explorer.run(wait=True)
    assert isinstance(explorer.error, ValueError)
    assert "needs a trained model" in explorer.status.value
    assert not explorer.run_button.disabled


# --- SearchExplorer -----------------------------------------------------------------------

def test_search_explorer_steps_both_panes_one_expansion_at_a_time():
    explorer = SearchExplorer(blocks=3, seed=0, left="bfs", right="astar", heuristic="max",
                              draw=False)
    bfs, astar = explorer.panes
    for k in range(1, 5):
        explorer.step()
        for pane in explorer.panes:
            frontier = pane.search.frontier()
            assert pane.search.expanded == k
            assert f"{k} expanded, {len(frontier)} in the frontier" in pane.summary.value
            assert f"<b>frontier</b> ({len(frontier)})" in pane.frontier_text.value
            assert f"<td>{frontier[0].label}</td>" in pane.frontier_text.value
            assert pane.last.label in pane.last_text.value
            closed = " ".join(pane.search.by_id[i].label for i in pane.search.closed)
            assert closed in pane.closed_text.value
    assert "h = max" in astar.summary.value and "<td>-</td>" in bfs.frontier_text.value


def test_search_explorer_runs_to_the_same_ends_as_the_fast_searches():
    explorer = SearchExplorer(blocks=4, seed=1, left="ucs", right="gbfs", heuristic="ff",
                              draw=False)
    explorer.finish()
    task = explorer.task
    fast = {"ucs": search(task, "ucs"), "gbfs": search(task, "gbfs", make_heuristic("ff", task))}
    for pane in explorer.panes:
        result = fast[pane.strategy.value]
        assert pane.search.status == "solved"
        assert pane.search.expanded == result.expanded
        assert f"plan of {result.length} steps, cost {result.cost:g}" in pane.summary.value


def test_changing_a_control_restarts_both_searches():
    explorer = SearchExplorer(blocks=3, draw=False)
    explorer.step(3)
    explorer.panes[1].strategy.value = "gbfs"
    assert [pane.search.expanded for pane in explorer.panes] == [0, 0]
    assert explorer.panes[1].search.strategy == "gbfs"
    explorer.blocks.value = 4
    assert "(ontable b3)" in explorer.task.facts
    assert explorer.panes[0].heuristic.disabled and not explorer.panes[1].heuristic.disabled


def test_search_explorer_draws_the_tree_as_it_grows():
    task = ground(blocks_domain(), generate(3, seed=0))
    explorer = SearchExplorer(task=task, left="bfs", right="astar", heuristic="max")
    assert explorer.blocks not in explorer.widget.children[0].children
    explorer.step(4)
    for pane in explorer.panes:
        assert png_of(pane.picture)
        assert set(pane.positions) == {n.id for n in pane.search.by_id}
        assert pane.positions[0][1] == 0.0                      # the root on top
        for parent, child, _ in pane.search.edges():
            assert pane.positions[child][1] == pane.positions[parent][1] - 1


def test_search_explorer_steps_ehc_across_a_plateau_as_the_plain_ehc_runs():
    """GBFS against EHC: the EHC pane shows the current state, the plateau search and the
    jumps, and ends with the plain EHC's plan and expansions."""
    explorer = SearchExplorer(blocks=5, seed=2, left="gbfs", right="ehc", heuristic="goalcount")
    gbfs, ehc = explorer.panes
    assert gbfs.current_text.value == ""
    assert "<b>current state</b>: n0 (g = 0, h = " in ehc.current_text.value
    explorer.step()
    assert "plateau search 1 from it, with all operators" in ehc.current_text.value
    while not ehc.search.jumps:
        explorer.step()
    a, b = ehc.search.jumps[0]
    assert f"last jump n0 &rarr; {b.label}" in ehc.current_text.value
    assert f"h {a.h:g} &rarr; {b.h:g}" in ehc.current_text.value
    explorer.finish()
    fast = search(explorer.task, "ehc", make_heuristic("goalcount", explorer.task))
    assert ehc.search.status == "solved" and ehc.search.expanded == fast.expanded
    assert f"plan of {fast.length} steps" in ehc.summary.value
    assert [op.name for op in ehc.search.plan] == fast.actions
    assert png_of(ehc.picture)
    assert set(ehc.positions) == {n.id for n in ehc.search.by_id}


# --- ImportanceExplorer -------------------------------------------------------------------

def test_importance_explorer_keeps_what_one_shot_planning_keeps():
    explorer = ImportanceExplorer(blocks=12, goal_blocks=4, guidance="knn")
    explorer.score()
    problem = explorer.chosen.problem
    assert explorer.scores == knn_scorer()(explorer.chosen.domain, problem)
    kept = {}
    for threshold in (1.0, 0.5, 0.0):
        explorer.threshold.value = threshold
        kept[threshold] = explorer.kept
        assert f"<b>{len(kept[threshold])} of 12 objects kept</b>" in explorer.kept_text.value
        result = explorer.plan()
        assert result.kept == kept[threshold]
        expected = one_shot(explorer.chosen.domain, problem, explorer.scores,
                            threshold=threshold)
        assert result.solved == expected.solved
        assert ("<b>solvable</b>" in explorer.outcome.value) == result.solved
    assert goal_objects(problem.goal) <= kept[1.0] <= kept[0.5] <= kept[0.0]
    assert len(kept[0.0]) == 12 and result.solved
    assert "valid on the full problem" in explorer.outcome.value
    (bars,) = [c for c in explorer.figure.axes[0].containers]
    assert len(bars) == 12
    assert png_of(explorer.picture)


def test_importance_explorer_on_a_scene_graph():
    explorer = ImportanceExplorer(kind=SGPLAN, guidance="random", threshold=0.9)
    explorer.score()
    kept = explorer.kept
    assert "robot" in kept and len(kept) < len(explorer.chosen.problem.objects)
    result = explorer.plan()
    assert result.kept == kept and result.objects_used == len(kept)
    explorer.threshold.value = 0.0
    assert explorer.result is None and explorer.outcome.value == ""   # a new threshold
    assert explorer.plan().solved


def test_importance_explorer_forgets_scores_of_another_problem():
    explorer = ImportanceExplorer(blocks=6, goal_blocks=2)
    explorer.score()
    assert not explorer.plan_button.disabled
    explorer.picker.seed.value = 3
    assert explorer.kept == set() and explorer.plan_button.disabled
    assert "press Score" in explorer.kept_text.value
    explorer.guidance.value = "gat"
    explorer.score()
    assert "need a trained model" in explorer.kept_text.value and explorer.chosen is None


# --- GammaExplorer --------------------------------------------------------------------------

def test_gamma_explorer_lists_plois_attempts_for_the_chosen_gamma():
    from sgkit.learning.planners import incremental, threshold_sets
    problem = generate(12, 4, seed=3)
    scores = {o.name: (i % 7) / 7 for i, o in enumerate(problem.objects)}
    explorer = GammaExplorer(blocks_domain(), problem, scores, gamma=0.9)
    slow = explorer.result
    schedule = [t for t, _ in threshold_sets(scores, 0.9, [o.name for o in problem.objects])]
    assert [t for t, _, _ in slow.attempts] == schedule[:len(slow.attempts)]
    assert slow.solved and slow.attempts[-1][2] == "valid plan"
    assert all(outcome != "valid plan" for _, _, outcome in slow.attempts[:-1])
    assert [n for _, n, _ in slow.attempts] == sorted(n for _, n, _ in slow.attempts)
    assert f"after {len(slow.attempts)} attempts" in explorer.summary.value
    assert explorer.table.value.count("<tr>") == len(slow.attempts) + 1
    explorer.gamma.value = 0.3                          # moving the slider replans
    assert explorer.result.attempts == incremental(blocks_domain(), problem, scores, gamma=0.3).attempts
    assert len(explorer.result.attempts) < len(slow.attempts)
