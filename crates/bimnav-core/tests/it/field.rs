//! Field, occupancy, FieldModel and metrics against oracles.
//!
//! Two brute-force oracles per cell: parry (`Footprint::distance`) and an independent
//! point-to-segment + even-odd ray-casting implementation written here.

use bimnav_core::field::{potential, FieldModel};
use bimnav_core::metrics::{clearance, field_integral, path_length, vertex_clearances};
use bimnav_core::occupancy::occupancy;
use bimnav_core::{Error, Footprint, Grid};
use nalgebra::Point2;
use proptest::prelude::*;
use std::f64::consts::TAU;

// ---------- independent oracle ----------

/// Distance from `p` to segment `a`-`b` by clamped projection.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - (a[0] + t * dx)).hypot(p[1] - (a[1] + t * dy))
}

/// Even-odd ray casting (W. R. Franklin's pnpoly).
fn inside(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let mut c = false;
    let n = ring.len();
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + n - 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0] {
            c = !c;
        }
    }
    c
}

/// Distance from `p` to the union of the filled rings.
fn ref_distance(rings: &[Vec<[f64; 2]>], p: [f64; 2]) -> f64 {
    if rings.iter().any(|r| inside(p, r)) {
        return 0.0;
    }
    rings
        .iter()
        .flat_map(|r| (0..r.len()).map(move |k| seg_dist(p, r[k], r[(k + 1) % r.len()])))
        .fold(f64::INFINITY, f64::min)
}

/// Cells within this distance (metres) of a cut-off may fall on either side of it: the
/// kernel's distances agree with the oracles only to about this much (rotated rectangles
/// are measured in their own frame).
const CUT_BAND: f64 = 1e-12;

/// Is distance `d` (by an oracle) so close to the strict cut `d < cut` that the kernel may
/// decide it either way? Never for `d = 0` with `cut > 0` (inside is exactly 0).
fn ambiguous(d: f64, cut: f64) -> bool {
    (d - cut).abs() <= CUT_BAND && !(d == 0.0 && cut > 0.0)
}

/// The field by a direct per-cell loop with distance function `dist(k, point)`, as bounds
/// `(lo, hi)` per cell: terms whose distance is [`ambiguous`] at the cut-off only in `hi`.
fn brute_field(g: &Grid, n: usize, gains: &[f64], d_max: &[f64], decay: f64, dist: impl Fn(usize, [f64; 2]) -> f64) -> (Vec<f64>, Vec<f64>) {
    let (mut lo, mut hi) = (vec![0.0; g.len()], vec![0.0; g.len()]);
    for i in 0..g.ny {
        for j in 0..g.nx {
            let c = g.center(i, j);
            for k in 0..n {
                let d = dist(k, c);
                let dm = if d_max.len() == 1 { d_max[0] } else { d_max[k] };
                let t = gains[k] * (-d / decay).exp();
                if ambiguous(d, dm) {
                    hi[g.index(i, j)] += t;
                } else if d < dm {
                    lo[g.index(i, j)] += t;
                    hi[g.index(i, j)] += t;
                }
            }
        }
    }
    (lo, hi)
}

/// Every `a[k]` within `[lo[k], hi[k]]` up to `tol · (1 + |bound|)`.
fn within(a: &[f64], (lo, hi): &(Vec<f64>, Vec<f64>), tol: f64) -> std::result::Result<(), String> {
    if a.len() != lo.len() {
        return Err(format!("lengths {} and {}", a.len(), lo.len()));
    }
    for (k, ((x, l), h)) in a.iter().zip(lo).zip(hi).enumerate() {
        if *x < l - tol * (1.0 + l.abs()) || *x > h + tol * (1.0 + h.abs()) {
            return Err(format!("cell {k}: {x} not in [{l}, {h}]"));
        }
    }
    Ok(())
}

fn close(a: &[f64], b: &[f64], tol: f64) -> std::result::Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("lengths {} and {}", a.len(), b.len()));
    }
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        if (x - y).abs() > tol * (1.0 + y.abs()) {
            return Err(format!("cell {k}: {x} vs {y}"));
        }
    }
    Ok(())
}

fn ok<T>(r: bimnav_core::Result<T>) -> T {
    r.unwrap_or_else(|e| panic!("{e}"))
}

// ---------- random maps ----------

/// A simple ring near `(cx, cy)`: axis-aligned box, rotated box or star polygon.
fn ring() -> impl Strategy<Value = Vec<[f64; 2]>> {
    let c = (-0.5..3.5f64, -0.5..3.0f64);
    prop_oneof![
        (c.clone(), 0.05..1.5f64, 0.05..1.5f64).prop_map(|((x, y), w, h)| vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]]),
        (c.clone(), 0.05..1.5f64, 0.05..1.5f64, 0.0..TAU).prop_map(|((x, y), w, h, a)| {
            let (s, co) = a.sin_cos();
            [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
                .iter()
                .map(|p| [x + co * p[0] * w - s * p[1] * h, y + s * p[0] * w + co * p[1] * h])
                .collect()
        }),
        (c, prop::collection::vec(0.05..1.0f64, 3..9), 0.0..TAU).prop_map(|((x, y), radii, ph)| {
            let n = radii.len();
            (0..n).map(|k| {
                let a = ph + TAU * k as f64 / n as f64;
                [x + radii[k] * a.cos(), y + radii[k] * a.sin()]
            }).collect()
        }),
    ]
}

/// 1 to 2 rings per footprint.
fn rings() -> impl Strategy<Value = Vec<Vec<[f64; 2]>>> {
    prop::collection::vec(ring(), 1..3)
}

fn grid() -> impl Strategy<Value = Grid> {
    (-1.0..0.5f64, -1.0..0.5f64, 0.08..0.3f64, 4..30usize, 4..30usize)
        .prop_map(|(x0, y0, r, ny, nx)| ok(Grid::new([x0, y0], r, ny, nx)))
}

fn build(maps: &[Vec<Vec<[f64; 2]>>]) -> Vec<Footprint> {
    maps.iter().enumerate().map(|(k, r)| ok(Footprint::new(r, k))).collect()
}

// ---------- properties ----------

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn potential_equals_brute_force(
        g in grid(),
        maps in prop::collection::vec(rings(), 0..6),
        gains in prop::collection::vec(prop_oneof![Just(0.0), 0.0..3.0f64], 6),
        d_max in prop::collection::vec(prop_oneof![Just(0.0), 0.0..2.5f64], 6),
        shared in any::<bool>(),
        decay in 0.1..3.0f64,
    ) {
        let n = maps.len();
        let fps = build(&maps);
        let (gains, d_max) = (&gains[..n], if shared { &d_max[..1] } else { &d_max[..n] });
        let f = ok(potential(&g, &fps, gains, d_max, decay));
        let by_parry = brute_field(&g, n, gains, d_max, decay, |k, c| fps[k].distance(&Point2::new(c[0], c[1])));
        let by_ref = brute_field(&g, n, gains, d_max, decay, |k, c| ref_distance(&maps[k], c));
        prop_assert!(within(&f, &by_parry, 1e-12).is_ok(), "{:?}", within(&f, &by_parry, 1e-12));
        prop_assert!(within(&f, &by_ref, 1e-10).is_ok(), "{:?}", within(&f, &by_ref, 1e-10));
    }

    #[test]
    fn occupancy_equals_brute_force(g in grid(), maps in prop::collection::vec(rings(), 0..6), radius in prop_oneof![Just(0.0), 0.0..1.0f64]) {
        let fps = build(&maps);
        let occ = ok(occupancy(&g, &fps, radius));
        for i in 0..g.ny {
            for j in 0..g.nx {
                let c = g.center(i, j);
                let ds: Vec<f64> = fps.iter().map(|f| f.distance(&Point2::new(c[0], c[1]))).collect();
                let want = ds.iter().any(|&d| d <= radius);
                let want_ref = maps.iter().any(|r| ref_distance(r, c) <= radius);
                // Cells within CUT_BAND of the radius may go either way (0 is exact).
                let sure = ds.iter().any(|&d| d == 0.0 || d < radius - CUT_BAND) || ds.iter().all(|&d| d > radius + CUT_BAND);
                if sure {
                    prop_assert_eq!(occ[g.index(i, j)], want, "[{}, {}]", i, j);
                }
                prop_assert_eq!(want, want_ref);
            }
        }
    }

    /// evaluate() sums the same cached values in the same order as potential().
    #[test]
    fn model_equals_potential(
        g in grid(),
        maps in prop::collection::vec(rings(), 0..6),
        groups in prop::collection::vec(0..3usize, 6),
        gains in prop::collection::vec(prop_oneof![Just(0.0), 0.0..3.0f64], 3),
        frac in prop::collection::vec(prop_oneof![Just(0.0), Just(1.0), 0.0..1.0f64], 3),
        reach in 0.0..2.5f64,
        decay in 0.1..3.0f64,
    ) {
        let n = maps.len();
        let fps = build(&maps);
        let m = ok(FieldModel::new(&g, &fps, &groups[..n], 3, reach, decay));
        let d_max: Vec<f64> = frac.iter().map(|f| f * reach).collect();
        let got = ok(m.evaluate(&gains, &d_max));
        let per_k = |v: &[f64]| (0..n).map(|k| v[groups[k]]).collect::<Vec<_>>();
        let want = ok(potential(&g, &fps, &per_k(&gains), &per_k(&d_max), decay));
        prop_assert_eq!(&got, &want);
        // A shared d_max too.
        let got = ok(m.evaluate(&gains, &[reach]));
        prop_assert_eq!(got, ok(potential(&g, &fps, &per_k(&gains), &[reach], decay)));
    }

    /// add/remove/apply agree with evaluate and potential.
    #[test]
    fn dynamic_objects_are_consistent(
        g in grid(),
        maps in prop::collection::vec(rings(), 2..6),
        split in 0..2usize,
        gains in prop::collection::vec(0.0..3.0f64, 2),
        reach in 0.3..2.5f64,
    ) {
        let n = maps.len();
        let fps = build(&maps);
        let groups: Vec<usize> = (0..n).map(|k| k % 2).collect();
        let full = ok(FieldModel::new(&g, &fps, &groups, 2, reach, 0.8));
        let mut m = ok(FieldModel::new(&g, &fps[..split], &groups[..split], 2, reach, 0.8));
        for k in split..n {
            prop_assert_eq!(ok(m.add_object(&fps[k], groups[k])), k);
        }
        let d_max = [reach, reach * 0.6];
        prop_assert_eq!(ok(m.evaluate(&gains, &d_max)), ok(full.evaluate(&gains, &d_max)));
        // Remove object 1: equals the potential of the others.
        ok(m.remove_object(1));
        let others: Vec<usize> = (0..n).filter(|&k| k != 1).collect();
        let sub: Vec<Footprint> = others.iter().map(|&k| fps[k].clone()).collect();
        let sub_gains: Vec<f64> = others.iter().map(|&k| gains[groups[k]]).collect();
        let sub_dmax: Vec<f64> = others.iter().map(|&k| d_max[groups[k]]).collect();
        let without = ok(m.evaluate(&gains, &d_max));
        prop_assert_eq!(&without, &ok(potential(&g, &sub, &sub_gains, &sub_dmax, 0.8)));
        prop_assert_eq!(m.object_ids(), others.clone());
        // apply_object(+1) of object 1 from the full model restores the full field.
        let mut f = without.clone();
        ok(full.apply_object(1, &mut f, gains[groups[1]], d_max[groups[1]], 1.0));
        let with = ok(full.evaluate(&gains, &d_max));
        prop_assert!(close(&f, &with, 1e-12).is_ok());
        ok(full.apply_object(1, &mut f, gains[groups[1]], d_max[groups[1]], -1.0));
        prop_assert!(close(&f, &without, 1e-12).is_ok());
        // Only the object's window is touched.
        if let Some((i0, i1, j0, j1)) = ok(full.object_window(1)) {
            let mut z = vec![0.0; g.len()];
            ok(full.apply_object(1, &mut z, 1.0, reach, 1.0));
            for (idx, v) in z.iter().enumerate() {
                let (i, j) = g.cell(idx);
                prop_assert!(*v == 0.0 || (i0 <= i && i <= i1 && j0 <= j && j <= j1));
            }
        }
    }

}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Clearance along a polyline equals dense sampling and never exceeds the vertex minimum.
    #[test]
    fn clearance_equals_dense_sampling(
        maps in prop::collection::vec(rings(), 1..5),
        pts in prop::collection::vec((-1.0..4.0f64, -1.0..4.0f64), 1..5),
    ) {
        let fps = build(&maps);
        let pts: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let c = ok(clearance(&pts, &fps));
        let nearest = |p: [f64; 2]| fps.iter().map(|f| f.distance(&Point2::new(p[0], p[1]))).fold(f64::INFINITY, f64::min);
        let v = ok(vertex_clearances(&pts, &fps));
        let vmin = v.iter().copied().fold(f64::INFINITY, f64::min);
        prop_assert!(c <= vmin + 1e-12);
        for (k, p) in pts.iter().enumerate() {
            prop_assert!((v[k] - nearest(*p)).abs() < 1e-12);
        }
        // Sampling with step h: every sample is >= c, and (distance is 1-Lipschitz) the
        // best sample is within h/2 of c.
        let h = 5e-3;
        let mut best = nearest(pts[0]);
        for s in pts.windows(2) {
            let len = ((s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]) / h).ceil() as usize;
            for t in 0..=len {
                let u = t as f64 / len.max(1) as f64;
                let p = [s[0][0] + u * (s[1][0] - s[0][0]), s[0][1] + u * (s[1][1] - s[0][1])];
                let d = nearest(p);
                prop_assert!(d >= c - 1e-9, "sample {d} below clearance {c}");
                best = best.min(d);
            }
        }
        prop_assert!(best <= c + h / 2.0 + 1e-9, "dense {best} vs clearance {c}");
    }
}

// ---------- fixed cases ----------

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

#[test]
fn clearance_between_two_walls() {
    // A corridor 0.6 m wide between two walls; the path's vertices are far outside it.
    let fps = build(&[vec![rect(0.0, 0.0, 3.0, 1.0)], vec![rect(0.0, 1.6, 3.0, 2.6)]]);
    let path = [[-2.0, 1.2], [5.0, 1.5]];
    let c = ok(clearance(&path, &fps));
    // The nearest feature is the upper wall's corner (3, 1.6), just past the corridor's end:
    // its distance to the line through the path.
    let want = 1.3 / 49.09f64.sqrt();
    assert!((c - want).abs() < 1e-12, "{c} vs {want}");
    let v = ok(vertex_clearances(&path, &fps));
    // Vertices: to the corners (0, 1) and (3, 1.6).
    assert!((v[0] - 2f64.hypot(0.2)).abs() < 1e-12 && (v[1] - 2f64.hypot(0.1)).abs() < 1e-12, "{v:?}");
    // Through a wall.
    assert_eq!(ok(clearance(&[[-1.0, 0.5], [4.0, 0.5]], &fps)), 0.0);
}

#[test]
fn boundaries_through_cell_centres_are_exact() {
    // r = 0.5: centres at 0.25, 0.75, ... The rectangle's edges pass through centres.
    let g = ok(Grid::new([0.0, 0.0], 0.5, 6, 6));
    let fps = vec![ok(Footprint::new(&[rect(0.75, 0.75, 1.75, 2.25)], 0))];
    let occ = ok(occupancy(&g, &fps, 0.0));
    for i in 0..6 {
        for j in 0..6 {
            let c = g.center(i, j);
            let want = (0.75..=1.75).contains(&c[0]) && (0.75..=2.25).contains(&c[1]);
            assert_eq!(occ[g.index(i, j)], want, "[{i}, {j}]");
        }
    }
    // Distance exactly 0.5 from the right edge at x = 2.25: strict cut-off excludes it.
    let f = ok(potential(&g, &fps, &[1.0], &[0.5], 1.0));
    assert_eq!(f[g.index(2, 4)], 0.0);
    assert!((f[g.index(2, 3)] - 1.0) < 1e-15 && f[g.index(2, 3)] == 1.0);
    let f = ok(potential(&g, &fps, &[1.0], &[0.5000001], 1.0));
    assert!((f[g.index(2, 4)] - (-0.5f64).exp()).abs() < 1e-15);
    // The occupancy radius is inclusive.
    assert!(ok(occupancy(&g, &fps, 0.5))[g.index(2, 4)]);
}

#[test]
fn far_from_the_origin() {
    // A model placed kilometres away: same answers as near the origin.
    let (ox, oy) = (512_000.0, 4_100_000.0);
    let g = ok(Grid::new([ox, oy], 0.05, 60, 70));
    let rings = vec![vec![[ox + 1.0, oy + 1.0], [ox + 2.2, oy + 1.3], [ox + 1.5, oy + 2.4]]];
    let fps = vec![ok(Footprint::new(&rings, 0))];
    let f = ok(potential(&g, &fps, &[1.5], &[1.0], 0.5));
    let want = brute_field(&g, 1, &[1.5], &[1.0], 0.5, |_, c| ref_distance(&rings, c));
    assert!(within(&f, &want, 1e-9).is_ok(), "{:?}", within(&f, &want, 1e-9));
}

#[test]
fn independent_of_thread_count() {
    let g = ok(Grid::new([0.0, 0.0], 0.05, 90, 80));
    let maps: Vec<Vec<Vec<[f64; 2]>>> = (0..12).map(|k| vec![rect(0.3 * k as f64, 0.2 * k as f64, 0.3 * k as f64 + 0.7, 0.2 * k as f64 + 0.4)]).collect();
    let fps = build(&maps);
    let gains = vec![1.0; 12];
    let many = ok(potential(&g, &fps, &gains, &[1.0], 1.0));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap_or_else(|e| panic!("{e}"));
    let one = pool.install(|| ok(potential(&g, &fps, &gains, &[1.0], 1.0)));
    assert_eq!(many, one);
}

#[test]
fn field_integral_of_a_path() {
    let g = ok(Grid::new([0.0, 0.0], 0.25, 8, 8));
    let fps = vec![ok(Footprint::new(&[rect(0.9, 0.9, 1.1, 1.1)], 0))];
    let f = ok(potential(&g, &fps, &[2.0], &[1.0], 0.5));
    let cells = [(0, 0), (1, 1), (2, 2), (2, 3), (3, 3)];
    let want: f64 = cells.windows(2).map(|m| {
        let s = if m[0].0 != m[1].0 && m[0].1 != m[1].1 { 0.25 * 2f64.sqrt() } else { 0.25 };
        s * f[g.index(m[1].0, m[1].1)]
    }).sum();
    assert!((ok(field_integral(&g, &f, &cells)) - want).abs() < 1e-12);
    assert!((path_length(&[[0.0, 0.0], [0.0, 2.0], [1.5, 4.0]]) - 4.5).abs() < 1e-12);
}

#[test]
fn errors_name_the_problem() {
    let g = ok(Grid::new([0.0, 0.0], 0.1, 10, 10));
    let fps = build(&[vec![rect(0.0, 0.0, 0.5, 0.5)], vec![rect(0.6, 0.6, 0.8, 0.9)]]);
    // NaN coordinates are refused when the footprint is built, and in paths.
    assert!(matches!(Footprint::new(&[vec![[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]]], 4), Err(Error::InvalidGeometry { index: 4, .. })));
    assert!(clearance(&[[0.0, 0.0], [f64::NAN, 1.0]], &fps).is_err());
    assert!(clearance(&[], &fps).is_err());
    assert_eq!(ok(clearance(&[[5.0, 5.0]], &[])), f64::INFINITY);
    // Gains.
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        match potential(&g, &fps, &[1.0, bad], &[1.0], 1.0) {
            Err(Error::InvalidParams { name, reason }) => {
                assert_eq!(name, "gains");
                assert!(reason.contains("gains[1]") && reason.contains(&bad.to_string()), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
    // Lengths.
    assert!(matches!(potential(&g, &fps, &[1.0], &[1.0], 1.0), Err(Error::ShapeMismatch { .. })));
    assert!(matches!(potential(&g, &fps, &[1.0, 1.0], &[1.0, 1.0, 1.0], 1.0), Err(Error::ShapeMismatch { .. })));
    // d_max and decay.
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(potential(&g, &fps, &[1.0, 1.0], &[bad], 1.0), Err(Error::InvalidParams { .. })));
    }
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(potential(&g, &fps, &[1.0, 1.0], &[1.0], bad), Err(Error::InvalidParams { .. })));
        assert!(FieldModel::new(&g, &fps, &[0, 0], 1, 1.0, bad).is_err());
    }
    // Occupancy radius.
    assert!(occupancy(&g, &fps, -0.01).is_err());
    // Huge grid: refused before allocating.
    let huge = ok(Grid::new([0.0, 0.0], 0.01, 40_000, 40_000));
    assert!(matches!(potential(&huge, &fps, &[1.0, 1.0], &[1.0], 1.0), Err(Error::GridTooLarge { .. })));
    assert!(matches!(FieldModel::new(&huge, &fps, &[0, 0], 1, 1.0, 1.0), Err(Error::GridTooLarge { .. })));
    // Model arguments.
    assert!(matches!(FieldModel::new(&g, &fps, &[0], 1, 1.0, 1.0), Err(Error::ShapeMismatch { .. })));
    assert!(FieldModel::new(&g, &fps, &[0, 1], 1, 1.0, 1.0).is_err());
    assert!(FieldModel::new(&g, &fps, &[0, 0], 1, -1.0, 1.0).is_err());
    let mut m = ok(FieldModel::new(&g, &fps, &[0, 0], 1, 1.0, 1.0));
    assert!(m.evaluate(&[1.0], &[1.5]).is_err()); // d_max above reach
    assert!(m.evaluate(&[1.0, 2.0], &[1.0]).is_err());
    assert!(m.evaluate(&[-1.0], &[1.0]).is_err());
    assert!(m.add_object(&fps[0], 1).is_err());
    let grp = m.add_group();
    assert_eq!((grp, m.n_groups()), (1, 2));
    assert_eq!(ok(m.add_object(&fps[0], grp)), 2);
    assert_eq!(ok(m.group_of(2)), 1);
    ok(m.remove_object(0));
    assert!(m.remove_object(0).is_err());
    assert!(m.remove_object(17).is_err());
    let mut f = vec![0.0; g.len()];
    assert!(m.apply_object(0, &mut f, 1.0, 1.0, 1.0).is_err());
    assert!(m.apply_object(1, &mut f[..5], 1.0, 1.0, 1.0).is_err());
    assert!(m.apply_object(1, &mut f, 1.0, 2.0, 1.0).is_err());
    assert!(m.apply_object(1, &mut f, f64::NAN, 1.0, 1.0).is_err());
    assert!(m.apply_object(1, &mut f, 1.0, 1.0, f64::NAN).is_err());
    assert_eq!(m.n_objects(), 2);
    // Metrics.
    assert!(field_integral(&g, &f, &[(0, 0), (2, 0)]).is_err());
    assert!(field_integral(&g, &f, &[(0, 0), (10, 0)]).is_err());
    assert!(field_integral(&g, &f[..3], &[]).is_err());
}
