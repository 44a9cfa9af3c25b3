"""The bimnav exception hierarchy.

Every error bimnav raises on purpose is a :class:`BimnavError`. Errors from the Rust core
arrive as the subclass named after the core's error variant. A wrong dtype or shape stays a
:class:`TypeError` / :class:`ValueError` as well (multiple inheritance), so ``except
ValueError`` keeps working.
"""

from __future__ import annotations


class BimnavError(Exception):
    """Base class of every bimnav error."""


class InvalidParamsError(BimnavError, ValueError):
    """A parameter is outside its allowed range; the message names it and the range."""


class GeometryError(BimnavError, ValueError):
    """A footprint cannot be used (too few points, non-finite, self-intersecting)."""


class ShapeError(BimnavError, ValueError):
    """An array has the wrong shape for the grid."""


class DTypeError(BimnavError, TypeError):
    """An array has the wrong dtype."""


class GridTooLargeError(BimnavError, MemoryError):
    """The grid would need more memory than allowed; refused before allocating."""


class PlanningError(BimnavError):
    """A search could not produce a path."""


class StartOutOfBoundsError(PlanningError, ValueError):
    """The start point is outside the grid."""


class GoalOutOfBoundsError(PlanningError, ValueError):
    """The goal point is outside the grid."""


class StartBlockedError(PlanningError):
    """The start point is on a blocked cell."""


class GoalBlockedError(PlanningError):
    """The goal point is on a blocked cell."""


class NoPathError(PlanningError):
    """The goal cannot be reached through free cells."""


class ExpansionLimitError(PlanningError):
    """The search hit ``max_expansions`` before reaching the goal."""


class CancelledError(PlanningError):
    """The search was cancelled through its cancel flag."""


class BimLoadError(BimnavError):
    """A building model could not be read; the message names the file and the problem."""


class StoreyNotFoundError(BimnavError, KeyError, IndexError):
    """No storey of that name or index; the message lists the valid ones."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class LanguageError(BimnavError):
    """A language backend failed (server error, invalid reply after retries, missing model)."""


__all__ = [name for name in dir() if name.endswith("Error")]
