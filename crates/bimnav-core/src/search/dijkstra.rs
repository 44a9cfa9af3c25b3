//! Dijkstra's algorithm: the best-first loop of [`astar`](super::astar) with `h = 0`.
//!
//! It expands cells in order of cost from the start and stops as soon as the goal's cost
//! is no larger than the next entry's. It exists as an oracle for A* and SMHA* and as a
//! baseline in the benchmarks; A* returns the same cost with far fewer expansions.

use super::astar::best_first;
use super::cost::with_cost;
use super::heuristic::Zero;
use super::table::trivial;
use super::{validate, PathResult, SearchParams};
use crate::error::Result;
use crate::grid::Grid;
use std::sync::atomic::AtomicBool;

/// Dijkstra's algorithm on the same graph and edge costs as [`astar`](super::astar):
/// same arguments, same errors, same (optimal) cost; `w1`, `w2` and `kappa` are ignored.
///
/// # Example
/// ```
/// use bimnav_core::{Grid, search::{astar, dijkstra, SearchParams}};
/// let g = Grid::new([0.0, 0.0], 0.5, 4, 6).unwrap();
/// let blocked = vec![false; 24];
/// let field: Vec<f64> = (0..24).map(|k| (k % 5) as f64).collect();
/// let p = SearchParams { gamma: 2.0, ..SearchParams::default() };
/// let a = astar(&g, &blocked, Some(&field), (0, 0), (3, 5), &p, None).unwrap();
/// let d = dijkstra(&g, &blocked, Some(&field), (0, 0), (3, 5), &p, None).unwrap();
/// assert!((a.cost - d.cost).abs() <= 1e-9 * d.cost);
/// assert!(d.expansions[0] >= a.expansions[0]);
/// ```
pub fn dijkstra(
    grid: &Grid,
    blocked: &[bool],
    field: Option<&[f64]>,
    start: (usize, usize),
    goal: (usize, usize),
    params: &SearchParams,
    cancel: Option<&AtomicBool>,
) -> Result<PathResult> {
    validate::common(grid, blocked, field, start, goal, params)?;
    if start == goal {
        return Ok(trivial(start, 1));
    }
    with_cost!(field, params, |c| best_first(grid, blocked, start, goal, c, Zero, params.max_expansions, cancel))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn ring_around_a_wall() {
        // 3 x 3 with the centre blocked: opposite corners cost 4 (no corner cutting).
        let g = Grid::new([0.0, 0.0], 2.0, 3, 3).unwrap_or_else(|e| panic!("{e}"));
        let mut b = vec![false; 9];
        b[4] = true;
        let r = dijkstra(&g, &b, None, (0, 0), (2, 2), &SearchParams::default(), None).unwrap_or_else(|e| panic!("{e}"));
        assert!((r.cost - 8.0).abs() < 1e-12);
        assert_eq!(r.cells.len(), 5);
        assert_eq!(r.expansions.len(), 1);
    }

    #[test]
    fn errors() {
        let g = Grid::new([0.0, 0.0], 1.0, 1, 3).unwrap_or_else(|e| panic!("{e}"));
        let b = [false, true, false];
        let p = SearchParams::default();
        assert_eq!(dijkstra(&g, &b, None, (0, 0), (0, 2), &p, None), Err(Error::NoPath { expansions: 1 }));
        assert!(matches!(dijkstra(&g, &b, None, (0, 1), (0, 2), &p, None), Err(Error::StartBlocked { row: 0, col: 1, .. })));
        let bad = SearchParams { gamma: f64::NAN, ..p };
        assert!(matches!(dijkstra(&g, &b, None, (0, 0), (0, 2), &bad, None), Err(Error::InvalidParams { .. })));
    }
}
