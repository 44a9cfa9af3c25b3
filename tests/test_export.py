"""Nav2 / map_server exports read back with a plain PGM and YAML reader written here."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bimnav
from bimnav import export
from navtools import DANGEROUS, GOAL, START, navigator, write_scene


def read_pgm(path):
    """A plain binary PGM (P5) reader: header tokens, then raw 8-bit pixels, row 0 on top."""
    data = open(path, "rb").read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(data[pos:end].decode("ascii"))
        pos = end
    pos += 1  # exactly one whitespace byte after maxval
    magic, w, h, maxval = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    assert magic == "P5" and maxval == 255
    pixels = np.frombuffer(data[pos:], dtype=np.uint8)
    assert pixels.size == w * h, "pixel count must match the header exactly"
    return pixels.reshape(h, w)


def read_map_yaml(path):
    """The flat ``key: value`` subset of YAML that map_server files use, comments skipped."""
    out = {}
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        key, value = (s.strip() for s in line.split(":", 1))
        if value.startswith("["):
            out[key] = [float(v) for v in value.strip("[]").split(",")]
        else:
            try:
                out[key] = float(value) if any(c in value for c in ".e") else int(value)
            except ValueError:
                out[key] = value
    return out


@pytest.fixture()
def nav(tmp_path):
    n = navigator(write_scene(tmp_path / "scene.json"))
    n.tell(DANGEROUS, authority=2)
    return n


def _pixel_of(grid, x, y):
    """Image (row, col) of the cell containing world (x, y): image rows run downwards."""
    i, j = grid.cell_of(x, y)
    return grid.shape[0] - 1 - i, j


def test_nav2_occupancy_map_reads_back(nav, tmp_path):
    files = export.export_nav2(nav, tmp_path / "nav2", plan=nav.plan(START, GOAL))
    meta = read_map_yaml(files["map_yaml"])
    assert set(meta) >= {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}
    assert meta["mode"] == "trinary" and meta["negate"] == 0
    assert meta["resolution"] == pytest.approx(nav.grid.resolution)
    assert meta["origin"] == pytest.approx([*nav.grid.origin, 0.0])
    img = read_pgm(tmp_path / "nav2" / meta["image"])
    assert img.shape == nav.grid.shape
    assert set(np.unique(img)) <= {0, 254}
    assert img[_pixel_of(nav.grid, 2.25, 2.0)] == 0  # inside the robot (x 2.0-2.5, y 1.7-2.3)
    assert img[_pixel_of(nav.grid, 1.0, 1.0)] == 254  # free floor
    assert img[_pixel_of(nav.grid, 5.0, -0.1)] == 0  # the south wall: near the image's bottom
    assert _pixel_of(nav.grid, 5.0, -0.1)[0] > img.shape[0] // 2
    # p = (255 - v) / 255 against the thresholds: black occupied, white free
    p = (255 - img.astype(float)) / 255
    assert ((p > meta["occupied_thresh"]) == (img == 0)).all() and ((p < meta["free_thresh"]) == (img == 254)).all()


def test_nav2_costmap_is_lethal_inscribed_and_scaled_field(nav, tmp_path):
    files = export.export_nav2(nav, tmp_path / "nav2")
    meta = read_map_yaml(files["costmap_yaml"])
    assert meta["mode"] == "raw"
    ref = float(next(l for l in open(files["costmap_yaml"]) if "G_ref:" in l).split("G_ref:")[1])
    assert ref == pytest.approx(files["field_ref"])
    cost = np.flipud(read_pgm(tmp_path / "nav2" / meta["image"]))  # back to grid orientation
    assert cost.max() <= 254
    lethal = cost == 254
    inscribed = cost == 253
    assert lethal[nav.grid.cell_of(2.25, 2.0)]
    assert inscribed[nav.grid.cell_of(2.6, 2.0)]  # 0.1 m from the robot, within robot_radius 0.2 m
    blocked = np.asarray(nav.blocked)
    assert (blocked == (lethal | inscribed)).all()
    free = ~blocked
    field = np.asarray(nav.field)
    expected = np.rint(252 * np.minimum(field[free] / ref, 1.0))
    np.testing.assert_array_equal(cost[free], expected)
    assert cost[free].max() == 252


def test_costmap_field_ref_puts_two_prompts_on_one_scale(nav):
    lethal = np.zeros(nav.grid.shape, bool)
    f = np.asarray(nav.field)
    strong, _ = export.costmap_values(f, lethal, lethal, field_ref=2 * f.max())
    weak, _ = export.costmap_values(f / 2, lethal, lethal, field_ref=2 * f.max())
    assert strong.max() == 126 and weak.max() == 63


def test_path_files_state_the_frame_and_match_the_plan(nav, tmp_path):
    plan = nav.plan(START, GOAL)
    files = export.export_nav2(nav, tmp_path / "nav2", plan=plan)
    doc = json.loads(open(files["path_json"]).read())
    assert doc["frame"]["id"] == "map" and doc["frame"]["units"] == "m"
    np.testing.assert_allclose(doc["points"], plan.path)
    lines = open(files["path_csv"]).read().splitlines()
    assert lines[0].startswith("# bimnav path; frame: map")
    xy = np.array([[float(v) for v in l.split(",")] for l in lines if l and not l.startswith("#") and l != "x,y"])
    np.testing.assert_allclose(xy, plan.path, atol=1e-4)
    assert bimnav.clearance(xy, nav.footprints) == pytest.approx(plan.mdo, abs=1e-3)


def test_write_pgm_round_trips(tmp_path):
    img = np.arange(12, dtype=np.uint8).reshape(3, 4)
    export.write_pgm(tmp_path / "a.pgm", img)
    np.testing.assert_array_equal(read_pgm(tmp_path / "a.pgm"), img)
