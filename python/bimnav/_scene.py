"""One storey prepared for planning: its grid, obstacles, rooms and (family, room) groups.

This is the navigator's adapter onto :mod:`bimnav.bim` (storeys of family-tagged
footprints) and :mod:`bimnav.grid` (occupancy and the cached per-group field model).
Frames: world x/y in metres, the storey's own coordinates.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._errors import BimLoadError, InvalidParamsError

_SEP = "\x1f"  # joins family and room into one field-model group name


def group_name(family: str, room: str | None) -> str:
    """The field-model group of a (family, room) pair: objects share a coefficient per pair."""
    return family if room is None else f"{family}{_SEP}{room}"


@dataclass
class Scene:
    """A storey's obstacles and rooms on a grid (see :func:`load_scene`)."""

    name: str
    path: str | None
    grid: Any
    ids: list[str]
    families_of: list[str]
    rooms_of: list[str | None]
    footprints: list[list[np.ndarray]]
    rooms: list[tuple[str, list[np.ndarray]]]
    groups: dict[tuple[str, str | None], str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for fam, room in zip(self.families_of, self.rooms_of):
            self.groups.setdefault((fam, room), group_name(fam, room))
        self._room_shapes: list[tuple[str, Any]] | None = None

    @property
    def families(self) -> list[str]:
        """Families in first-seen order."""
        return list(dict.fromkeys(self.families_of))

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for fam in self.families_of:
            out[fam] = out.get(fam, 0) + 1
        return out

    def context(self) -> str:
        """Building context for the prior question: storey, rooms and family counts."""
        rooms = ", ".join(r for r, _ in self.rooms) or "none named"
        fams = ", ".join(f"{f} x{n}" for f, n in self.counts().items())
        return f"Storey {self.name!r} of a building under construction; rooms: {rooms}; elements: {fams}."

    def occupancy(self, robot_radius: float) -> np.ndarray:
        if not self.footprints:
            return np.zeros(self.grid.shape, dtype=bool)
        return np.asarray(self.grid.occupancy(self.footprints, robot_radius=robot_radius), dtype=bool)

    @property
    def group_names(self) -> list[str]:
        """The field-model group of each object, in object order."""
        return [self.groups[(f, r)] for f, r in zip(self.families_of, self.rooms_of)]

    def room_of(self, rings: list[np.ndarray]) -> str | None:
        """The room whose footprint contains the centroid of ``rings`` (None if none does)."""
        import shapely
        from shapely.geometry import Polygon

        if self._room_shapes is None:
            self._room_shapes = [(name, shapely.union_all([Polygon(r).buffer(0) for r in fp])) for name, fp in self.rooms]
        centroid = shapely.union_all([Polygon(r).buffer(0) for r in rings]).centroid
        for name, shape in self._room_shapes:
            if shape.covers(centroid):
                return name
        return None


def _pick_storey(building: Any, storey: str | int | None) -> Any:
    if storey is not None:
        try:
            return building.storey(storey)
        except (KeyError, IndexError) as exc:  # a bad storey is a bad argument, not a bad file
            raise InvalidParamsError(str(exc.args[0]) if exc.args else f"no storey {storey!r}") from None
    candidates = [s for s in building.storeys if s.objects] or list(building.storeys)
    if not candidates:
        raise BimLoadError(f"{getattr(building, 'path', 'model')}: no storey to plan in")
    return min(candidates, key=lambda s: abs(float(getattr(s, "elevation", 0.0) or 0.0)))


def load_scene(model: Any, storey: str | int | None, *, resolution: float, margin: float, slicing: str,
               height: float, load_options: dict[str, Any]) -> Scene:
    """Load ``model`` (a path, a building or a storey) and prepare one storey.

    ``storey`` None picks the storey that has objects and is nearest elevation 0.
    """
    from . import bim
    from .grid import Grid

    path: str | None = None
    if isinstance(model, (str, os.PathLike)):
        path = os.fspath(model)
        building = bim.load(path, slicing=slicing, height=height, **load_options)
        st = _pick_storey(building, storey)
    elif hasattr(model, "storeys"):
        path = getattr(model, "path", None) or getattr(model, "source", None)
        st = _pick_storey(model, storey)
    else:
        st = model
    if path is not None and not os.path.isfile(str(path)):
        path = None
    objs = list(st.objects)
    rooms = [(r.name, [np.asarray(p, dtype=float) for p in r.footprint]) for r in getattr(st, "rooms", [])]
    if hasattr(st, "grid"):
        grid = st.grid(resolution=resolution, margin=margin)
    else:
        grid = Grid.from_bounds(st.bounds, resolution, margin)
    return Scene(
        name=str(getattr(st, "name", "storey")),
        path=path,
        grid=grid,
        ids=[str(o.id) for o in objs],
        families_of=[str(o.family) for o in objs],
        rooms_of=[o.room if o.room is None else str(getattr(o.room, "name", o.room)) for o in objs],
        footprints=[[np.asarray(p, dtype=float) for p in o.footprint] for o in objs],
        rooms=rooms,
    )
