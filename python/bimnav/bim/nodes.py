"""Mesh scenes (glTF/GLB, OBJ, STL, PLY, FBX) to one sliced storey.

Mesh formats have neither storeys nor units you can always trust, so every mesh reader hands
its named nodes (world transform applied, file units and axes) to :func:`building_from_nodes`,
which applies these documented rules:

**Units.** ``units=`` wins. Otherwise the file's declared scale (glTF: metres, by the
specification; FBX: its UnitScaleFactor; OBJ/STL/PLY: none, so metres) is used if it makes the
model's largest extent plausible for a building, 0.3 m to 2 km; if not, the first plausible of
metres, millimetres and centimetres is used, with a warning (Assimp's own FBX exporter, for one,
declares centimetres for data in metres).

**Up axis.** ``up="y"`` or ``up="z"`` wins. Otherwise (``up=None``) the up axis is whichever of
Y and Z the whole model is *thinner* along, since buildings are wider than they are tall; when
the two extents are within 10 % of each other, the format's convention decides (glTF: Y by its
specification; FBX: its UpAxis metadata; OBJ: Y; STL/PLY: Z). ``simple_room.glb`` is Z-up in
violation of the glTF specification and is detected as such. Y-up data is turned into Z-up by
``(x, y, z) -> (x, -z, y)``, the usual right-handed conversion (as Blender's glTF importer).

**Floor.** There is one storey, ``"Level 1"``. Nodes that look like a floor are not obstacles,
and the storey's floor (from which slicing heights count) is the highest top among them: a node
whose name contains "floor", "ground" or "slab", or one that is at most 0.5 m thick, covers at
least a quarter of the model's plan bounding box, and starts within 0.3 m of the model's lowest
point. Without such a node the floor is the model's lowest point. ``elevation`` equals the floor.

**Names.** Each node is one object: id = node name (made unique with ``#k``), family from the
name (:func:`bimnav.bim.families.family_from_node`), ``ifc_class`` = "Mesh".
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

import numpy as np

from .elements import ElementMesh, SliceStats, slice_elements
from .errors import load_error, warn
from .families import family_from_node
from .model import Building, Storey
from .options import LoadOptions, unit_scale

__all__ = ["Node", "building_from_nodes", "MESH_STOREY", "detect_up", "resolve_scale"]

MESH_STOREY = "Level 1"
_PLAUSIBLE = (0.3, 2000.0)
_FLOOR_WORDS = re.compile(r"floor|ground|slab", re.IGNORECASE)


@dataclass
class Node:
    """One named mesh node: vertices (V, 3) in file units and axes, world transform applied."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray


def _extent(nodes: list[Node]) -> np.ndarray:
    allv = np.concatenate([n.vertices for n in nodes])
    return allv.max(axis=0) - allv.min(axis=0)


def resolve_scale(path: str, nodes: list[Node], units: str | None, declared: float | None, declared_name: str) -> float:
    """Metres per file unit (see the module docs)."""
    if units is not None:
        return unit_scale(units)
    size = float(_extent(nodes).max())
    first = declared if declared else 1.0
    for scale in (first, 1.0, 0.001, 0.01):
        if _PLAUSIBLE[0] <= size * scale <= _PLAUSIBLE[1]:
            if scale != first:
                warn(path, f"{declared_name} would make the model {size * first:.3g} m across; "
                     f"assuming {scale:g} m per unit ({size * scale:.3g} m). Pass units= to choose")
            return scale
    return first


def detect_up(path: str, nodes: list[Node], up: str | None, convention: str) -> str:
    """``"y"`` or ``"z"`` (see the module docs)."""
    if up is not None:
        return up
    ext = _extent(nodes)
    ey, ez = float(ext[1]), float(ext[2])
    if abs(ey - ez) <= 0.1 * max(ey, ez, 1e-12):
        return convention
    return "y" if ey < ez else "z"


def _to_z_up(v: np.ndarray, up: str, scale: float) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64) * scale
    if up == "y":
        v = np.column_stack([v[:, 0], -v[:, 2], v[:, 1]])
    return np.ascontiguousarray(v)


def _floor_nodes(nodes: list[Node]) -> tuple[list[int], float]:
    """Indices of floor-like nodes (z up, metres) and the floor height."""
    allv = np.concatenate([n.vertices for n in nodes])
    zmin = float(allv[:, 2].min())
    plan = np.prod(allv[:, :2].max(axis=0) - allv[:, :2].min(axis=0))
    idx = []
    for k, n in enumerate(nodes):
        lo, hi = n.vertices.min(axis=0), n.vertices.max(axis=0)
        area = np.prod(hi[:2] - lo[:2])
        flat = (hi[2] - lo[2]) <= 0.5 and area >= 0.25 * plan and lo[2] - zmin <= 0.3
        if flat or _FLOOR_WORDS.search(n.name or ""):
            idx.append(k)
    floor = max((float(nodes[k].vertices[:, 2].max()) for k in idx), default=zmin)
    return idx, round(floor, 6)


def building_from_nodes(
    path: str,
    nodes: list[Node],
    opts: LoadOptions,
    *,
    declared_scale: float | None,
    declared_name: str,
    up_convention: str,
) -> Building:
    """Slice mesh nodes into a one-storey :class:`Building` (see the module docs)."""
    nodes = [n for n in nodes if len(n.vertices) and len(n.faces)]
    label = os.path.basename(path)
    if not nodes:
        raise load_error(path, "the file holds no triangle meshes (empty, or not a mesh file)")
    scale = resolve_scale(path, nodes, opts.units, declared_scale, declared_name)
    up = detect_up(path, nodes, opts.up, up_convention)
    nodes = [Node(n.name, _to_z_up(n.vertices, up, scale), np.asarray(n.faces, dtype=np.int64)) for n in nodes]
    floor_idx, floor = _floor_nodes(nodes)
    seen: dict[str, int] = {}
    elements = []
    for k, n in enumerate(nodes):
        if k in floor_idx:
            continue
        family, original = family_from_node(n.name)
        base = n.name or f"node-{k}"
        seen[base] = seen.get(base, 0) + 1
        node_id = base if seen[base] == 1 else f"{base}#{seen[base]}"
        elements.append(ElementMesh(node_id, "Mesh", n.name, family, original, n.vertices, n.faces))
    stats = SliceStats()
    objects = slice_elements(elements, floor, opts.slicing, stats, label)
    if not objects:
        warn(path, f"nothing at slicing height above the floor at z = {floor} m")
    storey = Storey(name=MESH_STOREY, elevation=floor, objects=objects, floor=floor, id=MESH_STOREY)
    return Building(storeys=[storey], source=path, repairs=stats.repairs)
