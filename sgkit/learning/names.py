"""The names the learning package answers to, without importing its code.

``sgkit plan`` builds its command line before it knows whether guidance is wanted, and the
modules that implement guidance import networkx and numpy (the action baselines, torch):
start-up time that an unguided plan must not pay. So the names and defaults live here,
and both the command line and the modules that implement them (``guidance``, ``planners``,
``actions``) read them from here: each list is written once.
"""

from __future__ import annotations

#: Object scorers (:func:`sgkit.learning.guidance.make_scorer`, thesis 2.4.2a, 3.2).
GUIDANCE = ("random", "knn", "gnn", "gat")
#: Table 9's baselines that score ground actions (:func:`sgkit.learning.actions.action_plan`).
ACTION_GUIDANCE = ("ag", "policy")
#: Ways to plan over object scores (:func:`sgkit.learning.planners.guided_plan`).
MODES = ("incremental", "one-shot", "top-k", "hierarchical", "agenda")
DEFAULT_MODE = "incremental"
#: PLOI's threshold decay (incremental, ag) and the one-shot threshold.
DEFAULT_GAMMA = 0.9
#: Objects kept by top-k.
DEFAULT_K = 50
