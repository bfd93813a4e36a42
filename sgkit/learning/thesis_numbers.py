"""The thesis's published learning results (section 4.2, Tables 7-11), as data.

They are printed beside sgkit's own measurements by the experiment scripts in
``benchmarks/`` and by the notebooks, always labelled as the thesis's numbers: they were
measured with other code on other hardware, so only their shape compares, not their seconds.
Each table maps a row (a method, as the thesis names it) to its columns.
"""

from __future__ import annotations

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
