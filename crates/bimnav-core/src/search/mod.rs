//! Grid search: 8-connected moves without corner cutting, edge costs, heuristics,
//! A* and shared Multi-Heuristic A*.
//!
//! STUB: signatures fixed, bodies to be written.

use crate::error::{Error, Result};
use crate::grid::Grid;
use std::sync::atomic::AtomicBool;

/// How the field turns into edge cost. `s` is the step length (r or r·√2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CostModel {
    /// `c = s · (1 + γ·G[v])` (default; independent of resolution).
    #[default]
    Multiplicative,
    /// `c = s + γ·G[v]` (the paper prototype's form).
    Additive,
}

/// Search parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchParams {
    /// Weight of the field in the edge cost, >= 0.
    pub gamma: f64,
    /// Edge-cost form.
    pub cost: CostModel,
    /// SMHA* inflation of each heuristic, >= 1.
    pub w1: f64,
    /// SMHA* factor between inadmissible and anchor queues, >= 1.
    pub w2: f64,
    /// Weight of the field in the default inadmissible heuristic `h0 + κ·G`, >= 0.
    pub kappa: f64,
    /// Stop with `ExpansionLimit` after this many expansions (all queues). 0 = no limit.
    pub max_expansions: u64,
}

impl Default for SearchParams {
    fn default() -> Self {
        SearchParams { gamma: 0.0, cost: CostModel::Multiplicative, w1: 1.0, w2: 1.0, kappa: 1.0, max_expansions: 0 }
    }
}

/// A found path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathResult {
    /// Cells `(row, col)` from start to goal inclusive.
    pub cells: Vec<(usize, usize)>,
    /// Total edge cost.
    pub cost: f64,
    /// Length in metres.
    pub length: f64,
    /// Expansions per queue (one entry for A* and Dijkstra; anchor first for SMHA*).
    pub expansions: Vec<u64>,
}

/// Optimal search with the Euclidean heuristic.
pub fn astar(grid: &Grid, blocked: &[bool], field: Option<&[f64]>, start: (usize, usize), goal: (usize, usize), params: &SearchParams, cancel: Option<&AtomicBool>) -> Result<PathResult> {
    let _ = (grid, blocked, field, start, goal, params, cancel);
    Err(Error::param("astar", "not implemented yet"))
}

/// Shared Multi-Heuristic A*: anchor Euclidean, plus `h0 + κ·G` (when a field is given)
/// and each of `extra` (row-major `ny*nx` arrays, metres).
#[allow(clippy::too_many_arguments)]
pub fn mha_star(grid: &Grid, blocked: &[bool], field: Option<&[f64]>, start: (usize, usize), goal: (usize, usize), params: &SearchParams, extra: &[&[f64]], cancel: Option<&AtomicBool>) -> Result<PathResult> {
    let _ = (grid, blocked, field, start, goal, params, extra, cancel);
    Err(Error::param("mha_star", "not implemented yet"))
}

/// Dijkstra's algorithm on the same graph (an oracle).
pub fn dijkstra(grid: &Grid, blocked: &[bool], field: Option<&[f64]>, start: (usize, usize), goal: (usize, usize), params: &SearchParams, cancel: Option<&AtomicBool>) -> Result<PathResult> {
    let _ = (grid, blocked, field, start, goal, params, cancel);
    Err(Error::param("dijkstra", "not implemented yet"))
}

/// Map world start and goal to free cells: out of bounds or blocked is an error, unless
/// `snap` (metres) is given, in which case a blocked point moves to the nearest free cell
/// (by centre distance) within `snap`.
pub fn endpoints(grid: &Grid, blocked: &[bool], start: [f64; 2], goal: [f64; 2], snap: Option<f64>) -> Result<((usize, usize), (usize, usize))> {
    let _ = (grid, blocked, start, goal, snap);
    Err(Error::param("endpoints", "not implemented yet"))
}
