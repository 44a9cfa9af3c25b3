//! Parallel rasterisation over bands of rows.
//!
//! The output is cut into bands of whole rows; rayon hands bands to threads, and each band
//! visits, in ascending object order, the objects whose window meets it. Every band writes
//! only its own slice, so there are no locks, and each cell sums its objects in the same
//! order as a sequential loop would (results do not depend on the thread count).

use super::kernel::{Scratch, Window};
use crate::grid::Grid;
use rayon::prelude::*;

/// Tests set this to check the generic compilation against the AVX2 one.
#[cfg(test)]
pub(crate) static FORCE_GENERIC: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether to run the AVX2 compilation.
#[cfg(target_arch = "x86_64")]
#[inline]
fn use_avx2() -> bool {
    #[cfg(test)]
    if FORCE_GENERIC.load(std::sync::atomic::Ordering::Relaxed) {
        return false;
    }
    std::arch::is_x86_feature_detected!("avx2")
}

/// Rows per band: at least eight bands per thread, and at most 16 rows so that a band of
/// a wide grid stays in cache while its objects are added.
fn band_rows(ny: usize) -> usize {
    let bands = 8 * rayon::current_num_threads().max(1);
    ny.div_ceil(bands).clamp(1, 16)
}

/// The work done on one row of one object.
pub(crate) trait RowOp<T>: Sync {
    /// Update `row` (the full output row `i`, `grid.nx` values) for object `k`.
    /// Implementations should be `#[inline(always)]`, so that they are compiled into the
    /// AVX2 version of the band loop too.
    fn apply(&self, k: usize, i: usize, row: &mut [T], scratch: &mut Scratch);
}

/// A new row-major `ny*nx` array, each band filled with `zero` and then given
/// `f.apply(object, row, row_slice, scratch)` for every row of every object's window that
/// falls in it. `windows[k] = None` skips object `k`. `scratch` is reused within a band.
///
/// Each band initialises its own slice just before using it, so the array is written once,
/// in parallel and while in cache, instead of being zeroed up front by one thread.
///
/// On x86-64 CPUs with AVX2 the band loop (and everything `f` inlines) is compiled a second
/// time for AVX2 and chosen at run time. Both versions perform the same IEEE operations (no
/// fused multiply-add), so the results are identical bit for bit.
pub(crate) fn rasterise<T, F>(grid: &Grid, zero: T, windows: &[Option<Window>], f: F) -> Vec<T>
where
    T: Copy + Send + Sync,
    F: RowOp<T>,
{
    let (nx, n) = (grid.nx, grid.len());
    let rows = band_rows(grid.ny);
    #[cfg(target_arch = "x86_64")]
    let avx2 = use_avx2();
    let mut out: Vec<T> = Vec::with_capacity(n);
    out.spare_capacity_mut()[..n].par_chunks_mut(rows * nx).enumerate().for_each(|(b, band)| {
        for v in band.iter_mut() {
            v.write(zero);
        }
        // SAFETY: every element of `band` was initialised just above, and `MaybeUninit<T>`
        // has the same layout as `T`.
        let band: &mut [T] = unsafe { std::slice::from_raw_parts_mut(band.as_mut_ptr().cast::<T>(), band.len()) };
        #[cfg(target_arch = "x86_64")]
        if avx2 {
            // SAFETY: the CPU supports AVX2, checked above.
            unsafe { band_avx2(windows, &f, band, b * rows, nx) };
            return;
        }
        band_generic(windows, &f, band, b * rows, nx);
    });
    // SAFETY: the bands above cover `0..n` and initialised every element (a panic in a band
    // propagates out of `for_each` before this line, leaving `out` empty).
    unsafe { out.set_len(n) };
    out
}

/// A piece of work that, like the band loop, is worth compiling a second time for AVX2.
pub(crate) trait Job {
    /// What the job returns.
    type Out;
    /// Do the work; implementations should be `#[inline(always)]`.
    fn run(&self) -> Self::Out;
}

/// Run `job`, in its AVX2 compilation when the CPU has AVX2 (same results bit for bit).
pub(crate) fn run_job<J: Job>(job: &J) -> J::Out {
    #[cfg(target_arch = "x86_64")]
    if use_avx2() {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { job_avx2(job) };
    }
    job.run()
}

/// [`Job::run`] compiled with AVX2 enabled.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn job_avx2<J: Job>(job: &J) -> J::Out {
    job.run()
}

/// [`band_generic`] compiled with AVX2 enabled.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn band_avx2<T, F>(windows: &[Option<Window>], f: &F, band: &mut [T], r0: usize, nx: usize)
where
    F: RowOp<T>,
{
    band_generic(windows, f, band, r0, nx);
}

/// Rows `r0..` of `band` (whole rows of `nx` values): every object's rows that fall in it.
#[inline(always)]
fn band_generic<T, F>(windows: &[Option<Window>], f: &F, band: &mut [T], r0: usize, nx: usize)
where
    F: RowOp<T>,
{
    let r1 = r0 + band.len() / nx; // exclusive
    let mut scratch = Scratch::default();
    for (k, w) in windows.iter().enumerate() {
        let Some((i0, i1, _, _)) = *w else { continue };
        let (lo, hi) = (i0.max(r0), (i1 + 1).min(r1));
        for i in lo..hi {
            let off = (i - r0) * nx;
            f.apply(k, i, &mut band[off..off + nx], &mut scratch);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_window_row_is_visited_once() {
        // 37 rows: the last band is shorter than the others.
        let g = Grid::new([0.0, 0.0], 1.0, 37, 5).unwrap_or_else(|e| panic!("{e}"));
        let windows = vec![Some((0, 36, 0, 4)), None, Some((10, 12, 1, 2)), Some((36, 36, 4, 4))];
        struct Count;
        impl RowOp<u32> for Count {
            fn apply(&self, k: usize, _: usize, row: &mut [u32], _: &mut Scratch) {
                row[k] += 1;
            }
        }
        let out = rasterise(&g, 0u32, &windows, Count);
        for i in 0..g.ny {
            let row = &out[i * 5..(i + 1) * 5];
            assert_eq!(row[0], 1);
            assert_eq!(row[1], 0);
            assert_eq!(row[2], u32::from((10..=12).contains(&i)));
            assert_eq!(row[3], u32::from(i == 36));
        }
    }
}
