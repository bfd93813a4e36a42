"""The thesis's published SGPlan results, to print beside ours (data, copied from the thesis).

Tables 5 and 12 (task completion by task type and by split) and 13 (mean plan time in
seconds and plan length by task type), thesis section 4.1 and Appendix A, for the four
planners it ran: FF-X, FD-Classic, FD-Dijkstra's and FD-CEA, with a 10 s limit. A dash in
the thesis (no task solved, so no mean) is ``None`` here. These are the thesis's numbers,
on its own machine and task files, not measurements of sgkit's.
"""

from __future__ import annotations

TASK_TYPES = ("LoiL", "PaP", "SaP", "P2P", "PCoP", "PHeP", "PClP")
SPLITS = ("train", "validation", "test-seen", "test-unseen")

#: Thesis Table 5: task completion rate by task type, then the mean and (population)
#: standard deviation over the seven types.
TABLE_5 = {
    "FF-X":          (0.02, 0.16, 0.00, 0.16, 0.00, 0.00, 0.05, 0.06, 0.07),
    "FD-Classic":    (1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 0.00),
    "FD-Dijkstra's": (1.00, 0.99, 1.00, 0.86, 0.77, 0.67, 0.89, 0.88, 0.12),
    "FD-CEA":        (1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 1.00, 0.00),
}
TABLE_5_COLUMNS = TASK_TYPES + ("μ", "σ")

#: Thesis Table 12: task completion rate by split.
TABLE_12 = {
    "FF-X":          (0.07, 0.10, 0.08, 0.00),
    "FD-Classic":    (1.00, 1.00, 1.00, 1.00),
    "FD-Dijkstra's": (0.84, 0.98, 0.88, 0.86),
    "FD-CEA":        (1.00, 1.00, 1.00, 1.00),
}

#: Thesis Table 13: (mean plan time in s, mean plan length) by task type, over solved tasks.
TABLE_13 = {
    "FF-X":          ((9.18, 4.21), (3.14, 4.66), None, (3.62, 9.62), None, None,
                      (2.78, 6.66)),
    "FD-Classic":    ((0.39, 4.67), (0.56, 5.18), (0.74, 5.0), (0.51, 9.37), (1.13, 8.09),
                      (1.27, 8.53), (0.98, 7.59)),
    "FD-Dijkstra's": ((0.30, 4.23), (0.40, 5.17), (0.65, 5.0), (0.93, 9.19), (2.05, 7.28),
                      (2.16, 7.42), (1.33, 7.25)),
    "FD-CEA":        ((0.31, 5.25), (0.39, 5.24), (0.66, 5.0), (0.41, 9.62), (0.87, 8.36),
                      (0.81, 8.86), (0.71, 7.82)),
}

#: Our registry's counterpart of each thesis row (FF-X's strategy is enforced
#: hill-climbing with h_FF: sgkit's ``ehc``).
COUNTERPART = {"FF-X": "ehc", "FD-Classic": "fd-classic", "FD-Dijkstra's": "fd-dijkstra",
               "FD-CEA": "fd-cea"}

#: Taskography's published results (Agia et al., CoRL 2021), the JSON files under
#: ``benchmark/`` in the public ``taskography-api`` repository: test splits, per domain,
#: (success rate, mean planning time in s) for FD lama-first, FF and BFWS, and
#: (success rate, mean wall time in s) for PLOI and the hierarchical planner; ``None`` where
#: the paper reports no run. Their machine, limits and test problems, not ours.
TASKOGRAPHY_PLANNERS = ("FD lama-first", "FF", "BFWS", "PLOI", "hierarchical")
TASKOGRAPHY = {
    "taskographyv2tiny1": ((0.67, 2.96), (1.00, 0.19), (0.78, 0.90), (1.00, 0.59), (1.00, 0.54)),
    "taskographyv2medium1": ((0.79, 2.48), (1.00, 0.25), (0.77, 0.60), (1.00, 0.42), None),
    "taskographyv2tiny10": ((0.49, 7.68), (0.93, 7.04), (0.82, 0.57), (1.00, 0.96), (1.00, 0.81)),
    "taskographyv2medium10": ((0.51, 6.35), (0.91, 5.30), (0.77, 0.41), (1.00, 0.86),
                              (1.00, 0.78)),
    "taskographyv3tiny10bagslots10": ((0.44, 7.50), (0.27, 14.62), (0.55, 4.28), (1.00, 3.53),
                                      (1.00, 2.75)),
    "taskographyv3medium10bagslots10": ((0.37, 6.80), (0.22, 14.27), (0.70, 2.81),
                                        (1.00, 2.63), None),
    "taskographyv4medium5": ((0.54, 4.11), (0.63, 3.04), (0.57, 0.80), (0.76, 2.26),
                             (0.76, 2.89)),
    "taskographyv5medium5bagslots5": ((0.55, 3.31), (0.63, 4.81), (0.62, 0.67), (0.70, 6.26),
                                      (0.73, 5.02)),
}
