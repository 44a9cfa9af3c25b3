//! pyo3 bindings for bimnav-core, built by maturin as the private module `bimnav._bimnav`.
//!
//! Each function only converts: it takes read-only numpy views, checks shapes and dtypes,
//! calls one core function with the GIL released (`errors::detach`, which also turns panics
//! into `RuntimeError` and core errors into `bimnav` exceptions), and returns numpy arrays
//! that own the core's buffers (no copy). The public, documented API is `bimnav.Grid` in
//! `python/bimnav/grid.py`.

use pyo3::prelude::*;

mod convert;
mod errors;
mod field;
mod footprints;
mod metrics;
mod search;

#[pymodule]
fn _bimnav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<footprints::FootprintSet>()?;
    m.add_class::<field::FieldModel>()?;
    m.add_class::<search::CancelToken>()?;
    m.add_function(wrap_pyfunction!(field::potential, m)?)?;
    m.add_function(wrap_pyfunction!(field::occupancy, m)?)?;
    m.add_function(wrap_pyfunction!(search::plan, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::clearance, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::vertex_clearances, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::field_integral, m)?)?;
    Ok(())
}
