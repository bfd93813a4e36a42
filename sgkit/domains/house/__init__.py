"""Building-scale houses: the thesis's future work, in the spirit of Taskography.

Real AI2-THOR rooms joined by doors into houses of 200-400 items (``houses``), a
hierarchical PDDL domain where the robot moves between places and, through doors, between
rooms, carrying items in a bag of n slots (``domain``, ``sgkit/data/house/domain.pddl``),
the house as a PDDL problem (``problem``), Taskography's Rearrangement(k) and Courier(n, k)
tasks with train and test splits (``tasks``) and the files of the task set (``generate``).
:mod:`sgkit.scenegraph.prune` cuts these problems down to what a task needs.

>>> spec = generate_tasks(seed=0, limit=1)[1]
>>> spec.id, spec.moves
('train-rearrangement-2-000', (('book_4', 'bedroom2_bed_1'), ('handtowel_10', 'bedroom1_cabinet_1')))
>>> task_house(spec)
SceneGraph('train-house-00': 1 building, 6 room, 86 place, 76 receptacle, 310 object)
>>> len(task_problem(spec).objects)
544
"""

from .domain import DOMAIN_FILE, domain_text, house_domain
from .generate import check_task, house_generate_command, read_index, write_tasks
from .houses import ITEM_RANGE, ROLES, add_door, build_house, choose_rooms, make_house
from .problem import AGENT, house_problem
from .tasks import (HOUSES, SPLITS, TASK_TYPES, TASKS, TaskSpec, TaskType, generate_tasks,
                    make_spec, task_house, task_problem)

__all__ = ["AGENT", "DOMAIN_FILE", "HOUSES", "ITEM_RANGE", "ROLES", "SPLITS", "TASKS",
           "TASK_TYPES", "TaskSpec", "TaskType", "add_door", "build_house", "check_task",
           "choose_rooms", "domain_text", "generate_tasks", "house_domain",
           "house_generate_command", "house_problem", "make_house", "make_spec",
           "read_index", "task_house", "task_problem", "write_tasks"]
