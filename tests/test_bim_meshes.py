"""Mesh formats made in the tests: glTF/GLB, OBJ, STL, PLY (trimesh) and FBX (Assimp's exporter)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import bimnav
from bimnav.bim.nodes import Node, detect_up
from bimtools import ROOM, area, assert_core_rings, box_mesh, make_fbx, room_scene

NAMED = {"Grinder", "Robot", "Chair", "Wall"}  # ROOM's families, floor excluded, table top above 0.3 m


def _by_family(b: bimnav.Building) -> dict[str, bimnav.BimObject]:
    return {o.family: o for o in b.objects}


def _check_room(b: bimnav.Building) -> None:
    s = b.storeys[0]
    assert s.name == "Level 1" and s.floor == pytest.approx(0.0, abs=1e-9)
    objs = _by_family(b)
    assert set(objs) == NAMED
    for o in s.objects:
        assert_core_rings(o.footprint, o.id)
        assert o.ifc_class == "Mesh"
    lo, hi = ROOM["Grinder.001"]
    np.testing.assert_allclose(np.vstack(objs["Grinder"].footprint).min(axis=0), lo[:2], atol=1e-6)
    np.testing.assert_allclose(np.vstack(objs["Grinder"].footprint).max(axis=0), hi[:2], atol=1e-6)
    assert objs["Grinder"].original_family == "Grinder.001"
    assert objs["Robot"].original_family == "Robot [123456]"
    assert objs["Chair"].original_family == "Chair_2"
    assert objs["Grinder"].z_range == pytest.approx((0.0, 0.9))


@pytest.mark.parametrize("suffix", [".glb", ".gltf", ".obj"])
def test_named_meshes(tmp_path, suffix):
    path = tmp_path / f"room{suffix}"
    room_scene().export(path)
    _check_room(bimnav.load(path, cache=False))


@pytest.mark.parametrize("suffix", [".glb", ".obj"])
def test_y_up_files_are_detected_and_turned_z_up(tmp_path, suffix):
    path = tmp_path / f"room_yup{suffix}"
    room_scene(y_up=True).export(path)
    _check_room(bimnav.load(path, cache=False))
    with pytest.warns(bimnav.bim.BimWarning, match="nothing at slicing height"):
        forced = bimnav.load(path, cache=False, up="z")
    assert forced.objects == []  # read the wrong way up, the "floor" is a wall


@pytest.mark.parametrize("suffix", [".stl", ".ply"])
def test_unnamed_meshes_split_into_components(tmp_path, suffix):
    path = tmp_path / f"room{suffix}"
    room_scene().export(path)
    b = bimnav.load(path, cache=False)
    s = b.storeys[0]
    assert s.floor == pytest.approx(0.0, abs=1e-9)  # the big thin component is the floor
    assert len(s.objects) == 4 and {o.family for o in s.objects} == {"Unknown"}
    assert len({o.id for o in s.objects}) == 4 and all(o.id.startswith("component-") for o in s.objects)
    areas = sorted(round(area(o.footprint), 4) for o in s.objects)
    assert areas == sorted([0.2, 0.36, 0.2025, 0.8])  # grinder, robot, chair, wall


def test_band_sees_a_thin_table_top_that_the_plane_misses(tmp_path):
    path = tmp_path / "room.glb"
    room_scene().export(path)
    plane = bimnav.load(path, cache=False)
    band = bimnav.load(path, cache=False)
    assert "Table" not in _by_family(plane)
    band = bimnav.load(path, cache=False, slicing="band", band=(0.05, 1.0))
    table = _by_family(band)["Table"]
    assert area(table.footprint) == pytest.approx(0.8)  # 1.0 x 0.8 m, only 3 cm thick
    low = bimnav.load(path, cache=False, slicing="band", band=(0.05, 0.5))
    assert "Table" not in _by_family(low)


def test_units_option_and_millimetre_guess(tmp_path):
    path = tmp_path / "room_mm.obj"
    room_scene(scale=1000.0).export(path)
    with pytest.warns(bimnav.bim.BimWarning, match="0.001 m per unit"):
        guessed = bimnav.load(path, cache=False)
    _check_room(guessed)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _check_room(bimnav.load(path, cache=False, units="mm"))


def test_up_rule_prefers_the_thin_axis_and_falls_back_to_the_convention():
    flat = Node("a", np.array([[0, 0, 0], [10, 8, 3]], float), np.zeros((1, 3), int))
    tall = Node("b", np.array([[0, 0, 0], [10, 3, 8]], float), np.zeros((1, 3), int))
    cube = Node("c", np.array([[0, 0, 0], [5, 5, 5.2]], float), np.zeros((1, 3), int))
    assert detect_up("x", [flat], None, "y") == "z"
    assert detect_up("x", [tall], None, "z") == "y"
    assert detect_up("x", [cube], None, "y") == "y" and detect_up("x", [cube], None, "z") == "z"
    assert detect_up("x", [flat], "y", "z") == "y"


def test_duplicate_node_names_get_unique_ids():
    from bimnav.bim.nodes import building_from_nodes
    from bimnav.bim.options import LoadOptions

    boxes = [box_mesh((k, 0, 0), (k + 0.5, 0.5, 1)) for k in range(3)] + [box_mesh((0, 2, 0), (3, 2.2, 2))]
    nodes = [Node(name, np.asarray(m.vertices), np.asarray(m.faces)) for name, m in zip(["Chair"] * 3 + ["Wall"], boxes)]
    b = building_from_nodes("dups.glb", nodes, LoadOptions(), declared_scale=1.0, declared_name="metres", up_convention="y")
    assert [o.id for o in b.objects if o.family == "Chair"] == ["Chair", "Chair#2", "Chair#3"]


def test_fbx_keeps_node_names_and_transforms(tmp_path):
    path = make_fbx(tmp_path / "room.fbx", room_scene(), move={"Chair_2": (10.0, 0.0, 0.0)})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bimnav.bim.BimWarning)  # Assimp declares cm for metre data
        b = bimnav.load(path, cache=False)
    objs = _by_family(b)
    assert set(objs) == NAMED
    lo, hi = ROOM["Chair_2"]
    np.testing.assert_allclose(np.vstack(objs["Chair"].footprint).min(axis=0), (lo[0] + 10.0, lo[1]), atol=1e-5)
    np.testing.assert_allclose(np.vstack(objs["Chair"].footprint).max(axis=0), (hi[0] + 10.0, hi[1]), atol=1e-5)
    assert objs["Robot"].original_family == "Robot [123456]"
    assert objs["Wall"].original_family == "Wall:Basic 200:991"


def test_fbx_unit_scale_is_checked_for_plausibility(tmp_path):
    path = make_fbx(tmp_path / "room.fbx", room_scene())
    with pytest.warns(bimnav.bim.BimWarning, match="UnitScaleFactor"):
        b = bimnav.load(path, cache=False)
    assert b.storeys[0].bounds[2] == pytest.approx(3.3, abs=1e-6)  # the robot's east face, in metres
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert bimnav.load(path, cache=False, units="m").families() == b.families()


def test_fbx_y_up(tmp_path):
    path = make_fbx(tmp_path / "yup.fbx", room_scene(y_up=True))
    b = bimnav.load(path, cache=False, units="m")
    _check_room(b)
