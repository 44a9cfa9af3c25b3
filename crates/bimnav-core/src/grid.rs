//! The grid contract: origin, resolution, shape, and the cell <-> world mapping.
//!
//! Arrays are row-major and indexed `[i, j] = [row, col] = [y, x]`. Cell `[i, j]`
//! has its centre at `(x0 + (j + 0.5)·r, y0 + (i + 0.5)·r)`. World units are metres.

use crate::error::{Error, Result};

/// Default memory budget for one grid-sized allocation set: 8 GiB.
pub const DEFAULT_MAX_BYTES: u128 = 8 << 30;

/// A regular 2D grid over the world plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// World coordinates (metres) of the lower-left corner of cell `[0, 0]`.
    pub origin: [f64; 2],
    /// Side of one square cell, metres.
    pub resolution: f64,
    /// Number of rows (y direction).
    pub ny: usize,
    /// Number of columns (x direction).
    pub nx: usize,
}

impl Grid {
    /// Make a grid, checking every parameter.
    ///
    /// # Example
    /// ```
    /// let g = bimnav_core::Grid::new([0.0, 0.0], 0.5, 4, 6).unwrap();
    /// assert_eq!(g.center(0, 0), [0.25, 0.25]);
    /// assert_eq!(g.cell_of(2.9, 1.1), Some((2, 5)));
    /// ```
    pub fn new(origin: [f64; 2], resolution: f64, ny: usize, nx: usize) -> Result<Self> {
        if !origin[0].is_finite() || !origin[1].is_finite() {
            return Err(Error::param("origin", format!("must be finite, got ({}, {})", origin[0], origin[1])));
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::param("resolution", format!("must be a finite number > 0 metres, got {resolution}")));
        }
        if ny == 0 || nx == 0 {
            return Err(Error::param("shape", format!("both sides must be >= 1, got ({ny}, {nx})")));
        }
        if ny > u32::MAX as usize || nx > u32::MAX as usize || (ny as u128) * (nx as u128) > u32::MAX as u128 {
            return Err(Error::GridTooLarge {
                ny,
                nx,
                bytes: (ny as u128) * (nx as u128) * 8,
                limit: (u32::MAX as u128) * 8,
            });
        }
        Ok(Grid { origin, resolution, ny, nx })
    }

    /// Number of cells.
    #[inline]
    pub fn len(&self) -> usize {
        self.ny * self.nx
    }

    /// Always false: a grid has at least one cell.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Refuse, before allocating, if `bytes_per_cell` bytes for every cell exceed `limit`.
    pub fn check_alloc(&self, bytes_per_cell: u128, limit: u128) -> Result<()> {
        let bytes = (self.len() as u128) * bytes_per_cell;
        if bytes > limit {
            return Err(Error::GridTooLarge { ny: self.ny, nx: self.nx, bytes, limit });
        }
        Ok(())
    }

    /// Flat row-major index of cell `[i, j]`.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        i * self.nx + j
    }

    /// `[i, j]` of a flat index.
    #[inline]
    pub fn cell(&self, idx: usize) -> (usize, usize) {
        (idx / self.nx, idx % self.nx)
    }

    /// World centre `[x, y]` of cell `[i, j]`.
    #[inline]
    pub fn center(&self, i: usize, j: usize) -> [f64; 2] {
        [
            self.origin[0] + (j as f64 + 0.5) * self.resolution,
            self.origin[1] + (i as f64 + 0.5) * self.resolution,
        ]
    }

    /// World bounds `(xmin, ymin, xmax, ymax)` of the whole grid.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        (
            self.origin[0],
            self.origin[1],
            self.origin[0] + self.nx as f64 * self.resolution,
            self.origin[1] + self.ny as f64 * self.resolution,
        )
    }

    /// The cell `(i, j)` that contains world point `(x, y)`, or `None` outside the grid
    /// (or for a non-finite point). Cells are half-open: `[x0 + j·r, x0 + (j+1)·r)`.
    #[inline]
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        let fj = ((x - self.origin[0]) / self.resolution).floor();
        let fi = ((y - self.origin[1]) / self.resolution).floor();
        if fi < 0.0 || fj < 0.0 || fi >= self.ny as f64 || fj >= self.nx as f64 {
            return None;
        }
        Some((fi as usize, fj as usize))
    }

    /// Inclusive row/column window `(i0, i1, j0, j1)` of the cells whose centres can lie
    /// within the world box `[xmin, xmax] x [ymin, ymax]`, clipped to the grid, or `None`
    /// when the box misses the grid.
    pub fn window(&self, xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Option<(usize, usize, usize, usize)> {
        let r = self.resolution;
        // centre_j = x0 + (j + 0.5) r  in [xmin, xmax]  <=>  j in [(xmin-x0)/r - 0.5, (xmax-x0)/r - 0.5]
        let j0 = ((xmin - self.origin[0]) / r - 0.5).ceil().max(0.0);
        let j1 = ((xmax - self.origin[0]) / r - 0.5).floor().min(self.nx as f64 - 1.0);
        let i0 = ((ymin - self.origin[1]) / r - 0.5).ceil().max(0.0);
        let i1 = ((ymax - self.origin[1]) / r - 0.5).floor().min(self.ny as f64 - 1.0);
        if !(j0 <= j1 && i0 <= i1) {
            return None;
        }
        Some((i0 as usize, i1 as usize, j0 as usize, j1 as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_params() {
        assert!(Grid::new([0.0, 0.0], 0.0, 1, 1).is_err());
        assert!(Grid::new([0.0, 0.0], f64::NAN, 1, 1).is_err());
        assert!(Grid::new([0.0, f64::INFINITY], 1.0, 1, 1).is_err());
        assert!(Grid::new([0.0, 0.0], 1.0, 0, 5).is_err());
        assert!(matches!(Grid::new([0.0, 0.0], 1.0, 1 << 20, 1 << 20), Err(Error::GridTooLarge { .. })));
    }

    #[test]
    fn mapping_round_trips() {
        let g = Grid::new([-1.0, 2.0], 0.1, 30, 40).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..30 {
            for j in 0..40 {
                let c = g.center(i, j);
                assert_eq!(g.cell_of(c[0], c[1]), Some((i, j)));
            }
        }
        assert_eq!(g.cell_of(-1.0001, 2.5), None);
        assert_eq!(g.cell_of(3.0, 2.5), None); // x = x0 + nx*r is outside (half-open)
    }

    #[test]
    fn window_covers_box() {
        let g = Grid::new([0.0, 0.0], 1.0, 10, 10).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.window(0.5, 0.5, 2.5, 1.5), Some((0, 1, 0, 2)));
        assert_eq!(g.window(-5.0, -5.0, -1.0, -1.0), None);
        assert_eq!(g.window(-5.0, -5.0, 50.0, 50.0), Some((0, 9, 0, 9)));
    }
}
