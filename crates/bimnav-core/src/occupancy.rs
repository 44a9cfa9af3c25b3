//! Occupancy for a round robot: a cell is blocked iff `D(centre, any footprint) <= robot_radius`.
//!
//! STUB: signatures fixed, bodies to be written.

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::Grid;

/// Blocked cells, row-major `ny*nx`.
pub fn occupancy(grid: &Grid, footprints: &[Footprint], robot_radius: f64) -> Result<Vec<bool>> {
    let _ = (grid, footprints, robot_radius);
    Err(Error::param("occupancy", "not implemented yet"))
}
