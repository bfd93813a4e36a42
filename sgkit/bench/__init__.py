"""The experiment harness: thesis 4.1's benchmark and 4.2's learning tables, rerunnable.

It sits above :mod:`sgkit.learning` and :mod:`sgkit.search` (and below :mod:`sgkit.viz`,
which draws its figures): it measures the planners they define, and they never import it.

Thesis section 4.1 (Tables 5, 6, 12, 13; Figures 17, 18, 21, 22) benchmarks classical
planners on SGPlan's 7080 tasks with a 10 s limit: task completion, plan time and length,
by task type and by split. This package reruns that experiment for sgkit's planners and
Fast Downward side by side, one module per part of the job:

* ``planners``: the registry, one name per planner configuration, and how to run each;
* ``tasks``: the tasks of a task folder, filters and a stratified sample;
* ``harm``: the do-no-harm constraints plans are judged by on SGPlan;
* ``runner``: one planner on one task in an isolated, time- and memory-limited process,
  its plan validated (a :class:`~.runner.PeerResult`, when the task is in memory); many
  runs over a process pool, into
* ``store``: the append-only results file that resumes after any interruption;
* ``cluster``: the same runs through Dask distributed;
* ``reports`` and ``plots``: the thesis's tables (pandas) and figures (matplotlib), with
  the thesis's numbers (``thesis_numbers``, sections 4.1 and 4.2) beside ours; ``page``
  writes them as one Markdown report;
* ``experiments``: thesis 4.2's methods (the plain planner, a peer, PLOI and the guided
  planners of :mod:`sgkit.learning.planners`, SCRUB) side by side on test problems, and the
  thesis's summary columns;
* ``blocks_large`` and ``blocks_gat``: thesis 4.2.1's and 4.2.2's Blocks experiments
  (Tables 7-8 and Figure 19; Tables 9-11), which ``benchmarks/learning_blocks_*.py`` run;
* ``speed`` and ``start_up``: issues 2 and 12's planner speed comparison with pyperplan
  and Fast Downward on PDDL files, whole processes, and the compiled heuristics' cold and
  warm start (``benchmarks/planner_speed.py`` runs them);
* ``scenes``: the same comparison on scene graphs (SGPlan test-unseen tasks and houses),
  which ``benchmarks/learning_scenes.py`` runs;
* ``cli``: ``sgkit bench run`` and ``sgkit bench report``.

In a notebook::

    from sgkit.bench import PLANNERS, Store, load_tasks, stratified_sample
    from sgkit.bench import local_results, plan_runs, reports, run_benchmark
    tasks = stratified_sample(load_tasks(), 5, seed=0)
    runs, _ = plan_runs(tasks, [PLANNERS["classic"], PLANNERS["fd-lama-first"]])
    store = Store("runs.jsonl")
    run_benchmark(runs, store, lambda todo: local_results(todo, jobs=2))
    reports.completion(reports.results_frame(store.results()))
"""

from ..lazy import lazy_names

#: Each public name and the module defining it: pandas and networkx (the stores, reports
#: and tasks) load on first use, so ``sgkit``'s parser can hold ``sgkit bench``'s options.
#: (``sgkit.bench.planners`` is the module, like every submodule; its ``planners`` picks
#: planners by name.)
_LAZY = {
    "reports": "reports", "PLANNERS": "planners", "Planner": "planners", "Run": "runner",
    "local_results": "runner", "plan_runs": "runner", "run_benchmark": "runner",
    "run_one": "runner",
    "Store": "store", "BenchTask": "tasks", "load_tasks": "tasks", "select": "tasks",
    "stratified_sample": "tasks",
}

__all__ = sorted(_LAZY)
__getattr__, __dir__ = lazy_names(__name__, _LAZY)
