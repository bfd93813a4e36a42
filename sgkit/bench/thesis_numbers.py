"""The thesis's published results, to print beside ours (data, copied from the thesis).

These are the thesis's numbers, measured with other code on other hardware and task files,
not measurements of sgkit's: they are printed beside ours, always labelled as the thesis's,
and only their shape compares, not their seconds. Each table maps a row (a planner or a
method, as the thesis names it) to its columns.

* SGPlan (section 4.1, Appendix A): Tables 5 and 12 (task completion by task type and by
  split) and 13 (mean plan time and plan length by task type) for the four planners it
  ran, FF-X, FD-Classic, FD-Dijkstra's and FD-CEA, with a 10 s limit; a dash in the thesis
  (no task solved, so no mean) is ``None`` here. Then Taskography's published results.
* Learning to plan (section 4.2): Tables 7-11 and Figure 19's two stated points.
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


# --- learning to plan (section 4.2, Tables 7-11) -------------------------------------------

# Thesis Table 7 (4.2.1), Blocks test of over a hundred blocks: time (s) per problem, named
# by its object count as in the thesis (two problems have 136; the second is "136 objects
# (2)"), then the thesis's mean and standard deviation rows as printed. (The ten random
# guidance times as printed average 30.50, not the 20.503 of its mean row.)
TABLE_7: dict[str, dict[str, float]] = {
    "112 objects": {"Random Guidance": 20.034, "PLOI": 0.298},
    "126 objects": {"Random Guidance": 15.736, "PLOI": 0.411},
    "131 objects": {"Random Guidance": 16.323, "PLOI": 0.531},
    "135 objects": {"Random Guidance": 28.717, "PLOI": 0.469},
    "136 objects": {"Random Guidance": 29.170, "PLOI": 0.524},
    "136 objects (2)": {"Random Guidance": 35.765, "PLOI": 0.343},
    "138 objects": {"Random Guidance": 44.388, "PLOI": 0.411},
    "139 objects": {"Random Guidance": 22.727, "PLOI": 0.717},
    "140 objects": {"Random Guidance": 45.021, "PLOI": 0.312},
    "152 objects": {"Random Guidance": 47.144, "PLOI": 0.660},
    "Mean": {"Random Guidance": 20.503, "PLOI": 0.468},
    "Standard Deviation": {"Random Guidance": 11.412, "PLOI": 0.135},
}

# Thesis Table 8 (4.2.1): time (s) per problem of the GNN trained on sufficient object sets
# cut at the top 100 and at the top 50 objects, then its mean and standard deviation rows.
# The top-50 times are Table 7's PLOI times for the same problems.
TABLE_8: dict[str, dict[str, float]] = {
    "126 objects": {"Trained with Top 100 Objects": 3.812, "Trained with Top 50 Objects": 0.411},
    "136 objects": {"Trained with Top 100 Objects": 2.536, "Trained with Top 50 Objects": 0.343},
    "138 objects": {"Trained with Top 100 Objects": 2.898, "Trained with Top 50 Objects": 0.411},
    "152 objects": {"Trained with Top 100 Objects": 5.336, "Trained with Top 50 Objects": 0.660},
    "Mean": {"Trained with Top 100 Objects": 3.646, "Trained with Top 50 Objects": 0.456},
    "Standard Deviation": {"Trained with Top 100 Objects": 1.081,
                           "Trained with Top 50 Objects": 0.121},
}

# Thesis Figure 19 (4.2.1) is a plot without a table; its text gives two of the GNN's points:
# one top-K attempt solves 50% of the problems with K = 30 objects and all of them from
# K = 50 (K counts every object kept). Random sampling solves nothing under K = 100.
FIGURE_19_GNN: dict[int, float] = {30: 0.5, 50: 1.0}

# Thesis Table 9 (4.2.2), Blocks test of 15-55 blocks, transposed: method -> time (s),
# time std (s), failure rate. The thesis's "FD" is Fast Downward on the full problem.
TABLE_9: dict[str, dict[str, float]] = {
    "FD": {"time": 7.47, "time_std": 0.07, "fail": 0.00},
    "RAND": {"time": 49.99, "time_std": 15.80, "fail": 0.00},
    "K-NN": {"time": 0.52, "time_std": 0.06, "fail": 0.00},
    "POLICY": {"time": 7.25, "time_std": 0.77, "fail": 0.70},
    "ILP AG": {"time": 2.33, "time_std": 0.04, "fail": 0.00},
    "GNN AG": {"time": 52.95, "time_std": 27.68, "fail": 0.20},
    "PLOI": {"time": 0.34, "time_std": 0.11, "fail": 0.00},
    "PLOI 1-SHOT": {"time": 0.25, "time_std": 0.05, "fail": 0.50},
    "GAT": {"time": 0.34, "time_std": 0.11, "fail": 0.00},
    "GAT-REGR": {"time": 0.21, "time_std": 0.01, "fail": 0.20},
    "GAT-SPATIAL": {"time": 0.32, "time_std": 0.12, "fail": 0.00},
}

# sgkit's method names for the rows of Tables 9-11 (as the experiment script and notebook 10
# call them), in the thesis's order, each with the name the thesis gives the row.
THESIS_NAMES: dict[str, str] = {
    "plain planner": "FD",
    "plain FD": "FD",
    "random": "RAND",
    "K-NN": "K-NN",
    "policy": "POLICY",
    "GNN AG": "GNN AG",
    "PLOI": "PLOI",
    "PLOI one-shot": "PLOI 1-SHOT",
    "GAT": "GAT",
    "GAT-Regr (one-shot)": "GAT-REGR",
    "GAT-Spatial": "GAT-SPATIAL",
}

# Thesis Table 10 (4.2.2): plan time (s) per test problem T1-T10, then mean and std over
# the solved ones; a problem the model failed on ("-" in the thesis) has no entry.
TABLE_10: dict[str, dict[str, float]] = {
    "PLOI": {"T1": 0.20, "T2": 0.26, "T3": 0.34, "T4": 0.50, "T5": 0.41, "T6": 0.37,
             "T7": 0.55, "T8": 0.22, "T9": 0.22, "T10": 0.35, "mean": 0.34, "std": 0.11},
    "PLOI 1-SHOT": {"T1": 0.20, "T2": 0.26, "T8": 0.22, "T9": 0.22, "T10": 0.35,
                    "mean": 0.25, "std": 0.05},
    "GAT": {"T1": 0.20, "T2": 0.26, "T3": 0.34, "T4": 0.50, "T5": 0.41, "T6": 0.37,
            "T7": 0.55, "T8": 0.22, "T9": 0.22, "T10": 0.35, "mean": 0.34, "std": 0.11},
    "GAT-REGR": {"T1": 0.17, "T2": 0.22, "T3": 0.24, "T4": 0.24, "T5": 0.27, "T8": 0.22,
                 "T9": 0.01, "T10": 0.31, "mean": 0.21, "std": 0.01},
    "GAT-SPATIAL": {"T1": 0.18, "T2": 0.26, "T3": 0.30, "T4": 0.50, "T5": 0.37, "T6": 0.37,
                    "T7": 0.51, "T8": 0.22, "T9": 0.11, "T10": 0.35, "mean": 0.32, "std": 0.12},
}

# Thesis Table 11 (4.2.2): plan length per test problem T1-T10, then mean and std over the
# solved ones; failures have no entry, as in TABLE_10.
TABLE_11: dict[str, dict[str, float]] = {
    "PLOI": {"T1": 34, "T2": 28, "T3": 52, "T4": 64, "T5": 56, "T6": 52, "T7": 64, "T8": 26,
             "T9": 28, "T10": 52, "mean": 45.6, "std": 14.31},
    "PLOI 1-SHOT": {"T1": 34, "T2": 28, "T8": 26, "T9": 28, "T10": 52,
                    "mean": 33.6, "std": 9.58},
    "GAT": {"T1": 34, "T2": 28, "T3": 52, "T4": 64, "T5": 56, "T6": 52, "T7": 64, "T8": 26,
            "T9": 28, "T10": 52, "mean": 45.6, "std": 14.31},
    "GAT-REGR": {"T1": 26, "T2": 24, "T3": 30, "T4": 32, "T5": 36, "T8": 26, "T9": 5,
                 "T10": 48, "mean": 28.38, "std": 11.38},
    "GAT-SPATIAL": {"T1": 30, "T2": 26, "T3": 48, "T4": 60, "T5": 50, "T6": 50, "T7": 60,
                    "T8": 26, "T9": 16, "T10": 52, "mean": 41.8, "std": 14.28},
}
