"""Exports that robots use: ROS map_server / Nav2 maps and costmaps, and paths.

**Frame.** Everything is in the storey's world frame, metres: x/y exactly as in the model
(IFC project coordinates after unit scaling). Call it ``map`` in ROS. A map's ``origin`` is
the world pose of the lower-left pixel (the grid's lower-left corner), yaw 0.

**Occupancy map** (``map.yaml`` + ``map.pgm``, map_server ``mode: trinary``): a cell is
occupied (pixel 0, black) when its centre lies within half a cell of an obstacle footprint,
so walls thinner than a cell stay closed; every other cell is free (254, white). The robot
is *not* inflated here: Nav2's inflation layer does that from its own footprint.

**Costmap** (``costmap.yaml`` + ``costmap.pgm``, ``mode: raw``): pixel values are Nav2
costmap_2d costs. 254 (LETHAL) on the obstacle cells above; 253 (INSCRIBED) on cells whose
centre is within ``robot_radius`` of an obstacle; every other cell gets the potential
field scaled linearly below that::

    cost = round(252 · min(G / G_ref, 1))        0 = free, 252 = G >= G_ref

``G_ref`` defaults to the largest field value on a free cell, so the full 0-252 range is
used; pass ``field_ref`` to compare costmaps from different prompts on one scale. The
YAML records ``G_ref`` in a comment. Use this image with ``mode: raw`` (values pass
through); for Nav2's static layer, use the occupancy map.

PGM images are binary P5, 8-bit, row 0 at the top (largest y), as map_server expects.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

FRAME = {
    "id": "map",
    "units": "m",
    "description": "storey world frame: x/y in metres as in the building model (after unit scaling); "
                   "same frame as the exported Nav2 map, whose origin is the grid's lower-left corner",
}

LETHAL = 254
INSCRIBED = 253
MAX_FIELD_COST = 252


def write_pgm(path: str | os.PathLike[str], image: np.ndarray) -> None:
    """Write an 8-bit binary PGM (P5); ``image[0]`` is the top row."""
    img = np.ascontiguousarray(image, dtype=np.uint8)
    h, w = img.shape
    with open(path, "wb") as fh:
        fh.write(f"P5\n{w} {h}\n255\n".encode("ascii"))
        fh.write(img.tobytes())


def _to_image(grid_array: np.ndarray) -> np.ndarray:
    """Grid rows run with y upwards; image rows run downwards."""
    return np.flipud(grid_array)


def _yaml(image: str, grid: Any, mode: str, comments: list[str]) -> str:
    x0, y0 = grid.origin
    lines = [f"# {c}" for c in comments] + [
        f"image: {image}",
        f"mode: {mode}",
        f"resolution: {float(grid.resolution)!r}",
        f"origin: [{float(x0)!r}, {float(y0)!r}, 0.0]",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.25",
    ]
    return "\n".join(lines) + "\n"


def write_occupancy_map(stem: str | os.PathLike[str], grid: Any, occupied: np.ndarray) -> tuple[Path, Path]:
    """``stem.yaml`` + ``stem.pgm``: occupied cells 0, free cells 254 (map_server trinary)."""
    stem = Path(stem)
    occ = np.asarray(occupied, dtype=bool)
    write_pgm(stem.with_suffix(".pgm"), _to_image(np.where(occ, 0, 254)))
    text = _yaml(stem.with_suffix(".pgm").name, grid, "trinary",
                 ["bimnav occupancy map; frame: map (storey world frame, metres)",
                  "occupied (0) = cell centre within half a cell of an obstacle; free = 254"])
    stem.with_suffix(".yaml").write_text(text)
    return stem.with_suffix(".yaml"), stem.with_suffix(".pgm")


def costmap_values(field: np.ndarray, lethal: np.ndarray, inscribed: np.ndarray,
                   field_ref: float | None = None) -> tuple[np.ndarray, float]:
    """Nav2 costs (uint8, grid orientation) and the ``G_ref`` used (see the module doc)."""
    field = np.asarray(field, dtype=float)
    lethal = np.asarray(lethal, dtype=bool)
    inscribed = np.asarray(inscribed, dtype=bool) & ~lethal
    free = ~(lethal | inscribed)
    if field_ref is None:
        field_ref = float(field[free].max()) if free.any() else 0.0
    scaled = np.zeros(field.shape) if field_ref <= 0 else np.minimum(field / field_ref, 1.0) * MAX_FIELD_COST
    cost = np.rint(scaled).astype(np.uint8)
    cost[inscribed] = INSCRIBED
    cost[lethal] = LETHAL
    return cost, float(field_ref)


def write_costmap(stem: str | os.PathLike[str], grid: Any, field: np.ndarray, lethal: np.ndarray,
                  inscribed: np.ndarray, field_ref: float | None = None) -> tuple[Path, Path, float]:
    """``stem.yaml`` + ``stem.pgm`` (raw Nav2 costs); returns them and ``G_ref``."""
    stem = Path(stem)
    cost, ref = costmap_values(field, lethal, inscribed, field_ref)
    write_pgm(stem.with_suffix(".pgm"), _to_image(cost))
    text = _yaml(stem.with_suffix(".pgm").name, grid, "raw",
                 ["bimnav costmap; pixel = Nav2 costmap_2d cost; frame: map (storey world frame, metres)",
                  "254 lethal (obstacle), 253 inscribed (within robot_radius), 0-252 = round(252*min(G/G_ref,1))",
                  f"G_ref: {ref!r}"])
    stem.with_suffix(".yaml").write_text(text)
    return stem.with_suffix(".yaml"), stem.with_suffix(".pgm"), ref


def export_nav2(nav: Any, out_dir: str | os.PathLike[str], plan: Any = None,
                field_ref: float | None = None) -> dict[str, Any]:
    """Write a navigator's current state for ROS: ``map.yaml/.pgm`` (occupancy),
    ``costmap.yaml/.pgm`` (field as Nav2 costs) and, given a plan, ``path.json/.csv``.
    Returns ``{name: path}`` plus ``"field_ref"``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    grid = nav.grid
    footprints = nav.footprints
    if footprints:
        lethal = np.asarray(grid.occupancy(footprints, robot_radius=grid.resolution / 2), dtype=bool)
    else:
        lethal = np.zeros(grid.shape, dtype=bool)
    files: dict[str, Any] = {}
    files["map_yaml"], files["map_pgm"] = write_occupancy_map(out / "map", grid, lethal)
    files["costmap_yaml"], files["costmap_pgm"], files["field_ref"] = write_costmap(
        out / "costmap", grid, nav.field, lethal, nav.blocked, field_ref)
    if plan is not None:
        write_path_json(plan, out / "path.json")
        write_path_csv(plan, out / "path.csv")
        files["path_json"], files["path_csv"] = out / "path.json", out / "path.csv"
    return files


def path_document(plan: Any) -> dict[str, Any]:
    """A plan as a JSON-ready dict: frame, metrics, coefficients and points (metres)."""
    return {
        "frame": FRAME,
        "planner": plan.planner,
        "start": list(plan.start),
        "goal": list(plan.goal),
        "length": plan.length,
        "mdo": plan.mdo,
        "mean_clearance": plan.mean_clearance,
        "cost": plan.cost,
        "field_integral": plan.field_integral,
        "coefficients": plan.coefficients,
        "prompts": [{"prompt": r.prompt, "source": r.source, "authority": r.authority,
                     "reliability": r.reliability} for r in plan.prompts],
        "points": np.asarray(plan.path, dtype=float).tolist(),
    }


def write_path_json(plan: Any, path: str | os.PathLike[str] | None = None) -> str:
    """The plan as JSON text (see :func:`path_document`); also written to ``path`` if given."""
    text = json.dumps(path_document(plan), indent=1)
    if path is not None:
        Path(path).write_text(text + "\n")
    return text


def write_path_csv(plan: Any, path: str | os.PathLike[str] | None = None) -> str:
    """``x,y`` rows in metres, after ``#`` lines stating the frame and the metrics."""
    buf = io.StringIO()
    buf.write(f"# bimnav path; frame: {FRAME['id']} ({FRAME['description']})\n")
    buf.write(f"# units: m; planner: {plan.planner}; length: {plan.length:.4f}; mdo: {plan.mdo:.4f}\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["x", "y"])
    for x, y in np.asarray(plan.path, dtype=float):
        writer.writerow([f"{x:.4f}", f"{y:.4f}"])
    text = buf.getvalue()
    if path is not None:
        Path(path).write_text(text)
    return text
