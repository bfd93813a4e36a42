"""Tests for sgkit.scenegraph: the SceneGraph model, the class catalog and load_room.

Most checks run on real floor plan 1 (a test kitchen with 24 receptacles: 8 cabinets,
3 countertops, 8 drawers, a fridge, a microwave, 2 shelves and a sink basin).
"""

from __future__ import annotations

import math

import pytest

from sgkit.scenegraph import (AFFORDANCES, LAYERS, SceneGraph, affordances_of, floor_plans,
                              load_room, objects_for, receptacles_for, room_data,
                              scene_statistics, support_relation, task_room_types)
from sgkit.scenegraph.catalog import known_classes


@pytest.fixture
def kitchen() -> SceneGraph:
    return load_room(1)


def test_a_loaded_room_has_the_five_layers(kitchen):
    counts = {layer: len(nodes) for layer, nodes in kitchen.layers()}
    assert counts == {"building": 1, "room": 1, "place": 24, "receptacle": 24, "object": 0}
    assert [layer for layer, _ in kitchen.layers()] == list(LAYERS)
    room = kitchen["floorplan1"]
    assert (room["cls"], room["floor_plan"], room["split"]) == ("Kitchen", 1, "test")
    assert "Apple" in room["classes"]


def test_every_receptacle_hangs_from_its_own_place_in_the_room(kitchen):
    for rec in kitchen.nodes("receptacle"):
        place = kitchen.parent(rec)
        assert place == "place_" + rec
        assert kitchen.relation(place, rec) == "at"
        assert kitchen.parent(place) == "floorplan1"
        assert kitchen.relation("floorplan1", place) == "in room"
        assert len(kitchen[rec]["position"]) == 3


def test_places_stand_on_the_reachable_floor_and_edges_carry_distances(kitchen):
    floor = set(kitchen["floorplan1"]["floor"])
    for place in kitchen.nodes("place"):
        x, y, z = kitchen[place]["position"]
        assert (x, z) in floor and y == 0.0
    edge = kitchen.graph.edges["place_fridge_1", "fridge_1"]
    assert edge["distance"] == pytest.approx(math.dist((-1.0, 0.0, 1.0), (-2.1, 0.0, 1.09)))
    assert kitchen.distance("fridge_1", "place_fridge_1") == edge["distance"]


def test_ancestors_of_an_object_are_receptacle_place_room_building(kitchen):
    kitchen.add_object("apple_1", "Apple", "fridge_1")
    assert kitchen.ancestors("apple_1") == ["fridge_1", "place_fridge_1", "floorplan1", "building"]
    assert kitchen.relation("fridge_1", "apple_1") == "in"
    assert kitchen["apple_1"]["position"] == kitchen["fridge_1"]["position"]
    assert kitchen.ancestors("building") == []


def test_objects_stack_in_receptacle_objects(kitchen):
    kitchen.add_object("plate_1", "Plate", "countertop_1")
    kitchen.add_object("tomato_1", "Tomato", "plate_1")
    assert kitchen.relation("countertop_1", "plate_1") == "on"
    assert kitchen.relation("plate_1", "tomato_1") == "on"
    assert kitchen.ancestors("tomato_1")[:3] == ["plate_1", "countertop_1", "place_countertop_1"]
    assert kitchen.descendants("countertop_1") == ["plate_1", "tomato_1"]
    with pytest.raises(ValueError, match="'tomato_1' \\(Tomato\\) cannot hold"):
        kitchen.add_object("egg_1", "Egg", "tomato_1")


def test_descendants_of_the_building_are_everything_else(kitchen):
    kitchen.add_object("mug_1", "Mug", "cabinet_3")
    assert sorted(kitchen.descendants("building")) == sorted(set(kitchen) - {"building"})
    assert kitchen.descendants("mug_1") == []
    # breadth first: all places come before any receptacle
    below = kitchen.descendants("floorplan1")
    layers = [kitchen.layer_of(n) for n in below]
    assert layers == sorted(layers, key=LAYERS.index)


def test_support_closure_keeps_the_objects_and_what_supports_them(kitchen):
    kitchen.add_object("apple_1", "Apple", "fridge_1")
    kitchen.add_object("bowl_1", "Bowl", "shelf_1")
    kitchen.add_object("egg_1", "Egg", "bowl_1")
    kitchen.add_object("knife_1", "Knife", "drawer_2")
    closure = kitchen.support_closure(["apple_1", "egg_1"])
    assert set(closure) == {"apple_1", "fridge_1", "place_fridge_1", "egg_1", "bowl_1",
                            "shelf_1", "place_shelf_1", "floorplan1", "building"}
    assert closure.ancestors("egg_1") == kitchen.ancestors("egg_1")
    assert closure.relation("bowl_1", "egg_1") == "in"
    assert "knife_1" in kitchen and "knife_1" not in closure   # the original is untouched


def test_lookup_by_class_and_by_layer(kitchen):
    assert kitchen.by_class("Drawer") == [f"drawer_{i}" for i in range(1, 9)]
    assert kitchen.by_class("Cabinet") == [f"cabinet_{i}" for i in range(1, 9)]
    assert kitchen.by_class("Kitchen") == ["floorplan1"]
    assert kitchen.nodes("building") == ["building"]
    with pytest.raises(ValueError, match="unknown layer 'furniture'"):
        kitchen.nodes("furniture")


def test_affordances_come_from_the_class(kitchen):
    assert kitchen["fridge_1"]["affordances"] == {"openable"}
    assert kitchen["countertop_1"]["affordances"] == frozenset()
    apple = affordances_of("Apple")
    assert apple == {"pickupable", "heatable", "coolable", "cleanable", "sliceable"}
    assert "receptacle_object" in affordances_of("Mug")
    assert affordances_of("DeskLamp") == {"toggleable"}
    assert set().union(*(affordances_of(c) for c in ("Apple", "Mug", "Box", "DeskLamp"))) \
        == set(AFFORDANCES)


def test_move_reparents_an_object(kitchen):
    kitchen.add_object("mug_1", "Mug", "cabinet_1")
    kitchen.add_object("spoon_1", "Spoon", "mug_1")
    kitchen.move("mug_1", "microwave_1")
    assert kitchen.ancestors("spoon_1")[:2] == ["mug_1", "microwave_1"]
    assert kitchen["mug_1"]["position"] == kitchen["microwave_1"]["position"]
    assert kitchen.children("cabinet_1") == []
    with pytest.raises(ValueError, match="inside itself"):
        kitchen.move("mug_1", "mug_1")


def test_a_floor_lamp_stands_at_a_place():
    bedroom = load_room(301)
    place = bedroom.nodes("place")[0]
    bedroom.add_object("floorlamp_1", "FloorLamp", place)
    assert bedroom.relation(place, "floorlamp_1") == "at"
    assert bedroom.ancestors("floorlamp_1") == [place, "floorplan301", "building"]


def test_rooms_join_into_a_house_under_one_building():
    house = load_room(1)
    load_room(201, graph=house, prefix="lr_")
    house.connect_rooms("floorplan1", "lr_floorplan201", distance=4.0)
    assert house.nodes("room") == ["floorplan1", "lr_floorplan201"]
    assert house.adjacent_rooms("floorplan1") == ["lr_floorplan201"]
    assert house.graph.edges["lr_floorplan201", "floorplan1"]["distance"] == 4.0
    sofa = house.by_class("Sofa")[0]
    assert sofa.startswith("lr_")
    assert house.ancestors(sofa)[-2:] == ["lr_floorplan201", "building"]
    # adjacency is not support: the kitchen's descendants stay in the kitchen
    assert not any(n.startswith("lr_") for n in house.descendants("floorplan1"))


def test_compatibility_table():
    assert "Fridge" in receptacles_for("Apple")
    assert "Apple" in objects_for("Fridge")
    assert objects_for("CoffeeMachine") == ["Mug"]
    assert receptacles_for("DeskLamp") == []        # known, but not something one carries
    assert all(receptacles_for(c) for c in ("Apple", "Mug", "Pen", "Towel", "AppleSliced", "Pot"))
    for rec_class in {r["class"] for n in floor_plans() for r in room_data(n)["receptacles"]}:
        assert objects_for(rec_class), rec_class
        for obj_class in objects_for(rec_class):
            assert rec_class in receptacles_for(obj_class)
            assert "pickupable" in affordances_of(obj_class)
    assert support_relation("Drawer") == "in" and support_relation("Sofa") == "on"


def test_every_pickupable_class_fits_somewhere():
    pickupable = [c for c in sorted(known_classes()) if "pickupable" in affordances_of(c)]
    assert len(pickupable) > 50
    assert [c for c in pickupable if not receptacles_for(c)] == []


def test_every_class_found_in_a_room_is_known():
    for number in floor_plans():
        for cls in room_data(number)["classes"]:
            affordances_of(cls)                     # raises ValueError for an unknown class
    assert affordances_of("Faucet") == frozenset()   # in rooms, in no constants.py table


def test_task_room_types_follow_the_source():
    valid = task_room_types()
    assert valid["pick_heat_then_place_in_recep"] == ["Kitchen"]
    assert valid["look_at_obj_in_light"] == ["Bedroom", "LivingRoom"]
    assert len(valid) == 7


def test_unknown_names_are_clear_value_errors(kitchen):
    with pytest.raises(ValueError, match="unknown floor plan 31"):
        load_room(31)
    with pytest.raises(ValueError, match="unknown object class 'Unicorn'"):
        receptacles_for("Unicorn")
    with pytest.raises(ValueError, match="unknown object class 'Unicorn'"):
        objects_for("Unicorn")
    with pytest.raises(ValueError, match="unknown object class 'Unicorn'"):
        kitchen.add_object("u_1", "Unicorn", "fridge_1")
    with pytest.raises(ValueError, match="unknown receptacle 'oven_1'"):
        kitchen.add_object("apple_1", "Apple", "oven_1")
    with pytest.raises(ValueError, match="'floorplan1' is a room, not a receptacle"):
        kitchen.add_object("apple_1", "Apple", "floorplan1")
    with pytest.raises(ValueError, match="already has a node named 'fridge_1'"):
        kitchen.add_object("fridge_1", "Apple", "countertop_1")
    with pytest.raises(ValueError, match="'Apple' is not a receptacle class"):
        kitchen.add_receptacle("apple_9", "Apple", "place_fridge_1")
    with pytest.raises(ValueError, match="unknown room type 'Garage'"):
        floor_plans("Garage")


def test_scene_statistics_agree_with_the_loaded_rooms():
    stats = scene_statistics()
    assert list(stats.index) == ["Bathroom", "Bedroom", "Kitchen", "LivingRoom"]
    assert list(stats["floor plans"]) == [30, 30, 30, 30]
    kitchens = [len(load_room(n).nodes("receptacle")) for n in floor_plans("Kitchen")]
    assert stats.loc["Kitchen", "receptacles min"] == min(kitchens)
    assert stats.loc["Kitchen", "receptacles max"] == max(kitchens)
    assert stats.loc["Kitchen", "receptacles mean"] == round(sum(kitchens) / 30, 1)
    assert (stats["receptacles min"] <= stats["receptacles mean"]).all()
