//! Bindings for `bimnav_core::{field, occupancy}`: potential, occupancy, FieldModel.

use bimnav_core::field::FieldModel as CoreModel;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{self, GridArgs};
use crate::errors::detach;
use crate::footprints::FootprintSet;

fn reshape<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>, ny: usize, nx: usize) -> PyResult<Bound<'py, PyArray2<T>>> {
    PyArray1::from_vec(py, v).reshape([ny, nx])
}

/// The exponential potential field `Σ gain·exp(-D/decay)·[D < d_max]`, shape (ny, nx).
#[pyfunction]
pub fn potential<'py>(
    py: Python<'py>,
    grid: GridArgs,
    footprints: &FootprintSet,
    gains: PyReadonlyArray1<'_, f64>,
    d_max: PyReadonlyArray1<'_, f64>,
    decay: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let g = convert::grid(py, grid)?;
    let fps = footprints.inner.clone();
    let (gs, dm) = (convert::slice1(&gains, "gains")?, convert::slice1(&d_max, "d_max")?);
    let out = detach(py, || bimnav_core::field::potential(&g, &fps, gs, dm, decay))?;
    reshape(py, out, g.ny, g.nx)
}

/// Blocked cells for a round robot: `D <= robot_radius`, shape (ny, nx) bool.
#[pyfunction]
pub fn occupancy<'py>(py: Python<'py>, grid: GridArgs, footprints: &FootprintSet, robot_radius: f64) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let g = convert::grid(py, grid)?;
    let fps = footprints.inner.clone();
    let out = detach(py, || bimnav_core::occupancy::occupancy(&g, &fps, robot_radius))?;
    reshape(py, out, g.ny, g.nx)
}

/// Per-object distances cached once; `evaluate` re-weights without any distance computation.
#[pyclass(module = "bimnav._bimnav")]
pub struct FieldModel {
    inner: CoreModel,
    ny: usize,
    nx: usize,
    grid: bimnav_core::Grid,
}

#[pymethods]
impl FieldModel {
    #[new]
    fn new(py: Python<'_>, grid: GridArgs, footprints: &FootprintSet, groups: PyReadonlyArray1<'_, i64>, n_groups: usize, reach: f64, decay: f64) -> PyResult<Self> {
        let g = convert::grid(py, grid)?;
        let fps = footprints.inner.clone();
        let groups: Vec<usize> = convert::slice1(&groups, "groups")?
            .iter()
            .map(|&x| usize::try_from(x).unwrap_or(usize::MAX))
            .collect();
        let inner = detach(py, || CoreModel::new(&g, &fps, &groups, n_groups, reach, decay))?;
        Ok(FieldModel { inner, ny: g.ny, nx: g.nx, grid: g })
    }

    /// Field for per-group gains and per-group d_max (each <= reach).
    fn evaluate<'py>(&self, py: Python<'py>, gains: PyReadonlyArray1<'_, f64>, d_max: PyReadonlyArray1<'_, f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (gs, dm) = (convert::slice1(&gains, "gains")?, convert::slice1(&d_max, "d_max")?);
        let m = &self.inner;
        let out = detach(py, || m.evaluate(gs, dm))?;
        reshape(py, out, self.ny, self.nx)
    }

    /// Add a dynamic object (footprint 0 of `footprint`) in `group`; returns its id.
    fn add_object(&mut self, py: Python<'_>, footprint: &FootprintSet, group: usize) -> PyResult<usize> {
        let f = footprint
            .inner
            .first()
            .cloned()
            .ok_or_else(|| pyo3::exceptions::PyValueError::new_err("add_object needs one footprint"))?;
        let m = &mut self.inner;
        detach(py, || m.add_object(&f, group))
    }

    /// Remove object `id`.
    fn remove_object(&mut self, py: Python<'_>, id: usize) -> PyResult<()> {
        let m = &mut self.inner;
        detach(py, || m.remove_object(id))
    }

    /// Add (sign=+1) or subtract (sign=-1) object `id`'s contribution to `field` in place.
    fn apply_object(&self, py: Python<'_>, id: usize, field: &Bound<'_, PyArray2<f64>>, gain: f64, d_max: f64, sign: f64) -> PyResult<()> {
        let mut rw = field.try_readwrite()?;
        let s = rw.as_slice_mut().map_err(|_| pyo3::exceptions::PyValueError::new_err("field must be C-contiguous"))?;
        if s.len() != self.grid.len() {
            return Err(crate::errors::to_pyerr(
                py,
                bimnav_core::Error::ShapeMismatch { name: "field".into(), got: vec![s.len()], expected: vec![self.ny, self.nx] },
            ));
        }
        let m = &self.inner;
        detach(py, || m.apply_object(id, s, gain, d_max, sign))
    }

    /// Add a new (empty) group; returns its index.
    fn add_group(&mut self) -> usize {
        self.inner.add_group()
    }

    #[getter]
    fn n_groups(&self) -> usize {
        self.inner.n_groups()
    }
}
