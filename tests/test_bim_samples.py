"""The shared real-world samples (../shared/bim-samples, read-only): storeys, rooms, families,
footprint sanity and the IFC -> scene JSON round trip.

Each IFC is triangulated once per session (module fixtures, cache in a tmp folder); the
expected values were checked against the samples' README and the files themselves.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

import bimnav
from bimtools import area, assert_core_rings, check_native, sample

EXPECTED = {
    "duplex.ifc": {
        "storeys": [("T/FDN", -1.25), ("Level 1", 0.0), ("Level 2", 3.1), ("Roof", 6.0)],
        "rooms": {
            "Level 1": {"A101", "A102", "A103", "A104", "A105", "B101", "B102", "B103", "B104", "B105"},
            "Level 2": {"A201", "A202", "A203", "A204", "A205", "B201", "B202", "B203", "B204", "B205"},
            "Roof": {"R301"},
        },
        "long_names": {"A102": "Living Room", "A103": "Kitchen", "B202": "Bedroom 1"},
        "ground": "Level 1",
        "families": {"M_Sofa": 4, "M_Table-Coffee": 6, "M_Base Cabinet-Double Door & 2 Drawer": 16},
        "walls": "Basic Wall",
    },
    "SampleHouse4.ifc": {  # millimetre project units
        "storeys": [("Ground Floor", 0.0), ("Roof", 2.5)],
        "rooms": {"Ground Floor": {"1 - Living room", "2 - Bedroom", "3 - Entrance hall"}, "Roof": {"4 - Roof"}},
        "long_names": {"1 - Living room": "Living room", "2 - Bedroom": "Bedroom"},
        "ground": "Ground Floor",
        "families": {
            "Chair - Dining": 6, "Furniture_Chair_Viper": 2, "Furniture_Desk": 1, "Furniture_Couch_Viper": 1,
            "Furniture_Piano": 1, "Furniture_Bed": 1, "Furniture_Table_Coffee": 1,
            "Furniture_Table_Dining_w-Chairs_Rectangular": 1,
        },
        "walls": "Basic Wall",
    },
    "AC20-FZK-Haus.ifc": {
        "storeys": [("Erdgeschoss", 0.0), ("Dachgeschoss", 2.7)],
        "rooms": {"Erdgeschoss": {"1", "2", "3", "4", "5", "6"}, "Dachgeschoss": {"7"}},
        "long_names": {"1": "Flur", "2": "Buero", "3": "Bad", "4": "Schlafzimmer", "5": "Wohnen", "6": "Küche", "7": "Galerie"},
        "ground": "Erdgeschoss",
        "families": {"Leichtbeton 102890359 300": 4, "Leichtbeton 102890359 240": 5, "IfcStair": 1},
        "walls": "Leichtbeton 102890359 300",
    },
    "tested_sample_project.ifc": {
        "storeys": [("Nivel 1", 0.0), ("Nivel 2", 3.0)],
        "rooms": {"Nivel 1": set(), "Nivel 2": set()},
        "long_names": {},
        "ground": "Nivel 1",
        "families": {"M_Chair-Breuer": 28, "M_Table-Dining Round w Chairs": 7},
        "walls": "Muro básico",
    },
}
FAST = ["duplex.ifc", "SampleHouse4.ifc", "AC20-FZK-Haus.ifc"]
SLOW = pytest.param("tested_sample_project.ifc", marks=pytest.mark.slow)
ALL = [*FAST, SLOW]


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("bimcache")


@pytest.fixture(scope="module")
def loaded(cache_dir):
    """name -> Building, each loaded (and triangulated) once for the whole module."""
    out: dict[str, bimnav.Building] = {}

    def get(name: str) -> bimnav.Building:
        if name not in out:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", bimnav.bim.BimWarning)
                out[name] = bimnav.load(sample(name), cache=cache_dir, progress=False)
        return out[name]

    return get


@pytest.mark.parametrize("name", ALL)
def test_storey_names_and_elevations(loaded, name):
    b = loaded(name)
    got = [(s.name, s.elevation) for s in b.storeys]
    want = EXPECTED[name]["storeys"]
    assert [n for n, _ in got] == [n for n, _ in want]
    assert [e for _, e in got] == pytest.approx([e for _, e in want], abs=1e-6)
    assert b.skipped == []


@pytest.mark.parametrize("name", ALL)
def test_room_names(loaded, name):
    b = loaded(name)
    for storey, names in EXPECTED[name]["rooms"].items():
        assert {r.name for r in b.storey(storey).rooms} == names
    long_names = {r.name: r.long_name for s in b.storeys for r in s.rooms}
    for room, long_name in EXPECTED[name]["long_names"].items():
        assert long_names[room] == long_name


@pytest.mark.parametrize("name", ALL)
def test_family_counts_on_the_ground_storey(loaded, name):
    ground = loaded(name).storey(EXPECTED[name]["ground"])
    fams = ground.families()
    for family, count in EXPECTED[name]["families"].items():
        assert fams.get(family) == count, (family, fams)
    assert fams.get(EXPECTED[name]["walls"], 0) >= 3
    classes = {o.ifc_class for o in ground.objects}
    assert not classes & {"IfcSpace", "IfcOpeningElement", "IfcSlab", "IfcCovering", "IfcAnnotation", "IfcSite", "IfcDoor"}


@pytest.mark.parametrize("name", ALL)
def test_footprints_are_valid_and_inside_the_storey_bounds(loaded, name):
    b = loaded(name)
    for s in b.storeys:
        if not s.objects:
            continue
        xmin, ymin, xmax, ymax = s.bounds
        for o in s.objects:
            assert_core_rings(o.footprint, f"{name} {s.name} {o.id}")
            xy = np.concatenate(o.footprint)
            assert xy[:, 0].min() >= xmin and xy[:, 0].max() <= xmax
            assert xy[:, 1].min() >= ymin and xy[:, 1].max() <= ymax
            assert o.z_range[0] <= s.floor + 0.3 <= o.z_range[1] + 1e-9, "plane cut must cross the element"
        for r in s.rooms:
            assert_core_rings(r.footprint, f"{name} {s.name} room {r.name}")
        check_native(s.footprints())
    assert b.bounds[0] <= min(s.bounds[0] for s in b.storeys if s.bounds)


@pytest.mark.parametrize("name", ALL)
def test_walls_are_long_and_thin(loaded, name):
    walls = [o for s in loaded(name).storeys for o in s.objects if o.ifc_class.startswith("IfcWall")]
    assert walls
    for w in walls:
        rect = shapely.union_all([Polygon(r) for r in w.footprint]).minimum_rotated_rectangle
        xy = np.asarray(rect.exterior.coords)[:4]
        short, long = sorted([np.linalg.norm(xy[1] - xy[0]), np.linalg.norm(xy[2] - xy[1])])
        assert short <= 0.7 and long >= 3 * short, (w.name, short, long)


@pytest.mark.parametrize("name", ["duplex.ifc", "SampleHouse4.ifc"])
def test_furniture_stands_in_rooms(loaded, name):
    for s in loaded(name).storeys:
        if not s.rooms:
            continue
        rooms = shapely.union_all([Polygon(r) for rm in s.rooms for r in rm.footprint]).buffer(0.5)
        for o in s.objects:
            if o.ifc_class.startswith("IfcFurn"):
                assert rooms.contains(shapely.union_all([Polygon(r) for r in o.footprint])), o.name
                assert o.room in {r.name for r in s.rooms}, o.name


@pytest.mark.parametrize("name", ALL)
def test_scene_json_round_trip_gives_the_same_footprints(loaded, name, tmp_path):
    b = loaded(name)
    out = tmp_path / "scene.json"
    b.to_json(out)
    j = bimnav.load(out)
    assert [s.name for s in j.storeys] == [s.name for s in b.storeys]
    for s1, s2 in zip(b.storeys, j.storeys):
        assert s2.elevation == s1.elevation and s2.floor == s1.floor
        assert [(o.id, o.family, o.room, o.ifc_class, o.name) for o in s1.objects] == [
            (o.id, o.family, o.room, o.ifc_class, o.name) for o in s2.objects
        ]
        for o1, o2 in zip(s1.objects, s2.objects):
            assert len(o1.footprint) == len(o2.footprint)
            assert all(np.array_equal(a, c) for a, c in zip(o1.footprint, o2.footprint))
        assert [(r.name, r.long_name) for r in s1.rooms] == [(r.name, r.long_name) for r in s2.rooms]
        assert s1.bounds == s2.bounds
    assert j.families() == b.families()


def test_millimetre_file_gives_metres(loaded):
    ground = loaded("SampleHouse4.ifc").storey("Ground Floor")
    xmin, ymin, xmax, ymax = ground.bounds
    assert 8 < xmax - xmin < 30 and 3 < ymax - ymin < 30  # a house, not a 10 km one
    piano = next(o for o in ground.objects if o.family == "Furniture_Piano")
    rect = shapely.union_all([Polygon(r) for r in piano.footprint]).minimum_rotated_rectangle
    xy = np.asarray(rect.exterior.coords)[:4]
    sides = sorted([np.linalg.norm(xy[1] - xy[0]), np.linalg.norm(xy[2] - xy[1])])
    assert sides == pytest.approx([0.6, 1.37], abs=0.1)  # 1370 x 600 mm
    assert piano.z_range[1] - piano.z_range[0] == pytest.approx(1.17, abs=0.02)


def test_furniture_inside_ifcspace_is_found_recursively(loaded):
    # SampleHouse4 contains its furniture in IfcSpace objects aggregated into the storey.
    ground = loaded("SampleHouse4.ifc").storey("Ground Floor")
    furniture = [o for o in ground.objects if o.ifc_class == "IfcFurniture"]
    assert len(furniture) == 14
    assert all(o.room is not None for o in furniture)


def test_annotations_and_roof_are_not_obstacles(loaded):
    b = loaded("AC20-FZK-Haus.ifc")
    assert all(o.ifc_class != "IfcAnnotation" for o in b.objects)
    assert b.storey("Dachgeschoss").families().get("IfcMember", 0) > 0  # rafters at 0.3 m under the roof


def test_storey_with_nothing_at_height_warns():
    with pytest.warns(bimnav.bim.BimWarning, match="'Roof' has nothing at slicing height"):
        b = bimnav.load(sample("SampleHouse4.ifc"), cache=False, storey="Roof")
    assert [s.name for s in b.storeys] == ["Roof"]
    assert b.storeys[0].objects == [] and [r.name for r in b.storeys[0].rooms] == ["4 - Roof"]
    assert b.storeys[0].bounds is not None  # the room still gives bounds


def test_floor_from_slab_top_is_0_3_m_above_the_elevation():
    # tested_sample_project's "Nivel 2" slab runs from 3.0 to 3.3 m: the trap the README names.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bimnav.bim.BimWarning)
        by_elevation = bimnav.load(sample("tested_sample_project.ifc"), cache=False, storey="Nivel 2")
        by_slab = bimnav.load(sample("tested_sample_project.ifc"), cache=False, storey="Nivel 2", floor="slab")
    assert by_elevation.storeys[0].floor == pytest.approx(3.0)
    assert by_slab.storeys[0].floor == pytest.approx(3.3)
    assert by_slab.storeys[0].elevation == pytest.approx(3.0)


def test_simple_room_glb_is_z_up():
    b = bimnav.load(sample("simple_room.glb"), cache=False)
    s = b.storeys[0]
    # Z-up detected: the 10 m floor slab is a floor (top at 0.145 m), not a 10 m tall wall.
    assert s.floor == pytest.approx(0.1455, abs=1e-3)
    assert len(s.objects) == 5  # the 2 m cube and 4 table legs; the table top is above 0.3 m
    assert {o.family for o in s.objects} == {"Cube"}
    cube = max(s.objects, key=lambda o: area(o.footprint))
    assert area(cube.footprint) == pytest.approx(4.0, rel=1e-3)
    legs = [o for o in s.objects if o is not cube]
    assert all(area(o.footprint) == pytest.approx(0.0225, rel=1e-2) for o in legs)
    band = bimnav.load(sample("simple_room.glb"), cache=False, slicing="band")
    assert len(band.storeys[0].objects) == 6  # the table top (0.97 to 1.01 m above the floor) too
    forced = bimnav.load(sample("simple_room.glb"), cache=False, up="y", slicing="band", band=(0.0, 20.0))
    assert forced.storeys[0].bounds != band.storeys[0].bounds
