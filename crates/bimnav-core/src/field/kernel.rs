//! Fast exact distances from cell centres to one footprint, a grid row at a time.
//!
//! [`Prepared`] is a footprint laid out for tight loops: an axis-aligned rectangle becomes
//! a closed-form box distance, a rotated rectangle the same box distance in its own frame,
//! any other ring a flat list of edges walked once per point for both the crossing-number
//! inside test and the point-to-segment distance. The result is the same exact distance to
//! the filled polygon as [`Footprint::distance`](crate::geometry::Footprint::distance)
//! (parry), up to rounding: the inside test performs parry's `point_in_poly2d` operations
//! in the same order, and the squared distance to an edge interior is `cross² / |edge|²`,
//! so a centre lying exactly on an axis-aligned edge gets exactly 0, as the contract asks.
//! Rotated rectangles agree with parry to < 2e-13 m (see [`RotRect::fit`]) and give exactly
//! 0 inside and on the boundary; a strict cut `D < d_max` may therefore differ from parry's
//! only for cells within that much of `d_max`.
//!
//! Which cells to visit: [`Prepared::window`] and [`Prepared::row_span`] give supersets
//! (the bounding box grown by the cut-off, rows cut to the disc-rounded box), slightly
//! padded against rounding; callers then decide each cell with the exact distance.

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::Grid;

/// Inclusive cell window `(i0, i1, j0, j1)`, as returned by [`Grid::window`].
pub(crate) type Window = (usize, usize, usize, usize);

/// Relative (and absolute, metres) slack added to cut-offs when choosing cells to visit.
const SLACK: f64 = 1e-9;
/// Slack in cells when rounding a world interval to column indices.
const EPS_CELLS: f64 = 1e-6;

/// One polygon edge from `a` to `b`, with `d = b - a` and `1/|d|²` precomputed.
#[derive(Debug, Clone, Copy)]
struct Edge {
    ax: f64,
    ay: f64,
    bx: f64,
    by: f64,
    dx: f64,
    dy: f64,
    len2: f64,
    inv_len2: f64,
}

/// One filled part of a footprint.
#[derive(Debug, Clone)]
enum Part {
    /// Axis-aligned rectangle `(xmin, ymin, xmax, ymax)`.
    Rect([f64; 4]),
    /// Rotated rectangle, distances taken in its own frame.
    RotRect(RotRect),
    /// Any simple ring, as its closed list of edges.
    Poly(Vec<Edge>),
}

/// A footprint prepared for fast exact point distances (metres).
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    /// Bounds `(xmin, ymin, xmax, ymax)` of all parts.
    pub(crate) aabb: [f64; 4],
    parts: Vec<Part>,
}

/// Reusable buffers for [`Prepared::row_distances`].
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// x of the centre of every column, for the grid `(x0, r, nx)` in `xs_for`.
    xs: Vec<f64>,
    xs_for: Option<(f64, f64, usize)>,
    d2: Vec<f64>,
    /// Inside parity per cell (crossings mod 2).
    parity: Vec<u64>,
    /// The distances of the last row computed.
    pub(crate) d: Vec<f64>,
}

/// Is the ring exactly the rectangle of its bounding box?
fn is_rect(points: &[nalgebra::Point2<f64>], aabb: &[f64; 4]) -> bool {
    points.len() == 4
        && points.iter().all(|p| (p.x == aabb[0] || p.x == aabb[2]) && (p.y == aabb[1] || p.y == aabb[3]))
        && (0..4).all(|k| {
            let (a, b) = (points[k], points[(k + 1) % 4]);
            (a.x == b.x) != (a.y == b.y)
        })
}

/// Largest distance (metres) a ring's vertex may lie from the fitted rectangle for the ring
/// to be treated as a [`RotRect`]; this bounds the change of every distance.
const ROT_RECT_TOL: f64 = 1e-13;

/// A rectangle at any rotation: centre `(cx, cy)`, unit axis `(ux, uy)` (the other axis is
/// `(-uy, ux)`) and half extents `hx`, `hy` along them.
#[derive(Debug, Clone, Copy)]
struct RotRect {
    cx: f64,
    cy: f64,
    ux: f64,
    uy: f64,
    hx: f64,
    hy: f64,
}

impl RotRect {
    /// The rectangle a 4-vertex ring is, if every vertex lies within [`ROT_RECT_TOL`] of a
    /// distinct corner of it (which also makes every angle right to within `~1e-13 / side`).
    ///
    /// The half extents are the largest vertex coordinates in the rectangle's frame plus a
    /// few rounding units of the rectangle's size, so that the ring (the convex hull of its
    /// vertices) lies inside the rectangle even after rounding: points inside or on the
    /// ring get exactly 0. The rectangle then differs from the ring by at most
    /// `ROT_RECT_TOL` plus that margin (< 2e-13 m), and so does every distance.
    fn fit(points: &[nalgebra::Point2<f64>]) -> Option<Self> {
        if points.len() != 4 {
            return None;
        }
        let p = |k: usize| points[k % 4];
        let cx = (p(0).x + p(1).x + p(2).x + p(3).x) * 0.25;
        let cy = (p(0).y + p(1).y + p(2).y + p(3).y) * 0.25;
        // Axis along edge 0 (and its opposite edge 2, reversed).
        let (ex, ey) = ((p(1).x - p(0).x) - (p(3).x - p(2).x), (p(1).y - p(0).y) - (p(3).y - p(2).y));
        let len = ex.hypot(ey);
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let (ux, uy) = (ex / len, ey / len);
        let mut seen = [false; 4];
        let (mut ha, mut hb, mut la, mut lb) = (0.0f64, 0.0f64, f64::INFINITY, f64::INFINITY);
        for k in 0..4 {
            let (a, b) = Self::frame(cx, cy, ux, uy, p(k).x, p(k).y);
            seen[usize::from(a > 0.0) * 2 + usize::from(b > 0.0)] = true;
            (ha, hb, la, lb) = (ha.max(a.abs()), hb.max(b.abs()), la.min(a.abs()), lb.min(b.abs()));
        }
        let margin = 8.0 * f64::EPSILON * (ha + hb);
        let ok = seen.iter().all(|&s| s)
            && ha - la <= ROT_RECT_TOL
            && hb - lb <= ROT_RECT_TOL
            && margin <= ROT_RECT_TOL
            && la > 1e3 * ROT_RECT_TOL
            && lb > 1e3 * ROT_RECT_TOL;
        ok.then_some(RotRect { cx, cy, ux, uy, hx: ha + margin, hy: hb + margin })
    }

    /// Coordinates of `(x, y)` in the frame of centre `(cx, cy)` and axes `u`, `perp(u)`.
    #[inline(always)]
    fn frame(cx: f64, cy: f64, ux: f64, uy: f64, x: f64, y: f64) -> (f64, f64) {
        let (qx, qy) = (x - cx, y - cy);
        (ux * qx + uy * qy, ux * qy - uy * qx)
    }

    /// Distance from `(x, y)` to the filled rectangle (0 inside or on it).
    #[inline(always)]
    fn distance(&self, x: f64, y: f64) -> f64 {
        let (a, b) = Self::frame(self.cx, self.cy, self.ux, self.uy, x, y);
        rect_distance(&[-self.hx, -self.hy, self.hx, self.hy], a, b)
    }
}

/// `min(a, b)` for non-NaN values. `f64::min` (not a compare-and-select) on purpose: LLVM
/// turns `*m = if v < *m { v } else { *m }` into masked stores, which are slow on AMD CPUs.
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    a.min(b)
}

/// One edge over a row at height `y`: update the squared distances `d2` and the inside
/// parities `parity` (crossings mod 2) of the points `(xs[k], y)`.
///
/// The parity uses parry's `point_in_poly2d` crossing rule with the same operations; the
/// squared distance to the edge interior is `perp² / |d|²`, so a point exactly on an
/// axis-aligned edge gets exactly 0. Selects, not branches, so that the loop vectorises.
#[inline(always)]
fn edge_pass(e: &Edge, y: f64, xs: &[f64], d2: &mut [f64], parity: &mut [u64]) {
    let Edge { ax, ay, bx, by, dx, dy, len2, inv_len2 } = *e;
    let wy = y - ay;
    let (c1, c2, wy2) = (wy * dx, wy * dy, wy * wy);
    let uy = y - by;
    let uy2 = uy * uy;
    let up = wy >= 0.0;
    let above_b = by > y;
    // The crossing test applies when the edge spans the row (parry: `(dpt.y >= 0, b.y > y)`
    // both true with perp < 0, or both false with perp > 0).
    let sign = match (up, above_b) {
        (true, true) => -1.0,
        (false, false) => 1.0,
        _ => 0.0,
    };
    let dist = |x: f64| {
        let wx = x - ax;
        let perp = wx * dy - c1;
        let dot = wx * dx + c2;
        let ux = x - bx;
        let to_a = wx * wx + wy2;
        let to_b = ux * ux + uy2;
        let to_line = perp * perp * inv_len2;
        // dot <= 0 and dot >= len2 cannot both hold (len2 > 0).
        let v = if dot >= len2 { to_b } else { to_line };
        (if dot <= 0.0 { to_a } else { v }, perp)
    };
    if sign == 0.0 {
        for (m, &x) in d2.iter_mut().zip(xs) {
            *m = min(*m, dist(x).0);
        }
    } else {
        for ((m, o), &x) in d2.iter_mut().zip(parity.iter_mut()).zip(xs) {
            let (v, perp) = dist(x);
            *m = min(*m, v);
            let flip = if sign < 0.0 { perp < 0.0 } else { perp > 0.0 };
            // An xor, not `if flip { *o = .. }`: LLVM makes that a masked store, slow on AMD.
            *o ^= u64::from(flip);
        }
    }
}

/// Distance from `(x, y)` to the filled rectangle `b`.
#[inline(always)]
fn rect_distance(b: &[f64; 4], x: f64, y: f64) -> f64 {
    let gx = (b[0] - x).max(x - b[2]).max(0.0);
    let gy = (b[1] - y).max(y - b[3]).max(0.0);
    let d = (gx * gx + gy * gy).sqrt();
    if gy == 0.0 {
        gx
    } else if gx == 0.0 {
        gy
    } else {
        d
    }
}

impl Prepared {
    /// Prepare a footprint; `index` names it in errors (non-finite coordinates).
    pub(crate) fn new(f: &Footprint, index: usize) -> Result<Self> {
        let mut parts = Vec::with_capacity(f.parts.len());
        for ring in &f.parts {
            if ring.points.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) || ring.points.len() < 3 {
                return Err(Error::InvalidGeometry {
                    index,
                    reason: "a ring has non-finite coordinates or fewer than 3 points; build footprints with Footprint::new".into(),
                });
            }
            if is_rect(&ring.points, &ring.aabb) {
                parts.push(Part::Rect(ring.aabb));
                continue;
            }
            if let Some(r) = RotRect::fit(&ring.points) {
                parts.push(Part::RotRect(r));
                continue;
            }
            let n = ring.points.len();
            let edges = (0..n)
                .map(|k| {
                    let (a, b) = (ring.points[k], ring.points[(k + 1) % n]);
                    let (dx, dy) = (b.x - a.x, b.y - a.y);
                    let len2 = dx * dx + dy * dy;
                    Edge { ax: a.x, ay: a.y, bx: b.x, by: b.y, dx, dy, len2, inv_len2: 1.0 / len2 }
                })
                .collect();
            parts.push(Part::Poly(edges));
        }
        if parts.is_empty() {
            return Err(Error::InvalidGeometry { index, reason: "a footprint needs at least one ring".into() });
        }
        let mut aabb = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for r in &f.parts {
            aabb = [aabb[0].min(r.aabb[0]), aabb[1].min(r.aabb[1]), aabb[2].max(r.aabb[2]), aabb[3].max(r.aabb[3])];
        }
        if !aabb.iter().all(|v| v.is_finite()) {
            return Err(Error::InvalidGeometry { index, reason: "the bounding box is not finite".into() });
        }
        Ok(Prepared { aabb, parts })
    }

    /// Exact distance (metres) from `(x, y)` to the filled footprint, 0 inside or on it:
    /// the one-point reference of [`Prepared::row_distances`], with the same operations.
    #[cfg(test)]
    pub(crate) fn distance(&self, x: f64, y: f64) -> f64 {
        let mut best = f64::INFINITY;
        for part in &self.parts {
            match part {
                Part::Rect(b) => best = best.min(rect_distance(b, x, y)),
                Part::RotRect(r) => best = best.min(r.distance(x, y)),
                Part::Poly(edges) => {
                    let (mut d2, mut parity) = ([f64::INFINITY], [0u64]);
                    for e in edges {
                        edge_pass(e, y, &[x], &mut d2, &mut parity);
                    }
                    best = best.min(if parity[0] & 1 == 1 { 0.0 } else { d2[0].sqrt() });
                }
            }
        }
        best
    }

    /// Distances (metres) of the centres of cells `[i, j0..j0 + n]`, into `s.d[..n]`.
    #[inline(always)]
    pub(crate) fn row_distances(&self, grid: &Grid, i: usize, j0: usize, n: usize, s: &mut Scratch) {
        let y = grid.origin[1] + (i as f64 + 0.5) * grid.resolution;
        let (x0, r) = (grid.origin[0], grid.resolution);
        if s.xs_for != Some((x0, r, grid.nx)) {
            // Column centres once per grid, exactly as Grid::center computes them.
            s.xs = (0..grid.nx).map(|j| x0 + (j as f64 + 0.5) * r).collect();
            s.xs_for = Some((x0, r, grid.nx));
        }
        let xs = &s.xs[j0..j0 + n];
        s.d.clear();
        s.d.resize(n, f64::INFINITY);
        for part in &self.parts {
            match part {
                Part::Rect(b) if self.parts.len() == 1 => {
                    for (d, &x) in s.d.iter_mut().zip(xs) {
                        *d = rect_distance(b, x, y);
                    }
                }
                Part::Rect(b) => {
                    for (d, &x) in s.d.iter_mut().zip(xs) {
                        *d = min(*d, rect_distance(b, x, y));
                    }
                }
                Part::RotRect(r) if self.parts.len() == 1 => {
                    for (d, &x) in s.d.iter_mut().zip(xs) {
                        *d = r.distance(x, y);
                    }
                }
                Part::RotRect(r) => {
                    for (d, &x) in s.d.iter_mut().zip(xs) {
                        *d = min(*d, r.distance(x, y));
                    }
                }
                Part::Poly(edges) => {
                    s.d2.clear();
                    s.d2.resize(n, f64::INFINITY);
                    s.parity.clear();
                    s.parity.resize(n, 0);
                    for e in edges {
                        edge_pass(e, y, xs, &mut s.d2, &mut s.parity);
                    }
                    for ((d, &d2), &parity) in s.d.iter_mut().zip(&s.d2).zip(&s.parity) {
                        let root = d2.sqrt();
                        *d = min(*d, if parity & 1 == 1 { 0.0 } else { root });
                    }
                }
            }
        }
    }

    /// The cut-off padded against rounding, used only to choose cells to visit.
    #[inline]
    fn padded(cutoff: f64) -> f64 {
        cutoff * (1.0 + SLACK) + SLACK
    }

    /// A window holding every cell whose centre may lie within `cutoff` metres, or `None`.
    pub(crate) fn window(&self, grid: &Grid, cutoff: f64) -> Option<Window> {
        let c = Self::padded(cutoff);
        let b = &self.aabb;
        let w = grid.window(b[0] - c, b[1] - c, b[2] + c, b[3] + c)?;
        // Widen by one cell against rounding in Grid::window; cells are decided exactly later.
        Some((w.0.saturating_sub(1), (w.1 + 1).min(grid.ny - 1), w.2.saturating_sub(1), (w.3 + 1).min(grid.nx - 1)))
    }

    /// Inclusive columns `(j0, j1)` of row `i` that may lie within `cutoff` metres: the row
    /// cut through the bounding box rounded by a disc of radius `cutoff`.
    #[inline]
    pub(crate) fn row_span(&self, grid: &Grid, i: usize, cutoff: f64) -> Option<(usize, usize)> {
        let c = Self::padded(cutoff);
        let b = &self.aabb;
        let y = grid.origin[1] + (i as f64 + 0.5) * grid.resolution;
        let gy = (b[1] - y).max(y - b[3]).max(0.0);
        if gy > c {
            return None;
        }
        let hw = (c * c - gy * gy).max(0.0).sqrt() * (1.0 + SLACK) + SLACK;
        let (x0, r) = (grid.origin[0], grid.resolution);
        let j0 = ((b[0] - hw - x0) / r - 0.5 - EPS_CELLS).ceil().max(0.0);
        let j1 = ((b[2] + hw - x0) / r - 0.5 + EPS_CELLS).floor().min(grid.nx as f64 - 1.0);
        if j0 > j1 {
            return None;
        }
        Some((j0 as usize, j1 as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use proptest::prelude::*;

    fn fp(rings: Vec<Vec<[f64; 2]>>) -> Footprint {
        Footprint::new(&rings, 0).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A star-shaped (hence simple) ring around `(cx, cy)`.
    fn star(cx: f64, cy: f64, radii: &[f64], phase: f64) -> Vec<[f64; 2]> {
        let n = radii.len();
        (0..n)
            .map(|k| {
                let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
                [cx + radii[k] * a.cos(), cy + radii[k] * a.sin()]
            })
            .collect()
    }

    #[test]
    fn rectangles_are_detected() {
        let p = Prepared::new(&fp(vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]]), 0).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(p.parts.as_slice(), [Part::Rect(_)]));
        let p = Prepared::new(&fp(vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.5, 1.0]]]), 0).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(p.parts.as_slice(), [Part::Poly(_)]));
        // Rotated rectangles, also with rounded vertices.
        let rot = vec![[0.0, 0.0], [4.0, 3.0], [1.0, 7.0], [-3.0, 4.0]];
        let p = Prepared::new(&fp(vec![rot]), 0).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(p.parts.as_slice(), [Part::RotRect(_)]));
        let (s, c) = 0.7f64.sin_cos();
        let rot: Vec<[f64; 2]> = [[-0.5, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.5, 0.2]].iter().map(|q| [3.1 + c * q[0] - s * q[1], -1.7 + s * q[0] + c * q[1]]).collect();
        let p = Prepared::new(&fp(vec![rot]), 0).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(p.parts.as_slice(), [Part::RotRect(_)]));
        // Not quite right angles, or a trapezoid: edge loop.
        for ring in [vec![[0.0, 0.0], [4.0, 3.0], [1.0, 7.0], [-3.0, 4.000001]], vec![[0.0, 0.0], [4.0, 3.0], [1.0, 7.0], [-2.0, 4.0]]] {
            let p = Prepared::new(&fp(vec![ring]), 0).unwrap_or_else(|e| panic!("{e}"));
            assert!(matches!(p.parts.as_slice(), [Part::Poly(_)]));
        }
    }

    #[test]
    fn rotated_rectangle_boundary_and_inside_are_at_zero() {
        // Edges (4, 3), (-3, 4), ...: exactly perpendicular, and centres fall on them.
        let ring = vec![[0.0, 0.0], [4.0, 3.0], [1.0, 7.0], [-3.0, 4.0]];
        let f = fp(vec![ring]);
        let p = Prepared::new(&f, 0).unwrap_or_else(|e| panic!("{e}"));
        for (x, y) in [(0.0, 0.0), (4.0, 3.0), (1.0, 7.0), (-3.0, 4.0), (2.0, 1.5), (2.5, 5.0), (-1.0, 5.5), (-1.5, 2.0), (0.5, 3.5), (1.0, 3.0)] {
            assert_eq!(p.distance(x, y), 0.0, "({x}, {y})");
        }
        // Centres at 0.5 j, 0.5 i: row 3 (y = 1.5) meets the first edge at x = 2.
        let g = Grid::new([-0.25, -0.25], 0.5, 16, 12).unwrap_or_else(|e| panic!("{e}"));
        let mut s = Scratch::default();
        p.row_distances(&g, 3, 4, 1, &mut s);
        assert_eq!(s.d, vec![0.0]);
        for i in 0..g.ny {
            p.row_distances(&g, i, 0, g.nx, &mut s);
            for j in 0..g.nx {
                let c = g.center(i, j);
                let want = f.distance(&Point2::new(c[0], c[1]));
                assert!((s.d[j] - want).abs() <= 1e-12, "[{i}, {j}]: {} vs {want}", s.d[j]);
                assert_eq!(want == 0.0, s.d[j] == 0.0, "[{i}, {j}]");
            }
        }
    }

    #[test]
    fn centres_on_edges_are_at_zero() {
        // Edges through cell centres (x = 0.25, 1.75; y = 0.25, 1.25) at r = 0.5.
        let g = Grid::new([0.0, 0.0], 0.5, 4, 4).unwrap_or_else(|e| panic!("{e}"));
        let sq = vec![[0.25, 0.25], [1.75, 0.25], [1.75, 1.25], [0.25, 1.25]];
        let tri = vec![[0.25, 0.25], [1.75, 0.25], [1.75, 1.25], [0.25, 1.25], [0.1, 0.7]];
        for ring in [sq, tri] {
            let p = Prepared::new(&fp(vec![ring]), 0).unwrap_or_else(|e| panic!("{e}"));
            let mut s = Scratch::default();
            p.row_distances(&g, 2, 0, 4, &mut s); // y = 1.25, the top edge
            assert_eq!(s.d, vec![0.0; 4]);
            assert_eq!(p.distance(1.75, 0.75), 0.0);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

        /// The fast kernel equals parry's exact distance.
        #[test]
        fn kernel_matches_parry(
            cx in -3.0..3.0f64, cy in -3.0..3.0f64,
            radii in prop::collection::vec(0.2..2.0f64, 3..9),
            phase in 0.0..6.3f64,
            kind in 0..3u8,
            pts in prop::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 40),
        ) {
            let (s, c) = phase.sin_cos();
            let ring = match kind {
                0 => vec![[cx, cy], [cx + radii[0], cy], [cx + radii[0], cy + radii[1]], [cx, cy + radii[1]]],
                1 => [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
                    .iter()
                    .map(|q| [cx + c * q[0] * radii[0] - s * q[1] * radii[1], cy + s * q[0] * radii[0] + c * q[1] * radii[1]])
                    .collect(),
                _ => star(cx, cy, &radii, phase),
            };
            let two = vec![ring.clone(), star(cx + 1.0, cy - 0.5, &radii, phase + 0.3)];
            for rings in [vec![ring], two] {
                let f = fp(rings);
                let p = Prepared::new(&f, 0).unwrap_or_else(|e| panic!("{e}"));
                for &(x, y) in &pts {
                    let want = f.distance(&Point2::new(x, y));
                    let got = p.distance(x, y);
                    prop_assert!((got - want).abs() <= 1e-12, "({x}, {y}): {got} vs {want}");
                    prop_assert!(want != 0.0 || got == 0.0, "({x}, {y}): {got} inside");
                }
            }
        }

        /// Windows and row spans never miss a cell within the cut-off.
        #[test]
        fn spans_are_supersets(
            cx in -1.0..3.0f64, cy in -1.0..3.0f64,
            radii in prop::collection::vec(0.05..1.0f64, 3..7),
            cutoff in 0.0..1.5f64,
            res in 0.03..0.3f64,
        ) {
            let f = fp(vec![star(cx, cy, &radii, 0.1)]);
            let p = Prepared::new(&f, 0).unwrap_or_else(|e| panic!("{e}"));
            let g = Grid::new([0.0, 0.0], res, (2.0 / res) as usize + 1, (2.5 / res) as usize + 1).unwrap_or_else(|e| panic!("{e}"));
            let w = p.window(&g, cutoff);
            for i in 0..g.ny {
                let span = p.row_span(&g, i, cutoff);
                for j in 0..g.nx {
                    if p.distance(g.center(i, j)[0], g.center(i, j)[1]) <= cutoff {
                        let w = w.unwrap_or_else(|| panic!("no window"));
                        prop_assert!(w.0 <= i && i <= w.1 && w.2 <= j && j <= w.3);
                        let s = span.unwrap_or_else(|| panic!("no span"));
                        prop_assert!(s.0 <= j && j <= s.1);
                    }
                }
            }
        }
    }
}
