"""bimnav scene JSON: a plain building format that people can write by hand.

Minimal form (coordinates in ``units``, default metres; world x/y in plan)::

    {"bimnav_scene": 1, "units": "m",
     "storeys": [{"name": "Level 1", "elevation": 0.0,
       "objects": [{"id": "g1", "family": "Grinder", "footprint": [[x, y], ...], "room": "A"}],
       "rooms":   [{"name": "A", "footprint": [[x, y], ...]}]}]}

- ``footprint`` is one ring ``[[x, y], ...]`` or a list of rings ``[[[x, y], ...], ...]`` for
  an object in several parts; a ring needs at least 3 points, the closing point is optional.
- Optional object fields: ``ifc_class``, ``name``, ``original_name``, ``original_family``,
  ``z_range`` ([zmin, zmax]); optional ids default to ``"<storey>-<index>"``; ``family``
  defaults to "Unknown". Optional room field: ``long_name``. Optional storey field: ``floor``.
- Objects without a ``room`` are put in the room containing their footprint's centroid.
- Errors name the file and the field: ``scene.json: storeys[0].objects[3].footprint: needs at
  least 3 points``. A self-intersecting ring is repaired (shapely make_valid) with a warning.

:func:`write` (``Building.to_json``) writes every field, so a loaded IFC round-trips exactly.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
from shapely.geometry import Polygon

from .._errors import BimLoadError, InvalidParamsError
from .elements import assign_rooms
from .errors import warn
from .model import BimObject, Building, Room, Skipped, Storey
from .options import unit_scale
from .repair import footprint_rings, ring_is_simple

__all__ = ["SCENE_VERSION", "MODEL_SUFFIXES", "read", "write", "dumps", "to_dict", "from_dict"]

SCENE_VERSION = 1
_NUMBER_LIST = re.compile(r"\[\s*-?[\d.eE+-]+(?:,\s*-?[\d.eE+-]+)*\s*\]")
MODEL_SUFFIXES = (".ifc", ".ifczip", ".glb", ".gltf", ".obj", ".stl", ".ply", ".fbx")


class _Bad(Exception):
    """A field error: ``where`` is the JSON path, the message says what is wrong."""

    def __init__(self, where: str, what: str):
        super().__init__(f"{where}: {what}")


def _ring(raw: Any, where: str, scale: float) -> np.ndarray:
    if not isinstance(raw, list):
        raise _Bad(where, f"a ring must be a list of [x, y] points, got {type(raw).__name__}")
    pts = []
    for k, p in enumerate(raw):
        if not (isinstance(p, (list, tuple)) and len(p) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p)):
            raise _Bad(f"{where}[{k}]", f"a point must be [x, y] with two numbers, got {json.dumps(p)[:40]}")
        if not all(math.isfinite(v) for v in p):
            raise _Bad(f"{where}[{k}]", "coordinates must be finite numbers")
        pts.append(p)
    xy = np.asarray(pts, dtype=np.float64).reshape(-1, 2) * scale
    if len(xy) > 1:  # drop repeated consecutive points and the closing point
        keep = np.ones(len(xy), dtype=bool)
        keep[1:] = np.any(xy[1:] != xy[:-1], axis=1)
        xy = xy[keep]
        if len(xy) > 1 and np.array_equal(xy[0], xy[-1]):
            xy = xy[:-1]
    if len(xy) < 3:
        raise _Bad(where, f"needs at least 3 points, got {len(xy)}")
    return xy


def _footprint(raw: Any, where: str, scale: float, label: str, strict: bool) -> tuple[list[np.ndarray], bool]:
    if not isinstance(raw, list) or not raw:
        raise _Bad(where, "needs at least 3 points")
    single = isinstance(raw[0], (list, tuple)) and raw[0] and isinstance(raw[0][0], (int, float))
    raws = [raw] if single else raw
    rings = [_ring(r, where if single else f"{where}[{k}]", scale) for k, r in enumerate(raws)]
    if strict or all(ring_is_simple(r) for r in rings):
        return rings, False
    fixed: list[np.ndarray] = []
    for r in rings:
        if ring_is_simple(r):
            fixed.append(r)
        else:
            fixed.extend(footprint_rings(Polygon(r))[0])
    if not fixed:
        raise _Bad(where, "the polygon has zero area")
    warn(label, f"{where}: repaired a self-intersecting polygon")
    return fixed, True


def _text(d: dict, key: str, where: str, default: Any = None, required: bool = False) -> Any:
    if key not in d or d[key] is None:
        if required:
            raise _Bad(where, f"missing field {key!r}")
        return default
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (str, int, float)):
        raise _Bad(f"{where}.{key}", f"must be a string, got {type(v).__name__}")
    return str(v)


def _number(d: dict, key: str, where: str, default: float | None) -> float | None:
    v = d.get(key, default)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise _Bad(f"{where}.{key}", f"must be a finite number, got {json.dumps(v)[:40]}")
    return float(v)


def _list(d: dict, key: str, where: str) -> list:
    v = d.get(key, [])
    if not isinstance(v, list):
        raise _Bad(f"{where}.{key}", f"must be a list, got {type(v).__name__}")
    return v


def _entries(raw: dict, key: str, where: str, what: str, scale: float, label: str, strict: bool, stats: list[int]):
    """``(index, json path, item, rings)`` for each room or object, footprint checked."""
    for k, item in enumerate(_list(raw, key, where)):
        w = f"{where}.{key}[{k}]"
        if not isinstance(item, dict):
            raise _Bad(w, f"{what} must be an object")
        rings, repaired = _footprint(item.get("footprint"), f"{w}.footprint", scale, label, strict)
        stats[0] += repaired
        yield k, w, item, rings


def _storey(raw: Any, where: str, scale: float, label: str, strict: bool, stats: list[int]) -> Storey:
    if not isinstance(raw, dict):
        raise _Bad(where, "a storey must be an object")
    name = _text(raw, "name", where, required=True)
    elevation = (_number(raw, "elevation", where, 0.0) or 0.0) * scale
    floor = _number(raw, "floor", where, None)
    storey = Storey(name=name, elevation=elevation, floor=elevation if floor is None else floor * scale, id=_text(raw, "id", where, name))
    for _, w, r, rings in _entries(raw, "rooms", where, "a room", scale, label, strict, stats):
        rname = _text(r, "name", w, required=True)
        storey.rooms.append(Room(rname, _text(r, "long_name", w, ""), rings, _text(r, "id", w, rname)))
    for k, w, o, rings in _entries(raw, "objects", where, "an object", scale, label, strict, stats):
        z = o.get("z_range")
        if z is not None and not (isinstance(z, list) and len(z) == 2 and all(isinstance(v, (int, float)) for v in z)):
            raise _Bad(f"{w}.z_range", "must be [zmin, zmax]")
        family = _text(o, "family", w, "Unknown")
        name = _text(o, "name", w, "")
        storey.objects.append(
            BimObject(
                id=_text(o, "id", w, f"{storey.name}-{k}"), family=family, footprint=rings,
                ifc_class=_text(o, "ifc_class", w, ""), name=name, room=_text(o, "room", w, None),
                z_range=(float(z[0]) * scale, float(z[1]) * scale) if z is not None else None,
                original_name=_text(o, "original_name", w, name), original_family=_text(o, "original_family", w, family),
            )
        )
    assign_rooms(storey.objects, storey.rooms)
    return storey


def from_dict(data: Any, label: str = "scene.json", strict: bool = False, units: str | None = None) -> Building:
    """Build a :class:`Building` from parsed scene JSON; errors name ``label`` and the field.

    ``strict=True`` trusts the footprints (the disk cache, written by :func:`to_dict`).
    ``units`` overrides the file's ``units`` (a warning says so when they differ).
    """
    name = os.path.basename(label)
    try:
        if not isinstance(data, dict) or data.get("bimnav_scene") is None:
            raise _Bad("bimnav_scene", f"not a bimnav scene: expected a JSON object with \"bimnav_scene\": {SCENE_VERSION}")
        if data["bimnav_scene"] != SCENE_VERSION:
            raise _Bad("bimnav_scene", f"unsupported version {data['bimnav_scene']!r}; this bimnav reads version {SCENE_VERSION}")
        file_units = _text(data, "units", "scene", "m")
        if units is not None and units != file_units:
            warn(label, f"the file says units {file_units!r}; using units={units!r} as asked")
        try:
            scale = unit_scale(units or file_units, "units")
        except InvalidParamsError as exc:
            raise _Bad("units", str(exc)) from None
        raw_storeys = data.get("storeys")
        if not isinstance(raw_storeys, list) or not raw_storeys:
            raise _Bad("storeys", "needs a non-empty list of storeys")
        stats = [int(data.get("repairs", 0) or 0)]
        storeys = [_storey(s, f"storeys[{k}]", scale, label, strict, stats) for k, s in enumerate(raw_storeys)]
        skipped = [Skipped(**s) for s in data.get("skipped", [])] if strict else []
    except _Bad as exc:
        raise BimLoadError(f"{name}: {exc}") from None
    return Building(storeys=storeys, source=str(data.get("source", label)), repairs=stats[0], skipped=skipped, params=dict(data.get("params", {})))


def _fp(rings: list[np.ndarray]) -> list:
    out = [np.asarray(r, dtype=np.float64).tolist() for r in rings]
    return out[0] if len(out) == 1 else out


def to_dict(building: Building) -> dict:
    """The building as a JSON-able scene dict (metres, every field)."""
    from .. import __version__

    return {
        "bimnav_scene": SCENE_VERSION,
        "units": "m",
        "source": building.source,
        "generator": f"bimnav {__version__}",
        "params": building.params,
        "repairs": building.repairs,
        "skipped": [vars(s) for s in building.skipped],
        "storeys": [
            {
                "name": s.name, "elevation": s.elevation, "floor": s.floor, "id": s.id,
                "objects": [
                    {
                        "id": o.id, "family": o.family, "footprint": _fp(o.footprint), "room": o.room,
                        "ifc_class": o.ifc_class, "name": o.name, "original_name": o.original_name,
                        "original_family": o.original_family, "z_range": list(o.z_range) if o.z_range else None,
                    }
                    for o in s.objects
                ],
                "rooms": [{"name": r.name, "long_name": r.long_name, "id": r.id, "footprint": _fp(r.footprint)} for r in s.rooms],
            }
            for s in building.storeys
        ],
    }


def read(path: str, units: str | None = None) -> Building:
    """Read a scene JSON file (see the module docs)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except json.JSONDecodeError as exc:
        raise BimLoadError(f"{os.path.basename(path)}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    except UnicodeDecodeError:
        raise BimLoadError(f"{os.path.basename(path)}: not a UTF-8 text file") from None
    building = from_dict(data, label=path, units=units)
    building.source = path
    return building


def write(building: Building, path: str | os.PathLike[str]) -> None:
    """Write ``building`` as scene JSON to ``path``; never over the model it came from."""
    target = Path(path)
    if target.suffix.lower() in MODEL_SUFFIXES:
        raise InvalidParamsError(f"{target}: refusing to write scene JSON to a {target.suffix} model file; use a .json path")
    if building.source:
        src = Path(building.source)
        same = target.exists() and src.exists() and os.path.samefile(target, src)
        if same or target.resolve() == src.resolve():
            raise InvalidParamsError(f"{target}: refusing to overwrite the model the building was loaded from")
    tmp = target.with_name(f".{target.name}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(dumps(to_dict(building)))
    os.replace(tmp, target)


def dumps(data: dict) -> str:
    """Indented JSON with each footprint on one line (readable and diff-able)."""
    rings: list[str] = []

    def pack(items: list[dict]) -> None:
        for item in items:
            rings.append(json.dumps(item["footprint"], separators=(",", ":")))
            item["footprint"] = f"\0FP{len(rings) - 1}\0"

    data = json.loads(json.dumps(data))  # a deep copy we may edit
    for s in data["storeys"]:
        pack(s["objects"])
        pack(s["rooms"])
    text = json.dumps(data, indent=1, ensure_ascii=False)
    text = re.sub(r'"\\u0000FP(\d+)\\u0000"', lambda m: rings[int(m.group(1))], text)
    text = _NUMBER_LIST.sub(lambda m: re.sub(r"\s+", "", m.group(0)), text)
    return text + "\n"
