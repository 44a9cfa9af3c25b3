"""Disk cache of sliced buildings.

A load is keyed by the SHA-256 of the model file's bytes, the load options that change the
result (slicing method, height, band, floor, doors, up, units, storey), the bimnav version and
this cache's format version. The entry is the building as scene JSON (plus the load metadata)
in ``<cache dir>/<key>.json``: plain data, never pickled code, so a cache file from elsewhere
cannot run anything. Aliases are applied after the cache, so changing them needs no reload.

The cache directory is, in order: the ``cache=`` path given to :func:`bimnav.load`; the
``BIMNAV_CACHE_DIR`` environment variable; ``$XDG_CACHE_HOME/bimnav``; ``~/.cache/bimnav``.
``cache=False`` turns it off. Entries are written atomically (temporary file + rename); a
corrupt or unreadable entry counts as a miss.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

from .model import Building

__all__ = ["CACHE_FORMAT", "cache_dir", "cache_key", "file_hash", "get", "put"]

CACHE_FORMAT = 1


def cache_dir(cache: bool | str | os.PathLike[str] = True) -> Path | None:
    """The cache directory for a ``cache=`` argument, or None when caching is off."""
    if cache is False or cache is None:
        return None
    if cache is not True:
        return Path(cache).expanduser()
    env = os.environ.get("BIMNAV_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "bimnav"


def file_hash(path: str | os.PathLike[str]) -> str:
    """SHA-256 hex digest of a file's content."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def cache_key(content_hash: str, options: dict, version: str) -> str:
    """Cache key (hex) of a file hash, the load options and the bimnav version."""
    blob = json.dumps({"file": content_hash, "options": options, "bimnav": version, "format": CACHE_FORMAT}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:32]


def get(directory: Path, key: str) -> Building | None:
    """The cached building for ``key``, or None (missing, unreadable or from another format)."""
    from .scene_json import from_dict

    path = directory / f"{key}.json"
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
        if data.get("cache_format") != CACHE_FORMAT:
            return None
        building = from_dict(data, label=str(path), strict=True)
    except (OSError, ValueError, KeyError, TypeError):
        return None
    building.from_cache = True
    return building


def put(directory: Path, key: str, building: Building) -> Path | None:
    """Store ``building`` under ``key``; returns the entry's path, or None if it could not write."""
    from .scene_json import to_dict

    try:
        directory.mkdir(parents=True, exist_ok=True)
        data = to_dict(building)
        data["cache_format"] = CACHE_FORMAT
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".json")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, separators=(",", ":"))
        target = directory / f"{key}.json"
        os.replace(tmp, target)
        return target
    except OSError:
        return None
