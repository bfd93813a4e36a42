"""Scoring ground actions instead of objects: the GNN AG and POLICY baselines of Table 9.

Thesis 4.2.2 (Table 9) sets PLOI beside the baselines of Silver, Chitnis et al. (2021),
"Planning with learned object importance in large problem instances using graph neural
networks". Two of them learn about *actions* rather than objects, and both are here:

* **GNN AG** (action grounding): a network scores every ground action of the problem, and
  the planner searches the ground task with only the best-scoring actions, lowering the
  threshold when that fails, as PLOI lowers its object threshold. It prunes the search
  space by operators where PLOI prunes it by objects.
* **POLICY** (imitation learning, here behaviour cloning): a network scores the actions
  applicable in a state, and the plan is whatever following its best choice reaches. No
  search at all: one wrong step and nothing repairs it. The thesis's POLICY fails 70% of
  its test problems, "the horizon of the test tasks proves too long" (4.2.2).

Both read PLOI's object graph (:func:`~sgkit.learning.graphs.object_graph`) with PLOI's
encode-process-decode network (:class:`~sgkit.learning.models.PLOIGNN`); only the decoder
changes. An action ``a(o1, ..., ok)`` is decoded from its schema and its arguments'
embeddings in order, padded with zeros to the domain's largest arity ``m``::

    logit(a(o1, ..., ok)) = NN([one-hot(a), v_o1, ..., v_ok, 0, ..., 0])    (k <= m)

The argument order matters (``stack b1 b2`` is not ``stack b2 b1``), which is why the
embeddings are concatenated in their slots rather than summed.

What is learned from: a *demonstration* is a problem with a plan for it by sgkit's planner
(:func:`demonstrate`). GNN AG learns, with the thesis's weighted cross-entropy
(:func:`~sgkit.learning.loss.weighted_bce`), which of all the ground operators of the
problem the plan uses. POLICY learns, in every state the plan passes through, which of the
applicable operators the plan applies there: a softmax over those operators and its
cross-entropy (:func:`~sgkit.learning.loss.choice_loss`). A state is shown to the network as
the problem with that state as its initial state (:func:`state_problem`), so the graph is
the same object graph, read at that moment.

Samples, training and checkpoints are those of object scorers (:mod:`.scorer`: seeded,
Adam, mini-batches of problems, early stopping on held-out problems, a
:class:`~.scorer.TrainConfig`); an action scorer's checkpoint (:meth:`ActionModel.save`)
also stores its kind and the list of action schemas, and refuses a domain whose names or
actions it does not know.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace

import torch
from torch.nn.functional import one_hot

from ..grounding import Task, ground
from ..grounding.task import Operator, State
from ..pddl import Domain, Problem
from ..pddl.model import Atom
from ..planner import DEFAULT_HEURISTIC, GUIDED_SEARCH, solve_task
from ..search.result import Budget
from ..validate import validate_plan
from .graphs import ObjectGraph, Vocabulary, object_graph
from .loss import choice_loss, weighted_bce
from .models import PLOIGNN, mlp
from .names import ACTION_GUIDANCE
from .planners import GuidedResult, threshold_sets, until_accepted
from .scorer import Sample, ScorerModel, TrainConfig, joined, learn, vocabulary_for
from .threads import one_torch_thread

GROUNDING, POLICY = "grounding", "policy"
KINDS = (GROUNDING, POLICY)
ACTION_FORMAT = "sgkit-action-scorer-1"
#: GNN AG's config: a plan uses about 1 in 40 of the ground operators of a Blocks problem
#: of suite b's training split, so the positives get most of the weight, lambda = 0.95
#: (PLOI's 0.7 suits its 3 positive objects in 10).
GROUNDING_CONFIG = TrainConfig(positive_weight=0.95)


def action_schemas(domain: Domain) -> tuple[tuple[str, ...], int]:
    """The domain's action names, sorted (the one-hot's layout), and its largest arity."""
    return (tuple(sorted(a.name for a in domain.actions)),
            max((len(a.parameters) for a in domain.actions), default=0))


# --- The network ----------------------------------------------------------------------------

@dataclass
class ActionRows:
    """Ground actions as the decoder reads them: row ``i`` is one action.

    ``schema[i]`` indexes the schema list; ``arguments[i, j]`` is the graph node of the
    action's ``j``-th argument, or -1 in a slot past its arity.
    """

    schema: torch.Tensor         # [A] long
    arguments: torch.Tensor      # [A, arity] long

    def shifted(self, offset: int) -> "ActionRows":
        """The same rows with their node indices moved by ``offset`` (batches, see
        :func:`~sgkit.learning.graphs.disjoint_union`); empty slots stay -1."""
        moved = torch.where(self.arguments >= 0, self.arguments + offset, self.arguments)
        return ActionRows(self.schema, moved)


def action_rows(graph: ObjectGraph, operators: Sequence[Operator],
                schemas: Sequence[str], arity: int) -> ActionRows:
    """``operators`` as rows over ``graph``'s nodes (their arguments are its objects)."""
    node = {name: i for i, name in enumerate(graph.objects)}
    slot = {name: i for i, name in enumerate(schemas)}
    arguments = [[node[a] for a in op.args] + [-1] * (arity - len(op.args)) for op in operators]
    return ActionRows(torch.tensor([slot[op.action] for op in operators], dtype=torch.long),
                      torch.tensor(arguments, dtype=torch.long).reshape(len(operators), arity))


class ActionScorer(PLOIGNN):
    """PLOI's graph network with its decoder swapped: one logit per ground action.

    The encoders and the message-passing core are PLOI's (:meth:`PLOIGNN.embed`); the
    decoder reads ``[one-hot of the schema, argument embeddings in order, zero padding]``
    (the module docstring's formula) instead of one node's embedding.
    """

    def __init__(self, node_features: int, edge_features: int, schemas: int, arity: int,
                 hidden: int = 32, steps: int = 3) -> None:
        super().__init__(node_features, edge_features, hidden, steps)
        self.schemas, self.arity = schemas, arity
        self.decode = mlp(schemas + arity * hidden, hidden, 1, last_relu=False)

    def forward(self, graph: ObjectGraph, rows: ActionRows) -> torch.Tensor:
        v = self.embed(graph)
        table = torch.cat([v, v.new_zeros(1, v.shape[1])])      # row N: an empty slot
        arguments = torch.where(rows.arguments >= 0, rows.arguments, graph.num_nodes)
        slots = table[arguments].flatten(1)                     # [A, arity * hidden]
        schema = one_hot(rows.schema, self.schemas).to(v.dtype)
        return self.decode(torch.cat([schema, slots], dim=1)).squeeze(1)


# --- States and demonstrations --------------------------------------------------------------

def state_problem(domain: Domain, problem: Problem, task: Task, state: State) -> Problem:
    """``problem`` as if it started in ``state`` of its ground task: what the policy sees.

    The ground task keeps only the facts that can change (grounding folds static ones
    away), so the problem's static init facts are kept, and the state's facts join them;
    a fact of no domain predicate (a compiled ``(goal-reached)``) is left out.
    """
    predicates = {p.name for p in domain.predicates}
    static = [atom for atom in problem.init if str(atom) not in task.fact_index]
    words = (task.facts[fact].strip("()").split() for fact in sorted(state))
    fluent = [Atom(w[0], tuple(w[1:])) for w in words if w[0] in predicates]
    return replace(problem, init=tuple(static + fluent))


@dataclass(frozen=True)
class Demonstration:
    """A problem, its ground task and a plan for it (operators of that task)."""

    domain: Domain
    problem: Problem
    task: Task
    plan: tuple[Operator, ...]

    def steps(self) -> list[tuple[State, Operator]]:
        """``(state, operator applied in it)`` along the plan; compiled goal tests left out."""
        state, steps = self.task.init, []
        for op in self.plan:
            if not op.is_goal_test:
                steps.append((state, op))
            state = self.task.apply(op, state)
        return steps


def demonstrate(domain: Domain, problems: Iterable[Problem],
                timeout: float | None = 10.0) -> list[Demonstration]:
    """Each problem with sgkit's plan for it (default search and heuristic, ``timeout``
    seconds a problem); a problem left unsolved raises a ValueError naming it."""
    demonstrations = []
    for problem in problems:
        task = ground(domain, problem)
        found = solve_task(task, timeout=timeout)
        if not found.solved:
            raise ValueError(f"problem '{problem.name}' is not solved by the planner in "
                             f"{timeout} s ({found.reason})")
        demonstrations.append(Demonstration(domain, problem, task, tuple(found.plan)))
    return demonstrations


# --- The trained model ----------------------------------------------------------------------

@dataclass
class ActionModel(ScorerModel):
    """An action scorer: a network with its kind, config, vocabulary and action schemas."""

    FORMAT = ACTION_FORMAT
    KIND = "action scorer"

    network: ActionScorer
    kind: str = field(kw_only=True)                 # GROUNDING (GNN AG) or POLICY
    schemas: tuple[str, ...] = field(kw_only=True)

    def check(self, domain: Domain) -> None:
        """Raise ValueError when ``domain`` has a type, predicate or action this model lacks."""
        super().check(domain)
        unknown = [f"{a.name}/{len(a.parameters)}" for a in domain.actions
                   if a.name not in self.schemas or len(a.parameters) > self.network.arity]
        if unknown:
            raise ValueError(f"domain '{domain.name}' does not match the actions the model was "
                             f"trained on (domain '{self.vocabulary.domain}'): unknown action "
                             f"{', '.join(unknown)}")

    def logits(self, graph: ObjectGraph, operators: Sequence[Operator]) -> torch.Tensor:
        """One logit per operator (none may be a compiled goal test)."""
        rows = action_rows(graph, operators, self.schemas, self.network.arity)
        self.network.eval()
        with torch.no_grad(), one_torch_thread():
            return self.network(graph, rows)

    def operator_scores(self, domain: Domain, problem: Problem,
                        operators: Sequence[Operator]) -> list[float]:
        """Each operator's predicted probability of being in a plan (GNN AG's scores)."""
        self.check(domain)
        return torch.sigmoid(self.logits(self.graph(domain, problem), operators)).tolist()

    def _header(self) -> dict:
        return {"kind": self.kind}

    def _layout(self) -> dict:
        return {"schemas": list(self.schemas), "arity": self.network.arity}

    @classmethod
    def _restore(cls, data: dict, config: TrainConfig, vocabulary: Vocabulary
                 ) -> "ActionModel":
        schemas, kind = tuple(data["schemas"]), str(data["kind"])
        if kind not in KINDS:
            raise ValueError(f"unknown kind '{kind}'")
        return cls(config, vocabulary, _network(config, vocabulary, schemas, int(data["arity"])),
                   list(data.get("history", [])), kind=kind, schemas=schemas)


def _network(config: TrainConfig, vocabulary: Vocabulary, schemas: Sequence[str],
             arity: int) -> ActionScorer:
    if config.model != "gnn":
        raise ValueError(f"action scorers are built on PLOI's network: model 'gnn', "
                         f"not '{config.model}'")
    return ActionScorer(len(vocabulary.node_feature_names(config.spatial)),
                        len(vocabulary.edge_feature_names(config.spatial)), len(schemas),
                        arity, config.hidden, config.steps)


# --- Training -------------------------------------------------------------------------------

@dataclass
class _Sample(Sample):
    """One graph with rows to score and a 0/1 target per row (a batch: many of each)."""

    rows: ActionRows
    segments: torch.Tensor       # which sample of a batch each row comes from


def _sample(graph: ObjectGraph, operators: list[Operator], targets: list[float],
            schemas: Sequence[str], arity: int) -> _Sample:
    return _Sample(graph, torch.tensor(targets), action_rows(graph, operators, schemas, arity),
                   torch.zeros(len(operators), dtype=torch.long))


def _batch(samples: list[_Sample]) -> _Sample:
    offsets = [0]
    for sample in samples[:-1]:
        offsets.append(offsets[-1] + sample.graph.num_nodes)
    rows = [s.rows.shifted(offset) for s, offset in zip(samples, offsets)]
    return _Sample(*joined(samples), ActionRows(torch.cat([r.schema for r in rows]),
                                                torch.cat([r.arguments for r in rows])),
                   torch.cat([torch.full_like(s.segments, i) for i, s in enumerate(samples)]))


def grounding_samples(demo: Demonstration, vocabulary: Vocabulary,
                      schemas: Sequence[str], arity: int, spatial: bool) -> list[_Sample]:
    """GNN AG's one sample of a problem: every ground operator, positive if the plan uses it."""
    used = {id(op) for op in demo.plan}
    operators = [op for op in demo.task.operators if not op.is_goal_test]
    graph = object_graph(demo.domain, demo.problem, spatial, vocabulary)
    return [_sample(graph, operators, [float(id(op) in used) for op in operators],
                    schemas, arity)]


def policy_samples(demo: Demonstration, vocabulary: Vocabulary,
                   schemas: Sequence[str], arity: int, spatial: bool) -> list[_Sample]:
    """POLICY's samples of a problem: one per plan step, the operators applicable in that
    state, the plan's one positive."""
    samples = []
    for state, chosen in demo.steps():
        operators = [op for op in demo.task.applicable(state) if not op.is_goal_test]
        graph = object_graph(demo.domain, state_problem(demo.domain, demo.problem, demo.task,
                                                        state), spatial, vocabulary)
        samples.append(_sample(graph, operators, [float(op is chosen) for op in operators],
                               schemas, arity))
    return samples


def train_grounding(demonstrations: Sequence[Demonstration],
                    config: TrainConfig = GROUNDING_CONFIG, progress: bool = True) -> ActionModel:
    """GNN AG: learn which ground operators the demonstrations' plans use."""
    return _train(GROUNDING, demonstrations, config, progress)


def train_policy(demonstrations: Sequence[Demonstration], config: TrainConfig = TrainConfig(),
                 progress: bool = True) -> ActionModel:
    """POLICY: learn the demonstrations' choice of action in every state of their plans."""
    return _train(POLICY, demonstrations, config, progress)


def _train(kind: str, demonstrations: Sequence[Demonstration], config: TrainConfig,
           progress: bool) -> ActionModel:
    """:func:`~.scorer.learn` over groups of samples, one group per problem, so that a
    problem's states are all in training or all held out."""
    if not demonstrations:
        raise ValueError("training an action scorer needs at least one demonstration")
    domain = demonstrations[0].domain
    vocabulary = vocabulary_for(domain, (d.problem for d in demonstrations))
    schemas, arity = action_schemas(domain)
    make = grounding_samples if kind == GROUNDING else policy_samples
    groups = [group for d in demonstrations
              if (group := make(d, vocabulary, schemas, arity, config.spatial))]
    if not groups:
        raise ValueError("the demonstrations have no plan steps to learn from")
    network, history = learn(lambda: _network(config, vocabulary, schemas, arity), groups,
                             lambda chosen: _batch([s for group in chosen for s in group]),
                             lambda net, batch: _loss(kind, net, batch, config), config,
                             f"training {kind}", progress)
    return ActionModel(config, vocabulary, network, history, kind=kind, schemas=schemas)


def _loss(kind: str, network: ActionScorer, batch: _Sample, config: TrainConfig) -> torch.Tensor:
    logits = network(batch.graph, batch.rows)
    if kind == GROUNDING:
        return weighted_bce(logits, batch.targets, config.positive_weight)
    return choice_loss(logits, batch.targets, batch.segments)


# --- Planning with action scores ------------------------------------------------------------

@dataclass
class ActionResult(GuidedResult):
    """A :class:`~.planners.GuidedResult` that also counts operators: those searched in
    the last attempt (``operators_used``) out of the ground task's (``operators_total``)."""

    operators_used: int = 0
    operators_total: int = 0


#: ``(domain, problem, operators) -> one score per operator``: :meth:`ActionModel.operator_scores`.
OperatorScorer = Callable[[Domain, Problem, Sequence[Operator]], list[float]]


def action_grounding(domain: Domain, problem: Problem, scorer: OperatorScorer,
                     gamma: float = 0.9, timeout: float | None = None,
                     strategy: str = GUIDED_SEARCH,
                     heuristic: str = DEFAULT_HEURISTIC) -> ActionResult:
    """GNN AG's planner: search the ground task with the operators scoring at least
    ``gamma ** k``, k = 1, 2, ..., until a plan is found or ``timeout`` seconds (grounding,
    scoring and every search together) run out.

    The problem is grounded and scored once. Thresholds that would add no operator are
    skipped (:func:`~.planners.threshold_sets`, over operator names), and once the
    threshold is below every score the task is searched whole, so the planner is complete
    in the limit, as PLOI's is. Compiled goal tests are always kept. A plan is made of the
    full task's operators, so it holds on the full problem; it is validated there anyway,
    as every guided plan is.
    """
    budget = Budget(timeout)
    task = ground(domain, problem)
    result = ActionResult(False, reason="failed", objects_total=len(problem.objects),
                          operators_total=len(task.operators),
                          ground_time=time.perf_counter() - budget.start)
    scored = [op for op in task.operators if not op.is_goal_test]
    tests = [op for op in task.operators if op.is_goal_test]
    scoring = time.perf_counter()
    scores = dict(zip((op.name for op in scored), scorer(domain, problem, scored)))
    result.inference_time = time.perf_counter() - scoring

    def attempt(names: set[str], threshold: float) -> bool:
        """Search the task with the operators named ``names``; True if the plan holds."""
        kept = [op for op in scored if op.name in names] + tests
        found = solve_task(replace(task, operators=kept, statistics={}), strategy, heuristic,
                           timeout=budget.remaining())
        result.add_attempt(found, threshold)
        result.operators_used = len(kept)
        result.kept = frozenset(a for op in kept for a in op.args)   # objects: the kept
        result.objects_used = len(result.kept)                       # operators' arguments
        return result.accept(found, domain, problem, complete=len(kept) == len(task.operators))

    until_accepted(threshold_sets(scores, gamma, scores), attempt, budget, result)
    result.total_time = time.perf_counter() - budget.start
    return result


def default_horizon(task: Task) -> int:
    """POLICY's step limit: four actions per goal fact and 50 more.

    In Blocks each goal fact ``(on x y)`` takes an unstack or pick-up and a stack, and
    about as many again to clear what lies on ``x`` or ``y``; the 50 spare steps leave
    room for a policy that wanders a little but is heading for the goal.
    """
    return 4 * len(task.goal) + 50


def follow_policy(domain: Domain, problem: Problem, model: ActionModel,
                  horizon: int | None = None, timeout: float | None = None) -> ActionResult:
    """POLICY's execution: from the initial state, apply the applicable operator of highest
    score whose successor is a state not seen before, until the goal holds.

    It fails with ``reason`` "stuck" when every applicable operator leads back to a state
    seen before, "horizon" after ``horizon`` steps (:func:`default_horizon` if None) and
    "timeout" after ``timeout`` seconds. No search: a failure is final. A compiled goal
    test is applied as soon as it applies. The plan is validated on the problem.
    """
    start = time.perf_counter()
    deadline = None if timeout is None else start + timeout
    model.check(domain)
    task = ground(domain, problem)
    limit = default_horizon(task) if horizon is None else horizon
    result = ActionResult(False, reason="stuck", objects_total=len(problem.objects),
                          objects_used=len(problem.objects), iterations=1,
                          operators_total=len(task.operators),
                          ground_time=time.perf_counter() - start)
    state, seen, plan = task.init, {task.init}, []
    rolling = time.perf_counter()
    while not task.is_goal(state):
        if len(plan) >= limit or (deadline is not None and time.perf_counter() >= deadline):
            result.reason = "horizon" if len(plan) >= limit else "timeout"
            break
        fresh = [(op, after) for op, after in task.successors(state) if after not in seen]
        tests = [(op, after) for op, after in fresh if op.is_goal_test]
        if tests:
            choice = tests[0]
        elif fresh:
            choice = fresh[_best(model, domain, problem, task, state, fresh, result)]
        else:
            break                                                # stuck
        plan.append(choice[0])
        state = choice[1]
        seen.add(state)
        result.expanded += 1
    result.search_time = time.perf_counter() - rolling - result.inference_time
    result.plan = plan
    if task.is_goal(state):
        valid = validate_plan(domain, problem, result.actions).valid
        result.solved, result.reason = valid, "solved" if valid else "invalid"
    result.total_time = time.perf_counter() - start
    return result


def _best(model: ActionModel, domain: Domain, problem: Problem, task: Task, state: State,
          options: list[tuple[Operator, State]], result: ActionResult) -> int:
    """The index of the best-scoring option in ``state`` (the first of equals); its time
    counts as inference."""
    start = time.perf_counter()
    graph = model.graph(domain, state_problem(domain, problem, task, state))
    logits = model.logits(graph, [op for op, _ in options])
    result.inference_time += time.perf_counter() - start
    return int(torch.argmax(logits))


def action_plan(domain: Domain, problem: Problem, guidance: str, model_path: str | None,
                gamma: float = 0.9, timeout: float | None = None,
                strategy: str = GUIDED_SEARCH,
                heuristic: str = DEFAULT_HEURISTIC) -> ActionResult:
    """``sgkit plan --guidance ag|policy --model CKPT``: the checkpoint's baseline on a problem.

    ``ag`` runs :func:`action_grounding` (``gamma`` its decay), ``policy``
    :func:`follow_policy`; the checkpoint must be of that kind, else a one-line ValueError.
    """
    kinds = dict(zip(ACTION_GUIDANCE, (GROUNDING, POLICY)))
    if guidance not in kinds:
        raise ValueError(f"unknown action guidance '{guidance}': choose one of "
                         f"{', '.join(kinds)}")
    if model_path is None:
        raise ValueError(f"guidance '{guidance}' needs a trained model (--model CKPT)")
    model = ActionModel.load(model_path, domain)
    if model.kind != kinds[guidance]:
        raise ValueError(f"{model_path}: a '{model.kind}' checkpoint, not the "
                         f"'{kinds[guidance]}' one guidance '{guidance}' needs")
    if guidance == "ag":
        return action_grounding(domain, problem, model.operator_scores, gamma, timeout,
                                strategy, heuristic)
    return follow_policy(domain, problem, model, timeout=timeout)
