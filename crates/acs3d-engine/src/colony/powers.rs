//! Portable log2 and exp2 in plain arithmetic, so that η^β of the goal heuristic can be taken
//! over a whole window row at once: LLVM vectorises these loops (no libm call, no table
//! lookup), and the results are the same bits on every IEEE machine, unlike libm's `powf`.
//!
//! Steady β, in f64 (tests in `powers_tests.rs`): |exp2(x) / 2^x − 1| < 1e-8 and
//! |log2(c) − log2 c| < 1.1e-9 (absolute), so that for β ≤ 12 the f32 weight
//! exp2(−β·log2 cost) is within 2^-23 ≈ 1.2e-7 (one f32 unit in the last place) of `powf`'s.
//!
//! β on the schedule, in f32 for twice the lanes: exponents e = log2(cost / smallest cost of the
//! window) ≥ 0 once per source, then scale·exp2f(−β·e) per β, scale = 2^(−β·log2 smallest
//! cost) in f64. |exp2f(y) / 2^y − 1| < 2.5e-7; the error of the f32 exponent grows with its
//! size, so η^β is within 3e-7·(1 + β·e) (relative) of `powf`'s: 3e-7 for the window's
//! largest η^β, 1.2e-6 for one 2^-3 as large (tested here and on three scenarios).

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

/// 1.5 · 2^23: adding it to |y| < 2^22 rounds y to an integer held in the low mantissa bits.
const ROUNDER_F32: f32 = 12_582_912.0;

/// Degree of the Taylor polynomial of 2^f in single precision on |f| ≤ 1/2: the terms left out
/// sum to less than 1.03·(ln 2 / 2)^7 / 7! ≈ 1.2e-7, relative to 2^f ≥ 0.707: below 1.8e-7.
const EXP2F_DEGREE: usize = 6;

/// (ln 2)^k / k!, k = 0 … EXP2F_DEGREE, rounded to f32.
const EXP2F_COEFFICIENTS: [f32; EXP2F_DEGREE + 1] = {
    let mut c = [1.0; EXP2F_DEGREE + 1];
    let mut exact = 1.0f64;
    let mut k = 1;
    while k <= EXP2F_DEGREE {
        exact = exact * std::f64::consts::LN_2 / k as f64;
        c[k] = exact as f32;
        k += 1;
    }
    c
};

/// 2^y in single precision for y ≤ 0 (the only exponents −β·e formed here), exact at
/// integers, 0 below −125 (where 2^y would need a subnormal result; the error is then below
/// 2^-125 absolute).
#[inline(always)]
pub(super) fn exp2f(y: f32) -> f32 {
    let underflow = y < -125.0;
    let y = y.max(-125.0);
    let shifted = y + ROUNDER_F32;
    let n = shifted - ROUNDER_F32;
    let f = y - n;
    let mut p = EXP2F_COEFFICIENTS[EXP2F_DEGREE];
    for k in (0..EXP2F_DEGREE).rev() {
        p = p * f + EXP2F_COEFFICIENTS[k];
    }
    let n_bits = shifted.to_bits().wrapping_sub(ROUNDER_F32.to_bits());
    let value = f32::from_bits(p.to_bits().wrapping_add(n_bits << 23));
    if underflow { 0.0 } else { value }
}

/// The goal heuristic's η^β while β follows the schedule (3.4), from what does not depend on
/// β: with r = log2 of the smallest cost of an allowed candidate (`mask[c] != 0`; r = 0 when
/// none is), returned in f64, `out[c]` = log2(costs[c] / 2^r) in single precision, clamped to
/// [0, 128] (0 for a cost of 0, 128 for an infinite one), so that η^β = 2^(−β·r) ·
/// 2^(−β·out[c]) ([`powers_of_exponents`]) with a small, non-negative exponent per candidate.
#[inline]
pub(super) fn exponents_of_costs(costs: &[f64], mask: &[u8], out: &mut [Weight]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has the feature, checked just above.
            return unsafe { exponents_of_costs_avx512(costs, mask, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as above.
            return unsafe { exponents_of_costs_avx2(costs, mask, out) };
        }
    }
    exponents_of_costs_portable(costs, mask, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn exponents_of_costs_avx512(costs: &[f64], mask: &[u8], out: &mut [Weight]) -> f64 {
    exponents_of_costs_portable(costs, mask, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn exponents_of_costs_avx2(costs: &[f64], mask: &[u8], out: &mut [Weight]) -> f64 {
    exponents_of_costs_portable(costs, mask, out)
}

#[inline(always)]
fn exponents_of_costs_portable(costs: &[f64], mask: &[u8], out: &mut [Weight]) -> f64 {
    let len = out.len();
    let (costs, mask) = (&costs[..len], &mask[..len]);
    let mut smallest = f64::INFINITY;
    for c in 0..len {
        let candidate = if mask[c] != 0 {
            costs[c]
        } else {
            f64::INFINITY
        };
        smallest = if candidate < smallest {
            candidate
        } else {
            smallest
        };
    }
    let smallest = if smallest.is_finite() {
        smallest.max(f64::MIN_POSITIVE)
    } else {
        1.0
    };
    let inverse = 1.0 / smallest;
    for c in 0..len {
        let ratio = (costs[c] * inverse).clamp(f64::MIN_POSITIVE, f64::from(f32::MAX));
        out[c] = log2_of_ratio(ratio).max(0.0);
    }
    log2(smallest)
}

/// log2 x for normal finite x in single precision, as [`log2`] with the series cut after s⁷/7
/// (|s| ≤ 3 − 2√2: the terms left out sum to less than 1.04·2·s⁹/9 ≈ 3.0e-8 in ln m): x is
/// split into 2^e·m in double precision and s = t / (t + 2) taken from t = m − 1 (exact there)
/// in single precision, so that rounding x to f32 adds no error of 2^-24/ln 2 to every value;
/// what is left grows with the value, as its own f32 rounding does.
#[inline(always)]
fn log2_of_ratio(x: f64) -> f32 {
    let bits = x.to_bits();
    let biased_exponent =
        f64::from_bits(TWO_TO_52_BITS | (bits >> 52)) - f64::from_bits(TWO_TO_52_BITS);
    let mantissa = f64::from_bits((bits & ((1 << 52) - 1)) | (1023 << 52));
    let high = mantissa > std::f64::consts::SQRT_2;
    let m = if high { mantissa * 0.5 } else { mantissa };
    let e = (biased_exponent - if high { 1022.0 } else { 1023.0 }) as f32;
    let t = (m - 1.0) as f32;
    let s = t / (t + 2.0);
    let s2 = s * s;
    let mut series = 1.0 / 7.0;
    for odd in [5.0, 3.0, 1.0] {
        series = series * s2 + 1.0 / odd;
    }
    e + s * series * (2.0 / std::f32::consts::LN_2)
}

/// Bound on the relative error of η^β formed from a row of exponents, per unit of 1 + x, where
/// x = β·exponent is log2 of the row's largest η^β over this one's (tested, here and on three
/// scenarios): the f32 exponent and product carry a rounding relative to their size.
#[cfg(test)]
pub(super) const EXPONENT_ROW_ERROR: f64 = 3e-7;

/// `out[c] = scale · 2^(−β·exponents[c])` where `mask[c] != 0`, else 0: η^β of a row of
/// exponents ([`exponents_of_costs`]) for one β.
#[inline]
pub(super) fn powers_of_exponents(
    exponents: &[Weight],
    mask: &[u8],
    beta_scale: (Weight, Weight),
    out: &mut [Weight],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has the feature, checked just above.
            return unsafe { powers_of_exponents_avx512(exponents, mask, beta_scale, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as above.
            return unsafe { powers_of_exponents_avx2(exponents, mask, beta_scale, out) };
        }
    }
    powers_of_exponents_portable(exponents, mask, beta_scale, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn powers_of_exponents_avx512(
    exponents: &[Weight],
    mask: &[u8],
    beta_scale: (Weight, Weight),
    out: &mut [Weight],
) {
    powers_of_exponents_portable(exponents, mask, beta_scale, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn powers_of_exponents_avx2(
    exponents: &[Weight],
    mask: &[u8],
    beta_scale: (Weight, Weight),
    out: &mut [Weight],
) {
    powers_of_exponents_portable(exponents, mask, beta_scale, out);
}

#[inline(always)]
fn powers_of_exponents_portable(
    exponents: &[Weight],
    mask: &[u8],
    (beta, scale): (Weight, Weight),
    out: &mut [Weight],
) {
    let len = out.len();
    let (exponents, mask) = (&exponents[..len], &mask[..len]);
    for c in 0..len {
        let power = scale * exp2f(-beta * exponents[c]);
        out[c] = if mask[c] != 0 { power } else { 0.0 };
    }
}

#[cfg(test)]
#[path = "powers_tests.rs"]
mod tests;
