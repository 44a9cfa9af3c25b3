//! Input checks shared by the searches: array shapes, array values, parameters, and the
//! start and goal cells. Every error names the argument, the element and the allowed range.

use super::SearchParams;
use crate::error::{Error, Result};
use crate::grid::Grid;

/// `blocked` must have one flag per cell.
pub(crate) fn blocked(grid: &Grid, blocked: &[bool]) -> Result<()> {
    if blocked.len() != grid.len() {
        return Err(shape("blocked", blocked.len(), grid));
    }
    Ok(())
}

/// A row-major grid-sized array: one value per cell, each finite and >= 0.
pub(crate) fn grid_array(grid: &Grid, name: &str, a: &[f64]) -> Result<()> {
    if a.len() != grid.len() {
        return Err(shape(name, a.len(), grid));
    }
    const CHUNK: usize = 1024;
    let ok = |x: f64| (0.0..f64::INFINITY).contains(&x); // false for NaN and inf
    for (c, chunk) in a.chunks(CHUNK).enumerate() {
        if !all_valid(chunk) {
            if let Some(k) = chunk.iter().position(|&x| !ok(x)) {
                let idx = c * CHUNK + k;
                let (i, j) = grid.cell(idx);
                return Err(Error::param(
                    name,
                    format!("element {idx} (row {i}, col {j}) is {}; every value must be finite and >= 0", a[idx]),
                ));
            }
        }
    }
    Ok(())
}

/// True when every value is finite and >= 0. Four independent lanes of arithmetic the
/// compiler vectorises: `x·0` is 0 for a finite `x` and NaN for inf or NaN, so the lane
/// sums stay 0 only when all are finite; the lane minima catch negative values.
fn all_valid(a: &[f64]) -> bool {
    let (mut zero, mut lo) = ([0.0f64; 4], [0.0f64; 4]);
    let mut quads = a.chunks_exact(4);
    for q in &mut quads {
        for k in 0..4 {
            zero[k] += q[k] * 0.0;
            lo[k] = if q[k] < lo[k] { q[k] } else { lo[k] };
        }
    }
    let tail = quads.remainder().iter().all(|x| (0.0..f64::INFINITY).contains(x));
    tail && zero.iter().all(|&z| z == 0.0) && lo.iter().all(|&l| l >= 0.0)
}

/// `gamma` finite and >= 0.
pub(crate) fn gamma(params: &SearchParams) -> Result<()> {
    let g = params.gamma;
    if !(g.is_finite() && g >= 0.0) {
        return Err(Error::param("gamma", format!("must be finite and >= 0, got {g}")));
    }
    Ok(())
}

/// SMHA* weights: `w1`, `w2` finite and >= 1, `kappa` finite and >= 0.
pub(crate) fn mha_weights(params: &SearchParams) -> Result<()> {
    for (name, w) in [("w1", params.w1), ("w2", params.w2)] {
        if !(w.is_finite() && w >= 1.0) {
            return Err(Error::param(name, format!("must be finite and >= 1, got {w}")));
        }
    }
    let k = params.kappa;
    if !(k.is_finite() && k >= 0.0) {
        return Err(Error::param("kappa", format!("must be finite and >= 0 metres, got {k}")));
    }
    Ok(())
}

/// Which end of the search a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum End {
    Start,
    Goal,
}

impl End {
    /// The argument's name.
    pub fn name(self) -> &'static str {
        match self {
            End::Start => "start",
            End::Goal => "goal",
        }
    }

    /// The nav2-style "blocked" error for this end at cell `(i, j)`, world point `(x, y)`.
    pub fn blocked(self, x: f64, y: f64, row: usize, col: usize) -> Error {
        match self {
            End::Start => Error::StartBlocked { x, y, row, col },
            End::Goal => Error::GoalBlocked { x, y, row, col },
        }
    }
}

/// A start or goal cell must be inside the grid and free.
pub(crate) fn end_cell(grid: &Grid, blocked: &[bool], cell: (usize, usize), end: End) -> Result<()> {
    let (i, j) = cell;
    if i >= grid.ny || j >= grid.nx {
        return Err(Error::param(
            end.name(),
            format!("cell ({i}, {j}) is outside the grid: row must be in 0..{}, col in 0..{}", grid.ny, grid.nx),
        ));
    }
    if blocked[grid.index(i, j)] {
        let [x, y] = grid.center(i, j);
        return Err(end.blocked(x, y, i, j));
    }
    Ok(())
}

/// Everything A* and Dijkstra need checked: shapes, field values, `gamma`, start and goal.
pub(crate) fn common(
    grid: &Grid,
    blocked_: &[bool],
    field: Option<&[f64]>,
    start: (usize, usize),
    goal: (usize, usize),
    params: &SearchParams,
) -> Result<()> {
    blocked(grid, blocked_)?;
    if let Some(f) = field {
        grid_array(grid, "field", f)?;
    }
    gamma(params)?;
    end_cell(grid, blocked_, start, End::Start)?;
    end_cell(grid, blocked_, goal, End::Goal)?;
    Ok(())
}

fn shape(name: &str, got: usize, grid: &Grid) -> Error {
    Error::ShapeMismatch { name: name.to_string(), got: vec![got], expected: vec![grid.ny, grid.nx] }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid::new([0.0, 0.0], 1.0, 3, 700).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn grid_array_names_the_bad_element() {
        let g = grid();
        let mut a = vec![0.5; g.len()];
        assert_eq!(grid_array(&g, "field", &a), Ok(()));
        a[1403] = f64::NAN;
        match grid_array(&g, "field", &a) {
            Err(Error::InvalidParams { name, reason }) => {
                assert_eq!(name, "field");
                assert!(reason.contains("element 1403 (row 2, col 3)"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        a[1403] = -0.0;
        assert_eq!(grid_array(&g, "field", &a), Ok(()));
        a[5] = f64::INFINITY;
        assert!(grid_array(&g, "field", &a).is_err());
        a[5] = 1.0;
        a[2099] = -1e-300; // in the last, partial chunk's tail
        assert!(grid_array(&g, "field", &a).is_err());
        for bad in [f64::NAN, f64::NEG_INFINITY, -2.0, f64::INFINITY] {
            for k in 0..9 {
                let mut v = vec![3.0; 9];
                v[k] = bad;
                assert!(!all_valid(&v), "{bad} at {k}");
            }
        }
        assert!(all_valid(&[0.0, -0.0, f64::MAX, 1e-310, 5.0]));
        assert!(matches!(grid_array(&g, "x", &a[1..]), Err(Error::ShapeMismatch { .. })));
    }

    #[test]
    fn params_ranges() {
        let p = SearchParams::default();
        assert!(gamma(&p).is_ok() && mha_weights(&p).is_ok());
        assert!(gamma(&SearchParams { gamma: -1.0, ..p }).is_err());
        assert!(gamma(&SearchParams { gamma: f64::INFINITY, ..p }).is_err());
        assert!(mha_weights(&SearchParams { w1: 0.99, ..p }).is_err());
        assert!(mha_weights(&SearchParams { w2: f64::NAN, ..p }).is_err());
        assert!(mha_weights(&SearchParams { kappa: -0.1, ..p }).is_err());
    }

    #[test]
    fn end_cells() {
        let g = Grid::new([1.0, 2.0], 0.5, 2, 2).unwrap_or_else(|e| panic!("{e}"));
        let b = [false, true, false, false];
        assert!(end_cell(&g, &b, (1, 1), End::Start).is_ok());
        assert_eq!(end_cell(&g, &b, (0, 1), End::Goal), Err(Error::GoalBlocked { x: 1.75, y: 2.25, row: 0, col: 1 }));
        assert!(matches!(end_cell(&g, &b, (2, 0), End::Start), Err(Error::InvalidParams { .. })));
    }
}
