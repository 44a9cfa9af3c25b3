"""Read IFC2X3 / IFC4 files with ifcopenshell into sliced storeys.

- **Geometry** comes from ``ifcopenshell.geom.iterator`` on every core, in world coordinates
  (``use-world-coords``) and metres; openings are subtracted, so door gaps stay open. The kernel
  is :data:`GEOMETRY_LIBRARY`, ifcopenshell's hybrid of CGAL's simple kernel and Open CASCADE:
  on the shared samples it gives the same footprints as Open CASCADE alone (symmetric
  difference under 1e-4 m^2 per element) 1.4-18 times faster, most on faceted breps (see
  benches/README.md, "BIM load and slice").
- **Storeys** are the ``IfcBuildingStorey`` entities sorted by elevation. ``Storey.elevation`` is
  the Elevation attribute times the project's length unit (mm in SampleHouse4), or the storey's
  placement height when the attribute is missing. Slicing heights are measured from the
  storey's placement height in world z, which is where its geometry is (they differ from the
  attribute only when the building is placed at a height). A file without storeys gets one
  storey ``"Level 1"`` at its lowest element, with a warning.
- **Membership** walks the spatial tree upwards from each element (containment, aggregation,
  nesting, filled voids) until a storey, noting the first IfcSpace on the way: furniture
  contained in an IfcSpace aggregated into a storey is found, and gets that room. Elements in no
  storey are put on the highest storey whose floor is at most 0.5 m above their lowest point.
- **Obstacles** are the ``IfcElement`` entities with a representation, except openings and other
  feature elements, IfcVirtualElement, slabs, roofs and coverings (floors, ceilings, roofs:
  horizontal, never standing obstacles) and, with ``doors="open"``, doors. Annotations, grids,
  sites and other non-elements are never obstacles. Elements with nothing at slicing height
  (ceiling lamps) are not listed.
- **Rooms** are the ``IfcSpace`` entities: Name, LongName and the plan projection of their mesh.
- **Failures**: an element whose geometry ifcopenshell cannot build is skipped, counted in
  ``Building.skipped`` with its GlobalId, and reported in one warning.
"""

from __future__ import annotations

import multiprocessing
import os
import re
from collections import defaultdict
from typing import Any

import numpy as np

from .elements import ElementMesh, SliceStats, assign_rooms, make_room, slice_elements
from .errors import load_error, warn
from .families import family_from_ifc
from .model import Building, Room, Skipped, Storey
from .options import LoadOptions
from .progress import progress_bar

__all__ = ["read_ifc", "DEFAULT_STOREY"]

DEFAULT_STOREY = "Level 1"
GEOMETRY_LIBRARY: Any = "hybrid-cgal-simple-opencascade"
"""ifcopenshell geometry kernel: CGAL's simple kernel first (fast on faceted breps: 0.2 s instead
of 1.5 s per Revit chair), Open CASCADE for what it cannot do (booleans, curved solids)."""
_NOT_OBSTACLES = ("IfcFeatureElement", "IfcVirtualElement", "IfcSlab", "IfcRoof", "IfcCovering")
_FLOOR_SLAB_TYPES = (None, "FLOOR", "BASESLAB", "NOTDEFINED", "USERDEFINED")


def _open(path: str):
    import ifcopenshell

    with open(path, "rb") as fh:
        fh.seek(max(0, os.path.getsize(path) - 4096))
        tail = fh.read().rstrip()
    if not tail.endswith(b"END-ISO-10303-21;"):
        raise load_error(path, "the IFC file is truncated or corrupt: it does not end with END-ISO-10303-21;")
    try:
        f = ifcopenshell.open(path)
    except Exception as exc:  # noqa: BLE001 - ifcopenshell raises plain Exception subclasses
        raise load_error(path, f"not a readable IFC file ({exc})") from None
    if not f.by_type("IfcProject"):
        raise load_error(path, "not a valid IFC file: it has no IfcProject")
    return f


def _walk_up(el: Any) -> tuple[Any, Any]:
    """``(storey, space)``: the first IfcBuildingStorey and IfcSpace above ``el``."""
    import ifcopenshell.util.element as E

    storey = space = None
    node, seen = el, 0
    while node is not None and seen < 64:
        node = E.get_parent(node)
        seen += 1
        if node is None:
            break
        if space is None and node.is_a("IfcSpace"):
            space = node
        if node.is_a("IfcBuildingStorey"):
            storey = node
            break
    return storey, space


def _storey_heights(f, scale: float) -> dict[int, tuple[float, float]]:
    """``{storey id: (elevation, floor_z)}`` in metres."""
    import ifcopenshell.util.placement as P

    out = {}
    for s in f.by_type("IfcBuildingStorey"):
        placed = None
        if s.ObjectPlacement is not None:
            placed = float(P.get_local_placement(s.ObjectPlacement)[2, 3]) * scale
        elev = float(s.Elevation) * scale if s.Elevation is not None else placed
        elev = 0.0 if elev is None else elev
        out[s.id()] = (round(elev, 6), round(placed if placed is not None else elev, 6))
    return out


def _kind(el, doors: str) -> str:
    """"space", "floor" (slabs and coverings), "object" or "skip"."""
    if el.is_a("IfcSpace"):
        return "space"
    if not el.is_a("IfcElement"):
        return "skip"
    if el.is_a("IfcSlab") or el.is_a("IfcCovering"):
        return "floor"
    if any(el.is_a(c) for c in _NOT_OBSTACLES):
        return "skip"
    if el.is_a("IfcDoor"):
        return "object" if doors == "closed" else "skip"
    return "object"


def _is_floor_slab(el) -> bool:
    import ifcopenshell.util.element as E

    if el.is_a("IfcCovering"):
        return E.get_predefined_type(el) == "FLOORING"
    return E.get_predefined_type(el) in _FLOOR_SLAB_TYPES


def _triangulate(path: str, f, products: list, progress: bool | None) -> tuple[dict[int, tuple], str]:
    """``({step id: (vertices, faces)}, log)`` for the products that ifcopenshell could mesh."""
    import ifcopenshell
    import ifcopenshell.geom
    import ifcopenshell.util.shape as S

    meshes: dict[int, tuple] = {}
    if not products:
        return meshes, ""
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    ifcopenshell.get_log()  # clear the log so that it holds only this run's messages
    try:
        it = ifcopenshell.geom.iterator(
            settings, f, multiprocessing.cpu_count(), include=products, geometry_library=GEOMETRY_LIBRARY
        )
        ok: Any = it.initialize()
    except Exception as exc:  # noqa: BLE001
        raise load_error(path, f"ifcopenshell could not start triangulating ({exc})") from None
    bar = progress_bar(len(products), progress, f"{os.path.basename(path)}: triangulating")
    with bar:
        while ok:
            shape = it.get()
            verts = np.asarray(S.get_vertices(shape.geometry), dtype=np.float64).reshape(-1, 3)
            faces = np.asarray(S.get_faces(shape.geometry), dtype=np.int64).reshape(-1, 3)
            meshes[int(shape.id)] = (verts, faces)
            bar.update(1)
            ok = it.next()
    return meshes, ifcopenshell.get_log()


def _reason(el, log: str) -> str:
    for line in log.splitlines():
        if ("[error]" in line or "[warning]" in line) and (el.GlobalId in line or f"#{el.id()}=" in line):
            return re.sub(r"^\[\w+\] \[\w+\] \[[^\]]*\] ", "", line).strip()
    return "ifcopenshell produced no geometry for it"


def _floor_from_slabs(path: str, storey_name: str, slabs: list[tuple], default: float) -> float:
    """Top z of the storey's largest floor slab (by plan bounding-box area), else ``default``."""
    if not slabs:
        warn(path, f"storey {storey_name!r} has no floor slab; slicing from its elevation instead")
        return default
    areas = [np.prod(v[:, :2].max(axis=0) - v[:, :2].min(axis=0)) for v, _ in slabs]
    verts, _ = slabs[int(np.argmax(areas))]
    return round(float(verts[:, 2].max()), 6)


def read_ifc(path: str, opts: LoadOptions, progress: bool | None = None) -> Building:
    """Load and slice an IFC file (see the module docs). Coordinates in world metres."""
    import ifcopenshell.util.element as E
    import ifcopenshell.util.unit as U

    f = _open(path)
    try:
        scale = float(U.calculate_unit_scale(f))
    except Exception:  # noqa: BLE001 - a file without units is in metres
        scale = 1.0
    heights = _storey_heights(f, scale)
    storeys = sorted(f.by_type("IfcBuildingStorey"), key=lambda s: heights[s.id()])
    if not storeys:
        warn(path, f"the file has no IfcBuildingStorey; using one storey {DEFAULT_STOREY!r}")
    wanted = _select_storey(path, storeys, opts.storey)

    records = []  # (element, kind, storey or None, space or None)
    for el in f.by_type("IfcProduct"):
        if el.Representation is None:
            continue
        kind = _kind(el, opts.doors)
        if kind == "skip" or (kind == "floor" and opts.slicing.floor != "slab"):
            continue
        storey, space = _walk_up(el)
        if wanted is not None and storey is not None and storey.id() != wanted.id():
            continue
        records.append((el, kind, storey, space))

    meshes, log = _triangulate(path, f, [r[0] for r in records], progress)
    stats = SliceStats()
    skipped = [
        Skipped(el.GlobalId, el.is_a(), el.Name or "", _reason(el, log))
        for el, kind, _, _ in records
        if el.id() not in meshes and kind != "floor"
    ]
    if skipped:
        ids = ", ".join(s.id for s in skipped[:5]) + (" ..." if len(skipped) > 5 else "")
        warn(path, f"skipped {len(skipped)} element(s) whose geometry failed: {ids}")

    floors = {s.id(): heights[s.id()][1] for s in storeys}
    groups: dict[int | None, dict[str, list]] = defaultdict(lambda: {"object": [], "space": [], "floor": []})
    for el, kind, storey, space in records:
        if el.id() not in meshes:
            continue
        sid = storey.id() if storey is not None else _storey_by_z(floors, meshes[el.id()][0])
        if wanted is not None and sid != wanted.id():
            continue
        groups[sid][kind].append((el, space, *meshes[el.id()]))

    out: list[Storey] = []
    targets = [s for s in storeys if wanted is None or s.id() == wanted.id()] or [None]
    for s in targets:
        g = groups[s.id() if s is not None else None]
        if s is None:
            zs = [v[:, 2].min() for _, _, v, _ in g["object"] + g["space"]]
            elevation = floor = round(float(min(zs)), 6) if zs else 0.0
            name, sid = DEFAULT_STOREY, DEFAULT_STOREY
        else:
            (elevation, floor), name, sid = heights[s.id()], s.Name or f"Storey {s.id()}", s.GlobalId
        if opts.slicing.floor == "slab":
            slabs = [(v, fa) for el, _, v, fa in g["floor"] if _is_floor_slab(el)]
            floor = _floor_from_slabs(path, name, slabs, floor)
        rooms = [r for r in (_room(el, v, fa, stats) for el, _, v, fa in g["space"]) if r is not None]
        elements = [_element(E, el, space, v, fa) for el, space, v, fa in g["object"]]
        objects = slice_elements(elements, floor, opts.slicing, stats, os.path.basename(path))
        assign_rooms(objects, rooms)
        if not objects:
            warn(path, f"storey {name!r} has nothing at slicing height ({_describe(opts)} above z = {floor} m)")
        out.append(Storey(name=name, elevation=elevation, objects=objects, rooms=rooms, floor=floor, id=sid))
    return Building(storeys=out, source=path, repairs=stats.repairs, skipped=skipped)


def _select_storey(path: str, storeys: list, key: str | int | None):
    from .._errors import InvalidParamsError

    if key is None or not storeys:
        return None
    if isinstance(key, int):
        if -len(storeys) <= key < len(storeys):
            return storeys[key]
    else:
        for s in storeys:
            if s.Name == key:
                return s
    names = [s.Name for s in storeys]
    raise InvalidParamsError(f"{os.path.basename(path)}: no storey {key!r}; storeys: {names}")


def _storey_by_z(floors: dict[int, float], verts: np.ndarray) -> int | None:
    """The highest storey whose floor is at most 0.5 m above the element's lowest point."""
    if not floors:
        return None
    zmin = float(verts[:, 2].min())
    below = [(z, sid) for sid, z in floors.items() if z <= zmin + 0.5]
    return max(below)[1] if below else min((z, sid) for sid, z in floors.items())[1]


def _room(el, verts: np.ndarray, faces: np.ndarray, stats: SliceStats) -> Room | None:
    name = el.Name or el.LongName or el.GlobalId
    return make_room(name, el.LongName or "", verts, faces, stats, id=el.GlobalId)


def _element(E, el, space, verts: np.ndarray, faces: np.ndarray) -> ElementMesh:
    etype = E.get_type(el)
    family, original = family_from_ifc(
        el.Name, etype.Name if etype is not None else None, getattr(el, "ObjectType", None), el.is_a()
    )
    room = (space.Name or space.LongName or space.GlobalId) if space is not None else None
    return ElementMesh(el.GlobalId, el.is_a(), el.Name or "", family, original, verts, faces, room)


def _describe(opts: LoadOptions) -> str:
    p = opts.slicing
    return f"plane {p.height} m" if p.method == "plane" else f"band {p.band[0]}-{p.band[1]} m"
