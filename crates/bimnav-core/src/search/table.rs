//! The per-cell search table shared by every search, and the path read back from it.
//!
//! The table is padded by one blocked cell on every side, so a neighbour lookup never
//! leaves the array and needs no bounds test on the grid's edge. Padded cell `[i, j]`
//! (grid row `i`, column `j`) sits at flat index `(i + 1)·(nx + 2) + (j + 1)`, which is
//! the cell id the open lists carry (a `u32`).
//!
//! Per cell, one byte of flags (with the parent direction in its top three bits) and
//! one `f64` cost-from-start `g`, read only once the `SEEN` flag is set.
//!
//! Because `g` is never read before it is written, its contents at the start of a search
//! do not matter. Each thread therefore keeps the buffers of its last search (up to
//! [`SPARE_MAX_CELLS`] cells) and the next search reuses them: `g` is neither allocated
//! nor cleared again, and only the flag bytes are rewritten from `blocked`. A short
//! search on a large grid then costs little more than that one pass over `blocked`.

use std::cell::RefCell;

use super::cost::EdgeCost;
use super::moves::{Moves, DI, DJ};
use super::PathResult;
use crate::error::{Error, Result};
use crate::grid::{Grid, DEFAULT_MAX_BYTES};

/// The cell is blocked (or is padding).
pub(crate) const BLOCKED: u8 = 1;
/// `g` and the parent direction are set.
pub(crate) const SEEN: u8 = 2;
/// SMHA*: the cell is in the anchor queue.
pub(crate) const OPEN0: u8 = 4;
/// Expanded (A*, Dijkstra), or expanded by the anchor queue (SMHA* `CLOSED_anchor`).
pub(crate) const CLOSED: u8 = 8;
/// SMHA*: expanded by an inadmissible queue (`CLOSED_inad`).
pub(crate) const CLOSED_INAD: u8 = 16;
/// The parent direction (the move that reached the cell) is stored in bits 5..8.
pub(crate) const PARENT_SHIFT: u32 = 5;
/// The flag bits, below the parent direction.
pub(crate) const FLAGS: u8 = (1 << PARENT_SHIFT) - 1;

/// Largest table (padded cells) whose buffers a thread keeps for its next search:
/// 4 Mi cells, 36 MiB.
pub(crate) const SPARE_MAX_CELLS: usize = 1 << 22;

/// Buffers of the last search on this thread, for reuse.
#[derive(Debug, Default)]
struct Spare {
    state: Vec<u8>,
    g: Vec<f64>,
}

thread_local! {
    static SPARE: RefCell<Spare> = RefCell::new(Spare::default());
}

/// Bytes the table needs per grid cell (flags + `g`), before padding.
pub(crate) const TABLE_BYTES_PER_CELL: u128 = 1 + 8;
/// Bytes one open-list entry takes; budgeted once per cell and queue.
pub(crate) const ENTRY_BYTES: u128 = 16;

/// Cells from start to goal, and the direction of the move into each cell after the first.
pub(crate) type Trace = (Vec<(usize, usize)>, Vec<usize>);

/// Flags and costs of every padded cell.
#[derive(Debug)]
pub(crate) struct SearchTable {
    /// Padded row length, `nx + 2`.
    pub width: usize,
    /// Flag byte of each padded cell.
    pub state: Vec<u8>,
    /// Cost from the start of each padded cell (valid when `SEEN`).
    g: Vec<f64>,
}

impl SearchTable {
    /// Build the table for `blocked` (validated), after checking that the table plus
    /// `queues` open lists fit in the memory budget.
    pub fn new(grid: &Grid, blocked: &[bool], queues: usize) -> Result<Self> {
        grid.check_alloc(TABLE_BYTES_PER_CELL + ENTRY_BYTES * queues as u128, DEFAULT_MAX_BYTES)?;
        let (ny, nx) = (grid.ny, grid.nx);
        let width = nx + 2;
        let cells = width * (ny + 2);
        if cells > u32::MAX as usize {
            let bytes = cells as u128 * TABLE_BYTES_PER_CELL;
            return Err(Error::GridTooLarge { ny, nx, bytes, limit: u32::MAX as u128 * TABLE_BYTES_PER_CELL });
        }
        let spare = SPARE
            .try_with(|s| s.try_borrow_mut().map(|mut s| std::mem::take(&mut *s)).unwrap_or_default())
            .unwrap_or_default();
        let (mut state, mut g) = (spare.state, spare.g);
        state.clear();
        state.resize(cells, BLOCKED);
        for (i, row) in blocked.chunks_exact(nx).enumerate() {
            let at = (i + 1) * width + 1;
            for (dst, &b) in state[at..at + nx].iter_mut().zip(row) {
                *dst = b as u8; // == BLOCKED when blocked
            }
        }
        if g.len() < cells {
            g = vec![0.0; cells]; // contents are never read before written
        }
        Ok(SearchTable { width, state, g })
    }

    /// Padded flat index (the cell id) of grid cell `(i, j)`.
    #[inline(always)]
    pub fn pid(&self, i: u32, j: u32) -> usize {
        (i as usize + 1) * self.width + j as usize + 1
    }

    /// Padded `(row, col)` of padded flat index `p`; the grid cell is one less in each.
    #[inline(always)]
    pub fn padded_coords(&self, p: usize) -> (u32, u32) {
        let (p, w) = (p as u32, self.width as u32);
        (p / w, p % w)
    }

    /// Bit `d` set when the neighbour of padded cell `p` in direction `d` is free.
    #[cfg(test)]
    pub fn free_bits(&self, p: usize) -> u8 {
        self.neighbour_bits(p, 0).0
    }

    /// Two masks over the 8 directions from padded cell `p`: neighbours that are free
    /// (not blocked), and neighbours with any of the `flags` bits set. No branches.
    #[inline(always)]
    pub fn neighbour_bits(&self, p: usize, flags: u8) -> (u8, u8) {
        let w = self.width;
        let s = &self.state[p - w - 1..p + w + 2];
        let c = w + 1; // `p` inside the window
        let b = [s[c + 1], s[c + w], s[c - 1], s[c - w], s[c + w + 1], s[c + w - 1], s[c - w - 1], s[c - w + 1]];
        let (mut free, mut hit) = (0u8, 0u8);
        for (d, &x) in b.iter().enumerate() {
            free |= (!x & BLOCKED) << d;
            hit |= ((x & flags != 0) as u8) << d;
        }
        (free, hit)
    }

    /// Cost from the start of padded cell `p` (meaningful once reached).
    #[inline(always)]
    pub fn g(&self, p: usize) -> f64 {
        self.g[p]
    }

    /// True when cost `g` is lower than that of padded cell `q` with flags `sq`, or `q`
    /// was never reached.
    #[inline(always)]
    pub fn improves(&self, q: usize, sq: u8, g: f64) -> bool {
        sq & SEEN == 0 || g < self.g[q]
    }

    /// Record that padded cell `q` was reached with cost `g` (>= 0) by the move `d`.
    #[inline(always)]
    pub fn reach(&mut self, q: usize, flags: u8, g: f64, d: u32) {
        self.g[q] = g;
        self.state[q] = (flags & FLAGS) | SEEN | ((d as u8) << PARENT_SHIFT);
    }

    /// Follow parent directions from `goal` back to `start`; returns the cells from start
    /// to goal and, for each cell after the first, the move that entered it.
    pub fn trace(&self, start: (usize, usize), goal: (usize, usize)) -> Result<Trace> {
        let mut cells = vec![goal];
        let mut dirs = Vec::new();
        let (mut i, mut j) = goal;
        let limit = self.state.len();
        while (i, j) != start {
            let s = self.state[self.pid(i as u32, j as u32)];
            if s & SEEN == 0 || dirs.len() > limit {
                return Err(Error::param("search", format!("internal error: broken parent chain at cell ({i}, {j})")));
            }
            let d = (s >> PARENT_SHIFT) as usize;
            i = (i as i64 - DI[d] as i64) as usize;
            j = (j as i64 - DJ[d] as i64) as usize;
            cells.push((i, j));
            dirs.push(d);
        }
        cells.reverse();
        dirs.reverse();
        Ok((cells, dirs))
    }

    /// The path from `start` to `goal` with its cost and length summed in path order.
    pub fn path<C: EdgeCost>(
        &self,
        nx: usize,
        start: (usize, usize),
        goal: (usize, usize),
        moves: &Moves,
        cost: C,
        expansions: Vec<u64>,
    ) -> Result<PathResult> {
        let (cells, dirs) = self.trace(start, goal)?;
        let (mut c, mut length) = (0.0, 0.0);
        for (&(i, j), &d) in cells[1..].iter().zip(&dirs) {
            c += cost.cost(moves.step[d], i * nx + j);
            length += moves.step[d];
        }
        Ok(PathResult { cells, cost: c, length, expansions })
    }
}

impl Drop for SearchTable {
    /// Hand the buffers to this thread's next search, unless they are too large to keep.
    fn drop(&mut self) {
        if self.g.len() <= SPARE_MAX_CELLS {
            let (state, g) = (std::mem::take(&mut self.state), std::mem::take(&mut self.g));
            let _ = SPARE.try_with(|s| {
                if let Ok(mut s) = s.try_borrow_mut() {
                    *s = Spare { state, g };
                }
            });
        }
    }
}

/// The answer when start and goal coincide: one cell, cost 0.
pub(crate) fn trivial(start: (usize, usize), queues: usize) -> PathResult {
    PathResult { cells: vec![start], cost: 0.0, length: 0.0, expansions: vec![0; queues] }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::cost::Uniform;

    #[test]
    fn padding_and_free_bits() {
        let g = Grid::new([0.0, 0.0], 1.0, 2, 3).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(SearchTable::new(&g, &[false; 6], 1 << 30), Err(Error::GridTooLarge { .. })));
        // row 0: free blocked free ; row 1: free free free
        let b = [false, true, false, false, false, false];
        let t = SearchTable::new(&g, &b, 1).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(t.width, 5);
        assert_eq!(t.state.len(), 20);
        assert_eq!(t.state[t.pid(0, 1)], BLOCKED);
        assert_eq!(t.padded_coords(t.pid(1, 2)), (2, 3));
        // from (0,0): E blocked, N free, W/S padding, NE free, others padding
        assert_eq!(t.free_bits(t.pid(0, 0)), 0b0001_0010);
        // from (1,1): E, W, S(0,1 blocked) -> E,W free; S blocked; SW (0,0) free, SE (0,2) free
        assert_eq!(t.free_bits(t.pid(1, 1)), 0b1100_0101);
    }

    #[test]
    fn buffers_are_reused_without_stale_flags() {
        let g = Grid::new([0.0, 0.0], 1.0, 3, 3).unwrap_or_else(|e| panic!("{e}"));
        let mut t = SearchTable::new(&g, &[false; 9], 1).unwrap_or_else(|e| panic!("{e}"));
        let q = t.pid(1, 1);
        t.reach(q, 0, 7.0, 3);
        t.state[q] |= CLOSED;
        drop(t);
        // Same thread, smaller grid: flags come only from `blocked`, nothing is SEEN.
        let g2 = Grid::new([0.0, 0.0], 1.0, 2, 2).unwrap_or_else(|e| panic!("{e}"));
        let t = SearchTable::new(&g2, &[false, true, false, false], 1).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(t.state.len(), 16);
        assert!(t.state.iter().all(|&s| s == 0 || s == BLOCKED));
        assert_eq!(t.state[t.pid(0, 1)], BLOCKED);
        assert!(t.improves(t.pid(1, 1), t.state[t.pid(1, 1)], 1e300));
    }

    #[test]
    fn trace_follows_parents() {
        let g = Grid::new([0.0, 0.0], 1.0, 3, 3).unwrap_or_else(|e| panic!("{e}"));
        let mut t = SearchTable::new(&g, &[false; 9], 1).unwrap_or_else(|e| panic!("{e}"));
        let p = t.pid(0, 0);
        t.reach(p, 0, 0.0, 0);
        let q = t.pid(1, 1);
        t.reach(q, 0, 2f64.sqrt(), 4); // NE from (0,0)
        assert!(!t.improves(q, t.state[q], 5.0));
        let q2 = t.pid(1, 2);
        t.reach(q2, 0, 2f64.sqrt() + 1.0, 0); // E from (1,1)
        let sq = t.state[q];
        assert!(!t.improves(q, sq, 2.0) && t.improves(q, sq, 1.0) && t.g(q) == 2f64.sqrt());
        let m = Moves::new(t.width, 3, 1.0);
        let r = t.path(3, (0, 0), (1, 2), &m, Uniform, vec![3]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.cells, vec![(0, 0), (1, 1), (1, 2)]);
        assert!((r.cost - (1.0 + 2f64.sqrt())).abs() < 1e-12);
        assert_eq!(r.length, r.cost);
        assert!(t.trace((0, 0), (2, 2)).is_err(), "unseen cell");
        assert_eq!(trivial((1, 1), 2).expansions, vec![0, 0]);
    }
}
