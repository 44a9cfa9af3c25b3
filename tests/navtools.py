"""Helpers for the navigator, CLI and export tests: a small two-room scene and a table backend."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

PRIORS = {"Wall": 0.2, "Grinder": 0.8, "Chainsaw": 0.9, "Robot": 0.7, "Chair": 0.3}
DANGEROUS = "The environment is incredibly dangerous"
SAFE = "The environment is incredibly safe"
START, GOAL = (0.8, 2.0), (5.2, 2.0)


def box(x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def scene_dict(extra: Sequence[dict[str, Any]] = ()) -> dict[str, Any]:
    """Room A (0..6 x 0..4 m) and room B (6..10 x 0..4 m), a door gap between them."""
    t = 0.2
    objects = [
        {"id": "w_s", "family": "Wall", "footprint": box(-t, -t, 10 + t, 0), "room": None},
        {"id": "w_n", "family": "Wall", "footprint": box(-t, 4, 10 + t, 4 + t), "room": None},
        {"id": "w_w", "family": "Wall", "footprint": box(-t, 0, 0, 4), "room": None},
        {"id": "w_e", "family": "Wall", "footprint": box(10, 0, 10 + t, 4), "room": None},
        {"id": "w_m1", "family": "Wall", "footprint": box(6, 0, 6 + t, 1.5), "room": None},
        {"id": "w_m2", "family": "Wall", "footprint": box(6, 2.5, 6 + t, 4), "room": None},
        {"id": "robot", "family": "Robot", "footprint": box(2.0, 1.7, 2.5, 2.3), "room": "A"},
        {"id": "grinder", "family": "Grinder", "footprint": box(3.6, 1.0, 4.0, 1.6), "room": "A"},
        {"id": "saw", "family": "Chainsaw", "footprint": box(3.6, 2.4, 4.0, 2.9), "room": "A"},
        {"id": "chair", "family": "Chair", "footprint": box(1.2, 3.0, 1.6, 3.4), "room": "A"},
        {"id": "grinder_b", "family": "Grinder", "footprint": box(8.0, 1.6, 8.5, 2.2), "room": "B"},
        *extra,
    ]
    rooms = [{"name": "A", "footprint": box(0, 0, 6, 4)}, {"name": "B", "footprint": box(6.2, 0, 10, 4)}]
    return {"bimnav_scene": 1, "units": "m",
            "storeys": [{"name": "Level 1", "elevation": 0.0, "objects": objects, "rooms": rooms}]}


def write_scene(path: Path, extra: Sequence[dict[str, Any]] = ()) -> Path:
    path.write_text(json.dumps(scene_dict(extra)))
    return path


def TableBackend(priors: Mapping[str, float] | None = None, evidence: Mapping[str, Mapping[str, float]] | None = None,
                 rooms: Mapping[str, Sequence[str]] | None = None, tag: str = "") -> Any:
    """A :class:`bimnav.language.Fixed` backend that counts its calls: priors from a table
    (0.5 if absent); the dangerous prompt gives 0.9 and the safe one 0.1 for every family."""
    from bimnav.language import Fixed

    class Counting(Fixed):
        prior_calls = 0
        evidence_calls = 0

        @property
        def fingerprint(self) -> str:
            return super().fingerprint + tag

        def prior(self, families: Sequence[str], context: str = "") -> dict[str, float]:
            self.prior_calls += 1
            return super().prior(families, context)

        def evidence(self, prompt: str, families: Sequence[str], current: Any = None, rooms: Sequence[str] = ()) -> Any:
            self.evidence_calls += 1
            return super().evidence(prompt, families, current, rooms)

    table = {DANGEROUS: {"*": 0.9}, SAFE: {"*": 0.1}, **(evidence or {})}
    return Counting(dict(PRIORS if priors is None else priors), evidence=table, rooms=rooms)


def navigator(scene: Path, backend: Any = None, **kw: Any) -> Any:
    import bimnav

    kw.setdefault("cache_dir", False)
    kw.setdefault("resolution", 0.05)
    return bimnav.Navigator(str(scene), backend=backend or TableBackend(), **kw)


def in_reach_window(grid: Any, footprint: Sequence[Sequence[float]], reach: float) -> np.ndarray:
    """Cells whose centre lies within ``reach`` of the footprint's bounding box."""
    pts = np.asarray(footprint, dtype=float)
    xs, ys = grid.centers()
    x0, y0 = pts.min(axis=0) - reach
    x1, y1 = pts.max(axis=0) + reach
    return ((ys[:, None] >= y0) & (ys[:, None] <= y1)) & ((xs[None, :] >= x0) & (xs[None, :] <= x1))
