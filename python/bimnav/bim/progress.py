"""Progress bars for slow loads (tqdm, on stderr)."""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["PROGRESS_MIN_ELEMENTS", "progress_bar"]

PROGRESS_MIN_ELEMENTS = 300
"""Models with more elements than this get a progress bar when ``progress`` is None."""


def progress_bar(total: int, progress: bool | None, desc: str) -> Any:
    """A tqdm bar over ``total`` elements.

    ``progress=True`` always shows it, ``False`` never; ``None`` shows it when there are more
    than :data:`PROGRESS_MIN_ELEMENTS` elements and stderr is a terminal.
    """
    from tqdm import tqdm

    if progress is None:
        show = total > PROGRESS_MIN_ELEMENTS and bool(getattr(sys.stderr, "isatty", lambda: False)())
    else:
        show = bool(progress)
    return tqdm(total=total, desc=desc, unit="el", file=sys.stderr, disable=not show, leave=False)
