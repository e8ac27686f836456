//! Fisher's exact test of a 2×2 table, following `scipy.stats.fisher_exact` (scipy 1.17).
//!
//! The table is `[[a, b], [c, d]]` (rows: the two samples; columns: success, failure). With the
//! margins fixed, the top-left count `X` is hypergeometric: of `N = a + b + c + d` items, of which
//! `r₁ = a + b` are in row 1 and `r₂ = c + d` in row 2, the `k = a + c` items of column 1 are
//! drawn, and
//!
//! `P(X = x) = C(r₁, x) · C(N − r₁, k − x) / C(N, k)`, for `max(0, k − r₂) ≤ x ≤ min(k, r₁)`.
//!
//! * [`Alternative::Less`]: `p = P(X ≤ a)`; [`Alternative::Greater`]: `p = P(X ≥ a)` (row 1 has
//!   the larger share in column 1: odds ratio > 1).
//! * [`Alternative::TwoSided`]: scipy's rule with `γ = 1 + 10⁻¹⁴` (scipy 1.17's `epsilon`; R's
//!   `fisher.test` uses `1 + 10⁻⁷`, which gives the same p unless two probabilities agree to
//!   within 10⁻⁷ without being equal): `p = 1` when `P(X = a)` equals
//!   the mode's probability to 10⁻¹⁴ relative; otherwise the whole tail on `a`'s side of the mode
//!   plus the terms of the other side with `P(X = x) < γ · P(X = a)` (`≤` when `a` is above the
//!   mode, as scipy's search does), capped at 1.
//! * A row or column that sums to 0 gives `p = 1` and an odds ratio of NaN, as in scipy.
//!
//! The probabilities are not formed from log-factorials: `ln 800! ≈ 4551` is held to an absolute
//! 4.5e-13 at best (half an ulp), and the pmf of a 400-vs-400 table adds and subtracts nine such
//! terms before `exp`, so its relative error would approach the 1e-12 the tests ask. Instead the
//! weights `w(x) = P(X = x) / P(X = mode)` are built outward from the mode with the exact ratio
//! `w(x + 1) / w(x) = (r₁ − x)(k − x) / ((x + 1)(r₂ − k + x + 1))`, every factor an integer, so
//! each step costs a few ulps, nothing overflows (all weights are ≤ 1) and the tails are summed
//! term by term, never as `1 −` the other tail. A symmetric distribution gets bitwise symmetric
//! weights (the mirrored steps multiply by the same factor), so tied tables are found as ties.

use crate::error::{Result, StatsError};
use crate::mannwhitney::Alternative;

/// The largest table total [`fisher_exact`] accepts: the weights take one f64 per support point
/// (at most 64 MiB here), and every product of two factors of a ratio is exact in an f64.
pub const MAX_TABLE_TOTAL: u64 = 1 << 24;

/// Relative tolerance of scipy's two-sided rule.
const TWO_SIDED_EPSILON: f64 = 1e-14;

/// Result of [`fisher_exact`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FisherExact {
    /// The p-value for `alternative`.
    pub p: f64,
    /// scipy's statistic, the sample odds ratio `a·d / (b·c)` (not the conditional MLE): `+∞`
    /// whenever `b = 0` or `c = 0`, NaN when a row or column sums to 0.
    pub odds_ratio: f64,
    /// The alternative tested.
    pub alternative: Alternative,
}

/// The hypergeometric distribution of the top-left cell, as weights relative to the mode.
#[derive(Debug, Clone)]
pub(crate) struct Hypergeometric {
    /// Smallest value of the support.
    lo: u64,
    /// The mode, `⌊(k + 1)(r₁ + 1) / (N + 2)⌋`.
    mode: u64,
    /// `w(x) = P(X = x) / P(X = mode)` for `x = lo ..= hi`.
    weights: Vec<f64>,
    /// `Σ w(x)`, so that `P(X = x) = w(x) / total`.
    total: f64,
}

impl Hypergeometric {
    /// `X` = items of row 1 among `draws` items drawn from `population` items, `row1` of them in
    /// row 1. Needs `row1 ≤ population`, `draws ≤ population`.
    pub(crate) fn new(population: u64, row1: u64, draws: u64) -> Self {
        let row2 = population - row1;
        let lo = draws.saturating_sub(row2);
        let hi = draws.min(row1);
        let mode = ((u128::from(draws) + 1) * (u128::from(row1) + 1) / (u128::from(population) + 2))
            as u64;
        let mode = mode.clamp(lo, hi);
        let len = (hi - lo + 1) as usize;
        let mut weights = vec![0.0; len];
        let m = (mode - lo) as usize;
        weights[m] = 1.0;
        // Up: w(x + 1) = w(x) · (r₁ − x)(k − x) / ((x + 1)(r₂ − k + x + 1)).
        for x in mode..hi {
            let num = (row1 - x) as f64 * (draws - x) as f64;
            let den = (x + 1) as f64 * (row2 + x + 1 - draws) as f64;
            let i = (x - lo) as usize;
            weights[i + 1] = weights[i] * (num / den);
        }
        // Down: w(x − 1) = w(x) · x (r₂ − k + x) / ((r₁ − x + 1)(k − x + 1)), the same factor
        // as the mirrored step up when the distribution is symmetric.
        for x in (lo + 1..=mode).rev() {
            let num = x as f64 * (row2 + x - draws) as f64;
            let den = (row1 - x + 1) as f64 * (draws - x + 1) as f64;
            let i = (x - lo) as usize;
            weights[i - 1] = weights[i] * (num / den);
        }
        let total = weights.iter().sum();
        Self {
            lo,
            mode,
            weights,
            total,
        }
    }

    fn weight(&self, x: u64) -> f64 {
        x.checked_sub(self.lo)
            .and_then(|i| self.weights.get(i as usize))
            .copied()
            .unwrap_or(0.0)
    }

    /// `P(X = x)` (0 outside the support).
    #[cfg(test)]
    pub(crate) fn pmf(&self, x: u64) -> f64 {
        self.weight(x) / self.total
    }

    /// `P(X ≤ x)`, summed from the lower end.
    pub(crate) fn cdf(&self, x: u64) -> f64 {
        let end = match x.checked_sub(self.lo) {
            None => 0,
            Some(i) => (i as usize + 1).min(self.weights.len()),
        };
        self.weights[..end].iter().sum::<f64>() / self.total
    }

    /// `P(X ≥ x)`, summed from the upper end.
    pub(crate) fn sf_inclusive(&self, x: u64) -> f64 {
        let start = x.saturating_sub(self.lo) as usize;
        let start = start.min(self.weights.len());
        self.weights[start..].iter().rev().sum::<f64>() / self.total
    }

    /// scipy's two-sided p-value of the observed value `a` (module docs).
    fn two_sided(&self, a: u64) -> f64 {
        let w_obs = self.weight(a);
        let w_mode = self.weight(self.mode);
        if (w_obs - w_mode).abs() / w_obs.max(w_mode) <= TWO_SIDED_EPSILON {
            return 1.0;
        }
        let limit = w_obs * (1.0 + TWO_SIDED_EPSILON);
        let m = (self.mode - self.lo) as usize;
        let i = (a - self.lo) as usize;
        let (own, other): (f64, f64) = if a < self.mode {
            let own = self.weights[..=i].iter().sum();
            let other = self.weights[m..]
                .iter()
                .rev()
                .take_while(|&&w| w < limit)
                .sum();
            (own, other)
        } else {
            let own = self.weights[i..].iter().rev().sum();
            let other = self.weights[..=m].iter().take_while(|&&w| w <= limit).sum();
            (own, other)
        };
        ((own + other) / self.total).min(1.0)
    }
}

/// Fisher's exact test of `table = [[a, b], [c, d]]`, see the module docs. `Greater` asks whether
/// row 1 has the larger share in column 1 (scipy's `alternative='greater'`).
pub fn fisher_exact(table: [[u64; 2]; 2], alternative: Alternative) -> Result<FisherExact> {
    let [[a, b], [c, d]] = table;
    let total = [a, b, c, d]
        .iter()
        .try_fold(0u64, |s, &v| s.checked_add(v))
        .filter(|&t| t <= MAX_TABLE_TOTAL)
        .ok_or(StatsError::TableTooLarge {
            max: MAX_TABLE_TOTAL,
        })?;
    let (row1, row2, col1, col2) = (a + b, c + d, a + c, b + d);
    if row1 == 0 || row2 == 0 || col1 == 0 || col2 == 0 {
        return Ok(FisherExact {
            p: 1.0,
            odds_ratio: f64::NAN,
            alternative,
        });
    }
    let odds_ratio = if b > 0 && c > 0 {
        (a as f64 * d as f64) / (c as f64 * b as f64)
    } else {
        f64::INFINITY
    };
    let h = Hypergeometric::new(total, row1, col1);
    let p = match alternative {
        Alternative::Less => h.cdf(a),
        Alternative::Greater => h.sf_inclusive(a),
        Alternative::TwoSided => h.two_sided(a),
    };
    Ok(FisherExact {
        p: p.min(1.0),
        odds_ratio,
        alternative,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `C(n, k)` in exact integers.
    fn choose(n: u64, k: u64) -> u128 {
        (0..k).fold(1u128, |acc, i| acc * u128::from(n - i) / u128::from(i + 1))
    }

    #[test]
    fn hypergeometric_pmf_is_c_r1_x_times_c_r2_k_minus_x_over_c_n_k() {
        // N = 20, r₁ = 8, k = 11: support 0 ..= 8 (k − r₂ = −1).
        let h = Hypergeometric::new(20, 8, 11);
        let mut sum = 0.0;
        for x in 0..=8 {
            let want = (choose(8, x) * choose(12, 11 - x)) as f64 / choose(20, 11) as f64;
            let got = h.pmf(x);
            assert!(
                (got - want).abs() <= 1e-15 * want,
                "x = {x}: {got} vs {want}"
            );
            sum += got;
        }
        assert!((sum - 1.0).abs() < 1e-15);
        assert_eq!(h.pmf(9), 0.0);
        // A support that starts above 0: N = 10, r₁ = 6, k = 7 → x ≥ 7 − 4 = 3.
        let h = Hypergeometric::new(10, 6, 7);
        assert_eq!(h.pmf(2), 0.0);
        let want = (choose(6, 3) * choose(4, 4)) as f64 / choose(10, 7) as f64;
        assert!((h.pmf(3) - want).abs() <= 1e-15 * want);
    }

    #[test]
    fn one_sided_p_is_the_hypergeometric_tail_of_a() {
        // [[3, 1], [1, 3]]: N = 8, r₁ = 4, k = 4; P(X ≥ 3) = (C(4,3)C(4,1) + C(4,4)C(4,0)) / C(8,4)
        // = 17/70, P(X ≤ 3) = 1 − 1/70.
        let g = fisher_exact([[3, 1], [1, 3]], Alternative::Greater).unwrap();
        assert!((g.p - 17.0 / 70.0).abs() < 1e-15, "{g:?}");
        assert_eq!(g.odds_ratio, 9.0);
        let l = fisher_exact([[3, 1], [1, 3]], Alternative::Less).unwrap();
        assert!((l.p - 69.0 / 70.0).abs() < 1e-15, "{l:?}");
        // Two-sided: the symmetric table x = 1 has the same probability, so 2 · 17/70.
        let t = fisher_exact([[3, 1], [1, 3]], Alternative::TwoSided).unwrap();
        assert!((t.p - 34.0 / 70.0).abs() < 1e-15, "{t:?}");
        // The observed value at the mode: p = 1.
        let m = fisher_exact([[2, 2], [2, 2]], Alternative::TwoSided).unwrap();
        assert_eq!(m.p, 1.0);
    }

    #[test]
    fn empty_margins_give_p_one_and_nan_odds_ratio_and_huge_tables_are_refused() {
        for table in [[[5, 0], [3, 0]], [[0, 0], [3, 4]], [[0, 0], [0, 0]]] {
            let r = fisher_exact(table, Alternative::Greater).unwrap();
            assert_eq!(r.p, 1.0);
            assert!(r.odds_ratio.is_nan());
        }
        assert_eq!(
            fisher_exact([[5, 0], [3, 2]], Alternative::Less)
                .unwrap()
                .odds_ratio,
            f64::INFINITY
        );
        assert!(matches!(
            fisher_exact([[u64::MAX, 1], [1, 1]], Alternative::Less),
            Err(StatsError::TableTooLarge { .. })
        ));
        assert!(fisher_exact([[MAX_TABLE_TOTAL, 1], [0, 0]], Alternative::Less).is_err());
    }
}
