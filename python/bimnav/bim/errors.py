"""Warnings and error helpers shared by the BIM readers.

Every reader reports a bad file as :class:`bimnav.BimLoadError` whose message starts with the
file name and says what is wrong and, where possible, what to do about it. Problems that do not
stop the load (a storey with nothing at slicing height, an element whose geometry failed, a
guessed unit) are reported with :func:`warnings.warn` as a :class:`BimWarning`.
"""

from __future__ import annotations

import os
import warnings

from .._errors import BimLoadError

__all__ = ["BimWarning", "BimLoadError", "load_error", "warn"]


class BimWarning(UserWarning):
    """A building model loaded, but something in it was dropped, guessed or repaired."""


def _label(path: str | os.PathLike[str]) -> str:
    return os.path.basename(os.fspath(path)) or os.fspath(path)


def load_error(path: str | os.PathLike[str], what: str) -> BimLoadError:
    """A :class:`BimLoadError` reading ``"<file>: <what>"`` (the caller raises it)."""
    return BimLoadError(f"{_label(path)}: {what}")


def warn(path: str | os.PathLike[str], what: str) -> None:
    """Emit a :class:`BimWarning` reading ``"<file>: <what>"``, attributed to the caller of load()."""
    warnings.warn(f"{_label(path)}: {what}", BimWarning, stacklevel=4)
