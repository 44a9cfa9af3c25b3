//! The one error type of the core. Every fallible function returns [`Result`].
//!
//! Each variant says what is wrong and, where it can, what the allowed values are,
//! so that the message can be shown to a user unchanged.

use thiserror::Error;

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A parameter is outside its allowed range (resolution <= 0, w1 < 1, NaN gain, ...).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParams {
        /// The parameter's name, as the user spells it.
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A footprint cannot be used: too few points, non-finite coordinates, self-intersection.
    #[error("invalid footprint #{index}: {reason}")]
    InvalidGeometry {
        /// Index of the footprint in the list the caller passed.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// An array has the wrong length or shape for the grid.
    #[error("`{name}` has shape {got:?}, expected {expected:?}")]
    ShapeMismatch {
        /// The argument's name.
        name: String,
        /// The shape that was passed.
        got: Vec<usize>,
        /// The shape the grid needs.
        expected: Vec<usize>,
    },
    /// The grid would need more memory than the limit allows; refused before allocating.
    #[error("grid of {ny} x {nx} cells would need {bytes} bytes, more than the limit of {limit} bytes; use a coarser resolution or a smaller area")]
    GridTooLarge {
        /// Rows.
        ny: usize,
        /// Columns.
        nx: usize,
        /// Bytes the request would need.
        bytes: u128,
        /// The limit in bytes.
        limit: u128,
    },
    /// The start point lies outside the grid.
    #[error("start ({x}, {y}) is outside the grid (x in [{xmin}, {xmax}), y in [{ymin}, {ymax}))")]
    StartOutOfBounds { x: f64, y: f64, xmin: f64, xmax: f64, ymin: f64, ymax: f64 },
    /// The goal point lies outside the grid.
    #[error("goal ({x}, {y}) is outside the grid (x in [{xmin}, {xmax}), y in [{ymin}, {ymax}))")]
    GoalOutOfBounds { x: f64, y: f64, xmin: f64, xmax: f64, ymin: f64, ymax: f64 },
    /// The start cell is blocked (and no free cell was found within the snap distance).
    #[error("start ({x}, {y}) is on blocked cell [{row}, {col}]; move it, or pass snap= to move it to the nearest free cell")]
    StartBlocked { x: f64, y: f64, row: usize, col: usize },
    /// The goal cell is blocked (and no free cell was found within the snap distance).
    #[error("goal ({x}, {y}) is on blocked cell [{row}, {col}]; move it, or pass snap= to move it to the nearest free cell")]
    GoalBlocked { x: f64, y: f64, row: usize, col: usize },
    /// The search space was exhausted without reaching the goal.
    #[error("no path from start to goal: the goal is not reachable through free cells ({expansions} cells expanded)")]
    NoPath { expansions: u64 },
    /// The expansion limit was hit before the goal was reached.
    #[error("search stopped after {limit} expansions (max_expansions) without reaching the goal")]
    ExpansionLimit { limit: u64 },
    /// The search was cancelled through its cancel flag.
    #[error("search cancelled after {expansions} expansions")]
    Cancelled { expansions: u64 },
}

/// Shorthand used across the core.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Build an [`Error::InvalidParams`].
    pub fn param(name: &str, reason: impl Into<String>) -> Self {
        Error::InvalidParams { name: name.to_string(), reason: reason.into() }
    }
}
