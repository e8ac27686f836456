//! Portable log2 and exp2 in plain f64 arithmetic, so that η^β = exp2(−β·log2 cost) can be
//! taken over a whole window row at once: LLVM vectorises these loops (no libm call, no table
//! lookup), and the results are the same bits on every IEEE machine, unlike libm's `powf`.
//!
//! Accuracy (tested below): |exp2(x) / 2^x − 1| < 1e-8 and |log2(c) − log2 c| < 1.1e-9
//! (absolute), so that for β ≤ 12 the f64 value of η^β is within 1.7e-8 of the exact one and,
//! rounded to the f32 weight, within 2^-23 ≈ 1.2e-7 (one f32 unit in the last place) of `powf`'s.

use super::kernels::Weight;

/// 1.5 · 2^52: adding it to |x| < 2^51 rounds x to an integer held in the low mantissa bits.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// Degree of the Taylor polynomial of 2^f = e^(f·ln 2) on |f| ≤ 1/2; the terms left out sum to
/// less than 1.03·(ln 2 / 2)^8 / 8! ≈ 5.3e-9, relative to 2^f ≥ 0.707: below 7.5e-9.
const EXP2_DEGREE: usize = 7;

/// (ln 2)^k / k!, k = 0 … EXP2_DEGREE.
const EXP2_COEFFICIENTS: [f64; EXP2_DEGREE + 1] = {
    let mut c = [1.0; EXP2_DEGREE + 1];
    let mut k = 1;
    while k <= EXP2_DEGREE {
        c[k] = c[k - 1] * std::f64::consts::LN_2 / k as f64;
        k += 1;
    }
    c
};

/// 2^x, exact at integers (the polynomial's constant term is 1); saturates outside
/// [−1021, 1023] (2^−1021 and 2^1023 scaled, i.e. 0 and ∞ once rounded to f32).
#[inline(always)]
pub(super) fn exp2(x: f64) -> f64 {
    let x = x.clamp(-1021.0, 1023.0);
    // x = n + f with n the nearest integer and |f| ≤ 1/2 (f exact: n and x share the binade).
    let shifted = x + ROUNDER;
    let n = shifted - ROUNDER;
    let f = x - n;
    let mut p = EXP2_COEFFICIENTS[EXP2_DEGREE];
    for k in (0..EXP2_DEGREE).rev() {
        p = p * f + EXP2_COEFFICIENTS[k];
    }
    // Multiply by 2^n by adding n to the exponent field (n is the low bits of `shifted`).
    let n_bits = shifted.to_bits().wrapping_sub(ROUNDER.to_bits());
    f64::from_bits(p.to_bits().wrapping_add(n_bits << 52))
}

/// 2^52 as the bits of an f64: OR-ing an integer below 2^52 into its mantissa and subtracting
/// 2^52 converts the integer exactly, with integer operations SSE2 has in vector form.
const TWO_TO_52_BITS: u64 = 0x4330_0000_0000_0000;

/// log2 c for c > 0 (c below the smallest normal is taken as it; ∞ gives ∞): c = 2^e·m with
/// m in [√½, √2), and ln m = 2·atanh(s) = 2·(s + s³/3 + … + s⁹/9), s = (m − 1)/(m + 1),
/// |s| ≤ 3 − 2√2; the terms left out sum to less than 1.04·2·s¹¹/11 ≈ 7.0e-10 in ln m, 1.0e-9 in
/// log2. Branch-free (selects only), so that loops over it vectorise.
#[inline(always)]
pub(super) fn log2(c: f64) -> f64 {
    let normal = if c < f64::MIN_POSITIVE {
        f64::MIN_POSITIVE
    } else {
        c
    };
    let bits = normal.to_bits();
    let biased_exponent =
        f64::from_bits(TWO_TO_52_BITS | (bits >> 52)) - f64::from_bits(TWO_TO_52_BITS);
    let mantissa = f64::from_bits((bits & ((1 << 52) - 1)) | (1023 << 52));
    let high = mantissa > std::f64::consts::SQRT_2;
    let m = if high { mantissa * 0.5 } else { mantissa };
    let e = biased_exponent - if high { 1022.0 } else { 1023.0 };
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut series = 1.0 / 9.0;
    for odd in [7.0, 5.0, 3.0, 1.0] {
        series = series * s2 + 1.0 / odd;
    }
    let log = e + 2.0 * s * series / std::f64::consts::LN_2;
    if c == f64::INFINITY { c } else { log }
}

/// `out[c] = (1 / costs[c])^β = 2^(−β·log2 costs[c])` rounded to a weight where `mask[c] != 0`,
/// else 0: η^β of a window row from its costs (costs below the smallest normal count as it).
/// `costs` is overwritten with the exponents.
///
/// On x86-64 CPUs with AVX-512 or AVX2 the same loops run eight or four f64 lanes wide instead
/// of SSE2's two: the operations are the same IEEE additions, multiplications, divisions,
/// selects and integer bit moves (no fused multiply-add), so the bits are those of the portable
/// path (tested on the machine that runs the tests).
#[inline]
pub(super) fn powers_of_inverse(costs: &mut [f64], mask: &[u8], beta: f64, out: &mut [Weight]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the only requirement of a `#[target_feature]` function is that the CPU
            // has the feature, checked just above.
            return unsafe { powers_of_inverse_avx512(costs, mask, beta, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as above.
            return unsafe { powers_of_inverse_avx2(costs, mask, beta, out) };
        }
    }
    powers_of_inverse_portable(costs, mask, beta, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn powers_of_inverse_avx512(costs: &mut [f64], mask: &[u8], beta: f64, out: &mut [Weight]) {
    powers_of_inverse_portable(costs, mask, beta, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn powers_of_inverse_avx2(costs: &mut [f64], mask: &[u8], beta: f64, out: &mut [Weight]) {
    powers_of_inverse_portable(costs, mask, beta, out);
}

/// [`powers_of_inverse`] in two passes, each short enough that out-of-order execution overlaps
/// several iterations of its chain of dependent multiply-adds.
#[inline(always)]
fn powers_of_inverse_portable(costs: &mut [f64], mask: &[u8], beta: f64, out: &mut [Weight]) {
    let len = out.len();
    let (costs, mask) = (&mut costs[..len], &mask[..len]);
    for cost in costs.iter_mut() {
        *cost = -beta * log2(*cost);
    }
    for c in 0..len {
        let value = exp2(costs[c]) as Weight;
        out[c] = if mask[c] != 0 { value } else { 0.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic spread of test points (no dependence on a random-number crate's stream).
    fn points(from: f64, to: f64, count: usize) -> impl Iterator<Item = f64> {
        (0..=count).map(move |j| from + (to - from) * j as f64 / count as f64)
    }

    #[test]
    fn exp2_is_exact_at_integers() {
        for n in -1021..=1023 {
            assert_eq!(exp2(f64::from(n)), 2f64.powi(n), "2^{n}");
        }
    }

    #[test]
    fn exp2_relative_error_is_below_1e_8() {
        let mut worst = 0.0f64;
        for x in points(-140.0, 140.0, 2_000_000) {
            let exact = x.exp2();
            worst = worst.max((exp2(x) / exact - 1.0).abs());
        }
        assert!(worst < 1e-8, "max relative error {worst:e}");
    }

    #[test]
    fn exp2_saturates_to_0_and_infinity_in_single_precision() {
        assert_eq!(exp2(-5000.0) as f32, 0.0);
        assert_eq!(exp2(-200.0) as f32, 0.0);
        assert_eq!(exp2(5000.0) as f32, f32::INFINITY);
        assert_eq!(exp2(-0.0), 1.0);
    }

    #[test]
    fn log2_absolute_error_is_below_1_1e_9() {
        let mut worst = 0.0f64;
        // Costs from 1e-3 to 1e4 (grid units and km), and the binade edges.
        for e in points(-10.0, 13.3, 1_000_000) {
            let c = e.exp2();
            worst = worst.max((log2(c) - c.log2()).abs());
        }
        for c in [1.0, 2.0, 0.5, std::f64::consts::SQRT_2, 1.5, 3.0, 1e-300] {
            worst = worst.max((log2(c) - c.log2()).abs());
        }
        assert!(worst < 1.1e-9, "max absolute error {worst:e}");
        assert_eq!(log2(1.0), 0.0);
        assert_eq!(log2(8.0), 3.0);
        assert_eq!(log2(0.0), -1022.0, "taken as the smallest normal");
        assert_eq!(log2(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn eta_power_from_logs_is_within_one_f32_ulp_of_powf() {
        // Costs of the paper's scenarios lie in about [1, 60]; β up to 12 (the schedule's 2β).
        let mut worst = 0.0f64;
        for cost in points(0.05, 80.0, 4000) {
            for beta in points(0.0, 12.0, 240) {
                let mut out = [0.0];
                powers_of_inverse(&mut [cost], &[1], beta, &mut out);
                let reference = (1.0 / cost).powf(beta) as f32;
                if reference == 0.0 || reference.is_infinite() {
                    assert_eq!(out[0], reference, "cost {cost}, β {beta}");
                    continue;
                }
                let error = (f64::from(out[0]) / f64::from(reference) - 1.0).abs();
                worst = worst.max(error);
            }
        }
        assert!(
            worst <= f64::from(f32::EPSILON),
            "max relative error {worst:e}"
        );
        let mut out = [1.0, 1.0];
        powers_of_inverse(&mut [2.0, 2.0], &[0, 1], 2.0, &mut out);
        assert_eq!(out, [0.0, 0.25], "masked entries are 0, (1/2)^2 is exact");
    }

    #[test]
    fn the_wide_paths_give_the_bits_of_the_portable_one() {
        let costs: Vec<f64> = (0..1001).map(|j| 0.01 + 0.07 * j as f64).collect();
        let mask: Vec<u8> = (0..1001).map(|j| u8::from(j % 7 != 3)).collect();
        for beta in [0.0, 0.5, 1.0, 2.0, 2.29, 4.58, 11.9] {
            let bits = |v: &[Weight]| v.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
            let mut portable = vec![0.0; 1001];
            powers_of_inverse_portable(&mut costs.clone(), &mask, beta, &mut portable);
            let mut dispatched = vec![0.0; 1001];
            powers_of_inverse(&mut costs.clone(), &mask, beta, &mut dispatched);
            assert_eq!(bits(&dispatched), bits(&portable), "β {beta}");
            #[cfg(target_arch = "x86_64")]
            for (feature, present) in [
                ("avx2", std::arch::is_x86_feature_detected!("avx2")),
                ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
            ] {
                if !present {
                    continue;
                }
                let mut wide = vec![0.0; 1001];
                // SAFETY: the CPU has the feature (checked just above).
                unsafe {
                    if feature == "avx2" {
                        powers_of_inverse_avx2(&mut costs.clone(), &mask, beta, &mut wide);
                    } else {
                        powers_of_inverse_avx512(&mut costs.clone(), &mask, beta, &mut wide);
                    }
                }
                assert_eq!(bits(&wide), bits(&portable), "{feature}, β {beta}");
            }
        }
    }
}
