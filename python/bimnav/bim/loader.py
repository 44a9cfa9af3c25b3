""":func:`load`: one entry point for every building format, with the disk cache."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from .._errors import BimLoadError, BimnavError, InvalidParamsError
from . import cache as _cache
from .errors import load_error
from .families import apply_alias
from .model import Building
from .options import LoadOptions
from .slicing import SliceParams

__all__ = ["load", "READERS", "SUFFIXES"]

SUFFIXES = {
    ".ifc": "ifc",
    ".glb": "mesh",
    ".gltf": "mesh",
    ".obj": "mesh",
    ".stl": "mesh",
    ".ply": "mesh",
    ".fbx": "fbx",
    ".json": "json",
}
"""File suffix (lower case) -> reader name."""


def _read_ifc(path: str, opts: LoadOptions, progress: bool | None) -> Building:
    from .ifc import read_ifc

    return read_ifc(path, opts, progress)


def _read_mesh(path: str, opts: LoadOptions, progress: bool | None) -> Building:
    from .mesh import read_mesh

    return read_mesh(path, opts, progress)


def _read_fbx(path: str, opts: LoadOptions, progress: bool | None) -> Building:
    from .fbx import read_fbx

    return read_fbx(path, opts, progress)


READERS = {"ifc": _read_ifc, "mesh": _read_mesh, "fbx": _read_fbx}
"""Reader name -> ``reader(path, options, progress) -> Building`` (scene JSON is read directly)."""


def load(
    path: str | os.PathLike[str],
    *,
    slicing: str = "plane",
    height: float = 0.3,
    band: tuple[float, float] = (0.05, 1.0),
    floor: str = "elevation",
    doors: str = "open",
    aliases: Mapping[str, str] | None = None,
    up: str | None = None,
    units: str | None = None,
    cache: bool | str | os.PathLike[str] = True,
    progress: bool | None = None,
    storey: str | int | None = None,
) -> Building:
    """Load a building model and slice every storey into family-tagged 2D footprints.

    :param path: ``.ifc``, ``.glb``/``.gltf``, ``.obj``, ``.stl``, ``.ply``, ``.fbx`` or bimnav
        scene ``.json``.
    :param slicing: ``"plane"``: cross-section at ``height`` above each storey's floor (the
        paper's definition); ``"band"``: plan projection of everything between ``band[0]`` and
        ``band[1]`` above the floor (cannot miss a thin table top). See :mod:`.slicing`.
    :param height: plane height above the floor, metres.
    :param band: ``(z0, z1)`` above the floor, metres, for ``slicing="band"``.
    :param floor: ``"elevation"``: heights are measured from the storey's elevation;
        ``"slab"``: from the top of the storey's largest floor slab (IFC).
    :param doors: ``"open"`` (doors are passable, not obstacles) or ``"closed"``.
    :param aliases: family renames, e.g. ``{"M_Chair-Breuer": "Chair"}`` (see :mod:`.families`).
    :param up: mesh formats: ``"y"`` or ``"z"`` up, or None to auto-detect (see :mod:`.mesh`).
    :param units: mesh / scene JSON length unit ("m", "mm", "cm", "ft", "in"); None: the
        file's own (IFC always uses its project units).
    :param cache: True (default folder), a folder path, or False. See :mod:`.cache`.
    :param progress: progress bar on stderr: True, False, or None (only for models of more than
        a few hundred elements, and only on a terminal).
    :param storey: load only this storey (name or index) to save time.
    :return: a :class:`Building`; coordinates are world metres of the model, z up.
    :raises BimLoadError: missing file, unknown extension, unreadable or corrupt model; the
        message names the file and the problem.
    :raises InvalidParamsError: an option outside its allowed values.
    """
    opts = LoadOptions(
        slicing=SliceParams(method=slicing, height=height, band=band, floor=floor),
        doors=doors,
        up=up,
        units=units,
        storey=storey,
    )
    p = Path(path).expanduser()
    if not p.exists():
        raise load_error(p, f"no such file: {p}")
    if not p.is_file():
        raise load_error(p, f"not a file: {p}")
    kind = SUFFIXES.get(p.suffix.lower())
    if kind is None:
        known = ", ".join(sorted(SUFFIXES))
        raise load_error(p, f"unknown file type {p.suffix or '(no extension)'!r}; bimnav reads {known}")
    source = str(p)
    if kind == "json":
        from .scene_json import read

        building = _guard(source, lambda: read(source, units=units))
    else:
        building = _load_cached(source, kind, opts, cache, progress)
    building.source = source
    building.params = {**opts.key(), "format": kind}
    if storey is not None and kind != "ifc":  # the IFC reader selects before triangulating
        building.storeys = [_only(building, storey)]
    if aliases:
        for obj in building.objects:
            obj.family = apply_alias(obj.family, obj.original_family, aliases)
    building.link_bounds()
    return building


def _only(building: Building, key: str | int):
    try:
        return building.storey(key)
    except (KeyError, IndexError) as exc:
        raise InvalidParamsError(str(exc.args[0])) from None


def _load_cached(source: str, kind: str, opts: LoadOptions, cache, progress: bool | None) -> Building:
    from .. import __version__

    directory = _cache.cache_dir(cache)
    key = None
    if directory is not None:
        key = _cache.cache_key(_cache.file_hash(source), {**opts.key(), "format": kind}, __version__)
        hit = _cache.get(directory, key)
        if hit is not None:
            return hit
    building = _guard(source, lambda: READERS[kind](source, opts, progress))
    building.params = {**opts.key(), "format": kind}
    if directory is not None and key is not None:
        _cache.put(directory, key, building)
    return building


def _guard(source: str, read):
    """Run a reader; anything unexpected becomes a BimLoadError naming the file."""
    try:
        return read()
    except BimnavError:
        raise
    except MemoryError:
        raise load_error(source, "ran out of memory while reading the model") from None
    except Exception as exc:  # noqa: BLE001 - never a deep dependency traceback
        err = BimLoadError(f"{os.path.basename(source)}: could not read the model ({type(exc).__name__}: {exc})")
        setattr(err, "cause", exc)  # the original, for debugging
        raise err from None
