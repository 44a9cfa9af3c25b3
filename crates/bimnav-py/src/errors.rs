//! Mapping of core errors onto the Python hierarchy in `bimnav._errors`, and the one helper
//! that releases the GIL, catches panics and maps errors.

use bimnav_core::Error;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Name of the `bimnav._errors` class for a core error.
fn class_name(e: &Error) -> &'static str {
    match e {
        Error::InvalidParams { .. } => "InvalidParamsError",
        Error::InvalidGeometry { .. } => "GeometryError",
        Error::ShapeMismatch { .. } => "ShapeError",
        Error::GridTooLarge { .. } => "GridTooLargeError",
        Error::StartOutOfBounds { .. } => "StartOutOfBoundsError",
        Error::GoalOutOfBounds { .. } => "GoalOutOfBoundsError",
        Error::StartBlocked { .. } => "StartBlockedError",
        Error::GoalBlocked { .. } => "GoalBlockedError",
        Error::NoPath { .. } => "NoPathError",
        Error::ExpansionLimit { .. } => "ExpansionLimitError",
        Error::Cancelled { .. } => "CancelledError",
    }
}

/// Turn a core error into the matching `bimnav` exception.
pub fn to_pyerr(py: Python<'_>, e: Error) -> PyErr {
    let msg = e.to_string();
    match py.import("bimnav._errors").and_then(|m| m.getattr(class_name(&e))) {
        Ok(cls) => match cls.call1((msg.clone(),)) {
            Ok(inst) => PyErr::from_value(inst),
            Err(err) => err,
        },
        Err(_) => PyValueError::new_err(msg),
    }
}

/// Run `f` with the GIL released; a panic becomes a `RuntimeError` (never an abort) and a
/// core error becomes its `bimnav` exception.
pub fn detach<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: FnOnce() -> bimnav_core::Result<T> + Send,
    T: Send,
{
    let out = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match out {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_pyerr(py, e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(PyRuntimeError::new_err(format!("internal error in bimnav core (please report): {what}")))
        }
    }
}
