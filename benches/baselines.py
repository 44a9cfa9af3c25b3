"""What a Python user would write without bimnav: the competitors of benches/bench_core.py.

Field (``G = Σ_k gain_k · exp(-D_k/λ) · [D_k < d_max]``):

* :func:`field_windowed_edt`: scipy ``distance_transform_edt`` on a window (object bbox +
  d_max) around each object. The object is rasterised (Pillow's polygon fill) and the distance
  is measured between cell centres, so it is **pixel-quantised and only
  approximate** (errors of about a cell, more where thin parts fall between cell centres, and
  cells flipping across the d_max cut).
* :func:`field_full_edt`: the same, but one EDT over the whole grid per object.
* :func:`field_shapely`: exact distances with ``shapely.distance`` from every cell centre in
  each object's window: the same result as bimnav, the reference for errors.

Search:

* :func:`heapq_astar`: pure-Python A* on exactly bimnav's graph (8-connected, no corner
  cutting, cost ``s·(1+γ·G[v])``, Euclidean heuristic), with an expansion count.
* :func:`nx_grid_graph` + :func:`nx_astar`: networkx ``astar_path`` on the same graph.
* :func:`pyastar2d_weights` / :func:`pyastar2d_path`: pyastar2d (C++) on *its own* cost
  model: the cost of entering a cell is its weight whatever the direction (diagonals cost the
  same as straight moves), a Chebyshev heuristic, and corner cutting allowed. The graph
  differs from bimnav's, so compare times *and* expansions/s.
* :func:`pyastar2d_count`: counts pyastar2d's expansions, which pyastar2d does not report,
  with a small C++ re-implementation of the same loop (same ``std::priority_queue``, same
  neighbour order, float32 costs, no closed set) compiled on first use; the caller checks
  that it returns the very same path as pyastar2d before trusting the count.
"""

from __future__ import annotations

import ctypes
import hashlib
import heapq
import math
import os
import shutil
import subprocess
import tempfile
from typing import Sequence

import numpy as np

SQ2 = math.sqrt(2.0)


# --------------------------------------------------------------------------------------------
# Field
# --------------------------------------------------------------------------------------------
class PreparedObject:
    """One footprint with its shapely polygon, bounding box and raster (prepared once, outside
    any timing: the competitors get their geometry for free, as bimnav gets a Footprints)."""

    __slots__ = ("poly", "bbox", "ring")

    def __init__(self, ring: np.ndarray) -> None:
        import shapely
        from shapely.geometry import Polygon

        self.poly = Polygon(ring)
        shapely.prepare(self.poly)
        self.bbox = ring.min(axis=0).tolist() + ring.max(axis=0).tolist()
        self.ring = ring.tolist()


def prepare(footprints: Sequence[np.ndarray]) -> list[PreparedObject]:
    return [PreparedObject(np.asarray(f, dtype=np.float64)) for f in footprints]


def _window(bbox, pad: float, origin, r: float, shape) -> tuple[int, int, int, int]:
    """Row/col half-open ranges of the cells whose centre may lie within ``pad`` of the bbox."""
    x0, y0 = origin
    ny, nx = shape
    j0 = max(0, int(math.floor((bbox[0] - pad - x0) / r - 0.5)))
    j1 = min(nx, int(math.ceil((bbox[2] + pad - x0) / r + 0.5)))
    i0 = max(0, int(math.floor((bbox[1] - pad - y0) / r - 0.5)))
    i1 = min(ny, int(math.ceil((bbox[3] + pad - y0) / r + 0.5)))
    return i0, i1, j0, j1


def _centres(i0: int, i1: int, j0: int, j1: int, origin, r: float):
    xs = origin[0] + (np.arange(j0, j1) + 0.5) * r
    ys = origin[1] + (np.arange(i0, i1) + 0.5) * r
    return np.meshgrid(xs, ys)


def _raster(obj: PreparedObject, i0: int, i1: int, j0: int, j1: int, origin, r: float) -> np.ndarray:
    """The object's cells in the window ``[i0:i1, j0:j1]``, rasterised with Pillow's polygon
    fill (the fastest rasteriser at hand; Pillow comes with matplotlib) on the object's bbox.
    A sliver that covers no cell is given the cell containing its representative point, so
    that it still has a raster."""
    from PIL import Image, ImageDraw

    mask = np.zeros((i1 - i0, j1 - j0), dtype=bool)
    bi0, bi1, bj0, bj1 = _window(obj.bbox, 0.0, origin, r, (10**9, 10**9))
    bi0, bi1, bj0, bj1 = max(bi0, i0), min(bi1, i1), max(bj0, j0), min(bj1, j1)
    if bi1 > bi0 and bj1 > bj0:
        img = Image.new("1", (bj1 - bj0, bi1 - bi0))
        # pixel (col, row) of the image is cell [bi0 + row, bj0 + col]; Pillow puts pixel
        # centres at integer coordinates
        ring = [((x - origin[0]) / r - 0.5 - bj0, (y - origin[1]) / r - 0.5 - bi0) for x, y in obj.ring]
        ImageDraw.Draw(img).polygon(ring, fill=1)
        mask[bi0 - i0 : bi1 - i0, bj0 - j0 : bj1 - j0] = np.asarray(img, dtype=bool)
    if not mask.any():
        p = obj.poly.representative_point()
        i = min(max(int((p.y - origin[1]) // r), i0), i1 - 1)
        j = min(max(int((p.x - origin[0]) // r), j0), j1 - 1)
        mask[i - i0, j - j0] = True
    return mask


def _accumulate(out: np.ndarray, sl, dist: np.ndarray, gain: float, d_max: float, decay: float) -> None:
    contrib = gain * np.exp(-dist / decay)
    contrib[dist >= d_max] = 0.0
    out[sl] += contrib


def field_windowed_edt(objs, gains, origin, r: float, shape, d_max: float = 2.0, decay: float = 1.0) -> np.ndarray:
    """Approximate field: one scipy EDT per object on its window (bbox + d_max)."""
    from scipy.ndimage import distance_transform_edt

    out = np.zeros(shape, dtype=np.float64)
    for obj, gain in zip(objs, gains):
        i0, i1, j0, j1 = _window(obj.bbox, d_max, origin, r, shape)
        if i1 <= i0 or j1 <= j0:
            continue
        inside = _raster(obj, i0, i1, j0, j1, origin, r)
        dist = distance_transform_edt(~inside) * r
        _accumulate(out, (slice(i0, i1), slice(j0, j1)), dist, float(gain), d_max, decay)
    return out


def windowed_edt_distances(obj, origin, r: float, shape, d_max: float = 2.0):
    """``(window, D_edt)`` for one object (used for the distance-error report)."""
    from scipy.ndimage import distance_transform_edt

    i0, i1, j0, j1 = _window(obj.bbox, d_max, origin, r, shape)
    inside = _raster(obj, i0, i1, j0, j1, origin, r)
    return (i0, i1, j0, j1), distance_transform_edt(~inside) * r


def field_full_edt(objs, gains, origin, r: float, shape, d_max: float = 2.0, decay: float = 1.0) -> np.ndarray:
    """Approximate field: one scipy EDT over the whole grid per object (slow)."""
    from scipy.ndimage import distance_transform_edt

    out = np.zeros(shape, dtype=np.float64)
    everything = (slice(0, shape[0]), slice(0, shape[1]))
    for obj, gain in zip(objs, gains):
        i0, i1, j0, j1 = _window(obj.bbox, 0.0, origin, r, shape)
        inside = np.zeros(shape, dtype=bool)
        inside[i0:i1, j0:j1] = _raster(obj, i0, i1, j0, j1, origin, r)
        _accumulate(out, everything, distance_transform_edt(~inside) * r, float(gain), d_max, decay)
    return out


def shapely_distances(obj, origin, r: float, shape, d_max: float = 2.0):
    """``(window, D_exact)``: exact shapely distances from the window's cell centres."""
    import shapely

    i0, i1, j0, j1 = _window(obj.bbox, d_max, origin, r, shape)
    X, Y = _centres(i0, i1, j0, j1, origin, r)
    return (i0, i1, j0, j1), shapely.distance(obj.poly, shapely.points(X, Y))


def field_shapely(objs, gains, origin, r: float, shape, d_max: float = 2.0, decay: float = 1.0) -> np.ndarray:
    """Exact field: shapely distances on each object's window."""
    out = np.zeros(shape, dtype=np.float64)
    for obj, gain in zip(objs, gains):
        (i0, i1, j0, j1), dist = shapely_distances(obj, origin, r, shape, d_max)
        if dist.size:
            _accumulate(out, (slice(i0, i1), slice(j0, j1)), dist, float(gain), d_max, decay)
    return out


def edt_distance_error(objs, origin, r: float, shape, d_max: float = 2.0) -> float:
    """Max |D_edt − D_exact| (metres) over the cells within d_max (exactly) of each object."""
    worst = 0.0
    for obj in objs:
        win, d_edt = windowed_edt_distances(obj, origin, r, shape, d_max)
        _, d_ex = shapely_distances(obj, origin, r, shape, d_max)
        near = d_ex < d_max
        if near.any():
            worst = max(worst, float(np.abs(d_edt - d_ex)[near].max()))
    return worst


# --------------------------------------------------------------------------------------------
# Search on bimnav's graph
# --------------------------------------------------------------------------------------------
_MOVES = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))


def heapq_astar(blocked: np.ndarray, start, goal, r: float, field: np.ndarray | None = None, gamma: float = 0.0):
    """Pure-Python A*: 8-connected, no corner cutting, cost ``s·(1+γ·G[v])``, Euclidean
    heuristic, closed set. Returns ``(cost, expansions, cells)``; ``cost`` is inf if no path."""
    ny, nx = blocked.shape
    free = (~blocked).ravel().tolist()
    mult = (1.0 + gamma * field.ravel()).tolist() if field is not None and gamma else None
    s = start[0] * nx + start[1]
    t = goal[0] * nx + goal[1]
    ti, tj = goal
    inf = math.inf
    g = [inf] * (ny * nx)
    g[s] = 0.0
    parent = {s: -1}
    closed = bytearray(ny * nx)
    rd = r * SQ2
    sqrt = math.sqrt
    heap = [(r * math.hypot(start[0] - ti, start[1] - tj), 0.0, s)]
    push, pop = heapq.heappush, heapq.heappop
    expansions = 0
    while heap:
        _, gu, u = pop(heap)
        if closed[u]:
            continue
        closed[u] = 1
        expansions += 1
        if u == t:
            cells = []
            while u != -1:
                cells.append(divmod(u, nx))
                u = parent[u]
            return gu, expansions, cells[::-1]
        ui, uj = divmod(u, nx)
        for di, dj in _MOVES:
            vi, vj = ui + di, uj + dj
            if vi < 0 or vi >= ny or vj < 0 or vj >= nx:
                continue
            v = vi * nx + vj
            if not free[v] or closed[v]:
                continue
            if di and dj:
                if not (free[ui * nx + vj] and free[vi * nx + uj]):
                    continue
                step = rd
            else:
                step = r
            gv = gu + (step * mult[v] if mult is not None else step)
            if gv < g[v]:
                g[v] = gv
                parent[v] = u
                push(heap, (gv + r * sqrt((vi - ti) ** 2 + (vj - tj) ** 2), gv, v))
    return inf, expansions, []


def nx_grid_graph(blocked: np.ndarray):
    """An undirected networkx graph of bimnav's moves (nodes = flat indices of free cells)."""
    import networkx as nx

    ny, nxc = blocked.shape
    free = ~blocked
    idx = np.arange(ny * nxc).reshape(ny, nxc)
    edges = []
    # right, down, down-right and down-left (the other four are the same undirected edges)
    e = free[:, :-1] & free[:, 1:]
    edges.append(np.column_stack([idx[:, :-1][e], idx[:, 1:][e]]))
    e = free[:-1, :] & free[1:, :]
    edges.append(np.column_stack([idx[:-1, :][e], idx[1:, :][e]]))
    e = free[:-1, :-1] & free[1:, 1:] & free[:-1, 1:] & free[1:, :-1]  # no corner cutting
    edges.append(np.column_stack([idx[:-1, :-1][e], idx[1:, 1:][e]]))
    edges.append(np.column_stack([idx[:-1, 1:][e], idx[1:, :-1][e]]))
    G = nx.Graph()
    G.add_nodes_from(idx[free].tolist())
    G.add_edges_from(np.concatenate(edges).tolist())
    return G


def nx_astar(G, shape, start, goal, r: float, field: np.ndarray | None = None, gamma: float = 0.0):
    """networkx ``astar_path`` with the Euclidean heuristic and a weight callback computing
    bimnav's directed cost. Returns ``(cost, cells)``."""
    import networkx as nx

    ny, nxc = shape
    mult = (1.0 + gamma * field.ravel()).tolist() if field is not None and gamma else None
    rd = r * SQ2

    def weight(u, v, _d):
        step = r if abs(u - v) in (1, nxc) else rd
        return step * mult[v] if mult is not None else step

    def h(a, b):
        return r * math.hypot(a // nxc - b // nxc, a % nxc - b % nxc)

    s = start[0] * nxc + start[1]
    t = goal[0] * nxc + goal[1]
    path = nx.astar_path(G, s, t, heuristic=h, weight=weight)
    cost = sum(weight(u, v, None) for u, v in zip(path[:-1], path[1:]))
    return cost, [divmod(p, nxc) for p in path]


def nx_astar_expansions(G, shape, start, goal, r: float, field: np.ndarray | None = None, gamma: float = 0.0) -> int:
    """The number of nodes networkx's A* expands on this query (a separate run: the counting
    callback slows it down). networkx calls the weight once per scanned neighbour, with the
    expanded node first, and expands each node once."""
    import networkx as nx

    ny, nxc = shape
    mult = (1.0 + gamma * field.ravel()).tolist() if field is not None and gamma else None
    rd = r * SQ2
    seen: set[int] = set()

    def weight(u, v, _d):
        seen.add(u)
        step = r if abs(u - v) in (1, nxc) else rd
        return step * mult[v] if mult is not None else step

    def h(a, b):
        return r * math.hypot(a // nxc - b // nxc, a % nxc - b % nxc)

    nx.astar_path(G, start[0] * nxc + start[1], goal[0] * nxc + goal[1], heuristic=h, weight=weight)
    return len(seen)


# --------------------------------------------------------------------------------------------
# pyastar2d
# --------------------------------------------------------------------------------------------
def pyastar2d_weights(blocked: np.ndarray, field: np.ndarray | None = None, gamma: float = 0.0) -> np.ndarray:
    """pyastar2d's input: float32 cell weights >= 1 (``1 + γ·G``), ``inf`` on blocked cells."""
    w = np.ones(blocked.shape, dtype=np.float32) if field is None or not gamma else (1.0 + gamma * field).astype(np.float32)
    w[blocked] = np.inf
    return w


def pyastar2d_path(weights: np.ndarray, start, goal) -> np.ndarray | None:
    import pyastar2d

    return pyastar2d.astar_path(weights, tuple(start), tuple(goal), allow_diagonal=True)


_COUNTER_SRC = r"""
// Expansion counter for pyastar2d's search (pyastar2d does not report expansions).
// An independent re-implementation of the same loop: std::priority_queue on the f value,
// float32 g values, successors in the same order, a successor is pushed when its g improves,
// no closed set (stale entries are popped and expanded again), stop when the goal is on top.
#include <queue>
#include <vector>
#include <limits>
#include <cstdlib>
#include <algorithm>

struct Entry { int idx; float f; int len; };
struct Cmp { bool operator()(const Entry& a, const Entry& b) const { return a.f > b.f; } };

extern "C" long long pa2d_count(const float* wts, int h, int w, int start, int goal,
                                int* parent_out, long long* distinct_out) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> g((size_t)h * w, inf);
  std::vector<unsigned char> seen((size_t)h * w, 0);
  std::priority_queue<Entry, std::vector<Entry>, Cmp> open;
  g[start] = 0.f;
  open.push(Entry{start, 0.f, 1});
  long long pops = 0, distinct = 0;
  int gi = goal / w, gj = goal % w;
  int nb[8];
  while (!open.empty()) {
    Entry cur = open.top();
    if (cur.idx == goal) break;
    open.pop();
    ++pops;
    if (!seen[cur.idx]) { seen[cur.idx] = 1; ++distinct; }
    int i = cur.idx / w, j = cur.idx % w;
    nb[0] = (i > 0 && j > 0) ? cur.idx - w - 1 : -1;
    nb[1] = (i > 0) ? cur.idx - w : -1;
    nb[2] = (i > 0 && j + 1 < w) ? cur.idx - w + 1 : -1;
    nb[3] = (j > 0) ? cur.idx - 1 : -1;
    nb[4] = (j + 1 < w) ? cur.idx + 1 : -1;
    nb[5] = (i + 1 < h && j > 0) ? cur.idx + w - 1 : -1;
    nb[6] = (i + 1 < h) ? cur.idx + w : -1;
    nb[7] = (i + 1 < h && j + 1 < w) ? cur.idx + w + 1 : -1;
    for (int k = 0; k < 8; ++k) {
      int v = nb[k];
      if (v < 0) continue;
      float nc = g[cur.idx] + wts[v];
      if (nc < g[v]) {
        float hc = (float)std::max(std::abs(v / w - gi), std::abs(v % w - gj));
        open.push(Entry{v, nc + hc, cur.len + 1});
        g[v] = nc;
        parent_out[v] = cur.idx;
      }
    }
  }
  *distinct_out = distinct;
  return open.empty() ? -1 : pops;
}
"""

_counter_lib = None


def _counter():
    """The compiled counter (cached in the temp dir by source hash), or None without a C++ compiler."""
    global _counter_lib
    if _counter_lib is not None:
        return _counter_lib or None
    cxx = shutil.which(os.environ.get("CXX", "c++")) or shutil.which("g++") or shutil.which("clang++")
    if cxx is None:
        _counter_lib = False
        return None
    tag = hashlib.sha1(_COUNTER_SRC.encode()).hexdigest()[:12]
    so = os.path.join(tempfile.gettempdir(), f"bimnav_bench_pa2d_{tag}.so")
    if not os.path.exists(so):
        src = so[:-3] + ".cpp"
        with open(src, "w") as fh:
            fh.write(_COUNTER_SRC)
        tmp = f"{so}.{os.getpid()}"
        try:
            subprocess.run([cxx, "-O2", "-shared", "-fPIC", "-o", tmp, src], check=True, capture_output=True)
            os.replace(tmp, so)
        except (OSError, subprocess.CalledProcessError):
            _counter_lib = False
            return None
    lib = ctypes.CDLL(so)
    lib.pa2d_count.restype = ctypes.c_longlong
    lib.pa2d_count.argtypes = [
        ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p,
    ]
    _counter_lib = lib
    return lib


def pyastar2d_count(weights: np.ndarray, start, goal):
    """``(pops, distinct_expanded, path)`` of pyastar2d's search on ``weights``, or None
    without a C++ compiler. ``pops`` counts every expansion, including stale re-expansions."""
    lib = _counter()
    if lib is None:
        return None
    h, w = weights.shape
    wts = np.ascontiguousarray(weights, dtype=np.float32).ravel()
    parent = np.full(h * w, -1, dtype=np.int32)
    distinct = ctypes.c_longlong(0)
    s = int(start[0]) * w + int(start[1])
    t = int(goal[0]) * w + int(goal[1])
    pops = lib.pa2d_count(wts.ctypes.data, h, w, s, t, parent.ctypes.data, ctypes.byref(distinct))
    if pops < 0:
        return pops, distinct.value, None
    path = [t]
    while path[-1] != s:
        path.append(int(parent[path[-1]]))
    path = np.array([divmod(p, w) for p in path[::-1]], dtype=np.int32)
    return int(pops), int(distinct.value), path


def path_cost_bimnav(cells, r: float, field: np.ndarray | None = None, gamma: float = 0.0) -> float:
    """bimnav's cost of a cell path (for checking the baselines against each other)."""
    c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if len(c) < 2:
        return 0.0
    d = np.abs(np.diff(c, axis=0)).sum(axis=1)
    step = np.where(d == 2, r * SQ2, r)
    if field is None or not gamma:
        return float(step.sum())
    return float((step * (1.0 + gamma * field[c[1:, 0], c[1:, 1]])).sum())
