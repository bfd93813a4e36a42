"""Choosing a problem in a widget: Blocks, SGPlan tasks, and house tasks.

Every explorer starts from a problem, and they all offer the same choice, so it lives here
once: :class:`ProblemPicker` is the row of controls, :meth:`ProblemPicker.load` builds the
:class:`Chosen` problem they describe.

* A Blocks problem has a size, a seed, and how many of its blocks the goal's towers use:
  PLOI's problems (thesis 3.2) have many blocks and few in the goal, which is where
  pruning objects pays.
* An SGPlan task is named in the thesis's terms (thesis 3.1.1, Tables 2 and 3): its split,
  its task type and the AI2-THOR floor plan it is set in; the picker lists, for a split and
  type, the scenes of its tasks and takes the first task in the scene chosen.
* A house task (:mod:`sgkit.domains.house`, the thesis's future work) is chosen by split,
  task type and number.

:meth:`Chosen.state_scene` turns any state of an SGPlan or house problem back into a scene
graph, for drawing: SGPlan states through :func:`sgkit.scenegraph.pddl.state_scene`, house
states by moving the house's items to where the state's ``in`` and ``in-slot`` facts say.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import ipywidgets as w

from ..domains import house
from ..domains.blocks import blocks_domain, generate
from ..domains.sgplan import (SPLITS, TASK_COUNTS, TASK_TYPES, make_spec, sgplan_domain,
                              task_problem, task_scene)
from ..pddl import Domain, Problem
from ..scenegraph import SceneGraph
from ..scenegraph.pddl import AGENT_AT, hold, problem_scene, state_scene
from ..validate.plans import read_step

BLOCKS, SGPLAN, HOUSE = "Blocks", "SGPlan", "House"
SGPLAN_SEED = 0              # the task set of the benchmark (sgkit sgplan generate --seed 0)
HOUSE_SEED = 0               # the default house task set (sgkit.domains.house.generate_tasks)


@dataclass
class Chosen:
    """A problem ready to plan: ``kind`` says how to draw its states (towers or scene
    graph); ``scene`` is an SGPlan task's or a house task's scene graph (shared: copied,
    never changed), whose layout the drawings reuse."""

    kind: str
    domain: Domain
    problem: Problem
    title: str
    scene: SceneGraph | None = None

    def initial_scene(self) -> SceneGraph:
        """The scene graph of the initial state (SGPlan and house problems only)."""
        return self.scene if self.kind == HOUSE else problem_scene(self.problem, self.scene)

    def state_scene(self, facts: list[str]) -> SceneGraph:
        """The scene graph of a state, given as the names of its true facts
        (:meth:`Task.describe <sgkit.grounding.Task.describe>`)."""
        if self.kind == SGPLAN:
            return state_scene(self.problem, facts, self.scene)
        if self.kind == HOUSE:
            return house_state_scene(self.scene, facts)
        raise ValueError(f"a {self.kind} problem has no scene graph")


def house_state_scene(home: SceneGraph, facts: list[str]) -> SceneGraph:
    """A copy of the house with the robot and the items where the facts say: an item
    ``(in item receptacle)`` in its receptacle, one ``(in-slot item slot)`` in the bag,
    which hangs it from the robot's place as held."""
    scene = SceneGraph(home.graph.graph.get("name", "house"))
    scene.graph = home.graph.copy()
    atoms = [read_step(fact) for fact in facts]
    for predicate, args in atoms:
        if predicate == "agent-at":
            scene.graph.graph[AGENT_AT] = args[1]
    for predicate, args in atoms:
        if predicate == "in" and scene.parent(args[0]) != args[1]:
            scene.move(args[0], args[1])
        elif predicate == "in-slot":
            hold(scene, args[0])
    return scene


@cache
def sgplan_scenes(split: str, code: str) -> dict[str, int]:
    """Scene name -> index of the first task of ``split`` and type ``code`` set in it.

    Tasks take the eligible floor plans in a seeded round robin, so one pass over as many
    tasks as there are floor plans meets every scene that has a task.
    """
    first: dict[str, int] = {}
    index = 0
    while index < TASK_COUNTS[split][code]:
        scene = make_spec(SGPLAN_SEED, split, code, index).scene
        if scene in first:
            break
        first[scene] = index
        index += 1
    return dict(sorted(first.items(), key=lambda item: int(item[0].removeprefix("FloorPlan"))))


class ProblemPicker:
    """The controls choosing a problem; ``box`` is the widget to show."""

    def __init__(self, kind: str = BLOCKS, blocks: int = 5, seed: int = 0,
                 goal_blocks: int | None = None, max_blocks: int = 30, split: str = "train",
                 task_type: str = "PaP") -> None:
        self.kind = w.ToggleButtons(options=[BLOCKS, SGPLAN, HOUSE], value=kind,
                                    description="problem")
        self.blocks = w.IntSlider(value=blocks, min=2, max=max_blocks, description="blocks")
        self.goal_blocks = w.IntSlider(value=blocks if goal_blocks is None else goal_blocks,
                                       min=1, max=blocks, description="in the goal")
        self.seed = w.IntText(value=seed, description="seed", layout=w.Layout(width="160px"))
        self.split = w.Dropdown(options=SPLITS, value=split, description="split")
        self.task_type = w.Dropdown(description="task type")
        self.scene = w.Dropdown(description="scene")
        self.house_split = w.Dropdown(options=house.SPLITS, description="split")
        self.house_type = w.Dropdown(options=[(t.title, name)
                                              for name, t in house.TASK_TYPES.items()],
                                     description="task type")
        self.house_task = w.IntSlider(value=0, min=0, max=house.TASKS["train"] - 1,
                                      description="task")
        self.blocks_box = w.HBox([self.blocks, self.goal_blocks, self.seed])
        self.sgplan_box = w.HBox([self.split, self.task_type, self.scene])
        self.house_box = w.HBox([self.house_split, self.house_type, self.house_task])
        self.boxes = {BLOCKS: self.blocks_box, SGPLAN: self.sgplan_box, HOUSE: self.house_box}
        self.box = w.VBox([self.kind, self.blocks_box, self.sgplan_box, self.house_box])
        self._types_for_split(task_type)
        self.split.observe(lambda _: self._types_for_split(self.task_type.value), "value")
        self.task_type.observe(lambda _: self._scenes_for_type(), "value")
        self.kind.observe(lambda _: self._show_kind(), "value")
        self.blocks.observe(self._resize_goal, "value")
        self.house_split.observe(
            lambda change: setattr(self.house_task, "max", house.TASKS[change["new"]] - 1),
            "value")
        self._show_kind()

    def _resize_goal(self, change: dict) -> None:
        """The goal can use at most every block; a goal of all blocks stays one."""
        all_before = self.goal_blocks.value == change["old"]
        self.goal_blocks.max = change["new"]
        if all_before:
            self.goal_blocks.value = change["new"]

    def _types_for_split(self, preferred: str | None) -> None:
        """Offer the task types the split has tasks of (validation has no SaP)."""
        types = [code for code in TASK_TYPES if TASK_COUNTS[self.split.value][code] > 0]
        self.task_type.options = types
        self.task_type.value = preferred if preferred in types else types[0]
        self._scenes_for_type()

    def _scenes_for_type(self) -> None:
        """Offer the scenes of the split's tasks of the chosen type, keeping the scene chosen
        if it is among them (ipywidgets clears a dropdown's value with its options)."""
        if self.task_type.value is None:
            return
        previous = self.scene.value
        scenes = list(sgplan_scenes(self.split.value, self.task_type.value))
        self.scene.options = scenes
        self.scene.value = previous if previous in scenes else scenes[0]

    def _show_kind(self) -> None:
        for kind, box in self.boxes.items():
            box.layout.display = None if kind == self.kind.value else "none"

    def load(self) -> Chosen:
        """The problem the controls describe, built now."""
        if self.kind.value == BLOCKS:
            n, goal = self.blocks.value, self.goal_blocks.value
            # all blocks in the goal: generate's default, so that the problem is the one
            # `generate(n, seed=seed)` gives elsewhere
            problem = generate(n, goal if goal < n else None, seed=self.seed.value)
            return Chosen(BLOCKS, blocks_domain(), problem,
                          f"Blocks, {n} blocks ({goal} in the goal), seed {self.seed.value}")
        if self.kind.value == SGPLAN:
            index = sgplan_scenes(self.split.value, self.task_type.value)[self.scene.value]
            spec = make_spec(SGPLAN_SEED, self.split.value, self.task_type.value, index)
            scene = task_scene(spec)
            return Chosen(SGPLAN, sgplan_domain(), task_problem(spec, scene),
                          f"{spec.id} in {spec.scene}: {spec.description}", scene)
        spec = house.make_spec(HOUSE_SEED, self.house_split.value, self.house_type.value,
                               self.house_task.value)
        title = house.TASK_TYPES[spec.task_type].title
        return Chosen(HOUSE, house.house_domain(), house.task_problem(spec),
                      f"{spec.id} in {spec.house}: {title}", house.task_house(spec))
