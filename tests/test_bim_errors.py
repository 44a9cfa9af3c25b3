"""Bad input: every case gets a BimLoadError naming the file and the problem, or a warning."""

from __future__ import annotations

import builtins
import json
import re

import pytest

import bimnav
from bimnav import BimLoadError, InvalidParamsError
from bimnav.bim import BimWarning, sample_path
from bimtools import area, assert_core_rings, room_scene, tiny_ifc


def test_missing_file(tmp_path):
    with pytest.raises(BimLoadError, match=r"nope\.ifc: no such file"):
        bimnav.load(tmp_path / "nope.ifc")


def test_directory(tmp_path):
    (tmp_path / "model.ifc").mkdir()
    with pytest.raises(BimLoadError, match="not a file"):
        bimnav.load(tmp_path / "model.ifc")


@pytest.mark.parametrize("name", ["model.dwg", "model", "model.ifcxml"])
def test_unknown_extension(tmp_path, name):
    (tmp_path / name).write_text("x")
    with pytest.raises(BimLoadError, match=r"unknown file type.*bimnav reads .*\.fbx.*\.ifc"):
        bimnav.load(tmp_path / name)


def test_truncated_ifc(tmp_path):
    data = sample_path().read_bytes()
    bad = tmp_path / "cut.ifc"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(BimLoadError, match=r"cut\.ifc: the IFC file is truncated or corrupt"):
        bimnav.load(bad, cache=False)


def test_garbage_ifc(tmp_path):
    bad = tmp_path / "garbage.ifc"
    bad.write_text("this is not STEP\nEND-ISO-10303-21;\n")
    with pytest.raises(BimLoadError, match=r"garbage\.ifc: not a readable IFC file") as info:
        bimnav.load(bad, cache=False)
    assert info.value.__cause__ is None and info.value.__suppress_context__  # no dependency traceback


def test_ifc_without_project(tmp_path):
    text = sample_path().read_text()
    head, _, _ = text.partition("DATA;")
    bad = tmp_path / "empty.ifc"
    bad.write_text(head + "DATA;\nENDSEC;\nEND-ISO-10303-21;\n")
    with pytest.raises(BimLoadError, match="no IfcProject"):
        bimnav.load(bad, cache=False)


def test_ifc_without_storeys_falls_back_to_one(tmp_path):
    path = tiny_ifc(tmp_path / "nostorey.ifc", storey=False)
    with pytest.warns(BimWarning, match="no IfcBuildingStorey; using one storey 'Level 1'"):
        b = bimnav.load(path, cache=False)
    assert [s.name for s in b.storeys] == ["Level 1"]
    assert b.storeys[0].floor == 0.0 and b.families() == {"Basic Wall": 2}


def test_element_whose_geometry_fails_is_skipped_and_counted(tmp_path):
    path = tiny_ifc(tmp_path / "broken.ifc", broken=True)
    import ifcopenshell

    bad_id = ifcopenshell.open(str(path)).by_type("IfcWall")[1].GlobalId
    with pytest.warns(BimWarning, match=r"skipped 1 element\(s\) whose geometry failed: " + re.escape(bad_id)):
        b = bimnav.load(path, cache=False)
    assert len(b.objects) == 1
    assert [(s.id, s.ifc_class) for s in b.skipped] == [(bad_id, "IfcWall")]
    assert b.skipped[0].reason  # ifcopenshell's own message when it gave one
    # The count survives the cache and the scene JSON of the cache.
    cached_dir = tmp_path / "c"
    with pytest.warns(BimWarning):
        bimnav.load(path, cache=cached_dir)
    again = bimnav.load(path, cache=cached_dir)
    assert again.from_cache and [s.id for s in again.skipped] == [bad_id]


def test_slicing_error_is_skipped_with_a_warning(monkeypatch):
    import bimnav.bim.elements as elements

    real = elements.slice_mesh
    calls = {"n": 0}

    def flaky(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 1:
            raise RuntimeError("boom")
        return real(*args, **kwargs)

    monkeypatch.setattr(elements, "slice_mesh", flaky)
    with pytest.warns(BimWarning, match="could not slice .*boom"):
        b = bimnav.load(sample_path(), cache=False)
    assert len(b.objects) == 9


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"slicing": "cube"}, "slicing must be 'plane' or 'band'"),
        ({"height": -1}, "height must be a positive"),
        ({"height": float("nan")}, "height must be a positive"),
        ({"band": (1.0, 0.5)}, r"band must satisfy 0 <= z0 < z1"),
        ({"band": "low"}, "band must"),
        ({"floor": "roof"}, "floor must be 'elevation' or 'slab'"),
        ({"doors": "ajar"}, "doors must be 'open' or 'closed'"),
        ({"up": "x"}, "up must be None"),
        ({"units": "furlong"}, "units must be one of"),
    ],
)
def test_bad_parameters(kwargs, match):
    with pytest.raises(InvalidParamsError, match=match):
        bimnav.load(sample_path(), cache=False, **kwargs)


@pytest.mark.parametrize("suffix", [".glb", ".obj", ".stl", ".ply", ".gltf"])
def test_corrupt_mesh(tmp_path, suffix):
    bad = tmp_path / f"bad{suffix}"
    bad.write_bytes(b"\x00\x01garbage" * 7)
    with pytest.raises(BimLoadError, match=rf"bad\{suffix}:"):
        bimnav.load(bad, cache=False)


def test_mesh_without_triangles(tmp_path):
    path = tmp_path / "empty.obj"
    path.write_text("# nothing\nv 0 0 0\nv 1 0 0\n")
    with pytest.raises(BimLoadError, match=r"empty\.obj: .*no triangle meshes"):
        bimnav.load(path, cache=False)


def test_corrupt_fbx(tmp_path):
    pytest.importorskip("pyassimp")
    bad = tmp_path / "bad.fbx"
    bad.write_bytes(b"Kaydara FBX Binary  \x00\x1a\x00" + b"\xff" * 64)
    with pytest.raises(BimLoadError, match=r"bad\.fbx: Assimp could not read it as FBX"):
        bimnav.load(bad, cache=False)


def test_fbx_without_libassimp_says_what_to_install(tmp_path, monkeypatch):
    path = tmp_path / "room.fbx"
    path.write_text("; FBX 7.5.0 project file\n")
    real_import = builtins.__import__

    def no_assimp(name, *args, **kwargs):
        if name == "pyassimp" or name.startswith("pyassimp."):
            raise ImportError("assimp library not found")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_assimp)
    with pytest.raises(BimLoadError, match=r"room\.fbx: reading FBX needs the Assimp library: apt-get install -y libassimp5"):
        bimnav.load(path, cache=False)


def test_unexpected_reader_failure_is_wrapped(tmp_path, monkeypatch):
    import bimnav.bim.loader as loader

    def explode(path, opts, progress):
        raise ZeroDivisionError("deep inside a dependency")

    monkeypatch.setitem(loader.READERS, "mesh", explode)
    path = tmp_path / "room.glb"
    room_scene().export(path)
    with pytest.raises(BimLoadError, match=r"room\.glb: could not read the model \(ZeroDivisionError") as info:
        bimnav.load(path, cache=False)
    assert isinstance(info.value.cause, ZeroDivisionError) and info.value.__cause__ is None


def test_to_json_never_overwrites_the_model(tmp_path):
    path = tmp_path / "sample.ifc"
    path.write_bytes(sample_path().read_bytes())
    b = bimnav.load(path, cache=False)
    before = path.read_bytes()
    with pytest.raises(InvalidParamsError, match="refusing"):
        b.to_json(path)
    with pytest.raises(InvalidParamsError, match="refusing"):
        b.to_json(tmp_path / "other.glb")
    assert path.read_bytes() == before
    b.to_json(tmp_path / "scene.json")
    j = bimnav.load(tmp_path / "scene.json")
    with pytest.raises(InvalidParamsError, match="refusing to overwrite"):
        j.to_json(tmp_path / "scene.json")
    assert json.loads((tmp_path / "scene.json").read_text())["bimnav_scene"] == 1


def test_every_footprint_stays_valid_after_repairs(tmp_path):
    # A bow-tie and a ring with a duplicate point, hand-written: repaired, with a warning.
    scene = {"bimnav_scene": 1, "storeys": [{"name": "L", "objects": [
        {"id": "bow", "family": "X", "footprint": [[0, 0], [1, 1], [1, 0], [0, 1]]},
        {"id": "dup", "family": "X", "footprint": [[0, 0], [2, 0], [2, 0], [2, 2], [0, 2], [0, 0]]},
    ]}]}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    with pytest.warns(BimWarning, match=r"storeys\[0\]\.objects\[0\]\.footprint: repaired"):
        b = bimnav.load(path)
    assert b.repairs == 1
    bow, dup = b.objects
    assert len(bow.footprint) == 2 and area(bow.footprint) == pytest.approx(0.5)  # two triangles
    for o in b.objects:
        assert_core_rings(o.footprint, o.id)
    assert len(dup.footprint[0]) == 4
