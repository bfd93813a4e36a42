"""Learning to plan: object importance with graph neural networks (thesis 2.4.2a, 3.2, 4.2).

A classical planner slows down exponentially with objects that play no part in the task
(thesis Figure 12). PLOI (Silver, Chitnis et al., 2021) trains a GNN to score each object's
importance and plans on the objects that score high; the thesis adds a graph attention
network that also scores relations, better labels from a regression planner, and spatial
attributes. The package, one idea per module:

* ``graphs``: a problem as PLOI's object graph (Figure 9), with spatial attributes (3.2.4),
  goal variables as nodes (for existential goals), and the vocabulary of types and
  predicates a model was trained on.
* ``models``: PLOI's encode-process-decode GNN and the thesis's GAT (3.2.2).
* ``scorer``: what object and action scorers share: samples, the training recipe (Adam,
  early stopping; :class:`~.scorer.TrainConfig`) and checkpoint writing and reading.
* ``training``: the object scorers (PLOI's GNN, the GAT) and their training.
* ``loss``: the thesis's weighted cross-entropy, and a policy's choice loss.
* ``checkpoints``: checkpoints written and read with torch, with the digest of the weights.
* ``threads``: torch on one thread for small graphs, seeded runs that repeat exactly.
* ``labels``: what to train on: greedy sufficient object sets, regression and plan labels.
* ``inference``: a checkpoint's object scores on numpy, so ``sgkit plan`` never imports
  torch (issue 14: a guided plan in under a second, whole process included).
* ``guidance``: scorers over objects: the trained models, random guidance, K-NN to the goal.
* ``planners``: planning over scores: incremental (PLOI's gamma schedule), one-shot, top-K,
  rooms first, the goal agenda, all driven by one ``GuideOptions``.
* ``actions``: Table 9's baselines that score ground actions: GNN action grounding and a
  policy cloned from plans.
* ``layers``: GCN, R-GCN, GAT and message passing written out, for notebook 06.
* ``suites``: the Blocks train/test suites of the thesis's experiments, PDDLGym folders
  and the imported Taskography domains (first 30 train problems to learn, 10 to test).

Running these planners side by side on test problems, with peer planners (Fast Downward)
as rows or as PLOI's inner planner, is the experiment harness's job
(:mod:`sgkit.bench.experiments`, a layer above this package, which never imports it); the
thesis's published Tables 7-11 are in :mod:`sgkit.bench.thesis_numbers`.
"""
