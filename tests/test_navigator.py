"""Navigator: planning, prompts re-weight without distances, per-room coefficients, priors cache."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bimnav
from navtools import DANGEROUS, GOAL, PRIORS, SAFE, START, TableBackend, navigator, scene_dict, write_scene


@pytest.fixture()
def scene(tmp_path):
    return write_scene(tmp_path / "scene.json")


@pytest.fixture()
def nav(scene):
    return navigator(scene)


def _footprints(d=None):
    d = d or scene_dict()
    return [np.asarray(o["footprint"], float) for o in d["storeys"][0]["objects"]]


def test_astar_plan_is_the_grids_shortest_path_and_mdo_is_exact(nav):
    plan = nav.plan(START, GOAL, planner="astar")
    direct = nav.grid.plan(START, GOAL, blocked=np.asarray(nav.blocked), planner="astar", gamma=0.0)
    assert plan.length == pytest.approx(direct.length)
    assert plan.mdo == pytest.approx(bimnav.clearance(plan.path, _footprints()))
    assert plan.mdo >= nav.robot_radius - 1e-9
    assert plan.coefficients == pytest.approx(PRIORS)
    assert plan.path.shape[1] == 2 and np.allclose(plan.path[0], START, atol=0.05)


def test_risk_is_optimal_for_the_field_cost_and_mha_is_within_its_bound(nav):
    risk = nav.plan(START, GOAL, planner="risk")
    mha = nav.plan(START, GOAL, planner="mha")
    astar = nav.plan(START, GOAL, planner="astar")
    assert risk.cost <= mha.cost + 1e-9
    assert mha.cost <= nav.params.w1 * nav.params.w2 * risk.cost + 1e-9
    assert astar.length <= risk.length + 1e-9
    assert risk.field_integral <= astar.field_integral + 1e-9


def test_field_equals_the_closed_form_potential_of_the_posterior(nav):
    nav.tell(DANGEROUS, source="foreman", authority=2)
    d = scene_dict()["storeys"][0]["objects"]
    post = nav.coefficients
    gains = [nav.params.base_gain * post[o["family"]] for o in d]
    expected = nav.grid.potential(_footprints(), gains=gains, d_max=nav.params.d_max, decay=nav.params.decay)
    np.testing.assert_allclose(nav.field, expected, rtol=1e-9, atol=1e-12)


def test_d_max_mode_uses_the_coefficient_as_reach(scene):
    nav = navigator(scene, mode="d_max")
    d = scene_dict()["storeys"][0]["objects"]
    reach = [nav.params.d_max * PRIORS[o["family"]] for o in d]
    expected = nav.grid.potential(_footprints(), gains=nav.params.base_gain, d_max=reach, decay=nav.params.decay)
    np.testing.assert_allclose(nav.field, expected, rtol=1e-9, atol=1e-12)


def test_tell_and_replan_compute_no_distance(scene, monkeypatch):
    nav = navigator(scene)
    nav.plan(START, GOAL)
    calls = []
    grid_mod = bimnav.grid
    for owner, name in ((grid_mod.Grid, "potential"), (grid_mod.Grid, "occupancy"), (grid_mod.Grid, "field_model"),
                        (grid_mod.FieldModel, "__init__"), (grid_mod.FieldModel, "add")):
        orig = getattr(owner, name)

        def counting(*a, __orig=orig, __name=name, **k):
            calls.append(__name)
            return __orig(*a, **k)

        monkeypatch.setattr(owner, name, counting)
    before = nav.plan(START, GOAL)
    nav.tell(DANGEROUS, authority=2)
    after = nav.plan(START, GOAL)
    assert calls == []
    assert after.coefficients["Grinder"] > before.coefficients["Grinder"]
    assert after.field_integral > 0 and not np.array_equal(after.cells, before.cells) or after.cost > before.cost


def test_safe_prompt_relaxes_only_with_authority_and_dangerous_raises_for_anyone(scene):
    nav = navigator(scene)
    nav.tell(SAFE, source="worker")  # worker: authority 0, cannot relax below the priors
    assert nav.coefficients == pytest.approx(PRIORS)
    nav.tell(SAFE, source="foreman")  # foreman: authority 2 by role
    assert all(nav.coefficients[f] < PRIORS[f] for f in PRIORS)
    assert nav.prompts[-1].authority == 2
    nav.reset()
    nav.tell(DANGEROUS, source="worker")
    assert all(nav.coefficients[f] > PRIORS[f] for f in PRIORS)


def test_room_targeted_prompt_changes_only_that_rooms_objects(scene):
    backend = TableBackend(evidence={"grinding in room B": {"Grinder": 0.95}}, rooms={"grinding in room B": ["B"]})
    nav = navigator(scene, backend=backend)
    field0 = np.array(nav.field)
    rec = nav.tell("grinding in room B", authority=2)
    assert rec.rooms == ("B",)
    coefs = nav.plan(START, GOAL).room_coefficients
    assert coefs[("Grinder", "B")] > PRIORS["Grinder"] + 0.05
    assert coefs[("Grinder", "A")] == pytest.approx(PRIORS["Grinder"])
    changed = np.abs(np.asarray(nav.field) - field0) > 1e-12
    xs, _ = nav.grid.centers()
    # grinder_b (x 8.0-8.5 m) reaches 2 m: nothing west of x = 6 m changes
    assert not changed[:, xs < 5.9].any() and changed[:, xs > 7.5].any()


def test_explain_names_the_prompt_the_coefficients_and_the_path_change(nav):
    nav.plan(START, GOAL)
    nav.tell(DANGEROUS, source="foreman", authority=2, reliability=0.9)
    text = nav.plan(START, GOAL).explain()
    assert DANGEROUS in text and "foreman" in text and "Grinder" in text
    assert "previous plan" in text and "MDO" in text


def test_plan_to_json_and_csv_state_the_frame(nav, tmp_path):
    plan = nav.plan(START, GOAL)
    doc = json.loads(plan.to_json(tmp_path / "p.json"))
    assert doc["frame"]["units"] == "m" and doc["frame"]["id"] == "map"
    np.testing.assert_allclose(np.asarray(doc["points"]), plan.path)
    assert doc["length"] == pytest.approx(plan.length)
    csv_text = plan.to_csv(tmp_path / "p.csv")
    rows = [r for r in csv_text.splitlines() if not r.startswith("#")]
    assert rows[0] == "x,y" and len(rows) == len(plan.path) + 1
    assert "frame" in csv_text.splitlines()[0]


def test_priors_are_cached_per_model_file_and_backend(scene, tmp_path):
    cache = tmp_path / "cache"
    b1 = TableBackend()
    navigator(scene, backend=b1, cache_dir=cache)
    navigator(scene, backend=b1, cache_dir=cache)
    assert b1.prior_calls == 1
    other = TableBackend(tag="other")  # another fingerprint: asked again
    navigator(scene, backend=other, cache_dir=cache)
    assert other.prior_calls == 1
    changed = write_scene(tmp_path / "changed.json", extra=[{"id": "x", "family": "Chair", "footprint": [[9, 3], [9.3, 3], [9.3, 3.3]], "room": "B"}])
    navigator(changed, backend=b1, cache_dir=cache)  # another file content: asked again
    assert b1.prior_calls == 2
    off = TableBackend()
    navigator(scene, backend=off, cache_dir=False)
    navigator(scene, backend=off, cache_dir=False)
    assert off.prior_calls == 2


def test_bad_arguments_raise_bimnav_errors(nav):
    with pytest.raises(bimnav.InvalidParamsError, match="planner"):
        nav.plan(START, GOAL, planner="dfs")
    with pytest.raises(bimnav.StartBlockedError):
        nav.plan((2.25, 2.0), GOAL)  # inside the robot
    with pytest.raises(bimnav.GoalOutOfBoundsError):
        nav.plan(START, (50.0, 2.0))
    with pytest.raises(bimnav.InvalidParamsError):
        nav.tell("  ")
    with pytest.raises(bimnav.InvalidParamsError):
        nav.tell(DANGEROUS, reliability=1.5)
    with pytest.raises(bimnav.InvalidParamsError, match="mode"):
        bimnav.navigator.NavParams(mode="both")


def test_snap_moves_a_blocked_start_to_a_free_cell(nav):
    plan = nav.plan((2.0, 2.0), GOAL, snap=0.5)  # on the robot's edge
    assert plan.length > 0


def test_storey_by_name_and_unknown_storey(scene):
    assert navigator(scene, storey="Level 1").scene.name == "Level 1"
    with pytest.raises(bimnav.BimnavError):
        navigator(scene, storey="Level 9")
