"""Course assignments and their checkers: grading a student's code against sgkit's own.

The assignments are nbgrader notebooks: the source versions, with solutions and hidden
tests, are in the checkout's ``course/source/``, the instructor's held-out problems in
``course/instructor/`` (neither is part of this package), and the student versions in
``notebooks/assignments/``. Each graded cell calls a checker on the instructor's problems
(:func:`instructor`) and ends in ``report.grade(points, key)``: partial credit per case.

* assignment 1, h_add, HSP's heuristic (thesis 2.3): :func:`check_h_add`, against
  :class:`sgkit.heuristics.relaxation.HAdd`;
* assignment 2, greedy best-first search and enforced hill-climbing (2.3):
  :func:`check_search`, against :mod:`sgkit.search`'s ``gbfs`` and ``ehc``, every plan
  replayed by :func:`sgkit.validate.validate_plan`, expansions counted on the operators;
* assignment 3, a message-passing layer and PLOI's weighted cross-entropy (2.4.1b, 2.4.2a):
  :func:`check_message_passing` and :func:`check_ploi_loss`, against
  :class:`sgkit.learning.models.PLOIGNN` and :func:`sgkit.learning.loss.weighted_bce`;
* assignment 4, a small domain in PDDL (2.1.2): :func:`check_pddl_model`, against the
  instructor's reference domain;
* assignment 5, PLOI's incremental loop and greedy sufficient object sets (2.4.2a, 3.2.3):
  :func:`check_incremental` and :func:`check_sufficient`, against
  :func:`sgkit.learning.planners.incremental` and the greedy drops.

Every checker returns a :class:`Report`: a table of cases (expected, got, pass or fail, and a
hint naming the likely mistake). While the student's code runs, sgkit's own version of the
graded function refuses to run (:mod:`.guard`); missing grading data raises
:class:`MissingData`, naming what to fetch.
"""

from .heuristic_check import check_h_add
from .learning_check import check_message_passing, check_ploi_loss
from .pddl_check import check_pddl_model
from .ploi_check import check_incremental, check_sufficient
from .problems import MissingData, instructor
from .report import Case, Report
from .search_check import check_search

__all__ = ["Case", "MissingData", "Report", "check_h_add", "check_incremental",
           "check_message_passing", "check_pddl_model", "check_ploi_loss", "check_search",
           "check_sufficient", "instructor"]
