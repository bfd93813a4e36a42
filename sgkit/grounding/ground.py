"""Grounding: from a lifted domain and problem to a :class:`~sgkit.grounding.task.Task`.

Naively, grounding tries every assignment of objects to every action's parameters: with 150
blocks, ``stack ?x ?y`` alone has 22,500, most of them never applicable in any reachable
state. Like Fast Downward's translator, sgkit grounds only what *relaxed reachability*
allows: starting from the initial facts, an action instance is built only once all its
positive preconditions are reachable facts, and its add effects become reachable in turn
(delete effects are ignored, so this over-approximates what search can reach and never
loses a plan). Predicates no action changes are *static*: they are checked while grounding
and then folded away, so operators only mention facts that can change.

The exploration is a join, as in a Datalog engine: when a fact is reached, each action
precondition it can match is unified with it and the remaining preconditions are looked up
in hash indexes of the facts reached so far (semi-naive evaluation: every instance is found
when its last precondition arrives, never by re-scanning).

Derived predicates take part in the same exploration: each rule is joined like an action
whose one effect is its head, and its reachable instances become the task's axioms
(:mod:`sgkit.grounding.axioms`, which also replaces big quantified or disjunctive
conditions by fresh derived predicates so no normal form is multiplied out). Grounding
checks its ``deadline`` as it goes and stops with :class:`~sgkit.errors.GroundingLimit`.
"""

from __future__ import annotations

import gc
import time
from contextlib import contextmanager
from collections import deque
from collections.abc import Iterator
from operator import itemgetter
from dataclasses import dataclass
from math import inf
from typing import Callable

from ..errors import GroundingLimit, PDDLError
from ..pddl.model import TRUE, Action, Atom, Domain, Increase, Literal, Problem, TypedName
from ..pddl.parser import undeclared_constants
from .axioms import ConditionCompiler, layers, negated_conditions
from ..pddl.walk import substitute
from .normalize import (Conjunction, FlatEffect, ObjectsByType, bindings, disjunctive_normal_form,
                        flatten_effect)
from .task import Axiom, ConditionalEffect, Operator, Task

Fact = tuple[str, tuple[str, ...]]      # (predicate, arguments), e.g. ("on", ("a", "b"))
GOAL_REACHED = ("goal-reached", ())


def _type_predicate(types: tuple[str, ...]) -> str:
    return "type:" + "|".join(types)


def _fact_name(fact: Fact) -> str:
    return "(" + " ".join((fact[0],) + fact[1]) + ")"


@dataclass
class _Rule:
    """One conjunctive variant of one action, ready to be joined."""

    action_name: str
    action_parameters: tuple[str, ...]
    variables: tuple[str, ...]                    # action parameters + existential ones
    positive: list[Fact]                          # including type and static atoms
    negative: list[Fact]
    equalities: list[tuple[str, str, bool]]
    effects: list[FlatEffect]
    costs: list[Increase]
    types: dict[str, set[str]]                    # type check of variables bound by atoms
    # What the operator keeps, as (predicate, binding -> arguments) templates:
    fluent_positive: list[tuple[str, Callable]]  # preconditions
    fluent_negative: list[tuple[str, Callable]]
    plain_add: list[tuple[str, Callable]]        # unconditional effects without forall
    plain_delete: list[tuple[str, Callable]]
    quantified_or_conditional: list[FlatEffect]   # the other effects
    is_axiom: bool = False                        # a derived-predicate rule, not an action


class Grounder:
    """Grounds one problem; keeps the intermediate tables a notebook may want to show."""

    def __init__(self, domain: Domain, problem: Problem, deadline: float | None = None) -> None:
        self.domain, self.problem = domain, problem
        self.deadline = deadline           # a time.perf_counter() value, or None
        missing = undeclared_constants(domain) - {o.name for o in problem.objects}
        if missing:
            raise PDDLError(f"the domain's actions name {', '.join(sorted(missing))}, which "
                            "the problem does not declare as objects", problem.source)
        supertypes = domain.supertypes()
        self.objects_by_type: ObjectsByType = {}
        for obj in domain.constants + problem.objects:
            for declared in obj.types:
                for t in supertypes.get(declared, (declared, "object")):
                    members = self.objects_by_type.setdefault(t, [])
                    if obj.name not in members:
                        members.append(obj.name)
        changed = {fe.literal.atom.predicate for a in domain.actions
                   for fe in flatten_effect(a.effect)[0]} | domain.derived_predicates
        self.static = {p.name for p in domain.predicates if p.name not in changed}
        self.init: set[Fact] = {(a.predicate, a.args) for a in problem.init}
        self.costs = {(f.predicate, f.args): v for f, v in problem.numeric_init}
        self.uses_costs = problem.metric is not None
        self.compiler = ConditionCompiler(self.objects_by_type)
        self.goal = self.compiler.condition(problem.goal, {}, expand_exists=True)
        self.rules = [rule for action in domain.actions for rule in self._rules(action)]
        # The derived rules last: compiling the actions above may have made fresh ones.
        for derived in self.compiler.compile_rules(domain.derived):
            head = Literal(derived.head)
            self.rules += self._rules(Action(derived.name, derived.parameters, derived.body,
                                             head), axiom=True)
        self.derived = domain.derived_predicates | set(self.compiler.names)
        self._static_facts: dict[str, list[tuple[str, ...]]] = {}
        for predicate, args in sorted(self.init):
            if predicate in self.static:
                self._static_facts.setdefault(predicate, []).append(args)
        self._fan_outs: dict[tuple[str, tuple[int, ...]], float] = {}   # _static_fan_out's
        self.layer = layers([(rule.action_name,
                              {p for p, _ in rule.positive if p in self.derived},
                              {p for p, _ in rule.negative if p in self.derived})
                             for rule in self.rules if rule.is_axiom])

    def check_time(self) -> None:
        """Stop grounding once the deadline has passed."""
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise GroundingLimit("timeout while grounding")

    # --- preparing the join ------------------------------------------------------------

    def _rules(self, action: Action, axiom: bool = False) -> list[_Rule]:
        """One rule per disjunct of the (compiled) precondition."""
        scope = {p.name: p for p in action.parameters}
        literals, costs = flatten_effect(action.effect)
        literals = [FlatEffect(e.variables, self.compiler.condition(
                        e.condition, {**scope, **{v.name: v for v in e.variables}}, True),
                        e.literal) if e.condition != TRUE else e for e in literals]
        precondition = self.compiler.condition(action.precondition, scope, False)
        rules = []
        for conjunction in disjunctive_normal_form(precondition, self.objects_by_type):
            rules.append(self._rule(action, conjunction, literals, costs))
            rules[-1].is_axiom = axiom
        return rules

    def _rule(self, action, conjunction: Conjunction, effects, costs) -> _Rule:
        parameters: tuple[TypedName, ...] = action.parameters + conjunction.parameters
        positive: list[Fact] = []
        negative, equalities = [], []
        for atom, is_positive in conjunction.literals:
            if atom.predicate == "=":
                equalities.append((atom.args[0], atom.args[1], is_positive))
            elif is_positive:
                positive.append((atom.predicate, atom.args))
            else:
                negative.append((atom.predicate, atom.args))
        # A variable no precondition binds is enumerated over its type by a type atom;
        # the others are only checked against their type once bound.
        bound = {a for _, args in positive for a in args}
        types = {p.name: {o for t in p.types for o in self.objects_by_type.get(t, [])}
                 for p in parameters if p.name in bound}
        positive += [(_type_predicate(p.types), (p.name,)) for p in parameters if p.name not in bound]
        fluent = [(p, _instantiator(t)) for p, t in positive
                  if p not in self.static and not p.startswith("type:")]
        return _Rule(action.name, tuple(p.name for p in action.parameters),
                     tuple(p.name for p in parameters), positive, negative, equalities,
                     effects, costs, types, fluent,
                     [(p, _instantiator(t)) for p, t in negative if p not in self.static],
                     *self._split_effects(effects))

    @staticmethod
    def _split_effects(effects: list[FlatEffect]):
        plain = [e for e in effects if not e.variables and e.condition == TRUE]
        return ([(e.literal.atom.predicate, _instantiator(e.literal.atom.args))
                 for e in plain if not e.literal.negated],
                [(e.literal.atom.predicate, _instantiator(e.literal.atom.args))
                 for e in plain if e.literal.negated],
                [e for e in effects if e not in plain])

    def _join_order(self, rule: _Rule, first: int, selective: bool = True
                    ) -> list[tuple[int, tuple[int, ...]]]:
        """After matching literal ``first``, the order to look up the others in.

        Greedy: next, the literal with the most arguments already bound (best: all, a mere
        membership test); among those, a *static* literal with a bound argument before the
        rest, the one matching the fewest facts first (``selective``), and then the longer
        literal, then the one written first. Each entry is (literal index, positions bound
        at that point).

        Why static first: a static predicate's facts are all known before exploring, so
        its fan-out is known (:meth:`_static_fan_out`), and it is usually small, where a
        fluent's relaxed facts are many. On a Taskography problem, gotoroom's join looked
        up the fluent ``(inplace ?a ?pstart)`` (every place the robot can reach) before the
        static ``(placeinroom ?pstart ?r)`` (a room's few places): 72,325 facts tried to
        find 448 instances. Without ``selective`` this is the *written* order, whose
        nesting fixes the order instances are found in (see :meth:`explore`).
        """
        variables = [{a for a in args if a.startswith("?")} for _, args in rule.positive]
        bound = set(variables[first])
        remaining = [i for i in range(len(rule.positive)) if i != first]
        order = []

        def bound_positions(i: int) -> tuple[int, ...]:
            return tuple(k for k, a in enumerate(rule.positive[i][1])
                         if a not in variables[i] or a in bound)

        def score(i: int) -> tuple[int, float, int]:
            predicate, args = rule.positive[i]
            free = sum(1 for a in args if a in variables[i] and a not in bound)
            fan_out = inf
            if selective and predicate in self.static and free < len(args):
                fan_out = self._static_fan_out(predicate, bound_positions(i))
            return (free, fan_out, -len(args))

        while remaining:
            best = min(remaining, key=score)
            remaining.remove(best)
            order.append((best, bound_positions(best)))
            bound |= variables[best]
        return order

    def _static_fan_out(self, predicate: str, positions: tuple[int, ...]) -> float:
        """The initial facts of static ``predicate`` per distinct value at ``positions``."""
        key = (predicate, positions)
        if key not in self._fan_outs:
            facts = self._static_facts.get(predicate, [])
            keys = {tuple(args[k] for k in positions) for args in facts}
            self._fan_outs[key] = len(facts) / len(keys) if keys else 0.0
        return self._fan_outs[key]

    def _typed(self, type_predicate: str) -> list[str]:
        """The objects a type atom ``type:t1|t2`` enumerates, sorted."""
        types = type_predicate[len("type:"):].split("|")
        return sorted({o for t in types for o in self.objects_by_type.get(t, [])})

    # --- relaxed exploration -------------------------------------------------------------

    def explore(self) -> tuple[set[Fact], list[tuple[_Rule, dict[str, str]]]]:
        """All relaxed-reachable facts and action instances."""
        plans = {}                 # (rule index, first literal) -> join order
        written = {}               # ... -> the written order's literals, if plans differ
        triggers: dict[str, list[tuple[int, int]]] = {}
        needed_indexes: dict[str, set[tuple[int, ...]]] = {}
        for r, rule in enumerate(self.rules):
            for i, (predicate, _) in enumerate(rule.positive):
                plans[r, i] = self._join_order(rule, i)
                plain = [j for j, _ in self._join_order(rule, i, selective=False)]
                if plain != [j for j, _ in plans[r, i]]:
                    written[r, i] = [i] + plain
                triggers.setdefault(predicate, []).append((r, i))
                for j, positions in plans[r, i]:
                    needed_indexes.setdefault(rule.positive[j][0], set()).add(positions)
        index: dict[tuple[str, tuple[int, ...]], dict[tuple[str, ...], list[tuple[str, ...]]]] = {
            (p, pos): {} for p, all_pos in needed_indexes.items() for pos in all_pos}
        index_by_predicate = {p: [(pos, index[p, pos]) for pos in all_pos]
                              for p, all_pos in needed_indexes.items()}

        queue: deque[Fact] = deque(sorted(self.init))   # sorted: the same order every run
        for t in sorted({p for rule in self.rules for p, _ in rule.positive
                         if p.startswith("type:")}):
            queue.extend((t, (o,)) for o in self._typed(t))
        reached: set[Fact] = set(queue)
        # The arrival number of each fact a re-sorted join reads (see _arrival_order): only
        # those, since a dict of every fact costs more memory than the set of them.
        sorted_by = {self.rules[r].positive[j][0] for (r, _), literals in written.items()
                     for j in literals}
        arrival: dict[Fact, int] = {fact: k for k, fact in enumerate(queue)
                                    if fact[0] in sorted_by}

        def reach(fact: Fact) -> None:
            """A new fact: queued, and numbered if a re-sorted join reads it."""
            if fact[0] in sorted_by:
                arrival[fact] = len(reached)
            reached.add(fact)
            queue.append(fact)

        found: set[tuple[int, tuple[str, ...]]] = set()
        instances: list[tuple[_Rule, dict[str, str]]] = []
        for r, rule in enumerate(self.rules):
            # No positive literal to trigger it (no parameters, no positive precondition):
            # the rule's one instance is applicable from the start, if at all.
            if not rule.positive and self._constraints_hold(rule, {}):
                found.add((r, ()))
                instances.append((rule, {}))
                for new in self._relaxed_adds(rule, {}):
                    if new not in reached:
                        reach(new)
        while queue:
            self.check_time()
            fact = queue.popleft()
            predicate, args = fact
            for positions, table in index_by_predicate.get(predicate, ()):
                table.setdefault(tuple(args[k] for k in positions), []).append(args)
            for r, i in triggers.get(predicate, ()):
                rule = self.rules[r]
                start = _unify(rule.positive[i][1], args, {})
                if start is None:
                    continue
                joined = self._join(rule, plans[r, i], start, index)
                if (r, i) in written and len(joined) > 1:
                    joined.sort(key=self._arrival_order(rule, written[r, i], arrival))
                for k, binding in enumerate(joined):
                    if k % 4096 == 4095:
                        self.check_time()
                    key = (r, tuple(binding[v] for v in rule.variables))
                    if key in found or not self._constraints_hold(rule, binding):
                        continue
                    found.add(key)
                    instances.append((rule, binding))
                    for new in self._relaxed_adds(rule, binding):
                        if new not in reached:
                            reach(new)
        return reached, instances

    @staticmethod
    def _arrival_order(rule: _Rule, literals: list[int], arrival: dict[Fact, int]):
        """The sort key that puts a join's bindings in the order the written join order
        finds them: its nested loops take each literal's facts in order of arrival.

        The selective join order only makes the join faster; this keeps the instances, and
        so the operators, their order, the search's tie-breaking and every count that
        depends on it exactly as they were.
        """
        templates = [(rule.positive[j][0], _instantiator(rule.positive[j][1]))
                     for j in literals]
        return lambda binding: [arrival[p, args(binding)] for p, args in templates]

    def _join(self, rule: _Rule, order, start: dict[str, str], index) -> list[dict[str, str]]:
        """Extend the binding ``start`` over the remaining literals, one literal at a time."""
        partial = [start]
        for j, positions in order:
            self.check_time()
            predicate, terms = rule.positive[j]
            table = index[predicate, positions]
            extended = []
            for binding in partial:
                key = tuple([binding.get(terms[k], terms[k]) for k in positions])
                for args in table.get(key, ()):
                    new = _unify(terms, args, binding)
                    if new is not None:
                        extended.append(new)
                        if len(extended) % 4096 == 0:       # a join can be huge
                            self.check_time()
            partial = extended
        return partial

    def _constraints_hold(self, rule: _Rule, binding: dict[str, str]) -> bool:
        for variable, allowed in rule.types.items():
            if binding[variable] not in allowed:
                return False
        for a, b, equal in rule.equalities:
            if (binding.get(a, a) == binding.get(b, b)) != equal:
                return False
        for predicate, terms in rule.negative:
            if predicate in self.static and \
                    (predicate, tuple(binding.get(t, t) for t in terms)) in self.init:
                return False
        return True

    def _effect_bindings(self, effect: FlatEffect, binding: dict[str, str]):
        if not effect.variables:
            return [binding]
        return [{**binding, **b} for b in bindings(effect.variables, self.objects_by_type)]

    def _relaxed_adds(self, rule: _Rule, binding: dict[str, str]):
        for predicate, instantiate in rule.plain_add:
            yield predicate, instantiate(binding)
        for effect in rule.quantified_or_conditional:
            if effect.literal.negated:
                continue
            atom = effect.literal.atom
            for b in self._effect_bindings(effect, binding):
                yield atom.predicate, tuple(b.get(t, t) for t in atom.args)

    # --- building the task ---------------------------------------------------------------

    def task(self) -> Task:
        start = time.perf_counter()
        reached, instances = self.explore()
        fluent = sorted((f for f in reached if f[0] not in self.static
                         and not f[0].startswith("type:")), key=_fact_name)
        ids = {fact: i for i, fact in enumerate(fluent)}
        facts = [_fact_name(f) for f in fluent]
        operators: dict[tuple, Operator] = {}
        axioms: dict[Axiom, None] = {}
        for k, (rule, binding) in enumerate(instances):
            if k % 256 == 0:
                self.check_time()
            if rule.is_axiom:
                axioms.setdefault(self._axiom(rule, binding, ids))
                continue
            op = self._operator(rule, binding, ids)
            key = (op.name, op.pre, op.neg_pre, op.add, op.delete, op.conditional)
            operators.setdefault(key, op)
        ops = list(operators.values())
        goal, goal_neg = self._goal(ids, facts, ops)
        derived = {i for f, i in ids.items() if f[0] in self.derived}
        recursive = self._recursive()
        ground_axioms = list(axioms)
        goal, goal_neg = _negate_derived(facts, ops, goal, goal_neg, ground_axioms, derived,
                                         {i for f, i in ids.items() if f[0] in recursive})
        task = Task(self.problem.name, facts,
                    frozenset(ids[f] for f in self.init if f in ids), goal, ops, goal_neg,
                    tuple(o.name for o in self.domain.constants + self.problem.objects),
                    self.uses_costs, axioms=ground_axioms, derived=frozenset(derived))
        task.init = task.close(task.init)
        task.statistics.update(ground_time=time.perf_counter() - start,
                               facts=len(facts), operators=len(ops), axioms=len(ground_axioms))
        return task

    def _recursive(self) -> set[str]:
        """The derived predicates that depend positively on themselves (through others)."""
        uses: dict[str, set[str]] = {}
        for rule in self.rules:
            if rule.is_axiom:
                uses.setdefault(rule.action_name, set()).update(
                    p for p, _ in rule.positive if p in self.derived)

        def reaches(start: str) -> set[str]:
            seen, todo = set(), list(uses.get(start, ()))
            while todo:
                p = todo.pop()
                if p not in seen:
                    seen.add(p)
                    todo += uses.get(p, ())
            return seen

        return {p for p in uses if p in reaches(p)}

    def _axiom(self, rule: _Rule, binding: dict[str, str], ids) -> Axiom:
        """A derived rule's instance; its negative conditions on unreachable facts hold."""
        negative = (ids.get((p, args(binding))) for p, args in rule.fluent_negative)
        return Axiom(ids[rule.action_name, tuple(binding[p] for p in rule.action_parameters)],
                     frozenset([ids[p, args(binding)] for p, args in rule.fluent_positive]),
                     frozenset(i for i in negative if i is not None), self.layer[rule.action_name])

    def _literal_ids(self, literals, ids) -> tuple[set[int], set[int]] | None:
        """Fluent literals as (positive ids, negative ids); None if statically false."""
        pos, neg = set(), set()
        for fact, positive in literals:
            predicate, args = fact
            if predicate == "=":
                if (args[0] == args[1]) != positive:
                    return None
            elif predicate in self.static:
                if (fact in self.init) != positive:
                    return None
            elif fact in ids:
                (pos if positive else neg).add(ids[fact])
            elif positive:
                return None              # an unreachable fact can never hold
        return pos, neg

    def _operator(self, rule: _Rule, binding: dict[str, str], ids) -> Operator:
        def ground(terms):
            return tuple([binding.get(t, t) for t in terms])

        pre = (frozenset([ids[p, args(binding)] for p, args in rule.fluent_positive]),
               frozenset([ids[f] for f in ((p, args(binding)) for p, args in rule.fluent_negative)
                          if f in ids]))
        add = {ids[p, args(binding)] for p, args in rule.plain_add}
        delete = {ids[f] for f in ((p, args(binding)) for p, args in rule.plain_delete) if f in ids}
        conditional = []
        for effect in rule.quantified_or_conditional:
            for b in self._effect_bindings(effect, binding):
                atom = effect.literal.atom
                fact = (atom.predicate, tuple(b.get(t, t) for t in atom.args))
                if fact not in ids:
                    continue         # deleting an unreachable fact changes nothing
                fact_id = ids[fact]
                for condition in self._conditions(effect, b, ids):
                    if condition == ((), ()):
                        (delete if effect.literal.negated else add).add(fact_id)
                        continue
                    change = frozenset({fact_id})
                    conditional.append(ConditionalEffect(
                        frozenset(condition[0]), frozenset(condition[1]),
                        frozenset() if effect.literal.negated else change,
                        change if effect.literal.negated else frozenset()))
        name = "(" + " ".join((rule.action_name,) + ground(rule.action_parameters)) + ")"
        return Operator(name, pre[0], frozenset(add), frozenset(delete - add),
                        self._cost(rule, binding), pre[1], tuple(conditional),
                        rule.action_name, ground(rule.action_parameters))

    def _conditions(self, effect: FlatEffect, binding, ids):
        """The satisfiable disjuncts of an effect's condition, as (pos ids, neg ids)."""
        if effect.condition == TRUE:
            return [((), ())]
        result = []
        for conjunction in disjunctive_normal_form(substitute(effect.condition, binding),
                                                   self.objects_by_type, expand_exists=True):
            literals = [((a.predicate, a.args), positive) for a, positive in conjunction.literals]
            ids_of = self._literal_ids(literals, ids)
            if ids_of is not None:
                result.append((tuple(sorted(ids_of[0])), tuple(sorted(ids_of[1]))))
        return [((), ())] if ((), ()) in result else result

    def _cost(self, rule: _Rule, binding: dict[str, str]) -> float:
        if not self.uses_costs:
            return 1.0
        total = 0.0
        for increase in rule.costs:
            if isinstance(increase.amount, Atom):
                term = (increase.amount.predicate,
                        tuple(binding.get(a, a) for a in increase.amount.args))
                if term not in self.costs:
                    raise PDDLError(f"the problem gives no value for {_fact_name(term)}, "
                                    f"needed by action {rule.action_name}", self.problem.source)
                total += self.costs[term]
            else:
                total += increase.amount
        return total

    def _goal(self, ids, facts: list[str], ops: list[Operator]) -> tuple[frozenset, frozenset]:
        alternatives = []
        for conjunction in disjunctive_normal_form(self.goal, self.objects_by_type,
                                                   expand_exists=True):
            literals = [((a.predicate, a.args), positive) for a, positive in conjunction.literals]
            ids_of = self._literal_ids(literals, ids)
            if ids_of is not None:
                alternatives.append(ids_of)
        if len(alternatives) == 1:
            return frozenset(alternatives[0][0]), frozenset(alternatives[0][1])
        # No alternative: unreachable goal (a fact nobody adds). Several: FD's compilation.
        reached_id = len(facts)
        facts.append(_fact_name(GOAL_REACHED))
        for k, (pos, neg) in enumerate(alternatives):
            ops.append(Operator(f"(reach-goal-{k})", frozenset(pos), frozenset({reached_id}),
                                frozenset(), 0.0, frozenset(neg), is_goal_test=True))
        return frozenset({reached_id}), frozenset()


def _negate_derived(facts: list[str], ops: list[Operator], goal: frozenset[int],
                    goal_neg: frozenset[int], axioms: list[Axiom], derived: set[int],
                    recursive: set[int]):
    """Give each derived fact that is needed false a positive twin.

    The twin ``(not (d ...))`` is itself derived, one layer above d, by the negated axioms
    of :func:`~sgkit.grounding.axioms.negated_conditions`: read on the final values of the
    layers below, it is exactly "d is false". Conditions (of operators, effects, the goal
    and other axioms) then ask for the twin instead of the absence of d, which relaxed
    heuristics can see; the twins' own negative conditions on derived facts get twins in
    turn. Facts of ``recursive`` predicates get none: twins of facts that derive each other
    would need each other, and the least fixed point would leave them all false. So twins
    never form a cycle. ``axioms`` is extended, ``facts``, ``derived`` and the operators are
    changed in place; returns the new (goal, goal_neg).
    """
    by_head: dict[int, list[Axiom]] = {}
    for axiom in axioms:
        by_head.setdefault(axiom.head, []).append(axiom)
    todo = set(goal_neg) | {f for op in ops for f in op.neg_pre}
    todo |= {f for op in ops for effect in op.conditional for f in effect.neg_pre}
    todo |= {f for axiom in axioms for f in axiom.neg_pre}
    todo &= derived - recursive
    twin: dict[int, int] = {}
    new_axioms: list[Axiom] = []
    while todo:
        fact = min(todo)
        todo.discard(fact)
        own = by_head.get(fact, [])
        conditions = negated_conditions([(a.pre, a.neg_pre) for a in own])
        if conditions is None:
            continue
        twin[fact] = len(facts)
        facts.append(f"(not {facts[fact]})")
        derived.add(twin[fact])
        layer = 1 + max((a.layer for a in own), default=0)
        new_axioms += [Axiom(twin[fact], pre, neg, layer) for pre, neg in conditions]
        todo |= {f for _, neg in conditions for f in neg
                 if f in derived and f not in twin and f not in recursive}

    def swap(pre: frozenset[int], neg: frozenset[int]) -> tuple[frozenset[int], frozenset[int]]:
        hit = neg & twin.keys()
        return (pre | {twin[f] for f in hit}, neg - hit) if hit else (pre, neg)

    axioms[:] = [Axiom(a.head, *swap(a.pre, a.neg_pre), a.layer) for a in axioms + new_axioms]
    for op in ops:
        op.pre, op.neg_pre = swap(op.pre, op.neg_pre)
        op.conditional = tuple(ConditionalEffect(*swap(e.pre, e.neg_pre), e.add, e.delete)
                               for e in op.conditional)
    return swap(goal, goal_neg)


def _instantiator(terms: tuple[str, ...]):
    """A fast function from a binding to the ground arguments of ``terms``."""
    if not terms:
        return lambda binding: ()
    if all(t.startswith("?") for t in terms):
        get = itemgetter(*terms)
        return (lambda binding: (get(binding),)) if len(terms) == 1 else get
    return lambda binding: tuple([binding.get(t, t) for t in terms])


def _unify(terms: tuple[str, ...], args: tuple[str, ...],
           binding: dict[str, str]) -> dict[str, str] | None:
    """``binding`` extended so that ``terms`` equals ``args``, or None if impossible."""
    result = binding
    for term, arg in zip(terms, args):
        if term.startswith("?"):
            value = result.get(term)
            if value is None:
                if result is binding:
                    result = dict(binding)
                result[term] = arg
            elif value != arg:
                return None
        elif term != arg:
            return None
    return result


@contextmanager
def without_garbage_collector() -> Iterator[None]:
    """Pause the cycle collector while grounding or a search allocates many small objects.

    Grounding 150 blocks creates hundreds of thousands of tuples, sets and dicts, and a
    search millions of states, parent links and open-list entries, none of them cyclic:
    reference counting frees them, while the collector, which runs every 700 net
    allocations and now and then walks every survivor, would rescan them over and over.
    It doubled grounding time on 150 blocks, and the time per expansion on PDDLGym's
    manylogistics test problem 40 (64,700 operators).
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def ground(domain: Domain, problem: Problem, timeout: float | None = None) -> Task:
    """The ground task of ``problem``: see the module docstring for how.

    Past ``timeout`` seconds, :class:`~sgkit.errors.GroundingLimit` is raised; running out
    of memory raises it too (reason "memory while grounding"), so callers report a limit
    rather than crash.
    """
    deadline = None if timeout is None else time.perf_counter() + timeout
    try:
        with without_garbage_collector():
            return Grounder(domain, problem, deadline).task()
    except MemoryError:
        raise GroundingLimit("memory while grounding") from None
