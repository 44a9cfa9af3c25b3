//! Edge costs: what a move into cell `v` costs, given the step length and the field.
//!
//! With step length `s` (metres), field value `G[v]` (dimensionless, >= 0) and weight
//! `γ >= 0`:
//! - [`CostModel::Multiplicative`]: `c = s · (1 + γ·G[v])`,
//! - [`CostModel::Additive`]: `c = s + γ·G[v]`.
//!
//! Without a field, or with `γ = 0`, `c = s` (both forms agree exactly). Every cost is at
//! least the step length, so the Euclidean distance to the goal is a consistent heuristic.
//!
//! The searches are generic over [`EdgeCost`] and monomorphised once per form by
//! [`with_cost!`](crate::search::cost), so the hot loop carries no branch on the model.

use super::{CostModel, SearchParams};

/// The cost of a move of length `step` metres into flat cell `v` (row-major, unpadded).
pub(crate) trait EdgeCost: Copy {
    /// Cost of the move, in metres-equivalent.
    fn cost(&self, step: f64, v: usize) -> f64;

    /// True when every move costs its step length (no field).
    const UNIFORM: bool = false;
}

/// No field: the cost is the step length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Uniform;

impl EdgeCost for Uniform {
    const UNIFORM: bool = true;

    #[inline(always)]
    fn cost(&self, step: f64, _v: usize) -> f64 {
        step
    }
}

/// `c = s · (1 + γ·G[v])`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Multiplicative<'a> {
    pub field: &'a [f64],
    pub gamma: f64,
}

impl EdgeCost for Multiplicative<'_> {
    #[inline(always)]
    fn cost(&self, step: f64, v: usize) -> f64 {
        CostModel::Multiplicative.edge_cost(step, self.gamma, self.field[v])
    }
}

/// `c = s + γ·G[v]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Additive<'a> {
    pub field: &'a [f64],
    pub gamma: f64,
}

impl EdgeCost for Additive<'_> {
    #[inline(always)]
    fn cost(&self, step: f64, v: usize) -> f64 {
        CostModel::Additive.edge_cost(step, self.gamma, self.field[v])
    }
}

/// The edge cost chosen by `field` and `params`, before monomorphisation.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Selected<'a> {
    Uniform(Uniform),
    Multiplicative(Multiplicative<'a>),
    Additive(Additive<'a>),
}

/// Pick the edge cost for `field` and `params` (already validated).
pub(crate) fn select<'a>(field: Option<&'a [f64]>, params: &SearchParams) -> Selected<'a> {
    match field {
        Some(field) if params.gamma > 0.0 => match params.cost {
            CostModel::Multiplicative => Selected::Multiplicative(Multiplicative { field, gamma: params.gamma }),
            CostModel::Additive => Selected::Additive(Additive { field, gamma: params.gamma }),
        },
        _ => Selected::Uniform(Uniform),
    }
}

/// Run `$body` with `$c` bound to the concrete [`EdgeCost`] for `$field` and `$params`.
macro_rules! with_cost {
    ($field:expr, $params:expr, |$c:ident| $body:expr) => {
        match $crate::search::cost::select($field, $params) {
            $crate::search::cost::Selected::Uniform($c) => $body,
            $crate::search::cost::Selected::Multiplicative($c) => $body,
            $crate::search::cost::Selected::Additive($c) => $body,
        }
    };
}
pub(crate) use with_cost;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_follow_the_formulas() {
        let field = [0.0, 2.0];
        let m = Multiplicative { field: &field, gamma: 0.5 };
        let a = Additive { field: &field, gamma: 0.5 };
        assert_eq!(m.cost(1.5, 0), 1.5);
        assert_eq!(m.cost(1.5, 1), 1.5 * (1.0 + 0.5 * 2.0));
        assert_eq!(a.cost(1.5, 1), 1.5 + 0.5 * 2.0);
        assert_eq!(Uniform.cost(0.7, 1), 0.7);
    }

    #[test]
    fn select_falls_back_to_uniform() {
        let field = [1.0];
        let p = SearchParams::default();
        assert!(matches!(select(None, &p), Selected::Uniform(_)));
        assert!(matches!(select(Some(&field), &p), Selected::Uniform(_)), "gamma = 0");
        let p = SearchParams { gamma: 2.0, ..p };
        assert!(matches!(select(Some(&field), &p), Selected::Multiplicative(_)));
        let p = SearchParams { cost: CostModel::Additive, ..p };
        assert!(matches!(select(Some(&field), &p), Selected::Additive(_)));
    }
}
