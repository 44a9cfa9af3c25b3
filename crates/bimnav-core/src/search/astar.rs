//! A*: best-first search on `f = g + h` with the Euclidean heuristic (optimal), and the
//! shared best-first loop that [`dijkstra`](super::dijkstra) runs with `h = 0`.
//!
//! The loop pops the smallest `f` (ties: larger `g`), skips entries of cells already
//! expanded (lazy deletion), and stops as soon as `g(goal) <= f` of the next entry. With
//! a consistent heuristic no expanded cell ever improves, so cells are never reopened.

use super::cost::{with_cost, EdgeCost};
use super::heuristic::{Euclid, Heuristic};
use super::moves::{allowed, Moves, DI, DJ};
use super::queue::{BucketQueue, Entry, MinHeap, OpenList};
use super::table::{trivial, SearchTable, CLOSED};
use super::{validate, PathResult, SearchParams};
use crate::error::{Error, Result};
use crate::grid::Grid;
use std::sync::atomic::{AtomicBool, Ordering};

/// The cancel flag is read once every this many expansions.
pub(crate) const CANCEL_EVERY: u64 = 1024;

/// True when `cancel` is set; read only every [`CANCEL_EVERY`] expansions.
#[inline(always)]
pub(crate) fn cancelled(cancel: Option<&AtomicBool>, expansions: u64) -> bool {
    expansions % CANCEL_EVERY == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed))
}

/// Optimal search with the Euclidean heuristic `h(v) = |centre(v) − centre(goal)|`.
///
/// - `blocked`: one flag per cell, row-major `[row, col] = [y, x]`, `grid.len()` long.
/// - `field`: optional potential `G >= 0` per cell (same layout); edge costs follow
///   `params.cost` and `params.gamma` (see [`CostModel`](super::CostModel)).
/// - `start`, `goal`: `(row, col)` cells, inside the grid and free.
/// - `cancel`: stops the search with [`Error::Cancelled`] once set (read every 1024
///   expansions, relaxed).
///
/// Returns the cheapest path (ties between equal-cost paths are broken arbitrarily).
/// `w1`, `w2` and `kappa` are ignored. Errors: [`Error::ShapeMismatch`],
/// [`Error::InvalidParams`], [`Error::StartBlocked`], [`Error::GoalBlocked`],
/// [`Error::NoPath`], [`Error::ExpansionLimit`], [`Error::Cancelled`],
/// [`Error::GridTooLarge`].
///
/// # Example
/// ```
/// use bimnav_core::{Grid, search::{astar, SearchParams}};
/// let g = Grid::new([0.0, 0.0], 1.0, 3, 3).unwrap();
/// let blocked = [false, false, false, false, true, false, false, false, false];
/// let p = astar(&g, &blocked, None, (0, 0), (2, 2), &SearchParams::default(), None).unwrap();
/// assert_eq!(p.cells.len(), 5); // around the blocked centre, no corner cutting
/// assert!((p.cost - 4.0).abs() < 1e-12);
/// assert_eq!(p.expansions.len(), 1);
/// ```
pub fn astar(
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
    let h = Euclid::new((goal.0 + 1, goal.1 + 1), grid.resolution); // padded frame
    with_cost!(field, params, |c| best_first(grid, blocked, start, goal, c, h, params.max_expansions, cancel))
}

/// Best-first search on `g + h` from `start` to `goal` (validated, distinct) over the
/// 8-connected free cells, with edge cost `cost` and a consistent heuristic `heur`
/// (evaluated in the table's padded frame).
///
/// The open list: without a field, a [`BucketQueue`] (keys of new entries stay within
/// a few cells' length of the minimum, so its current bucket is a small heap); with
/// one, a plain [`MinHeap`] (costs spread the keys over more buckets, and the two-level
/// queue no longer pays). Both pop in the same order, so the result is the same.
#[allow(clippy::too_many_arguments)]
pub(crate) fn best_first<C: EdgeCost, H: Heuristic>(
    grid: &Grid,
    blocked: &[bool],
    start: (usize, usize),
    goal: (usize, usize),
    cost: C,
    heur: H,
    max_expansions: u64,
    cancel: Option<&AtomicBool>,
) -> Result<PathResult> {
    if C::UNIFORM {
        best_first_with::<C, H, BucketQueue>(grid, blocked, start, goal, cost, heur, max_expansions, cancel)
    } else {
        best_first_with::<C, H, MinHeap>(grid, blocked, start, goal, cost, heur, max_expansions, cancel)
    }
}

/// [`best_first`] with open list `Q`.
#[allow(clippy::too_many_arguments)]
fn best_first_with<C: EdgeCost, H: Heuristic, Q: OpenList>(
    grid: &Grid,
    blocked: &[bool],
    start: (usize, usize),
    goal: (usize, usize),
    cost: C,
    heur: H,
    max_expansions: u64,
    cancel: Option<&AtomicBool>,
) -> Result<PathResult> {
    let mut t = SearchTable::new(grid, blocked, 1)?;
    let nx = grid.nx;
    let moves = Moves::new(t.width, nx, grid.resolution);
    let mut open = Q::for_resolution(grid.resolution);
    let ps = t.pid(start.0 as u32, start.1 as u32);
    t.reach(ps, t.state[ps], 0.0, 0);
    open.push(Entry::new(heur.h(start.0 as u32 + 1, start.1 as u32 + 1), 0.0, ps as u32));
    let pgoal = t.pid(goal.0 as u32, goal.1 as u32);
    let mut g_goal = f64::INFINITY;
    let mut expansions: u64 = 0;
    let limit = if max_expansions == 0 { u64::MAX } else { max_expansions };

    while let Some(e) = open.pop() {
        let p = e.id() as usize;
        let s = t.state[p];
        if s & CLOSED != 0 {
            continue; // stale entry
        }
        if g_goal <= e.key() {
            return t.path(nx, start, goal, &moves, cost, vec![expansions]);
        }
        if expansions >= limit {
            return Err(Error::ExpansionLimit { limit: max_expansions });
        }
        if cancelled(cancel, expansions) {
            return Err(Error::Cancelled { expansions });
        }
        expansions += 1;
        t.state[p] = s | CLOSED;
        let gu = t.g(p);
        let (pi, pj) = t.padded_coords(p);
        let v = (pi as usize - 1) * nx + (pj as usize - 1);
        let (free, closed) = t.neighbour_bits(p, CLOSED);
        let mut m = allowed(free) & !closed;
        while m != 0 {
            let d = m.trailing_zeros() as usize;
            m &= m - 1;
            let q = (p as isize + moves.off[d]) as usize;
            let sq = t.state[q];
            let ng = gu + cost.cost(moves.step[d], (v as isize + moves.grid_off[d]) as usize);
            if t.improves(q, sq, ng) {
                t.reach(q, sq, ng, d as u32);
                if q == pgoal {
                    g_goal = ng;
                }
                let h = heur.h((pi as i32 + DI[d]) as u32, (pj as i32 + DJ[d]) as u32);
                open.push(Entry::new(ng + h, ng, q as u32));
            }
        }
    }
    Err(Error::NoPath { expansions })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::CostModel;

    fn grid(ny: usize, nx: usize) -> Grid {
        Grid::new([0.0, 0.0], 1.0, ny, nx).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn straight_and_diagonal_on_an_empty_grid() {
        let g = grid(5, 5);
        let b = vec![false; 25];
        let p = SearchParams::default();
        let r = astar(&g, &b, None, (0, 0), (4, 4), &p, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.cells.len(), 5);
        assert!((r.cost - 4.0 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.cost, r.length);
        let r = astar(&g, &b, None, (2, 0), (2, 4), &p, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.cells, vec![(2, 0), (2, 1), (2, 2), (2, 3), (2, 4)]);
    }

    #[test]
    fn no_corner_cutting_between_diagonal_blocks() {
        // (0,1) and (1,0) blocked: (0,0) -> (1,1) diagonal is not allowed, and (0,0) is sealed.
        let g = grid(2, 2);
        let b = [false, true, true, false];
        let r = astar(&g, &b, None, (0, 0), (1, 1), &SearchParams::default(), None);
        assert_eq!(r, Err(Error::NoPath { expansions: 1 }));
    }

    #[test]
    fn field_steers_around_a_bump() {
        // 3 x 5 grid, a high field in the middle row's centre: the path goes around it.
        let g = grid(3, 5);
        let b = vec![false; 15];
        let mut f = vec![0.0; 15];
        f[g.index(1, 2)] = 100.0;
        for cost in [CostModel::Multiplicative, CostModel::Additive] {
            let p = SearchParams { gamma: 1.0, cost, ..SearchParams::default() };
            let r = astar(&g, &b, Some(&f), (1, 0), (1, 4), &p, None).unwrap_or_else(|e| panic!("{e}"));
            assert!(!r.cells.contains(&(1, 2)), "{:?}", r.cells);
            assert!((r.cost - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12, "{}", r.cost);
        }
    }

    #[test]
    fn start_equals_goal_and_limits() {
        let g = grid(4, 4);
        let b = vec![false; 16];
        let p = SearchParams::default();
        let r = astar(&g, &b, None, (1, 1), (1, 1), &p, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((r.cells, r.cost, r.length, r.expansions), (vec![(1, 1)], 0.0, 0.0, vec![0]));
        let p1 = SearchParams { max_expansions: 1, ..p };
        assert_eq!(astar(&g, &b, None, (0, 0), (3, 3), &p1, None), Err(Error::ExpansionLimit { limit: 1 }));
        let flag = AtomicBool::new(true);
        assert_eq!(astar(&g, &b, None, (0, 0), (3, 3), &p, Some(&flag)), Err(Error::Cancelled { expansions: 0 }));
        assert!(matches!(astar(&g, &b[1..], None, (0, 0), (3, 3), &p, None), Err(Error::ShapeMismatch { .. })));
        assert!(matches!(astar(&g, &b, None, (0, 4), (3, 3), &p, None), Err(Error::InvalidParams { .. })));
    }
}
