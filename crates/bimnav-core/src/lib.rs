//! # bimnav-core
//!
//! The engine of bimnav, in pure Rust with no Python: it turns 2D footprints of building
//! elements into an exact exponential potential field on a regular grid, an occupancy map
//! for a round robot, and shortest or risk-aware paths found by A* and shared
//! Multi-Heuristic A* (SMHA*, Aine et al., IJRR 2016). It also measures paths: exact
//! minimum distance to obstacles (MDO) along the polyline and the field integral.
//!
//! Modules:
//! - [`grid`]: the grid contract (origin, resolution, `[row, col] = [y, x]`).
//! - [`geometry`]: footprints as filled polygons and exact distances with parry2d.
//! - [`field`]: the potential `G = Σ gain·exp(-D/λ)·[D < d_max]`, and a cached per-family
//!   model that re-weights without recomputing distances.
//! - [`occupancy`]: blocked cells for a robot of a given radius.
//! - [`search`]: moves, edge costs, heuristics, A* and SMHA*.
//! - [`metrics`]: clearance (MDO), mean vertex clearance, field integral.
//! - [`error`]: the one error enum.

pub mod error;
pub mod field;
pub mod geometry;
pub mod grid;
pub mod metrics;
pub mod occupancy;
pub mod search;

pub use error::{Error, Result};
pub use geometry::{Footprint, Ring};
pub use grid::Grid;
pub use nalgebra::Point2;
