"""SGPlan: the thesis's scene graph planning benchmark, rebuilt (thesis 3.1.1-3.1.2).

120 real AI2-THOR rooms (``sgkit.scenegraph``), one PDDL domain written from thesis Table 4
(``domain``), objects sampled into the rooms (``scenes``), the seven task types of Table 3
(``tasks``), the four splits of Table 2 (``splits``) and the generator that makes the 7080
tasks as specs, problems and files (``generate``).

>>> spec = generate_tasks(seed=0, limit=1)[1]
>>> spec.id, spec.scene, spec.description
('train-pap-0000', 'FloorPlan412', 'put a SprayBottle in a Cabinet')
>>> len(task_problem(spec).objects)
38
"""

from .domain import DOMAIN_FILE, domain_text, item_classes, receptacle_classes, sgplan_domain
from .generate import (TaskCheck, TaskSpec, check_task, check_tasks, generate_tasks, make_spec,
                       read_index, task_folder, task_problem, task_scene, well_posed,
                       write_tasks)
from .scenes import instantiate
from .splits import SPLITS, TASK_COUNTS, eligible_floor_plans
from .tasks import TASK_TYPES, TaskType, describe, goal, options

__all__ = ["DOMAIN_FILE", "SPLITS", "TASK_COUNTS", "TASK_TYPES", "TaskCheck", "TaskSpec",
           "TaskType", "check_task", "check_tasks", "describe", "domain_text",
           "eligible_floor_plans", "generate_tasks", "goal", "instantiate", "item_classes",
           "make_spec", "options", "read_index", "receptacle_classes", "sgplan_domain",
           "task_folder", "task_problem", "task_scene", "well_posed", "write_tasks"]
