//! The exponential potential field (the paper's Equations 1-3) and its cached per-family model.
//!
//! STUB: signatures fixed, bodies to be written.

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::Grid;

/// `G[i, j] = Σ_k gains[k] · exp(-D_k / decay) · [D_k < d_max_k]`, row-major `ny*nx`.
///
/// `d_max` has length 1 (one value for all) or `footprints.len()`. `decay` is λ in metres.
pub fn potential(grid: &Grid, footprints: &[Footprint], gains: &[f64], d_max: &[f64], decay: f64) -> Result<Vec<f64>> {
    let _ = (grid, footprints, gains, d_max, decay);
    Err(Error::param("potential", "not implemented yet"))
}

/// Per-object distances cached once, so that gains and reach can change without any
/// distance computation.
#[derive(Debug, Clone)]
pub struct FieldModel {
    _private: (),
}

impl FieldModel {
    /// Cache, for each footprint, the distances of the cells within `reach` metres.
    /// `groups[k]` is the family index (in `0..n_groups`) of footprint `k`.
    pub fn new(grid: &Grid, footprints: &[Footprint], groups: &[usize], n_groups: usize, reach: f64, decay: f64) -> Result<Self> {
        let _ = (grid, footprints, groups, n_groups, reach, decay);
        Err(Error::param("field_model", "not implemented yet"))
    }

    /// The field for per-group gains and per-group `d_max` (each `<= reach`).
    pub fn evaluate(&self, gains: &[f64], d_max: &[f64]) -> Result<Vec<f64>> {
        let _ = (gains, d_max);
        Err(Error::param("evaluate", "not implemented yet"))
    }
}
