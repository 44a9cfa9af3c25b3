"""Fixed-seed maps shared by the benchmarks (benches/bench_core.py, tests/test_benchmarks.py).

Everything here is deterministic for a given seed, so the main benchmark process and its
single-thread / memory worker subprocesses regenerate exactly the same maps.

* :func:`random_footprints`: N objects, alternating rotated boxes and random star-shaped
  (non-convex) polygons, each 0.2–2 m across, inside the grid's extent.
* :func:`random_occupancy`: i.i.d. random obstacle cells (20 % by default) with the start and
  goal corners free and connected (checked with a 4-connected labelling, which is stricter
  than the planners' 8-connected moves without corner cutting).
* :func:`smooth_field`: a smooth weight field in [0, 1] (Gaussian-filtered noise).

Grids are square, ``n × n`` cells at 0.05 m by default (500² = 25 m, 1000² = 50 m,
2000² = 100 m), with the origin at (0, 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

RESOLUTION = 0.05
SIZES = (500, 1000, 2000)
OBJECT_COUNTS = (10, 100, 500)
OBSTACLE_FRACTION = 0.2


@dataclass(frozen=True)
class GridSpec:
    """A square grid: ``n × n`` cells of ``resolution`` metres, origin (0, 0)."""

    n: int
    resolution: float = RESOLUTION

    @property
    def origin(self) -> tuple[float, float]:
        return (0.0, 0.0)

    @property
    def shape(self) -> tuple[int, int]:
        return (self.n, self.n)

    @property
    def extent(self) -> float:
        """Side length, metres."""
        return self.n * self.resolution

    def cell_center(self, i: int, j: int) -> tuple[float, float]:
        return ((j + 0.5) * self.resolution, (i + 0.5) * self.resolution)

    def corners(self) -> tuple[tuple[int, int], tuple[int, int]]:
        """Start and goal cells ``(row, col)``: opposite corners."""
        return (0, 0), (self.n - 1, self.n - 1)

    def corner_points(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """World centres of the start and goal corner cells."""
        s, g = self.corners()
        return self.cell_center(*s), self.cell_center(*g)

    def grid(self):
        """The matching :class:`bimnav.Grid` (imported lazily so the maps work without it)."""
        import bimnav

        return bimnav.Grid(origin=self.origin, resolution=self.resolution, shape=self.shape)


def _box(rng: np.random.Generator, cx: float, cy: float, size_lo: float, size_hi: float) -> np.ndarray:
    w, h = rng.uniform(size_lo, size_hi, 2)
    ang = rng.uniform(0.0, math.pi)
    c, s = math.cos(ang), math.sin(ang)
    pts = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2.0
    return pts @ np.array([[c, s], [-s, c]]) + [cx, cy]


def _star(rng: np.random.Generator, cx: float, cy: float, size_lo: float, size_hi: float) -> np.ndarray:
    """A simple, generally non-convex polygon, star-shaped around its centre: one vertex in each
    of n equal angular sectors (so consecutive vertices are less than π apart)."""
    n = int(rng.integers(5, 12))
    outer = rng.uniform(size_lo, size_hi) / 2.0  # largest radius: the object is at most `size_hi` across
    ang = (np.arange(n) + rng.uniform(0.1, 0.9, n)) * (2.0 * math.pi / n) + rng.uniform(0.0, 2.0 * math.pi)
    rad = rng.uniform(0.35, 1.0, n) * outer
    rad[int(rng.integers(n))] = outer
    return np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])


def random_footprints(
    n_objects: int,
    spec: GridSpec,
    seed: int = 0,
    size: tuple[float, float] = (0.2, 2.0),
    margin: float = 1.0,
    keepout: float = 0.0,
) -> list[np.ndarray]:
    """``n_objects`` footprints ((N, 2) float arrays, metres), alternating boxes and stars.

    Centres are uniform in the grid's extent shrunk by ``margin`` metres; with ``keepout > 0``
    no object comes within ``keepout`` metres (by bounding box) of the two corner cells, so
    they stay free for planning.
    """
    from shapely.geometry import Polygon

    rng = np.random.default_rng(seed)
    lo, hi = margin, max(margin, spec.extent - margin)
    (sx, sy), (gx, gy) = spec.corner_points()
    out: list[np.ndarray] = []
    k = 0
    while len(out) < n_objects:
        cx, cy = rng.uniform(lo, hi, 2)
        ring = _box(rng, cx, cy, *size) if k % 2 == 0 else _star(rng, cx, cy, *size)
        k += 1
        if not Polygon(ring).is_valid:  # cannot happen by construction; kept as a guard
            continue
        if keepout > 0:
            x0, y0 = ring.min(axis=0) - keepout
            x1, y1 = ring.max(axis=0) + keepout
            if (x0 <= sx <= x1 and y0 <= sy <= y1) or (x0 <= gx <= x1 and y0 <= gy <= y1):
                continue
        out.append(ring)
    return out


def families_for(n_objects: int, n_families: int = 10) -> list[str]:
    """Round-robin family names ``F0 … F{n_families-1}`` for ``n_objects`` objects."""
    return [f"F{k % n_families}" for k in range(n_objects)]


def gains_for(n_objects: int, seed: int = 0) -> np.ndarray:
    """Per-object gains (the paper's k_rep) in [0.2, 1.0]."""
    return np.random.default_rng(seed + 7919).uniform(0.2, 1.0, n_objects)


def _connected(free: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> bool:
    from scipy import ndimage

    labels, _ = ndimage.label(free)  # default structure: 4-connected
    return bool(labels[a] != 0 and labels[a] == labels[b])


def random_occupancy(n: int, fraction: float = OBSTACLE_FRACTION, seed: int = 0) -> np.ndarray:
    """``(n, n)`` bool, True = blocked: i.i.d. cells blocked with probability ``fraction``.

    The 3×3 patches at the start (0, 0) and goal (n-1, n-1) corners are cleared, and the two
    corners are 4-connected through free cells (the draw is repeated with the next seed
    otherwise; at 20 % this essentially never happens).
    """
    for attempt in range(100):
        rng = np.random.default_rng(seed + 1000 * attempt)
        blocked = rng.random((n, n)) < fraction
        blocked[:3, :3] = False
        blocked[-3:, -3:] = False
        if _connected(~blocked, (0, 0), (n - 1, n - 1)):
            return blocked
    raise RuntimeError(f"no connected {n}x{n} map at {fraction:.0%} obstacles in 100 draws")


def smooth_field(n: int, seed: int = 0, sigma_frac: float = 0.02) -> np.ndarray:
    """``(n, n)`` float64 in [0, 1]: Gaussian-filtered uniform noise (σ = ``sigma_frac·n`` cells)."""
    from scipy import ndimage

    rng = np.random.default_rng(seed + 31337)
    f = ndimage.gaussian_filter(rng.random((n, n)), sigma=max(1.0, sigma_frac * n), mode="reflect")
    f -= f.min()
    top = f.max()
    return f / top if top > 0 else f


def paper_scale() -> tuple[GridSpec, list[np.ndarray]]:
    """The paper prototype's scale: a 158×158 map at 0.05 m (≈25k cells, 7.9 m square) with
    16 objects, corners kept free for a corner-to-corner plan."""
    spec = GridSpec(158)
    return spec, random_footprints(16, spec, seed=16, margin=0.6, keepout=0.5)
