//! Path metrics: exact clearance (the paper's MDO), vertex clearances, field integral.
//!
//! Points are world `[x, y]` in metres; cells are grid `(row, col)`. Clearances are exact
//! Euclidean distances to the filled footprints (0 when the path touches or enters one),
//! computed with parry; footprints whose bounding box is already farther than the best
//! distance found so far are skipped, which changes no result.

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::Grid;
use nalgebra::Point2;

/// Check that every point is finite; returns them as parry points.
fn to_points(points: &[[f64; 2]]) -> Result<Vec<Point2<f64>>> {
    points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            if p[0].is_finite() && p[1].is_finite() {
                Ok(Point2::new(p[0], p[1]))
            } else {
                Err(Error::param("points", format!("points[{k}] = ({}, {}) is not finite", p[0], p[1])))
            }
        })
        .collect()
}

/// Distance between the box `[lo, hi]` and a footprint's bounding box: a lower bound of
/// the distance from anything inside the box to the footprint.
fn box_gap(lo: [f64; 2], hi: [f64; 2], f: &Footprint) -> f64 {
    let b = &f.aabb;
    let gx = (b[0] - hi[0]).max(lo[0] - b[2]).max(0.0);
    let gy = (b[1] - hi[1]).max(lo[1] - b[3]).max(0.0);
    (gx * gx + gy * gy).sqrt()
}

/// Exact distance from segment `a`-`b` (a point if `a == b`) to the nearest footprint,
/// skipping footprints farther than `best`. Returns `min(best, distance)`.
fn segment_clearance(a: &Point2<f64>, b: &Point2<f64>, footprints: &[Footprint], mut best: f64) -> f64 {
    let lo = [a.x.min(b.x), a.y.min(b.y)];
    let hi = [a.x.max(b.x), a.y.max(b.y)];
    for f in footprints {
        if best == 0.0 {
            break;
        }
        if box_gap(lo, hi, f) >= best {
            continue;
        }
        let d = if a == b { f.distance(a) } else { f.segment_distance(a, b) };
        best = best.min(d);
    }
    best
}

/// Exact minimum distance from the polyline `points` to any footprint (continuous along
/// segments). `f64::INFINITY` when there are no footprints.
///
/// A single point gives its point distance. Errors on an empty or non-finite `points`.
///
/// # Example
/// ```
/// use bimnav_core::{metrics::clearance, Footprint};
/// let wall = Footprint::new(&[vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]], 0).unwrap();
/// // The segment passes 0.5 m above the wall; its end points are farther.
/// let c = clearance(&[[-3.0, 1.5], [4.0, 1.5]], &[wall]).unwrap();
/// assert!((c - 0.5).abs() < 1e-12);
/// ```
pub fn clearance(points: &[[f64; 2]], footprints: &[Footprint]) -> Result<f64> {
    let pts = to_points(points)?;
    if pts.is_empty() {
        return Err(Error::param("points", "the path needs at least one point"));
    }
    if pts.len() == 1 {
        return Ok(segment_clearance(&pts[0], &pts[0], footprints, f64::INFINITY));
    }
    Ok(pts.windows(2).fold(f64::INFINITY, |best, s| segment_clearance(&s[0], &s[1], footprints, best)))
}

/// Distance from each vertex to the nearest footprint (metres; `+inf` without footprints).
/// An empty `points` gives an empty vector; non-finite points are an error.
pub fn vertex_clearances(points: &[[f64; 2]], footprints: &[Footprint]) -> Result<Vec<f64>> {
    let pts = to_points(points)?;
    Ok(pts.iter().map(|p| segment_clearance(p, p, footprints, f64::INFINITY)).collect())
}

/// Length of the polyline `points`, metres (0 for fewer than two points).
pub fn path_length(points: &[[f64; 2]]) -> f64 {
    points.windows(2).map(|s| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1])).sum()
}

/// `Σ s·G[v]` over the moves of a cell path, `s` the step length in metres.
///
/// Each move `u -> v` between consecutive cells must be one of the 8 neighbour moves;
/// `s = r` for a straight move and `r·√2` for a diagonal one, and `G[v]` is the field at
/// the cell moved to (the start cell is not counted). `field` is row-major `ny*nx`. A path
/// of zero or one cell gives 0.
///
/// # Example
/// ```
/// use bimnav_core::{metrics::field_integral, Grid};
/// let g = Grid::new([0.0, 0.0], 0.5, 2, 2).unwrap();
/// let field = [1.0, 2.0, 3.0, 4.0];
/// let v = field_integral(&g, &field, &[(0, 0), (0, 1), (1, 0)]).unwrap();
/// assert!((v - (0.5 * 2.0 + 0.5 * 2f64.sqrt() * 3.0)).abs() < 1e-12);
/// ```
pub fn field_integral(grid: &Grid, field: &[f64], cells: &[(usize, usize)]) -> Result<f64> {
    if field.len() != grid.len() {
        return Err(Error::ShapeMismatch { name: "field".into(), got: vec![field.len()], expected: vec![grid.ny, grid.nx] });
    }
    if let Some((k, &(i, j))) = cells.iter().enumerate().find(|(_, &(i, j))| i >= grid.ny || j >= grid.nx) {
        return Err(Error::param("cells", format!("cells[{k}] = ({i}, {j}) is outside the grid of shape ({}, {})", grid.ny, grid.nx)));
    }
    let r = grid.resolution;
    let mut total = 0.0;
    for (k, m) in cells.windows(2).enumerate() {
        let (di, dj) = (m[0].0.abs_diff(m[1].0), m[0].1.abs_diff(m[1].1));
        let s = match (di, dj) {
            (0, 1) | (1, 0) => r,
            (1, 1) => r * std::f64::consts::SQRT_2,
            _ => {
                return Err(Error::param(
                    "cells",
                    format!("cells[{k}] = {:?} and cells[{}] = {:?} are not 8-neighbours; a path moves one cell at a time", m[0], k + 1, m[1]),
                ))
            }
        };
        total += s * field[grid.index(m[1].0, m[1].1)];
    }
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Footprint {
        Footprint::new(&[vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]], 0).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn clearance_is_continuous_along_segments() {
        let fps = [square(0.0, 0.0, 1.0), square(0.0, 2.0, 1.0)];
        // Between the two squares: 0.5 m from each; vertices are ~3.04 m away.
        let c = clearance(&[[-3.0, 1.5], [4.0, 1.5]], &fps).unwrap_or_else(|e| panic!("{e}"));
        assert!((c - 0.5).abs() < 1e-12);
        // Through a square.
        assert_eq!(clearance(&[[-3.0, 0.5], [4.0, 0.5]], &fps).unwrap_or_else(|e| panic!("{e}")), 0.0);
        // Single point and repeated points.
        let c = clearance(&[[2.0, 0.5]], &fps).unwrap_or_else(|e| panic!("{e}"));
        assert!((c - 1.0).abs() < 1e-12);
        let c = clearance(&[[2.0, 0.5], [2.0, 0.5], [3.0, 0.5]], &fps).unwrap_or_else(|e| panic!("{e}"));
        assert!((c - 1.0).abs() < 1e-12);
        assert_eq!(clearance(&[[0.0, 0.0], [1.0, 1.0]], &[]), Ok(f64::INFINITY));
        assert!(clearance(&[], &fps).is_err());
        assert!(clearance(&[[0.0, f64::NAN]], &fps).is_err());
    }

    #[test]
    fn vertex_clearances_and_length() {
        let fps = [square(0.0, 0.0, 1.0)];
        let v = vertex_clearances(&[[2.0, 0.5], [0.5, 0.5], [-1.0, -1.0]], &fps).unwrap_or_else(|e| panic!("{e}"));
        assert!((v[0] - 1.0).abs() < 1e-12 && v[1] == 0.0 && (v[2] - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(vertex_clearances(&[], &fps), Ok(vec![]));
        assert!((path_length(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]) - 6.0).abs() < 1e-12);
        assert_eq!(path_length(&[[1.0, 1.0]]), 0.0);
    }

    #[test]
    fn field_integral_checks_moves() {
        let g = Grid::new([0.0, 0.0], 0.5, 3, 3).unwrap_or_else(|e| panic!("{e}"));
        let f: Vec<f64> = (0..9).map(f64::from).collect();
        assert_eq!(field_integral(&g, &f, &[]), Ok(0.0));
        assert_eq!(field_integral(&g, &f, &[(1, 1)]), Ok(0.0));
        let v = field_integral(&g, &f, &[(0, 0), (1, 1), (1, 2), (2, 2)]).unwrap_or_else(|e| panic!("{e}"));
        assert!((v - (0.5 * 2f64.sqrt() * 4.0 + 0.5 * 5.0 + 0.5 * 8.0)).abs() < 1e-12);
        assert!(field_integral(&g, &f, &[(0, 0), (0, 2)]).is_err());
        assert!(field_integral(&g, &f, &[(0, 0), (0, 0)]).is_err());
        assert!(field_integral(&g, &f, &[(0, 0), (3, 0)]).is_err());
        assert!(matches!(field_integral(&g, &f[..8], &[]), Err(Error::ShapeMismatch { .. })));
    }
}
