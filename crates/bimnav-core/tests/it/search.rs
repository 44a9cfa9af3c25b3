//! Search oracles and properties: A* = Dijkstra = an independent O(V²) Dijkstra written
//! here; SMHA* optimal at w1 = w2 = 1 and within w1·w2 otherwise; paths valid (8-adjacent,
//! free, no corner cutting, cost and length recomputed from the formulas); every error.

use bimnav_core::search::{astar, dijkstra, endpoints, mha_star, CostModel, PathResult, SearchParams};
use bimnav_core::{Error, Grid};
use proptest::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// xorshift64*, so that maps come from a seed proptest can shrink.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15 | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random map: blocked cells, a non-negative field (with some zeros), start and goal free.
struct Map {
    grid: Grid,
    blocked: Vec<bool>,
    field: Vec<f64>,
    start: (usize, usize),
    goal: (usize, usize),
}

fn random_map(seed: u64, ny: usize, nx: usize, density: f64) -> Map {
    let mut rng = Rng::new(seed);
    let r = 0.05 + 1.95 * rng.unit();
    let grid = Grid::new([rng.unit() * 10.0 - 5.0, rng.unit() * 10.0 - 5.0], r, ny, nx).unwrap_or_else(|e| panic!("{e}"));
    let mut blocked: Vec<bool> = (0..ny * nx).map(|_| rng.unit() < density).collect();
    let field: Vec<f64> = (0..ny * nx).map(|_| if rng.unit() < 0.3 { 0.0 } else { 5.0 * rng.unit() }).collect();
    let start = (rng.below(ny), rng.below(nx));
    let goal = (rng.below(ny), rng.below(nx));
    blocked[start.0 * nx + start.1] = false;
    blocked[goal.0 * nx + goal.1] = false;
    Map { grid, blocked, field, start, goal }
}

/// Edge cost from the contract, written out again.
fn edge(model: CostModel, gamma: f64, step: f64, g: f64) -> f64 {
    match model {
        CostModel::Multiplicative => step * (1.0 + gamma * g),
        CostModel::Additive => step + gamma * g,
    }
}

/// The independent oracle: array-based O(V²) Dijkstra over the same graph
/// (8 moves, no corner cutting), returning the optimal cost or `None`.
fn oracle(m: &Map, field: Option<&[f64]>, gamma: f64, model: CostModel) -> Option<f64> {
    let (ny, nx, r) = (m.grid.ny, m.grid.nx, m.grid.resolution);
    let n = ny * nx;
    let free = |i: i64, j: i64| i >= 0 && j >= 0 && (i as usize) < ny && (j as usize) < nx && !m.blocked[i as usize * nx + j as usize];
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[m.start.0 * nx + m.start.1] = 0.0;
    loop {
        let mut u = usize::MAX;
        for v in 0..n {
            if !done[v] && dist[v].is_finite() && (u == usize::MAX || dist[v] < dist[u]) {
                u = v;
            }
        }
        if u == usize::MAX {
            return None;
        }
        if u == m.goal.0 * nx + m.goal.1 {
            return Some(dist[u]);
        }
        done[u] = true;
        let (i, j) = ((u / nx) as i64, (u % nx) as i64);
        for di in -1i64..=1 {
            for dj in -1i64..=1 {
                if (di, dj) == (0, 0) || !free(i + di, j + dj) {
                    continue;
                }
                if di != 0 && dj != 0 && !(free(i + di, j) && free(i, j + dj)) {
                    continue;
                }
                let v = (i + di) as usize * nx + (j + dj) as usize;
                let step = if di != 0 && dj != 0 { r * SQRT2 } else { r };
                let c = edge(model, gamma, step, field.map_or(0.0, |f| f[v]));
                if dist[u] + c < dist[v] {
                    dist[v] = dist[u] + c;
                }
            }
        }
    }
}

/// Check a path against the contract; returns a description of the first violation.
fn check_path(m: &Map, p: &PathResult, field: Option<&[f64]>, gamma: f64, model: CostModel, queues: usize) -> Result<(), String> {
    let (ny, nx, r) = (m.grid.ny, m.grid.nx, m.grid.resolution);
    if p.cells.first() != Some(&m.start) || p.cells.last() != Some(&m.goal) {
        return Err(format!("path must run from {:?} to {:?}: {:?}", m.start, m.goal, p.cells));
    }
    if p.expansions.len() != queues {
        return Err(format!("expected {queues} expansion counts, got {:?}", p.expansions));
    }
    let free = |i: usize, j: usize| i < ny && j < nx && !m.blocked[i * nx + j];
    let (mut cost, mut length) = (0.0, 0.0);
    for w in p.cells.windows(2) {
        let ((i0, j0), (i1, j1)) = (w[0], w[1]);
        if !free(i1, j1) {
            return Err(format!("cell ({i1}, {j1}) is blocked or outside"));
        }
        let (di, dj) = (i1 as i64 - i0 as i64, j1 as i64 - j0 as i64);
        if di.abs() > 1 || dj.abs() > 1 || (di, dj) == (0, 0) {
            return Err(format!("({i0}, {j0}) -> ({i1}, {j1}) is not an 8-neighbour move"));
        }
        let diagonal = di != 0 && dj != 0;
        if diagonal && !(free(i1, j0) && free(i0, j1)) {
            return Err(format!("({i0}, {j0}) -> ({i1}, {j1}) cuts a corner"));
        }
        let step = if diagonal { r * SQRT2 } else { r };
        cost += edge(model, gamma, step, field.map_or(0.0, |f| f[i1 * nx + j1]));
        length += step;
    }
    if !free(m.start.0, m.start.1) {
        return Err("start is blocked".into());
    }
    let tol = |x: f64| 1e-9 * x.abs().max(1.0);
    if (cost - p.cost).abs() > tol(cost) {
        return Err(format!("cost {} does not recompute ({cost})", p.cost));
    }
    if (length - p.length).abs() > tol(length) {
        return Err(format!("length {} does not recompute ({length})", p.length));
    }
    Ok(())
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn model(additive: bool) -> CostModel {
    if additive {
        CostModel::Additive
    } else {
        CostModel::Multiplicative
    }
}

/// Cases per property: 96, or `PROPTEST_CASES` for a longer soak.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(96)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// A* = Dijkstra = the oracle, with and without a field, both cost models; SMHA* at
    /// w1 = w2 = 1 (field, no extra) = A*; all paths valid; all agree on reachability.
    #[test]
    fn astar_dijkstra_mha_are_optimal(seed in any::<u64>(), ny in 1usize..=40, nx in 1usize..=40,
                                      density in 0.0f64..0.45, gamma in 0.0f64..5.0, additive in any::<bool>(),
                                      with_field in any::<bool>(), kappa in 0.0f64..5.0) {
        let m = random_map(seed, ny, nx, density);
        let cm = model(additive);
        let f = with_field.then_some(&m.field[..]);
        let p = SearchParams { gamma, cost: cm, kappa, ..SearchParams::default() };
        let want = oracle(&m, f, gamma, cm);
        let a = astar(&m.grid, &m.blocked, f, m.start, m.goal, &p, None);
        let d = dijkstra(&m.grid, &m.blocked, f, m.start, m.goal, &p, None);
        let h = mha_star(&m.grid, &m.blocked, f, m.start, m.goal, &p, &[], None);
        match want {
            None => {
                prop_assert!(matches!(a, Err(Error::NoPath { .. })), "astar {a:?}");
                prop_assert!(matches!(d, Err(Error::NoPath { .. })), "dijkstra {d:?}");
                prop_assert!(matches!(h, Err(Error::NoPath { .. })), "mha {h:?}");
            }
            Some(best) => {
                let (a, d, h) = (a.map_err(|e| TestCaseError::fail(format!("astar: {e}")))?,
                                 d.map_err(|e| TestCaseError::fail(format!("dijkstra: {e}")))?,
                                 h.map_err(|e| TestCaseError::fail(format!("mha: {e}")))?);
                prop_assert!(close(a.cost, best), "astar {} vs oracle {best}", a.cost);
                prop_assert!(close(d.cost, best), "dijkstra {} vs oracle {best}", d.cost);
                prop_assert!(close(h.cost, best), "mha(1, 1) {} vs oracle {best}", h.cost);
                check_path(&m, &a, f, gamma, cm, 1).map_err(TestCaseError::fail)?;
                check_path(&m, &d, f, gamma, cm, 1).map_err(TestCaseError::fail)?;
                check_path(&m, &h, f, gamma, cm, 2).map_err(TestCaseError::fail)?;
            }
        }
    }

    /// SMHA* never costs more than w1·w2 times the optimum, with the field heuristic and
    /// random extra heuristics (arbitrary non-negative arrays), and w1 = w2 = 1 stays optimal.
    #[test]
    fn mha_within_w1_w2(seed in any::<u64>(), ny in 1usize..=40, nx in 1usize..=40,
                        density in 0.0f64..0.4, gamma in 0.0f64..5.0, additive in any::<bool>(),
                        with_field in any::<bool>(), n_extra in 0usize..3, w1 in 1.0f64..3.0, w2 in 1.0f64..3.0,
                        kappa in 0.0f64..10.0, unit in any::<bool>()) {
        let m = random_map(seed, ny, nx, density);
        let cm = model(additive);
        let f = with_field.then_some(&m.field[..]);
        let mut rng = Rng::new(seed.rotate_left(17));
        let scale = 50.0 * m.grid.resolution;
        let extra: Vec<Vec<f64>> = (0..n_extra).map(|_| (0..ny * nx).map(|_| scale * rng.unit()).collect()).collect();
        let extra_refs: Vec<&[f64]> = extra.iter().map(|e| &e[..]).collect();
        let (w1, w2) = if unit { (1.0, 1.0) } else { (w1, w2) };
        let p = SearchParams { gamma, cost: cm, w1, w2, kappa, ..SearchParams::default() };
        let Some(best) = oracle(&m, f, gamma, cm) else {
            let h = mha_star(&m.grid, &m.blocked, f, m.start, m.goal, &p, &extra_refs, None);
            prop_assert!(matches!(h, Err(Error::NoPath { .. })), "{h:?}");
            return Ok(());
        };
        let h = mha_star(&m.grid, &m.blocked, f, m.start, m.goal, &p, &extra_refs, None)
            .map_err(|e| TestCaseError::fail(format!("mha: {e}")))?;
        let queues = 1 + with_field as usize + n_extra + (!with_field && n_extra == 0) as usize;
        check_path(&m, &h, f, gamma, cm, queues).map_err(TestCaseError::fail)?;
        prop_assert!(h.cost <= w1 * w2 * best * (1.0 + 1e-9) + 1e-12, "mha {} > {w1}·{w2}·{best}", h.cost);
        prop_assert!(h.cost >= best * (1.0 - 1e-9) - 1e-12, "mha {} below the optimum {best}", h.cost);
    }

    /// Snapping picks the free cell with the nearest centre within the distance (ties by
    /// row, then column), compared with a scan of the whole grid.
    #[test]
    fn snap_matches_a_full_scan(seed in any::<u64>(), ny in 1usize..=25, nx in 1usize..=25,
                                density in 0.3f64..0.95, fx in 0.0f64..1.0, fy in 0.0f64..1.0, dist in 0.0f64..5.0) {
        let m = random_map(seed, ny, nx, density);
        let g = &m.grid;
        let (xmin, ymin, xmax, ymax) = g.bounds();
        let pt = [xmin + fx * (xmax - xmin) * 0.999, ymin + fy * (ymax - ymin) * 0.999];
        let d = dist * g.resolution;
        let (ci, cj) = g.cell_of(pt[0], pt[1]).ok_or_else(|| TestCaseError::fail("point outside"))?;
        let want = if !m.blocked[ci * nx + cj] {
            Some((ci, cj))
        } else {
            let mut best: Option<(f64, usize, usize)> = None;
            for i in 0..ny {
                for j in 0..nx {
                    let c = g.center(i, j);
                    let e = (c[0] - pt[0]).hypot(c[1] - pt[1]);
                    if !m.blocked[i * nx + j] && e <= d && best.is_none_or(|b| e < b.0) {
                        best = Some((e, i, j));
                    }
                }
            }
            best.map(|b| (b.1, b.2))
        };
        let got = endpoints(g, &m.blocked, pt, pt, Some(d));
        match want {
            Some(c) => prop_assert_eq!(got, Ok((c, c))),
            None => {
                let blocked_err = Error::StartBlocked { x: pt[0], y: pt[1], row: ci, col: cj };
                prop_assert_eq!(got, Err(blocked_err));
            }
        }
    }
}

fn empty(ny: usize, nx: usize, r: f64) -> (Grid, Vec<bool>) {
    (Grid::new([0.0, 0.0], r, ny, nx).unwrap_or_else(|e| panic!("{e}")), vec![false; ny * nx])
}

fn ok(r: bimnav_core::Result<PathResult>) -> PathResult {
    r.unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn known_costs_on_small_grids() {
    let (g, b) = empty(10, 10, 0.5);
    let p = SearchParams::default();
    let straight = ok(astar(&g, &b, None, (3, 0), (3, 9), &p, None));
    assert!(close(straight.cost, 4.5) && close(straight.length, 4.5));
    assert_eq!(straight.cells.len(), 10);
    let diag = ok(astar(&g, &b, None, (0, 0), (9, 9), &p, None));
    assert!(close(diag.cost, 9.0 * 0.5 * SQRT2));
    let knight = ok(dijkstra(&g, &b, None, (0, 0), (2, 1), &p, None));
    assert!(close(knight.cost, 0.5 + 0.5 * SQRT2));
    // A uniform field: both forms by hand.
    let f = vec![2.0; 100];
    let pm = SearchParams { gamma: 0.5, ..p };
    let m = ok(astar(&g, &b, Some(&f), (3, 0), (3, 9), &pm, None));
    assert!(close(m.cost, 9.0 * 0.5 * 2.0) && close(m.length, 4.5));
    let pa = SearchParams { gamma: 0.5, cost: CostModel::Additive, ..p };
    let a = ok(astar(&g, &b, Some(&f), (3, 0), (3, 9), &pa, None));
    assert!(close(a.cost, 9.0 * (0.5 + 1.0)));
}

#[test]
fn start_equals_goal_is_one_cell() {
    let (g, b) = empty(3, 3, 1.0);
    let p = SearchParams::default();
    for r in [astar(&g, &b, None, (1, 2), (1, 2), &p, None), dijkstra(&g, &b, None, (1, 2), (1, 2), &p, None)] {
        assert_eq!(ok(r), PathResult { cells: vec![(1, 2)], cost: 0.0, length: 0.0, expansions: vec![0] });
    }
    let f = vec![1.0; 9];
    let h = ok(mha_star(&g, &b, Some(&f), (1, 2), (1, 2), &p, &[&f], None));
    assert_eq!((h.cells, h.cost, h.expansions), (vec![(1, 2)], 0.0, vec![0, 0, 0]));
}

#[test]
fn no_corner_cutting() {
    // . #
    // # .   the two free cells touch only at a corner
    let g = Grid::new([0.0, 0.0], 1.0, 2, 2).unwrap_or_else(|e| panic!("{e}"));
    let b = [false, true, true, false];
    let p = SearchParams::default();
    assert!(matches!(astar(&g, &b, None, (0, 0), (1, 1), &p, None), Err(Error::NoPath { .. })));
    assert!(matches!(dijkstra(&g, &b, None, (0, 0), (1, 1), &p, None), Err(Error::NoPath { .. })));
    assert!(matches!(mha_star(&g, &b, None, (0, 0), (1, 1), &p, &[], None), Err(Error::NoPath { .. })));
    // One blocked side is enough to forbid the diagonal: the path takes two straight steps.
    let b = [false, true, false, false];
    let r = ok(astar(&g, &b, None, (0, 0), (1, 1), &p, None));
    assert_eq!(r.cells, vec![(0, 0), (1, 0), (1, 1)]);
    assert!(close(r.cost, 2.0));
}

#[test]
fn walled_off_goal_is_no_path() {
    let (g, mut b) = empty(20, 20, 0.25);
    for k in 7..=13 {
        for (i, j) in [(7, k), (13, k), (k, 7), (k, 13)] {
            b[g.index(i, j)] = true;
        }
    }
    let p = SearchParams::default();
    let f = vec![0.5; 400];
    let results = [
        astar(&g, &b, None, (0, 0), (10, 10), &p, None),
        dijkstra(&g, &b, Some(&f), (0, 0), (10, 10), &p, None),
        mha_star(&g, &b, Some(&f), (0, 0), (10, 10), &SearchParams { w1: 2.0, w2: 2.0, ..p }, &[&f], None),
    ];
    for r in results {
        match r {
            // 400 cells - 24 in the wall - 25 inside it are reachable, each expanded.
            Err(Error::NoPath { expansions }) => assert!(expansions >= 351, "{expansions}"),
            other => panic!("expected NoPath, got {other:?}"),
        }
    }
    // From inside the wall, only the 25 inner cells are reachable.
    assert_eq!(astar(&g, &b, None, (10, 10), (0, 0), &p, None), Err(Error::NoPath { expansions: 25 }));
}

#[test]
fn expansion_limit_counts_all_queues() {
    let (g, b) = empty(60, 60, 1.0);
    let f: Vec<f64> = (0..3600).map(|k| (k % 7) as f64).collect();
    let p = SearchParams { gamma: 1.0, max_expansions: 10, ..SearchParams::default() };
    assert_eq!(astar(&g, &b, Some(&f), (0, 0), (59, 59), &p, None), Err(Error::ExpansionLimit { limit: 10 }));
    assert_eq!(dijkstra(&g, &b, Some(&f), (0, 0), (59, 59), &p, None), Err(Error::ExpansionLimit { limit: 10 }));
    assert_eq!(mha_star(&g, &b, Some(&f), (0, 0), (59, 59), &p, &[&f], None), Err(Error::ExpansionLimit { limit: 10 }));
    // A limit above what the search needs changes nothing.
    let free = SearchParams { max_expansions: 0, ..p };
    let full = ok(mha_star(&g, &b, Some(&f), (0, 0), (59, 59), &free, &[&f], None));
    let total: u64 = full.expansions.iter().sum();
    let capped = SearchParams { max_expansions: total, ..p };
    assert_eq!(ok(mha_star(&g, &b, Some(&f), (0, 0), (59, 59), &capped, &[&f], None)).cost, full.cost);
    let capped = SearchParams { max_expansions: total - 1, ..p };
    assert_eq!(mha_star(&g, &b, Some(&f), (0, 0), (59, 59), &capped, &[&f], None), Err(Error::ExpansionLimit { limit: total - 1 }));
}

#[test]
fn cancel_flag() {
    let (g, b) = empty(30, 30, 1.0);
    let p = SearchParams::default();
    let flag = AtomicBool::new(true);
    let c = Some(&flag);
    assert_eq!(astar(&g, &b, None, (0, 0), (29, 29), &p, c), Err(Error::Cancelled { expansions: 0 }));
    assert_eq!(dijkstra(&g, &b, None, (0, 0), (29, 29), &p, c), Err(Error::Cancelled { expansions: 0 }));
    assert_eq!(mha_star(&g, &b, None, (0, 0), (29, 29), &p, &[], c), Err(Error::Cancelled { expansions: 0 }));
    flag.store(false, Ordering::Relaxed);
    assert!(astar(&g, &b, None, (0, 0), (29, 29), &p, c).is_ok());
}

#[test]
fn cancel_from_another_thread() {
    // Dijkstra over a 400 x 400 grid would take 160 000 expansions; another thread
    // cancels it and the search stops at a multiple of the 1024-expansion check.
    let (g, b) = empty(400, 400, 1.0);
    let flag = AtomicBool::new(false);
    let r = std::thread::scope(|s| {
        s.spawn(|| flag.store(true, Ordering::Relaxed));
        dijkstra(&g, &b, None, (0, 0), (399, 399), &SearchParams::default(), Some(&flag))
    });
    match r {
        Err(Error::Cancelled { expansions }) => assert_eq!(expansions % 1024, 0),
        Ok(_) => {} // finished before the other thread ran: allowed
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn invalid_inputs_are_rejected() {
    let (g, b) = empty(4, 5, 1.0);
    let f = vec![1.0; 20];
    let p = SearchParams::default();
    let inv = |r: bimnav_core::Result<PathResult>, name: &str| match r {
        Err(Error::InvalidParams { name: n, .. }) => assert_eq!(n, name),
        other => panic!("expected InvalidParams({name}), got {other:?}"),
    };
    let shape = |r: bimnav_core::Result<PathResult>, name: &str| match r {
        Err(Error::ShapeMismatch { name: n, got, expected }) => {
            assert_eq!(n, name);
            assert_eq!(expected, vec![4, 5]);
            assert_ne!(got, vec![20]);
        }
        other => panic!("expected ShapeMismatch({name}), got {other:?}"),
    };
    let (s, t) = ((0, 0), (3, 4));
    for gamma in [f64::NAN, -1.0, f64::INFINITY] {
        let q = SearchParams { gamma, ..p };
        inv(astar(&g, &b, Some(&f), s, t, &q, None), "gamma");
        inv(dijkstra(&g, &b, Some(&f), s, t, &q, None), "gamma");
        inv(mha_star(&g, &b, Some(&f), s, t, &q, &[], None), "gamma");
    }
    inv(mha_star(&g, &b, None, s, t, &SearchParams { w1: 0.5, ..p }, &[], None), "w1");
    inv(mha_star(&g, &b, None, s, t, &SearchParams { w1: f64::NAN, ..p }, &[], None), "w1");
    inv(mha_star(&g, &b, None, s, t, &SearchParams { w2: 0.999, ..p }, &[], None), "w2");
    inv(mha_star(&g, &b, None, s, t, &SearchParams { w2: f64::INFINITY, ..p }, &[], None), "w2");
    inv(mha_star(&g, &b, None, s, t, &SearchParams { kappa: -0.5, ..p }, &[], None), "kappa");
    inv(mha_star(&g, &b, None, s, t, &SearchParams { kappa: f64::NAN, ..p }, &[], None), "kappa");
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let mut fb = f.clone();
        fb[13] = bad;
        match astar(&g, &b, Some(&fb), s, t, &p, None) {
            Err(Error::InvalidParams { name, reason }) => {
                assert_eq!(name, "field");
                assert!(reason.contains("element 13 (row 2, col 3)"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        inv(dijkstra(&g, &b, Some(&fb), s, t, &p, None), "field");
        inv(mha_star(&g, &b, Some(&fb), s, t, &p, &[], None), "field");
        inv(mha_star(&g, &b, None, s, t, &p, &[&f, &fb], None), "extra[1]");
    }
    shape(astar(&g, &b[..19], None, s, t, &p, None), "blocked");
    shape(dijkstra(&g, &b, Some(&f[..19]), s, t, &p, None), "field");
    shape(mha_star(&g, &b, Some(&f), s, t, &p, &[&f[1..]], None), "extra[0]");
    let long = vec![0.0; 21];
    shape(mha_star(&g, &b, Some(&long), s, t, &p, &[], None), "field");
    // Start and goal cells.
    inv(astar(&g, &b, None, (4, 0), t, &p, None), "start");
    inv(dijkstra(&g, &b, None, s, (0, 5), &p, None), "goal");
    inv(mha_star(&g, &b, None, s, (9, 9), &p, &[], None), "goal");
    let mut bb = b.clone();
    bb[g.index(0, 0)] = true;
    bb[g.index(3, 4)] = true;
    assert_eq!(astar(&g, &bb, None, s, (1, 1), &p, None), Err(Error::StartBlocked { x: 0.5, y: 0.5, row: 0, col: 0 }));
    assert_eq!(mha_star(&g, &bb, None, (1, 1), t, &p, &[], None), Err(Error::GoalBlocked { x: 4.5, y: 3.5, row: 3, col: 4 }));
}

#[test]
fn mha_without_field_or_extra_is_weighted_astar() {
    let m = random_map(7, 40, 40, 0.25);
    let p = SearchParams { w1: 2.0, w2: 1.5, ..SearchParams::default() };
    let best = oracle(&m, None, 0.0, CostModel::Multiplicative);
    match (best, mha_star(&m.grid, &m.blocked, None, m.start, m.goal, &p, &[], None)) {
        (Some(best), Ok(h)) => {
            assert_eq!(h.expansions.len(), 2, "anchor + Euclidean");
            assert!(h.cost <= 3.0 * best * (1.0 + 1e-9));
            let total: u64 = h.expansions.iter().sum();
            let a = ok(astar(&m.grid, &m.blocked, None, m.start, m.goal, &p, None));
            assert!(total <= a.expansions[0], "inflated search should not expand more: {total} vs {}", a.expansions[0]);
        }
        (None, Err(Error::NoPath { .. })) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn larger_random_maps_agree() {
    for seed in 0..3u64 {
        let m = random_map(seed, 120, 150, 0.2);
        for (field, cm) in [(None, CostModel::Multiplicative), (Some(&m.field[..]), CostModel::Multiplicative), (Some(&m.field[..]), CostModel::Additive)] {
            let p = SearchParams { gamma: 2.0, cost: cm, w1: 1.5, w2: 2.0, ..SearchParams::default() };
            let a = astar(&m.grid, &m.blocked, field, m.start, m.goal, &p, None);
            let d = dijkstra(&m.grid, &m.blocked, field, m.start, m.goal, &p, None);
            let h = mha_star(&m.grid, &m.blocked, field, m.start, m.goal, &p, &[], None);
            match (a, d, h) {
                (Ok(a), Ok(d), Ok(h)) => {
                    assert!(close(a.cost, d.cost), "{} vs {}", a.cost, d.cost);
                    assert!(h.cost <= 3.0 * a.cost * (1.0 + 1e-9));
                    check_path(&m, &a, field, 2.0, cm, 1).unwrap_or_else(|e| panic!("{e}"));
                    check_path(&m, &h, field, 2.0, cm, 2).unwrap_or_else(|e| panic!("{e}"));
                }
                (Err(Error::NoPath { .. }), Err(Error::NoPath { .. }), Err(Error::NoPath { .. })) => {}
                other => panic!("{other:?}"),
            }
        }
    }
}

#[test]
fn endpoints_errors_and_snap() {
    let g = Grid::new([-2.0, 1.0], 0.5, 4, 6).unwrap_or_else(|e| panic!("{e}"));
    // bounds: x in [-2, 1), y in [1, 3)
    let mut b = vec![false; 24];
    b[g.index(2, 3)] = true; // centre (-0.25, 2.25)
    b[g.index(2, 2)] = true; // centre (-0.75, 2.25)
    assert_eq!(endpoints(&g, &b, [-1.9, 1.1], [0.9, 2.9], None), Ok(((0, 0), (3, 5))));
    let oob = |x: f64, y: f64| Error::StartOutOfBounds { x, y, xmin: -2.0, xmax: 1.0, ymin: 1.0, ymax: 3.0 };
    assert_eq!(endpoints(&g, &b, [1.0, 2.0], [0.0, 2.0], None), Err(oob(1.0, 2.0)));
    assert_eq!(endpoints(&g, &b, [-2.01, 2.0], [0.0, 2.0], Some(10.0)), Err(oob(-2.01, 2.0)));
    assert_eq!(
        endpoints(&g, &b, [0.0, 2.0], [0.0, 3.0], None),
        Err(Error::GoalOutOfBounds { x: 0.0, y: 3.0, xmin: -2.0, xmax: 1.0, ymin: 1.0, ymax: 3.0 })
    );
    assert!(matches!(endpoints(&g, &b, [0.0, 2.0], [f64::INFINITY, 2.0], None), Err(Error::GoalOutOfBounds { .. })));
    for nan in [[f64::NAN, 2.0], [0.0, f64::NAN]] {
        assert!(matches!(endpoints(&g, &b, nan, [0.0, 2.0], None), Err(Error::InvalidParams { .. })));
        assert!(matches!(endpoints(&g, &b, [0.0, 2.0], nan, Some(1.0)), Err(Error::InvalidParams { .. })));
    }
    for snap in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(endpoints(&g, &b, [0.0, 2.0], [0.0, 2.0], Some(snap)), Err(Error::InvalidParams { .. })));
    }
    assert!(matches!(endpoints(&g, &b[1..], [0.0, 2.0], [0.0, 2.0], None), Err(Error::ShapeMismatch { .. })));
    // Blocked, no snap.
    assert_eq!(endpoints(&g, &b, [-0.3, 2.2], [0.0, 2.0], None), Err(Error::StartBlocked { x: -0.3, y: 2.2, row: 2, col: 3 }));
    assert_eq!(endpoints(&g, &b, [0.0, 2.0], [-0.6, 2.4], None), Err(Error::GoalBlocked { x: -0.6, y: 2.4, row: 2, col: 2 }));
    // Snap: from (-0.3, 2.2) in [2, 3], the nearest free centres are [1, 3] (-0.25, 1.75)
    // at 0.453 and [2, 4] (0.25, 2.25) at 0.552.
    assert_eq!(endpoints(&g, &b, [-0.3, 2.2], [0.0, 2.0], Some(0.5)), Ok(((1, 3), (2, 4))));
    assert_eq!(endpoints(&g, &b, [-0.3, 2.2], [0.0, 2.0], Some(0.4)), Err(Error::StartBlocked { x: -0.3, y: 2.2, row: 2, col: 3 }));
    // Exactly between [2, 2] and [2, 3] (both blocked) at x = -0.5: [1, 2] and [1, 3] and
    // [3, 2] and [3, 3] are all at the same distance; the lowest row, then column, wins.
    assert_eq!(endpoints(&g, &b, [0.0, 2.0], [-0.5, 2.25], Some(1.0)), Ok(((2, 4), (1, 2))));
    // Zero snap distance: a blocked point stays an error, a free one is returned.
    assert_eq!(endpoints(&g, &b, [0.1, 2.1], [0.1, 2.1], Some(0.0)), Ok(((2, 4), (2, 4))));
}
