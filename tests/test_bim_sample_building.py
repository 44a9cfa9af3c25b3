"""The bundled sample building: contents, the paper's layout, units, placement far away, API."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon

import bimnav
from bimnav.bim import SAMPLE_GOAL, SAMPLE_START, sample_path
from bimtools import REPO, area, assert_core_rings, check_native, generator

PAPER_FAMILIES = {"Wall": 5, "Grinder": 1, "Chainsaw": 1, "Robot": 1, "Chair": 2}


@pytest.fixture(scope="module")
def building():
    return bimnav.load(sample_path(), cache=False)


def _shape(o) -> Polygon:
    return shapely.union_all([Polygon(r) for r in o.footprint])


def test_sample_is_a_real_file_in_the_package():
    p = sample_path()
    assert p.is_file() and p.suffix == ".ifc" and p.parent.name == "data"
    assert p.read_bytes().rstrip().endswith(b"END-ISO-10303-21;")
    pyproject = (REPO / "pyproject.toml").read_text()
    assert 'python/bimnav/data/*' in pyproject  # shipped in the wheel and the sdist


def test_sample_is_what_the_generator_writes(tmp_path):
    out = tmp_path / "again.ifc"
    generator().build().write(str(out))
    again = bimnav.load(out, cache=False)
    bundled = bimnav.load(sample_path(), cache=False)
    assert again.families() == bundled.families()
    for a, b in zip(again.objects, bundled.objects):
        assert a.name == b.name and all(np.allclose(x, y) for x, y in zip(a.footprint, b.footprint))


def test_contents(building):
    assert [s.name for s in building.storeys] == ["Level 1"]
    s = building.storey("Level 1")
    assert s.elevation == 0.0 and s.floor == 0.0
    assert s.families() == dict(sorted(PAPER_FAMILIES.items(), key=lambda kv: -kv[1])) or s.families() == PAPER_FAMILIES
    assert sorted(s.families().items()) == sorted(PAPER_FAMILIES.items())
    assert [(r.name, r.long_name) for r in s.rooms] == [("Room A", "Workshop")]
    assert area(s.rooms[0].footprint) == pytest.approx(24.0)  # 6 m x 4 m
    for o in s.objects:
        assert_core_rings(o.footprint, o.id)
        if o.family == "Wall":
            assert o.room is None and o.ifc_class == "IfcWall"
        else:
            assert o.room == "Room A"  # contained in the IfcSpace, found recursively
            side = math.sqrt(area(o.footprint))
            assert 0.3 <= side <= 0.8 and 0.5 <= o.z_range[1] - o.z_range[0] <= 1.2
    check_native(s.footprints())
    assert s.bounds == pytest.approx((-0.225, -0.225, 6.225, 4.225))


def test_types_carry_the_family_names():
    import ifcopenshell
    import ifcopenshell.util.element as E

    f = ifcopenshell.open(str(sample_path()))
    types = {E.get_type(e).Name: E.get_type(e).is_a() for e in f.by_type("IfcElement")}
    assert types["Wall"] == "IfcWallType" and types["Chair"] == "IfcFurnitureType"
    assert {types[n] for n in ("Grinder", "Chainsaw", "Robot")} == {"IfcBuildingElementProxyType"}
    assert [s.Name for s in f.by_type("IfcSpace")] == ["Room A"]


def test_layout_matches_the_paper_experiment(building):
    """Straight line S-G: free, 3.3 m, 0.40 m from the machines; a >= 0.6 m detour exists."""
    s = building.storey("Level 1")
    objects = {o.name: _shape(o) for o in s.objects}
    line = LineString([SAMPLE_START, SAMPLE_GOAL])
    assert line.length == pytest.approx(3.3, abs=0.02)  # paper baseline 3.286 m
    clear = {name: g.distance(line) for name, g in objects.items()}
    assert min(clear.values()) == pytest.approx(0.40, abs=1e-9)  # paper baseline MDO 0.40 m
    for name in ("Grinder-1", "Robot-1", "Chainsaw-1"):
        assert clear[name] == pytest.approx(0.40, abs=1e-9)
    assert all(clear[n] == pytest.approx(1.1, abs=1e-9) for n in ("Chair-1", "Chair-2"))
    for p in (SAMPLE_START, SAMPLE_GOAL):
        assert min(g.distance(Point(p)) for g in objects.values()) >= 0.6
    # A detour keeping >= 0.6 m from everything: free space = room minus obstacles grown by 0.6 m.
    room = shapely.union_all([Polygon(r) for r in s.rooms[0].footprint])
    free = room.difference(shapely.union_all(list(objects.values())).buffer(0.6))
    part = next(g for g in getattr(free, "geoms", [free]) if g.covers(Point(SAMPLE_START)))
    assert part.covers(Point(SAMPLE_GOAL))
    detour = LineString([SAMPLE_START, (1.7, 1.65), (4.3, 1.65), SAMPLE_GOAL])
    assert part.covers(detour) and detour.length < 3.922  # the paper's dangerous-prompt length


def test_plane_and_band_see_every_object(building):
    band = bimnav.load(sample_path(), cache=False, slicing="band")
    assert band.families() == building.families()
    for a, b in zip(building.objects, band.objects):
        assert area(a.footprint) == pytest.approx(area(b.footprint))


def test_doors_open_by_default_and_closed_on_request(building):
    assert "Door" not in building.families()
    closed = bimnav.load(sample_path(), cache=False, doors="closed")
    assert closed.families()["Door"] == 1
    door = next(o for o in closed.objects if o.family == "Door")
    assert _shape(door).bounds == pytest.approx((0.2, -0.1375, 1.1, -0.0875))


def test_floor_slab_option(building):
    slab = bimnav.load(sample_path(), cache=False, floor="slab")
    assert slab.storeys[0].floor == 0.0  # the slab top is at the elevation here
    assert slab.families() == building.families()


def test_millimetre_units_and_far_from_origin(tmp_path):
    path = tmp_path / "far_mm.ifc"
    generator().build(units="mm", origin=(500_000.0, 4_000_000.0, 30.0)).write(str(path))
    far = bimnav.load(path, cache=False)
    near = bimnav.load(sample_path(), cache=False)
    s, s0 = far.storeys[0], near.storeys[0]
    assert s.elevation == 0.0 and s.floor == pytest.approx(30.0)  # attribute vs world height
    assert s.bounds == pytest.approx((499_999.775, 3_999_999.775, 500_006.225, 4_000_004.225))
    for a, b in zip(s.objects, s0.objects):
        assert a.name == b.name
        for ra, rb in zip(a.footprint, b.footprint):
            np.testing.assert_allclose(ra - (500_000.0, 4_000_000.0), rb, atol=1e-6)
        assert a.z_range == pytest.approx((b.z_range[0] + 30.0, b.z_range[1] + 30.0))


def test_grid_covers_the_model_not_the_origin(tmp_path):
    path = tmp_path / "far.ifc"
    generator().build(origin=(500_000.0, 4_000_000.0, 0.0)).write(str(path))
    s = bimnav.load(path, cache=False).storeys[0]
    grid = s.grid(resolution=0.05, margin=0.5)
    assert grid.origin == pytest.approx((499_999.775 - 0.5, 3_999_999.775 - 0.5))
    ny, nx = grid.shape
    # 6.45 m x 4.45 m plus 2 x 0.5 m of margin at 5 cm (one more cell for rounding at 4e6 m),
    # not a grid grown from the origin.
    assert nx in (149, 150) and ny in (109, 110)


def test_baseline_path_is_the_papers(building):
    """On the storey's own grid, A* goes straight: 3.30 m at exactly 0.40 m clearance."""
    s = building.storeys[0]
    grid = s.grid(resolution=0.05, margin=0.5)
    assert grid.cell_center(*grid.cell_of(*SAMPLE_START)) == pytest.approx(SAMPLE_START)
    assert grid.cell_center(*grid.cell_of(*SAMPLE_GOAL)) == pytest.approx(SAMPLE_GOAL)
    if not hasattr(bimnav._bimnav, "plan"):
        pytest.skip("the native planner is not built")
    fps = s.footprints()
    path = grid.plan(SAMPLE_START, SAMPLE_GOAL, blocked=grid.occupancy(fps, robot_radius=0.15))
    assert path.length == pytest.approx(3.30, abs=1e-9) and path.clearance(fps) == pytest.approx(0.40, abs=1e-9)


def test_storey_lookup(building):
    assert building.storey(0) is building.storey("Level 1") is building.storey("level 1")
    assert building.storey(-1) is building.storeys[-1]
    with pytest.raises(KeyError, match=r"no storey 'Attic'.*Level 1"):
        building.storey("Attic")
    with pytest.raises(IndexError, match="out of range"):
        building.storey(3)
    with pytest.raises(KeyError, match="Room A"):
        building.storeys[0].room("Room B")
    assert building.storeys[0].room("Room A").long_name == "Workshop"


def test_building_api(building):
    assert building.families() == {k: v for k, v in sorted(PAPER_FAMILIES.items(), key=lambda kv: -kv[1])}
    assert building.repairs == 0 and building.skipped == []
    assert building.source.endswith("sample_building.ifc")
    assert building.params["method"] == "plane" and building.params["height"] == 0.3
    s = building.storeys[0]
    assert len(s.footprints()) == len(s.objects)
    o = s.objects[0]
    assert o.original_name == o.name and o.original_family == o.family
    assert "Building(" in repr(building) and "Storey(" in repr(s) and "BimObject(" in repr(o)


def test_aliases_rename_families_and_keep_the_originals():
    b = bimnav.load(sample_path(), cache=False, aliases={"chair": "Seat", "Robot": "Cobot"})
    fams = b.families()
    assert fams["Seat"] == 2 and fams["Cobot"] == 1 and "Chair" not in fams
    seat = next(o for o in b.objects if o.family == "Seat")
    assert seat.original_family == "Chair"


def test_storey_option_limits_the_load():
    b = bimnav.load(sample_path(), cache=False, storey=0)
    assert [s.name for s in b.storeys] == ["Level 1"]
    with pytest.raises(bimnav.InvalidParamsError, match=r"no storey 'Level 9'.*Level 1"):
        bimnav.load(sample_path(), cache=False, storey="Level 9")


def test_progress_bar_on_request_and_for_big_models_on_a_terminal(capsys, monkeypatch):
    import sys

    from bimnav.bim.progress import PROGRESS_MIN_ELEMENTS, progress_bar

    bimnav.load(sample_path(), cache=False, progress=True)
    assert "triangulating" in capsys.readouterr().err
    bimnav.load(sample_path(), cache=False)  # 13 elements, not a terminal: no bar
    assert "triangulating" not in capsys.readouterr().err
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    cases = [(PROGRESS_MIN_ELEMENTS + 1, None, True), (PROGRESS_MIN_ELEMENTS, None, False), (10, True, True), (10_000, False, False)]
    for total, progress, shown in cases:
        with progress_bar(total, progress, "x") as bar:
            assert bar.disable is not shown


def test_fast_geometry_kernel_matches_open_cascade(monkeypatch):
    import bimnav.bim.ifc as ifc

    fast = bimnav.load(sample_path(), cache=False, doors="closed")
    monkeypatch.setattr(ifc, "GEOMETRY_LIBRARY", "opencascade")
    occ = bimnav.load(sample_path(), cache=False, doors="closed")
    assert [o.id for o in fast.objects] == [o.id for o in occ.objects]
    for a, b in zip(fast.objects, occ.objects):
        assert _shape(a).symmetric_difference(_shape(b)).area < 1e-9
