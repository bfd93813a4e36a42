"""SearchExplorer: two searches side by side, one expansion per click (thesis 2.3).

Thesis 2.3 compares search strategies by what they expand. Reading expansion counts is one
thing; watching the frontier fill up in rings under BFS while A* pushes a narrow wedge
towards the goal is another. The explorer steps two searches
(:func:`~sgkit.search.stepping.make_stepper`) on the same small problem, one Step button
advancing both, and shows for each: the frontier in the order it will be expanded, with
every node's ``g`` and ``h``; the closed list; the last expanded state; and the search tree
drawn as it grows (expanded nodes blue, frontier orange, the goal green, the plan's edges
thick). Enforced hill-climbing
(``ehc``) is stepped too, by its own code (:class:`~sgkit.search.stepping.SteppingEHC`): its
pane adds the state EHC stands on with its h, the plateau search in progress (helpful
actions only, or all operators) and its jumps to better states, and the tree draws EHC's
committed path in purple, so that greedy search and EHC can be watched on one plateau.

As with :class:`~sgkit.widgets.PlanExplorer`, the buttons call plain methods
(:meth:`SearchExplorer.step`, :meth:`~SearchExplorer.finish`, :meth:`~SearchExplorer.reset`)
and the panes' texts are widget values, so tests drive it without a browser.
"""

from __future__ import annotations

import html

import ipywidgets as w
import networkx as nx
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..domains.blocks import blocks_domain, generate
from ..grounding import Task, ground
from ..heuristics import HEURISTICS, make_heuristic
from ..search.stepping import INFORMED, STEPPABLE, Node, Stepper, make_stepper
from .figures import show_figure

FRONTIER_ROWS = 12           # frontier entries listed; the rest are counted
CLOSED_SHOWN = 40            # the most recent expansions listed in the closed list
FINISH_LIMIT = 20_000        # expansions "Run to end" makes at most per pane and click
LABEL_LIMIT = 80             # trees with more nodes are drawn without node names
COLOURS = {"closed": "#4e79a7", "frontier": "#f28e2b", "goal": "#59a14f", "other": "#c8c8c8"}
LEGEND = ("expanded", "frontier", "goal", "dead end")
COMMITTED = "#9467bd"        # EHC's path so far, from the root to its current state


class SearchPane:
    """One strategy's search on the explorer's task: its controls, texts and tree."""

    def __init__(self, strategy: str, heuristic: str) -> None:
        self.strategy = w.Dropdown(options=STEPPABLE, value=strategy, description="search")
        self.heuristic = w.Dropdown(options=HEURISTICS, value=heuristic, description="heuristic")
        self.summary = w.HTML()
        self.current_text = w.HTML()
        self.last_text = w.HTML()
        self.picture = w.Output()
        self.frontier_text = w.HTML()
        self.closed_text = w.HTML()
        self.box = w.VBox([self.strategy, self.heuristic, self.summary, self.current_text,
                           self.picture, self.last_text, self.frontier_text, self.closed_text],
                          layout=w.Layout(width="50%"))
        self.search: Stepper | None = None
        self.last: Node | None = None
        self.figure: Figure | None = None
        self.positions: dict[int, tuple[float, float]] = {}

    def reset(self, task: Task) -> None:
        informed = self.strategy.value in INFORMED
        self.heuristic.disabled = not informed
        h = make_heuristic(self.heuristic.value, task) if informed else None
        self.search, self.last = make_stepper(task, self.strategy.value, h), None

    def step(self) -> None:
        node = self.search.step()
        if node is not None:
            self.last = node

    def show(self, draw: bool) -> None:
        """Refresh the texts and, if ``draw``, the tree picture."""
        search = self.search
        frontier = search.frontier()
        name = search.strategy + (f" (h = {search.heuristic.name})" if search.heuristic else "")
        outcome = search.status
        if search.status == "solved":
            outcome = f"solved: plan of {len(search.plan)} steps, cost {search.goal.g:g}"
        self.summary.value = (f"<b>{html.escape(name)}</b>: {search.expanded} expanded, "
                              f"{len(frontier)} in the frontier, {search.generated} generated; "
                              f"{outcome}")
        self.current_text.value = local_search_text(search)
        self.last_text.value = self._last_expanded()
        self.frontier_text.value = frontier_table(search, frontier)
        closed = [search.by_id[i].label for i in search.closed[-CLOSED_SHOWN:]]
        earlier = "... " if search.expanded > CLOSED_SHOWN else ""
        self.closed_text.value = (f"<b>closed</b> ({search.expanded}, in expansion order): "
                                  f"{earlier}{' '.join(closed) or 'none yet'}")
        if draw:
            self.figure = Figure(figsize=(6.0, 4.0))
            self.positions = draw_search_tree(search, self.figure.add_subplot(), self.last)
            show_figure(self.picture, self.figure)

    def _last_expanded(self) -> str:
        node = self.last
        if node is None:
            return "<b>last expanded</b>: none yet"
        facts = ", ".join(self.search.task.describe(node.state))
        return (f"<b>last expanded</b>: {node.label} ({node_values(node)}): "
                f"<small>{html.escape(facts)}</small>")


class SearchExplorer:
    """Two :class:`SearchPane` on one task, stepped together.

    Without ``task``, the task is a Blocks problem of ``blocks`` blocks and ``seed``, chosen
    with the explorer's sliders. ``draw=False`` skips the tree pictures (for tests, or
    for stepping fast through a large search).
    """

    def __init__(self, task: Task | None = None, blocks: int = 3, seed: int = 0,
                 left: str = "bfs", right: str = "astar", heuristic: str = "max",
                 draw: bool = True) -> None:
        self.given_task, self.draw = task, draw
        self.blocks = w.IntSlider(value=blocks, min=2, max=6, description="blocks")
        self.seed = w.IntText(value=seed, description="seed", layout=w.Layout(width="160px"))
        self.step_button = w.Button(description="Step", button_style="primary")
        self.step10_button = w.Button(description="Step x10")
        self.finish_button = w.Button(description="Run to end")
        self.reset_button = w.Button(description="Reset")
        self.panes = (SearchPane(left, heuristic), SearchPane(right, heuristic))
        problem = [] if task is not None else [self.blocks, self.seed]
        self.widget = w.VBox([
            w.HBox(problem + [self.reset_button]),
            w.HBox([self.step_button, self.step10_button, self.finish_button]),
            w.HBox([pane.box for pane in self.panes])])
        self.task: Task | None = None

        self.step_button.on_click(lambda _: self.step())
        self.step10_button.on_click(lambda _: self.step(10))
        self.finish_button.on_click(lambda _: self.finish())
        self.reset_button.on_click(lambda _: self.reset())
        for control in (self.blocks, self.seed) + tuple(
                c for pane in self.panes for c in (pane.strategy, pane.heuristic)):
            control.observe(lambda _: self.reset(), "value")
        self.reset()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def reset(self) -> None:
        """Start both searches again, on the task the controls describe."""
        self.task = (self.given_task if self.given_task is not None else
                     ground(blocks_domain(), generate(self.blocks.value, seed=self.seed.value)))
        for pane in self.panes:
            pane.reset(self.task)
        self._show()

    def step(self, times: int = 1) -> None:
        """Advance both searches by ``times`` expansions each (fewer if they end)."""
        for pane in self.panes:
            for _ in range(times):
                pane.step()
        self._show()

    def finish(self) -> None:
        """Run both searches to their end (at most :data:`FINISH_LIMIT` expansions more)."""
        self.step(FINISH_LIMIT)

    def _show(self) -> None:
        for pane in self.panes:
            pane.show(self.draw)


def node_values(node: Node) -> str:
    values = f"g = {node.g:g}"
    return values if node.h is None else f"{values}, h = {node.h:g}"


def local_search_text(search: Stepper) -> str:
    """Where a local search (EHC) stands: its current state and h, the plateau search
    running from it, and its last jump; empty for the best-first searches."""
    current = search.current
    if current is None:
        return ""
    text = f"<b>current state</b>: {current.label} ({node_values(current)})"
    if search.plateau is not None and not search.done:
        number, helpful_only = search.plateau
        ops = "helpful actions only" if helpful_only else "all operators"
        text += (f"; breadth-first plateau search {number + 1} from it, with {ops}, "
                 "for a state of smaller h")
    if search.jumps:
        a, b = search.jumps[-1]
        text += (f"; last jump {a.label} &rarr; {b.label} over {b.depth - a.depth} "
                 f"action(s), h {a.h:g} &rarr; {b.h:g} ({len(search.jumps)} jumps)")
    return text


def frontier_table(search: Stepper, frontier: list[Node]) -> str:
    """The frontier as an HTML table, in expansion order: node, action, g, h, key."""
    rows = "".join(
        f"<tr><td>{n.label}</td><td><code>{html.escape(n.op.name if n.op else '-')}</code></td>"
        f"<td>{n.g:g}</td><td>{'-' if n.h is None else f'{n.h:g}'}</td>"
        f"<td>{', '.join(f'{k:g}' for k in search.priority(n))}</td></tr>"
        for n in frontier[:FRONTIER_ROWS])
    more = len(frontier) - FRONTIER_ROWS
    tail = f"<tr><td colspan='5'>... and {more} more</td></tr>" if more > 0 else ""
    return (f"<table><caption><b>frontier</b> ({len(frontier)}), next first</caption>"
            "<tr><th>node</th><th>reached by</th><th>g</th><th>h</th><th>key</th></tr>"
            f"{rows}{tail}</table>")


def tree_positions(search: Stepper) -> dict[int, tuple[float, float]]:
    """A layered tree layout: y is minus the depth, leaves take consecutive x slots in
    depth-first order and a parent sits above the middle of its children."""
    children: dict[int, list[int]] = {}
    for parent, child, _ in search.edges():
        children.setdefault(parent, []).append(child)
    positions: dict[int, tuple[float, float]] = {}
    next_slot = 0

    def place(node: int, depth: int) -> float:
        nonlocal next_slot
        below = [place(c, depth + 1) for c in children.get(node, ())]
        if below:
            x = (below[0] + below[-1]) / 2
        else:
            x, next_slot = float(next_slot), next_slot + 1
        positions[node] = (x, -float(depth))
        return x

    place(0, 0)
    return positions


def draw_search_tree(search: Stepper, ax: Axes,
                     last: Node | None = None) -> dict[int, tuple[float, float]]:
    """Draw the search tree into ``ax``; the node positions, by node id.

    Expanded nodes are blue, frontier nodes orange, the goal green, nodes generated but
    never queued (dead ends, and for EHC the branches it abandoned) grey; the last expanded
    node is ringed in red and, once the search is solved, the plan's edges are drawn thick
    (before that, for EHC, the path to its current state, in purple).
    """
    graph = nx.DiGraph()
    graph.add_nodes_from(range(len(search.by_id)))
    graph.add_edges_from((parent, child) for parent, child, _ in search.edges())
    positions = tree_positions(search)
    closed, frontier = set(search.closed), {n.id for n in search.frontier()}
    goal = search.goal.id if search.goal is not None else None

    def kind(node: int) -> str:
        if node == goal:
            return "goal"
        return "closed" if node in closed else "frontier" if node in frontier else "other"

    nodes = list(graph.nodes)
    small = len(nodes) <= LABEL_LIMIT
    nx.draw_networkx_edges(graph, positions, ax=ax, arrows=False, edge_color="#999999",
                           width=0.8)
    end, colour = ((search.goal, COLOURS["goal"]) if goal is not None else
                   (search.current, COMMITTED))
    if end is not None:
        path = [n.id for n in search.path(end)]
        nx.draw_networkx_edges(graph, positions, edgelist=list(zip(path, path[1:])), ax=ax,
                               arrows=False, edge_color=colour, width=3.0)
    nx.draw_networkx_nodes(graph, positions, nodelist=nodes, ax=ax,
                           node_color=[COLOURS[kind(n)] for n in nodes],
                           node_size=260 if small else 40,
                           edgecolors=["#d62728" if last and n == last.id else "white"
                                       for n in nodes],
                           linewidths=[2.5 if last and n == last.id else 0.5 for n in nodes])
    if small:
        nx.draw_networkx_labels(graph, positions, {n: f"n{n}" for n in nodes}, ax=ax,
                                font_size=6, font_color="white")
    handles = [Line2D([], [], marker="o", linestyle="", color=colour, label=name)
               for name, colour in zip(LEGEND, COLOURS.values())]
    if search.current is not None:
        handles.append(Line2D([], [], color=COMMITTED, linewidth=3.0, label="EHC's path"))
    ax.legend(handles=handles,
              loc="upper left", fontsize=7, frameon=False)
    ax.set_title(f"{search.strategy}: {search.expanded} expanded")
    ax.set_axis_off()
    return positions
