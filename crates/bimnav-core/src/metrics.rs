//! Path metrics: exact clearance (the paper's MDO), vertex clearances, field integral.
//!
//! STUB: signatures fixed, bodies to be written.

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::Grid;

/// Exact minimum distance from the polyline `points` to any footprint (continuous along
/// segments). `f64::INFINITY` when there are no footprints.
pub fn clearance(points: &[[f64; 2]], footprints: &[Footprint]) -> Result<f64> {
    let _ = (points, footprints);
    Err(Error::param("clearance", "not implemented yet"))
}

/// Distance from each vertex to the nearest footprint.
pub fn vertex_clearances(points: &[[f64; 2]], footprints: &[Footprint]) -> Result<Vec<f64>> {
    let _ = (points, footprints);
    Err(Error::param("vertex_clearances", "not implemented yet"))
}

/// `Σ s·G[v]` over the moves of a cell path, `s` the step length in metres.
pub fn field_integral(grid: &Grid, field: &[f64], cells: &[(usize, usize)]) -> Result<f64> {
    let _ = (grid, field, cells);
    Err(Error::param("field_integral", "not implemented yet"))
}
