"""Slice triangle meshes into 2D footprints at robot height.

All coordinates are world metres, z up. Two methods (:class:`SliceParams`):

``plane`` (the paper's definition)
    The cross-section of the element with the horizontal plane ``z = floor + height``. Each
    triangle crossing the plane gives one segment, oriented from the triangle's normal so that
    the solid lies on its left. The segments are noded (``shapely.union_all``) and polygonised;
    a face of that arrangement is solid if its winding number is non-zero *or* its crossing
    number is odd, which gives the union of overlapping solids, keeps holes, and survives
    meshes with flipped triangles. Open surfaces (a glass pane modelled as one sheet) give
    segments that close no face; they become strips ``2 * OPEN_HALF_WIDTH`` = 1 cm wide.
    A vertex exactly on the plane counts as above it (symbolic perturbation), so a plane
    through a mesh vertex or edge still gives closed loops.

``band`` (what a real robot needs)
    The plan projection of the part of the element inside ``floor + z0 <= z <= floor + z1``:
    every triangle is clipped to the band and projected onto the floor, and the projections are
    united together with the plane sections at both band ends. For a closed mesh this is
    *exactly* the projection of the solid clipped to the band (the clipped solid's boundary is
    the clipped triangles plus the two end caps), so nothing inside the band can be missed: a
    2 mm table top at 0.75 m contributes its top face. No sampling in z is involved.

The room outline of an IfcSpace is the full plan projection of its mesh (:func:`projection`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from .._errors import InvalidParamsError

__all__ = ["SliceParams", "section", "band_projection", "projection", "slice_mesh", "OPEN_HALF_WIDTH"]

OPEN_HALF_WIDTH = 0.005
"""Half width (m) of the strip that stands for an open surface crossing the slicing plane."""

_EMPTY = Polygon()


@dataclass(frozen=True)
class SliceParams:
    """How storeys are sliced. Heights are metres above the storey's floor.

    :param method: ``"plane"`` (cross-section at ``height``) or ``"band"`` (projection of
        everything between ``band[0]`` and ``band[1]``).
    :param height: plane height above the floor, m (> 0). Default 0.3, as in the paper.
    :param band: ``(z0, z1)`` above the floor, m, ``0 <= z0 < z1``. Default (0.05, 1.0): from
        just above floor finishes to the top of a 1 m robot.
    :param floor: ``"elevation"`` (the storey's elevation) or ``"slab"`` (the top of the
        storey's largest floor slab; falls back to the elevation with a warning).
    """

    method: str = "plane"
    height: float = 0.3
    band: tuple[float, float] = (0.05, 1.0)
    floor: str = "elevation"

    def __post_init__(self) -> None:
        if self.method not in ("plane", "band"):
            raise InvalidParamsError(f"slicing must be 'plane' or 'band', got {self.method!r}")
        if not (np.isfinite(self.height) and self.height > 0):
            raise InvalidParamsError(f"height must be a positive number of metres, got {self.height!r}")
        try:
            z0, z1 = (float(v) for v in self.band)
        except (TypeError, ValueError):
            raise InvalidParamsError(f"band must be a pair (z0, z1) of metres, got {self.band!r}") from None
        if not (np.isfinite(z0) and np.isfinite(z1) and 0.0 <= z0 < z1):
            raise InvalidParamsError(f"band must satisfy 0 <= z0 < z1 (metres), got {self.band!r}")
        object.__setattr__(self, "band", (z0, z1))
        object.__setattr__(self, "height", float(self.height))
        if self.floor not in ("elevation", "slab"):
            raise InvalidParamsError(f"floor must be 'elevation' or 'slab', got {self.floor!r}")

    def key(self) -> dict:
        """The parameters as a plain dict (cache keys, scene JSON metadata)."""
        d = asdict(self)
        d["band"] = list(self.band)
        return d


_COPLANAR_EPS = 1e-9


def _segments(vertices: np.ndarray, faces: np.ndarray, z: float) -> np.ndarray:
    """Oriented segments (S, 2, 2) where the triangles cross the plane ``z``; solid on the left."""
    tri = vertices[faces]  # (F, 3, 3)
    above = tri[:, :, 2] >= z
    count = above.sum(axis=1)
    crossing = (count == 1) | (count == 2)
    if not np.any(crossing):
        return np.empty((0, 2, 2))
    tri, above = tri[crossing], above[crossing]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    pts = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        cut = above[:, a] != above[:, b]
        pa, pb = tri[:, a], tri[:, b]
        # Interpolate from the lower endpoint so that a shared edge gives bit-identical points.
        swap = pa[:, 2] > pb[:, 2]
        lo = np.where(swap[:, None], pb, pa)
        hi = np.where(swap[:, None], pa, pb)
        dz = hi[:, 2] - lo[:, 2]
        t = np.divide(z - lo[:, 2], dz, out=np.zeros_like(dz), where=dz != 0)
        p = lo[:, :2] + t[:, None] * (hi[:, :2] - lo[:, :2])
        pts.append(np.where(cut[:, None], p, np.nan))
    stacked = np.stack(pts, axis=1)  # (S, 3, 2), exactly two rows are not NaN
    valid = ~np.isnan(stacked[:, :, 0])
    order = np.argsort(~valid, axis=1, kind="stable")[:, :2]
    seg = np.take_along_axis(stacked, order[:, :, None], axis=1)
    direction = seg[:, 1] - seg[:, 0]
    want = np.stack([-normal[:, 1], normal[:, 0]], axis=1)  # solid to the left
    flip = (direction * want).sum(axis=1) < 0
    seg[flip] = seg[flip][:, ::-1]
    keep = np.linalg.norm(direction, axis=1) > 1e-12
    return seg[keep]


def _inside(points: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Winding number != 0 or crossing number odd, for each point against oriented segments."""
    a, b = seg[None, :, 0], seg[None, :, 1]  # (1, S, 2)
    p = points[:, None, :]  # (P, 1, 2)
    left = (b[..., 0] - a[..., 0]) * (p[..., 1] - a[..., 1]) - (p[..., 0] - a[..., 0]) * (b[..., 1] - a[..., 1])
    up = (a[..., 1] <= p[..., 1]) & (b[..., 1] > p[..., 1])
    down = (b[..., 1] <= p[..., 1]) & (a[..., 1] > p[..., 1])
    winding = (up & (left > 0)).sum(axis=1) - (down & (left < 0)).sum(axis=1)
    crossings = ((up & (left > 0)) | (down & (left < 0))).sum(axis=1)
    return (winding != 0) | (crossings % 2 == 1)


def section(vertices: np.ndarray, faces: np.ndarray, z: float) -> BaseGeometry:
    """Cross-section of a triangle mesh with the plane ``z`` (world metres), as shapely geometry."""
    vertices = np.asarray(vertices, dtype=np.float64)
    # A plane within float noise of vertices (but not through them) cuts the faces lying
    # there into zero-width slivers. Move it onto them: a vertex on the plane counts as above,
    # so an element spans (bottom, top] in height, decided to 1 nanometre.
    if len(vertices):
        near = np.abs(vertices[:, 2] - z) <= _COPLANAR_EPS
        if np.any(near):
            z = float(vertices[near, 2].min())
    seg = _segments(vertices, np.asarray(faces, dtype=np.int64), z)
    if len(seg) == 0:
        return _EMPTY
    noded = shapely.union_all(shapely.linestrings(seg))
    polys, cuts, dangles, invalid = shapely.polygonize_full([noded])
    faces_ = [g for g in shapely.get_parts(polys) if g.area > 0]
    solid: list[BaseGeometry] = []
    if faces_:
        reps = np.array([g.point_on_surface().coords[0] for g in faces_])
        mask = _inside(reps, seg)
        solid = [g for g, m in zip(faces_, mask) if m]
    loose = [g for g in (cuts, dangles, invalid) if not g.is_empty]
    if loose:  # open surfaces: thin strips
        solid.append(shapely.union_all(loose).buffer(OPEN_HALF_WIDTH, cap_style="flat"))
    if not solid:
        return _EMPTY
    return shapely.union_all(solid)


def _project(vertices: np.ndarray, faces: np.ndarray) -> BaseGeometry:
    """Union of the plan projections of the triangles (degenerate ones skipped)."""
    if len(faces) == 0:
        return _EMPTY
    tri = vertices[faces][:, :, :2]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    tri = tri[np.abs(area2) > 1e-12]
    if len(tri) == 0:
        return _EMPTY
    return shapely.union_all(shapely.polygons(tri))


def projection(vertices: np.ndarray, faces: np.ndarray) -> BaseGeometry:
    """Full plan projection of a mesh (used for IfcSpace room outlines)."""
    return _project(np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64))


def band_projection(vertices: np.ndarray, faces: np.ndarray, z0: float, z1: float) -> BaseGeometry:
    """Plan projection of the part of the mesh with ``z0 <= z <= z1`` (see the module docs)."""
    import trimesh  # only the band method needs it; scene JSON loads without

    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if len(f) == 0 or v[:, 2].max() < z0 or v[:, 2].min() > z1:
        return _EMPTY
    parts = [section(v, f, z0), section(v, f, z1)]
    mesh = trimesh.Trimesh(vertices=v, faces=f, process=False, validate=False)
    if v[:, 2].min() < z0:
        mesh = trimesh.intersections.slice_mesh_plane(mesh, plane_normal=[0, 0, 1], plane_origin=[0, 0, z0], cap=False)
    if len(mesh.faces) and mesh.vertices[:, 2].max() > z1:
        mesh = trimesh.intersections.slice_mesh_plane(mesh, plane_normal=[0, 0, -1], plane_origin=[0, 0, z1], cap=False)
    if len(mesh.faces):
        parts.append(_project(np.asarray(mesh.vertices), np.asarray(mesh.faces)))
    parts = [p for p in parts if not p.is_empty]
    return shapely.union_all(parts) if parts else _EMPTY


def slice_mesh(vertices: np.ndarray, faces: np.ndarray, floor_z: float, params: SliceParams) -> BaseGeometry:
    """Footprint geometry of one element mesh for a storey whose floor is at ``floor_z`` (m)."""
    if params.method == "plane":
        return section(vertices, faces, floor_z + params.height)
    z0, z1 = params.band
    return band_projection(vertices, faces, floor_z + z0, floor_z + z1)
