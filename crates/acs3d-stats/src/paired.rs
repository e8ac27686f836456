//! Paired two-sample tests: the Wilcoxon signed-rank test and Student's paired t-test (the t-test
//! elimination step of a race is in [`crate::race`]).
//!
//! Conventions follow R's `wilcox.test(x, y, paired = TRUE)` (zero differences dropped, exact
//! null distribution when fewer than 50 non-zero differences and no ties, otherwise the normal
//! approximation with continuity correction and tie-corrected variance) and R's / scipy's
//! paired t-test (`t.test(paired = TRUE)`, `scipy.stats.ttest_rel`).

use crate::error::{Result, StatsError, check_sample};
use crate::friedman::average_ranks;
use crate::mannwhitney::Alternative;
use crate::special::{t_cdf, t_sf};
use crate::{mean, normal, sd};

/// Checks that `x` and `y` are usable paired samples.
fn check_pairs(x: &[f64], y: &[f64]) -> Result<()> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    if x.len() != y.len() {
        return Err(StatsError::Ragged {
            row: 0,
            expected: x.len(),
            got: y.len(),
        });
    }
    Ok(())
}

/// A two-sided signed-rank test.
#[derive(Debug, Clone, PartialEq)]
pub struct SignedRank {
    /// `V`: the sum of the ranks of |x - y| over pairs with `x > y` (R's statistic).
    pub v: f64,
    /// Number of non-zero differences used.
    pub n: usize,
    /// Whether the exact null distribution was used.
    pub exact: bool,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// `P(V ≤ v)` under the null for `n` untied non-zero differences: the number of subsets of
/// `{1, …, n}` with sum at most `v`, over `2ⁿ` (R's `psignrank`).
fn signed_rank_cdf(v: f64, n: usize) -> f64 {
    let max_sum = n * (n + 1) / 2;
    let mut counts = vec![0.0f64; max_sum + 1];
    counts[0] = 1.0;
    for i in 1..=n {
        for s in (i..=max_sum).rev() {
            counts[s] += counts[s - i];
        }
    }
    if v < 0.0 {
        return 0.0;
    }
    let upto = (v.floor() as usize).min(max_sum);
    let total = 2f64.powi(n as i32);
    counts[..=upto].iter().sum::<f64>() / total
}

/// The two-sided Wilcoxon signed-rank test of paired samples as R's
/// `wilcox.test(x, y, paired = TRUE)` with its defaults (`exact = NULL`, `correct = TRUE`).
/// When every difference is zero the p-value is 1.
pub fn wilcoxon_signed_rank(x: &[f64], y: &[f64]) -> Result<SignedRank> {
    check_pairs(x, y)?;
    let diffs: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(a, b)| a - b)
        .filter(|&d| d != 0.0)
        .collect();
    let n = diffs.len();
    if n == 0 {
        return Ok(SignedRank {
            v: 0.0,
            n,
            exact: false,
            p_value: 1.0,
        });
    }
    let abs: Vec<f64> = diffs.iter().map(|d| d.abs()).collect();
    let ranks = average_ranks(&abs);
    let v: f64 = ranks
        .iter()
        .zip(&diffs)
        .filter(|(_, d)| **d > 0.0)
        .map(|(r, _)| r)
        .sum();
    let zeroes = n < x.len();
    let mut sorted = abs.clone();
    sorted.sort_by(f64::total_cmp);
    let ties = sorted.windows(2).any(|w| w[0] == w[1]);
    let nf = n as f64;
    let centre = nf * (nf + 1.0) / 4.0;
    if n < 50 && !zeroes && !ties {
        let p = if v > centre {
            1.0 - signed_rank_cdf(v - 1.0, n)
        } else {
            signed_rank_cdf(v, n)
        };
        return Ok(SignedRank {
            v,
            n,
            exact: true,
            p_value: (2.0 * p).min(1.0),
        });
    }
    let mut tie_term = 0.0;
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end] == sorted[start] {
            end += 1;
        }
        let t = (end - start) as f64;
        tie_term += t * t * t - t;
        start = end;
    }
    let sigma = (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie_term / 48.0).sqrt();
    let z = v - centre;
    // R's continuity correction 0.5·sign(z), with sign(0) = 0 (Rust's signum(0.0) is 1).
    let correction = if z == 0.0 { 0.0 } else { 0.5 * z.signum() };
    let z = (z - correction) / sigma;
    let p = 2.0 * normal::cdf(z).min(normal::sf(z));
    Ok(SignedRank {
        v,
        n,
        exact: false,
        p_value: p.min(1.0),
    })
}

/// A paired t-test.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedT {
    /// `t = mean(d) / (sd(d)/√n)` with `d = x - y`.
    pub t: f64,
    /// Degrees of freedom `n - 1`.
    pub df: f64,
    /// p-value for the requested alternative (`Less`: mean of `x - y` below 0).
    pub p_value: f64,
}

/// Student's paired t-test of `x - y`, scipy's `ttest_rel(x, y, alternative=…)`. Needs two pairs;
/// constant non-zero differences give `t = ±∞`, all-zero differences give NaN (as scipy).
pub fn paired_t_test(x: &[f64], y: &[f64], alternative: Alternative) -> Result<PairedT> {
    check_pairs(x, y)?;
    if x.len() < 2 {
        return Err(StatsError::TooFewValues {
            name: "x",
            needed: 2,
            got: x.len(),
        });
    }
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    let df = (d.len() - 1) as f64;
    let t = mean(&d)? / (sd(&d)? / (d.len() as f64).sqrt());
    let p_value = match alternative {
        Alternative::TwoSided => (2.0 * t_sf(t.abs(), df)).min(1.0),
        Alternative::Less => t_cdf(t, df),
        Alternative::Greater => t_sf(t, df),
    };
    Ok(PairedT { t, df, p_value })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_rank_cdf_counts_subsets_of_one_to_n() {
        // n = 3: subset sums 0,1,2,3,3,4,5,6 → P(V ≤ 3) = 5/8.
        assert_eq!(signed_rank_cdf(3.0, 3), 5.0 / 8.0);
        assert_eq!(signed_rank_cdf(6.0, 3), 1.0);
        assert_eq!(signed_rank_cdf(-1.0, 3), 0.0);
    }

    #[test]
    fn wilcoxon_all_positive_differences_has_exact_p_two_over_two_to_n() {
        let x = [2.0, 3.0, 5.0, 8.0, 13.0];
        let y = [1.0, 1.0, 1.0, 1.0, 1.0];
        let w = wilcoxon_signed_rank(&x, &y).unwrap();
        assert!(w.exact);
        assert_eq!(w.v, 15.0);
        assert!((w.p_value - 2.0 / 32.0).abs() < 1e-15);
    }

    #[test]
    fn paired_t_is_mean_difference_over_its_standard_error() {
        let x = [1.0, 2.0, 4.0];
        let y = [0.0, 0.0, 0.0];
        // mean 7/3, sd √(7/3), t = (7/3)/(√(7/3)/√3) = √7.
        let t = paired_t_test(&x, &y, Alternative::TwoSided).unwrap();
        assert!((t.t - 7f64.sqrt()).abs() < 1e-14);
        assert_eq!(t.df, 2.0);
    }
}
