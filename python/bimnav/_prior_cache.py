"""On-disk cache of family priors, keyed by the model file's content and the backend.

A prior is one LLM question per model; asking it again for the same file and the same
backend gives (at best) the same answer, so the navigator keeps it under
``<cache dir>/priors/<key>.json``. The key is the SHA-256 of: the model file's bytes, the
backend's fingerprint, the sorted family list and the context string.

The cache dir is bimnav's (``$BIMNAV_CACHE_DIR``, else ``$XDG_CACHE_HOME/bimnav``, else
``~/.cache/bimnav``; see :func:`bimnav.language.cache.default_cache_dir`).
``cache_dir=False`` turns the cache off.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from .language.cache import default_cache_dir


def backend_fingerprint(backend: Any) -> str | None:
    """What identifies a backend's answers: its ``fingerprint`` if it has one, else the
    class and model name. ``None`` means "do not cache" (a table-driven backend is cheap
    and its table is not part of a stable identity)."""
    fp = getattr(backend, "fingerprint", None)
    if callable(fp):
        fp = fp()
    if fp:
        return str(fp)
    cls = type(backend)
    if cls.__name__ == "Fixed":
        return None
    model = getattr(backend, "model", None) or getattr(backend, "model_name", None)
    return f"{cls.__module__}.{cls.__qualname__}:{model}"


class PriorCache:
    """Get-or-compute of priors for one model file; a no-op without a file or a dir."""

    def __init__(self, cache_dir: str | os.PathLike[str] | bool | None, model_digest: str | None) -> None:
        if cache_dir is False or model_digest is None:
            self.dir: Path | None = None
        else:
            self.dir = (default_cache_dir() if cache_dir in (None, True) else Path(cache_dir)) / "priors"  # type: ignore[arg-type]
        self.model_digest = model_digest

    def _path(self, backend: Any, families: list[str], context: str) -> Path | None:
        fp = backend_fingerprint(backend)
        if self.dir is None or fp is None:
            return None
        key = json.dumps([self.model_digest, fp, sorted(families), context], sort_keys=True)
        return self.dir / (hashlib.sha256(key.encode()).hexdigest()[:32] + ".json")

    def get(self, backend: Any, families: list[str], context: str) -> dict[str, float]:
        """Priors for ``families``, from the cache when present, else from ``backend.prior``."""
        path = self._path(backend, families, context)
        if path is not None and path.is_file():
            try:
                cached = json.loads(path.read_text())
                if set(cached) == set(families):
                    return {f: float(cached[f]) for f in families}
            except (OSError, ValueError):
                pass  # a damaged entry is recomputed and overwritten
        priors = {f: float(v) for f, v in backend.prior(list(families), context=context).items()}
        if path is not None:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_suffix(f".{os.getpid()}.tmp")
                tmp.write_text(json.dumps(priors, sort_keys=True))
                tmp.replace(path)
            except OSError:
                pass  # a read-only cache dir costs a recomputation, not a failure
        return priors
