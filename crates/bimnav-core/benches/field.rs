//! Field, occupancy and FieldModel on fixed random maps.
//!
//! Maps: square grids of 500², 1000² and 2000² cells at 0.05 m (25, 50 and 100 m wide),
//! with 10, 100 or 500 objects of 0.2-2 m drawn by a fixed-seed xorshift generator: half
//! axis-aligned boxes, a quarter rotated boxes, a quarter star-shaped polygons of 5-8
//! vertices. Field cut-off d_max = 2 m, decay 1 m; occupancy radius 0.3 m; the model has
//! 10 families (object k in family k mod 10); evaluate uses d_max 2 m for even families and
//! 1 m for odd ones.
//!
//! Run: `cargo bench -p bimnav-core --bench field` (add a filter such as `potential/1000`).

use bimnav_core::field::{potential, FieldModel};
use bimnav_core::occupancy::occupancy;
use bimnav_core::{Footprint, Grid};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::cell::OnceCell;
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration;

const RES: f64 = 0.05;
const D_MAX: f64 = 2.0;
const DECAY: f64 = 1.0;
const FAMILIES: usize = 10;

/// xorshift64*: a tiny deterministic generator, uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// `n` random footprints inside a `side` x `side` metre square.
fn random_map(n: usize, side: f64, seed: u64) -> Vec<Footprint> {
    let mut rng = Rng(seed.max(1));
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let (cx, cy) = (rng.range(0.0, side), rng.range(0.0, side));
        let (w, h) = (rng.range(0.2, 2.0), rng.range(0.2, 2.0));
        let kind = rng.next();
        let ring: Vec<[f64; 2]> = if kind < 0.5 {
            vec![[cx, cy], [cx + w, cy], [cx + w, cy + h], [cx, cy + h]]
        } else if kind < 0.75 {
            let (c, s) = (rng.range(0.0, TAU).cos(), rng.range(0.0, TAU).sin());
            [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
                .iter()
                .map(|p| [cx + c * p[0] * w - s * p[1] * h, cy + s * p[0] * w + c * p[1] * h])
                .collect()
        } else {
            let m = 5 + (rng.next() * 4.0) as usize;
            (0..m)
                .map(|k| {
                    let a = TAU * (k as f64 + rng.range(0.0, 0.8)) / m as f64;
                    let r = 0.5 * w * rng.range(0.4, 1.0);
                    [cx + r * a.cos(), cy + r * a.sin()]
                })
                .collect()
        };
        if let Ok(f) = Footprint::new(&[ring], out.len()) {
            out.push(f);
        }
    }
    out
}

fn cases() -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    for n in [500, 1000, 2000] {
        for objects in [10, 100, 500] {
            v.push((n, objects));
        }
    }
    v
}

fn setup(n: usize, objects: usize) -> (Grid, Vec<Footprint>) {
    let grid = Grid::new([0.0, 0.0], RES, n, n).unwrap_or_else(|e| panic!("{e}"));
    (grid, random_map(objects, n as f64 * RES, 0x5EED + objects as u64))
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("field");
    g.sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_millis(1500));
    for (n, objects) in cases() {
        let (grid, fps) = setup(n, objects);
        let id = format!("{n}/{objects}");
        let gains = vec![1.0; objects];
        g.bench_with_input(BenchmarkId::new("potential", &id), &(), |b, _| {
            b.iter(|| black_box(potential(&grid, &fps, &gains, &[D_MAX], DECAY)))
        });
        g.bench_with_input(BenchmarkId::new("occupancy", &id), &(), |b, _| b.iter(|| black_box(occupancy(&grid, &fps, 0.3))));
        let groups: Vec<usize> = (0..objects).map(|k| k % FAMILIES).collect();
        g.bench_with_input(BenchmarkId::new("model_new", &id), &(), |b, _| {
            b.iter(|| black_box(FieldModel::new(&grid, &fps, &groups, FAMILIES, D_MAX, DECAY)))
        });
        // Built only if the evaluate benchmark is selected.
        let model = OnceCell::new();
        let fam_gains: Vec<f64> = (0..FAMILIES).map(|k| 0.5 + k as f64 * 0.1).collect();
        let fam_dmax: Vec<f64> = (0..FAMILIES).map(|k| if k % 2 == 0 { D_MAX } else { 1.0 }).collect();
        g.bench_with_input(BenchmarkId::new("model_evaluate", &id), &(), |b, _| {
            let m = model.get_or_init(|| FieldModel::new(&grid, &fps, &groups, FAMILIES, D_MAX, DECAY).unwrap_or_else(|e| panic!("{e}")));
            b.iter(|| black_box(m.evaluate(&fam_gains, &fam_dmax)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
