//! World start and goal points to free grid cells, with an optional snap to the nearest
//! free cell.

use super::validate::{self, End};
use crate::error::{Error, Result};
use crate::grid::Grid;

/// Map world start and goal to free cells: out of bounds or blocked is an error, unless
/// `snap` (metres) is given, in which case a blocked point moves to the nearest free cell
/// (by centre distance) within `snap`.
///
/// - `start`, `goal`: world `[x, y]` in metres; each maps to the cell that contains it
///   ([`Grid::cell_of`], cells half-open).
/// - `snap`: `None` = no snapping; `Some(d)` with `d` finite and >= 0 metres: a point on a
///   blocked cell moves to the free cell whose centre is nearest to the point, among those
///   within `d` of it (ties: lower row, then lower column). A free cell is never moved.
///
/// Returns `((row, col) of start, (row, col) of goal)`. Errors:
/// [`Error::StartOutOfBounds`] / [`Error::GoalOutOfBounds`] (with the grid's bounds),
/// [`Error::StartBlocked`] / [`Error::GoalBlocked`] (the point and its cell),
/// [`Error::InvalidParams`] for a NaN coordinate or a bad `snap`,
/// [`Error::ShapeMismatch`] for a wrongly sized `blocked`.
///
/// # Example
/// ```
/// use bimnav_core::{Grid, search::endpoints};
/// let g = Grid::new([0.0, 0.0], 1.0, 3, 3).unwrap();
/// let mut blocked = vec![false; 9];
/// blocked[4] = true; // the centre cell [1, 1]
/// assert!(endpoints(&g, &blocked, [0.5, 0.5], [1.5, 1.5], None).is_err());
/// let (s, t) = endpoints(&g, &blocked, [0.5, 0.5], [1.5, 1.6], Some(1.0)).unwrap();
/// assert_eq!((s, t), ((0, 0), (2, 1)));
/// ```
pub fn endpoints(grid: &Grid, blocked: &[bool], start: [f64; 2], goal: [f64; 2], snap: Option<f64>) -> Result<((usize, usize), (usize, usize))> {
    validate::blocked(grid, blocked)?;
    if let Some(d) = snap {
        if !(d.is_finite() && d >= 0.0) {
            return Err(Error::param("snap", format!("must be finite and >= 0 metres, got {d}")));
        }
    }
    let s = locate(grid, blocked, start, End::Start, snap)?;
    let t = locate(grid, blocked, goal, End::Goal, snap)?;
    Ok((s, t))
}

/// One endpoint: containing cell, then snap if blocked.
fn locate(grid: &Grid, blocked: &[bool], p: [f64; 2], end: End, snap: Option<f64>) -> Result<(usize, usize)> {
    let [x, y] = p;
    if x.is_nan() || y.is_nan() {
        return Err(Error::param(end.name(), format!("coordinates must be numbers, got ({x}, {y})")));
    }
    let Some((i, j)) = grid.cell_of(x, y) else {
        let (xmin, ymin, xmax, ymax) = grid.bounds();
        return Err(match end {
            End::Start => Error::StartOutOfBounds { x, y, xmin, xmax, ymin, ymax },
            End::Goal => Error::GoalOutOfBounds { x, y, xmin, xmax, ymin, ymax },
        });
    };
    if !blocked[grid.index(i, j)] {
        return Ok((i, j));
    }
    snap.and_then(|d| nearest_free(grid, blocked, x, y, d)).ok_or_else(|| end.blocked(x, y, i, j))
}

/// The free cell whose centre is nearest to `(x, y)` and within `d` metres of it; ties go
/// to the lower row, then the lower column. Scans the square window of side `2d`.
pub(crate) fn nearest_free(grid: &Grid, blocked: &[bool], x: f64, y: f64, d: f64) -> Option<(usize, usize)> {
    let (i0, i1, j0, j1) = grid.window(x - d, y - d, x + d, y + d)?;
    let mut best: Option<(f64, usize, usize)> = None;
    for i in i0..=i1 {
        for j in j0..=j1 {
            if blocked[grid.index(i, j)] {
                continue;
            }
            let [cx, cy] = grid.center(i, j);
            let dist = (cx - x).hypot(cy - y);
            if dist <= d && best.is_none_or(|(b, _, _)| dist < b) {
                best = Some((dist, i, j));
            }
        }
    }
    best.map(|(_, i, j)| (i, j))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Grid, Vec<bool>) {
        let g = Grid::new([10.0, -5.0], 0.5, 4, 6).unwrap_or_else(|e| panic!("{e}"));
        let mut b = vec![false; 24];
        for j in 0..6 {
            b[g.index(1, j)] = true; // row 1 blocked
        }
        b[g.index(0, 0)] = true;
        (g, b)
    }

    #[test]
    fn maps_points_and_reports_errors() {
        let (g, b) = setup();
        assert_eq!(endpoints(&g, &b, [10.6, -4.9], [12.9, -3.1], None), Ok(((0, 1), (3, 5))));
        let e = endpoints(&g, &b, [9.99, -4.9], [12.9, -3.1], None);
        assert_eq!(e, Err(Error::StartOutOfBounds { x: 9.99, y: -4.9, xmin: 10.0, xmax: 13.0, ymin: -5.0, ymax: -3.0 }));
        let e = endpoints(&g, &b, [10.6, -4.9], [12.0, -3.0], None);
        assert!(matches!(e, Err(Error::GoalOutOfBounds { .. })));
        let e = endpoints(&g, &b, [10.6, -4.9], [10.1, -4.4], None);
        assert_eq!(e, Err(Error::GoalBlocked { x: 10.1, y: -4.4, row: 1, col: 0 }));
        assert!(matches!(endpoints(&g, &b, [f64::NAN, 0.0], [10.1, -4.4], None), Err(Error::InvalidParams { .. })));
        assert!(matches!(endpoints(&g, &b, [10.6, -4.9], [10.6, -4.9], Some(-1.0)), Err(Error::InvalidParams { .. })));
        assert!(matches!(endpoints(&g, &b[1..], [10.6, -4.9], [10.6, -4.9], None), Err(Error::ShapeMismatch { .. })));
    }

    #[test]
    fn snaps_to_the_nearest_free_centre() {
        let (g, b) = setup();
        // (10.1, -4.4) is in blocked [1, 0]; centres: [0, 0] blocked, [0, 1] at (10.75, -4.75),
        // [2, 0] at (10.25, -3.75): distances 0.74 and 0.67 -> [2, 0].
        assert_eq!(endpoints(&g, &b, [10.6, -4.9], [10.1, -4.4], Some(1.0)), Ok(((0, 1), (2, 0))));
        // too short a snap
        assert!(matches!(endpoints(&g, &b, [10.6, -4.9], [10.1, -4.4], Some(0.5)), Err(Error::GoalBlocked { .. })));
        // exact tie between [0, 2] and [2, 2] (point on the middle of row 1): lower row wins
        assert_eq!(nearest_free(&g, &b, 11.25, -4.25, 0.5), Some((0, 2)));
        // a free point is never moved
        assert_eq!(endpoints(&g, &b, [10.6, -4.9], [10.6, -4.9], Some(5.0)), Ok(((0, 1), (0, 1))));
    }
}
