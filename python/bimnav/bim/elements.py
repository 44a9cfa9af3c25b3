"""From element meshes to storey objects: slice, repair, name, and put in rooms.

Every reader (IFC, glTF/OBJ/STL/PLY, FBX) produces :class:`ElementMesh` records in world metres
with z up, and hands them to :func:`slice_elements` for one storey floor.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.prepared
from shapely.geometry import Point

from .errors import BimWarning
from .model import BimObject, Room
from .repair import footprint_rings, rings_to_geometry
from .slicing import SliceParams, projection, slice_mesh

__all__ = ["ElementMesh", "slice_elements", "make_room", "assign_rooms", "SliceStats"]


@dataclass
class ElementMesh:
    """One element's triangle mesh in world metres (z up) plus its identity."""

    id: str
    ifc_class: str
    name: str
    family: str
    original_family: str
    vertices: np.ndarray  # (V, 3) float64
    faces: np.ndarray  # (F, 3) int64
    room: str | None = None

    @property
    def z_range(self) -> tuple[float, float]:
        z = self.vertices[:, 2]
        return (float(z.min()), float(z.max()))


@dataclass
class SliceStats:
    """Counters of one load: footprints repaired and elements whose slicing failed."""

    repairs: int = 0
    failed: int = 0


def slice_elements(
    elements: list[ElementMesh], floor_z: float, params: SliceParams, stats: SliceStats, label: str = ""
) -> list[BimObject]:
    """Slice each element for a storey with floor at world ``floor_z`` (m).

    Elements with nothing at slicing height are left out (a ceiling lamp is not an obstacle).
    An element whose slicing raises is skipped with a warning naming it, and counted in
    ``stats.failed``.
    """
    out: list[BimObject] = []
    for el in elements:
        if len(el.faces) == 0:
            continue
        try:
            geom = slice_mesh(el.vertices, el.faces, floor_z, params)
            rings, repaired = footprint_rings(geom)
        except Exception as exc:  # noqa: BLE001 - a bad mesh must not stop the load
            stats.failed += 1
            warnings.warn(f"{label}: could not slice {el.ifc_class} {el.id} ({el.name}): {exc}", BimWarning, stacklevel=3)
            continue
        stats.repairs += int(repaired)
        if not rings:
            continue
        out.append(
            BimObject(
                id=el.id,
                family=el.family,
                footprint=rings,
                ifc_class=el.ifc_class,
                name=el.name,
                room=el.room,
                z_range=el.z_range,
                original_name=el.name,
                original_family=el.original_family,
            )
        )
    return out


def make_room(
    name: str, long_name: str, vertices: np.ndarray, faces: np.ndarray, stats: SliceStats, id: str = ""
) -> Room | None:
    """A room from an IfcSpace mesh: its full plan projection, repaired; None if degenerate."""
    rings, repaired = footprint_rings(projection(vertices, faces))
    stats.repairs += int(repaired)
    if not rings:
        return None
    return Room(name=name, long_name=long_name, footprint=rings, id=id or name)


def assign_rooms(objects: list[BimObject], rooms: list[Room]) -> None:
    """Fill ``room`` for objects that have none: the smallest room containing the centroid of
    the object's footprint (a shapely point-in-polygon test)."""
    if not rooms:
        return
    shapes = [(rings_to_geometry(r.footprint), r.name) for r in rooms]
    shapes.sort(key=lambda s: s[0].area)
    prepared = [(shapely.prepared.prep(g), name) for g, name in shapes]
    for obj in objects:
        if obj.room is not None:
            continue
        c = rings_to_geometry(obj.footprint).centroid
        if c.is_empty:
            continue
        pt = Point(c.x, c.y)
        for geom, name in prepared:
            if geom.contains(pt):
                obj.room = name
                break
