"""Derived predicates for grounding: big conditions become axioms, axioms get layers.

**Why compile conditions into axioms.** Grounding wants each precondition as a short list of
conjunctions (:mod:`sgkit.grounding.normalize`). Multiplying out a disjunctive normal form
is exponential: ``(forall (?s - segment) (or (not (blocked ?s ?a)) (at ?a ?s)))`` over 100
segments has 2^100 disjuncts, which is how airport-adl never finished grounding. Fast
Downward's translator instead names such a subformula by a fresh *derived predicate* whose
rules (axioms) say when it holds, and the condition mentions only that predicate (thesis
2.1.1 builds the ground task; PDDL 2.2 gives axioms their meaning):

* a big ``(or A B)`` becomes ``(d x...)`` with two rules ``d :- A`` and ``d :- B``;
* ``(forall (?y) A)`` that is not a plain conjunction becomes ``(not (d x...))`` with the
  rule ``d :- (exists (?y) (not A))``, the negation read as failure to derive. Grounding
  the rule only joins the witnesses of a violation (``(requires ?w ?r)`` and not
  ``(committed ?r ?w)``), never every binding of ``?y``;
* in goals and effect conditions (which have no parameters to carry an ``exists``), a big
  ``(exists (?y) A)`` becomes ``(d x...)`` with the rule ``d :- A``.

A negated derived fact says nothing to relaxed heuristics, which drop negative conditions.
So, as Fast Downward's translator does, each ground derived fact needed false also gets
*negated axioms* (:func:`negated_conditions`): ``(not d)`` is the conjunction, over d's
axioms, of "some condition of this axiom fails", multiplied out when small.

``x...`` are the subformula's free variables, so the grounder's relaxed exploration grounds
the rules like actions and only instantiates the reachable ones. Conditions whose normal
form stays small (:data:`DNF_LIMIT` disjuncts at most) are left alone, as before.

**Strata.** A rule may use the negation of a derived predicate only if that predicate is
fully computed first: the predicates are sorted into layers (:func:`layers`), a rule's
head is in a layer at least as high as its positive derived conditions and higher than
its negative ones, and a state is closed under the axioms layer by layer
(:meth:`sgkit.grounding.task.Task.close`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

from ..errors import PDDLError
from ..pddl.model import And, Atom, DerivedRule, Exists, Forall, Formula, Not, Or, TypedName
from ..pddl.walk import free_variables
from .normalize import ObjectsByType, negation_normal_form

DNF_LIMIT = 16       # the largest disjunctive normal form kept rather than compiled away
_CAP = DNF_LIMIT + 1


@dataclass
class ConditionCompiler:
    """Rewrites conditions (in negation normal form) so their DNF stays small.

    ``rules`` collects the derived rules made so far, the domain's own included once
    :meth:`compile_rules` has run; ``names`` are the fresh predicates.
    """

    objects: ObjectsByType
    rules: list[DerivedRule] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    _pending: list[DerivedRule] = field(default_factory=list)

    def size(self, f: Formula, expand_exists: bool) -> int:
        """The number of disjuncts of ``f``'s DNF, capped at ``DNF_LIMIT + 1``."""
        if isinstance(f, (Atom, Not)):
            return 1
        if isinstance(f, Or):
            return min(_CAP, sum(self.size(p, expand_exists) for p in f.parts))
        if isinstance(f, And):
            return min(_CAP, math.prod(self.size(p, expand_exists) for p in f.parts))
        count = math.prod(len({o for t in v.types for o in self.objects.get(t, [])})
                          for v in f.variables)
        if isinstance(f, Forall):       # one copy of the body per binding, conjoined
            body = self.size(f.body, True)
            return 1 if body == 1 else _CAP if count >= _CAP.bit_length() else min(_CAP, body ** count)
        if not expand_exists:           # exists: new parameters for the join
            return self.size(f.body, False)
        return min(_CAP, count * self.size(f.body, True))

    def condition(self, formula: Formula, scope: dict[str, TypedName],
                  expand_exists: bool) -> Formula:
        """``formula`` with its big subformulas replaced by derived atoms.

        ``scope`` types the free variables; ``expand_exists`` says whether an ``exists``
        will be expanded over objects (goals, effect conditions) or become parameters.
        """
        return self._compile(negation_normal_form(formula), scope, expand_exists)

    def compile_rules(self, rules: tuple[DerivedRule, ...]) -> list[DerivedRule]:
        """The domain's rules and every fresh one, each with a compiled body."""
        self._pending.extend(rules)
        while self._pending:
            rule = self._pending.pop(0)
            scope = {p.name: p for p in rule.parameters}
            self.rules.append(DerivedRule(rule.name, rule.parameters,
                                          self.condition(rule.body, scope, False)))
        return self.rules

    def _compile(self, f: Formula, scope: dict[str, TypedName], expand_exists: bool) -> Formula:
        if self.size(f, expand_exists) <= DNF_LIMIT:
            return f
        if isinstance(f, And):
            parts = [self._compile(p, scope, expand_exists) for p in f.parts]
            # Each part may be small and their product still big: name the biggest ones.
            sizes = [self.size(p, expand_exists) for p in parts]
            while math.prod(sizes) > DNF_LIMIT:
                biggest = max(range(len(parts)), key=sizes.__getitem__)
                parts[biggest], sizes[biggest] = self._define(parts[biggest], scope), 1
            return And(tuple(parts))
        if isinstance(f, Exists) and not expand_exists:
            inner = {**scope, **{v.name: v for v in f.variables}}
            return Exists(f.variables, self._compile(f.body, inner, False))
        return self._define(f, scope)

    def _define(self, f: Formula, scope: dict[str, TypedName]) -> Formula:
        """A fresh derived atom equivalent to ``f`` (its negation, for a ``forall``)."""
        name = f"@derived-{len(self.names)}"      # '@' cannot start a PDDL name: no clash
        self.names.append(name)
        parameters = tuple(scope[v] for v in free_variables(f))
        if isinstance(f, Forall):
            bodies: tuple[Formula, ...] = (Exists(f.variables, Not(f.body)),)
        elif isinstance(f, Or):
            bodies = f.parts
        else:
            bodies = (f,)
        self._pending.extend(DerivedRule(name, parameters, body) for body in bodies)
        head = Atom(name, tuple(p.name for p in parameters))
        return Not(head) if isinstance(f, Forall) else head


def layers(dependencies: list[tuple[str, set[str], set[str]]]) -> dict[str, int]:
    """The stratum of each derived predicate from (head, positive, negative) uses.

    ``positive`` and ``negative`` are the derived predicates a rule for ``head`` uses
    positively and negatively. The least layers meeting the constraints are found by
    raising them until nothing changes; a layer reaching the number of predicates means a
    cycle through negation, which has no well-defined meaning.
    """
    layer = {head: 0 for head, _, _ in dependencies}
    while True:
        changed = False
        for head, positive, negative in dependencies:
            need = max([layer[p] for p in positive] + [layer[p] + 1 for p in negative],
                       default=0)
            if need > layer[head]:
                layer[head], changed = need, True
                if need >= len(layer):
                    raise PDDLError(f"the derived predicate '{head}' depends on its own "
                                    "negation: the axioms are not stratified")
        if not changed:
            return layer


def negated_conditions(axioms: list[tuple[frozenset[int], frozenset[int]]]
                       ) -> list[tuple[frozenset[int], frozenset[int]]] | None:
    """The conditions under which a derived fact is *false*, as (pre, neg_pre) pairs.

    The fact is false when every one of its axioms ``(pre, neg_pre)`` fails: some fact of
    ``pre`` is false or some fact of ``neg_pre`` true. Multiplying out that conjunction of
    clauses gives the negated axioms; None when there would be more than ``DNF_LIMIT``
    (then the negative condition stays as it is, exact for search but invisible to relaxed
    heuristics). No axiom at all: one empty condition, the fact is never derived.
    """
    clauses = [[(fact, False) for fact in sorted(pre)] + [(fact, True) for fact in sorted(neg)]
               for pre, neg in axioms]
    if math.prod(len(clause) for clause in clauses) > DNF_LIMIT:
        return None
    result = {}
    for choice in itertools.product(*clauses):
        pre = frozenset(f for f, positive in choice if positive)
        neg = frozenset(f for f, positive in choice if not positive)
        if pre.isdisjoint(neg):
            result[pre, neg] = None
    return list(result)
