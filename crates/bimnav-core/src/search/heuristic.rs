//! Heuristics: estimates, in metres of cost, of what remains from a cell to the goal.
//!
//! - [`Euclid`]: `h(v) = |centre(v) − centre(goal)|`. Every edge costs at least its step
//!   length (see [`cost`](super::cost)), so this is admissible and consistent for both
//!   cost models. A* and the SMHA* anchor use it.
//! - [`Zero`]: `h = 0`, which turns the best-first search into Dijkstra's algorithm.
//! - [`Inadmissible`]: the SMHA* guide heuristics. `FieldAware` is
//!   `h(v) = h_euclid(v) + κ·G[v]`: a cell with field value `G` looks `κ·G` metres
//!   farther from the goal than it is, which steers the queue away from high-field
//!   (close to obstacles, risky) regions. `Table` reads a caller-supplied array.
//!
//! All are computed on the fly from the cell's `(row, col)`: no grid-sized allocation.

/// A heuristic A* can use: cheap, evaluated at every push.
///
/// Cells are given as `(row, col)` in whatever frame the goal was given in (the searches
/// use the padded frame of their table, shifted by one row and one column).
pub(crate) trait Heuristic: Copy {
    /// Estimate from cell `(i, j)` to the goal, metres of cost.
    fn h(&self, i: u32, j: u32) -> f64;
}

/// Straight-line distance between cell centres, metres.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Euclid {
    gi: f64,
    gj: f64,
    r: f64,
}

impl Euclid {
    /// Distance to goal cell `goal = (row, col)` on a grid of cell side `r` metres
    /// (`|Δcentre| = r·|Δ(row, col)|`).
    pub fn new(goal: (usize, usize), r: f64) -> Self {
        Euclid { gi: goal.0 as f64, gj: goal.1 as f64, r }
    }
}

impl Heuristic for Euclid {
    #[inline(always)]
    fn h(&self, i: u32, j: u32) -> f64 {
        let di = i as f64 - self.gi;
        let dj = j as f64 - self.gj;
        self.r * (di * di + dj * dj).sqrt()
    }
}

/// `h = 0` (Dijkstra).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Zero;

impl Heuristic for Zero {
    #[inline(always)]
    fn h(&self, _i: u32, _j: u32) -> f64 {
        0.0
    }
}

/// One SMHA* inadmissible heuristic, evaluated from the Euclidean value `h0` of the same
/// cell and its flat (row-major, unpadded) index `v`.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Inadmissible<'a> {
    /// The Euclidean distance itself (used when nothing else is given: weighted A*).
    Euclid,
    /// `h0 + κ·G[v]`, `κ` in metres per unit of field.
    FieldAware { field: &'a [f64], kappa: f64 },
    /// A caller-supplied array, metres.
    Table(&'a [f64]),
}

impl Inadmissible<'_> {
    /// The heuristic value at cell `v`, whose Euclidean value is `h0`.
    #[inline(always)]
    pub fn h(&self, h0: f64, v: usize) -> f64 {
        match *self {
            Inadmissible::Euclid => h0,
            Inadmissible::FieldAware { field, kappa } => h0 + kappa * field[v],
            Inadmissible::Table(t) => t[v],
        }
    }
}

/// The guide heuristics of SMHA*: `h0 + κ·G` when a field is given, then each of `extra`;
/// the Euclidean one alone when neither is given.
pub(crate) fn inadmissible_set<'a>(field: Option<&'a [f64]>, kappa: f64, extra: &[&'a [f64]]) -> Vec<Inadmissible<'a>> {
    let mut hs = Vec::with_capacity(1 + extra.len());
    if let Some(field) = field {
        hs.push(Inadmissible::FieldAware { field, kappa });
    }
    hs.extend(extra.iter().map(|&t| Inadmissible::Table(t)));
    if hs.is_empty() {
        hs.push(Inadmissible::Euclid);
    }
    hs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euclid_is_centre_distance_in_metres() {
        let h = Euclid::new((2, 3), 0.5);
        assert_eq!(h.h(2, 3), 0.0);
        assert!((h.h(5, 7) - 0.5 * 5.0).abs() < 1e-12);
        assert_eq!(Zero.h(9, 9), 0.0);
    }

    #[test]
    fn inadmissible_set_defaults() {
        let field = [0.0, 3.0];
        let extra = [1.0, 2.0];
        let hs = inadmissible_set(None, 1.0, &[]);
        assert!(matches!(hs[..], [Inadmissible::Euclid]));
        let hs = inadmissible_set(Some(&field), 2.0, &[&extra]);
        assert_eq!(hs.len(), 2);
        assert_eq!(hs[0].h(1.5, 1), 1.5 + 2.0 * 3.0);
        assert_eq!(hs[1].h(1.5, 1), 2.0);
        let hs = inadmissible_set(None, 2.0, &[&extra]);
        assert!(matches!(hs[..], [Inadmissible::Table(_)]));
    }
}
