"""Negative conditions made visible to the delete relaxation: a positive twin per fact.

The relaxed heuristics and the landmark finder drop negative preconditions (thesis 2.3;
:mod:`~sgkit.heuristics.relaxation`). That is sound but can be badly uninformed: in
Taskography a robot picks an item up only when ``(not (holdsany robot))``, so the relaxed
robot carries every item at once, and no relaxed plan ever puts one down. Fast Downward
does not suffer from this, because its translator turns a binary fact into a two-valued
variable (Helmert, "Concise finite-domain representations for PDDL planning tasks", AIJ
2009): "holdsany is false" is a value like any other, which relaxed plans must achieve
and landmarks can name (LAMA's ``NegatedAtom holdsany(robot)``).

:func:`with_negation_twins` does the same in sgkit's terms: every non-derived fact ``f``
that some operator, effect or the goal needs false gets a twin ``(not f)``, true exactly
when ``f`` is false. The twin is initially true iff ``f`` is not; an effect that adds ``f``
deletes the twin, one that deletes ``f`` (and does not add it) adds the twin, and every
condition "``f`` false" also asks for the twin, in operators, effects, the goal and the
axioms. The negative conditions themselves are kept, so the compiled task has exactly the
original's plans; only what the relaxation sees changes. (Derived facts already have
twins, made by the grounder's axioms.)

The axioms matter: the grounder compiles PDDLGym fridge's "every screw of the compressor
is unscrewed" into the twin of a derived fact whose axiom asks for ``(not (screwed s))``
for each screw. Without twins there, that axiom is free in the relaxation, no landmark
names a screw, and LAMA expanded 15,537 states on ``fridge/problem1`` (Fast Downward's
lama-first: 113); with them, 127.
"""

from __future__ import annotations

import dataclasses

from .task import ConditionalEffect, Operator, Task


def with_negation_twins(task: Task) -> tuple[Task, dict[int, Operator]]:
    """``task`` with a twin fact per negatively-needed fact (see above), and the map from
    the copy's operators (by ``id``) back to the task's own."""
    needed_false = set(task.goal_neg)
    for op in task.operators:
        needed_false |= op.neg_pre
        for effect in op.conditional:
            needed_false |= effect.neg_pre
    for axiom in task.axioms:
        needed_false |= axiom.neg_pre
    needed_false -= task.derived
    if not needed_false:
        return task, {id(op): op for op in task.operators}
    twin = {fact: len(task.facts) + i for i, fact in enumerate(sorted(needed_false))}
    facts = task.facts + [f"(not {task.facts[fact]})" for fact in sorted(needed_false)]

    twinned = frozenset(twin)
    nothing: frozenset[int] = frozenset()

    def twins(facts_: frozenset[int]) -> frozenset[int]:
        hit = facts_ & twinned
        return frozenset([twin[f] for f in hit]) if hit else nothing

    def effect(e: ConditionalEffect) -> ConditionalEffect:
        return ConditionalEffect(e.pre | twins(e.neg_pre), e.neg_pre,
                                 e.add | twins(e.delete - e.add), e.delete | twins(e.add))

    copies = [op.with_effects(op.pre | twins(op.neg_pre), op.add | twins(op.delete - op.add),
                              op.delete | twins(op.add), tuple(map(effect, op.conditional)))
              for op in task.operators]
    axioms = [dataclasses.replace(a, pre=a.pre | twins(a.neg_pre)) for a in task.axioms]
    init = task.init | {twin[f] for f in needed_false - task.init}
    compiled = dataclasses.replace(task, facts=facts, init=frozenset(init),
                                   goal=task.goal | twins(task.goal_neg), operators=copies,
                                   axioms=axioms, statistics=dict(task.statistics))
    return compiled, {id(copy): op for copy, op in zip(copies, task.operators)}
