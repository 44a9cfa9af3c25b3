"""bimnav scene JSON: the hand-written format, its validation and its round trip."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bimnav
from bimnav import BimLoadError
from bimnav.bim import BimWarning
from bimnav.bim.scene_json import dumps, to_dict
from bimtools import area

HAND = {
    "bimnav_scene": 1,
    "units": "m",
    "storeys": [
        {
            "name": "Level 1",
            "elevation": 0.0,
            "objects": [
                {"id": "g1", "family": "Grinder", "footprint": [[1, 1], [1.5, 1], [1.5, 1.4], [1, 1.4]], "room": "A"},
                {"id": "t1", "family": "Table", "footprint": [[[3, 1], [3.1, 1], [3.1, 1.1]], [[4, 1], [4.1, 1], [4.1, 1.1]]]},
                {"family": "Chair", "footprint": [[7, 1], [7.4, 1], [7.4, 1.4], [7, 1.4], [7, 1]]},
            ],
            "rooms": [
                {"name": "A", "footprint": [[0, 0], [6, 0], [6, 4], [0, 4]]},
                {"name": "B", "long_name": "Store", "footprint": [[6, 0], [10, 0], [10, 4], [6, 4]]},
            ],
        }
    ],
}


def _write(tmp_path, data, name="scene.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def test_hand_written_scene(tmp_path):
    b = bimnav.load(_write(tmp_path, HAND))
    s = b.storey("Level 1")
    g, t, c = s.objects
    assert (g.id, g.family, g.room) == ("g1", "Grinder", "A")
    assert len(t.footprint) == 2 and t.room == "A"  # several parts; room from the centroid
    assert c.id == "Level 1-2" and c.room == "B" and len(c.footprint[0]) == 4  # closing point dropped
    assert [(r.name, r.long_name) for r in s.rooms] == [("A", ""), ("B", "Store")]
    assert s.bounds == (0.0, 0.0, 10.0, 4.0)
    assert all(r.dtype == np.float64 for o in s.objects for r in o.footprint)
    assert b.families() == {"Grinder": 1, "Table": 1, "Chair": 1}


def test_units_scale_everything(tmp_path):
    mm = json.loads(json.dumps(HAND))
    mm["units"] = "mm"
    for s in mm["storeys"]:
        s["elevation"] = 3000
        for item in s["objects"] + s["rooms"]:
            item["footprint"] = (np.asarray(item["footprint"], dtype=object) * 1000).tolist() if item.get("id") != "t1" else [
                (np.asarray(r) * 1000).tolist() for r in item["footprint"]]
    b = bimnav.load(_write(tmp_path, mm))
    ref = bimnav.load(_write(tmp_path, HAND, "m.json"))
    assert b.storeys[0].elevation == 3.0
    for o, r in zip(b.objects, ref.objects):
        assert all(np.allclose(x, y) for x, y in zip(o.footprint, r.footprint))
    with pytest.warns(BimWarning, match="using units='m' as asked"):
        forced = bimnav.load(_write(tmp_path, mm, "mm.json"), units="m")
    assert forced.storeys[0].bounds[2] == 10000.0


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda d: d.pop("bimnav_scene"), r"bimnav_scene: not a bimnav scene"),
        (lambda d: d.update(bimnav_scene=2), r"bimnav_scene: unsupported version 2"),
        (lambda d: d.update(units="parsec"), r"units: units must be one of"),
        (lambda d: d.update(storeys=[]), r"storeys: needs a non-empty list"),
        (lambda d: d["storeys"][0].pop("name"), r"storeys\[0\]: missing field 'name'"),
        (lambda d: d["storeys"][0].update(elevation="high"), r"storeys\[0\]\.elevation: must be a finite number"),
        (lambda d: d["storeys"][0].update(objects={}), r"storeys\[0\]\.objects: must be a list"),
        (lambda d: d["storeys"][0]["objects"].append(3), r"storeys\[0\]\.objects\[3\]: an object must be an object"),
        (lambda d: d["storeys"][0]["objects"][1].update(footprint=[[0, 0], [1, 1]]),
         r"storeys\[0\]\.objects\[1\]\.footprint: needs at least 3 points, got 2"),
        (lambda d: d["storeys"][0]["objects"][0].update(footprint=[]), r"objects\[0\]\.footprint: needs at least 3 points"),
        (lambda d: d["storeys"][0]["objects"][0].pop("footprint"), r"objects\[0\]\.footprint: needs at least 3 points"),
        (lambda d: d["storeys"][0]["objects"][0].update(footprint=[[0, 0], [1, "a"], [1, 1]]),
         r"objects\[0\]\.footprint\[1\]: a point must be \[x, y\]"),
        (lambda d: d["storeys"][0]["objects"][1]["footprint"][1].pop(),
         r"objects\[1\]\.footprint\[1\]: needs at least 3 points"),
        (lambda d: d["storeys"][0]["objects"][0].update(family=["a"]), r"objects\[0\]\.family: must be a string"),
        (lambda d: d["storeys"][0]["objects"][0].update(z_range=[1]), r"objects\[0\]\.z_range: must be \[zmin, zmax\]"),
        (lambda d: d["storeys"][0]["rooms"][0].pop("name"), r"rooms\[0\]: missing field 'name'"),
        (lambda d: d["storeys"][0]["rooms"][1].update(footprint=[[0, 0], [1, 0], [2, 0]]),
         r"rooms\[1\]\.footprint: the polygon has zero area"),
    ],
)
def test_validation_names_the_file_and_the_field(tmp_path, edit, match):
    data = json.loads(json.dumps(HAND))
    edit(data)
    with pytest.raises(BimLoadError, match=r"^scene\.json: (storeys\[0\]\.)?" + match):
        bimnav.load(_write(tmp_path, data))


def test_not_json(tmp_path):
    with pytest.raises(BimLoadError, match=r"scene\.json: not valid JSON \(line 1, column 2"):
        bimnav.load(_write(tmp_path, "{oops"))
    bad = tmp_path / "bin.json"
    bad.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(BimLoadError, match=r"bin\.json: not a UTF-8 text file"):
        bimnav.load(bad)


def test_round_trip_is_exact_and_readable(tmp_path):
    b = bimnav.load(_write(tmp_path, HAND))
    out = tmp_path / "out.json"
    b.to_json(out)
    text = out.read_text()
    assert '"footprint": [[1.0,1.0],[1.5,1.0],[1.5,1.4],[1.0,1.4]]' in text  # one line per footprint
    again = bimnav.load(out)
    assert to_dict(again)["storeys"] == to_dict(b)["storeys"]
    assert json.loads(dumps(to_dict(b))) == to_dict(b)


def test_round_trip_of_the_sample_keeps_every_field(tmp_path):
    b = bimnav.load(bimnav.bim.sample_path(), cache=False)
    b.to_json(tmp_path / "s.json")
    j = bimnav.load(tmp_path / "s.json")
    for o1, o2 in zip(b.objects, j.objects):
        assert (o1.id, o1.family, o1.ifc_class, o1.name, o1.room, o1.z_range, o1.original_name, o1.original_family) == (
            o2.id, o2.family, o2.ifc_class, o2.name, o2.room, o2.z_range, o2.original_name, o2.original_family)
        assert area(o1.footprint) == area(o2.footprint)
    assert j.storeys[0].rooms[0].id == b.storeys[0].rooms[0].id


def test_storey_option_selects_a_storey(tmp_path):
    data = json.loads(json.dumps(HAND))
    data["storeys"].append({"name": "Level 2", "elevation": 3.0, "objects": []})
    path = _write(tmp_path, data)
    assert [s.name for s in bimnav.load(path, storey="Level 2").storeys] == ["Level 2"]
    assert [s.name for s in bimnav.load(path, storey=0).storeys] == ["Level 1"]
    with pytest.raises(bimnav.InvalidParamsError, match=r"no storey 'Roof'.*Level 1.*Level 2"):
        bimnav.load(path, storey="Roof")
