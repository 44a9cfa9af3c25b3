"""The disk cache: keyed by content and options, used on the second load, overridable, off-able."""

from __future__ import annotations

import pytest

import bimnav
import bimnav.bim.loader as loader
from bimnav.bim import cache
from bimnav.bim import sample_path


@pytest.fixture
def counted(monkeypatch):
    """Count calls of the IFC reader (the triangulating, slicing part of a load)."""
    calls = {"n": 0}
    real = loader.READERS["ifc"]

    def reader(*args, **kwargs):
        calls["n"] += 1
        return real(*args, **kwargs)

    monkeypatch.setitem(loader.READERS, "ifc", reader)
    return calls


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "model.ifc"
    path.write_bytes(sample_path().read_bytes())
    return path


def _entries(directory):
    return sorted(p.name for p in directory.glob("*.json")) if directory.exists() else []


def test_second_load_comes_from_the_cache(tmp_path, model, counted):
    d = tmp_path / "cache"
    first = bimnav.load(model, cache=d)
    assert counted["n"] == 1 and not first.from_cache and len(_entries(d)) == 1
    second = bimnav.load(model, cache=d)
    assert counted["n"] == 1 and second.from_cache  # the reader was not called again
    assert second.families() == first.families()
    assert [o.footprint[0].tolist() for o in second.objects] == [o.footprint[0].tolist() for o in first.objects]
    assert second.source == str(model)


def test_cache_never_runs_the_slicer_on_a_hit(tmp_path, model, monkeypatch):
    d = tmp_path / "cache"
    bimnav.load(model, cache=d)

    def no_slicing(*args, **kwargs):
        raise AssertionError("sliced again")

    import bimnav.bim.elements as elements

    monkeypatch.setattr(elements, "slice_mesh", no_slicing)
    assert bimnav.load(model, cache=d).from_cache


def test_key_depends_on_options_and_content(tmp_path, model, counted):
    d = tmp_path / "cache"
    bimnav.load(model, cache=d)
    bimnav.load(model, cache=d, height=0.5)
    bimnav.load(model, cache=d, slicing="band")
    bimnav.load(model, cache=d, doors="closed")
    assert counted["n"] == 4 and len(_entries(d)) == 4
    bimnav.load(model, cache=d, aliases={"Chair": "Seat"})  # aliases apply after the cache
    assert counted["n"] == 4
    model.write_bytes(model.read_bytes().replace(b"Grinder-1", b"Grinder-9"))
    changed = bimnav.load(model, cache=d)
    assert counted["n"] == 5 and any(o.name == "Grinder-9" for o in changed.objects)


def test_aliases_do_not_leak_into_the_cache(tmp_path, model):
    d = tmp_path / "cache"
    assert "Seat" in bimnav.load(model, cache=d, aliases={"Chair": "Seat"}).families()
    assert "Chair" in bimnav.load(model, cache=d).families()


def test_cache_off_writes_nothing(tmp_path, model, counted, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "env"))
    bimnav.load(model, cache=False)
    bimnav.load(model, cache=False)
    assert counted["n"] == 2 and not (tmp_path / "env").exists()


def test_cache_locations(tmp_path, monkeypatch):
    monkeypatch.delenv("BIMNAV_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir(True) == tmp_path / "xdg" / "bimnav"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_dir(True) == tmp_path / "home" / ".cache" / "bimnav"
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "env"))
    assert cache.cache_dir(True) == tmp_path / "env"
    assert cache.cache_dir(tmp_path / "given") == tmp_path / "given"
    assert cache.cache_dir(False) is None


def test_env_cache_dir_is_used_by_default(tmp_path, model, counted, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "env"))
    bimnav.load(model)
    assert bimnav.load(model).from_cache and counted["n"] == 1
    assert len(_entries(tmp_path / "env")) == 1


def test_corrupt_entry_is_a_miss_and_is_rewritten(tmp_path, model, counted):
    d = tmp_path / "cache"
    bimnav.load(model, cache=d)
    (entry,) = d.glob("*.json")
    entry.write_text("{ truncated")
    again = bimnav.load(model, cache=d)
    assert not again.from_cache and counted["n"] == 2
    assert bimnav.load(model, cache=d).from_cache


def test_unwritable_cache_dir_does_not_fail_the_load(tmp_path, model):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    b = bimnav.load(model, cache=blocker / "sub")
    assert b.families() and not b.from_cache


def test_key_includes_the_bimnav_version():
    a = cache.cache_key("abc", {"height": 0.3}, "0.1.0")
    assert a != cache.cache_key("abc", {"height": 0.3}, "0.2.0")
    assert a != cache.cache_key("abd", {"height": 0.3}, "0.1.0")
    assert a == cache.cache_key("abc", {"height": 0.3}, "0.1.0")
