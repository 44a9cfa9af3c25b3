//! Footprints: the 2D cross-sections of BIM elements, as filled polygons.
//!
//! A [`Footprint`] is one or more closed rings (`parts`), each a simple polygon in world
//! metres; the footprint is the union of the filled parts. Distances are exact Euclidean
//! distances to the filled polygon (0 inside or on the boundary), computed with parry2d:
//! point-in-polygon from `parry::utils::point_in_poly2d`, boundary distance from a
//! BVH-accelerated `parry::shape::Polyline`.

use crate::error::{Error, Result};
use nalgebra::Point2;
use parry2d_f64::math::Isometry;
use parry2d_f64::query::{self, PointQuery};
use parry2d_f64::shape::{Polyline, Segment};

/// One filled, simple polygon ring.
#[derive(Debug, Clone)]
pub struct Ring {
    /// Vertices, implicitly closed, without a repeated last point.
    pub points: Vec<Point2<f64>>,
    /// The boundary as a closed parry polyline.
    pub boundary: Polyline,
    /// Axis-aligned bounds `(xmin, ymin, xmax, ymax)`.
    pub aabb: [f64; 4],
}

/// A possibly multi-part footprint.
#[derive(Debug, Clone)]
pub struct Footprint {
    /// The filled parts; the footprint is their union.
    pub parts: Vec<Ring>,
    /// Bounds of all parts `(xmin, ymin, xmax, ymax)`.
    pub aabb: [f64; 4],
}

fn segments_cross(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    // Exact-enough orientation tests; touching or collinear overlap counts as crossing.
    let orient = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>| (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    let on_seg = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (d1, d2, d3, d4) = (orient(c, d, a), orient(c, d, b), orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_seg(c, d, a)) || (d2 == 0.0 && on_seg(c, d, b)) || (d3 == 0.0 && on_seg(a, b, c)) || (d4 == 0.0 && on_seg(a, b, d))
}

impl Ring {
    /// Build a ring from `(x, y)` vertices, checking it.
    ///
    /// Consecutive duplicate points (and a repeated closing point) are dropped. The ring must
    /// then have at least 3 points, finite coordinates, non-zero area and no self-intersection.
    /// `index` is only used in error messages.
    pub fn new(xy: &[[f64; 2]], index: usize) -> Result<Self> {
        let bad = |reason: String| Error::InvalidGeometry { index, reason };
        let mut pts: Vec<Point2<f64>> = Vec::with_capacity(xy.len());
        for (k, p) in xy.iter().enumerate() {
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(bad(format!("vertex {k} is not finite: ({}, {})", p[0], p[1])));
            }
            let q = Point2::new(p[0], p[1]);
            if pts.last() != Some(&q) {
                pts.push(q);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if pts.len() < 3 {
            return Err(bad(format!("a polygon needs at least 3 distinct points, got {}", pts.len())));
        }
        let n = pts.len();
        // Self-intersection: every pair of non-adjacent edges must be disjoint.
        for a in 0..n {
            for b in (a + 2)..n {
                if a == 0 && b == n - 1 {
                    continue; // first and last edges share vertex 0
                }
                if segments_cross(pts[a], pts[(a + 1) % n], pts[b], pts[(b + 1) % n]) {
                    return Err(bad(format!(
                        "the polygon intersects itself (edge {a} crosses edge {b}); repair it first, e.g. with shapely.make_valid"
                    )));
                }
            }
        }
        let area2: f64 = (0..n).map(|k| pts[k].x * pts[(k + 1) % n].y - pts[(k + 1) % n].x * pts[k].y).sum();
        if area2 == 0.0 || !area2.is_finite() {
            return Err(bad("the polygon has zero area (all points collinear)".into()));
        }
        let mut aabb = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for p in &pts {
            aabb = [aabb[0].min(p.x), aabb[1].min(p.y), aabb[2].max(p.x), aabb[3].max(p.y)];
        }
        let idx: Vec<[u32; 2]> = (0..n as u32).map(|k| [k, (k + 1) % n as u32]).collect();
        let boundary = Polyline::new(pts.clone(), Some(idx));
        Ok(Ring { points: pts, boundary, aabb })
    }

    /// Is `p` inside or on the ring?
    #[inline]
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        if p.x < self.aabb[0] || p.x > self.aabb[2] || p.y < self.aabb[1] || p.y > self.aabb[3] {
            return false;
        }
        parry2d_f64::utils::point_in_poly2d(p, &self.points)
    }

    /// Exact distance from `p` to the filled ring (0 inside or on the boundary).
    #[inline]
    pub fn distance(&self, p: &Point2<f64>) -> f64 {
        if self.contains(p) {
            return 0.0;
        }
        self.boundary.distance_to_local_point(p, true)
    }

    /// Exact distance from segment `a`-`b` to the filled ring (0 if they touch or overlap).
    pub fn segment_distance(&self, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
        if self.contains(a) || self.contains(b) {
            return 0.0;
        }
        let seg = Segment::new(*a, *b);
        let id = Isometry::identity();
        query::distance(&id, &seg, &id, &self.boundary).unwrap_or_else(|_| {
            // Fallback that parry does not need: brute force over the edges.
            let n = self.points.len();
            (0..n)
                .map(|k| {
                    let e = Segment::new(self.points[k], self.points[(k + 1) % n]);
                    query::distance(&id, &seg, &id, &e).unwrap_or(f64::INFINITY)
                })
                .fold(f64::INFINITY, f64::min)
        })
    }
}

impl Footprint {
    /// Build a footprint from its rings. `index` is the footprint's position in the caller's
    /// list, used in error messages.
    pub fn new(rings: &[Vec<[f64; 2]>], index: usize) -> Result<Self> {
        if rings.is_empty() {
            return Err(Error::InvalidGeometry { index, reason: "a footprint needs at least one ring".into() });
        }
        let parts = rings.iter().map(|r| Ring::new(r, index)).collect::<Result<Vec<_>>>()?;
        let mut aabb = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for r in &parts {
            aabb = [aabb[0].min(r.aabb[0]), aabb[1].min(r.aabb[1]), aabb[2].max(r.aabb[2]), aabb[3].max(r.aabb[3])];
        }
        Ok(Footprint { parts, aabb })
    }

    /// Exact distance from `p` to the footprint (0 inside or on the boundary of any part).
    #[inline]
    pub fn distance(&self, p: &Point2<f64>) -> f64 {
        let mut best = f64::INFINITY;
        for r in &self.parts {
            let d = r.distance(p);
            if d < best {
                best = d;
                if best == 0.0 {
                    break;
                }
            }
        }
        best
    }

    /// Exact distance from segment `a`-`b` to the footprint.
    pub fn segment_distance(&self, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
        self.parts.iter().map(|r| r.segment_distance(a, b)).fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]
    }

    #[test]
    fn distance_to_square() {
        let f = Footprint::new(&[square(0.0, 0.0, 1.0)], 0).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.distance(&Point2::new(0.5, 0.5)), 0.0);
        assert_eq!(f.distance(&Point2::new(1.0, 0.5)), 0.0);
        assert!((f.distance(&Point2::new(2.0, 0.5)) - 1.0).abs() < 1e-12);
        assert!((f.distance(&Point2::new(2.0, 2.0)) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_rings() {
        assert!(Ring::new(&[[0.0, 0.0], [1.0, 0.0]], 3).is_err());
        assert!(Ring::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], 3).is_err());
        assert!(Ring::new(&[[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]], 3).is_err());
        // bow tie
        let e = Ring::new(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], 7);
        assert!(matches!(e, Err(Error::InvalidGeometry { index: 7, .. })));
        // closing duplicate point is fine
        assert!(Ring::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]], 0).is_ok());
    }

    #[test]
    fn segment_distance_crossing_is_zero() {
        let f = Footprint::new(&[square(0.0, 0.0, 1.0)], 0).unwrap_or_else(|e| panic!("{e}"));
        let d = f.segment_distance(&Point2::new(-1.0, 0.5), &Point2::new(2.0, 0.5));
        assert!(d.abs() < 1e-12);
        let d = f.segment_distance(&Point2::new(-1.0, 2.0), &Point2::new(2.0, 2.0));
        assert!((d - 1.0).abs() < 1e-12);
    }
}
