"""The successor generator: which operators apply in a state, without testing them all.

Search asks "which operators are applicable here?" once per expanded state. Testing every
operator costs time proportional to the whole task (tens of thousands of ground operators
in a Taskography building), while only a handful apply. Fast Downward answers the question
with a *successor generator* (Helmert, "The Fast Downward planning system", JAIR 2006): a
decision tree whose inner nodes test the state's value of one variable and whose leaves
hold the operators whose preconditions the path to them has checked.

sgkit's facts are propositions, not multi-valued variables, so the tree here is the same
idea in its propositional form, a *trie* over precondition lists (thesis 2.1.1's ground
operators). Give the facts a fixed rank and write every operator's preconditions (facts
that must be true, and facts that must be false) in rank order; operators sharing a first
precondition share a child of the root, those sharing the first two share a grandchild,
and so on. An operator sits at the node where its list ends. Walking the trie from the
root, a child is entered only if its fact has the value the child asks for, so a whole
subtree of operators is skipped by one failed test, and every operator reached is
applicable: no operator is ever tested on its own. Not mentioning a fact is the "don't
care" branch of Fast Downward's tree: a list simply skips the facts it does not need.

The rank puts the *rarest* preconditions first. A rare fact near the root prunes a large
share of operators with one test, so few nodes on a false path are ever visited; this is
the rule Task used before, filing each operator under its rarest precondition, taken all
the way down.

Two refinements keep the trie cheap on tasks of 100,000 operators. It is built *lazily*:
a node sorts its operators into children only when a state first reaches it, so the many
subtrees under facts that are never true are never built. And a node with only a few
operators left is a *bucket*: its operators are tested one by one (a C-level subset test
each), which is faster than walking a chain of nodes holding one operator apiece.

The operators come out in one fixed order (:func:`in_search_order`), whatever the shape
of the trie, so a search that breaks ties by generation order stays reproducible.
"""

from __future__ import annotations

from collections import Counter
from itertools import chain
from typing import TYPE_CHECKING, Sequence

if TYPE_CHECKING:                   # task.py imports this module
    from .task import Operator, State

#: A node with at most this many operators tests them one by one instead of branching.
BUCKET_SIZE = 8
# Shared by the nodes that have none; _expand replaces them, never changes them.
EMPTY: list = []
NO_CHILDREN: dict = {}


class TrieNode:
    """One node of the trie, at ``depth`` tests from the root.

    Until it is first visited, ``pending`` holds the indices of the operators below it.
    Visiting it either makes it a bucket (``bucket``: the operators, tested in full) or
    sorts them: ``operators`` are those whose tests all lie on the path here, applicable
    whenever the node is reached; ``if_true[f]`` is entered when fact f holds and
    ``if_false[f]`` when it does not. The keys of ``if_true`` are also kept as a frozenset,
    so that the children a state enters are one C-level set intersection away.
    """

    __slots__ = ("depth", "pending", "bucket", "operators", "if_true", "if_false",
                 "true_facts")

    def __init__(self, depth: int, pending: list[int]) -> None:
        # Only what every node needs is allocated here: a task can have 10^5 nodes.
        self.depth = depth
        self.pending: list[int] | None = pending
        self.bucket: list[tuple[int, Operator]] = EMPTY
        self.operators: list[int] = EMPTY
        self.if_true: dict[int, TrieNode] = NO_CHILDREN
        self.if_false: dict[int, TrieNode] = NO_CHILDREN
        self.true_facts: frozenset[int] = frozenset()


def in_search_order(operators: Sequence[Operator]) -> list[Operator]:
    """The order searches see operators in, kept from sgkit's first successor generator,
    which filed each operator under its rarest precondition: operators without
    preconditions first, then by the id of that precondition (the lowest id among equally
    rare ones), then by place in the task.

    Greedy search breaks ties first-in first-out, so this order steers which of equally
    good states it tries first; keeping it keeps every plan and count sgkit reported.
    """
    uses = Counter(chain.from_iterable(op.pre for op in operators))
    trigger = [min(op.pre, key=lambda f: (uses[f], f)) if op.pre else -1 for op in operators]
    return [operators[i] for i in sorted(range(len(operators)), key=trigger.__getitem__)]


class SuccessorGenerator:
    """The applicable operators of a state, found by walking a precondition trie."""

    def __init__(self, operators: Sequence[Operator]) -> None:
        self.operators = in_search_order(operators)
        # A test is a fact f (f must hold) or ~f (f must not hold), ranked rarest first,
        # ties by value, so that the trie is the same on every run.
        self.unsorted = [(*op.pre, *[~f for f in op.neg_pre]) if op.neg_pre else op.pre
                         for op in self.operators]
        uses = Counter(chain.from_iterable(self.unsorted))
        self.rank = {t: r for r, t in enumerate(sorted(uses, key=lambda t: (uses[t], t)))}
        self.sorted_tests: dict[int, list[int]] = {}      # filled in as nodes need them
        self.root = TrieNode(0, list(range(len(self.operators))))

    def _test(self, index: int, depth: int) -> int | None:
        """Operator ``index``'s test number ``depth`` in rank order (None: it has fewer).

        The root needs only each operator's first test, the rarest: ``min`` finds it without
        sorting, which matters with 10^5 operators. Deeper nodes sort (once) the tests of
        the few operators that reach them.
        """
        tests = self.unsorted[index]
        if len(tests) <= depth:
            return None
        if depth == 0:
            return min(tests, key=self.rank.__getitem__)
        ranked = self.sorted_tests.get(index)
        if ranked is None:
            ranked = self.sorted_tests[index] = sorted(tests, key=self.rank.__getitem__)
        return ranked[depth]

    def _expand(self, node: TrieNode) -> None:
        """Sort a node's pending operators into a bucket or into its children."""
        pending, node.pending = node.pending, None
        if len(pending) <= BUCKET_SIZE:
            node.bucket = [(i, self.operators[i]) for i in pending]
            return
        depth, children, done = node.depth, {}, []
        for index in pending:
            test = self._test(index, depth)
            if test is None:
                done.append(index)
            else:
                children.setdefault(test, []).append(index)
        node.operators = done
        node.if_true = {t: TrieNode(depth + 1, below) for t, below in children.items() if t >= 0}
        node.if_false = {~t: TrieNode(depth + 1, below) for t, below in children.items() if t < 0}
        node.true_facts = frozenset(node.if_true)

    def applicable_indices(self, state: State) -> list[int]:
        """The positions in ``self.operators`` of those applicable in ``state``, in order."""
        found: list[int] = []
        todo = [self.root]
        while todo:
            node = todo.pop()
            if node.pending is not None:
                self._expand(node)
            if node.bucket:
                found += [i for i, op in node.bucket
                          if op.pre <= state and state.isdisjoint(op.neg_pre)]
                continue
            found += node.operators
            if node.true_facts:
                if_true = node.if_true
                todo += [if_true[fact] for fact in node.true_facts & state]
            if node.if_false:
                todo += [child for fact, child in node.if_false.items() if fact not in state]
        found.sort()
        return found

    def applicable(self, state: State) -> list[Operator]:
        """The operators applicable in ``state``, in search order (:func:`in_search_order`)."""
        operators = self.operators
        return [operators[i] for i in self.applicable_indices(state)]
