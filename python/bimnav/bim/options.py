"""Load options shared by every reader, validated once, and the units they understand."""

from __future__ import annotations

from dataclasses import dataclass, field

from .._errors import InvalidParamsError
from .slicing import SliceParams

__all__ = ["LoadOptions", "UNIT_SCALES", "unit_scale"]

UNIT_SCALES = {
    "m": 1.0,
    "metre": 1.0,
    "meter": 1.0,
    "dm": 0.1,
    "cm": 0.01,
    "mm": 0.001,
    "ft": 0.3048,
    "foot": 0.3048,
    "feet": 0.3048,
    "in": 0.0254,
    "inch": 0.0254,
}
"""Metres per unit for the ``units`` names accepted by :func:`bimnav.load` and scene JSON."""


def unit_scale(units: str, what: str = "units") -> float:
    """Metres per unit of ``units`` ("m", "mm", "cm", "ft", "in", ...)."""
    try:
        return UNIT_SCALES[str(units).strip().lower()]
    except KeyError:
        raise InvalidParamsError(f"{what} must be one of {sorted(set(UNIT_SCALES))}, got {units!r}") from None


@dataclass(frozen=True)
class LoadOptions:
    """Everything that changes the sliced result (and therefore the cache key).

    :param slicing: how storeys are cut (:class:`SliceParams`).
    :param doors: ``"open"``: doors are passable and not obstacles (default); ``"closed"``: doors
        are obstacles.
    :param up: mesh up axis: None (auto-detect), ``"y"`` or ``"z"``.
    :param units: mesh / scene JSON length unit (None: the file's own, else metres).
    :param storey: only load this storey (name or index), to save triangulation time.
    """

    slicing: SliceParams = field(default_factory=SliceParams)
    doors: str = "open"
    up: str | None = None
    units: str | None = None
    storey: str | int | None = None

    def __post_init__(self) -> None:
        if self.doors not in ("open", "closed"):
            raise InvalidParamsError(f"doors must be 'open' or 'closed', got {self.doors!r}")
        if self.up is not None and str(self.up).lower() not in ("y", "z"):
            raise InvalidParamsError(f"up must be None (auto), 'y' or 'z', got {self.up!r}")
        if self.up is not None:
            object.__setattr__(self, "up", str(self.up).lower())
        if self.units is not None:
            unit_scale(self.units)
        if self.storey is not None and not isinstance(self.storey, (str, int)):
            raise InvalidParamsError(f"storey must be a name or an index, got {self.storey!r}")

    def key(self) -> dict:
        """The options as a plain JSON-able dict."""
        return {
            **self.slicing.key(),
            "doors": self.doors,
            "up": self.up,
            "units": self.units,
            "storey": self.storey,
        }
