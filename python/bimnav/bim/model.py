"""The loaded building: :class:`Building` > :class:`Storey` > :class:`BimObject` / :class:`Room`.

Coordinates are world metres in the model's own frame, x/y in plan, z up; nothing is re-centred,
so a model placed far from the origin keeps its coordinates and a storey's :attr:`Storey.bounds`
(and the grid made from it) cover the model, not the origin. A footprint is a list of filled,
simple, counter-clockwise rings, each a float64 array of shape (N, 2) without a closing point;
the footprint is their union (see :mod:`bimnav.bim.repair`).
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._errors import InvalidParamsError, StoreyNotFoundError

if TYPE_CHECKING:  # pragma: no cover
    from ..grid import Grid

__all__ = ["BimObject", "Room", "Storey", "Building", "Skipped", "Footprint", "footprint_bounds"]

Footprint = list  # list[np.ndarray], each (N, 2) float64


def footprint_bounds(footprints: list[list[np.ndarray]]) -> tuple[float, float, float, float] | None:
    """``(xmin, ymin, xmax, ymax)`` over all rings of all footprints, or None if there are none."""
    rings = [r for fp in footprints for r in fp if len(r)]
    if not rings:
        return None
    xy = np.concatenate(rings)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


@dataclass
class BimObject:
    """One obstacle on a storey: a BIM element cut at robot height.

    :ivar id: stable identifier: the IFC GlobalId, the mesh node name, or the scene JSON id.
    :ivar family: family used by the planner, after normalisation and aliases ("Chair").
    :ivar footprint: filled rings in world metres, list of float64 (N, 2) arrays.
    :ivar ifc_class: IFC entity ("IfcFurniture"); for meshes "Mesh", for JSON as given or "".
    :ivar name: element name as in the file ("M_Chair-Breuer:M_Chair-Breuer:165478").
    :ivar room: name of the room (IfcSpace Name) the element stands in, or None.
    :ivar z_range: ``(zmin, zmax)`` of the element's mesh in world metres, or None if unknown.
    :ivar original_name: the name string exactly as found (same as ``name`` unless edited).
    :ivar original_family: the string the family was taken from, before normalisation/aliases.
    """

    id: str
    family: str
    footprint: list[np.ndarray]
    ifc_class: str = ""
    name: str = ""
    room: str | None = None
    z_range: tuple[float, float] | None = None
    original_name: str = ""
    original_family: str = ""

    def __repr__(self) -> str:
        return f"BimObject(id={self.id!r}, family={self.family!r}, parts={len(self.footprint)}, room={self.room!r})"


@dataclass
class Room:
    """A room (IfcSpace): its plan outline as filled rings in world metres.

    :ivar name: IfcSpace Name ("A102"); the key objects refer to in :attr:`BimObject.room`.
    :ivar long_name: IfcSpace LongName ("Living Room"), or "".
    :ivar footprint: list of float64 (N, 2) rings (holes such as courtyards are filled).
    :ivar id: IfcSpace GlobalId, or the name for other formats.
    """

    name: str
    long_name: str
    footprint: list[np.ndarray]
    id: str = ""

    def __repr__(self) -> str:
        return f"Room(name={self.name!r}, long_name={self.long_name!r})"


@dataclass
class Skipped:
    """An element left out because its geometry failed: IFC GlobalId, class, name and why."""

    id: str
    ifc_class: str
    name: str
    reason: str


@dataclass
class Storey:
    """One storey, sliced.

    :ivar name: storey name ("Level 1").
    :ivar elevation: the storey's Elevation in metres (IFC attribute scaled to metres, or its
        placement height when the attribute is missing).
    :ivar objects: obstacles at slicing height (:class:`BimObject`).
    :ivar rooms: rooms (:class:`Room`).
    :ivar floor: world z (m) that slicing heights were measured from (elevation or slab top).
    :ivar id: IfcBuildingStorey GlobalId, or the name.
    """

    name: str
    elevation: float
    objects: list[BimObject] = field(default_factory=list)
    rooms: list[Room] = field(default_factory=list)
    floor: float | None = None
    id: str = ""
    fallback_bounds: tuple[float, float, float, float] | None = field(default=None, repr=False)

    @property
    def bounds(self) -> tuple[float, float, float, float] | None:
        """``(xmin, ymin, xmax, ymax)`` in world metres of all object and room footprints.

        A storey with nothing in it uses the building's bounds; None if the building is empty.
        """
        own = footprint_bounds([o.footprint for o in self.objects] + [r.footprint for r in self.rooms])
        return own if own is not None else self.fallback_bounds

    def footprints(self) -> list[list[np.ndarray]]:
        """The objects' footprints, in the order of :attr:`objects`."""
        return [o.footprint for o in self.objects]

    def families(self) -> dict[str, int]:
        """``{family: count}`` of this storey's objects, most common first."""
        return dict(Counter(o.family for o in self.objects).most_common())

    def room(self, name: str) -> Room:
        """The room with this name; KeyError listing the valid names otherwise."""
        for r in self.rooms:
            if r.name == name:
                return r
        raise KeyError(f"storey {self.name!r} has no room {name!r}; rooms: {[r.name for r in self.rooms]}")

    def grid(self, resolution: float = 0.05, margin: float = 0.5) -> Grid:
        """A :class:`bimnav.Grid` covering :attr:`bounds` plus ``margin`` (m), cells of ``resolution`` m."""
        from ..grid import Grid

        if self.bounds is None:
            raise InvalidParamsError(f"storey {self.name!r} is empty: there are no footprints to cover with a grid")
        return Grid.from_bounds(self.bounds, resolution=resolution, margin=margin)

    def __repr__(self) -> str:
        return f"Storey(name={self.name!r}, elevation={self.elevation}, objects={len(self.objects)}, rooms={len(self.rooms)})"


@dataclass
class Building:
    """A loaded building model: storeys of sliced, family-tagged footprints.

    :ivar storeys: storeys sorted by elevation.
    :ivar source: path of the file it was loaded from.
    :ivar repairs: number of footprints that needed a polygon repair (see :mod:`.repair`).
    :ivar skipped: elements whose geometry failed (:class:`Skipped`, with GlobalIds).
    :ivar params: the load parameters (slicing, height, band, floor, doors, ...).
    :ivar from_cache: True when the sliced result came from the disk cache.
    """

    storeys: list[Storey]
    source: str = ""
    repairs: int = 0
    skipped: list[Skipped] = field(default_factory=list)
    params: dict[str, Any] = field(default_factory=dict)
    from_cache: bool = False

    def __post_init__(self) -> None:
        self.link_bounds()

    def link_bounds(self) -> None:
        """Give empty storeys the building's bounds (called after loading or editing)."""
        total = self.bounds
        for s in self.storeys:
            s.fallback_bounds = total

    @property
    def bounds(self) -> tuple[float, float, float, float] | None:
        """``(xmin, ymin, xmax, ymax)`` in world metres over every storey, or None if empty."""
        fps = [o.footprint for s in self.storeys for o in s.objects] + [r.footprint for s in self.storeys for r in s.rooms]
        return footprint_bounds(fps)

    @property
    def objects(self) -> list[BimObject]:
        """Every object of every storey."""
        return [o for s in self.storeys for o in s.objects]

    def storey(self, key: str | int) -> Storey:
        """A storey by name (exact, then ignoring case) or by index (negative counts from the top).

        :raises bimnav.StoreyNotFoundError: unknown name (listing the valid names) or index out of
            range; it is also a KeyError and an IndexError.
        """
        if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
            if not -len(self.storeys) <= key < len(self.storeys):
                raise StoreyNotFoundError(f"storey index {key} out of range: the building has {len(self.storeys)} storeys")
            return self.storeys[key]
        for s in self.storeys:
            if s.name == key:
                return s
        for s in self.storeys:
            if s.name.casefold() == str(key).casefold():
                return s
        raise StoreyNotFoundError(f"{os.path.basename(self.source) or 'building'} has no storey {key!r}; storeys: {[s.name for s in self.storeys]}")

    def families(self) -> dict[str, int]:
        """``{family: count}`` over all storeys, most common first."""
        return dict(Counter(o.family for o in self.objects).most_common())

    def to_json(self, path: str | os.PathLike[str]) -> None:
        """Write the building as bimnav scene JSON (see :mod:`bimnav.bim.scene_json`).

        Refuses to overwrite the model it was loaded from, or to write to a model file extension.
        """
        from .scene_json import write

        write(self, path)

    def __repr__(self) -> str:
        names = [s.name for s in self.storeys]
        return f"Building(source={os.path.basename(self.source)!r}, storeys={names}, objects={len(self.objects)})"
