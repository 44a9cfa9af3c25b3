//! Grid search: 8-connected moves without corner cutting, edge costs, heuristics,
//! A* and shared Multi-Heuristic A*.
//!
//! The graph: every free cell of a [`Grid`](crate::grid::Grid) (arrays row-major,
//! `[row, col] = [y, x]`) is a node; it links to its 8 neighbours, a diagonal move only
//! when both cells beside it are free (no corner cutting). A move of length `s` metres
//! (`r` straight, `r·√2` diagonal) into cell `v` costs `s·(1 + γ·G[v])` or `s + γ·G[v]`
//! ([`CostModel`]), with `G` the optional field (0 without one).
//!
//! Searches, all with the same arguments and errors:
//! - [`astar`]: optimal, Euclidean heuristic;
//! - [`mha_star`]: shared Multi-Heuristic A*, cost within `w1·w2` of optimal;
//! - [`dijkstra`]: optimal, no heuristic (an oracle and a baseline);
//! - [`endpoints`]: world points to start and goal cells, with optional snapping.
//!
//! Modules: `moves` (neighbourhood), `cost` (edge costs), `heuristic`,
//! `queue` (open lists), `table` (per-cell state and path read-back), `validate`,
//! and one per search.

mod astar;
mod cost;
mod dijkstra;
mod endpoints;
mod heuristic;
mod mha_star;
mod moves;
mod queue;
mod table;
mod validate;

pub use astar::astar;
pub use dijkstra::dijkstra;
pub use endpoints::endpoints;
pub use mha_star::mha_star;

/// How the field turns into edge cost. `s` is the step length (r or r·√2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CostModel {
    /// `c = s · (1 + γ·G[v])` (default; independent of resolution).
    #[default]
    Multiplicative,
    /// `c = s + γ·G[v]` (the paper prototype's form).
    Additive,
}

impl CostModel {
    /// Cost of a move of `step` metres into a cell of field value `field_v`, weight `gamma`.
    ///
    /// # Example
    /// ```
    /// use bimnav_core::search::CostModel;
    /// assert_eq!(CostModel::Multiplicative.edge_cost(2.0, 0.5, 3.0), 2.0 * (1.0 + 0.5 * 3.0));
    /// assert_eq!(CostModel::Additive.edge_cost(2.0, 0.5, 3.0), 2.0 + 0.5 * 3.0);
    /// ```
    #[inline(always)]
    pub fn edge_cost(self, step: f64, gamma: f64, field_v: f64) -> f64 {
        match self {
            CostModel::Multiplicative => step * (1.0 + gamma * field_v),
            CostModel::Additive => step + gamma * field_v,
        }
    }
}

/// Search parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchParams {
    /// Weight of the field in the edge cost, finite and >= 0 (per unit of field:
    /// dimensionless in the multiplicative form, metres in the additive one).
    pub gamma: f64,
    /// Edge-cost form.
    pub cost: CostModel,
    /// SMHA* inflation of each heuristic, finite and >= 1.
    pub w1: f64,
    /// SMHA* factor between inadmissible and anchor queues, finite and >= 1.
    pub w2: f64,
    /// Weight of the field in the default inadmissible heuristic `h0 + κ·G`: finite,
    /// at least 0, in metres per unit of field. A cell of field `G` looks `κ·G` metres
    /// farther from the goal than its straight-line distance. Default 1 m. It only steers
    /// SMHA*'s inadmissible queue (the `w1·w2` bound holds for any κ); a natural value is
    /// `γ` times the distance the path would still run through such a field.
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
    /// Total edge cost (sum of the edge costs along `cells`).
    pub cost: f64,
    /// Length in metres (sum of the step lengths).
    pub length: f64,
    /// Expansions per queue (one entry for A* and Dijkstra; anchor first for SMHA*).
    pub expansions: Vec<u64>,
}
