//! Bindings for `bimnav_core::search`: one `plan` entry point and a cancel token.

use bimnav_core::search::{self, CostModel, SearchParams};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::convert::{self, GridArgs};
use crate::errors::{detach, to_pyerr};

/// A flag that stops a running search from another thread.
#[pyclass(module = "bimnav._bimnav", frozen)]
#[derive(Default)]
pub struct CancelToken {
    flag: Arc<AtomicBool>,
}

#[pymethods]
impl CancelToken {
    #[new]
    fn new() -> Self {
        Self::default()
    }
    /// Ask every search using this token to stop (raises CancelledError there).
    fn cancel(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }
    /// Clear the flag so the token can be reused.
    fn reset(&self) {
        self.flag.store(false, Ordering::Relaxed);
    }
    #[getter]
    fn cancelled(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }
}

/// Result tuple: (cells (N,2) int64, cost, length, expansions list).
type PlanOut<'py> = (Bound<'py, numpy::PyArray2<i64>>, f64, f64, Vec<u64>, (usize, usize), (usize, usize));

/// Map endpoints, then run `planner` ("astar", "mha", "dijkstra").
#[pyfunction]
#[pyo3(signature = (grid, blocked, field, start, goal, planner, gamma, cost, w1, w2, kappa, extra, snap, max_expansions, cancel))]
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    py: Python<'py>,
    grid: GridArgs,
    blocked: PyReadonlyArray2<'_, bool>,
    field: Option<PyReadonlyArray2<'_, f64>>,
    start: (f64, f64),
    goal: (f64, f64),
    planner: &str,
    gamma: f64,
    cost: &str,
    w1: f64,
    w2: f64,
    kappa: f64,
    extra: Vec<PyReadonlyArray2<'_, f64>>,
    snap: Option<f64>,
    max_expansions: u64,
    cancel: Option<&CancelToken>,
) -> PyResult<PlanOut<'py>> {
    let g = convert::grid(py, grid)?;
    let b = convert::slice2(&blocked, "blocked", &g)?;
    let f = match &field {
        Some(a) => Some(convert::slice2(a, "field", &g)?),
        None => None,
    };
    let hs = extra.iter().map(|a| convert::slice2(a, "heuristics", &g)).collect::<PyResult<Vec<_>>>()?;
    let cost = match cost {
        "multiplicative" => CostModel::Multiplicative,
        "additive" => CostModel::Additive,
        other => return Err(to_pyerr(py, bimnav_core::Error::param("cost", format!("must be 'multiplicative' or 'additive', got {other:?}")))),
    };
    let params = SearchParams { gamma, cost, w1, w2, kappa, max_expansions };
    let flag = cancel.map(|c| c.flag.clone());
    let planner = planner.to_string();
    let (res, s, t) = detach(py, || {
        let (s, t) = search::endpoints(&g, b, [start.0, start.1], [goal.0, goal.1], snap)?;
        let c = flag.as_deref();
        let res = match planner.as_str() {
            "astar" => search::astar(&g, b, f, s, t, &params, c),
            "mha" => search::mha_star(&g, b, f, s, t, &params, &hs, c),
            "dijkstra" => search::dijkstra(&g, b, f, s, t, &params, c),
            other => Err(bimnav_core::Error::param("planner", format!("must be 'astar', 'mha' or 'dijkstra', got {other:?}"))),
        }?;
        Ok((res, s, t))
    })?;
    let n = res.cells.len();
    let flat: Vec<i64> = res.cells.iter().flat_map(|&(i, j)| [i as i64, j as i64]).collect();
    let cells = PyArray1::from_vec(py, flat).reshape([n, 2])?;
    Ok((cells, res.cost, res.length, res.expansions, s, t))
}
