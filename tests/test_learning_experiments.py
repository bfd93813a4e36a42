"""sgkit.learning.experiments: methods side by side, and the thesis's summary columns."""

from __future__ import annotations

import pytest

from sgkit.domains.blocks import blocks_domain, generate
from sgkit.learning import experiments
from sgkit.learning.guidance import knn_scorer, label_scorer


@pytest.fixture(scope="module")
def problems():
    return [generate(12, 3, seed=seed) for seed in (1, 2)]


def test_rows_and_summary_cover_every_method_and_problem(problems):
    domain = blocks_domain()
    methods = {"plain": experiments.plain(),
               "knn": experiments.guided(knn_scorer()),
               "nothing-kept": experiments.guided(label_scorer([]), "one-shot", threshold=0.5)}
    rows = experiments.run(methods, domain, problems, timeout=30, progress=False)
    assert len(rows) == 6
    assert list(rows["method"][:3]) == ["plain", "knn", "nothing-kept"]   # interleaved
    plain = rows[rows["method"] == "plain"]
    assert plain["solved"].all() and (plain["objects_used"] == 12).all()
    knn = rows[rows["method"] == "knn"]
    assert knn["solved"].all() and (knn["objects_used"] <= 12).all()
    table = experiments.summary(rows)
    assert list(table.index) == ["plain", "knn", "nothing-kept"]
    assert table.loc["plain", "failure rate"] == 0.0
    assert table.loc["plain", "problems"] == 2


def test_unknown_mode_is_refused():
    with pytest.raises(ValueError, match="unknown mode 'greedy'"):
        experiments.guided(knn_scorer(), "greedy")
