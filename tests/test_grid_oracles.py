"""The grid contract checked against independent oracles: shapely/numpy brute force for the
field, occupancy and clearance, and scipy's Dijkstra on an explicitly built graph for the
searches."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra as sp_dijkstra
from shapely.geometry import LineString, Point, Polygon

import bimnav

SQ2 = math.sqrt(2.0)


def random_box(rng: np.random.Generator, lo: float, hi: float) -> np.ndarray:
    cx, cy = rng.uniform(lo, hi, 2)
    w, h = rng.uniform(0.1, 0.8, 2)
    ang = rng.uniform(0, math.pi)
    c, s = math.cos(ang), math.sin(ang)
    pts = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2
    return pts @ np.array([[c, s], [-s, c]]) + [cx, cy]


def random_star(rng: np.random.Generator, lo: float, hi: float) -> np.ndarray:
    """A random non-convex simple polygon (star-shaped around its centre)."""
    cx, cy = rng.uniform(lo, hi, 2)
    n = int(rng.integers(5, 10))
    ang = np.sort(rng.uniform(0, 2 * math.pi, n))
    rad = rng.uniform(0.1, 0.5, n)
    return np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])


def random_map(seed: int, n: int = 8, size: float = 4.0):
    rng = np.random.default_rng(seed)
    fps = [random_box(rng, 0.3, size - 0.3) if k % 2 else random_star(rng, 0.3, size - 0.3) for k in range(n)]
    fps = [f for f in fps if Polygon(f).is_valid]
    return rng, fps


def brute_distances(grid: bimnav.Grid, fps) -> np.ndarray:
    xs, ys = grid.centers()
    X, Y = np.meshgrid(xs, ys)
    pts = shapely.points(X.ravel(), Y.ravel())
    return np.stack([shapely.distance(Polygon(f), pts).reshape(grid.shape) for f in fps])


@pytest.mark.parametrize("seed", range(6))
def test_field_matches_shapely_brute_force(seed):
    rng, fps = random_map(seed)
    grid = bimnav.Grid(origin=(-0.5, -0.25), resolution=0.07, shape=(64, 70))
    gains = rng.uniform(0, 2, len(fps))
    d_max = rng.uniform(0.2, 2.0, len(fps))
    decay = float(rng.uniform(0.3, 1.5))
    D = brute_distances(grid, fps)
    expected = np.sum(gains[:, None, None] * np.exp(-D / decay) * (D < d_max[:, None, None]), axis=0)
    got = grid.potential(fps, gains=gains, d_max=d_max, decay=decay)
    assert got.shape == grid.shape and got.dtype == np.float64
    # cells within 1e-9 of a d_max boundary may legitimately flip; exclude them
    near_edge = np.any(np.abs(D - d_max[:, None, None]) < 1e-9, axis=0)
    np.testing.assert_allclose(got[~near_edge], expected[~near_edge], rtol=1e-9, atol=1e-9)


def test_field_scalar_dmax_and_paper_default():
    sq = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]])
    grid = bimnav.Grid(origin=(0, 0), resolution=0.5, shape=(6, 6))
    f = grid.potential([sq], gains=[2.0], d_max=1.0)
    # cell [1, 4] centre (2.25, 0.75): D = hypot(0.25, 0.25)
    d = math.hypot(0.25, 0.25)
    assert f[1, 4] == pytest.approx(2.0 * math.exp(-d))
    assert f[2, 2] == pytest.approx(2.0)  # inside: D = 0
    assert f[5, 5] == 0.0  # D > d_max


@pytest.mark.parametrize("seed", range(4))
def test_occupancy_matches_brute_force(seed):
    _, fps = random_map(seed + 10)
    grid = bimnav.Grid(origin=(0, 0), resolution=0.05, shape=(80, 80))
    radius = 0.15
    D = brute_distances(grid, fps).min(axis=0)
    got = grid.occupancy(fps, robot_radius=radius)
    assert got.dtype == np.bool_
    ok = np.abs(D - radius) > 1e-9
    np.testing.assert_array_equal(got[ok], (D <= radius)[ok])


def test_multipart_footprint_is_union():
    a = np.array([[0.5, 0.5], [1.0, 0.5], [1.0, 1.0], [0.5, 1.0]])
    b = a + [2.0, 0.0]
    grid = bimnav.Grid(origin=(0, 0), resolution=0.1, shape=(20, 40))
    both = grid.potential([[a, b]], gains=[1.0], d_max=1.0)
    D = np.minimum(*brute_distances(grid, [a, b]))
    np.testing.assert_allclose(both, np.exp(-D) * (D < 1.0), atol=1e-9)


def oracle_graph(blocked: np.ndarray, field: np.ndarray | None, r: float, gamma: float, additive: bool):
    """Build the contract's graph explicitly: 8-connected, no corner cutting."""
    ny, nx = blocked.shape
    rows, cols, vals = [], [], []
    G = np.zeros_like(blocked, dtype=float) if field is None else field
    for i in range(ny):
        for j in range(nx):
            if blocked[i, j]:
                continue
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == dj == 0:
                        continue
                    a, b = i + di, j + dj
                    if not (0 <= a < ny and 0 <= b < nx) or blocked[a, b]:
                        continue
                    if di and dj and (blocked[i, b] or blocked[a, j]):
                        continue
                    s = r * (SQ2 if di and dj else 1.0)
                    c = s + gamma * G[a, b] if additive else s * (1 + gamma * G[a, b])
                    rows.append(i * nx + j)
                    cols.append(a * nx + b)
                    vals.append(c)
    return csr_matrix((vals, (rows, cols)), shape=(ny * nx, ny * nx))


def random_grid_problem(seed: int, ny: int = 30, nx: int = 34, density: float = 0.25):
    rng = np.random.default_rng(seed)
    blocked = rng.random((ny, nx)) < density
    blocked[0, 0] = blocked[-1, -1] = False
    field = np.abs(rng.normal(size=(ny, nx))) * (rng.random((ny, nx)) < 0.5)
    grid = bimnav.Grid(origin=(1.0, -2.0), resolution=0.1, shape=(ny, nx))
    start = grid.cell_center(0, 0)
    goal = grid.cell_center(ny - 1, nx - 1)
    return rng, grid, blocked, field, start, goal


def check_path_valid(grid, path, blocked, field, gamma, additive=False):
    cells = path.cells
    assert tuple(cells[0]) == path.start_cell and tuple(cells[-1]) == path.goal_cell
    total, length = 0.0, 0.0
    for (i, j), (a, b) in zip(cells[:-1], cells[1:]):
        di, dj = a - i, b - j
        assert max(abs(di), abs(dj)) == 1
        assert not blocked[a, b]
        if di and dj:
            assert not blocked[i, b] and not blocked[a, j], "corner cut"
        s = grid.resolution * (SQ2 if di and dj else 1.0)
        G = 0.0 if field is None else field[a, b]
        total += s + gamma * G if additive else s * (1 + gamma * G)
        length += s
    assert path.cost == pytest.approx(total, rel=1e-9, abs=1e-12)
    assert path.length == pytest.approx(length, rel=1e-9, abs=1e-12)
    np.testing.assert_allclose(path.points, grid.to_points(cells))


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("additive", [False, True])
def test_astar_equals_scipy_dijkstra(seed, additive):
    rng, grid, blocked, field, start, goal = random_grid_problem(seed)
    gamma = float(rng.uniform(0, 5))
    cost = "additive" if additive else "multiplicative"
    graph = oracle_graph(blocked, field, grid.resolution, gamma, additive)
    dist = sp_dijkstra(graph, indices=0)[-1]
    if not np.isfinite(dist):
        with pytest.raises(bimnav.NoPathError):
            grid.plan(start, goal, blocked=blocked, field=field, gamma=gamma, cost=cost)
        return
    for planner in ("astar", "dijkstra"):
        p = grid.plan(start, goal, blocked=blocked, field=field, planner=planner, gamma=gamma, cost=cost)
        assert p.cost == pytest.approx(dist, rel=1e-9)
        check_path_valid(grid, p, blocked, field, gamma, additive)
    # MHA* at w1 = w2 = 1 is optimal
    p = grid.plan(start, goal, blocked=blocked, field=field, planner="mha", gamma=gamma, cost=cost, w1=1.0, w2=1.0)
    assert p.cost == pytest.approx(dist, rel=1e-9)
    assert len(p.expansions) >= 2
    # the bound holds for inflated weights, with and without extra heuristics
    w1, w2 = rng.uniform(1, 3, 2)
    extra = [rng.uniform(0, 3, grid.shape)]
    for hs in ((), extra):
        p = grid.plan(start, goal, blocked=blocked, field=field, planner="mha", gamma=gamma, cost=cost, w1=w1, w2=w2, heuristics=hs)
        assert p.cost <= w1 * w2 * dist * (1 + 1e-9)
        check_path_valid(grid, p, blocked, field, gamma, additive)


def test_uniform_shortest_path_length():
    grid = bimnav.Grid(origin=(0, 0), resolution=0.5, shape=(10, 10))
    p = grid.plan(grid.cell_center(0, 0), grid.cell_center(9, 4), planner="astar")
    # 4 diagonal + 5 straight moves
    assert p.length == pytest.approx(0.5 * (4 * SQ2 + 5))
    assert p.cost == pytest.approx(p.length)
    assert len(p.expansions) == 1


@pytest.mark.parametrize("seed", range(5))
def test_clearance_matches_shapely(seed):
    rng, fps = random_map(seed + 20)
    pts = rng.uniform(0, 4, (6, 2))
    expected = min(LineString(pts).distance(Polygon(f)) for f in fps)
    assert bimnav.clearance(pts, fps) == pytest.approx(expected, abs=1e-9)
    vc = bimnav.vertex_clearances(pts, fps)
    exp_v = [min(Point(p).distance(Polygon(f)) for f in fps) for p in pts]
    np.testing.assert_allclose(vc, exp_v, atol=1e-9)
    assert bimnav.clearance(pts, fps) <= vc.min() + 1e-12


def test_clearance_is_continuous_along_segments():
    sq = np.array([[1.0, -0.2], [1.2, -0.2], [1.2, 0.2], [1.0, 0.2]])
    # both vertices are far from the box, but the segment passes through it
    assert bimnav.clearance([[0.0, 0.0], [3.0, 0.0]], [sq]) == 0.0
    assert bimnav.clearance([[0.0, 0.5], [3.0, 0.5]], [sq]) == pytest.approx(0.3)
    assert bimnav.clearance([[0.0, 0.5]], []) == math.inf


def test_field_integral_matches_manual_sum():
    _, grid, blocked, field, start, goal = random_grid_problem(3, density=0.1)
    p = grid.plan(start, goal, blocked=blocked, field=field, gamma=2.0)
    manual = 0.0
    for (i, j), (a, b) in zip(p.cells[:-1], p.cells[1:]):
        s = grid.resolution * (SQ2 if (a - i) and (b - j) else 1.0)
        manual += s * field[a, b]
    assert grid.field_integral(field, p) == pytest.approx(manual)
    assert bimnav.field_integral(grid, field, p.cells) == pytest.approx(manual)
    # with gamma = 1 multiplicative, cost = length + integral
    p1 = grid.plan(start, goal, blocked=blocked, field=field, gamma=1.0)
    assert p1.cost == pytest.approx(p1.length + grid.field_integral(field, p1))


@pytest.mark.parametrize("seed", range(3))
def test_field_model_reweights_like_potential(seed):
    rng, fps = random_map(seed + 30, n=10)
    fams = [["Wall", "Grinder", "Chair"][k % 3] for k in range(len(fps))]
    grid = bimnav.Grid(origin=(0, 0), resolution=0.05, shape=(80, 80))
    model = grid.field_model(fps, fams, d_max=2.0, decay=0.8)
    for _ in range(3):
        gains = {f: float(rng.uniform(0, 1)) for f in set(fams)}
        dmax = {f: float(rng.uniform(0.2, 2.0)) for f in set(fams)}
        got = model.evaluate(gains, dmax)
        want = grid.potential(fps, gains=[gains[f] for f in fams], d_max=[dmax[f] for f in fams], decay=0.8)
        np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-6)  # model caches f32 distances
    full = model.evaluate({f: 1.0 for f in set(fams)})
    np.testing.assert_allclose(full, grid.potential(fps, gains=1.0, d_max=2.0, decay=0.8), rtol=1e-6, atol=1e-6)


def test_field_model_dynamic_objects():
    _, fps = random_map(40, n=6)
    fams = ["Wall"] * len(fps)
    grid = bimnav.Grid(origin=(0, 0), resolution=0.05, shape=(80, 80))
    model = grid.field_model(fps, fams, d_max=1.5)
    base = model.evaluate({"Wall": 0.5})
    fork = np.array([[2.0, 2.0], [2.6, 2.0], [2.6, 2.4], [2.0, 2.4]])
    oid = model.add(fork, "Forklift")
    assert "Forklift" in model.families
    got = model.evaluate({"Wall": 0.5, "Forklift": 0.9})
    want = grid.potential(fps + [fork], gains=[0.5] * len(fps) + [0.9], d_max=1.5)
    np.testing.assert_allclose(got, want, atol=1e-6)
    inc = base.copy()
    model.apply(oid, inc, gain=0.9)
    np.testing.assert_allclose(inc, want, atol=1e-6)
    model.apply(oid, inc, gain=0.9, sign=-1.0)
    np.testing.assert_allclose(inc, base, atol=1e-6)
    model.remove(oid)
    np.testing.assert_allclose(model.evaluate({"Wall": 0.5, "Forklift": 0.9}), base, atol=1e-9)
