"""GNN AG and POLICY (sgkit.learning.actions): action scorers on small Blocks problems.

The models are trained here for a second or two on problems of 5-10 blocks, which is
enough for what is asserted: the AG scores put plan operators well above the others on
problems not trained on, its planner then searches fewer operators than the ground task
has, and a policy trained on one plan replays it. The shipped checkpoints
(``benchmarks/learning_blocks_gat.py --train``) are checked against the experiment's
configs (:mod:`sgkit.bench.blocks_gat`), and the GNN AG one on suite b's test problems.
Nothing is timed.
"""

from __future__ import annotations

from dataclasses import replace

import pytest
import torch
from torch.nn.functional import cross_entropy

from sgkit.bench import blocks_gat
from sgkit.domains.blocks import blocks_domain, generate
from sgkit.grounding import ground
from sgkit.learning import actions
from sgkit.learning.actions import ActionModel, ActionScorer
from sgkit.learning.graphs import disjoint_union, object_graph
from sgkit.learning.suites import blocks_suite
from sgkit.learning.loss import choice_loss
from sgkit.learning.training import TrainConfig, TrainedModel
from sgkit.paths import shipped_model
from sgkit.pddl.model import And, Atom
from sgkit.validate import validate_plan

DOMAIN = blocks_domain()


@pytest.fixture(scope="module")
def grounding() -> tuple[ActionModel, list[actions.Demonstration]]:
    """GNN AG trained on 12 problems of 6-8 blocks; 4 problems of 8-10 held out."""
    train = actions.demonstrate(DOMAIN, [generate(6 + i % 3, 3, seed=i) for i in range(12)])
    held_out = actions.demonstrate(DOMAIN, [generate(8 + i % 3, 4, seed=100 + i)
                                            for i in range(4)])
    config = replace(actions.GROUNDING_CONFIG, epochs=100)
    return actions.train_grounding(train, config, progress=False), held_out


@pytest.fixture(scope="module")
def imitation() -> tuple[ActionModel, actions.Demonstration]:
    """A policy trained on one 8-step plan until its training loss is ~0."""
    demonstration = actions.demonstrate(DOMAIN, [generate(5, 4, seed=1)])
    config = TrainConfig(epochs=200, lr=3e-3, validation_fraction=0.0, patience=200)
    return actions.train_policy(demonstration, config, progress=False), demonstration[0]


def test_rows_and_scores_have_one_entry_per_operator():
    problem = generate(5, 3, seed=0)
    task = ground(DOMAIN, problem)
    graph = object_graph(DOMAIN, problem)
    schemas, arity = actions.action_schemas(DOMAIN)
    assert schemas == ("pick-up", "put-down", "stack", "unstack") and arity == 2
    rows = actions.action_rows(graph, task.operators, schemas, arity)
    assert rows.schema.shape == (len(task.operators),)
    assert rows.arguments.shape == (len(task.operators), 2)
    for op, args in zip(task.operators, rows.arguments.tolist()):
        assert [graph.objects[i] for i in args[:len(op.args)]] == list(op.args)
        assert args[len(op.args):] == [-1] * (2 - len(op.args))    # pick-up: one empty slot
    network = ActionScorer(graph.node_features.shape[1], graph.edge_features.shape[1],
                           len(schemas), arity)
    network.eval()
    logits = network(graph, rows)
    assert logits.shape == (len(task.operators),)
    # Batched with another problem, each problem's logits are what it gets alone.
    other = generate(4, 2, seed=3)
    other_graph, other_task = object_graph(DOMAIN, other), ground(DOMAIN, other)
    other_rows = actions.action_rows(other_graph, other_task.operators, schemas, arity)
    batch = actions._batch([actions._sample(graph, task.operators, [0.0] * len(logits),
                                            schemas, arity),
                            actions._sample(other_graph, other_task.operators,
                                            [0.0] * len(other_task.operators), schemas, arity)])
    together = network(disjoint_union([graph, other_graph]), batch.rows)
    assert torch.allclose(together, torch.cat([logits, network(other_graph, other_rows)]),
                          atol=1e-6)


def test_choice_loss_is_the_cross_entropy_of_each_choice():
    logits = torch.tensor([2.0, -1.0, 0.5, 3.0, 1.0])
    segments = torch.tensor([0, 0, 0, 1, 1])
    targets = torch.tensor([0.0, 0.0, 1.0, 0.0, 1.0])
    expected = (cross_entropy(logits[:3].unsqueeze(0), torch.tensor([2]))
                + cross_entropy(logits[3:].unsqueeze(0), torch.tensor([1]))) / 2
    assert torch.isclose(choice_loss(logits, targets, segments), expected)
    huge = choice_loss(logits * 1000, targets, segments)       # no overflow
    assert torch.isfinite(huge)


def test_state_problem_is_the_problem_started_in_that_state():
    problem = generate(4, 2, seed=0)
    task = ground(DOMAIN, problem)
    assert set(actions.state_problem(DOMAIN, problem, task, task.init).init) == set(problem.init)
    op = next(o for o in task.applicable(task.init))
    after = actions.state_problem(DOMAIN, problem, task, op.apply(task.init))
    block = op.args[0]
    assert Atom("holding", (block,)) in after.init and Atom("handempty") not in after.init
    assert after.goal == problem.goal and after.objects == problem.objects


def test_grounding_scores_plan_operators_above_the_others_on_held_out_problems(grounding):
    model, held_out = grounding
    for demonstration in held_out:
        operators = demonstration.task.operators
        scores = model.operator_scores(DOMAIN, demonstration.problem, operators)
        used = {id(op) for op in demonstration.plan}
        plan = [s for op, s in zip(operators, scores) if id(op) in used]
        others = [s for op, s in zip(operators, scores) if id(op) not in used]
        # Measured: mean plan-operator score minus mean other score 0.47-0.75 on these
        # four problems; 0.3 leaves room for another CPU's rounding.
        assert sum(plan) / len(plan) - sum(others) / len(others) > 0.3


def test_grounding_planner_searches_fewer_operators_and_its_plans_validate(grounding):
    model, held_out = grounding
    for demonstration in held_out:
        problem = demonstration.problem
        result = actions.action_grounding(DOMAIN, problem, model.operator_scores, gamma=0.9)
        assert result.solved and result.reason == "solved"
        assert validate_plan(DOMAIN, problem, result.actions).valid
        assert result.operators_used < result.operators_total == len(demonstration.task.operators)
        assert result.objects_used <= len(problem.objects)
        assert result.iterations == len(result.thresholds) >= 1


def test_grounding_planner_is_complete_in_the_limit():
    """Scores of 0 keep nothing at the first threshold; then every operator is kept."""
    problem = generate(7, 4, seed=5)

    def nothing_matters(domain, problem, operators):
        return [0.0] * len(operators)

    result = actions.action_grounding(DOMAIN, problem, nothing_matters, gamma=0.9)
    assert result.solved and validate_plan(DOMAIN, problem, result.actions).valid
    assert result.thresholds == [0.9, 0.0]
    assert result.operators_used == result.operators_total


def test_policy_replays_the_plan_it_was_trained_on(imitation):
    model, demonstration = imitation
    result = actions.follow_policy(DOMAIN, demonstration.problem, model)
    assert result.solved and result.reason == "solved"
    assert result.actions == demonstration.task.plan_names(list(demonstration.plan))
    assert result.iterations == 1 and result.inference_time > 0


def test_policy_fails_cleanly_when_stuck_or_out_of_steps(imitation):
    model, demonstration = imitation
    cycle = And((Atom("on", ("b0", "b1")), Atom("on", ("b1", "b0"))))    # no state has it
    stuck = actions.follow_policy(DOMAIN, replace(generate(2, 2, seed=0), goal=cycle), model)
    assert not stuck.solved and stuck.reason == "stuck"
    short = actions.follow_policy(DOMAIN, demonstration.problem, model, horizon=1)
    assert not short.solved and short.reason == "horizon" and short.length == 1


def test_default_horizon_is_four_steps_per_goal_fact_and_fifty():
    task = ground(DOMAIN, generate(6, 4, seed=2))
    assert actions.default_horizon(task) == 4 * len(task.goal) + 50


def test_checkpoints_round_trip(tmp_path, grounding, imitation):
    problem = generate(6, 3, seed=9)
    operators = ground(DOMAIN, problem).operators
    for model in (grounding[0], imitation[0]):
        path = tmp_path / f"{model.kind}.pt"
        model.save(path)
        loaded = ActionModel.load(path, DOMAIN)
        assert (loaded.kind, loaded.config, loaded.vocabulary, loaded.schemas) == \
            (model.kind, model.config, model.vocabulary, model.schemas)
        assert loaded.history == model.history
        assert loaded.operator_scores(DOMAIN, problem, operators) == \
            model.operator_scores(DOMAIN, problem, operators)


def test_checkpoints_refuse_another_domain_or_format(tmp_path, grounding, kitchen):
    model = grounding[0]
    path = tmp_path / "ag.pt"
    model.save(path)
    other_domain, _ = kitchen
    with pytest.raises(ValueError, match="does not match the vocabulary") as refused:
        ActionModel.load(path, other_domain)
    assert "\n" not in str(refused.value)
    teleport = replace(DOMAIN.actions[0], name="teleport")
    with pytest.raises(ValueError, match=r"unknown action teleport/1$"):
        ActionModel.load(path, replace(DOMAIN, actions=DOMAIN.actions + (teleport,)))
    with pytest.raises(ValueError, match="not an sgkit action scorer.*object-scorer"):
        ActionModel.load(shipped_model("ploi-blocks-b"))
    with pytest.raises(ValueError, match="not an sgkit checkpoint"):
        TrainedModel.load(path)
    with pytest.raises(ValueError, match="no such checkpoint file"):
        ActionModel.load(tmp_path / "missing.pt")


def shipped_action_model(name: str) -> ActionModel:
    try:
        return ActionModel.load(shipped_model(name), DOMAIN)
    except FileNotFoundError as missing:
        pytest.skip(str(missing))


def test_shipped_action_models_are_the_experiment_s():
    for checkpoint in blocks_gat.ACTION_CHECKPOINTS:
        model = shipped_action_model(checkpoint.name)
        assert (model.kind, model.config) == (checkpoint.kind, checkpoint.config)


def test_shipped_gnn_ag_solves_suite_b_searching_fewer_operators():
    model = shipped_action_model("gnn-ag-blocks-b")
    suite = blocks_suite("b")
    for problem in suite.test:
        result = actions.action_grounding(suite.domain, problem, model.operator_scores,
                                          gamma=0.9, timeout=60.0)
        assert result.solved, problem.name
        assert result.operators_used < result.operators_total, problem.name
