"""``bimnav demo``: the README's main job, on the bundled sample with the embedded backend."""

from __future__ import annotations

import json
import struct

import pytest

import bimnav
from bimnav.cli import main


def png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    try:
        bimnav.language.get_backend("embedded").prior(["Wall"])
    except bimnav.language.ModelNotInstalledError as exc:  # pragma: no cover - CI installs it
        pytest.skip(str(exc))
    out = tmp_path_factory.mktemp("demo") / "bimnav-demo"
    return out


def test_demo_json_reproduces_the_paper_and_writes_the_figures(demo, capsys):
    assert main(["demo", "--out", str(demo), "--json", "--no-cache"]) == 0
    doc = json.loads(capsys.readouterr().out)
    names = [s["name"] for s in doc["scenarios"]]
    assert names == ["baseline", "safe", "dangerous"]
    for s in doc["scenarios"]:
        assert {"name", "prompt", "length", "mdo", "coefficients"} <= set(s)
        assert set(s["coefficients"]) == {"Wall", "Grinder", "Chainsaw", "Robot", "Chair"}
    base, safe, danger = doc["scenarios"]
    assert base["prompt"] is None and "safe" in safe["prompt"] and "dangerous" in danger["prompt"]
    assert danger["mdo"] >= 1.5 * base["mdo"] and danger["length"] <= 1.25 * base["length"]
    assert abs(safe["length"] - base["length"]) <= 0.01 * base["length"] and safe["mdo"] >= base["mdo"]
    assert all(doc["checks"].values())
    figures = [p for p in doc["figures"]]
    assert len(figures) == 10
    for one in (p for p in figures if "@2x" not in p):
        w, h = png_size(one)
        w2, h2 = png_size(one.replace(".png", "@2x.png"))
        assert (w2, h2) == (2 * w, 2 * h)
    assert doc["seconds"] < 60


def test_demo_text_prints_the_tables_and_may_rerun_in_its_own_folder(demo, capsys):
    assert main(["demo", "--out", str(demo), "--no-cache"]) == 0  # same folder: it holds the marker
    out = capsys.readouterr().out
    assert "Table 1" in out and "Table 2" in out and "Table 3" in out and "paper" in out
    assert out.count("PASS") == 4
