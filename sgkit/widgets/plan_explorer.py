"""PlanExplorer: pick a problem and a planner, run it, and walk through the plan it finds.

The widget puts the whole pipeline of thesis Figure 4 behind a few controls: a problem
(Blocks; an SGPlan task by split, type and scene, thesis 3.1; or a house task), a search
strategy and a heuristic (thesis 2.3), optionally object-importance guidance (PLOI, thesis
3.2), and a Run button. The search runs in a background thread (:mod:`.background`), so
that a progress bar moves and Stop works. Then a slider walks the plan: each step shows the
action, the facts it added and deleted, and the state it leads to, as block towers or as
the scene graph (:func:`sgkit.viz.draw_scene_graph`, the nodes the action names ringed),
with the search's statistics beside it. With ``heuristics=("add", "ff")`` it also tabulates
those heuristics' values along the plan, the current step marked, next to the steps the plan
still takes: where an estimate is exact, where it overestimates, where it stalls.

Guided planning runs several searches inside :func:`sgkit.learning.planners.guided_plan`,
which takes a time limit but no budget of ours: it cannot be stopped half-way, so Stop is
disabled while it runs and the time limit ends it.

Everything the buttons do is a plain method (:meth:`PlanExplorer.run`, :meth:`~PlanExplorer.
stop`, :meth:`~PlanExplorer.show_step`), and everything shown is a widget value, so the
explorer works, and is tested, without a browser::

    explorer = PlanExplorer(blocks=4)
    explorer.run(wait=True)
    explorer.slider.value = 1
    explorer.step_text.value        # '<b>step 1 of 8</b>: <code>(unstack b1 b3)</code>'
"""

from __future__ import annotations

import html
import threading
import time

import ipywidgets as w
from matplotlib.figure import Figure

from ..grounding import Task, ground
from ..grounding.task import Operator, State
from ..heuristics import HEURISTICS, make_heuristic
from ..learning.guidance import GUIDANCE
from ..learning.planners import GuidedResult, guided_plan
from ..planner import DEFAULT_HEURISTIC, DEFAULT_SEARCH
from ..search import SEARCHES, TAKES_HEURISTIC, search
from ..search.result import PlanResult
from ..viz.graphs import LABELLED, SceneDrawing, draw_scene_graph, plan_nodes
from .background import STOPPED, StoppableBudget
from .figures import show_figure
from .problems import BLOCKS, HOUSE, Chosen, ProblemPicker
from .towers import towers_text

NO_GUIDANCE = "none"
NEEDS_MODEL = ("gnn", "gat")


class PlanExplorer:
    """A problem, a planner, a Run button, and a slider over the plan's steps.

    Display it in a notebook cell (it shows its ``widget``). The attributes after a run:
    ``chosen`` (the problem), ``task`` (its ground task), ``result`` (the search's
    :class:`PlanResult`), ``steps`` (the plan's operators) and ``states`` (the state before
    the plan and after each step).
    """

    def __init__(self, kind: str = BLOCKS, blocks: int = 5, seed: int = 0,
                 strategy: str = DEFAULT_SEARCH, heuristic: str = DEFAULT_HEURISTIC,
                 time_limit: float = 30.0, heuristics: tuple[str, ...] = ()) -> None:
        self.picker = ProblemPicker(kind, blocks, seed)
        self.heuristics = tuple(heuristics)
        self.h_values: dict[str, list[float]] = {}
        self.strategy = w.Dropdown(options=list(SEARCHES), value=strategy, description="search")
        self.heuristic = w.Dropdown(options=HEURISTICS, value=heuristic, description="heuristic")
        self.guidance = w.Dropdown(options=(NO_GUIDANCE, *GUIDANCE), value=NO_GUIDANCE,
                                   description="guidance")
        self.model_path = w.Text(placeholder="checkpoint (.pt) of a trained model",
                                 description="model")
        self.time_limit = w.BoundedFloatText(value=time_limit, min=0.1, max=3600.0,
                                             description="time limit (s)")
        self.run_button = w.Button(description="Run", button_style="primary", icon="play")
        self.stop_button = w.Button(description="Stop", button_style="danger", icon="stop",
                                    disabled=True)
        self.progress = w.FloatProgress(value=0.0, min=0.0, max=1.0)
        self.status = w.HTML("choose a problem and a planner, then press Run")
        self.slider = w.IntSlider(value=0, min=0, max=0, description="step", disabled=True,
                                  continuous_update=False)
        self.play = w.Play(interval=900, min=0, max=0, disabled=True)
        w.jslink((self.play, "value"), (self.slider, "value"))
        self.step_text = w.HTML()
        self.h_text = w.HTML()
        self.added = w.HTML()
        self.deleted = w.HTML()
        self.towers = w.HTML()
        self.picture = w.Output()
        self.stats = w.HTML()
        self.widget = self._layout()

        self.chosen: Chosen | None = None
        self.task: Task | None = None
        self.result: PlanResult | None = None
        self.steps: list[Operator] = []
        self.states: list[State] = []
        self.drawing: SceneDrawing | None = None
        self.error: Exception | None = None
        self._budget: StoppableBudget | None = None
        self._thread: threading.Thread | None = None

        self.run_button.on_click(lambda _: self.run())
        self.stop_button.on_click(lambda _: self.stop())
        self.slider.observe(lambda change: self.show_step(change["new"]), "value")
        self.strategy.observe(lambda _: self._enable_options(), "value")
        self.guidance.observe(lambda _: self._enable_options(), "value")
        self._enable_options()

    def _layout(self) -> w.VBox:
        settings = w.VBox([w.HBox([self.strategy, self.heuristic]),
                           w.HBox([self.guidance, self.model_path]), self.time_limit])
        controls = w.HBox([self.run_button, self.stop_button, self.progress, self.status])
        step = w.VBox([w.HBox([self.play, self.slider]), self.step_text, self.h_text, self.added,
                       self.deleted, self.towers, self.picture])
        return w.VBox([self.picker.box, settings, controls,
                       w.HBox([step, self.stats], layout=w.Layout(align_items="flex-start"))])

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def _enable_options(self) -> None:
        """Grey out what the chosen planner does not use."""
        self.heuristic.disabled = self.strategy.value not in TAKES_HEURISTIC
        self.model_path.layout.display = None if self.guidance.value in NEEDS_MODEL else "none"

    # --- running ----------------------------------------------------------------------------

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def run(self, wait: bool = False) -> None:
        """Start planning with the current settings in a background thread (what Run does).

        ``wait=True`` returns only when planning has finished, as tests and scripts want.
        """
        if self.running:
            raise RuntimeError("a search is already running: press Stop first")
        guided = self.guidance.value != NO_GUIDANCE
        self._budget = StoppableBudget(self.time_limit.value, on_progress=self._report)
        self.run_button.disabled = True
        self.stop_button.disabled = guided      # guided planning stops at its time limit
        self.progress.value, self.progress.bar_style = 0.0, "info"
        self.status.value = "loading the problem..."
        self.error = None
        settings = {"strategy": self.strategy.value, "heuristic": self.heuristic.value,
                    "guidance": self.guidance.value, "model_path": self.model_path.value}
        self._thread = threading.Thread(target=self._work, args=(self._budget, settings),
                                        daemon=True)
        self._thread.start()
        if wait:
            self.wait()

    def stop(self) -> None:
        """Ask the running search to stop at its next expansion (what Stop does)."""
        if self._budget is not None:
            self._budget.stop()

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the running search; True once it has finished."""
        if self._thread is not None:
            self._thread.join(timeout)
        return not self.running

    def _report(self, expanded: int, elapsed: float) -> None:
        self.progress.value = min(1.0, elapsed / self.time_limit.value)
        self.status.value = f"searching: {expanded:,} states expanded in {elapsed:.1f} s"

    def _work(self, budget: StoppableBudget, settings: dict[str, str]) -> None:
        try:
            chosen = self.picker.load()
            guided = settings["guidance"] != NO_GUIDANCE
            if guided:
                result = self._guided(chosen, budget, settings)
            self.status.value = "grounding..."
            start = time.perf_counter()
            task = ground(chosen.domain, chosen.problem)     # the full task, to replay on
            if guided:
                steps = operators_named(task, result.actions)
            else:
                ground_time = time.perf_counter() - start
                result = self._search(task, budget, settings)
                result.ground_time = ground_time
                steps = [op for op in result.plan if not op.is_goal_test]
            self._show_result(chosen, task, result, steps)
        except Exception as error:                      # shown, not lost in the thread
            self.error = error
            self.status.value = (f"<span style='color:#c0392b'>error: "
                                 f"{html.escape(str(error))}</span>")
            self.progress.bar_style = "danger"
        finally:
            self.run_button.disabled = False
            self.stop_button.disabled = True

    def _search(self, task: Task, budget: StoppableBudget, settings: dict[str, str]) -> PlanResult:
        strategy = settings["strategy"]
        h = make_heuristic(settings["heuristic"], task) if strategy in TAKES_HEURISTIC else None
        self.status.value = f"searching with {strategy}..."
        return search(task, strategy, h, budget)

    def _guided(self, chosen: Chosen, budget: StoppableBudget,
                settings: dict[str, str]) -> PlanResult:
        """PLOI's incremental planner (thesis 3.2) over the chosen scores, in the time left."""
        if settings["guidance"] in NEEDS_MODEL and not settings["model_path"]:
            raise ValueError(f"guidance '{settings['guidance']}' needs a trained model: "
                             "give its checkpoint file in the model box")
        self.status.value = f"planning with {settings['guidance']} guidance..."
        return guided_plan(chosen.domain, chosen.problem, settings["guidance"],
                           settings["model_path"] or None,
                           timeout=max(0.0, budget.deadline - time.perf_counter()),
                           strategy=settings["strategy"], heuristic=settings["heuristic"])

    # --- showing the result ---------------------------------------------------------------

    def _show_result(self, chosen: Chosen, task: Task, result: PlanResult,
                     steps: list[Operator]) -> None:
        self.chosen, self.task, self.result, self.steps = chosen, task, result, steps
        self.states = [task.init]
        for op in steps:
            self.states.append(task.apply(op, self.states[-1]))
        self.h_values = {name: [make_heuristic(name, task)(state) for state in self.states]
                         for name in self.heuristics}
        self.stats.value = stats_table(result)
        if result.solved:
            self.status.value = (f"solved {html.escape(chosen.title)}: a plan of "
                                 f"{result.length} steps")
            self.progress.value, self.progress.bar_style = 1.0, "success"
        else:
            why = "stopped" if result.reason == STOPPED else result.reason
            self.status.value = f"no plan ({why}) after {result.expanded:,} expansions"
            self.progress.bar_style = "warning"
        for control in (self.slider, self.play):
            control.max, control.disabled = len(steps), not steps
        if self.slider.value == 0:
            self.show_step(0)
        else:
            self.slider.value = 0                       # shows step 0 through the observer

    def show_step(self, k: int) -> None:
        """Show the state after the plan's first ``k`` steps (what moving the slider does)."""
        if self.task is None or not 0 <= k < len(self.states):
            return
        state, facts = self.states[k], self.task.describe(self.states[k])
        if k == 0:
            plan = (f"the plan has {len(self.steps)} steps" if self.result.solved
                    else "no plan was found")
            self.step_text.value = f"<b>initial state</b>: {len(state)} facts true; {plan}"
            added = deleted = []
        else:
            self.step_text.value = (f"<b>step {k} of {len(self.steps)}</b>: "
                                    f"<code>{html.escape(self.steps[k - 1].name)}</code>")
            before = self.states[k - 1]
            added = self.task.describe(state - before)
            deleted = self.task.describe(before - state)
        self.added.value = fact_list("added", added)
        self.deleted.value = fact_list("deleted", deleted)
        self.h_text.value = heuristic_table(self.h_values, k) if self.h_values else ""
        if self.chosen.kind == BLOCKS:
            self.towers.value = f"<pre>{html.escape(towers_text(facts))}</pre>"
            self.picture.outputs = ()
        else:
            self.towers.value = ""
            self._draw_scene(k, facts)

    def _draw_scene(self, k: int, facts: list[str]) -> None:
        """The scene graph in state ``k``, the nodes the step's action names ringed.

        A house has hundreds of objects: only its rooms are named, and the figure is wider.
        """
        scene = self.chosen.state_scene(facts)
        touched = plan_nodes([self.steps[k - 1].name], scene) if k > 0 else set()
        house = self.chosen.kind == HOUSE
        figure = Figure(figsize=(16, 5) if house else (12, 4.5))
        self.drawing = draw_scene_graph(scene, highlight=touched, ax=figure.add_subplot(),
                                        labels=("building", "room") if house else LABELLED,
                                        title=f"after step {k}" if k else "initial state")
        show_figure(self.picture, figure)


def operators_named(task: Task, actions: list[str]) -> list[Operator]:
    """The operators of ``task`` with the given names, in order.

    A guided planner plans on a reduced problem, whose ground operators are not the full
    task's; its plan is carried over by name (the planner validated it on the full
    problem, so every step is there).
    """
    by_name = {op.name: op for op in task.operators}
    missing = [name for name in actions if name not in by_name]
    if missing:
        raise ValueError(f"the plan's step {missing[0]} is no operator of the full task")
    return [by_name[name] for name in actions]


def heuristic_table(values: dict[str, list[float]], k: int) -> str:
    """Each heuristic's value in every state along the plan, and the steps the plan still
    takes from there (h* itself where the plan is optimal); state ``k`` in bold."""
    steps = len(next(iter(values.values()))) - 1
    rows = {f"h_{name}": row for name, row in values.items()}
    rows["steps left"] = [float(steps - i) for i in range(steps + 1)]

    def cell(i: int, value: float) -> str:
        text = f"{value:g}"
        return f"<td><b>[{text}]</b></td>" if i == k else f"<td>{text}</td>"
    head = "".join(f"<th>{i}</th>" for i in range(steps + 1))
    body = "".join(f"<tr><th style='text-align:left'>{html.escape(name)}</th>"
                   + "".join(cell(i, v) for i, v in enumerate(row)) + "</tr>"
                   for name, row in rows.items())
    return f"<table><tr><th>state</th>{head}</tr>{body}</table>"


def fact_list(heading: str, facts: list[str]) -> str:
    body = ", ".join(f"<code>{html.escape(f)}</code>" for f in facts) if facts else "none"
    return f"<b>{heading}</b>: {body}"


def stats_table(result: PlanResult) -> str:
    """The search's statistics as an HTML table (a guided run adds what guidance did)."""
    rows = [("outcome", result.reason), ("plan length", result.length),
            ("plan cost", f"{result.cost:g}"), ("expanded", f"{result.expanded:,}"),
            ("generated", f"{result.generated:,}"), ("evaluated", f"{result.evaluated:,}"),
            ("peak frontier", f"{result.peak_frontier:,}"),
            ("grounding", f"{result.ground_time:.3f} s"),
            ("search", f"{result.search_time:.3f} s")]
    if isinstance(result, GuidedResult):
        rows += [("objects kept", f"{result.objects_used} of {result.objects_total}"),
                 ("attempts", result.iterations),
                 ("scoring", f"{result.inference_time:.3f} s")]
    cells = "".join(f"<tr><td>{name}</td><td style='text-align:right'>{value}</td></tr>"
                    for name, value in rows)
    return f"<table><caption><b>search statistics</b></caption>{cells}</table>"
