"""Tiny versions of every benchmark in benches/bench_core.py, through pytest-benchmark's
``benchmark`` fixture.

pytest runs with ``--benchmark-disable`` by default (pyproject), so in CI each benchmarked
function runs once, untimed: this proves the benches still run and that the baselines agree
with bimnav. Time them with ``pytest tests/test_benchmarks.py --benchmark-enable``.
pyastar2d and networkx are in the ``test`` and ``bench`` extras; their parts are skipped
when they are not installed.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

BENCHES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "benches")
sys.path.insert(0, BENCHES)

import baselines as B  # noqa: E402
import maps  # noqa: E402

import bimnav  # noqa: E402
from bimnav.grid import Footprints  # noqa: E402

N = 80  # cells per side (4 m at 0.05 m)
N_OBJ = 6
D_MAX, DECAY, GAMMA = 2.0, 1.0, 5.0


@pytest.fixture(scope="module")
def field_case():
    spec = maps.GridSpec(N)
    fps = maps.random_footprints(N_OBJ, spec, seed=3, margin=0.5)
    gains = maps.gains_for(N_OBJ, seed=3)
    return spec, fps, gains, B.prepare(fps)


@pytest.fixture(scope="module")
def exact_field(field_case):
    spec, _fps, gains, objs = field_case
    return B.field_shapely(objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)


@pytest.fixture(scope="module")
def search_case():
    blocked = maps.random_occupancy(N, seed=5)
    smooth = maps.smooth_field(N, seed=5)
    return maps.GridSpec(N), blocked, smooth


# -- maps ---------------------------------------------------------------------------------------
def test_maps_are_deterministic_and_valid():
    from shapely.geometry import Polygon

    spec = maps.GridSpec(N)
    a = maps.random_footprints(20, spec, seed=1)
    b = maps.random_footprints(20, spec, seed=1)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    for ring in a:
        poly = Polygon(ring)
        assert poly.is_valid
        lo, hi = ring.min(axis=0), ring.max(axis=0)
        assert np.all((lo + hi) / 2 >= 0) and np.all((lo + hi) / 2 <= spec.extent)
        diameter = max(math.dist(p, q) for p in ring for q in ring)  # sides 0.2-2 m
        assert 0.1 <= diameter <= 2.0 * math.sqrt(2) + 1e-9
    occ = maps.random_occupancy(N, seed=2)
    assert occ.dtype == bool and not occ[0, 0] and not occ[-1, -1]
    assert 0.15 < occ.mean() < 0.25
    f = maps.smooth_field(N, seed=2)
    assert f.min() == 0.0 and f.max() == 1.0
    spec, fps = maps.paper_scale()
    assert spec.n * spec.n == 24964 and len(fps) == 16


# -- field ----------------------------------------------------------------------------------------
def test_bench_field_bimnav(benchmark, field_case, exact_field):
    spec, fps, gains, _ = field_case
    grid, F = spec.grid(), Footprints(fps)
    out = benchmark(grid.potential, F, gains, D_MAX, DECAY)
    assert np.abs(out - exact_field).max() < 1e-9


def test_bench_field_windowed_edt(benchmark, field_case, exact_field):
    spec, _fps, gains, objs = field_case
    out = benchmark(B.field_windowed_edt, objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)
    # approximate (pixel-quantised): close to the exact field on the whole, not cell by cell
    err = np.abs(out - exact_field)
    assert np.median(err) < 0.03 and err.max() < 0.5


def test_bench_field_full_edt(benchmark, field_case):
    spec, _fps, gains, objs = field_case
    win = B.field_windowed_edt(objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)
    out = benchmark(B.field_full_edt, objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)
    assert np.abs(out - win).max() < 1e-12  # the window holds everything within d_max


def test_bench_field_shapely(benchmark, field_case, exact_field):
    spec, _fps, gains, objs = field_case
    out = benchmark(B.field_shapely, objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)
    assert np.array_equal(out, exact_field)


def test_bench_reweight(benchmark, field_case):
    spec, fps, _gains, _ = field_case
    grid, F = spec.grid(), Footprints(fps)
    fam = maps.families_for(N_OBJ, 3)
    model = grid.field_model(F, fam, d_max=D_MAX, decay=DECAY)
    by_family = {"F0": 0.3, "F1": 0.9, "F2": 0.5}
    out = benchmark(model.evaluate, by_family)
    ref = grid.potential(F, [by_family[f] for f in fam], D_MAX, DECAY)
    assert np.abs(out - ref).max() < 1e-9


def test_bench_occupancy(benchmark, field_case):
    spec, fps, _gains, objs = field_case
    grid, F = spec.grid(), Footprints(fps)
    out = benchmark(grid.occupancy, F, 0.15)
    d = np.min([B.shapely_distances(o, spec.origin, spec.resolution, spec.shape, 1e9)[1] for o in objs], axis=0)
    assert np.array_equal(out, d <= 0.15)


# -- search ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("weighted", [False, True], ids=["uniform", "weighted"])
@pytest.mark.parametrize("planner", ["astar", "mha", "dijkstra"])
def test_bench_plan_bimnav(benchmark, search_case, planner, weighted):
    spec, blocked, smooth = search_case
    field = smooth if weighted else None
    gamma = GAMMA if weighted else 0.0
    s, g = spec.corner_points()
    path = benchmark(spec.grid().plan, s, g, blocked=blocked, field=field, planner=planner, gamma=GAMMA, w1=1.5, w2=2.0)
    best, _exp, _cells = B.heapq_astar(blocked, *spec.corners(), spec.resolution, field, gamma)
    assert math.isclose(path.cost, B.path_cost_bimnav(path.cells, spec.resolution, field, gamma), rel_tol=1e-9)
    if planner == "mha":
        assert best - 1e-9 <= path.cost <= 1.5 * 2.0 * best + 1e-9
    else:
        assert math.isclose(path.cost, best, rel_tol=1e-9)
    assert path.total_expansions > 0


@pytest.mark.parametrize("weighted", [False, True], ids=["uniform", "weighted"])
def test_bench_plan_heapq(benchmark, search_case, weighted):
    spec, blocked, smooth = search_case
    field = smooth if weighted else None
    gamma = GAMMA if weighted else 0.0
    cost, exp, cells = benchmark(B.heapq_astar, blocked, *spec.corners(), spec.resolution, field, gamma)
    assert exp > 0 and math.isclose(cost, B.path_cost_bimnav(cells, spec.resolution, field, gamma), rel_tol=1e-12)


@pytest.mark.parametrize("weighted", [False, True], ids=["uniform", "weighted"])
def test_bench_plan_pyastar2d(benchmark, search_case, weighted):
    pytest.importorskip("pyastar2d")
    spec, blocked, smooth = search_case
    w = B.pyastar2d_weights(blocked, smooth if weighted else None, GAMMA if weighted else 0.0)
    path = benchmark(B.pyastar2d_path, w, *spec.corners())
    assert path is not None and tuple(path[0]) == (0, 0) and tuple(path[-1]) == (N - 1, N - 1)
    counted = B.pyastar2d_count(w, *spec.corners())
    if counted is None:
        pytest.skip("no C++ compiler for the expansion counter")
    pops, distinct, same = counted
    assert np.array_equal(same, path) and pops >= distinct > 0


@pytest.mark.parametrize("weighted", [False, True], ids=["uniform", "weighted"])
def test_bench_plan_networkx(benchmark, search_case, weighted):
    pytest.importorskip("networkx")
    spec, blocked, smooth = search_case
    field = smooth if weighted else None
    gamma = GAMMA if weighted else 0.0
    G = B.nx_grid_graph(blocked)
    cost, _cells = benchmark(B.nx_astar, G, blocked.shape, *spec.corners(), spec.resolution, field, gamma)
    best, _exp, _ = B.heapq_astar(blocked, *spec.corners(), spec.resolution, field, gamma)
    assert math.isclose(cost, best, rel_tol=1e-9)
    assert B.nx_astar_expansions(G, blocked.shape, *spec.corners(), spec.resolution, field, gamma) > 0


def test_bench_paper_scale(benchmark):
    spec, fps = maps.paper_scale()
    grid, F = spec.grid(), Footprints(fps)
    gains = maps.gains_for(len(fps), seed=16)
    s, g = spec.corner_points()

    def everything():
        f = grid.potential(F, gains, D_MAX, DECAY)
        b = grid.occupancy(F, 0.15)
        return grid.plan(s, g, blocked=b, field=f, planner="mha", gamma=GAMMA, w1=1.5, w2=2.0)

    path = benchmark(everything)
    assert path.length >= math.dist(s, g) - 1e-9


def test_bench_core_script_smoke(tmp_path):
    """The benchmark script end to end on a tiny map, one run per measurement."""
    import json

    import bench_core

    out = tmp_path / "r.json"
    md = tmp_path / "r.md"
    rc = bench_core.main(["--sizes", "48", "--objects", "3", "--smoke", "--no-single-thread",
                          "--only", "field,reweight,search,paper", "--json", str(out), "--markdown", str(md)])
    assert rc == 0
    res = json.loads(out.read_text())
    assert res["search_checks"] == []
    assert "error" not in res["search"]["48/uniform"]["astar"]
    assert "Shortest path" in md.read_text()
