"""Course assignments and their checkers: grading a student's code against sgkit's own.

Each assignment notebook in ``notebooks/assignments/`` asks a student to implement one idea
of the thesis and ends by calling its checker, which runs the student's function on
problems the notebook never shows and compares it with sgkit's implementation:

* assignment 1, h_add, HSP's heuristic (thesis 2.3): :func:`check_h_add`, against
  :class:`sgkit.heuristics.relaxation.HAdd`;
* assignment 2, greedy best-first search and enforced hill-climbing (2.3):
  :func:`check_search`, against :mod:`sgkit.search`'s ``gbfs`` and ``ehc``, every plan
  replayed by :func:`sgkit.validate.validate_plan`;
* assignment 3, a message-passing layer and PLOI's weighted cross-entropy (2.4.1b, 2.4.2a):
  :func:`check_message_passing` and :func:`check_ploi_loss`, against
  :class:`sgkit.learning.models.PLOIGNN` and :func:`sgkit.learning.training.weighted_bce`.

Every checker returns a :class:`Report`: a table of cases (expected, got, pass or fail, and a
hint naming the likely mistake) with ``report.passed`` as the verdict. ``solutions`` holds
model answers; the tests fill them into the notebooks and check that they pass.
"""

from .heuristic_check import check_h_add
from .pddl_check import check_pddl_model
from .ploi_check import check_incremental, check_sufficient
from .problems import MissingData, instructor
from .learning_check import check_message_passing, check_ploi_loss
from .report import Case, Report
from .search_check import check_search

__all__ = ["Case", "Report", "check_h_add", "check_message_passing", "check_ploi_loss",
           "check_search"]
