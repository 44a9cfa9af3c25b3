"""The result of :meth:`bimnav.Navigator.plan`, and the record of one prompt.

Frames and units: ``Plan.path`` holds world x/y in metres, in the storey's frame (the
model's own coordinates after unit scaling: the same frame as a Nav2 map exported from the
same navigator, whose ``origin`` is the grid's lower-left corner). ``Plan.cells`` holds
grid ``[row, col] = [y, x]`` indices.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

RoomKey = tuple[str, "str | None"]


@dataclass(frozen=True)
class PromptRecord:
    """One ``tell``: who said what, the evidence it gave, and which coefficients it moved.

    ``changes`` maps ``(family, room)`` (room ``None`` for the family-wide coefficient) to
    ``(before, after)`` coefficients in [0, 1].
    """

    prompt: str
    source: str | None
    authority: int
    reliability: float
    evidence: dict[str, float]
    rooms: tuple[str, ...]
    confidence: float | None
    changes: dict[RoomKey, tuple[float, float]]


@dataclass(frozen=True)
class PlanSummary:
    """The headline numbers of an earlier plan, kept to explain what changed."""

    planner: str
    length: float
    mdo: float
    n_prompts: int


@dataclass(frozen=True)
class Plan:
    """A planned path and what it was planned with.

    ``path`` (N, 2) world metres; ``length`` metres along the path; ``mdo`` the exact
    minimum distance from the path polyline to any obstacle (static or observed), metres;
    ``cost`` the search cost ``Σ s·(1 + γ·G)`` (metres for ``astar``); ``field_integral``
    ``Σ s·G`` along the path (metres × field units), comparable between plans;
    ``mean_clearance`` the mean distance of the vertices to the nearest obstacle, metres;
    ``coefficients`` the posterior danger per family, in [0, 1]; ``room_coefficients`` the
    coefficient used per ``(family, room)`` pair present in the model.
    """

    path: np.ndarray
    cells: np.ndarray
    start: tuple[float, float]
    goal: tuple[float, float]
    planner: str
    length: float
    mdo: float
    cost: float
    field_integral: float
    expansions: tuple[int, ...]
    coefficients: dict[str, float]
    room_coefficients: dict[RoomKey, float]
    priors: dict[str, float]
    prompts: tuple[PromptRecord, ...]
    params: dict[str, Any]
    seconds: float
    previous: PlanSummary | None = field(default=None, compare=False)
    obstacles: Any = field(default=None, compare=False, repr=False)  # footprints the MDO was measured to

    @cached_property
    def mean_clearance(self) -> float:
        """Mean distance from the path's vertices to the nearest obstacle, metres (computed
        on first use: it is a distance per vertex and object)."""
        from .grid import vertex_clearances

        if self.obstacles is None or len(self.obstacles) == 0:
            return float("inf")
        return float(np.mean(vertex_clearances(self.path, self.obstacles)))

    @property
    def points(self) -> np.ndarray:
        """Alias of :attr:`path`: (N, 2) world metres."""
        return self.path

    def summary(self) -> PlanSummary:
        return PlanSummary(self.planner, self.length, self.mdo, len(self.prompts))

    def explain(self) -> str:
        """Plain text: the plan's numbers, which prompts changed which coefficients (and by
        how much), and how the path changed against the previous plan between the same
        start and goal."""
        sx, sy = self.start
        gx, gy = self.goal
        lines = [
            f"Plan ({self.planner}) from ({sx:.2f}, {sy:.2f}) to ({gx:.2f}, {gy:.2f}) m: "
            f"length {self.length:.3f} m, MDO {self.mdo:.3f} m, field integral {self.field_integral:.3f}."
        ]
        if not self.prompts:
            lines.append("No prompts: coefficients are the backend's priors.")
        for n, rec in enumerate(self.prompts, 1):
            who = rec.source or "anonymous"
            lines.append(f'Prompt {n}: "{rec.prompt}" from {who} (authority {rec.authority}, reliability {rec.reliability:g})')
            if rec.rooms:
                lines.append(f"  targets room(s): {', '.join(rec.rooms)}")
            moved = [(k, b, a) for k, (b, a) in rec.changes.items() if abs(a - b) >= 5e-4
                     and (k[1] is None or rec.changes.get((k[0], None)) != (b, a))]  # room rows only where they differ
            if not moved:
                lines.append("  changed no coefficient (neutral, unreliable, or relaxing without authority)")
            for (fam, room), before, after in sorted(moved, key=lambda t: (t[0][0], t[0][1] or "")):
                where = f" in {room}" if room else ""
                lines.append(f"  {fam}{where}: {before:.2f} -> {after:.2f} ({after - before:+.2f})")
        drift = [(f, self.priors[f], c) for f, c in self.coefficients.items() if f in self.priors]
        if self.prompts and drift:
            lines.append("Coefficients, prior -> now: " + ", ".join(f"{f} {p:.2f}->{c:.2f}" for f, p, c in drift))
        prev = self.previous
        if prev is None:
            lines.append("First plan between these points: nothing to compare against.")
        else:
            dl = (self.length / prev.length - 1.0) * 100 if prev.length > 0 else 0.0
            dm = (self.mdo / prev.mdo - 1.0) * 100 if prev.mdo > 0 else 0.0
            lines.append(
                f"Against the previous plan ({prev.planner}, {prev.n_prompts} prompt(s)): length "
                f"{prev.length:.3f} -> {self.length:.3f} m ({dl:+.1f}%), MDO {prev.mdo:.3f} -> {self.mdo:.3f} m ({dm:+.1f}%)."
            )
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready metrics and path (world metres, frame stated)."""
        from .export import path_document

        return path_document(self)

    def to_json(self, path: Any = None) -> str:
        """The plan as JSON text (see :func:`bimnav.export.write_path_json`); written to
        ``path`` when given."""
        from .export import write_path_json

        return write_path_json(self, path)

    def to_csv(self, path: Any = None) -> str:
        """The path as CSV ``x,y`` rows in world metres after ``#`` header lines that state
        the frame (see :func:`bimnav.export.write_path_csv`); written to ``path`` when given."""
        from .export import write_path_csv

        return write_path_csv(self, path)
