//! The Mann-Whitney U test (Wilcoxon rank-sum), following `scipy.stats.mannwhitneyu`'s defaults.
//!
//! Conventions (scipy 1.17, `use_continuity=True`, `method="auto"`):
//!
//! * `U` is scipy's `U1`, the statistic of the **first** sample:
//!   `U1 = R1 - n1(n1 + 1)/2` with `R1` the sum of the first sample's mid-ranks in the pooled data;
//!   equivalently the number of pairs `(xᵢ, yⱼ)` with `xᵢ > yⱼ`, plus half the tied pairs.
//! * [`Alternative::Greater`]: the first sample tends to be larger (`p = P(U ≥ U1)`);
//!   [`Alternative::Less`]: the first sample tends to be smaller (`p = P(U ≥ U2)`, `U2 = n1·n2 - U1`);
//!   [`Alternative::TwoSided`]: `p = 2·P(U ≥ max(U1, U2))`, clipped to 1.
//! * `Auto` uses the exact null distribution when there are no ties and `min(n1, n2) ≤ 8`
//!   (scipy's `_mwu_choose_method`: asymptotic if both `n > 8` or if there are ties), otherwise the
//!   normal approximation `z = (U - n1·n2/2 - 1/2) / σ` with the tie-corrected
//!   `σ² = n1·n2/12 · ((n + 1) - Σ(t³ - t) / (n(n - 1)))` and `p = Q(z)`.
//! * The exact distribution is the coefficient list of the Gaussian binomial
//!   `[n1 + n2 choose n1]_q = Π_{i=1}^{m} (1 - q^(n+i)) / (1 - q^i)` (`m = min`, `n = max`),
//!   computed in exact 128-bit integers in `O(m · U)` operations; the tail is summed on the
//!   smaller side. The distribution is symmetric in `n1, n2`, so it does not matter which sample
//!   is larger.

use crate::error::{Result, StatsError, check_sample};
use crate::normal;

/// The alternative hypothesis, about the **first** sample relative to the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Alternative {
    /// The distributions differ (scipy `"two-sided"`).
    TwoSided,
    /// The first sample is stochastically smaller (scipy `"less"`).
    Less,
    /// The first sample is stochastically larger (scipy `"greater"`).
    Greater,
}

/// How the p-value is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// scipy's `"auto"`: exact without ties when one sample has at most 8 values, else asymptotic.
    Auto,
    /// Exact null distribution of `U` (not corrected for ties; a fractional `U` is truncated as scipy does).
    Exact,
    /// Normal approximation with tie and continuity correction.
    Asymptotic,
}

/// Result of [`mann_whitney_u`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// scipy's `U1`: the U statistic of the first sample.
    pub u: f64,
    /// The p-value for `alternative`.
    pub p: f64,
    /// The alternative tested.
    pub alternative: Alternative,
    /// The method actually used (never `Auto`).
    pub method: Method,
}

/// Mid-rank summary of the pooled sample.
struct Ranked {
    /// `U1 = R1 - n1(n1+1)/2`.
    u1: f64,
    /// `Σ (t³ - t)` over tie groups.
    tie_term: f64,
    /// Whether any value occurs more than once.
    ties: bool,
}

fn rank(x: &[f64], y: &[f64]) -> Ranked {
    let mut pooled: Vec<(f64, bool)> = x
        .iter()
        .map(|&v| (v, true))
        .chain(y.iter().map(|&v| (v, false)))
        .collect();
    // No NaN here; partial_cmp makes -0.0 and 0.0 tie, as in scipy.
    pooled.sort_by(|a, b| a.0.partial_cmp(&b.0).expect("NaN was rejected"));
    let mut r1 = 0.0;
    let mut tie_term = 0.0;
    let mut ties = false;
    let mut i = 0;
    while i < pooled.len() {
        let mut j = i + 1;
        while j < pooled.len() && pooled[j].0 == pooled[i].0 {
            j += 1;
        }
        // Ranks i+1 ..= j share the mid-rank (i + 1 + j) / 2.
        let mid = (i + 1 + j) as f64 / 2.0;
        let t = (j - i) as f64;
        if j - i > 1 {
            ties = true;
            tie_term += t * t * t - t;
        }
        r1 += mid * pooled[i..j].iter().filter(|p| p.1).count() as f64;
        i = j;
    }
    let n1 = x.len() as f64;
    Ranked {
        u1: r1 - n1 * (n1 + 1.0) / 2.0,
        tie_term,
        ties,
    }
}

/// scipy's `U1` statistic: `R1 - n1(n1+1)/2`, mid-ranks for ties.
pub fn u_statistic(x: &[f64], y: &[f64]) -> Result<f64> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    Ok(rank(x, y).u1)
}

/// Mann-Whitney U test of `x` against `y` with scipy's defaults (`method="auto"`).
pub fn mann_whitney_u(x: &[f64], y: &[f64], alternative: Alternative) -> Result<MannWhitney> {
    mann_whitney_u_with(x, y, alternative, Method::Auto)
}

/// Mann-Whitney U test of `x` against `y` with an explicit [`Method`] (continuity correction on).
pub fn mann_whitney_u_with(
    x: &[f64],
    y: &[f64],
    alternative: Alternative,
    method: Method,
) -> Result<MannWhitney> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    let (n1, n2) = (x.len(), y.len());
    let ranked = rank(x, y);
    let u1 = ranked.u1;
    let u2 = (n1 as f64) * (n2 as f64) - u1;
    let (u, factor) = match alternative {
        Alternative::Greater => (u1, 1.0),
        Alternative::Less => (u2, 1.0),
        Alternative::TwoSided => (u1.max(u2), 2.0),
    };
    let method = match method {
        Method::Auto if (n1 > 8 && n2 > 8) || ranked.ties => Method::Asymptotic,
        Method::Auto => Method::Exact,
        m => m,
    };
    let p = match method {
        Method::Exact => exact_sf(u.trunc() as u64, n1, n2)?,
        _ => normal::sf(asymptotic_z(u, n1, n2, ranked.tie_term)),
    };
    Ok(MannWhitney {
        u: u1,
        p: (p * factor).clamp(0.0, 1.0),
        alternative,
        method,
    })
}

/// `z = (U - n1·n2/2 - 1/2) / sqrt(n1·n2/12 · ((n + 1) - Σ(t³ - t)/(n(n - 1))))`.
fn asymptotic_z(u: f64, n1: usize, n2: usize, tie_term: f64) -> f64 {
    let (a, b) = (n1 as f64, n2 as f64);
    let n = a + b;
    let var = a * b / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
    let s = var.max(0.0).sqrt();
    (u - a * b / 2.0 - 0.5) / s
}

/// Number type for the Gaussian-binomial recurrence.
trait Count: Copy + std::ops::AddAssign + std::ops::SubAssign {
    const ZERO: Self;
    const ONE: Self;
}
impl Count for i128 {
    const ZERO: Self = 0;
    const ONE: Self = 1;
}
impl Count for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
}

/// Coefficients `0..=max_u` of `[m + n choose m]_q = Π_{i=1}^{m} (1 - q^(n+i))/(1 - q^i)`:
/// entry `u` counts the arrangements with `U = u`. Each step multiplies by `1 - q^(n+i)` (from the
/// top down) and divides by `1 - q^i` (a running sum with stride `i`); the partial products are
/// `[n + i choose i]_q`, so every intermediate value lies within `±C(m + n, m)`.
fn u_counts<T: Count>(m: usize, n: usize, max_u: usize) -> Vec<T> {
    let mut c = vec![T::ZERO; max_u + 1];
    c[0] = T::ONE;
    for i in 1..=m {
        let shift = n + i;
        if shift <= max_u {
            for k in (shift..=max_u).rev() {
                let v = c[k - shift];
                c[k] -= v;
            }
        }
        for k in i..=max_u {
            let v = c[k - i];
            c[k] += v;
        }
    }
    c
}

/// `C(m + n, m)` if it fits in an `i128`.
fn binomial_i128(m: usize, n: usize) -> Option<i128> {
    let mut c: i128 = 1;
    for i in 1..=m as i128 {
        let top = i128::try_from(n).ok()?.checked_add(i)?;
        // c · top / i is exact at every step: it is C(n + i, i).
        let g = gcd(c, i);
        c = (c / g).checked_mul(top / (i / g))?;
    }
    Some(c)
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// `P(U ≥ u)` under the null for sample sizes `n1, n2` (no ties).
pub(crate) fn exact_sf(u: u64, n1: usize, n2: usize) -> Result<f64> {
    let (m, n) = (n1.min(n2), n1.max(n2));
    let mn = (m as u64) * (n as u64);
    if u == 0 {
        return Ok(1.0);
    }
    if u > mn {
        return Ok(0.0);
    }
    // P(U ≥ u) = P(U ≤ mn - u) by symmetry; sum whichever tail is shorter.
    let lower = mn - u; // P(U ≤ lower)
    let upper_complement = u - 1; // P(U ≥ u) = 1 - P(U ≤ u - 1)
    let use_lower = lower <= upper_complement;
    let max_u = usize::try_from(lower.min(upper_complement))
        .map_err(|_| StatsError::ExactTooLarge { n1, n2 })?;
    if let Some(total) = binomial_i128(m, n) {
        let counts: Vec<i128> = u_counts(m, n, max_u);
        let cum: i128 = counts.iter().sum();
        let numerator = if use_lower { cum } else { total - cum };
        return Ok(numerator as f64 / total as f64);
    }
    // Too large for exact integers: the same recurrence in floating point, if C(m+n, m) fits.
    let ln_total = ln_binomial(m, n);
    if ln_total > 700.0 {
        return Err(StatsError::ExactTooLarge { n1, n2 });
    }
    let total = ln_total.exp();
    let counts: Vec<f64> = u_counts(m, n, max_u);
    let cum: f64 = counts.iter().sum();
    let p = if use_lower {
        cum / total
    } else {
        1.0 - cum / total
    };
    Ok(p.clamp(0.0, 1.0))
}

fn ln_binomial(m: usize, n: usize) -> f64 {
    (1..=m).map(|i| ((n + i) as f64 / i as f64).ln()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn u1_is_rank_sum_minus_n1_n1_plus_1_over_2() {
        // Pooled ranks of x = {1, 4, 6}: 1, 4, 5 → R1 = 10, U1 = 10 - 6 = 4.
        assert_eq!(
            u_statistic(&[1.0, 4.0, 6.0], &[2.0, 3.0, 7.0]).unwrap(),
            4.0
        );
        // Ties count 1/2: x = {1, 2}, y = {2, 3}: pairs x > y: 0, ties: 1 → U1 = 0.5.
        assert_eq!(u_statistic(&[1.0, 2.0], &[2.0, 3.0]).unwrap(), 0.5);
        assert!(matches!(
            u_statistic(&[], &[1.0]),
            Err(StatsError::EmptySample { name: "x" })
        ));
        assert!(matches!(
            u_statistic(&[1.0], &[f64::NAN]),
            Err(StatsError::NaN {
                name: "y",
                index: 0
            })
        ));
    }

    #[test]
    fn exact_distribution_is_gaussian_binomial_over_binomial() {
        // m = 2, n = 2: [4 choose 2]_q = 1 + q + 2q² + q³ + q⁴, total 6.
        let c: Vec<i128> = u_counts(2, 2, 4);
        assert_eq!(c, vec![1, 1, 2, 1, 1]);
        assert_eq!(exact_sf(4, 2, 2).unwrap(), 1.0 / 6.0);
        assert_eq!(exact_sf(2, 2, 2).unwrap(), 4.0 / 6.0);
        // Fully separated 3 vs 5, both orders: P(U ≥ 15) = 1/C(8, 3) = 1/56.
        assert_eq!(exact_sf(15, 3, 5).unwrap(), 1.0 / 56.0);
        assert_eq!(exact_sf(15, 5, 3).unwrap(), 1.0 / 56.0);
        assert_eq!(binomial_i128(8, 50), Some(1_916_797_311));
    }

    #[test]
    fn exact_p_matches_scipy_for_small_samples() {
        // scipy.stats.mannwhitneyu([1, 2, 3], [4, 5, 6, 7], alternative=...) (exact).
        let x = [1.0, 2.0, 3.0];
        let y = [4.0, 5.0, 6.0, 7.0];
        let less = mann_whitney_u(&x, &y, Alternative::Less).unwrap();
        assert_eq!(less.u, 0.0);
        assert_eq!(less.method, Method::Exact);
        assert!((less.p - 1.0 / 35.0).abs() < 1e-16);
        let two = mann_whitney_u(&x, &y, Alternative::TwoSided).unwrap();
        assert!((two.p - 2.0 / 35.0).abs() < 1e-16);
        let greater = mann_whitney_u(&x, &y, Alternative::Greater).unwrap();
        assert_eq!(greater.p, 1.0);
    }

    #[test]
    fn asymptotic_z_uses_tie_and_continuity_correction() {
        // All values tied: σ = 0, z = -1/2 / 0 = -∞, p = 1 (as scipy).
        let r = mann_whitney_u(&[1.0; 10], &[1.0; 10], Alternative::TwoSided).unwrap();
        assert_eq!(r.method, Method::Asymptotic);
        assert_eq!((r.u, r.p), (50.0, 1.0));
        // n1 = n2 = 10, U = 100, no ties: z = (100 - 50 - 0.5) / sqrt(100·21/12).
        let z = asymptotic_z(100.0, 10, 10, 0.0);
        assert!((z - 49.5 / 175f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn huge_exact_request_falls_back_or_errors() {
        assert!(exact_sf(1, 600, 600).is_err());
        let p = exact_sf(1, 70, 70).unwrap();
        assert!((p - 1.0).abs() < 1e-12);
    }
}
