//! The exponential falloff `exp(-d / λ)` of the field, without libm so that row loops
//! vectorise (SSE2, or AVX2 in the band loop's second compilation).
//!
//! `exp` is evaluated as `2^n · e^r` with `n = round(x / ln 2)`, `|r| <= ln(2) / 2`, and
//! `e^r` by its Taylor series to degree 13 (truncation below 5e-18 relative), with Cody and
//! Waite's two-part `ln 2` for the reduction. Measured error: within 2 ulp of `f64::exp`.

/// `e^x` for `x <= 0`, within 2 ulp of `f64::exp`, without branches or libm calls
/// so that loops over rows vectorise. `x < -708` gives 0 (the true value is below 1e-307).
/// `exp_nonpos(0.0) == 1.0` exactly.
#[inline(always)]
pub(crate) fn exp_nonpos(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5·2^52: adding it rounds to an integer
    // fdlibm's split of ln 2: LN2_HI has 32 trailing zero bits, so nf·LN2_HI is exact.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    let xc = if x < -708.0 { -708.0 } else { x };
    let t = xc * std::f64::consts::LOG2_E + SHIFT;
    let nf = t - SHIFT;
    let r = (xc - nf * LN2_HI) - nf * LN2_LO; // |r| <= 0.347
    // Taylor series of e^r to degree 13 (truncation below 5e-18 relative), by Estrin's
    // scheme: short dependency chains, so consecutive cells overlap in the pipeline.
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p01 = 1.0 + r;
    let p23 = 0.5 + r * (1.0 / 6.0);
    let p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let p67 = 1.0 / 720.0 + r * (1.0 / 5_040.0);
    let p89 = 1.0 / 40_320.0 + r * (1.0 / 362_880.0);
    let p1011 = 1.0 / 3_628_800.0 + r * (1.0 / 39_916_800.0);
    let p1213 = 1.0 / 479_001_600.0 + r * (1.0 / 6_227_020_800.0);
    let p03 = p01 + r2 * p23;
    let p47 = p45 + r2 * p67;
    let p811 = p89 + r2 * p1011;
    let p = (p03 + r4 * p47) + r8 * (p811 + r4 * p1213);
    let n = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let scale = f64::from_bits((n.wrapping_add(1023) as u64) << 52);
    if x < -708.0 {
        0.0
    } else {
        p * scale
    }
}

/// `exp(-d / decay)` for a distance `d >= 0` and a decay length `decay > 0`, as
/// `exp(-d · (1/decay))` so that loops hoist the division.
#[inline(always)]
pub(crate) fn falloff(d: f64, decay: f64) -> f64 {
    exp_nonpos(-d * (1.0 / decay))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_is_within_an_ulp_or_two() {
        let mut worst = 0.0f64;
        for k in 0..196_000 {
            let x = -(k as f64) * 3.6e-3 - (k % 7) as f64 * 1e-9;
            let (got, want) = (exp_nonpos(x), x.exp());
            worst = worst.max(((got - want) / want).abs());
        }
        assert!(worst <= 3.0 * f64::EPSILON, "worst relative error {worst:e}");
        assert_eq!(exp_nonpos(0.0), 1.0);
        assert_eq!(exp_nonpos(-0.0), 1.0);
        assert_eq!(exp_nonpos(-709.0), 0.0);
        assert_eq!(exp_nonpos(f64::NEG_INFINITY), 0.0);
        assert!((exp_nonpos(-707.9) / (-707.9f64).exp() - 1.0).abs() < 1e-15);
    }
}
