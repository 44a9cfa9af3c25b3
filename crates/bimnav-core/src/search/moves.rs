//! The 8-neighbourhood: move directions, step lengths, and the no-corner-cutting rule.
//!
//! Directions are numbered so that the four straight moves come first and diagonal
//! `4 + k` lies between straight moves `k` and `(k + 1) % 4`:
//!
//! | d | 0 | 1 | 2 | 3 | 4 | 5 | 6 | 7 |
//! |---|---|---|---|---|---|---|---|---|
//! | Δrow (Δy) | 0 | +1 | 0 | −1 | +1 | +1 | −1 | −1 |
//! | Δcol (Δx) | +1 | 0 | −1 | 0 | +1 | −1 | −1 | +1 |
//!
//! A straight move is `r` metres long, a diagonal one `r·√2`. A diagonal move is allowed
//! only if both orthogonally adjacent cells it passes between are free, so a path never
//! squeezes through the shared corner of two blocked cells.

/// Row offset of each direction.
pub(crate) const DI: [i32; 8] = [0, 1, 0, -1, 1, 1, -1, -1];
/// Column offset of each direction.
pub(crate) const DJ: [i32; 8] = [1, 0, -1, 0, 1, -1, -1, 1];

/// The two straight directions a diagonal direction `4 + k` passes between.
#[cfg(test)]
pub(crate) const DIAGONAL_SIDES: [(usize, usize); 4] = [(0, 1), (1, 2), (2, 3), (3, 0)];

/// Step length in metres of each direction for cell side `r` metres.
#[inline]
pub(crate) fn step_lengths(r: f64) -> [f64; 8] {
    let d = r * std::f64::consts::SQRT_2;
    [r, r, r, r, d, d, d, d]
}

/// Direction index of the move `(di, dj)`, or `None` if it is not one of the 8 moves.
#[cfg(test)]
pub(crate) fn direction(di: i64, dj: i64) -> Option<usize> {
    (0..8).find(|&d| DI[d] as i64 == di && DJ[d] as i64 == dj)
}

/// The moves allowed from a cell, as a bit mask over directions, given `free`: bit `d`
/// set when the neighbour in direction `d` exists and is not blocked.
///
/// Straight moves need only their target free; diagonal `4 + k` also needs straight
/// neighbours `k` and `(k + 1) % 4` free (no corner cutting).
#[inline(always)]
pub(crate) fn allowed(free: u8) -> u8 {
    let o = free & 0x0F;
    // bit k of `sides` = straight k and straight (k+1)%4 both free
    let sides = (o & (o >> 1) & 0b0111) | (((o >> 3) & o & 1) << 3);
    o | (free & (sides << 4))
}

/// Precomputed neighbour offsets in two flat row-major layouts (the padded search table
/// and the caller's grid-sized arrays) and step lengths.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moves {
    /// Flat index offset of each direction in rows `width` cells long (the table).
    pub off: [isize; 8],
    /// Flat index offset of each direction in rows `nx` cells long (field, heuristics).
    pub grid_off: [isize; 8],
    /// Step length of each direction, metres.
    pub step: [f64; 8],
}

impl Moves {
    /// Offsets for table rows `width` long, grid rows `nx` long, cells of side `r` metres.
    pub fn new(width: usize, nx: usize, r: f64) -> Self {
        let offsets = |w: usize| {
            let mut off = [0isize; 8];
            for (d, o) in off.iter_mut().enumerate() {
                *o = DI[d] as isize * w as isize + DJ[d] as isize;
            }
            off
        };
        Moves { off: offsets(width), grid_off: offsets(nx), step: step_lengths(r) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference rule written the slow way.
    fn allowed_slow(free: u8) -> u8 {
        let f = |d: usize| free & (1 << d) != 0;
        let mut m = 0u8;
        for d in 0..4 {
            if f(d) {
                m |= 1 << d;
            }
        }
        for (k, &(a, b)) in DIAGONAL_SIDES.iter().enumerate() {
            if f(4 + k) && f(a) && f(b) {
                m |= 1 << (4 + k);
            }
        }
        m
    }

    #[test]
    fn allowed_matches_the_slow_rule_for_every_mask() {
        for free in 0..=255u8 {
            assert_eq!(allowed(free), allowed_slow(free), "mask {free:#010b}");
        }
    }

    #[test]
    fn diagonal_sides_are_adjacent_to_the_diagonal() {
        for (k, &(a, b)) in DIAGONAL_SIDES.iter().enumerate() {
            let d = 4 + k;
            assert_eq!(DI[a] + DI[b], DI[d]);
            assert_eq!(DJ[a] + DJ[b], DJ[d]);
        }
    }

    #[test]
    fn directions_and_steps() {
        for d in 0..8 {
            assert_eq!(direction(DI[d] as i64, DJ[d] as i64), Some(d));
        }
        assert_eq!(direction(0, 0), None);
        assert_eq!(direction(2, 0), None);
        let s = step_lengths(0.5);
        assert_eq!(s[0], 0.5);
        assert!((s[5] - 0.5 * 2f64.sqrt()).abs() < 1e-15);
        let m = Moves::new(10, 8, 1.0);
        assert_eq!(m.off, [1, 10, -1, -10, 11, 9, -11, -9]);
        assert_eq!(m.grid_off, [1, 8, -1, -8, 9, 7, -9, -7]);
    }
}
