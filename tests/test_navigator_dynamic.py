"""Navigator: observed objects update incrementally and equal a full rebuild; thread safety."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import bimnav
from navtools import DANGEROUS, GOAL, START, TableBackend, box, in_reach_window, navigator, write_scene

FORKLIFT = box(4.6, 0.6, 5.2, 1.4)
FORKLIFT_MOVED = box(4.4, 2.6, 5.0, 3.4)


def _rebuilt(tmp_path, name, footprint, family="Forklift", backend=None):
    scene = write_scene(tmp_path / name, extra=[{"id": "f", "family": family, "footprint": footprint, "room": "A"}])
    return navigator(scene, backend=backend)


def _assert_same_state(a, b):
    np.testing.assert_allclose(a.field, b.field, rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(a.blocked, b.blocked)


@pytest.fixture()
def scene(tmp_path):
    return write_scene(tmp_path / "scene.json")


def test_observe_equals_a_full_rebuild_with_the_object_in_the_model(scene, tmp_path):
    nav = navigator(scene)
    nav.plan(START, GOAL)  # a cached state exists before the observation
    nav.observe("Forklift", np.asarray(FORKLIFT), id="f1")
    _assert_same_state(nav, _rebuilt(tmp_path, "full.json", FORKLIFT))
    assert nav.observed == {"f1": "Forklift"}


def test_move_and_forget_equal_a_full_rebuild(scene, tmp_path):
    nav = navigator(scene)
    fresh = np.array(nav.field), np.array(nav.blocked)
    nav.observe("Forklift", FORKLIFT, id="f1")
    nav.plan(START, GOAL)
    nav.move("f1", FORKLIFT_MOVED)
    _assert_same_state(nav, _rebuilt(tmp_path, "moved.json", FORKLIFT_MOVED))
    nav.forget("f1")
    np.testing.assert_allclose(nav.field, fresh[0], rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(nav.blocked, fresh[1])
    with pytest.raises(bimnav.InvalidParamsError, match="f1"):
        nav.forget("f1")


def test_observe_touches_only_cells_within_reach(scene):
    nav = navigator(scene)
    f0, b0 = np.array(nav.field), np.array(nav.blocked)
    nav.observe("Forklift", FORKLIFT)
    window = in_reach_window(nav.grid, FORKLIFT, nav.params.d_max + nav.grid.resolution)
    assert np.array_equal(np.asarray(nav.field)[~window], f0[~window])
    assert np.array_equal(np.asarray(nav.blocked)[~window], b0[~window])
    assert (np.asarray(nav.field) != f0).any() and (np.asarray(nav.blocked) != b0).any()


def test_unseen_family_gets_a_prior_and_the_earlier_prompts(scene, tmp_path):
    backend = TableBackend(priors={"Wall": 0.2, "Grinder": 0.8, "Chainsaw": 0.9, "Robot": 0.7, "Chair": 0.3, "Forklift": 0.6})
    nav = navigator(scene, backend=backend)
    nav.tell(DANGEROUS, authority=2)
    calls = backend.prior_calls
    nav.observe("Forklift", FORKLIFT, id="f1")
    assert backend.prior_calls == calls + 1
    assert nav.priors["Forklift"] == pytest.approx(0.6)
    assert nav.coefficients["Forklift"] > 0.6  # the dangerous prompt applies to it too
    other = _rebuilt(tmp_path, "full.json", FORKLIFT, backend=TableBackend(priors=backend.priors))
    other.tell(DANGEROUS, authority=2)
    assert nav.coefficients["Forklift"] == pytest.approx(other.coefficients["Forklift"])
    _assert_same_state(nav, other)


def test_prompt_after_observe_reweights_the_observed_object_too(scene, tmp_path):
    nav = navigator(scene)
    nav.observe("Grinder", FORKLIFT, id="g2", room="A")
    nav.tell(DANGEROUS, authority=2)
    other = _rebuilt(tmp_path, "full.json", FORKLIFT, family="Grinder")
    other.tell(DANGEROUS, authority=2)
    _assert_same_state(nav, other)


def test_observed_object_blocks_and_counts_in_mdo(scene):
    nav = navigator(scene)
    wall = box(3.0, 0.0, 3.2, 4.0)  # closes room A across its width
    nav.observe("Barrier", wall, id="b")
    with pytest.raises(bimnav.NoPathError):
        nav.plan(START, GOAL, planner="astar")
    nav.move("b", box(3.0, 0.0, 3.2, 0.5))
    plan = nav.plan(START, GOAL, planner="astar")
    assert plan.mdo <= bimnav.clearance(plan.path, [np.asarray(box(3.0, 0.0, 3.2, 0.5))]) + 1e-9


def test_duplicate_id_and_bad_footprint(scene):
    nav = navigator(scene)
    nav.observe("Forklift", FORKLIFT, id="f1")
    with pytest.raises(bimnav.InvalidParamsError, match="exists"):
        nav.observe("Forklift", FORKLIFT, id="f1")
    with pytest.raises(bimnav.InvalidParamsError):
        nav.observe("Forklift", [(0, 0), (1, 1)])
    with pytest.raises(bimnav.InvalidParamsError):
        nav.observe("Forklift", [(0, 0), (1, float("nan")), (1, 1)])


def test_two_threads_plan_the_same_as_one(scene):
    nav = navigator(scene)
    nav.tell(DANGEROUS, authority=2)
    jobs = [(START, GOAL, "mha"), (START, GOAL, "risk"), ((1.0, 1.0), (8.5, 3.0), "astar"), ((1.0, 3.5), (9.0, 0.5), "mha")]
    serial = [nav.plan(s, g, planner=p) for s, g, p in jobs]
    results = {}

    def worker(tid):
        results[tid] = [nav.plan(s, g, planner=p) for s, g, p in jobs]

    threads = [threading.Thread(target=worker, args=(t,)) for t in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for tid in range(2):
        for a, b in zip(serial, results[tid]):
            np.testing.assert_array_equal(a.cells, b.cells)
            assert (a.length, a.mdo, a.cost) == (b.length, b.mdo, b.cost)


def test_plans_during_concurrent_mutations_see_one_consistent_state(scene):
    nav = navigator(scene)
    states = {}
    for n in range(2):  # the two states the mutator alternates between, planned alone
        if n:
            nav.observe("Forklift", FORKLIFT, id="f")
        states[n] = nav.plan(START, GOAL, planner="risk").cost
    nav.forget("f")
    stop = threading.Event()

    def mutate():
        while not stop.is_set():
            nav.observe("Forklift", FORKLIFT, id="f")
            nav.forget("f")

    t = threading.Thread(target=mutate)
    t.start()
    try:
        costs = [nav.plan(START, GOAL, planner="risk").cost for _ in range(6)]
    finally:
        stop.set()
        t.join()
    assert all(c in (states[0], states[1]) for c in costs)


def test_a_published_snapshot_never_changes(scene):
    nav = navigator(scene)
    field, blocked = nav.field, nav.blocked
    f0, b0 = field.copy(), blocked.copy()
    nav.observe("Forklift", FORKLIFT, id="f1")
    nav.tell(DANGEROUS, authority=2)
    np.testing.assert_array_equal(field, f0)
    np.testing.assert_array_equal(blocked, b0)
    assert not field.flags.writeable and not blocked.flags.writeable
    assert not np.array_equal(nav.field, f0)
