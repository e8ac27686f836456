//! Descriptive statistics: mean, standard deviation, quantiles (numpy's linear rule), median, IQR.

use crate::error::{Result, StatsError, check_sample};

/// Arithmetic mean `Σx / n`.
pub fn mean(x: &[f64]) -> Result<f64> {
    check_sample("x", x)?;
    Ok(x.iter().sum::<f64>() / x.len() as f64)
}

/// Sample standard deviation with Bessel's correction, `sqrt(Σ(x - x̄)² / (n - 1))`
/// (numpy's `std(ddof=1)`), computed in two passes.
pub fn sd(x: &[f64]) -> Result<f64> {
    check_sample("x", x)?;
    if x.len() < 2 {
        return Err(StatsError::TooFewValues {
            name: "x",
            needed: 2,
            got: x.len(),
        });
    }
    let m = mean(x)?;
    let ss: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    Ok((ss / (x.len() - 1) as f64).sqrt())
}

/// Sorts a copy of `x` (no NaN allowed) ascending.
pub(crate) fn sorted(name: &'static str, x: &[f64]) -> Result<Vec<f64>> {
    check_sample(name, x)?;
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    Ok(s)
}

/// numpy's `_lerp`: `a + (b - a)·t` for `t < 1/2`, `b - (b - a)·(1 - t)` otherwise; exactly `a`
/// at `t = 0` or when `a == b`, `b` at `t = 1`, and the infinite end when one end is infinite.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    if a == b || t == 0.0 {
        return a;
    }
    if t == 1.0 {
        return b;
    }
    if a.is_infinite() || b.is_infinite() {
        return a + b;
    }
    let d = b - a;
    if t < 0.5 {
        a + d * t
    } else {
        b - d * (1.0 - t)
    }
}

/// Quantile of already sorted, NaN-free, non-empty data by linear interpolation
/// (numpy's default `method="linear"`): `h = (n - 1)·q`, interpolate between `s[⌊h⌋]` and `s[⌈h⌉]`.
pub(crate) fn quantile_sorted(s: &[f64], q: f64) -> f64 {
    debug_assert!(!s.is_empty());
    let h = (s.len() - 1) as f64 * q;
    let lo = h.floor();
    let i = lo as usize;
    if i + 1 >= s.len() {
        return s[s.len() - 1];
    }
    lerp(s[i], s[i + 1], h - lo)
}

/// Quantile `q ∈ [0, 1]` by linear interpolation between order statistics, numpy's default
/// `np.quantile(x, q)` / `np.percentile(x, 100 q)`: with `h = (n - 1)·q`,
/// `Q(q) = x₍⌊h⌋₎ + (h - ⌊h⌋)·(x₍⌊h⌋+1₎ - x₍⌊h⌋₎)` (0-based order statistics).
pub fn quantile(x: &[f64], q: f64) -> Result<f64> {
    if !(0.0..=1.0).contains(&q) {
        return Err(StatsError::InvalidProbability {
            name: "q",
            value: q,
        });
    }
    Ok(quantile_sorted(&sorted("x", x)?, q))
}

/// Median, the quantile at 1/2 (mean of the two middle values for even `n`).
pub fn median(x: &[f64]) -> Result<f64> {
    quantile(x, 0.5)
}

/// First quartile, median and third quartile (numpy's linear interpolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartiles {
    /// Quantile at 1/4.
    pub q1: f64,
    /// Quantile at 1/2.
    pub median: f64,
    /// Quantile at 3/4.
    pub q3: f64,
}

impl Quartiles {
    /// Interquartile range `q3 - q1`.
    pub fn iqr(&self) -> f64 {
        self.q3 - self.q1
    }
}

/// Quartiles `Q(1/4), Q(1/2), Q(3/4)` of `x`, see [`quantile`].
pub fn quartiles(x: &[f64]) -> Result<Quartiles> {
    let s = sorted("x", x)?;
    Ok(Quartiles {
        q1: quantile_sorted(&s, 0.25),
        median: quantile_sorted(&s, 0.5),
        q3: quantile_sorted(&s, 0.75),
    })
}

/// Interquartile range `Q(3/4) - Q(1/4)`.
pub fn iqr(x: &[f64]) -> Result<f64> {
    Ok(quartiles(x)?.iqr())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_is_sum_over_n() {
        assert_eq!(mean(&[1.0, 2.0, 6.0]).unwrap(), 3.0);
        assert!(matches!(mean(&[]), Err(StatsError::EmptySample { .. })));
    }

    #[test]
    fn sd_uses_n_minus_one() {
        // Σ(x - 5)² = 32 over n - 1 = 7: sqrt(32/7).
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert!((sd(&x).unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert!(matches!(sd(&[1.0]), Err(StatsError::TooFewValues { .. })));
        assert!(matches!(
            sd(&[1.0, f64::NAN]),
            Err(StatsError::NaN { index: 1, .. })
        ));
    }

    #[test]
    fn quantile_is_linear_interpolation_at_h_equals_n_minus_one_times_q() {
        // np.percentile([1, 2, 3, 4], [25, 50, 75]) = [1.75, 2.5, 3.25]
        let x = [4.0, 1.0, 3.0, 2.0];
        let q = quartiles(&x).unwrap();
        assert_eq!((q.q1, q.median, q.q3), (1.75, 2.5, 3.25));
        assert_eq!(iqr(&x).unwrap(), 1.5);
        assert_eq!(quantile(&x, 0.0).unwrap(), 1.0);
        assert_eq!(quantile(&x, 1.0).unwrap(), 4.0);
        assert!(quantile(&x, 1.5).is_err());
    }

    #[test]
    fn median_is_middle_value_or_mean_of_the_two_middle_values() {
        assert_eq!(median(&[3.0, 1.0, 2.0]).unwrap(), 2.0);
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]).unwrap(), 2.5);
        assert_eq!(
            median(&[1.0, f64::INFINITY, f64::INFINITY]).unwrap(),
            f64::INFINITY
        );
        assert_eq!(median(&[7.0]).unwrap(), 7.0);
        // An infinite neighbour does not leak into an exact order statistic.
        assert_eq!(
            median(&[1.0, 2.0, 3.0, f64::INFINITY, f64::INFINITY]).unwrap(),
            3.0
        );
        assert_eq!(median(&[1.0, f64::INFINITY]).unwrap(), f64::INFINITY);
        assert_eq!(
            quantile(&[f64::NEG_INFINITY, 1.0], 0.5).unwrap(),
            f64::NEG_INFINITY
        );
    }
}
