"""sgkit.bench.experiments: methods side by side, and the thesis's summary columns."""

from __future__ import annotations

import sys

import pytest

from sgkit.bench.planners import Command
from sgkit.bench.runner import PeerResult, solve_with_peer
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.bench import experiments
from sgkit.learning.guidance import knn_scorer, label_scorer
from sgkit.learning.labels import plan_objects
from sgkit.learning.planners import incremental
from sgkit.planner import solve
from sgkit.validate import validate_plan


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


# --- a peer planner as a row, and as PLOI's inner planner ------------------------------------

def printing(plan: list[str], name: str = "printer") -> Command:
    """A fake peer that prints ``plan`` whatever it is asked."""
    return Command(name, "prints a fixed plan",
                   (sys.executable, "-c", f"print({chr(10).join(plan)!r})"))


def test_fast_downward_as_a_row_and_as_ploi_s_planner(problems):
    domain, problem = blocks_domain(), problems[0]
    fd = experiments.peer("fd-classic")
    plain = fd(domain, problem, 60)
    assert isinstance(plain, PeerResult) and plain.solved and plain.actions
    assert validate_plan(domain, problem, plain.actions).valid
    labels = plan_objects(domain, problem)
    guided = experiments.guided(label_scorer(labels), "incremental", solver=fd)(
        domain, problem, 60)
    assert guided.solved and guided.iterations == 1
    assert guided.objects_used == len(labels) < len(problem.objects)
    assert validate_plan(domain, problem, guided.actions).valid      # on the full problem


def test_a_peer_plan_is_validated_before_it_counts(problems):
    domain, problem = blocks_domain(), problems[0]
    plan = solve(domain, problem).actions
    right = solve_with_peer(printing(plan), domain, problem, timeout=30)
    assert right.solved and right.actions == plan
    assert right.cost == validate_plan(domain, problem, plan).cost > 0    # not 0: the validator's
    wrong = solve_with_peer(printing(plan[1:]), domain, problem, timeout=30)
    assert (wrong.solved, wrong.reason) == (False, "invalid")
    # PLOI over a peer whose plans are wrong never accepts one, and says so.
    result = incremental(domain, problem, {}, timeout=30,
                         solver=lambda d, p, t: solve_with_peer(printing(plan[1:]), d, p, t))
    assert not result.solved and result.reason == "invalid"


def test_ploi_over_a_peer_holds_the_peer_s_text_plan(problems):
    domain, problem = blocks_domain(), problems[0]
    plan = solve(domain, problem).actions
    result = incremental(domain, problem, {}, timeout=30,
                         solver=lambda d, p, t: solve_with_peer(printing(plan), d, p, t))
    assert result.solved and isinstance(result.external, PeerResult)
    assert result.plan == [] and result.actions == plan
    assert result.cost == result.external.cost == validate_plan(domain, problem, plan).cost


def test_cpu_time_counts_the_peer_s_process(problems):
    burn = ("import time\nwhile time.process_time() < 0.3: pass\n")
    peer = Command("burner", "burns 0.3 s of CPU", (sys.executable, "-c", burn))
    method = lambda domain, problem, timeout: solve_with_peer(peer, domain, problem, timeout)
    rows = experiments.run({"burner": method}, blocks_domain(), problems[:1], timeout=30,
                           progress=False)
    assert rows.loc[0, "cpu_s"] >= 0.3 and not rows.loc[0, "solved"]
