//! pyo3 bindings for bimnav-core. Built by maturin as `bimnav._bimnav`.
use pyo3::prelude::*;

#[pymodule]
fn _bimnav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
