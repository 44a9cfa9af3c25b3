//! Conversions between numpy views and core types. Shapes and dtypes are checked here.

use bimnav_core::{Footprint, Grid};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{detach, to_pyerr};

/// Grid parameters as passed from Python: `(x0, y0, resolution, ny, nx)`.
pub type GridArgs = (f64, f64, f64, usize, usize);

/// Build and validate a core grid.
pub fn grid(py: Python<'_>, g: GridArgs) -> PyResult<Grid> {
    Grid::new([g.0, g.1], g.2, g.3, g.4).map_err(|e| to_pyerr(py, e))
}

/// A contiguous slice of a read-only 1D view, or a ValueError naming the argument.
pub fn slice1<'a, T: numpy::Element>(a: &'a PyReadonlyArray1<'_, T>, name: &str) -> PyResult<&'a [T]> {
    a.as_slice().map_err(|_| pyo3::exceptions::PyValueError::new_err(format!("`{name}` must be C-contiguous")))
}

/// A contiguous slice of a read-only 2D view of shape `(ny, nx)`.
pub fn slice2<'a, T: numpy::Element>(a: &'a PyReadonlyArray2<'_, T>, name: &str, grid: &Grid) -> PyResult<&'a [T]> {
    let shape = a.shape();
    if shape != [grid.ny, grid.nx] {
        return Err(to_pyerr(
            a.py(),
            bimnav_core::Error::ShapeMismatch { name: name.into(), got: shape.to_vec(), expected: vec![grid.ny, grid.nx] },
        ));
    }
    a.as_slice().map_err(|_| pyo3::exceptions::PyValueError::new_err(format!("`{name}` must be C-contiguous")))
}

/// Footprints packed flat: `coords` (M, 2) vertices, `ring_offsets` (R+1) into coords,
/// `part_offsets` (F+1) into rings. Footprint `k` owns rings `part_offsets[k]..part_offsets[k+1]`.
pub fn footprints(
    py: Python<'_>,
    coords: PyReadonlyArray2<'_, f64>,
    ring_offsets: PyReadonlyArray1<'_, i64>,
    part_offsets: PyReadonlyArray1<'_, i64>,
) -> PyResult<Vec<Footprint>> {
    if coords.shape()[1] != 2 {
        return Err(pyo3::exceptions::PyValueError::new_err("footprint coordinates must have shape (N, 2)"));
    }
    let c = coords.as_slice().map_err(|_| pyo3::exceptions::PyValueError::new_err("coords must be C-contiguous"))?;
    let ro = slice1(&ring_offsets, "ring_offsets")?;
    let po = slice1(&part_offsets, "part_offsets")?;
    detach(py, || build_footprints(c, ro, po))
}

fn build_footprints(c: &[f64], ro: &[i64], po: &[i64]) -> bimnav_core::Result<Vec<Footprint>> {
    let bad = |why: &str| bimnav_core::Error::param("footprints", why.to_string());
    let n_pts = (c.len() / 2) as i64;
    if ro.is_empty() || po.is_empty() || ro[0] != 0 || po[0] != 0 {
        return Err(bad("offsets must start at 0"));
    }
    if ro.windows(2).any(|w| w[1] < w[0]) || po.windows(2).any(|w| w[1] < w[0]) {
        return Err(bad("offsets must be non-decreasing"));
    }
    if *ro.last().unwrap_or(&0) != n_pts || *po.last().unwrap_or(&0) != (ro.len() as i64 - 1) {
        return Err(bad("offsets do not match the number of points / rings"));
    }
    let mut out = Vec::with_capacity(po.len() - 1);
    for k in 0..po.len() - 1 {
        let mut rings = Vec::new();
        for r in po[k] as usize..po[k + 1] as usize {
            let (a, b) = (ro[r] as usize, ro[r + 1] as usize);
            rings.push((a..b).map(|p| [c[2 * p], c[2 * p + 1]]).collect::<Vec<_>>());
        }
        out.push(Footprint::new(&rings, k)?);
    }
    Ok(out)
}
