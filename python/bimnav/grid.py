"""The grid: potential field, occupancy and path planning on the Rust core.

Contract (world units are metres):

* ``Grid(origin=(x0, y0), resolution=r, shape=(ny, nx))``; arrays are indexed
  ``[i, j] = [row, col] = [y, x]`` and cell ``[i, j]`` has its centre at
  ``(x0 + (j + 0.5)·r, y0 + (i + 0.5)·r)``.
* A footprint is an ``(N, 2)`` array (one implicitly closed ring) or a list of such rings
  (a multi-part object: the union of the filled rings).
* ``D(cell, footprint)`` is the exact Euclidean distance from the cell centre to the filled
  polygon (0 inside), computed with parry2d in the core.
* Field: ``G = Σ_k gain_k · exp(-D_k / decay) · [D_k < d_max_k]``.
* Occupancy: a cell is blocked iff ``D(cell, any footprint) <= robot_radius``.
* Moves are 8-connected without corner cutting; edge cost ``s·(1 + γ·G[v])``
  (``cost="multiplicative"``, the default) or ``s + γ·G[v]`` (``cost="additive"``, the paper
  prototype's form), with ``s = r`` or ``r·√2``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field as dc_field
from typing import Any, Iterable, Mapping, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _bimnav
from ._errors import DTypeError, GeometryError, GridTooLargeError, InvalidParamsError, ShapeError

__all__ = ["Grid", "Path", "Footprints", "FieldModel", "CancelToken", "clearance", "vertex_clearances", "field_integral"]

CancelToken = _bimnav.CancelToken

#: A footprint: one ring ``(N, 2)`` or a list of rings.
FootprintLike = Union[ArrayLike, Sequence[ArrayLike]]

_DEFAULT_MAX_BYTES = 8 << 30


def _max_grid_bytes() -> int:
    raw = os.environ.get("BIMNAV_MAX_GRID_BYTES")
    if raw is None:
        return _DEFAULT_MAX_BYTES
    try:
        return int(raw)
    except ValueError as exc:
        raise InvalidParamsError(f"BIMNAV_MAX_GRID_BYTES must be an integer number of bytes, got {raw!r}") from exc


def _ring(obj: Any, index: int) -> NDArray[np.float64]:
    try:
        a = np.asarray(obj, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"invalid footprint #{index}: coordinates must be numbers ({exc})") from exc
    if a.ndim != 2 or a.shape[1] != 2:
        raise GeometryError(f"invalid footprint #{index}: a ring must have shape (N, 2), got {a.shape}")
    return a


def _rings_of(item: Any, index: int) -> list[NDArray[np.float64]]:
    """The rings of one footprint item: an (N, 2) array, a list of rings, a shapely polygon,
    or an object with a ``footprint`` attribute (e.g. :class:`bimnav.BimObject`)."""
    if hasattr(item, "footprint") and not isinstance(item, np.ndarray):
        item = item.footprint
    geom_type = getattr(item, "geom_type", None)
    if geom_type == "Polygon":
        return [_ring(np.asarray(item.exterior.coords), index)]
    if geom_type == "MultiPolygon":
        return [_ring(np.asarray(p.exterior.coords), index) for p in item.geoms]
    if isinstance(item, np.ndarray):
        if item.ndim == 2:
            return [_ring(item, index)]
        if item.ndim == 3:
            return [_ring(r, index) for r in item]
        raise GeometryError(f"invalid footprint #{index}: expected an (N, 2) array or a list of them, got shape {item.shape}")
    if isinstance(item, (list, tuple)):
        if len(item) == 0:
            raise GeometryError(f"invalid footprint #{index}: it is empty")
        first = item[0]
        first_is_ring = (isinstance(first, np.ndarray) and first.ndim == 2) or (
            isinstance(first, (list, tuple)) and len(first) > 0 and isinstance(first[0], (list, tuple, np.ndarray))
        )
        if first_is_ring:
            return [_ring(r, index) for r in item]
        return [_ring(item, index)]
    raise GeometryError(f"invalid footprint #{index}: expected an (N, 2) array or a list of rings, got {type(item).__name__}")


class Footprints:
    """A validated list of footprints, built once and reused across calls.

    Every :class:`Grid` method accepts either a plain list of footprints or a
    :class:`Footprints`; pass the latter to avoid re-validating the same geometry.
    """

    def __init__(self, footprints: Iterable[FootprintLike] | "Footprints") -> None:
        if isinstance(footprints, Footprints):
            self.native = footprints.native
            self._n = footprints._n
            return
        if isinstance(footprints, np.ndarray) and footprints.ndim == 2:
            raise GeometryError("footprints must be a list of footprints; wrap a single (N, 2) ring as [ring]")
        rings: list[NDArray[np.float64]] = []
        part_offsets = [0]
        for k, item in enumerate(footprints):
            rings.extend(_rings_of(item, k))
            part_offsets.append(len(rings))
        ring_offsets = np.zeros(len(rings) + 1, dtype=np.int64)
        if rings:
            ring_offsets[1:] = np.cumsum([len(r) for r in rings])
            coords = np.ascontiguousarray(np.concatenate(rings, axis=0))
        else:
            coords = np.zeros((0, 2), dtype=np.float64)
        self.native = _bimnav.FootprintSet(coords, ring_offsets, np.asarray(part_offsets, dtype=np.int64))
        self._n = len(part_offsets) - 1

    def __len__(self) -> int:
        return self._n

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of all footprints, metres."""
        if self._n == 0:
            raise GeometryError("no footprints")
        boxes = np.array([self.native.aabb(k) for k in range(self._n)])
        return (float(boxes[:, 0].min()), float(boxes[:, 1].min()), float(boxes[:, 2].max()), float(boxes[:, 3].max()))


def _footprints(fps: Iterable[FootprintLike] | Footprints) -> Footprints:
    return fps if isinstance(fps, Footprints) else Footprints(fps)


def _float_grid(a: ArrayLike, name: str, shape: tuple[int, int]) -> NDArray[np.float64]:
    arr = np.asarray(a)
    if arr.dtype.kind not in "fiu":
        raise DTypeError(f"`{name}` must be a float array, got dtype {arr.dtype}")
    if arr.shape != shape:
        raise ShapeError(f"`{name}` has shape {arr.shape}, expected {shape} (ny, nx) of the grid")
    return np.ascontiguousarray(arr, dtype=np.float64)


def _bool_grid(a: ArrayLike, name: str, shape: tuple[int, int]) -> NDArray[np.bool_]:
    arr = np.asarray(a)
    if arr.dtype != np.bool_:
        raise DTypeError(f"`{name}` must be a bool array, got dtype {arr.dtype}; use `{name}.astype(bool)`")
    if arr.shape != shape:
        raise ShapeError(f"`{name}` has shape {arr.shape}, expected {shape} (ny, nx) of the grid")
    return np.ascontiguousarray(arr)


def _per_item(value: float | ArrayLike, n: int, name: str) -> NDArray[np.float64]:
    arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if arr.ndim != 1 or arr.shape[0] not in (1, n):
        raise ShapeError(f"`{name}` must be a scalar or one value per footprint ({n}), got shape {np.shape(value)}")
    return np.ascontiguousarray(arr)


@dataclass(frozen=True)
class Path:
    """A planned path.

    Attributes:
        cells: ``(N, 2)`` int array of ``[row, col]`` from start to goal inclusive.
        points: ``(N, 2)`` float array of cell centres, world metres.
        length: path length, metres.
        cost: total edge cost (equals ``length`` when ``gamma == 0``).
        expansions: expansions per queue (one entry for A*/Dijkstra; anchor first for MHA*).
        planner: the planner that produced it.
    """

    cells: NDArray[np.int64]
    points: NDArray[np.float64]
    length: float
    cost: float
    expansions: tuple[int, ...]
    planner: str
    start_cell: tuple[int, int] = (0, 0)
    goal_cell: tuple[int, int] = (0, 0)
    meta: dict[str, Any] = dc_field(default_factory=dict)

    @property
    def total_expansions(self) -> int:
        """Expansions summed over all queues."""
        return int(sum(self.expansions))

    def clearance(self, footprints: Iterable[FootprintLike] | Footprints) -> float:
        """Exact minimum distance (MDO) from this path's polyline to ``footprints``, metres."""
        return clearance(self.points, footprints)


class Grid:
    """A regular grid over the world plane (metres); see the module docstring for the contract.

    Args:
        origin: world ``(x0, y0)`` of the lower-left corner of cell ``[0, 0]``.
        resolution: cell side in metres, > 0.
        shape: ``(ny, nx)`` rows and columns, each >= 1.

    Example:
        >>> import bimnav
        >>> g = bimnav.Grid(origin=(0.0, 0.0), resolution=0.1, shape=(20, 30))
        >>> f = g.potential([[(1, 1), (2, 1), (2, 1.5), (1, 1.5)]], gains=[1.0], d_max=1.0)
        >>> f.shape, round(float(f.max()), 3)
        ((20, 30), 1.0)
    """

    def __init__(self, origin: tuple[float, float] = (0.0, 0.0), resolution: float = 0.05, shape: tuple[int, int] = (100, 100)) -> None:
        try:
            x0, y0 = (float(v) for v in origin)
        except (TypeError, ValueError) as exc:
            raise InvalidParamsError(f"origin must be two numbers (x0, y0) in metres, got {origin!r}") from exc
        if not (math.isfinite(x0) and math.isfinite(y0)):
            raise InvalidParamsError(f"origin must be finite, got ({x0}, {y0})")
        r = float(resolution)
        if not (math.isfinite(r) and r > 0):
            raise InvalidParamsError(f"resolution must be a finite number > 0 metres, got {resolution!r}")
        try:
            ny, nx = (int(v) for v in shape)
        except (TypeError, ValueError) as exc:
            raise InvalidParamsError(f"shape must be two integers (ny, nx), got {shape!r}") from exc
        if ny < 1 or nx < 1:
            raise InvalidParamsError(f"shape must have both sides >= 1, got ({ny}, {nx})")
        need = ny * nx * 8
        limit = _max_grid_bytes()
        if need > limit:
            raise GridTooLargeError(
                f"grid of {ny} x {nx} cells would need {need} bytes per float64 layer, more than the limit of {limit} bytes "
                "(BIMNAV_MAX_GRID_BYTES); use a coarser resolution or a smaller area"
            )
        self.origin = (x0, y0)
        self.resolution = r
        self.shape = (ny, nx)

    # -- construction ---------------------------------------------------------------
    @classmethod
    def from_bounds(cls, bounds: tuple[float, float, float, float], resolution: float = 0.05, margin: float = 0.5) -> "Grid":
        """A grid covering ``(xmin, ymin, xmax, ymax)`` plus ``margin`` metres on every side."""
        xmin, ymin, xmax, ymax = (float(b) for b in bounds)
        if not all(math.isfinite(v) for v in (xmin, ymin, xmax, ymax)) or xmax < xmin or ymax < ymin:
            raise InvalidParamsError(f"bounds must be finite (xmin, ymin, xmax, ymax) with xmin <= xmax, ymin <= ymax, got {bounds!r}")
        if not (math.isfinite(margin) and margin >= 0):
            raise InvalidParamsError(f"margin must be >= 0 metres, got {margin!r}")
        r = float(resolution)
        if not (math.isfinite(r) and r > 0):
            raise InvalidParamsError(f"resolution must be a finite number > 0 metres, got {resolution!r}")
        x0, y0 = xmin - margin, ymin - margin
        nx = max(1, int(math.ceil((xmax + margin - x0) / r - 1e-9)))
        ny = max(1, int(math.ceil((ymax + margin - y0) / r - 1e-9)))
        return cls(origin=(x0, y0), resolution=r, shape=(ny, nx))

    def __repr__(self) -> str:
        return f"Grid(origin={self.origin}, resolution={self.resolution}, shape={self.shape})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Grid) and (self.origin, self.resolution, self.shape) == (other.origin, other.resolution, other.shape)

    def __hash__(self) -> int:
        return hash((self.origin, self.resolution, self.shape))

    @property
    def _args(self) -> tuple[float, float, float, int, int]:
        return (self.origin[0], self.origin[1], self.resolution, self.shape[0], self.shape[1])

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the grid, metres."""
        x0, y0 = self.origin
        return (x0, y0, x0 + self.shape[1] * self.resolution, y0 + self.shape[0] * self.resolution)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` for ``matplotlib.imshow(..., origin="lower")``."""
        b = self.bounds
        return (b[0], b[2], b[1], b[3])

    def cell_center(self, i: int, j: int) -> tuple[float, float]:
        """World centre ``(x, y)`` of cell ``[i, j]``."""
        return (self.origin[0] + (j + 0.5) * self.resolution, self.origin[1] + (i + 0.5) * self.resolution)

    def cell_of(self, x: float, y: float) -> tuple[int, int] | None:
        """Cell ``(i, j)`` containing world point ``(x, y)``, or None outside the grid."""
        j = math.floor((x - self.origin[0]) / self.resolution)
        i = math.floor((y - self.origin[1]) / self.resolution)
        if 0 <= i < self.shape[0] and 0 <= j < self.shape[1]:
            return (i, j)
        return None

    def centers(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Cell-centre coordinates ``(xs, ys)``: ``xs`` has ``nx`` entries, ``ys`` has ``ny``."""
        ny, nx = self.shape
        return (self.origin[0] + (np.arange(nx) + 0.5) * self.resolution, self.origin[1] + (np.arange(ny) + 0.5) * self.resolution)

    def to_points(self, cells: ArrayLike) -> NDArray[np.float64]:
        """World centres ``(N, 2)`` of ``(N, 2)`` ``[row, col]`` cells."""
        c = np.asarray(cells, dtype=np.float64).reshape(-1, 2)
        return np.column_stack([self.origin[0] + (c[:, 1] + 0.5) * self.resolution, self.origin[1] + (c[:, 0] + 0.5) * self.resolution])

    # -- field and occupancy ----------------------------------------------------------
    def potential(
        self,
        footprints: Iterable[FootprintLike] | Footprints,
        gains: float | ArrayLike = 1.0,
        d_max: float | ArrayLike = 2.0,
        decay: float = 1.0,
    ) -> NDArray[np.float64]:
        """The exponential potential field, ``(ny, nx)`` float64.

        ``G = Σ_k gains[k] · exp(-D_k / decay) · [D_k < d_max[k]]`` with ``D_k`` the exact
        distance (metres) from each cell centre to footprint ``k``. ``gains`` (the paper's
        ``k_rep``, >= 0) and ``d_max`` (metres, >= 0) are scalars or one value per footprint;
        ``decay`` is the length λ in metres (1 m gives the paper's ``e^-D``).
        """
        fps = _footprints(footprints)
        n = len(fps)
        g = _per_item(gains, n, "gains")
        if g.shape[0] == 1 and n != 1:
            g = np.full(n, g[0])
        dm = _per_item(d_max, n, "d_max")
        return _bimnav.potential(self._args, fps.native, g, dm, float(decay))

    def occupancy(self, footprints: Iterable[FootprintLike] | Footprints, robot_radius: float = 0.15) -> NDArray[np.bool_]:
        """Blocked cells ``(ny, nx)`` bool: ``D(centre, any footprint) <= robot_radius`` (metres)."""
        return _bimnav.occupancy(self._args, _footprints(footprints).native, float(robot_radius))

    def field_model(
        self,
        footprints: Iterable[FootprintLike] | Footprints,
        families: Sequence[str],
        d_max: float = 2.0,
        decay: float = 1.0,
    ) -> "FieldModel":
        """A per-family field model: distances are computed once, re-weighting is cheap.

        ``families[k]`` is the family of footprint ``k``. ``d_max`` is the reach in metres:
        the largest ``d_max`` that :meth:`FieldModel.evaluate` may use.
        """
        return FieldModel(self, footprints, families, d_max=d_max, decay=decay)

    def field_integral(self, field: ArrayLike, path: "Path | ArrayLike") -> float:
        """``Σ s·G[v]`` along a path's moves (``s`` in metres): the risk a path accumulates."""
        cells = path.cells if isinstance(path, Path) else path
        return field_integral(self, field, cells)

    # -- planning -----------------------------------------------------------------------
    def plan(
        self,
        start: tuple[float, float],
        goal: tuple[float, float],
        blocked: ArrayLike | None = None,
        field: ArrayLike | None = None,
        planner: str = "astar",
        gamma: float = 5.0,
        cost: str = "multiplicative",
        w1: float = 1.5,
        w2: float = 2.0,
        kappa: float | None = None,
        heuristics: Sequence[ArrayLike] = (),
        snap: float | None = None,
        max_expansions: int = 0,
        cancel: Any = None,
    ) -> Path:
        """Plan from world ``start`` to world ``goal`` (metres).

        Args:
            blocked: ``(ny, nx)`` bool occupancy (default: all free).
            field: ``(ny, nx)`` potential; without it the cost is path length.
            planner: ``"astar"`` (optimal, Euclidean heuristic), ``"mha"`` (shared
                Multi-Heuristic A*, cost <= w1·w2·optimal) or ``"dijkstra"``.
            gamma: field weight in the edge cost (ignored without a field), >= 0.
            cost: ``"multiplicative"`` ``s·(1+γG)`` or ``"additive"`` ``s+γG``.
            w1, w2: SMHA* weights, each >= 1 (``mha`` only).
            kappa: metres per unit field in the inadmissible heuristic ``h0 + κ·G``
                (``mha`` with a field); default ``gamma · 1 m``.
            heuristics: extra inadmissible heuristics for ``mha``, ``(ny, nx)`` arrays in metres.
            snap: if given (metres), a blocked start/goal moves to the nearest free cell within it.
            max_expansions: stop with ExpansionLimitError after this many expansions (0 = none).
            cancel: a :class:`CancelToken`; calling ``cancel()`` from another thread stops the search.

        Raises:
            StartOutOfBoundsError, GoalOutOfBoundsError, StartBlockedError, GoalBlockedError,
            NoPathError, ExpansionLimitError, CancelledError, InvalidParamsError, ShapeError, DTypeError.
        """
        shape = self.shape
        b = np.zeros(shape, dtype=bool) if blocked is None else _bool_grid(blocked, "blocked", shape)
        f = None if field is None else _float_grid(field, "field", shape)
        g = float(gamma) if f is not None else 0.0
        k = g * 1.0 if kappa is None else float(kappa)
        extra = [_float_grid(h, "heuristics", shape) for h in heuristics]
        try:
            sx, sy = (float(v) for v in start)
            gx, gy = (float(v) for v in goal)
        except (TypeError, ValueError) as exc:
            raise InvalidParamsError(f"start and goal must be (x, y) pairs of numbers in metres, got {start!r}, {goal!r}") from exc
        for name, (x, y) in (("start", (sx, sy)), ("goal", (gx, gy))):
            if not (math.isfinite(x) and math.isfinite(y)):
                raise InvalidParamsError(f"{name} must be finite, got ({x}, {y})")
        if planner not in ("astar", "mha", "dijkstra"):
            raise InvalidParamsError(f"planner must be 'astar', 'mha' or 'dijkstra', got {planner!r}")
        if max_expansions < 0:
            raise InvalidParamsError(f"max_expansions must be >= 0, got {max_expansions}")
        cells, total, length, expansions, s_cell, g_cell = _bimnav.plan(
            self._args, b, f, (sx, sy), (gx, gy), planner, g, cost, float(w1), float(w2), k, extra,
            None if snap is None else float(snap), int(max_expansions), cancel,
        )
        return Path(
            cells=cells,
            points=self.to_points(cells),
            length=float(length),
            cost=float(total),
            expansions=tuple(int(e) for e in expansions),
            planner=planner,
            start_cell=tuple(s_cell),
            goal_cell=tuple(g_cell),
            meta={"gamma": g, "cost": cost, "w1": float(w1), "w2": float(w2), "kappa": k},
        )


class FieldModel:
    """Per-family cached distances: re-weight the field for new coefficients without any
    distance computation (cost ``O(cells within reach × objects)``, no geometry).

    Build with :meth:`Grid.field_model`. ``evaluate({"Grinder": 0.9, ...})`` returns the
    field for per-family gains (``k_rep``) and optional per-family ``d_max`` (metres, each
    <= the model's reach). Dynamic objects can be added and removed.
    """

    def __init__(self, grid: Grid, footprints: Iterable[FootprintLike] | Footprints, families: Sequence[str], d_max: float = 2.0, decay: float = 1.0) -> None:
        fps = _footprints(footprints)
        fams = [str(f) for f in families]
        if len(fams) != len(fps):
            raise ShapeError(f"families has {len(fams)} entries but there are {len(fps)} footprints; give one family per footprint")
        self.grid = grid
        self.reach = float(d_max)
        self.decay = float(decay)
        self.families: list[str] = list(dict.fromkeys(fams))
        self._index = {f: i for i, f in enumerate(self.families)}
        groups = np.asarray([self._index[f] for f in fams], dtype=np.int64)
        self.native = _bimnav.FieldModel(grid._args, fps.native, groups, len(self.families), self.reach, self.decay)

    def _vector(self, values: Mapping[str, float] | None, default: float | None, name: str) -> NDArray[np.float64]:
        values = dict(values or {})
        unknown = sorted(set(values) - set(self._index))
        if unknown:
            raise InvalidParamsError(f"{name}: unknown families {unknown}; the model has {self.families}")
        missing = [f for f in self.families if f not in values]
        if missing and default is None:
            raise InvalidParamsError(f"{name}: no value for families {missing}")
        return np.asarray([float(values.get(f, default if default is not None else 0.0)) for f in self.families], dtype=np.float64)

    def evaluate(self, gains_by_family: Mapping[str, float], d_max_by_family: Mapping[str, float] | None = None) -> NDArray[np.float64]:
        """The field ``(ny, nx)`` for per-family gains and optional per-family d_max (metres)."""
        gains = self._vector(gains_by_family, None, "gains_by_family")
        dmax = self._vector(d_max_by_family, self.reach, "d_max_by_family")
        return self.native.evaluate(gains, dmax)

    def _group(self, family: str) -> int:
        if family not in self._index:
            self._index[family] = self.native.add_group()
            self.families.append(family)
        return self._index[family]

    def add(self, footprint: FootprintLike, family: str) -> int:
        """Add a dynamic object of ``family``; returns its id (for :meth:`remove`)."""
        group = self._group(str(family))
        return int(self.native.add_object(Footprints([footprint]).native, group))

    def remove(self, object_id: int) -> None:
        """Remove a dynamic (or original) object by id."""
        self.native.remove_object(int(object_id))

    def apply(self, object_id: int, field: NDArray[np.float64], gain: float, d_max: float | None = None, sign: float = 1.0) -> None:
        """Add (``sign=+1``) or subtract (``-1``) one object's contribution to ``field`` in place,
        touching only the cells within its reach."""
        if not (isinstance(field, np.ndarray) and field.dtype == np.float64 and field.flags.c_contiguous):
            raise DTypeError("field must be a C-contiguous float64 array")
        self.native.apply_object(int(object_id), field, float(gain), self.reach if d_max is None else float(d_max), float(sign))


def clearance(points: ArrayLike, footprints: Iterable[FootprintLike] | Footprints) -> float:
    """Exact minimum distance (metres) from the polyline ``points`` (N, 2) to any footprint:
    the paper's MDO, continuous along segments. ``inf`` without footprints."""
    p = np.ascontiguousarray(np.asarray(points, dtype=np.float64))
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] == 0:
        raise ShapeError(f"points must have shape (N, 2) with N >= 1, got {p.shape}")
    if not np.isfinite(p).all():
        raise InvalidParamsError("points must be finite")
    return float(_bimnav.clearance(p, _footprints(footprints).native))


def vertex_clearances(points: ArrayLike, footprints: Iterable[FootprintLike] | Footprints) -> NDArray[np.float64]:
    """Distance (metres) from each vertex of ``points`` to the nearest footprint."""
    p = np.ascontiguousarray(np.asarray(points, dtype=np.float64))
    if p.ndim != 2 or p.shape[1] != 2:
        raise ShapeError(f"points must have shape (N, 2), got {p.shape}")
    return _bimnav.vertex_clearances(p, _footprints(footprints).native)


def field_integral(grid: Grid, field: ArrayLike, cells: ArrayLike) -> float:
    """``Σ s·G[v]`` over the moves of a ``[row, col]`` cell path (``s`` = r or r·√2 metres)."""
    f = _float_grid(field, "field", grid.shape)
    c = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    return float(_bimnav.field_integral(grid._args, f, np.ascontiguousarray(c[:, 0]), np.ascontiguousarray(c[:, 1])))
