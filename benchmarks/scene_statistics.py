"""How big are sgkit's scenes? The numbers behind the README's scene-statistics table.

The thesis's argument (sections 3.1.1 and 4.2) is that planning time grows with the number
of objects a problem holds, most of which a task does not need. This script measures that
size at each level, from the same generators the benchmark uses:

* **rooms**: the 120 imported AI2-THOR floor plans, per room type (receptacles, classes);
* **SGPlan tasks**: items placed in each scene, PDDL objects per problem (all 7080 tasks)
  and ground operators per problem (a seeded sample per room type: grounding is the cost);
* **houses**: items per house, PDDL objects, and ground operators before and after the
  SCRUB-style pruning of :mod:`sgkit.scenegraph.prune` (a sample of tasks).

Run ``python benchmarks/scene_statistics.py`` (``--sample`` sets the grounding sample);
it writes ``benchmarks/scene_statistics.md``, which the README quotes.
"""

from __future__ import annotations

import argparse
import random
import shlex
import sys
from datetime import datetime
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from sgkit.bench.reports import markdown
from sgkit.domains import house, sgplan
from sgkit.grounding import ground
from sgkit.scenegraph import prune
from sgkit.scenegraph.catalog import room_type_of
from sgkit.scenegraph.rooms import scene_statistics

HERE = Path(__file__).resolve().parent


def sgplan_table(sample: int, seed: int) -> pd.DataFrame:
    """Per room type: tasks, and per task the scene's items, receptacles, PDDL objects and
    (on ``sample`` tasks of each room type) ground operators."""
    specs = sgplan.generate_tasks(seed=0)
    by_room: dict[str, list] = {}
    for spec in specs:
        by_room.setdefault(room_type_of(spec.floor_plan), []).append(spec)
    rng = random.Random(seed)
    domain = sgplan.sgplan_domain()
    rows = []
    chosen = [(room, spec) for room, group in sorted(by_room.items())
              for spec in rng.sample(group, min(sample, len(group)))]
    for room, spec in tqdm(chosen, desc="grounding SGPlan tasks"):
        scene = sgplan.task_scene(spec)
        problem = sgplan.task_problem(spec, scene)
        rows.append({"room type": room, "items": len(scene.nodes("object")),
                     "receptacles": len(scene.nodes("receptacle")),
                     "operators": len(ground(domain, problem).operators)})
    grounded = pd.DataFrame(rows).groupby("room type")
    everything = pd.DataFrame({"room type": [room_type_of(s.floor_plan) for s in specs],
                               "objects": [s.objects for s in specs]}).groupby("room type")
    return pd.DataFrame({
        "tasks": everything.size(),
        "items per scene": grounded["items"].mean().round(1),
        "receptacles per scene": grounded["receptacles"].mean().round(1),
        "PDDL objects mean": everything["objects"].mean().round(1),
        "PDDL objects max": everything["objects"].max(),
        "ground operators mean": grounded["operators"].mean().round(0),
        "ground operators max": grounded["operators"].max(),
    })


def house_table(sample: int, seed: int) -> pd.DataFrame:
    """Per house task type: items per house, PDDL objects and ground operators of the full
    problem and of the pruned one, on ``sample`` tasks of each type."""
    specs = house.generate_tasks(seed=0)
    rng = random.Random(seed)
    domain = house.house_domain()
    by_type: dict[str, list] = {}
    for spec in specs:
        by_type.setdefault(spec.task_type, []).append(spec)
    chosen = [spec for _, group in sorted(by_type.items())
              for spec in rng.sample(group, min(sample, len(group)))]
    rows = []
    for spec in tqdm(chosen, desc="grounding house tasks"):
        problem = house.task_problem(spec)
        pruned = prune.prune(problem, domain)
        full_ops = len(ground(domain, problem).operators)
        pruned_ops = len(ground(domain, pruned).operators)
        rows.append({"task type": spec.task_type,
                     "items": len(house.task_house(spec).nodes("object")),
                     "objects": len(problem.objects), "operators": full_ops,
                     "pruned objects": len(pruned.objects), "pruned operators": pruned_ops,
                     "fewer operators": full_ops / max(1, pruned_ops)})
    grouped = pd.DataFrame(rows).groupby("task type", sort=False)
    table = grouped.mean().round(1)
    table.insert(0, "tasks sampled", grouped.size())
    table["fewer operators"] = table["fewer operators"].map(lambda x: f"{x:.0f}x")
    return table


def page(sample: int, seed: int) -> str:
    command = shlex.join(["python", "benchmarks/scene_statistics.py", *sys.argv[1:]])
    return "\n".join([
        "# Scene statistics",
        "",
        f"Written by `{command}` on {datetime.now():%Y-%m-%d %H:%M}.",
        "",
        "## The 120 AI2-THOR rooms (`data/sgplan/scenes/`)",
        "",
        markdown(scene_statistics(), digits=1, corner="room type"),
        "",
        f"## SGPlan tasks (seed 0; items, receptacles and ground operators on {sample} "
        "tasks per room type, PDDL objects on all)",
        "",
        "*Items* are the movable objects placed in the scene; a problem's PDDL objects add "
        "receptacles, places, the agent and class objects.",
        "",
        markdown(sgplan_table(sample, seed), digits=1, corner="room type"),
        "",
        f"## Houses (seed 0; {sample} tasks per task type)",
        "",
        "Ground operators of the full problem and of the problem after "
        "`sgkit prune` (SCRUB-style: what the goal's objects need).",
        "",
        markdown(house_table(sample, seed), digits=1, corner="task type"),
        "",
    ])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", type=int, default=10,
                        help="tasks grounded per room type / house task type (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sample")
    parser.add_argument("--out", type=Path, default=HERE / "scene_statistics.md")
    args = parser.parse_args(argv)
    args.out.write_text(page(args.sample, args.seed))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
