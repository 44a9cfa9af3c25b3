"""Helpers for the BIM ingestion tests: sample paths, small IFC/mesh/FBX builders, ring checks."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import LinearRing, Polygon

REPO = Path(__file__).resolve().parents[1]
SAMPLES = Path(os.environ.get("BIMNAV_SAMPLES", REPO.parent / "shared" / "bim-samples"))


def sample(name: str) -> Path:
    """A shared sample model, or skip the test when the samples folder is not there."""
    path = SAMPLES / name
    if not path.is_file():
        pytest.skip(f"shared BIM sample {path} not found (set BIMNAV_SAMPLES)")
    return path


def generator():
    """The scripts/make_sample_building.py module (its ``build(units, origin)``)."""
    spec = importlib.util.spec_from_file_location("make_sample_building", REPO / "scripts" / "make_sample_building.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def assert_core_rings(rings: list[np.ndarray], what: str = "") -> None:
    """Every ring is what the Rust core accepts: (N >= 3, 2) float64, finite, simple, non-zero area."""
    assert isinstance(rings, list) and rings, f"{what}: empty footprint"
    for k, r in enumerate(rings):
        assert isinstance(r, np.ndarray) and r.dtype == np.float64 and r.ndim == 2 and r.shape[1] == 2, f"{what}[{k}]"
        assert len(r) >= 3 and np.all(np.isfinite(r)), f"{what}[{k}]: {len(r)} points"
        assert not np.array_equal(r[0], r[-1]), f"{what}[{k}]: repeated closing point"
        ring = LinearRing(r)
        assert ring.is_simple and ring.is_valid, f"{what}[{k}]: not simple"
        assert Polygon(r).area > 0, f"{what}[{k}]: zero area"


def check_native(footprints: list[list[np.ndarray]]) -> None:
    """Feed the footprints to the Rust core's validator when the native module has it."""
    from bimnav import _bimnav

    if not hasattr(_bimnav, "FootprintSet"):
        return
    from bimnav.grid import Footprints

    Footprints(footprints)


def area(rings: list[np.ndarray]) -> float:
    return float(shapely.union_all([Polygon(r) for r in rings]).area)


def box_mesh(lo, hi):
    """A trimesh box from corner ``lo`` to corner ``hi`` (metres)."""
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return m


# A small room, z up: name -> (lo, hi). The floor slab is 0.1 m thick below z = 0.
ROOM = {
    "Floor": ((-0.5, -0.5, -0.1), (6.5, 4.5, 0.0)),
    "Grinder.001": ((1.85, 2.4, 0.0), (2.35, 2.8, 0.9)),
    "Robot [123456]": ((2.7, 2.4, 0.0), (3.3, 3.0, 1.2)),
    "Chair_2": ((2.0, 0.7, 0.0), (2.45, 1.15, 0.9)),
    "Table": ((4.0, 0.5, 0.72), (5.0, 1.3, 0.75)),  # a 3 cm table top, no legs: only a band sees it
    "Wall:Basic 200:991": ((-0.2, 0.0, 0.0), (0.0, 4.0, 2.7)),
}


def room_scene(y_up: bool = False, scale: float = 1.0):
    """ROOM as a trimesh Scene, optionally converted to Y-up and scaled (file units)."""
    import trimesh

    scene = trimesh.Scene()
    for name, (lo, hi) in ROOM.items():
        m = box_mesh(lo, hi)
        if y_up:  # z-up (x, y, z) -> y-up (x, z, -y)
            m.vertices = np.column_stack([m.vertices[:, 0], m.vertices[:, 2], -m.vertices[:, 1]])
        m.vertices = m.vertices * scale
        scene.add_geometry(m, geom_name=name, node_name=name)
    return scene


def make_fbx(path: Path, scene, move: dict[str, tuple[float, float, float]] | None = None) -> Path:
    """Write ``scene`` as ASCII FBX through Assimp (GLB -> pyassimp -> 'fbxa'), translating nodes.

    Assimp 5.2's binary FBX exporter writes files Assimp cannot read back, so this uses ASCII.
    GLB keeps node names with spaces (Assimp's OBJ importer cuts them at the first blank).
    """
    pyassimp = pytest.importorskip("pyassimp")
    glb = path.with_suffix(".glb")
    scene.export(glb)
    with pyassimp.load(str(glb)) as s:
        for node in _all_nodes(s.rootnode):
            if move and node.name in move:
                t = node.contents.mTransformation
                t.a4, t.b4, t.c4 = move[node.name]
        pyassimp.export(s, str(path), file_type="fbxa")
    return path


def _all_nodes(node):
    yield node
    for child in node.children:
        yield from _all_nodes(child)


def tiny_ifc(path: Path, *, storey: bool = True, broken: bool = False) -> Path:
    """A two-wall IFC4 file (metres) made with ifcopenshell.api.

    ``storey=False`` puts the walls straight into the building (no IfcBuildingStorey);
    ``broken=True`` gives the second wall an extrusion of depth 0, which ifcopenshell cannot mesh.
    """
    import ifcopenshell.api as api
    import ifcopenshell.api.aggregate  # noqa: F401
    import ifcopenshell.api.context  # noqa: F401
    import ifcopenshell.api.geometry  # noqa: F401
    import ifcopenshell.api.project  # noqa: F401
    import ifcopenshell.api.root  # noqa: F401
    import ifcopenshell.api.spatial  # noqa: F401
    import ifcopenshell.api.unit  # noqa: F401

    f = api.project.create_file(version="IFC4")
    project = api.root.create_entity(f, ifc_class="IfcProject", name="tiny")
    api.unit.assign_unit(f, length={"is_metric": True, "raw": "METERS"})
    model = api.context.add_context(f, context_type="Model")
    body = api.context.add_context(f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model)
    site = api.root.create_entity(f, ifc_class="IfcSite", name="Site")
    building = api.root.create_entity(f, ifc_class="IfcBuilding", name="B")
    api.aggregate.assign_object(f, products=[site], relating_object=project)
    api.aggregate.assign_object(f, products=[building], relating_object=site)
    container = building
    if storey:
        container = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="Ground")
        api.aggregate.assign_object(f, products=[container], relating_object=building)
    walls = []
    for k in range(2):
        wall = api.root.create_entity(f, ifc_class="IfcWall", name=f"Basic Wall:Generic 200mm:{k}")
        rep = api.geometry.add_wall_representation(f, context=body, length=4.0, height=2.5, thickness=0.2)
        api.geometry.assign_representation(f, product=wall, representation=rep)
        m = np.eye(4)
        m[:3, 3] = (0.0, 3.0 * k, 0.0)
        api.geometry.edit_object_placement(f, product=wall, matrix=m)
        api.spatial.assign_container(f, products=[wall], relating_structure=container)
        walls.append(wall)
    if broken:
        solid = next(i for i in f.traverse(walls[1].Representation) if i.is_a("IfcExtrudedAreaSolid"))
        solid.Depth = 0.0
    f.write(str(path))
    return path
