"""Slicing (plane, band, projection) and polygon repair, on meshes and polygons made here."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon

from bimnav import InvalidParamsError
from bimnav.bim.repair import MIN_AREA, _make_valid, footprint_rings
from bimnav.bim.slicing import OPEN_HALF_WIDTH, SliceParams, band_projection, projection, section, slice_mesh
from bimtools import area, assert_core_rings, box_mesh


def _mesh(*meshes):
    m = trimesh.util.concatenate(list(meshes))
    return np.asarray(m.vertices), np.asarray(m.faces)


def test_plane_section_of_a_box_far_from_the_origin():
    v, f = _mesh(box_mesh((500_000, 4_000_000, 10), (500_001, 4_000_002, 11)))
    g = section(v, f, 10.3)
    assert g.area == pytest.approx(2.0) and g.bounds == pytest.approx((500_000, 4_000_000, 500_001, 4_000_002))


def test_plane_section_keeps_holes_and_unions_overlaps():
    ring = trimesh.creation.annulus(r_min=0.3, r_max=0.5, height=1.0)
    g = section(ring.vertices, ring.faces, 0.1)
    assert g.area == pytest.approx(np.pi * (0.25 - 0.09), rel=0.02) and len(g.interiors) == 1
    v, f = _mesh(box_mesh((0, 0, 0), (1, 1, 1)), box_mesh((0.5, 0.5, 0), (1.5, 1.5, 1)))
    assert section(v, f, 0.5).area == pytest.approx(1.75)
    flipped = f.copy()
    flipped[::3] = flipped[::3, ::-1]  # inconsistent winding: parity still sees the solid
    assert section(v, flipped, 0.5).area == pytest.approx(1.75)


def test_plane_through_vertices_and_outside():
    v, f = _mesh(box_mesh((0, 0, 0), (1, 1, 1)))
    assert section(v, f, 1.0).area == pytest.approx(1.0)  # a vertex on the plane counts as above
    assert section(v, f, 0.0).is_empty and section(v, f, 2.0).is_empty


def test_open_surface_becomes_a_thin_strip():
    v = np.array([[0, 0, 0], [2, 0, 0], [2, 0, 1], [0, 0, 1]], float)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    g = section(v, f, 0.5)
    assert g.area == pytest.approx(0.02) and g.bounds == pytest.approx((0, -0.005, 2, 0.005))


def test_band_cannot_miss_a_thin_slab():
    top = box_mesh((0, 0, 0.749), (1.2, 0.8, 0.751))  # a 2 mm table top
    legs = [box_mesh((x, y, 0), (x + 0.05, y + 0.05, 0.749)) for x in (0, 1.15) for y in (0, 0.75)]
    v, f = _mesh(top, *legs)
    assert section(v, f, 0.3).area == pytest.approx(4 * 0.0025)
    assert band_projection(v, f, 0.05, 1.0).area == pytest.approx(0.96)
    assert band_projection(v, f, 0.05, 0.5).area == pytest.approx(4 * 0.0025)
    assert band_projection(v, f, 0.76, 1.0).is_empty


def test_band_of_a_wall_through_the_band_and_a_sloped_roof():
    v, f = _mesh(box_mesh((0, 0, -1), (4, 0.2, 5)))  # crosses the whole band: only vertical faces inside
    assert band_projection(v, f, 0.0, 1.0).area == pytest.approx(0.8)
    roof = trimesh.Trimesh(vertices=[[0, 0, 0], [4, 0, 2], [4, 3, 2], [0, 3, 0]], faces=[[0, 1, 2], [0, 2, 3]])
    g = band_projection(roof.vertices, roof.faces, 0.5, 1.0)
    # The part of the slope inside the band, plus the 5 mm strips an open surface gets at the ends.
    assert g.bounds == pytest.approx((1.0, 0.0, 2.0, 3.0), abs=OPEN_HALF_WIDTH + 1e-9)


def test_projection_is_the_plan_outline():
    v, f = _mesh(box_mesh((0, 0, 0), (6, 4, 2.7)))
    assert projection(v, f).area == pytest.approx(24.0)


def test_slice_mesh_measures_from_the_floor():
    v, f = _mesh(box_mesh((0, 0, 3.0), (1, 1, 3.5)))
    assert slice_mesh(v, f, 3.0, SliceParams()).area == pytest.approx(1.0)
    assert slice_mesh(v, f, 0.0, SliceParams()).is_empty
    assert slice_mesh(v, f, 3.0, SliceParams(method="band", band=(0.6, 1.0))).is_empty


def test_slice_params_validate():
    with pytest.raises(InvalidParamsError):
        SliceParams(method="x")
    with pytest.raises(InvalidParamsError):
        SliceParams(band=(0.5, 0.5))
    assert SliceParams(band=[0, 1]).band == (0.0, 1.0)
    assert SliceParams().key() == {"method": "plane", "height": 0.3, "band": [0.05, 1.0], "floor": "elevation"}


def test_repair_bow_tie_holes_and_slivers():
    rings, repaired = footprint_rings(Polygon([(0, 0), (2, 2), (2, 0), (0, 2)]))
    assert repaired and len(rings) == 2 and area(rings) == pytest.approx(2.0)
    donut = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (3, 1), (3, 3), (1, 3)]])
    island = Polygon([(1.5, 1.5), (2.5, 1.5), (2.5, 2.5), (1.5, 2.5)])
    rings, repaired = footprint_rings(MultiPolygon([donut, island]))
    assert not repaired and len(rings) == 1 and area(rings) == pytest.approx(16.0)  # filled, island dropped
    sliver = Polygon([(10, 0), (11, 0), (11, 1e-6), (10, 1e-6)])
    rings, repaired = footprint_rings(shapely.union_all([Polygon([(0, 0), (1, 0), (1, 1), (0, 1)]), sliver]))
    assert repaired and len(rings) == 1
    rings, repaired = footprint_rings(Polygon([(0, 0), (1, 0), (2, 0), (2, 1), (2, 1), (0, 1)]))
    assert not repaired and len(rings[0]) == 4  # collinear and duplicate points removed
    assert footprint_rings(None) == ([], False) and footprint_rings(Polygon()) == ([], False)


def test_repaired_rings_are_counter_clockwise():
    rings, _ = footprint_rings(Polygon([(0, 0), (0, 1), (1, 1), (1, 0)]))
    x, y = rings[0][:, 0], rings[0][:, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0


points = st.lists(st.tuples(st.floats(-5, 5, allow_nan=False), st.floats(-5, 5, allow_nan=False)), min_size=3, max_size=12)


@settings(max_examples=200, deadline=None)
@given(st.lists(points, min_size=1, max_size=4))
def test_any_scribble_repairs_into_rings_the_core_accepts(polys):
    parts = [Polygon(p) for p in polys]
    geom = parts[0] if len(parts) == 1 else shapely.GeometryCollection(parts)  # may be invalid in any way
    rings, _ = footprint_rings(geom)
    for r in rings:
        assert_core_rings([r])
        assert Polygon(r).area >= MIN_AREA * 0.999
    valid = shapely.union_all([_make_valid(p) for p in parts])
    polygonal = shapely.union_all([g for g in shapely.get_parts(valid) if g.geom_type in ("Polygon", "MultiPolygon")] or [Polygon()])
    if rings:
        assert area(rings) >= polygonal.area * 0.99 - 1e-6  # filling holes never loses area
    else:
        assert polygonal.area < 1e-3


@settings(max_examples=50, deadline=None)
@given(st.floats(0.01, 3.0), st.floats(0.01, 3.0), st.floats(0.05, 2.0), st.floats(0.0, 2.0))
def test_section_of_a_box_is_its_rectangle(dx, dy, dz, z):
    v, f = _mesh(box_mesh((1, 2, 0), (1 + dx, 2 + dy, dz)))
    g = section(v, f, z)
    if 1e-9 < z < dz:  # within 1 nm of a face the plane snaps onto it: (bottom, top]
        assert g.area == pytest.approx(dx * dy, rel=1e-9)
    elif z > dz or z <= 1e-9:
        assert g.is_empty
