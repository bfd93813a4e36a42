"""The four SGPlan splits and their task counts: thesis Table 2.

*Train*, *validation* and *test seen* are made on ALFWorld's train floor plans, each task
with its own sampled placement of the objects, so validation and test-seen tasks reuse the
train rooms with new object placements. *Test unseen* uses only the test floor plans, which
no other split touches (thesis 3.1.1).

A task type is made only in the room types ALFWorld allows it in (heating and cooling in
kitchens, cleaning in kitchens and bathrooms, ...; ``task_room_types`` of the imported
tables) and only in floor plans that have what it needs (a lamp, a microwave, ...).
"""

from __future__ import annotations

from functools import cache

from ...scenegraph import floor_plans, task_room_types
from .tasks import TASK_TYPES, possible_in

SPLITS = ("train", "validation", "test-seen", "test-unseen")
SCENE_SPLIT = {"train": "train", "validation": "train", "test-seen": "train",
               "test-unseen": "test"}

# Thesis Table 2: tasks per split and type (columns in the order of TASK_TYPES). The table's
# total row gives PCoP 984, but its cells add up to 994, as the split totals (7080) need.
TASK_COUNTS = {
    "train":       dict(LoiL=692, PaP=988, SaP=988, P2P=1063, PCoP=892, PHeP=893, PClP=858),
    "validation":  dict(LoiL=19, PaP=46, SaP=0, P2P=45, PCoP=28, PHeP=25, PClP=37),
    "test-seen":   dict(LoiL=29, PaP=46, SaP=34, P2P=33, PCoP=38, PHeP=34, PClP=37),
    "test-unseen": dict(LoiL=54, PaP=30, SaP=33, P2P=24, PCoP=36, PHeP=42, PClP=36),
}


def check_split(split: str) -> str:
    if split not in TASK_COUNTS:
        raise ValueError(f"unknown split {split!r}; splits are {', '.join(SPLITS)}")
    return split


@cache
def eligible_floor_plans(split: str, code: str) -> tuple[int, ...]:
    """The floor plans a task of type ``code`` in ``split`` may be made in, ascending."""
    rooms = task_room_types()[TASK_TYPES[code].alfworld]
    return tuple(n for room in rooms for n in floor_plans(room, SCENE_SPLIT[check_split(split)])
                 if possible_in(code, n))
