//! Occupancy for a round robot: a cell is blocked iff `D(centre, any footprint) <= robot_radius`.
//!
//! `D` is the exact Euclidean distance (metres) from the cell centre to the filled footprint,
//! 0 inside or on its boundary, so with `robot_radius = 0` exactly the cells whose centres
//! lie in or on a footprint are blocked. Only cells within the footprint's bounding box grown
//! by the radius are visited, in parallel bands of rows, with the field's distance kernel.

use crate::error::{Error, Result};
use crate::field::kernel::{Prepared, Scratch, Window};
use crate::field::{prepare_all, RowOp};
use crate::geometry::Footprint;
use crate::grid::{self, Grid};

/// Blocked cells, row-major `ny*nx`.
///
/// `robot_radius` is in metres, finite and `>= 0`.
///
/// # Example
/// ```
/// use bimnav_core::{occupancy::occupancy, Footprint, Grid};
/// let g = Grid::new([0.0, 0.0], 1.0, 1, 4).unwrap();
/// let wall = Footprint::new(&[vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]], 0).unwrap();
/// // Centres at x = 0.5, 1.5, 2.5, 3.5 -> D = 0, 0.5, 1.5, 2.5.
/// assert_eq!(occupancy(&g, &[wall], 0.5).unwrap(), vec![true, true, false, false]);
/// ```
pub fn occupancy(grid: &Grid, footprints: &[Footprint], robot_radius: f64) -> Result<Vec<bool>> {
    if !(robot_radius.is_finite() && robot_radius >= 0.0) {
        return Err(Error::param("robot_radius", format!("must be a finite distance >= 0 metres, got {robot_radius}")));
    }
    grid.check_alloc(1, grid::DEFAULT_MAX_BYTES)?;
    let prepared = prepare_all(footprints)?;
    let windows: Vec<Option<Window>> = prepared.iter().map(|p| p.window(grid, robot_radius)).collect();
    let out = crate::field::rasterise(grid, false, &windows, BlockedRows { grid, prepared: &prepared, robot_radius });
    Ok(out)
}

/// One row of one footprint's blocked cells.
struct BlockedRows<'a> {
    grid: &'a Grid,
    prepared: &'a [Prepared],
    robot_radius: f64,
}

impl RowOp<bool> for BlockedRows<'_> {
    #[inline(always)]
    fn apply(&self, k: usize, i: usize, row: &mut [bool], s: &mut Scratch) {
        let p = &self.prepared[k];
        let Some((j0, j1)) = p.row_span(self.grid, i, self.robot_radius) else { return };
        p.row_distances(self.grid, i, j0, j1 - j0 + 1, s);
        for (o, &d) in row[j0..=j1].iter_mut().zip(&s.d) {
            *o |= d <= self.robot_radius;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    #[test]
    fn equals_a_direct_loop() {
        let g = Grid::new([-0.5, -0.5], 0.1, 40, 45).unwrap_or_else(|e| panic!("{e}"));
        let fps = vec![
            Footprint::new(&[vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0.0, 0.2]]], 0).unwrap_or_else(|e| panic!("{e}")),
            Footprint::new(&[vec![[2.0, 1.0], [3.0, 1.2], [2.4, 2.9], [2.3, 1.6]]], 1).unwrap_or_else(|e| panic!("{e}")),
        ];
        for radius in [0.0, 0.13, 0.5] {
            let occ = occupancy(&g, &fps, radius).unwrap_or_else(|e| panic!("{e}"));
            for i in 0..g.ny {
                for j in 0..g.nx {
                    let c = g.center(i, j);
                    let want = fps.iter().any(|f| f.distance(&Point2::new(c[0], c[1])) <= radius);
                    assert_eq!(occ[g.index(i, j)], want, "[{i}, {j}] r = {radius}");
                }
            }
        }
        assert!(!occupancy(&g, &[], 0.3).unwrap_or_else(|e| panic!("{e}")).contains(&true));
    }

    #[test]
    fn rejects_bad_radius() {
        let g = Grid::new([0.0, 0.0], 0.1, 4, 4).unwrap_or_else(|e| panic!("{e}"));
        assert!(occupancy(&g, &[], -0.1).is_err());
        assert!(occupancy(&g, &[], f64::NAN).is_err());
        assert!(occupancy(&g, &[], f64::INFINITY).is_err());
    }
}
