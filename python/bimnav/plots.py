"""Figures: the potential field as a blue-to-red heatmap, obstacles, rooms and paths.

Uses matplotlib's object API on the Agg canvas (no pyplot state, no display needed, safe
from threads). Axes are world x/y in metres; the colorbar is the dimensionless potential
``G`` (the edge cost per metre is ``1 + γ·G``). :func:`save` writes each figure twice: at
the default size (100 dpi) and at 2× (``name@2x.png``, 200 dpi).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Sequence

import numpy as np

CMAP = "RdYlBu_r"  # blue (safe) to red (dangerous), as in the paper's Figure 3
FIELD_LABEL = "potential G (dimensionless; cost per metre = 1 + γ·G)"
PATH_COLORS = ("#1b1b1b", "#1f77b4", "#d62728", "#2ca02c", "#9467bd")
MAX_LABELLED_OBJECTS = 30


def new_figure(grid: Any, panels: int = 1, width: float = 7.0, legend: bool = False) -> tuple[Any, list[Any]]:
    """A Figure with ``panels`` stacked axes sized to the grid's aspect ratio (inches);
    ``legend`` leaves room for a legend under the axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    x0, x1, y0, y1 = grid.extent
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    height = panels * (width * 0.82 * aspect + 0.8) + 0.3 + (1.0 if legend else 0.0)
    height = round(min(max(height, 2.5), 22.0), 2)  # whole pixels at 100 dpi: 2x is exactly double
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(panels, 1, k + 1) for k in range(panels)]
    return fig, axes


def _polygons(footprint: Any) -> list[np.ndarray]:
    if isinstance(footprint, np.ndarray) and footprint.ndim == 2:
        return [footprint]
    return [np.asarray(r, dtype=float) for r in footprint]


def draw_field(ax: Any, grid: Any, field: np.ndarray, vmax: float | None = None, colorbar: bool = True) -> Any:
    """Heatmap of ``field`` on ``ax`` (origin lower-left, world metres), with a colorbar."""
    vmax = float(np.max(field)) if vmax is None else float(vmax)
    im = ax.imshow(field, origin="lower", extent=grid.extent, cmap=CMAP, vmin=0.0, vmax=max(vmax, 1e-9),
                   interpolation="nearest")
    if colorbar:
        ax.figure.colorbar(im, ax=ax, label=FIELD_LABEL, shrink=0.9)
    return im


def draw_scene(ax: Any, footprints: Sequence[Any], families: Sequence[str] | None = None,
               rooms: Sequence[tuple[str, Any]] = ()) -> None:
    """Obstacles (filled grey, labelled by family when there are few) and rooms (dashed)."""
    from matplotlib.patches import Polygon as Patch

    for name, fp in rooms:
        for ring in _polygons(fp):
            ax.add_patch(Patch(ring, closed=True, fill=False, ls="--", lw=0.8, ec="0.35", zorder=2))
        x0, y1 = np.vstack(_polygons(fp))[:, 0].min(), np.vstack(_polygons(fp))[:, 1].max()
        ax.text(x0 + 0.1, y1 - 0.1, name, color="0.25", fontsize=8, style="italic", ha="left", va="top", zorder=2)
    label = families is not None and len(footprints) <= MAX_LABELLED_OBJECTS
    for k, fp in enumerate(footprints):
        rings = _polygons(fp)
        for ring in rings:
            ax.add_patch(Patch(ring, closed=True, fc="0.3", ec="black", lw=0.6, zorder=3))
        if label and families is not None and families[k] != "Wall":
            cx, cy = np.vstack(rings).mean(axis=0)
            ax.text(cx, cy, families[k], color="white", fontsize=7, ha="center", va="center", zorder=4,
                    fontweight="bold")


def draw_paths(ax: Any, paths: Sequence[tuple[str, np.ndarray]], start: Any = None, goal: Any = None,
               colors: Sequence[str] = PATH_COLORS) -> None:
    """Paths as lines (label holds the metrics), start and goal markers, and the legend."""
    for k, (label, pts) in enumerate(paths):
        pts = np.asarray(pts, dtype=float)
        ax.plot(pts[:, 0], pts[:, 1], color=colors[k % len(colors)], lw=2.0,
                ls="--" if k == 0 and len(paths) > 1 else "-", label=label, zorder=5)
    if start is not None:
        ax.plot(*start, marker="o", ms=9, mfc="#2ca02c", mec="black", ls="none", label="start", zorder=6)
    if goal is not None:
        ax.plot(*goal, marker="*", ms=14, mfc="gold", mec="black", ls="none", label="goal", zorder=6)
    if paths or start is not None:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=8, frameon=False)


def finish(ax: Any, grid: Any, title: str | None = None) -> None:
    x0, x1, y0, y1 = grid.extent
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title, fontsize=10)


def path_label(name: str, plan: Any) -> str:
    """Legend text with the metrics: ``name: 3.29 m, MDO 0.40 m``."""
    return f"{name}: {plan.length:.2f} m, MDO {plan.mdo:.2f} m"


def field_figure(grid: Any, fields: Sequence[tuple[str, np.ndarray]], footprints: Sequence[Any],
                 families: Sequence[str] | None = None, rooms: Sequence[tuple[str, Any]] = ()) -> Any:
    """One panel per ``(title, field)``, all on one colour scale (so strengths compare)."""
    fig, axes = new_figure(grid, panels=len(fields))
    vmax = max(float(np.max(f)) for _, f in fields) if fields else 1.0
    for ax, (title, field) in zip(axes, fields):
        draw_field(ax, grid, field, vmax=vmax)
        draw_scene(ax, footprints, families, rooms)
        finish(ax, grid, title)
    return fig


def path_figure(grid: Any, field: np.ndarray | None, paths: Sequence[tuple[str, np.ndarray]], start: Any, goal: Any,
                footprints: Sequence[Any], families: Sequence[str] | None = None,
                rooms: Sequence[tuple[str, Any]] = (), title: str | None = None, vmax: float | None = None,
                colors: Sequence[str] = PATH_COLORS) -> Any:
    """Paths over the field (or over a white map when ``field`` is None)."""
    fig, (ax,) = new_figure(grid, legend=True)
    if field is not None:
        draw_field(ax, grid, field, vmax=vmax)
    draw_scene(ax, footprints, families, rooms)
    draw_paths(ax, paths, start, goal, colors)
    finish(ax, grid, title)
    return fig


def navigator_field_figure(nav: Any, title: str | None = None) -> Any:
    """The navigator's current field, obstacles and rooms in one panel."""
    fams = nav.scene.families_of + list(nav.observed.values())
    return field_figure(nav.grid, [(title or "potential field", nav.field)], nav.footprints, fams, nav.scene.rooms)


def navigator_plan_figure(nav: Any, plans: Sequence[tuple[str, Any]], title: str | None = None) -> Any:
    """Plans (``(name, Plan)``) over the navigator's current field."""
    first = plans[0][1]
    fams = nav.scene.families_of + list(nav.observed.values())
    return path_figure(nav.grid, nav.field, [(path_label(n, p), p.path) for n, p in plans], first.start, first.goal,
                       nav.footprints, fams, nav.scene.rooms, title)


def save(fig: Any, path: str | os.PathLike[str]) -> list[Path]:
    """Save ``fig`` as PNG at 100 dpi and at 200 dpi (``<stem>@2x.png``); returns both paths."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    double = path.with_name(f"{path.stem}@2x{path.suffix}")
    fig.savefig(path, dpi=100)
    fig.savefig(double, dpi=200)
    return [path, double]
