"""nbgrader's configuration for the sgkit course (run nbgrader from this folder).

The assignments' source versions, with solutions and hidden tests, are in ``source/``; the
held-out problems the graded cells run on are in ``instructor/``, which the checkers find
through ``$SGKIT_INSTRUCTOR`` (set here, so ``nbgrader autograde`` passes it to the kernels).
Students get ``release/`` (``nbgrader generate_assignment``), never these two folders.
"""

import os
from pathlib import Path

c = get_config()  # noqa: F821 (nbgrader defines it)

HERE = Path(__file__).resolve().parent
os.environ.setdefault("SGKIT_INSTRUCTOR", str(HERE / "instructor"))

c.CourseDirectory.course_id = "sgkit"
c.CourseDirectory.root = str(HERE)
c.ClearSolutions.code_stub = {"python": 'raise NotImplementedError("your code here")'}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
c.Execute.timeout = 600
c.Execute.kernel_name = "python3"
