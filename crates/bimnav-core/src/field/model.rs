//! [`FieldModel`]: per-object distances cached once, re-weighted per family without any
//! distance computation.
//!
//! Layout, per object: one run of cells per grid row of its window (`j0`, `len`, offset),
//! and two flat arrays over the runs' cells, the exact distance `D` (metres) and
//! `exp(-D/λ)`. A run spans the first to the last cell of the row with `D < reach`; cells
//! in between that are farther (only possible for non-convex or multi-part footprints) are
//! stored as `D = +inf`, `exp = 0`, so they never contribute. [`FieldModel::evaluate`]
//! sums the same values in the same object order as [`potential`](super::potential),
//! so the two agree bit for bit.

use super::falloff::falloff;
use super::kernel::{Prepared, Scratch, Window};
use super::{bands, check_d_max, check_decay, check_gains};
use crate::error::{Error, Result};
use crate::geometry::Footprint;
use crate::grid::{self, Grid};
use rayon::prelude::*;

/// The cells of one grid row that an object reaches.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// First column.
    j0: u32,
    /// Number of cells.
    len: u32,
    /// Offset of the first cell in the object's value arrays.
    off: usize,
}

/// One object's cached cells.
#[derive(Debug, Clone)]
struct Cached {
    /// Family index.
    group: usize,
    /// Window of the cached cells, `None` if no cell is within reach.
    window: Option<Window>,
    /// One run per row `window.0 ..= window.1`.
    runs: Vec<Run>,
    /// Exact distances, metres (`+inf` for gaps inside a run).
    dist: Vec<f64>,
    /// `exp(-dist / decay)` (0 for gaps).
    expd: Vec<f64>,
}

/// Building one object's cache (a [`bands::Job`], so that it gets the AVX2 compilation).
struct Build<'a> {
    p: &'a Prepared,
    grid: &'a Grid,
    reach: f64,
    decay: f64,
    group: usize,
}

impl bands::Job for Build<'_> {
    type Out = Cached;

    #[inline(always)]
    fn run(&self) -> Cached {
        let Build { p, grid, reach, decay, group } = *self;
        let mut c = Cached { group, window: None, runs: Vec::new(), dist: Vec::new(), expd: Vec::new() };
        let Some((i0, i1, _, _)) = p.window(grid, reach) else { return c };
        // Reserve once: the row spans bound the cells kept.
        let cap: usize = (i0..=i1).map(|i| p.row_span(grid, i, reach).map_or(0, |(a, b)| b - a + 1)).sum();
        c.dist.reserve_exact(cap);
        c.expd.reserve_exact(cap);
        c.runs.reserve_exact(i1 - i0 + 1);
        let mut s = Scratch::default();
        let (mut first, mut last, mut jmin, mut jmax) = (usize::MAX, 0, usize::MAX, 0);
        for i in i0..=i1 {
            let mut run = Run { j0: 0, len: 0, off: c.dist.len() };
            if let Some((a, b)) = p.row_span(grid, i, reach) {
                p.row_distances(grid, i, a, b - a + 1, &mut s);
                let d = &s.d;
                if let (Some(u), Some(v)) = (d.iter().position(|&d| d < reach), d.iter().rposition(|&d| d < reach)) {
                    let (d, at) = (&d[u..=v], c.dist.len());
                    c.dist.resize(at + d.len(), 0.0);
                    c.expd.resize(at + d.len(), 0.0);
                    for ((o, e), &d) in c.dist[at..].iter_mut().zip(&mut c.expd[at..]).zip(d) {
                        let f = falloff(d, decay);
                        (*o, *e) = if d < reach { (d, f) } else { (f64::INFINITY, 0.0) };
                    }
                    run = Run { j0: (a + u) as u32, len: (v - u + 1) as u32, off: run.off };
                    (first, last, jmin, jmax) = (first.min(i), i, jmin.min(a + u), jmax.max(a + v));
                }
            }
            c.runs.push(run);
        }
        if first == usize::MAX {
            c.runs.clear();
            return c;
        }
        c.runs.truncate(last - i0 + 1);
        c.runs.drain(..first - i0);
        c.window = Some((first, last, jmin, jmax));
        c
    }
}

impl Cached {
    fn build(p: &Prepared, grid: &Grid, reach: f64, decay: f64, group: usize) -> Self {
        bands::run_job(&Build { p, grid, reach, decay, group })
    }

    /// The run of row `i` (which must lie in the window).
    #[inline]
    fn row(&self, i: usize) -> (usize, std::ops::Range<usize>) {
        let w0 = self.window.map_or(0, |w| w.0);
        let r = self.runs[i - w0];
        (r.j0 as usize, r.off..r.off + r.len as usize)
    }

    /// Add `w · exp(-D/λ)` over the cells of row `i` with `D < d_max` into `row`.
    #[inline(always)]
    fn add_row(&self, i: usize, row: &mut [f64], w: f64, d_max: f64, reach: f64) {
        let (j0, vals) = self.row(i);
        let out = &mut row[j0..j0 + vals.len()];
        let e = &self.expd[vals.clone()];
        if d_max >= reach {
            // Every stored cell has D < reach (gaps carry exp = 0).
            for (o, &e) in out.iter_mut().zip(e) {
                *o += w * e;
            }
        } else {
            let d = &self.dist[vals];
            // An unconditional store of a select: a conditional one becomes a (slow) masked
            // store on AMD CPUs.
            for ((o, &e), &d) in out.iter_mut().zip(e).zip(d) {
                *o += if d < d_max { w * e } else { 0.0 };
            }
        }
    }

    /// Bytes this cache holds.
    fn bytes(&self) -> usize {
        self.dist.len() * 16 + self.runs.len() * std::mem::size_of::<Run>()
    }
}

/// One row of one object's term of [`FieldModel::evaluate`].
struct EvalRows<'a, D> {
    model: &'a FieldModel,
    gains: &'a [f64],
    d_max: &'a D,
}

impl<D: Fn(usize) -> f64 + Sync> bands::RowOp<f64> for EvalRows<'_, D> {
    #[inline(always)]
    fn apply(&self, k: usize, i: usize, row: &mut [f64], _: &mut Scratch) {
        if let Some(c) = &self.model.objects[k] {
            c.add_row(i, row, self.gains[c.group], (self.d_max)(c.group), self.model.reach);
        }
    }
}

/// Per-object distances cached once, so that gains and reach can change without any
/// distance computation.
///
/// Objects have ids (`0..` in the order given to [`FieldModel::new`], then one new id per
/// [`FieldModel::add_object`]); a removed id is never reused. Each object belongs to one
/// family (group); gains and cut-offs are given per group.
///
/// # Example
/// ```
/// use bimnav_core::{field::{potential, FieldModel}, Footprint, Grid};
/// let g = Grid::new([0.0, 0.0], 0.1, 20, 30).unwrap();
/// let sq = |x: f64| Footprint::new(&[vec![[x, 0.5], [x + 0.4, 0.5], [x + 0.4, 0.9], [x, 0.9]]], 0).unwrap();
/// let fps = [sq(0.5), sq(2.0)];
/// let m = FieldModel::new(&g, &fps, &[0, 1], 2, 1.5, 0.5).unwrap();
/// let f = m.evaluate(&[1.0, 3.0], &[1.5, 1.0]).unwrap();
/// assert_eq!(f, potential(&g, &fps, &[1.0, 3.0], &[1.5, 1.0], 0.5).unwrap());
/// ```
#[derive(Debug, Clone)]
pub struct FieldModel {
    grid: Grid,
    reach: f64,
    decay: f64,
    n_groups: usize,
    objects: Vec<Option<Cached>>,
}

impl FieldModel {
    /// Cache, for each footprint, the distances of the cells within `reach` metres.
    /// `groups[k]` is the family index (in `0..n_groups`) of footprint `k`.
    ///
    /// `reach` (metres, finite, `>= 0`) is the largest cut-off [`FieldModel::evaluate`] will
    /// accept; `decay` is λ in metres (finite, `> 0`). Refused with
    /// [`Error::GridTooLarge`] if the dense field would not fit in
    /// [`grid::DEFAULT_MAX_BYTES`], and with [`Error::InvalidParams`] on `reach` if the cache
    /// would not.
    pub fn new(grid: &Grid, footprints: &[Footprint], groups: &[usize], n_groups: usize, reach: f64, decay: f64) -> Result<Self> {
        if groups.len() != footprints.len() {
            return Err(Error::ShapeMismatch { name: "groups".into(), got: vec![groups.len()], expected: vec![footprints.len()] });
        }
        if let Some((k, g)) = groups.iter().enumerate().find(|(_, g)| **g >= n_groups) {
            return Err(Error::param("groups", format!("groups[{k}] = {g}; every group must be in 0..{n_groups} (n_groups)")));
        }
        check_d_max("reach", &[reach]).map_err(|_| Error::param("reach", format!("must be a finite distance >= 0 metres, got {reach}")))?;
        check_decay(decay)?;
        grid.check_alloc(8, grid::DEFAULT_MAX_BYTES)?;
        let prepared = super::prepare_all(footprints)?;
        // Upper bound of the cache size, before allocating it.
        let cells: u128 = prepared
            .iter()
            .filter_map(|p| p.window(grid, reach).map(|w| (p, w)))
            .map(|(p, (i0, i1, _, _))| {
                (i0..=i1).map(|i| p.row_span(grid, i, reach).map_or(0, |(a, b)| (b - a + 1) as u128)).sum::<u128>()
                    + (i1 - i0 + 1) as u128
            })
            .sum();
        Self::check_cache(cells * 16)?;
        let objects = prepared
            .par_iter()
            .zip(groups.par_iter())
            .map(|(p, &g)| Some(Cached::build(p, grid, reach, decay, g)))
            .collect();
        Ok(FieldModel { grid: *grid, reach, decay, n_groups, objects })
    }

    fn check_cache(bytes: u128) -> Result<()> {
        if bytes > grid::DEFAULT_MAX_BYTES {
            return Err(Error::param(
                "reach",
                format!("caching the cells within reach would need about {bytes} bytes, more than {} bytes; lower reach or use a coarser grid", grid::DEFAULT_MAX_BYTES),
            ));
        }
        Ok(())
    }

    /// The field for per-group gains and per-group `d_max` (each `<= reach`).
    ///
    /// `gains` has one finite value `>= 0` per group; `d_max` (metres) one per group, or a
    /// single value for all, each finite, `>= 0` and `<= reach`. Computes no distance.
    pub fn evaluate(&self, gains: &[f64], d_max: &[f64]) -> Result<Vec<f64>> {
        let dm = self.check_weights(gains, d_max)?;
        self.grid.check_alloc(8, grid::DEFAULT_MAX_BYTES)?;
        let windows: Vec<Option<Window>> = self
            .objects
            .iter()
            .map(|o| o.as_ref().and_then(|c| if gains[c.group] == 0.0 || dm(c.group) == 0.0 { None } else { c.window }))
            .collect();
        let out = bands::rasterise(&self.grid, 0.0f64, &windows, EvalRows { model: self, gains, d_max: &dm });
        Ok(out)
    }

    /// Validate per-group gains and cut-offs; returns the cut-off lookup.
    fn check_weights<'a>(&self, gains: &'a [f64], d_max: &'a [f64]) -> Result<impl Fn(usize) -> f64 + Sync + 'a> {
        let n = self.n_groups;
        if gains.len() != n {
            return Err(Error::ShapeMismatch { name: "gains".into(), got: vec![gains.len()], expected: vec![n] });
        }
        if !(d_max.len() == n || d_max.len() == 1) {
            return Err(Error::ShapeMismatch { name: "d_max".into(), got: vec![d_max.len()], expected: vec![n] });
        }
        check_gains("gains", gains)?;
        check_d_max("d_max", d_max)?;
        if let Some((g, d)) = d_max.iter().enumerate().find(|(_, d)| **d > self.reach) {
            return Err(Error::param("d_max", format!("d_max[{g}] = {d} exceeds the model's reach of {} metres; rebuild the model with a larger reach", self.reach)));
        }
        Ok(move |g: usize| if d_max.len() == 1 { d_max[0] } else { d_max[g] })
    }

    fn cached(&self, id: usize) -> Result<&Cached> {
        self.objects
            .get(id)
            .and_then(|o| o.as_ref())
            .ok_or_else(|| Error::param("id", format!("no object with id {id} (removed, or never added; ids are below {})", self.objects.len())))
    }

    /// Cache a new object in family `group`; returns its id.
    pub fn add_object(&mut self, footprint: &Footprint, group: usize) -> Result<usize> {
        if group >= self.n_groups {
            return Err(Error::param("group", format!("{group} is not a family of this model; groups are 0..{}", self.n_groups)));
        }
        let id = self.objects.len();
        let p = Prepared::new(footprint, id)?;
        if let Some((i0, i1, j0, j1)) = p.window(&self.grid, self.reach) {
            Self::check_cache((i1 - i0 + 1) as u128 * (j1 - j0 + 1) as u128 * 16)?;
        }
        self.objects.push(Some(Cached::build(&p, &self.grid, self.reach, self.decay, group)));
        Ok(id)
    }

    /// Forget object `id` (its cells are freed; the id is not reused).
    pub fn remove_object(&mut self, id: usize) -> Result<()> {
        self.cached(id)?;
        self.objects[id] = None;
        Ok(())
    }

    /// Add a new, empty family; returns its index.
    pub fn add_group(&mut self) -> usize {
        self.n_groups += 1;
        self.n_groups - 1
    }

    /// Number of families.
    pub fn n_groups(&self) -> usize {
        self.n_groups
    }

    /// Number of live objects.
    pub fn n_objects(&self) -> usize {
        self.objects.iter().filter(|o| o.is_some()).count()
    }

    /// Ids of the live objects, ascending.
    pub fn object_ids(&self) -> Vec<usize> {
        self.objects.iter().enumerate().filter_map(|(k, o)| o.as_ref().map(|_| k)).collect()
    }

    /// Family of object `id`.
    pub fn group_of(&self, id: usize) -> Result<usize> {
        Ok(self.cached(id)?.group)
    }

    /// Inclusive window `(i0, i1, j0, j1)` of the cells object `id` reaches, `None` if it
    /// reaches none.
    pub fn object_window(&self, id: usize) -> Result<Option<(usize, usize, usize, usize)>> {
        Ok(self.cached(id)?.window)
    }

    /// In place, add `sign · gain · exp(-D/λ) · [D < d_max]` of object `id` to `field`
    /// (row-major `ny*nx`), touching only its cells. `sign = 1` adds the object, `-1`
    /// removes it again (up to rounding). `gain` finite `>= 0`, `d_max` in `[0, reach]`
    /// metres, `sign` finite.
    pub fn apply_object(&self, id: usize, field: &mut [f64], gain: f64, d_max: f64, sign: f64) -> Result<()> {
        let c = self.cached(id)?;
        if field.len() != self.grid.len() {
            return Err(Error::ShapeMismatch { name: "field".into(), got: vec![field.len()], expected: vec![self.grid.ny, self.grid.nx] });
        }
        check_gains("gain", &[gain])?;
        check_d_max("d_max", &[d_max])?;
        if d_max > self.reach {
            return Err(Error::param("d_max", format!("{d_max} exceeds the model's reach of {} metres", self.reach)));
        }
        if !sign.is_finite() {
            return Err(Error::param("sign", format!("must be finite (normally +1 or -1), got {sign}")));
        }
        let Some((i0, i1, _, _)) = c.window else { return Ok(()) };
        let nx = self.grid.nx;
        for i in i0..=i1 {
            c.add_row(i, &mut field[i * nx..(i + 1) * nx], sign * gain, d_max, self.reach);
        }
        Ok(())
    }

    /// The grid the model was built on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Largest cut-off the model accepts, metres.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Decay length λ, metres.
    pub fn decay(&self) -> f64 {
        self.decay
    }

    /// Bytes held by the cached cells.
    pub fn cache_bytes(&self) -> usize {
        self.objects.iter().flatten().map(Cached::bytes).sum()
    }
}
