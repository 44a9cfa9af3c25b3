"""Turn raw cross-sections into footprints the Rust core accepts.

The core takes a footprint as a list of *filled* rings: each ring a simple polygon (at least 3
distinct points, non-zero area, no self-intersection or self-touching), the footprint being the
union of the rings. Cross-sections of real meshes are messier: self-intersecting, slivers,
duplicate and collinear points, holes. :func:`footprint_rings` repairs them:

1. ``shapely.make_valid`` when the geometry is invalid;
2. keep the polygonal parts only (lines and points left by make_valid are slivers);
3. **fill holes**: every part keeps its outer ring only. The core treats every ring as filled,
   and for an obstacle the space inside a closed ring (a hollow column, a ring-shaped table) is
   not reachable at robot height anyway. A room with a courtyard therefore becomes its outer
   outline; rare in practice, and the courtyard's walls are still obstacles;
4. merge overlapping parts (union of the filled outlines) and drop parts inside other parts;
5. simplify by ``SIMPLIFY_TOLERANCE`` (0.1 mm) to drop duplicate and collinear points;
6. drop parts below ``MIN_AREA`` (25 mm^2, a 5 mm x 5 mm square);
7. orient every ring counter-clockwise, without a repeated closing point.

A footprint counts as one *repair* when any of steps 1, 2 or 6 changed it, or a simplified ring
had to be re-validated; merely filling holes or dropping collinear points is not counted.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LinearRing, Polygon
from shapely.geometry.base import BaseGeometry

__all__ = ["MIN_AREA", "SIMPLIFY_TOLERANCE", "footprint_rings", "rings_to_geometry", "ring_is_simple"]

MIN_AREA = 2.5e-5
"""Parts smaller than this (m^2) are dropped as slivers."""

SIMPLIFY_TOLERANCE = 1e-4
"""Simplification tolerance (m) that removes duplicate and collinear points."""


def _polygons(geom: BaseGeometry) -> tuple[list[Polygon], bool]:
    """The polygonal parts of ``geom`` and whether anything non-polygonal was dropped."""
    if geom.is_empty:
        return [], False
    if isinstance(geom, Polygon):
        return [geom], False
    if hasattr(geom, "geoms"):
        out: list[Polygon] = []
        dropped = False
        for part in geom.geoms:
            sub, d = _polygons(part)
            out.extend(sub)
            dropped = dropped or d
        return out, dropped
    return [], True  # a point or a line: a degenerate sliver


def _make_valid(geom: BaseGeometry) -> BaseGeometry:
    """``shapely.make_valid``, falling back to snapping to a 1 nm grid when GEOS gives up."""
    try:
        return shapely.make_valid(geom)
    except shapely.errors.GEOSException:
        pass
    try:
        return shapely.make_valid(shapely.set_precision(geom, 1e-9))
    except shapely.errors.GEOSException:
        return Polygon()


def ring_is_simple(xy: np.ndarray) -> bool:
    """Does ``xy`` (N, 2) form a ring the core accepts (>= 3 points, simple, non-zero area)?"""
    if len(xy) < 3 or not np.all(np.isfinite(xy)):
        return False
    ring = LinearRing(xy)
    return bool(ring.is_simple and ring.is_valid and Polygon(ring).area > 0.0)


def _ring_coords(poly: Polygon) -> np.ndarray:
    """CCW exterior coordinates without the repeated closing point, as float64 (N, 2)."""
    ext = shapely.geometry.polygon.orient(Polygon(poly.exterior), sign=1.0).exterior
    return np.ascontiguousarray(np.asarray(ext.coords, dtype=np.float64)[:-1, :2])


def footprint_rings(geom: BaseGeometry | None, min_area: float = MIN_AREA) -> tuple[list[np.ndarray], bool]:
    """Repair a cross-section into filled simple rings.

    :param geom: a shapely geometry in world metres (any type; ``None`` or empty gives ``[]``).
    :param min_area: parts below this area (m^2) are dropped.
    :return: ``(rings, repaired)``: a list of float64 ``(N, 2)`` counter-clockwise rings without
        a closing point, and whether a repair was needed (see the module docs).
    """
    if geom is None or geom.is_empty:
        return [], False
    with np.errstate(divide="ignore", invalid="ignore"):  # GEOS on degenerate input warns via numpy
        return _repair(geom, min_area)


def _repair(geom: BaseGeometry, min_area: float) -> tuple[list[np.ndarray], bool]:
    repaired = False
    if not geom.is_valid:
        # Part by part: GEOS refuses to make a collection valid when its parts would mix dimensions.
        parts = shapely.get_parts(geom) if geom.geom_type == "GeometryCollection" else [geom]
        geom = shapely.GeometryCollection([_make_valid(p) for p in parts])
        repaired = True
    polys, dropped = _polygons(geom)
    repaired = repaired or dropped
    if not polys:
        return [], repaired
    outlines = [Polygon(p.exterior) for p in polys if p.exterior is not None and not p.is_empty]
    outlines = [p if p.is_valid else _make_valid(p) for p in outlines]
    merged, _ = _polygons(shapely.union_all(outlines)) if len(outlines) > 1 else (outlines, False)
    merged = [Polygon(p.exterior) for p in merged]
    merged.sort(key=lambda p: -p.area)
    kept: list[Polygon] = []
    for poly in merged:
        if any(big.contains(poly) for big in kept):
            continue  # an island inside a filled hole
        kept.append(poly)
    rings: list[np.ndarray] = []
    for poly in kept:
        simple = poly.simplify(SIMPLIFY_TOLERANCE, preserve_topology=True)
        if not isinstance(simple, Polygon) or simple.is_empty or not simple.is_valid:
            simple = poly
        if simple.area < min_area:
            repaired = True
            continue
        xy = _ring_coords(simple)
        if not ring_is_simple(xy):
            repaired = True
            fixed, _ = _polygons(_make_valid(simple).buffer(0))
            for part in fixed:
                if part.area >= min_area:
                    cand = _ring_coords(part)
                    if ring_is_simple(cand):
                        rings.append(cand)
            continue
        rings.append(xy)
    return rings, repaired


def rings_to_geometry(rings: list[np.ndarray]) -> BaseGeometry:
    """The union of filled rings as one shapely geometry (empty for no rings)."""
    if not rings:
        return Polygon()
    polys = [Polygon(r) for r in rings]
    return polys[0] if len(polys) == 1 else shapely.union_all(polys)
