"""ImportanceExplorer: object scores on a problem, a threshold, and what planning on them gives.

PLOI (thesis 2.4.2a, 3.2) plans on the objects a scorer rates important. Whether that pays
depends on one number, the threshold: too high and the reduced problem lacks an object the
plan needs (it has no plan, or one the full problem rejects); too low and little is pruned.
The explorer makes that trade-off tangible: score a problem's objects with a trained model
or a baseline (:mod:`sgkit.learning.guidance`), move the threshold, see which objects are
kept, and plan once on them (:func:`sgkit.learning.planners.one_shot`, thesis 3.2.3's
"1-shot") to see whether the reduced problem is solvable and how long planning took.

The objects kept are the ones :func:`~sgkit.learning.planners.one_shot` keeps: those
scoring at least the threshold, what supports them in a scene graph
(:func:`~sgkit.learning.planners.support_closure`) and the goal's objects
(:meth:`Problem.restrict <sgkit.pddl.Problem.restrict>`). As in the other explorers, the
buttons call plain methods (:meth:`~ImportanceExplorer.score`,
:meth:`~ImportanceExplorer.plan`) and tests read the widgets' values.
"""

from __future__ import annotations

import html
import time

import ipywidgets as w
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..learning.guidance import GUIDANCE, make_scorer
from ..learning.planners import GuidedResult, one_shot, support_closure
from ..viz.graphs import LABELLED, draw_scene_graph
from .figures import show_figure
from .problems import BLOCKS, HOUSE, Chosen, ProblemPicker

NEEDS_MODEL = ("gnn", "gat")
KEPT_COLOUR, DROPPED_COLOUR = "#4e79a7", "#c8c8c8"


class ImportanceExplorer:
    """Scores, a threshold slider, the objects kept, and a plan on them.

    After :meth:`score`: ``chosen`` (the problem), ``scores`` (object -> score) and
    ``inference_time``; :attr:`kept` follows the slider; after :meth:`plan`, ``result``.
    """

    def __init__(self, kind: str = BLOCKS, blocks: int = 12, goal_blocks: int = 4,
                 seed: int = 0, guidance: str = "knn", threshold: float = 0.5,
                 time_limit: float = 30.0) -> None:
        self.picker = ProblemPicker(kind, blocks, seed, goal_blocks)
        self.guidance = w.Dropdown(options=GUIDANCE, value=guidance, description="scores")
        self.model_path = w.Text(placeholder="checkpoint (.pt) of a trained model",
                                 description="model")
        self.score_button = w.Button(description="Score", button_style="primary")
        self.threshold = w.FloatSlider(value=threshold, min=0.0, max=1.0, step=0.01,
                                       description="threshold", continuous_update=False)
        self.time_limit = w.BoundedFloatText(value=time_limit, min=0.1, max=3600.0,
                                             description="time limit (s)")
        self.plan_button = w.Button(description="Plan on the kept objects", disabled=True,
                                    layout=w.Layout(width="auto"))
        self.kept_text = w.HTML()
        self.outcome = w.HTML()
        self.picture = w.Output()
        self.widget = w.VBox([self.picker.box, w.HBox([self.guidance, self.model_path]),
                              self.score_button, self.threshold, self.kept_text,
                              w.HBox([self.plan_button, self.time_limit]), self.outcome,
                              self.picture])
        self.chosen: Chosen | None = None
        self.scores: dict[str, float] = {}
        self.inference_time = 0.0
        self.result: GuidedResult | None = None
        self.figure: Figure | None = None

        self.score_button.on_click(lambda _: self.score())
        self.plan_button.on_click(lambda _: self.plan())
        self.threshold.observe(lambda _: self._show_kept(), "value")
        self.guidance.observe(lambda _: self._guidance_changed(), "value")
        picker = self.picker
        for control in (picker.kind, picker.blocks, picker.goal_blocks, picker.seed,
                        picker.split, picker.task_type, picker.scene, picker.house_split,
                        picker.house_type, picker.house_task, self.model_path):
            control.observe(lambda _: self._forget(), "value")
        self._guidance_changed()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def _guidance_changed(self) -> None:
        self.model_path.layout.display = None if self.guidance.value in NEEDS_MODEL else "none"
        self._forget()

    def _forget(self) -> None:
        """The problem or the scorer changed: the scores shown are no longer its."""
        self.chosen, self.scores, self.result = None, {}, None
        self.plan_button.disabled = True
        self.kept_text.value = "press Score to score the problem's objects"
        self.outcome.value = ""

    # --- scoring and keeping ------------------------------------------------------------------

    def score(self) -> None:
        """Load the problem and score its objects (what Score does)."""
        guidance = self.guidance.value
        if guidance in NEEDS_MODEL and not self.model_path.value:
            self.kept_text.value = (f"<span style='color:#c0392b'>scores '{guidance}' need a "
                                    "trained model: give its checkpoint in the model box</span>")
            return
        scorer = make_scorer(guidance, self.model_path.value or None)
        chosen = self.picker.load()
        start = time.perf_counter()
        scores = scorer(chosen.domain, chosen.problem)
        self.inference_time = time.perf_counter() - start
        self._forget()
        self.chosen, self.scores = chosen, scores
        self.plan_button.disabled = False
        self._show_kept()

    @property
    def kept(self) -> set[str]:
        """The objects a one-shot planner at the slider's threshold keeps."""
        if self.chosen is None:
            return set()
        domain, problem = self.chosen.domain, self.chosen.problem
        above = {o.name for o in problem.objects
                 if self.scores.get(o.name, 0.0) >= self.threshold.value}
        reduced = problem.restrict(support_closure(domain, problem)(above), domain)
        return {o.name for o in reduced.objects}

    def _show_kept(self) -> None:
        if self.chosen is None:
            return
        kept, objects = self.kept, self.chosen.problem.objects
        ranked = sorted(kept, key=lambda name: (-self.scores.get(name, 0.0), name))
        names = ", ".join(f"{html.escape(n)} ({self.scores.get(n, 0.0):.2f})" for n in ranked)
        self.kept_text.value = (f"<b>{len(kept)} of {len(objects)} objects kept</b> at "
                                f"threshold {self.threshold.value:.2f} (scored in "
                                f"{self.inference_time:.3f} s): <small>{names}</small>")
        self.result, self.outcome.value = None, ""
        self.figure = Figure(figsize=(8, 3.5) if self.chosen.kind == BLOCKS else (12, 4.5))
        ax = self.figure.add_subplot()
        if self.chosen.kind == BLOCKS:
            self._draw_bars(ax, kept)
        else:
            self._draw_scene(ax, kept)
        show_figure(self.picture, self.figure)

    def _draw_scene(self, ax: Axes, kept: set[str]) -> None:
        """The problem's scene graph coloured by score, the kept objects ringed."""
        scene = self.chosen.initial_scene()
        labels = ("building", "room") if self.chosen.kind == HOUSE else LABELLED
        draw_scene_graph(scene, scores={n: s for n, s in self.scores.items() if n in scene},
                         highlight=kept & set(scene.nodes()), ax=ax, labels=labels,
                         score_range=(0.0, 1.0), score_label="importance",
                         title=self.chosen.title)

    def _draw_bars(self, ax: Axes, kept: set[str]) -> None:
        """One bar per object, best first, kept ones coloured, the threshold as a line."""
        names = sorted(self.scores, key=lambda name: (-self.scores[name], name))
        ax.bar(names, [self.scores[n] for n in names],
               color=[KEPT_COLOUR if n in kept else DROPPED_COLOUR for n in names])
        ax.axhline(self.threshold.value, color="#d62728", linestyle="--", linewidth=1.0)
        ax.set_ylim(0.0, 1.05)
        ax.set_ylabel("importance")
        ax.tick_params(axis="x", labelrotation=90, labelsize=7)
        ax.set_title(self.chosen.title)

    # --- planning -----------------------------------------------------------------------------

    def plan(self) -> GuidedResult | None:
        """Plan once on the kept objects and report (what the Plan button does)."""
        if self.chosen is None:
            self.outcome.value = "press Score first"
            return None
        chosen = self.chosen
        result = one_shot(chosen.domain, chosen.problem, self.scores, threshold=self.threshold.value,
                          timeout=self.time_limit.value)
        self.result = result
        seconds = result.ground_time + result.search_time
        if result.solved:
            self.outcome.value = (f"<b>solvable</b>: a plan of {result.length} steps on "
                                  f"{result.objects_used} of {result.objects_total} objects, "
                                  f"valid on the full problem; planning took {seconds:.3f} s")
        elif result.invalid_plans:
            self.outcome.value = ("<b>not solved</b>: the reduced problem's plan is not valid "
                                  "on the full problem (an object it needs was dropped)")
        else:
            self.outcome.value = (f"<b>not solved</b> ({result.reason}) on "
                                  f"{result.objects_used} objects after {seconds:.3f} s: "
                                  "lower the threshold")
        return result
