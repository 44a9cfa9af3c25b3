//! Search benchmarks: A*, SMHA* (w1 = 1.5, w2 = 2) and Dijkstra on fixed-seed random maps
//! of 500², 1000² and 2000² cells with 20 % blocked cells, corner to corner, without a
//! field (uniform) and with a smooth random field and γ = 5 (weighted).
//!
//! Throughput is reported in expansions per second (criterion's "elements").

use bimnav_core::search::{astar, dijkstra, mha_star, PathResult, SearchParams};
use bimnav_core::{Grid, Result};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

/// xorshift64*: a tiny fixed-seed generator (no dependency).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

struct Map {
    grid: Grid,
    blocked: Vec<bool>,
    field: Vec<f64>,
}

/// `n x n` cells, 20 % blocked at random, corners free and connected; a smooth field in
/// [0, 1] made of a few random low-frequency waves.
fn map(n: usize, seed: u64) -> Map {
    let grid = Grid::new([0.0, 0.0], 0.1, n, n).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = Rng(seed);
    let waves: Vec<[f64; 4]> = (0..6)
        .map(|_| {
            let k = 2.0 * std::f64::consts::PI * (1.0 + 4.0 * rng.unit()) / n as f64;
            let a = 2.0 * std::f64::consts::PI * rng.unit();
            [k * a.cos(), k * a.sin(), 2.0 * std::f64::consts::PI * rng.unit(), rng.unit()]
        })
        .collect();
    let wsum: f64 = waves.iter().map(|w| w[3]).sum();
    let mut field = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let v: f64 = waves.iter().map(|w| w[3] * 0.5 * (1.0 + (w[0] * j as f64 + w[1] * i as f64 + w[2]).sin())).sum();
            field[i * n + j] = v / wsum;
        }
    }
    loop {
        let mut blocked: Vec<bool> = (0..n * n).map(|_| rng.unit() < 0.2).collect();
        blocked[0] = false;
        blocked[n * n - 1] = false;
        let p = SearchParams::default();
        if astar(&grid, &blocked, None, (0, 0), (n - 1, n - 1), &p, None).is_ok() {
            return Map { grid, blocked, field };
        }
    }
}

type Planner = fn(&Map, bool, &SearchParams) -> Result<PathResult>;

fn run_astar(m: &Map, weighted: bool, p: &SearchParams) -> Result<PathResult> {
    let n = m.grid.nx;
    astar(&m.grid, &m.blocked, weighted.then_some(&m.field[..]), (0, 0), (n - 1, n - 1), p, None)
}

fn run_mha(m: &Map, weighted: bool, p: &SearchParams) -> Result<PathResult> {
    let n = m.grid.nx;
    let p = SearchParams { w1: 1.5, w2: 2.0, ..*p };
    mha_star(&m.grid, &m.blocked, weighted.then_some(&m.field[..]), (0, 0), (n - 1, n - 1), &p, &[], None)
}

fn run_dijkstra(m: &Map, weighted: bool, p: &SearchParams) -> Result<PathResult> {
    let n = m.grid.nx;
    dijkstra(&m.grid, &m.blocked, weighted.then_some(&m.field[..]), (0, 0), (n - 1, n - 1), p, None)
}

fn bench_search(c: &mut Criterion) {
    let planners: [(&str, Planner); 3] = [("astar", run_astar), ("mha_star", run_mha), ("dijkstra", run_dijkstra)];
    for n in [500usize, 1000, 2000] {
        let m = map(n, 0x5EED_0000 + n as u64);
        for weighted in [false, true] {
            let p = SearchParams { gamma: if weighted { 5.0 } else { 0.0 }, ..SearchParams::default() };
            let mut group = c.benchmark_group(format!("search/{n}x{n}/{}", if weighted { "weighted" } else { "uniform" }));
            group.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
            for (name, run) in planners {
                let r = run(&m, weighted, &p).unwrap_or_else(|e| panic!("{name} {n}: {e}"));
                let exp: u64 = r.expansions.iter().sum();
                eprintln!("{name:>8} {n}x{n} {:>8}: cost {:.3}, length {:.3} m, {exp} expansions {:?}", if weighted { "weighted" } else { "uniform" }, r.cost, r.length, r.expansions);
                group.throughput(Throughput::Elements(exp));
                group.bench_with_input(BenchmarkId::from_parameter(name), &m, |b, m| b.iter(|| black_box(run(m, weighted, &p))));
            }
            group.finish();
        }
    }
}

criterion_group!(benches, bench_search);
criterion_main!(benches);
