//! The exponential potential field (the paper's Equations 1-3) and its cached per-family model.
//!
//! For footprints `k` with gain `g_k >= 0` and cut-off `d_max_k >= 0` (metres), and a decay
//! length `λ > 0` (metres), the field on the grid is
//!
//! `G[i, j] = Σ_k g_k · exp(-D_k(i, j) / λ) · [D_k(i, j) < d_max_k]`
//!
//! where `D_k(i, j)` is the exact Euclidean distance (metres) from the centre of cell
//! `[i, j]` to the filled footprint `k` (0 inside or on it). Nothing is rasterised: every
//! visited cell gets its exact distance, and only cells that can lie within `d_max_k` of
//! footprint `k` are visited (its bounding box rounded by a disc of radius `d_max_k`).
//! Rows are computed in parallel bands; the sum over `k` runs in ascending order in every
//! cell, so the result does not depend on the number of threads.
//!
//! [`FieldModel`] caches the distances once so that new gains or cut-offs per family (a new
//! language prompt) cost only a sparse weighted sum.

mod bands;
mod falloff;
pub(crate) mod kernel;
mod model;

pub(crate) use bands::{rasterise, RowOp};
pub use model::FieldModel;

use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::{self, Grid};
use falloff::falloff;
use kernel::Prepared;

/// Check that every gain is finite and `>= 0`; `name` is the argument's name.
pub(crate) fn check_gains(name: &str, gains: &[f64]) -> Result<()> {
    match gains.iter().enumerate().find(|(_, g)| !(g.is_finite() && **g >= 0.0)) {
        Some((k, g)) => Err(Error::param(name, format!("{name}[{k}] = {g}; every gain must be a finite number >= 0"))),
        None => Ok(()),
    }
}

/// Check that every cut-off is finite and `>= 0` metres; `name` is the argument's name.
pub(crate) fn check_d_max(name: &str, d_max: &[f64]) -> Result<()> {
    match d_max.iter().enumerate().find(|(_, d)| !(d.is_finite() && **d >= 0.0)) {
        Some((k, d)) => Err(Error::param(name, format!("{name}[{k}] = {d}; every cut-off must be a finite distance >= 0 metres"))),
        None => Ok(()),
    }
}

/// Check the decay length `λ` (metres): finite and `> 0`.
pub(crate) fn check_decay(decay: f64) -> Result<()> {
    if decay.is_finite() && decay > 0.0 {
        Ok(())
    } else {
        Err(Error::param("decay", format!("must be a finite length > 0 metres, got {decay}")))
    }
}

/// Prepare every footprint for the fast distance kernel (errors name the footprint).
pub(crate) fn prepare_all(footprints: &[Footprint]) -> Result<Vec<Prepared>> {
    footprints.iter().enumerate().map(|(k, f)| Prepared::new(f, k)).collect()
}

/// `G[i, j] = Σ_k gains[k] · exp(-D_k / decay) · [D_k < d_max_k]`, row-major `ny*nx`.
///
/// `d_max` has length 1 (one value for all) or `footprints.len()`. `decay` is λ in metres.
/// Gains must be finite and `>= 0`, cut-offs finite and `>= 0` metres, `decay` finite and
/// `> 0` metres. The grid must fit in [`grid::DEFAULT_MAX_BYTES`] at 8 bytes per cell.
///
/// # Example
/// ```
/// use bimnav_core::{field::potential, Footprint, Grid};
/// let g = Grid::new([0.0, 0.0], 1.0, 1, 4).unwrap();
/// let wall = Footprint::new(&[vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]], 0).unwrap();
/// // Centres at x = 0.5 (inside), 1.5, 2.5, 3.5 -> D = 0, 0.5, 1.5, 2.5.
/// let f = potential(&g, &[wall], &[2.0], &[2.0], 1.0).unwrap();
/// assert_eq!(f[0], 2.0);
/// assert!((f[1] - 2.0 * (-0.5f64).exp()).abs() < 1e-15);
/// assert!((f[2] - 2.0 * (-1.5f64).exp()).abs() < 1e-15);
/// assert_eq!(f[3], 0.0); // beyond d_max
/// ```
pub fn potential(grid: &Grid, footprints: &[Footprint], gains: &[f64], d_max: &[f64], decay: f64) -> Result<Vec<f64>> {
    let n = footprints.len();
    if gains.len() != n {
        return Err(Error::ShapeMismatch { name: "gains".into(), got: vec![gains.len()], expected: vec![n] });
    }
    if !(d_max.len() == 1 || d_max.len() == n) {
        return Err(Error::ShapeMismatch { name: "d_max".into(), got: vec![d_max.len()], expected: vec![n.max(1)] });
    }
    check_gains("gains", gains)?;
    check_d_max("d_max", d_max)?;
    check_decay(decay)?;
    grid.check_alloc(8, grid::DEFAULT_MAX_BYTES)?;
    let prepared = prepare_all(footprints)?;
    let windows: Vec<_> = (0..n)
        .map(|k| {
            let c = if d_max.len() == 1 { d_max[0] } else { d_max[k] };
            if gains[k] == 0.0 || c == 0.0 { None } else { prepared[k].window(grid, c) }
        })
        .collect();
    let out = bands::rasterise(grid, 0.0f64, &windows, PotentialRows { grid, prepared: &prepared, gains, d_max, decay });
    Ok(out)
}

/// One row of one footprint's term of [`potential`].
struct PotentialRows<'a> {
    grid: &'a Grid,
    prepared: &'a [Prepared],
    gains: &'a [f64],
    d_max: &'a [f64],
    decay: f64,
}

impl bands::RowOp<f64> for PotentialRows<'_> {
    #[inline(always)]
    fn apply(&self, k: usize, i: usize, row: &mut [f64], s: &mut kernel::Scratch) {
        let p = &self.prepared[k];
        let c = if self.d_max.len() == 1 { self.d_max[0] } else { self.d_max[k] };
        let (g, decay) = (self.gains[k], self.decay);
        let Some((j0, j1)) = p.row_span(self.grid, i, c) else { return };
        p.row_distances(self.grid, i, j0, j1 - j0 + 1, s);
        for (o, &d) in row[j0..=j1].iter_mut().zip(&s.d) {
            let e = falloff(d, decay);
            *o += if d < c { g * e } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    fn square(x0: f64, y0: f64, s: f64) -> Footprint {
        Footprint::new(&[vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]], 0).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn matches_a_direct_loop() {
        let g = Grid::new([-1.0, -2.0], 0.1, 50, 60).unwrap_or_else(|e| panic!("{e}"));
        let tri = Footprint::new(&[vec![[2.0, 0.0], [3.5, 0.4], [2.2, 1.7]]], 1).unwrap_or_else(|e| panic!("{e}"));
        let fps = vec![square(0.0, 0.0, 1.0), tri, square(4.0, -1.5, 0.3)];
        let (gains, d_max, decay) = ([1.0, 2.5, 0.7], [1.5, 0.8, 3.0], 0.6);
        let f = potential(&g, &fps, &gains, &d_max, decay).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..g.ny {
            for j in 0..g.nx {
                let c = g.center(i, j);
                let mut want = 0.0;
                for k in 0..3 {
                    let d = fps[k].distance(&Point2::new(c[0], c[1]));
                    if d < d_max[k] {
                        want += gains[k] * (-d / decay).exp();
                    }
                }
                assert!((f[g.index(i, j)] - want).abs() <= 1e-12, "[{i}, {j}]");
            }
        }
    }

    /// The generic and the AVX2 compilations agree bit for bit (other tests running at the
    /// same time may take the generic path meanwhile, which is harmless by this very test).
    #[test]
    fn generic_and_avx2_paths_agree() {
        use std::sync::atomic::Ordering;
        let g = Grid::new([-1.0, -2.0], 0.07, 40, 50).unwrap_or_else(|e| panic!("{e}"));
        let tri = Footprint::new(&[vec![[0.2, -0.4], [1.5, 0.4], [0.2, 1.1]], vec![[1.0, -1.0], [1.3, -1.0], [1.3, -0.5], [1.0, -0.5]]], 1)
            .unwrap_or_else(|e| panic!("{e}"));
        let (s, c) = 0.6f64.sin_cos();
        let rot: Vec<[f64; 2]> = [[-0.4, -0.15], [0.4, -0.15], [0.4, 0.15], [-0.4, 0.15]].iter().map(|q| [0.3 + c * q[0] - s * q[1], 0.9 + s * q[0] + c * q[1]]).collect();
        let rot = Footprint::new(&[rot], 2).unwrap_or_else(|e| panic!("{e}"));
        let fps = vec![square(-0.5, -1.5, 0.8), tri, rot];
        let run = || {
            let f = potential(&g, &fps, &[1.0, 2.0, 2.0], &[1.2, 0.9, 0.9], 0.4).unwrap_or_else(|e| panic!("{e}"));
            let m = FieldModel::new(&g, &fps, &[0, 1, 1], 2, 1.2, 0.4).unwrap_or_else(|e| panic!("{e}"));
            let e = m.evaluate(&[1.0, 2.0], &[1.2, 0.9]).unwrap_or_else(|e| panic!("{e}"));
            let o = crate::occupancy::occupancy(&g, &fps, 0.1).unwrap_or_else(|e| panic!("{e}"));
            (f, e, o)
        };
        let fast = run();
        bands::FORCE_GENERIC.store(true, Ordering::Relaxed);
        let generic = run();
        bands::FORCE_GENERIC.store(false, Ordering::Relaxed);
        assert_eq!(fast, generic);
        assert_eq!(fast.0, fast.1);
    }

    #[test]
    fn validates_arguments() {
        let g = Grid::new([0.0, 0.0], 0.1, 10, 10).unwrap_or_else(|e| panic!("{e}"));
        let fps = vec![square(0.0, 0.0, 0.5), square(0.6, 0.6, 0.2)];
        let ok = |r: Result<Vec<f64>>| r.is_ok();
        assert!(ok(potential(&g, &fps, &[1.0, 1.0], &[1.0], 1.0)));
        assert!(ok(potential(&g, &fps, &[1.0, 1.0], &[1.0, 0.0], 1.0)));
        assert!(matches!(potential(&g, &fps, &[1.0], &[1.0], 1.0), Err(Error::ShapeMismatch { .. })));
        assert!(matches!(potential(&g, &fps, &[1.0, 1.0], &[1.0, 1.0, 1.0], 1.0), Err(Error::ShapeMismatch { .. })));
        let e = potential(&g, &fps, &[1.0, f64::NAN], &[1.0], 1.0);
        assert!(matches!(&e, Err(Error::InvalidParams { name, reason }) if name == "gains" && reason.contains("gains[1] = NaN")), "{e:?}");
        assert!(potential(&g, &fps, &[1.0, -0.1], &[1.0], 1.0).is_err());
        assert!(potential(&g, &fps, &[1.0, 1.0], &[-1.0], 1.0).is_err());
        assert!(potential(&g, &fps, &[1.0, 1.0], &[f64::INFINITY], 1.0).is_err());
        assert!(potential(&g, &fps, &[1.0, 1.0], &[1.0], 0.0).is_err());
        assert!(potential(&g, &fps, &[1.0, 1.0], &[1.0], f64::NAN).is_err());
        assert!(ok(potential(&g, &[], &[], &[1.0], 1.0)));
    }
}
