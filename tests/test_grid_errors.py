"""Every bad input named in the core issue gets a clear bimnav error, never a crash."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import bimnav

SQ = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]])


@pytest.fixture
def grid():
    return bimnav.Grid(origin=(0.0, 0.0), resolution=0.1, shape=(30, 40))


def test_hierarchy():
    assert issubclass(bimnav.PlanningError, bimnav.BimnavError)
    for cls in (bimnav.StartBlockedError, bimnav.GoalBlockedError, bimnav.NoPathError, bimnav.StartOutOfBoundsError,
                bimnav.ExpansionLimitError, bimnav.CancelledError):
        assert issubclass(cls, bimnav.PlanningError)
    assert issubclass(bimnav.ShapeError, ValueError) and issubclass(bimnav.DTypeError, TypeError)


@pytest.mark.parametrize("kwargs, match", [
    (dict(resolution=0.0), "resolution"),
    (dict(resolution=-1.0), "resolution"),
    (dict(resolution=float("nan")), "resolution"),
    (dict(shape=(0, 10)), "shape"),
    (dict(shape=(10, 0)), "shape"),
    (dict(origin=(float("nan"), 0.0)), "origin"),
    (dict(origin=(0.0, float("inf"))), "origin"),
])
def test_bad_grid(kwargs, match):
    args = dict(origin=(0.0, 0.0), resolution=0.1, shape=(10, 10)) | kwargs
    with pytest.raises(bimnav.InvalidParamsError, match=match):
        bimnav.Grid(**args)


def test_grid_too_large_is_refused_with_byte_count():
    with pytest.raises(bimnav.GridTooLargeError, match=r"\d+ bytes"):
        bimnav.Grid(origin=(0, 0), resolution=0.001, shape=(2_000_000, 2_000_000))


def test_core_refuses_large_grid_before_allocating(monkeypatch):
    # lift the Python guard: the core must still refuse with its own limit, not abort
    monkeypatch.setenv("BIMNAV_MAX_GRID_BYTES", str(1 << 62))
    g = bimnav.Grid(origin=(0, 0), resolution=0.01, shape=(200_000, 200_000))
    with pytest.raises(bimnav.GridTooLargeError, match="bytes"):
        g.potential([SQ], gains=[1.0])


@pytest.mark.parametrize("fp, match", [
    (np.array([[0.0, 0.0], [1.0, 0.0]]), "at least 3"),
    (np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]), "intersects itself"),
    (np.array([[0.0, 0.0], [float("nan"), 0.0], [1.0, 1.0]]), "not finite"),
    (np.array([[0.0, 0.0], [float("inf"), 0.0], [1.0, 1.0]]), "not finite"),
    (np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]), r"\(N, 2\)"),
    ([], "empty"),
])
def test_bad_footprints(grid, fp, match):
    with pytest.raises(bimnav.GeometryError, match=match):
        grid.potential([SQ, fp], gains=[1.0, 1.0])
    with pytest.raises(bimnav.GeometryError, match="#1"):
        grid.occupancy([SQ, fp])


@pytest.mark.parametrize("gains, match", [([-1.0], "gain"), ([float("nan")], "gain"), ([1.0, 2.0], "gains")])
def test_bad_gains(grid, gains, match):
    with pytest.raises((bimnav.InvalidParamsError, bimnav.ShapeError), match=match):
        grid.potential([SQ], gains=gains)


def test_bad_field_params(grid):
    with pytest.raises(bimnav.InvalidParamsError, match="decay"):
        grid.potential([SQ], gains=[1.0], decay=0.0)
    with pytest.raises(bimnav.InvalidParamsError, match="d_max"):
        grid.potential([SQ], gains=[1.0], d_max=-1.0)
    with pytest.raises(bimnav.InvalidParamsError, match="robot_radius"):
        grid.occupancy([SQ], robot_radius=float("nan"))


@pytest.mark.parametrize("w1, w2", [(0.5, 1.0), (1.0, 0.9), (float("nan"), 1.0)])
def test_bad_weights(grid, w1, w2):
    with pytest.raises(bimnav.InvalidParamsError, match="w1|w2"):
        grid.plan((0.05, 0.05), (3.0, 2.0), planner="mha", w1=w1, w2=w2)


def test_start_goal_out_of_bounds_or_blocked(grid):
    blocked = grid.occupancy([SQ], robot_radius=0.1)
    with pytest.raises(bimnav.StartOutOfBoundsError, match="outside"):
        grid.plan((-1.0, 0.5), (3.0, 2.0), blocked=blocked)
    with pytest.raises(bimnav.GoalOutOfBoundsError, match="outside"):
        grid.plan((0.5, 0.5), (4.0, 2.0), blocked=blocked)  # x = x0 + nx*r is outside
    with pytest.raises(bimnav.StartBlockedError, match="snap"):
        grid.plan((1.5, 1.5), (3.5, 2.5), blocked=blocked)
    with pytest.raises(bimnav.GoalBlockedError):
        grid.plan((0.5, 0.5), (1.5, 1.5), blocked=blocked)
    with pytest.raises(bimnav.InvalidParamsError):
        grid.plan((float("nan"), 0.5), (3.5, 2.5), blocked=blocked)


def test_snap_moves_to_nearest_free_cell(grid):
    blocked = grid.occupancy([SQ], robot_radius=0.0)
    p = grid.plan((1.02, 1.5), (3.5, 2.5), blocked=blocked, snap=0.3)
    assert not blocked[tuple(p.start_cell)]
    x, y = p.points[0]
    assert x < 1.0 and abs(y - 1.5) < 0.1
    with pytest.raises(bimnav.StartBlockedError):
        grid.plan((1.5, 1.5), (3.5, 2.5), blocked=blocked, snap=0.1)


def test_unreachable_goal(grid):
    blocked = np.zeros(grid.shape, dtype=bool)
    blocked[:, 20] = True
    with pytest.raises(bimnav.NoPathError, match="not reachable"):
        grid.plan((0.5, 0.5), (3.5, 2.5), blocked=blocked)
    for planner in ("mha", "dijkstra"):
        with pytest.raises(bimnav.NoPathError):
            grid.plan((0.5, 0.5), (3.5, 2.5), blocked=blocked, planner=planner, field=np.zeros(grid.shape))


def test_wrong_shape_or_dtype(grid):
    with pytest.raises(bimnav.ShapeError, match="blocked"):
        grid.plan((0.5, 0.5), (3.5, 2.5), blocked=np.zeros((3, 3), dtype=bool))
    with pytest.raises(bimnav.DTypeError, match="bool"):
        grid.plan((0.5, 0.5), (3.5, 2.5), blocked=np.zeros(grid.shape, dtype=np.float32))
    with pytest.raises(bimnav.ShapeError, match="field"):
        grid.plan((0.5, 0.5), (3.5, 2.5), field=np.zeros((30, 41)))
    with pytest.raises(bimnav.DTypeError, match="field"):
        grid.plan((0.5, 0.5), (3.5, 2.5), field=np.zeros(grid.shape, dtype=object))
    with pytest.raises(bimnav.InvalidParamsError, match="field"):
        grid.plan((0.5, 0.5), (3.5, 2.5), field=-np.ones(grid.shape))
    with pytest.raises(bimnav.InvalidParamsError, match="planner"):
        grid.plan((0.5, 0.5), (3.5, 2.5), planner="bfs")
    with pytest.raises(bimnav.InvalidParamsError, match="cost"):
        grid.plan((0.5, 0.5), (3.5, 2.5), field=np.zeros(grid.shape), cost="quadratic")
    with pytest.raises(bimnav.InvalidParamsError, match="gamma"):
        grid.plan((0.5, 0.5), (3.5, 2.5), field=np.zeros(grid.shape), gamma=-1.0)


def test_expansion_limit_and_cancel(grid):
    with pytest.raises(bimnav.ExpansionLimitError, match="10"):
        grid.plan((0.05, 0.05), (3.95, 2.95), max_expansions=10)
    token = bimnav.grid.CancelToken()
    token.cancel()
    with pytest.raises(bimnav.CancelledError):
        big = bimnav.Grid(origin=(0, 0), resolution=0.01, shape=(1000, 1000))
        big.plan((0.005, 0.005), (9.995, 9.995), cancel=token)


def test_threads_plan_in_parallel_with_same_answers():
    rng = np.random.default_rng(0)
    grid = bimnav.Grid(origin=(0, 0), resolution=0.05, shape=(300, 300))
    blocked = rng.random(grid.shape) < 0.2
    blocked[0, 0] = blocked[-1, -1] = False
    field = rng.random(grid.shape)
    ref = grid.plan(grid.cell_center(0, 0), grid.cell_center(299, 299), blocked=blocked, field=field)
    results = []

    def work():
        results.append(grid.plan(grid.cell_center(0, 0), grid.cell_center(299, 299), blocked=blocked, field=field))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4
    for r in results:
        assert r.cost == ref.cost
        np.testing.assert_array_equal(r.cells, ref.cells)
