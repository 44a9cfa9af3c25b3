//! `FootprintSet`: validated core footprints built once from packed numpy arrays and reused
//! by every call (field, occupancy, metrics).

use bimnav_core::Footprint;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use std::sync::Arc;

use crate::convert;

/// A validated, immutable list of footprints (shared, cheap to clone).
#[pyclass(module = "bimnav._bimnav", frozen)]
pub struct FootprintSet {
    pub inner: Arc<Vec<Footprint>>,
}

#[pymethods]
impl FootprintSet {
    /// Build from packed arrays: `coords` (M, 2) float64, `ring_offsets` (R+1) int64 into
    /// coords, `part_offsets` (F+1) int64 into rings.
    #[new]
    fn new(
        py: Python<'_>,
        coords: PyReadonlyArray2<'_, f64>,
        ring_offsets: PyReadonlyArray1<'_, i64>,
        part_offsets: PyReadonlyArray1<'_, i64>,
    ) -> PyResult<Self> {
        Ok(FootprintSet { inner: Arc::new(convert::footprints(py, coords, ring_offsets, part_offsets)?) })
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Bounds `(xmin, ymin, xmax, ymax)` of footprint `k`.
    fn aabb(&self, k: usize) -> PyResult<(f64, f64, f64, f64)> {
        let f = self
            .inner
            .get(k)
            .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("footprint index {k} out of range")))?;
        Ok((f.aabb[0], f.aabb[1], f.aabb[2], f.aabb[3]))
    }

    /// Exact distances from each point of `points` (N, 2) to footprint `k`.
    fn distances<'py>(&self, py: Python<'py>, k: usize, points: PyReadonlyArray2<'_, f64>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let f = self
            .inner
            .get(k)
            .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("footprint index {k} out of range")))?
            .clone();
        let p = points.as_slice().map_err(|_| pyo3::exceptions::PyValueError::new_err("points must be C-contiguous"))?;
        let out: Vec<f64> = py.detach(|| {
            p.chunks_exact(2).map(|q| f.distance(&bimnav_core::Point2::new(q[0], q[1]))).collect()
        });
        Ok(numpy::PyArray1::from_vec(py, out))
    }
}
