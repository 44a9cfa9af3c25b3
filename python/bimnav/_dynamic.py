"""Dynamic obstacles (from perception): field through the core's field model, occupancy
through small windows of the navigator's grid.

The field part of an observed object lives in the navigator's cached
:class:`bimnav.grid.FieldModel` (``add``/``remove``/``apply``): its distances are computed
once, within its reach, and a prompt re-weights it like any BIM object. Its occupancy is
computed once on a window (the cells within ``robot_radius`` of its bounding box, a
sub-grid whose cell centres coincide with the full grid's) and kept as a per-cell count, so
adding, moving or removing an object touches only the cells it can reach.

Frames: world x/y in metres; windows are row/column slices of the full grid's
``[row, col] = [y, x]`` arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._errors import InvalidParamsError


def as_rings(footprint: Any) -> list[np.ndarray]:
    """A footprint (one ``(N, 2)`` ring or a list of rings) as a list of float64 rings."""
    if isinstance(footprint, np.ndarray) and footprint.ndim == 2:
        rings = [np.asarray(footprint, dtype=float)]
    else:
        items = list(footprint)
        first = np.asarray(items[0], dtype=float) if items else np.empty((0,))
        rings = [np.asarray(items, dtype=float)] if first.ndim == 1 else [np.asarray(r, dtype=float) for r in items]
    for ring in rings:
        if ring.ndim != 2 or ring.shape[1] != 2 or len(ring) < 3:
            raise InvalidParamsError(f"a footprint ring must be an (N, 2) array with N >= 3, got shape {ring.shape}")
        if not np.all(np.isfinite(ring)):
            raise InvalidParamsError("a footprint has NaN or infinite coordinates")
    return rings


@dataclass(frozen=True)
class Observed:
    """One observed object: its field-model id and its occupancy window."""

    family: str
    room: str | None
    group: str  # its group in the field model
    rings: tuple[np.ndarray, ...]
    model_id: int
    rows: slice
    cols: slice
    blocked: np.ndarray  # window bool: cells within robot_radius of the object


class DynamicLayer:
    """The observed objects and how many of them block each cell of the full grid."""

    def __init__(self, grid: Any, robot_radius: float) -> None:
        self.grid = grid
        self.robot_radius = float(robot_radius)
        self.objects: dict[str, Observed] = {}
        self.count = np.zeros(grid.shape, dtype=np.int32)

    def _occupancy(self, rings: list[np.ndarray]) -> tuple[slice, slice, np.ndarray]:
        pad = self.robot_radius + self.grid.resolution
        pts = np.vstack(rings)
        (x0, y0), r = self.grid.origin, self.grid.resolution
        ny, nx = self.grid.shape
        j0 = max(0, math.floor((pts[:, 0].min() - pad - x0) / r))
        j1 = min(nx, math.ceil((pts[:, 0].max() + pad - x0) / r))
        i0 = max(0, math.floor((pts[:, 1].min() - pad - y0) / r))
        i1 = min(ny, math.ceil((pts[:, 1].max() + pad - y0) / r))
        if i1 <= i0 or j1 <= j0:  # off the grid: blocks nothing
            return slice(0, 0), slice(0, 0), np.zeros((0, 0), dtype=bool)
        sub = type(self.grid)(origin=(x0 + j0 * r, y0 + i0 * r), resolution=r, shape=(i1 - i0, j1 - j0))
        blocked = np.asarray(sub.occupancy([rings], robot_radius=self.robot_radius), dtype=bool)
        return slice(i0, i1), slice(j0, j1), blocked

    def add(self, key: str, family: str, room: str | None, group: str, rings: list[np.ndarray], model: Any) -> Observed:
        """Add one object to the field model and count its occupancy in."""
        rows, cols, blocked = self._occupancy(rings)
        obj = Observed(family, room, group, tuple(rings), int(model.add(rings, group)), rows, cols, blocked)
        self.objects[key] = obj
        self.count[rows, cols] += blocked
        return obj

    def remove(self, key: str, model: Any) -> Observed:
        obj = self.objects.pop(key)
        model.remove(obj.model_id)
        self.count[obj.rows, obj.cols] -= obj.blocked
        return obj

    def footprints(self) -> list[list[np.ndarray]]:
        return [list(o.rings) for o in self.objects.values()]
