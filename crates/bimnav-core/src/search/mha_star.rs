//! Shared Multi-Heuristic A* (SMHA*; Aine, Swaminathan, Narayanan, Hwang, Likhachev,
//! "Multi-Heuristic A*", IJRR 2016, Algorithm 2).
//!
//! One table of `g` values and parents is shared by `n + 1` open lists:
//! - the anchor `OPEN_0`, keyed `g + w1·h_euclid` (consistent), and
//! - `n` inadmissible lists `OPEN_i`, keyed `g + w1·h_i`, where `h_i` may be anything
//!   non-negative (see [`heuristic`](super::heuristic)).
//!
//! Round-robin over `i = 1..n`: if `OPEN_i.minkey <= w2·OPEN_0.minkey`, stop when
//! `g(goal) <= OPEN_i.minkey`, else expand the top of `OPEN_i` (into `CLOSED_inad`);
//! otherwise do the same with the anchor (into `CLOSED_anchor`). Expanding a cell
//! removes it from every list. A successor whose `g` improves goes into `OPEN_0` unless
//! it is in `CLOSED_anchor`, and into each `OPEN_i` unless it is in `CLOSED_anchor` or
//! `CLOSED_inad` or `key_i > w2·key_0`. The returned path costs at most `w1·w2` times the
//! optimum; with `w1 = w2 = 1` it is optimal.
//!
//! Lists are binary heaps with lazy deletion. A cell's newest entry in a list always has
//! its smallest key there (its `g` only falls), so an entry at the top is live when:
//! - in `OPEN_0`, the cell's `OPEN0` flag is set (set on insertion, cleared on expansion);
//! - in `OPEN_i`, the cell is in neither closed set (it is never re-inserted after).
//!
//! Two shortcuts keep the anchor cheap when the inadmissible queues do the work (they
//! leave a stale anchor entry behind for every cell they expand). The anchor's top is
//! cleaned only when its key decides the branch: a stale top only lowers the anchor's
//! min key, so if `OPEN_i` wins against it, it wins against the true minimum too. And
//! when stale entries outnumber the live cells, the anchor is compacted in one linear
//! pass instead of popping them one by one. Neither changes which cell is expanded.

use super::astar::cancelled;
use super::cost::{with_cost, EdgeCost};
use super::heuristic::{inadmissible_set, Euclid, Heuristic, Inadmissible};
use super::moves::{allowed, Moves, DI, DJ};
use super::queue::{Entry, MinHeap};
use super::table::{trivial, SearchTable, CLOSED, CLOSED_INAD, OPEN0};
use super::{validate, PathResult, SearchParams};
use crate::error::{Error, Result};
use crate::grid::Grid;
use std::sync::atomic::AtomicBool;

/// The anchor is compacted only once it holds at least this many entries.
const COMPACT_MIN: usize = 1 << 12;

/// Shared Multi-Heuristic A*: anchor Euclidean, plus `h0 + κ·G` (when a field is given)
/// and each of `extra` (row-major `ny*nx` arrays, metres).
///
/// Inadmissible queues, in order: `h_euclid + κ·G` when `field` is `Some`
/// (`κ = params.kappa`, metres per unit of field: a cell with field `G` looks `κ·G`
/// metres farther from the goal), then one per array of `extra` (each `grid.len()`
/// long, finite, >= 0, metres). With no field and no extra array, the Euclidean distance
/// is the single inadmissible heuristic (weighted A* with weight `w1·w2`).
///
/// Guarantee: the returned cost is at most `w1·w2` times the optimal cost; with
/// `w1 = w2 = 1` it is optimal whatever the inadmissible heuristics.
/// `expansions` has `1 + n` entries, anchor first; `max_expansions` counts them together.
/// Errors as [`astar`](super::astar), plus [`Error::InvalidParams`] for `w1 < 1`,
/// `w2 < 1`, `kappa < 0` (or non-finite) and bad `extra` values, and
/// [`Error::ShapeMismatch`] for a wrongly sized `extra` array.
///
/// # Example
/// ```
/// use bimnav_core::{Grid, search::{astar, mha_star, SearchParams}};
/// let g = Grid::new([0.0, 0.0], 1.0, 20, 20).unwrap();
/// let blocked = vec![false; 400];
/// let field: Vec<f64> = (0..400).map(|k| ((k * 7) % 11) as f64 / 10.0).collect();
/// let p = SearchParams { gamma: 1.0, w1: 1.5, w2: 2.0, ..SearchParams::default() };
/// let best = astar(&g, &blocked, Some(&field), (0, 0), (19, 19), &p, None).unwrap();
/// let m = mha_star(&g, &blocked, Some(&field), (0, 0), (19, 19), &p, &[], None).unwrap();
/// assert!(m.cost <= 1.5 * 2.0 * best.cost);
/// assert_eq!(m.expansions.len(), 2); // anchor, h0 + κ·G
/// ```
#[allow(clippy::too_many_arguments)]
pub fn mha_star(
    grid: &Grid,
    blocked: &[bool],
    field: Option<&[f64]>,
    start: (usize, usize),
    goal: (usize, usize),
    params: &SearchParams,
    extra: &[&[f64]],
    cancel: Option<&AtomicBool>,
) -> Result<PathResult> {
    validate::blocked(grid, blocked)?;
    if let Some(f) = field {
        validate::grid_array(grid, "field", f)?;
    }
    validate::gamma(params)?;
    validate::mha_weights(params)?;
    for (k, h) in extra.iter().enumerate() {
        validate::grid_array(grid, &format!("extra[{k}]"), h)?;
    }
    validate::end_cell(grid, blocked, start, validate::End::Start)?;
    validate::end_cell(grid, blocked, goal, validate::End::Goal)?;
    let hs = inadmissible_set(field, params.kappa, extra);
    if start == goal {
        return Ok(trivial(start, 1 + hs.len()));
    }
    with_cost!(field, params, |c| smha(grid, blocked, start, goal, c, &hs, params, cancel))
}

/// The SMHA* loop on validated inputs with `start != goal`.
#[allow(clippy::too_many_arguments)]
fn smha<C: EdgeCost>(
    grid: &Grid,
    blocked: &[bool],
    start: (usize, usize),
    goal: (usize, usize),
    cost: C,
    hs: &[Inadmissible<'_>],
    params: &SearchParams,
    cancel: Option<&AtomicBool>,
) -> Result<PathResult> {
    let n = hs.len();
    let mut t = SearchTable::new(grid, blocked, 1 + n)?;
    let nx = grid.nx;
    let moves = Moves::new(t.width, nx, grid.resolution);
    let h0 = Euclid::new((goal.0 + 1, goal.1 + 1), grid.resolution); // padded frame
    let (w1, w2, max) = (params.w1, params.w2, params.max_expansions);
    let mut open: Vec<MinHeap> = (0..=n).map(|_| MinHeap::with_capacity(4096)).collect();
    let mut counts = vec![0u64; n + 1];
    let mut total: u64 = 0;

    let ps = t.pid(start.0 as u32, start.1 as u32);
    t.reach(ps, t.state[ps] | OPEN0, 0.0, 0);
    let hs0 = h0.h(start.0 as u32 + 1, start.1 as u32 + 1);
    open[0].push(Entry::new(w1 * hs0, 0.0, ps as u32));
    for (k, h) in hs.iter().enumerate() {
        open[k + 1].push(Entry::new(w1 * h.h(hs0, start.0 * nx + start.1), 0.0, ps as u32));
    }
    let pgoal = t.pid(goal.0 as u32, goal.1 as u32);
    let mut g_goal = f64::INFINITY;
    let mut round = 1;
    let limit = if max == 0 { u64::MAX } else { max };
    // Cells flagged OPEN0, and the anchor size at which its stale entries are dropped
    // in one linear pass (cells expanded by inadmissible queues leave them behind).
    let mut live0: usize = 1;
    let mut compact_at: usize = COMPACT_MIN;

    loop {
        // Live top of OPEN_round.
        let qi = &mut open[round];
        while let Some(e) = qi.peek() {
            if t.state[e.id() as usize] & (CLOSED | CLOSED_INAD) == 0 {
                break;
            }
            qi.pop();
        }
        let mi = qi.min_key();
        // A stale anchor top only lowers OPEN_0's min key, so `mi <= w2·(that key)`
        // implies `mi <= w2·OPEN_0.minkey`: clean the anchor only when the test fails.
        // (`mi` finite: an empty OPEN_i never wins, even against an empty anchor.)
        let q = if mi < f64::INFINITY && mi <= w2 * open[0].min_key() {
            round
        } else {
            let a = &mut open[0];
            if a.len() > compact_at.max(2 * live0) {
                a.compact(|e| t.state[e.id() as usize] & OPEN0 != 0);
                compact_at = 2 * a.len() + COMPACT_MIN;
            }
            while let Some(e) = a.peek() {
                if t.state[e.id() as usize] & OPEN0 != 0 {
                    break;
                }
                a.pop();
            }
            if a.peek().is_none() {
                // Every cell in an OPEN_i is also in OPEN_0: nothing is left anywhere.
                return Err(Error::NoPath { expansions: total });
            }
            if mi <= w2 * a.min_key() {
                round
            } else {
                0
            }
        };
        round = if round == n { 1 } else { round + 1 };
        if g_goal <= open[q].min_key() {
            return t.path(nx, start, goal, &moves, cost, counts);
        }
        if total >= limit {
            return Err(Error::ExpansionLimit { limit: max });
        }
        if cancelled(cancel, total) {
            return Err(Error::Cancelled { expansions: total });
        }
        let Some(e) = open[q].pop() else {
            return Err(Error::NoPath { expansions: total });
        };
        counts[q] += 1;
        total += 1;

        // ExpandState: out of every list, into the closed set of queue `q`.
        let p = e.id() as usize;
        live0 -= (t.state[p] & OPEN0 != 0) as usize;
        t.state[p] = (t.state[p] & !OPEN0) | if q == 0 { CLOSED } else { CLOSED_INAD };
        let gu = t.g(p);
        let (pi, pj) = t.padded_coords(p);
        let u = (pi as usize - 1) * nx + (pj as usize - 1);
        let mut m = allowed(t.neighbour_bits(p, 0).0);
        while m != 0 {
            let d = m.trailing_zeros() as usize;
            m &= m - 1;
            let s = (p as isize + moves.off[d]) as usize;
            let v = (u as isize + moves.grid_off[d]) as usize;
            let ng = gu + cost.cost(moves.step[d], v);
            let ss = t.state[s];
            if !t.improves(s, ss, ng) {
                continue;
            }
            if s == pgoal {
                g_goal = ng;
            }
            if ss & CLOSED != 0 {
                t.reach(s, ss, ng, d as u32); // better g and parent, but never reopened
                continue;
            }
            live0 += (ss & OPEN0 == 0) as usize;
            t.reach(s, ss | OPEN0, ng, d as u32);
            let hv = h0.h((pi as i32 + DI[d]) as u32, (pj as i32 + DJ[d]) as u32);
            let k0 = ng + w1 * hv;
            open[0].push(Entry::new(k0, ng, s as u32));
            if ss & CLOSED_INAD == 0 {
                let lim = w2 * k0;
                for (k, h) in hs.iter().enumerate() {
                    let ki = ng + w1 * h.h(hv, v);
                    if ki <= lim {
                        open[k + 1].push(Entry::new(ki, ng, s as u32));
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::astar;

    fn grid(n: usize) -> Grid {
        Grid::new([0.0, 0.0], 0.5, n, n).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A wall across the middle with one gap, and a bumpy field.
    fn map(n: usize) -> (Vec<bool>, Vec<f64>) {
        let mut b = vec![false; n * n];
        for j in 0..n - 2 {
            b[(n / 2) * n + j] = true;
        }
        let f = (0..n * n).map(|k| ((k * 37) % 13) as f64 / 4.0).collect();
        (b, f)
    }

    #[test]
    fn unit_weights_are_optimal_and_weights_bound_the_cost() {
        let g = grid(16);
        let (b, f) = map(16);
        for gamma in [0.0, 0.7] {
            let p = SearchParams { gamma, ..SearchParams::default() };
            let best = astar(&g, &b, Some(&f), (0, 0), (15, 0), &p, None).unwrap_or_else(|e| panic!("{e}"));
            let m = mha_star(&g, &b, Some(&f), (0, 0), (15, 0), &p, &[], None).unwrap_or_else(|e| panic!("{e}"));
            assert!((m.cost - best.cost).abs() <= 1e-9 * best.cost, "{} vs {}", m.cost, best.cost);
            let pw = SearchParams { w1: 2.0, w2: 1.5, ..p };
            let rev: Vec<f64> = f.iter().map(|x| 10.0 - x).collect();
            let m = mha_star(&g, &b, Some(&f), (0, 0), (15, 0), &pw, &[&rev], None).unwrap_or_else(|e| panic!("{e}"));
            assert!(m.cost <= 3.0 * best.cost + 1e-9);
            assert_eq!(m.expansions.len(), 3);
        }
    }

    #[test]
    fn no_field_no_extra_is_weighted_astar() {
        let g = grid(12);
        let (b, _) = map(12);
        let p = SearchParams { w1: 1.0, w2: 1.0, ..SearchParams::default() };
        let m = mha_star(&g, &b, None, (0, 0), (11, 0), &p, &[], None).unwrap_or_else(|e| panic!("{e}"));
        let a = astar(&g, &b, None, (0, 0), (11, 0), &p, None).unwrap_or_else(|e| panic!("{e}"));
        assert!((m.cost - a.cost).abs() <= 1e-9 * a.cost);
        assert_eq!(m.expansions.len(), 2);
    }

    #[test]
    fn sealed_goal_with_a_guide_heuristic_is_no_path() {
        // row 2: # # G #   the goal's only free neighbour, (1, 1), is diagonal
        // row 1: . . # S   across two blocked sides: unreachable.
        // row 0: # . . .
        let g = Grid::new([0.0, 0.0], 1.0, 3, 4).unwrap_or_else(|e| panic!("{e}"));
        let b = [true, false, false, false, false, false, true, false, true, true, false, true];
        let guide: Vec<f64> = (0..12).map(|k| (k * 5 % 7) as f64).collect();
        let p = SearchParams::default();
        let r = mha_star(&g, &b, None, (1, 3), (2, 2), &p, &[&guide], None);
        assert!(matches!(r, Err(Error::NoPath { .. })), "{r:?}");
    }

    #[test]
    fn errors_and_trivial() {
        let g = grid(6);
        let mut b = vec![false; 36];
        for j in 0..6 {
            b[3 * 6 + j] = true; // full wall
        }
        let p = SearchParams::default();
        assert!(matches!(mha_star(&g, &b, None, (0, 0), (5, 5), &p, &[], None), Err(Error::NoPath { .. })));
        let r = mha_star(&g, &b, None, (1, 1), (1, 1), &p, &[], None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((r.cost, r.expansions), (0.0, vec![0, 0]));
        for bad in [SearchParams { w1: 0.5, ..p }, SearchParams { w2: f64::INFINITY, ..p }, SearchParams { kappa: -1.0, ..p }] {
            assert!(matches!(mha_star(&g, &b, None, (0, 0), (1, 1), &bad, &[], None), Err(Error::InvalidParams { .. })));
        }
        let short = vec![0.0; 35];
        assert!(matches!(mha_star(&g, &b, None, (0, 0), (1, 1), &p, &[&short], None), Err(Error::ShapeMismatch { .. })));
        let neg = vec![-1.0; 36];
        assert!(matches!(mha_star(&g, &b, None, (0, 0), (1, 1), &p, &[&neg], None), Err(Error::InvalidParams { .. })));
        let p1 = SearchParams { max_expansions: 3, ..p };
        assert_eq!(mha_star(&g, &[false; 36], None, (0, 0), (5, 5), &p1, &[], None), Err(Error::ExpansionLimit { limit: 3 }));
        let flag = AtomicBool::new(true);
        assert_eq!(mha_star(&g, &b, None, (0, 0), (1, 1), &p, &[], Some(&flag)), Err(Error::Cancelled { expansions: 0 }));
    }
}
