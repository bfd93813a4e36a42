"""GammaExplorer: PLOI's threshold schedule for a chosen gamma, attempt by attempt.

PLOI's incremental planner (thesis 2.4.2a) keeps the objects scoring at least gamma**k and
lowers the threshold until a plan valid on the full problem turns up. Which gamma is best
depends on how good the scores are: close to 1, the threshold creeps down and the planner
makes many cheap attempts; small, it jumps and keeps more objects at once. The explorer
runs :func:`sgkit.learning.planners.incremental` for the gamma on its slider and lists
every attempt: the threshold, the objects kept, and what came of it (a valid plan, a plan
the full problem rejects, or none), with the total time.

Like the other explorers it is driven by plain methods (:meth:`GammaExplorer.run`) and shows
widget values, so it is tested without a browser.
"""

from __future__ import annotations

import html
import time

import ipywidgets as w

from ..learning.planners import GuidedResult, incremental
from ..pddl import Domain, Problem


class GammaExplorer:
    """A gamma slider over PLOI's incremental planner on one problem and its scores.

    After :meth:`run` (and every move of the slider), ``result`` is the planner's
    :class:`GuidedResult`, its ``attempts`` the rows of the table, and ``seconds`` the time.
    """

    def __init__(self, domain: Domain, problem: Problem, scores: dict[str, float],
                 gamma: float = 0.9, timeout: float = 60.0) -> None:
        self.domain, self.problem, self.scores, self.timeout = domain, problem, scores, timeout
        self.gamma = w.FloatSlider(value=gamma, min=0.05, max=0.95, step=0.05,
                                   description="gamma", continuous_update=False)
        self.summary = w.HTML()
        self.table = w.HTML()
        self.widget = w.VBox([self.gamma, self.summary, self.table])
        self.result: GuidedResult | None = None
        self.seconds = 0.0
        self.gamma.observe(lambda _: self.run(), "value")
        self.run()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def run(self) -> None:
        """Plan with the slider's gamma and show its attempts (what moving the slider does)."""
        start = time.perf_counter()
        self.result = incremental(self.domain, self.problem, self.scores,
                                  gamma=round(self.gamma.value, 2), timeout=self.timeout)
        self.seconds = time.perf_counter() - start
        total = len(self.problem.objects)
        outcome = (f"a plan of {self.result.length} steps" if self.result.solved
                   else f"no plan ({self.result.reason})")
        self.summary.value = (f"<b>gamma {self.gamma.value:.2f}</b>: {outcome} after "
                              f"{len(self.result.attempts)} attempts, {self.seconds:.2f} s")
        rows = "".join(
            f"<tr><td>{k}</td><td>{threshold:.4g}</td><td>{objects} of {total}</td>"
            f"<td>{html.escape(result)}</td></tr>"
            for k, (threshold, objects, result) in enumerate(self.result.attempts, start=1))
        self.table.value = ("<table><tr><th>attempt</th><th>threshold</th>"
                            f"<th>objects kept</th><th>outcome</th></tr>{rows}</table>")
