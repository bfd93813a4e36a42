"""Tests for scripts/import_alfworld_scenes.py and the committed data/sgplan/scenes/.

The round trip re-imports the alfworld==0.4.2 wheel that `make test` caches and demands the
committed files byte for byte; the other tests check the imported data against what the
source says about it (120 floor plans, 30 per room type, ALFWorld's train/test floor plans).
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.scenegraph import catalog
from sgkit.scenegraph.rooms import floor_cells, room_data

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "import_alfworld_scenes.py"
WHEELS = sorted((ROOT / ".cache" / "wheels").glob("alfworld-0.4.2-*.whl"))
RANGES = {"Kitchen": range(1, 31), "LivingRoom": range(201, 231),
          "Bedroom": range(301, 331), "Bathroom": range(401, 431)}


def _script_module():
    spec = importlib.util.spec_from_file_location("import_alfworld_scenes", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(not WHEELS, reason="alfworld wheel not cached: run `make test`")
def test_reimport_is_byte_identical_to_committed_data(tmp_path):
    subprocess.run([sys.executable, str(SCRIPT), "--wheel", str(WHEELS[0]), "--out", str(tmp_path)],
                   check=True, capture_output=True, text=True)
    fresh = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    committed = {p.name: p.read_bytes() for p in catalog.SCENES_DIR.iterdir()}
    assert sorted(fresh) == sorted(committed)
    assert [name for name in fresh if fresh[name] != committed[name]] == []


def test_constants_are_read_as_data_statement_by_statement():
    source = ("A = list(range(1, 3))\nA.extend([7])\nB = {'x': {1}, 'y': range(2)}\n"
              "B['z'] = B['x']\ndel B['x']\nC = os.getcwd()\nD = sorted(A)\n")
    env = _script_module().read_constants(source, {"A", "B"})
    assert env == {"A": [1, 2, 7], "B": {"y": range(0, 2), "z": {1}}}


def test_code_in_a_wanted_constant_is_refused():
    module = _script_module()
    with pytest.raises(ValueError, match="not a data expression: sorted"):
        module.read_constants("D = sorted([2, 1])\n", {"D"})
    with pytest.raises(ValueError, match="defines none of"):
        module.read_constants("A = 1\n", {"A", "B"})


def test_written_json_is_canonical():
    dumps = _script_module().dumps
    value = {"b": [1.5, 2], "a": [{"y": 1, "x": "long" * 30}] * 2}
    text = dumps(value)
    assert json.loads(text) == value
    assert text.index('"a"') < text.index('"b"')
    assert max(map(len, text.splitlines())) <= 201


def test_120_floor_plans_30_of_each_room_type():
    files = sorted(int(p.stem.removeprefix("FloorPlan"))
                   for p in catalog.SCENES_DIR.glob("FloorPlan*.json"))
    assert files == catalog.floor_plans()
    assert len(files) == 120
    for room_type, numbers in RANGES.items():
        assert catalog.floor_plans(room_type) == list(numbers)
        assert {catalog.room_type_of(n) for n in numbers} == {room_type}


def test_splits_are_disjoint_cover_all_and_have_every_room_type():
    train, test = catalog.floor_plans(split="train"), catalog.floor_plans(split="test")
    assert train and test
    assert not set(train) & set(test)
    assert sorted(train + test) == catalog.floor_plans()
    for room_type in RANGES:
        assert catalog.floor_plans(room_type, "train") and catalog.floor_plans(room_type, "test")
    assert catalog.split_of(1) == "test" and catalog.split_of(30) == "train"


def test_split_and_room_types_agree_with_the_source_comments():
    # constants.py: "Test Kitchens (6/30)", likewise for the other three room types
    for room_type in RANGES:
        assert len(catalog.floor_plans(room_type, "test")) == 6


def test_every_receptacle_has_a_position_and_a_reachable_place():
    for number in catalog.floor_plans():
        data = room_data(number)
        floor = set(floor_cells(data["floor"]))
        assert data["receptacles"], number
        names = [r["name"] for r in data["receptacles"]]
        assert len(set(names)) == len(names)
        for rec in data["receptacles"]:
            assert len(rec["position"]) == 3 and all(isinstance(v, float) for v in rec["position"])
            x, z, rotation, horizon = rec["place"]
            assert (x, z) in floor, (number, rec["name"])
            assert rotation in (0, 90, 180, 270) and horizon in (-30, 0, 30)
            assert catalog.is_receptacle_class(rec["class"])


def test_sink_basins_take_their_class_from_the_last_id_part():
    sinks = [r for r in room_data(1)["receptacles"] if r["thor_id"].startswith("Sink|")]
    assert [r["class"] for r in sinks] == ["SinkBasin"]
    assert sinks[0]["position"] == [-1.9, 0.97, -1.5]

