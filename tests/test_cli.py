"""The ``bimnav`` CLI: every subcommand, --json that parses, exit codes and bad arguments."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import bimnav
from bimnav.cli import main
from navtools import DANGEROUS, TableBackend, box, write_scene


@pytest.fixture(autouse=True)
def table_backend(monkeypatch):
    """``--backend table`` gives the deterministic test backend (no model, no network)."""
    real = bimnav.language.get_backend
    monkeypatch.setattr(bimnav.language, "get_backend", lambda spec: TableBackend() if spec == "table" else real(spec))


@pytest.fixture()
def scene(tmp_path):
    return str(write_scene(tmp_path / "scene.json"))


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    return code, json.loads(out), err


COMMON = ("--backend", "table", "--no-cache")


@pytest.mark.parametrize("sub", ["demo", "plan", "families", "field", "experiment", "reliability"])
def test_every_subcommand_has_help(capsys, sub):
    code, out, _ = run(capsys, sub, "--help")
    assert code == 0 and "usage: bimnav " + sub in out and "exit codes" in out


def test_top_level_help_version_and_no_command(capsys):
    assert run(capsys, "--help")[0] == 0
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.startswith("bimnav ")
    assert run(capsys, )[0] == 2


def test_plan_json(capsys, scene, tmp_path):
    code, doc, _ = run_json(capsys, "plan", scene, "--start", "0.8,2", "--goal", "5.2,2", *COMMON,
                            "--prompt", DANGEROUS, "--source", "foreman", "--authority", "2", "--reliability", "0.9",
                            "--plot", tmp_path / "p.png", "--export-nav2", tmp_path / "nav2")
    assert code == 0
    assert doc["length"] > 4.0 and doc["mdo"] > 0.2 and doc["frame"]["units"] == "m"
    assert doc["prompts"] == [{"prompt": DANGEROUS, "source": "foreman", "authority": 2, "reliability": 0.9}]
    assert doc["coefficients"]["Grinder"] > 0.8
    assert len(doc["figures"]) == 2 and all((tmp_path / f).exists() for f in doc["figures"])
    assert (tmp_path / "nav2" / "map.yaml").exists() and (tmp_path / "nav2" / "path.csv").exists()


def test_plan_text_explains(capsys, scene):
    code, out, _ = run(capsys, "plan", scene, "--start", "0.8,2", "--goal", "5.2,2", "--planner", "astar", *COMMON)
    assert code == 0 and "length" in out and "MDO" in out


@pytest.mark.parametrize("argv, fragment", [
    (["--start", "zero,2", "--goal", "5.2,2"], "X,Y"),
    (["--start", "0.8,2"], "--goal"),
    (["--start", "0.8,2", "--goal", "5.2,2", "--source", "x"], "must follow a --prompt"),
    (["--start", "0.8,2", "--goal", "5.2,2", "--prompt", "p", "--reliability", "2"], "[0, 1]"),
    (["--start", "0.8,2", "--goal", "5.2,2", "--planner", "dfs"], "invalid choice"),
    (["--start", "0.8,2", "--goal", "5.2,2", "--resolution", "-1"], "> 0"),
])
def test_bad_arguments_exit_2(capsys, scene, argv, fragment):
    code, _, err = run(capsys, "plan", scene, *argv, *COMMON)
    assert code == 2 and fragment in err


@pytest.mark.parametrize("start, goal, code, fragment", [
    ("0.8,2", "50,2", 2, "GoalOutOfBounds"),           # outside the model: a bad argument
    ("2.25,2.0", "5.2,2", 4, "StartBlocked"),           # inside the robot
    ("0.8,2", "9.0,1.0", 4, "NoPath"),                 # room B's corner is walled off below
])
def test_planning_failures_have_their_exit_codes(capsys, tmp_path, start, goal, code, fragment):
    cage = [{"id": f"c{k}", "family": "Wall", "footprint": fp, "room": "B"}
            for k, fp in enumerate([box(8.3, 0, 8.4, 1.6), box(8.3, 1.6, 10, 1.7)])]
    scene = write_scene(tmp_path / "caged.json", extra=cage)
    got, doc, err = run_json(capsys, "plan", scene, "--start", start, "--goal", goal, *COMMON)
    assert got == code and doc["error"]["exit_code"] == code and fragment in doc["error"]["type"] + err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    if code == 4 and "Blocked" in doc["error"]["type"]:
        assert "--snap M" in err and "snap=" not in err


@pytest.mark.parametrize("name, content, fragment", [
    ("missing.ifc", None, "missing.ifc"),
    ("broken.ifc", "ISO-10303-21;\nthis is not ifc", "broken.ifc"),
    ("model.xyz", "x", "model.xyz"),
    ("bad.json", "{not json", "bad.json"),
])
def test_bad_input_files_exit_3(capsys, tmp_path, name, content, fragment):
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    code, _, err = run(capsys, "families", path, *COMMON)
    assert code == 3 and fragment in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_unknown_storey_is_a_bad_argument(capsys, scene):
    code, _, err = run(capsys, "families", scene, "--storey", "Level 9", *COMMON)
    assert code == 2 and "Level 1" in err  # the message lists the valid storeys


def test_debug_shows_the_traceback(scene):
    with pytest.raises(bimnav.PlanningError):
        main(["plan", scene, "--start", "2.25,2", "--goal", "5.2,2", *COMMON, "--debug"])


def test_families_json(capsys, scene):
    code, doc, _ = run_json(capsys, "families", scene, *COMMON)
    assert code == 0 and doc["storey"] == "Level 1"
    rows = {r["family"]: r for r in doc["families"]}
    assert rows["Grinder"]["count"] == 2 and rows["Wall"]["count"] == 6 and rows["Grinder"]["prior"] == 0.8
    code, out, _ = run(capsys, "families", scene, *COMMON)
    assert code == 0 and "Grinder" in out


def test_field_npy_with_sidecar_and_png(capsys, scene, tmp_path):
    code, doc, _ = run_json(capsys, "field", scene, "--out", tmp_path / "f.npy", *COMMON)
    assert code == 0
    field = np.load(tmp_path / "f.npy")
    side = json.loads((tmp_path / "f.json").read_text())
    assert list(field.shape) == side["shape"] == doc["shape"] and side["resolution"] == 0.05
    assert field.max() == pytest.approx(doc["max"])
    code, doc, _ = run_json(capsys, "field", scene, "--out", tmp_path / "f.png", "--prompt", DANGEROUS, *COMMON)
    assert code == 0 and [p.rsplit("/", 1)[1] for p in doc["files"]] == ["f.png", "f@2x.png"]
    assert run(capsys, "field", scene, "--out", tmp_path / "f.tif", *COMMON)[0] == 2


def test_experiment_json_and_figures(capsys, scene, tmp_path):
    code, doc, _ = run_json(capsys, "experiment", scene, "--start", "0.8,2", "--goal", "5.2,2", "--planner", "risk",
                            "--out", tmp_path / "figs", *COMMON)
    assert code == 0
    assert [s["name"] for s in doc["scenarios"]] == ["baseline", "safe", "dangerous"]
    base, safe, danger = doc["scenarios"]
    assert base["prompt"] is None and danger["coefficients"]["Grinder"] > base["coefficients"]["Grinder"]
    assert safe["coefficients"]["Grinder"] < base["coefficients"]["Grinder"]
    names = {p.rsplit("/", 1)[1] for p in doc["figures"]}
    assert {"fig3_fields.png", "fig4_baseline.png", "fig5_safe.png", "fig6_dangerous.png", "paths@2x.png"} <= names
    code, out, _ = run(capsys, "experiment", scene, "--start", "0.8,2", "--goal", "5.2,2", *COMMON)
    assert code == 0 and "Table 1" in out and "Table 3" in out


def test_reliability_json(capsys, scene):
    code, doc, _ = run_json(capsys, "reliability", scene, "--backend", "table", "--n", "2")
    assert code == 0 and doc["n"] == 2
    assert run(capsys, "reliability", scene, "--backend", "table", "--n", "0")[0] == 2


def test_demo_refuses_a_folder_of_someone_elses_files(capsys, tmp_path):
    (tmp_path / "thesis.tex").write_text("mine")
    code, _, err = run(capsys, "demo", "--out", tmp_path, "--backend", "table")
    assert code == 2 and "--force" in err
    assert (tmp_path / "thesis.tex").read_text() == "mine"


def test_the_installed_entry_point_returns_exit_codes(tmp_path):
    cmd = [sys.executable, "-m", "bimnav.cli"]
    done = subprocess.run(cmd + ["families", str(tmp_path / "none.ifc")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 3 and "none.ifc" in done.stderr and "Traceback" not in done.stderr
    done = subprocess.run(cmd + ["plan", "--help"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "--export-nav2" in done.stdout
