"""On-disk caches: LLM replies (reproducible, cheap reruns) and embedded anchor vectors.

The folder is ``$BIMNAV_CACHE_DIR``, else ``$XDG_CACHE_HOME/bimnav``, else ``~/.cache/bimnav``.
A key is the sha256 of canonical JSON of what determines the answer: for the LLM, the base
URL, model, messages and sampling parameters. The API key is never part of a key or of a
stored file, so a cache folder can be shared or committed as a fixture.

Example::

    >>> c = ResponseCache("doc-cache")
    >>> k = c.key({"model": "m", "messages": [{"role": "user", "content": "hi"}]})
    >>> c.put(k, {"content": "{}"}); c.get(k)
    {'content': '{}'}
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Mapping

import numpy as np


def default_cache_dir() -> Path:
    """Where bimnav keeps caches unless told otherwise (see the module docstring)."""
    env = os.environ.get("BIMNAV_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "bimnav"


def canonical_key(payload: Mapping[str, Any]) -> str:
    """sha256 hex of the payload as sorted, compact JSON."""
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class ResponseCache:
    """JSON records under ``folder/llm/<aa>/<key>.json``; writes are atomic (safe to share)."""

    def __init__(self, folder: str | os.PathLike[str] | None = None) -> None:
        self.folder = Path(folder) if folder is not None else default_cache_dir()
        self.hits = 0
        self.misses = 0

    @staticmethod
    def key(payload: Mapping[str, Any]) -> str:
        if any("key" in k.lower() and k != "model" for k in payload):
            raise ValueError("cache payloads must not carry credentials")
        return canonical_key(payload)

    def _path(self, key: str) -> Path:
        return self.folder / "llm" / key[:2] / f"{key}.json"

    def get(self, key: str) -> Any | None:
        try:
            value = json.loads(self._path(key).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            self.misses += 1
            return None
        self.hits += 1
        return value

    def put(self, key: str, value: Any) -> None:
        try:
            _atomic_write(self._path(key), json.dumps(value, ensure_ascii=False).encode("utf-8"))
        except OSError:  # a cache that cannot be written is only a slower cache
            pass


def cached_array(name: str, key: Mapping[str, Any], compute: Any,
                 folder: str | os.PathLike[str] | None = None) -> np.ndarray:
    """``compute()`` once per ``key``; later calls load the ``.npy`` from the cache folder."""
    path = Path(folder) if folder is not None else default_cache_dir()
    path = path / "arrays" / f"{name}-{canonical_key(key)[:24]}.npy"
    try:
        return np.load(path)
    except (OSError, ValueError):
        pass
    arr = np.asarray(compute())
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".npy")
        with os.fdopen(fd, "wb") as fh:
            np.save(fh, arr)
        os.replace(tmp, path)
    except OSError:
        pass
    return arr
