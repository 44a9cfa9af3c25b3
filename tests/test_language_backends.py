"""Reply validation (with hypothesis), the fixed backend, get_backend, and the reliability study."""

from __future__ import annotations

import json
import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bimnav
from bimnav.language import Backend, Evidence, Fixed, OpenAI, get_backend, reliability
from bimnav.language.cache import ResponseCache
from bimnav.language.validate import ReplyInvalid, extract_json, parse_values

FAMS = ["Wall", "Grinder", "Welding machine"]


def test_bare_fenced_and_nested_replies():
    assert parse_values('{"Wall": 0.1}', FAMS)[0] == {"Wall": 0.1, "Grinder": 0.5,
                                                        "Welding machine": 0.5}
    vals, extra = parse_values('```json\n{"by_family": {"welding_machine": 0.9}, '
                               '"rooms": ["A"], "confidence": 0.4}\n```', FAMS)
    assert vals["Welding machine"] == 0.9 and extra == {"rooms": ["A"], "confidence": 0.4}
    assert parse_values('{"Wall": "80%"}', FAMS)[0]["Wall"] == pytest.approx(0.8)


@pytest.mark.parametrize("content, why", [
    ("", "empty"), ("no json", "no JSON object"), ('{"Wall": "high"}', "not a number"),
    ('{"Wall": NaN}', "finite"), ('{"Wall": true}', "boolean"), ('{"Door": 0.2}', "none of"),
])
def test_invalid_replies_say_why(content, why):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ReplyInvalid, match=why):
            parse_values(content, FAMS)


json_values = st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.text(max_size=5),
                           lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=8), c, max_size=3),
                           max_leaves=8)


@given(st.one_of(st.text(max_size=60), json_values.map(lambda v: json.dumps(v))),
       st.sampled_from(["", "```json\n{}\n```", "Here: {}"]))
@settings(max_examples=200)
def test_malformed_replies_never_crash_or_escape_bounds(payload, wrapper):
    content = wrapper.replace("{}", payload) if wrapper else payload
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            values, _ = parse_values(content, FAMS)
        except ReplyInvalid:
            return
    assert set(values) == set(FAMS) and all(0.0 < v < 1.0 for v in values.values())


@given(st.dictionaries(st.sampled_from(FAMS), st.floats(-5, 5), min_size=1))
def test_any_numbers_come_back_clamped(table):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        values, _ = parse_values(json.dumps(table), FAMS)
    assert all(0.0 < v < 1.0 for v in values.values())


def test_extract_json_prefers_the_first_object():
    assert extract_json('text {"a": 1} more {"b": 2}') == {"a": 1}


def test_fixed_backend_is_deterministic():
    b = Fixed({"Wall": 0.2}, evidence={"danger": {"*": 0.8, "Wall": 0.6}},
              rooms={"danger": ["A"]})
    ev = b.evidence("Danger in room A", ["Wall", "Grinder"], rooms=["A", "B"])
    assert ev.by_family == {"Wall": 0.6, "Grinder": 0.8} and ev.rooms == ["A"]
    assert b.evidence("hello", ["Wall"]).by_family == {"Wall": 0.5}
    assert b.fingerprint == Fixed({"Wall": 0.2}, evidence={"danger": {"*": 0.8, "Wall": 0.6}},
                                  rooms={"danger": ["A"]}).fingerprint
    assert isinstance(b, Backend) and isinstance(ev, Evidence)


def test_get_backend_specs():
    assert isinstance(get_backend("fixed"), Fixed)
    llm = get_backend("ollama:llama3.1", cache=False)
    assert isinstance(llm, OpenAI) and llm.base_url == "http://127.0.0.1:11434/v1"
    assert llm.model == "llama3.1" and llm.name == "ollama:llama3.1"
    assert get_backend("openai:gpt-4o", cache=False).model == "gpt-4o"
    mine = Fixed()
    assert get_backend(mine) is mine
    with pytest.raises(ValueError, match="embedded"):
        get_backend("gpt")
    with pytest.raises(TypeError):
        get_backend(42)
    assert bimnav.language.get_backend is get_backend


def test_cache_refuses_credentials(tmp_path):
    with pytest.raises(ValueError, match="credentials"):
        ResponseCache(tmp_path).key({"api_key": "x"})


def test_reliability_table_layout():
    backend = Fixed({"Wall": 0.3, "Grinder": 0.7},
                    evidence={"incredibly safe": {"*": 0.2}, "incredibly dangerous": {"*": 0.9}})
    r = reliability(backend, ["Wall", "Grinder"], n=5, progress=False)
    lines = r.table().splitlines()
    assert lines[0].split(" | ") == ["BIM family", "Original Value", "Safe Prompt",
                                     "Dangerous Prompt"]
    assert lines[2].startswith("Wall") and "0.30 ± 0.00" in lines[2] and "0.90 ± 0.00" in lines[2]
    assert r.mean("safe", "Grinder") == pytest.approx(0.2) and r.std("none", "Wall") == 0.0
    assert len(r.runs["dangerous"]["Wall"]) == 5
    with pytest.raises(ValueError):
        reliability(backend, ["Wall"], n=0)


@pytest.mark.parametrize("module", [
    "bimnav.language", "bimnav.language.fixed", "bimnav.language.validate",
    "bimnav.language.cache", "bimnav.language.polarity", "bimnav.language.reliability",
    "bimnav.fusion.rules", "bimnav.fusion.belief",
])
def test_doc_examples_run(module, tmp_path, monkeypatch):
    import doctest
    import importlib

    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # validate's example clamps on purpose
        result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
