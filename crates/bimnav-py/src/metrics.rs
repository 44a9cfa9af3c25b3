//! Bindings for `bimnav_core::metrics`.

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{self, GridArgs};
use crate::errors::detach;
use crate::footprints::FootprintSet;

fn points(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 2]>> {
    if a.shape()[1] != 2 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!("points must have shape (N, 2), got {:?}", a.shape())));
    }
    let s = a.as_slice().map_err(|_| pyo3::exceptions::PyValueError::new_err("points must be C-contiguous"))?;
    Ok(s.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

/// Exact minimum distance from the polyline to any footprint (MDO).
#[pyfunction]
pub fn clearance(py: Python<'_>, points_xy: PyReadonlyArray2<'_, f64>, footprints: &FootprintSet) -> PyResult<f64> {
    let p = points(&points_xy)?;
    let fps = footprints.inner.clone();
    detach(py, || bimnav_core::metrics::clearance(&p, &fps))
}

/// Distance from each vertex to the nearest footprint.
#[pyfunction]
pub fn vertex_clearances<'py>(py: Python<'py>, points_xy: PyReadonlyArray2<'_, f64>, footprints: &FootprintSet) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = points(&points_xy)?;
    let fps = footprints.inner.clone();
    let v = detach(py, || bimnav_core::metrics::vertex_clearances(&p, &fps))?;
    Ok(PyArray1::from_vec(py, v))
}

/// `Σ s·G[v]` over the moves of a cell path.
#[pyfunction]
pub fn field_integral(py: Python<'_>, grid: GridArgs, field: PyReadonlyArray2<'_, f64>, rows: PyReadonlyArray1<'_, i64>, cols: PyReadonlyArray1<'_, i64>) -> PyResult<f64> {
    let g = convert::grid(py, grid)?;
    let f = convert::slice2(&field, "field", &g)?;
    let (r, c) = (convert::slice1(&rows, "rows")?, convert::slice1(&cols, "cols")?);
    if r.len() != c.len() || r.iter().chain(c).any(|&x| x < 0) {
        return Err(pyo3::exceptions::PyValueError::new_err("cells must be (N, 2) non-negative [row, col] pairs"));
    }
    let cells: Vec<(usize, usize)> = r.iter().zip(c).map(|(&i, &j)| (i as usize, j as usize)).collect();
    detach(py, || bimnav_core::metrics::field_integral(&g, f, &cells))
}
