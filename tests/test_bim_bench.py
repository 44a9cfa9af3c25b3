"""benches/bench_load.py still runs (on the bundled sample only) and edits only its own section."""

from __future__ import annotations

import importlib.util

from bimtools import REPO


def _bench():
    spec = importlib.util.spec_from_file_location("bench_load", REPO / "benches" / "bench_load.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_bench_load_runs_and_replaces_only_its_section(tmp_path, monkeypatch):
    bench = _bench()
    monkeypatch.setenv("BIMNAV_SAMPLES", str(tmp_path / "none"))  # only the bundled sample
    rows = bench.run(occ=True)
    assert [r["file"] for r in rows] == ["sample_building.ifc"]
    assert rows[0]["objects"] == 10 and rows[0]["cached"] > 0 and rows[0]["occ"] > 0
    text = bench.section(rows)
    assert text.startswith(bench.BEGIN) and text.endswith(bench.END) and "| sample_building.ifc | 13 |" in text
    readme = tmp_path / "README.md"
    readme.write_text(f"# Benchmarks\n\nother\n\n{bench.BEGIN}\nOLD-BODY\n{bench.END}\n\nafter\n")
    monkeypatch.setattr(bench, "README", readme)
    bench.write(text)
    new = readme.read_text()
    assert "OLD-BODY" not in new and "other" in new and new.rstrip().endswith("after") and new.count(bench.BEGIN) == 1
