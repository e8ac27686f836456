//! Seeded percentile bootstrap of the difference of medians (or of means) of two independent
//! samples.
//!
//! Each of `resamples` replicates draws `n1` values from `x` and then `n2` values from `y`,
//! uniformly with replacement, from one `Xoshiro256PlusPlus::seed_from_u64(seed)` stream
//! (indices by Lemire's multiply-and-reject method, so they are exactly uniform), and records
//! `median(x*) - median(y*)` ([`bootstrap_median_difference`]) or `mean(x*) - mean(y*)`
//! ([`bootstrap_mean_difference`]; with 0/1 outcomes, the difference of success shares). The
//! interval is the `(1 - level)/2` and `(1 + level)/2` quantiles of
//! the replicates, linearly interpolated (numpy's default). The same inputs and seed give the same
//! interval on every platform. A replicate `∞ - ∞` (both medians infinite) counts as 0.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::descriptive::quantile_sorted;
use crate::error::{Result, StatsError, check_sample};

/// Bootstrap settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BootstrapConfig {
    /// Confidence level, strictly between 0 and 1 (default 0.95).
    pub level: f64,
    /// Number of bootstrap replicates (default 2000).
    pub resamples: usize,
    /// Seed of the generator (default 0).
    pub seed: u64,
}

impl Default for BootstrapConfig {
    fn default() -> Self {
        Self {
            level: 0.95,
            resamples: 2000,
            seed: 0,
        }
    }
}

/// A confidence interval around a point estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The statistic on the original samples, `median(x) - median(y)` (or of the means).
    pub estimate: f64,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
    /// Confidence level.
    pub level: f64,
}

/// Uniform index in `0..n` (`n ≥ 1`) by Lemire's method: the high word of `r · n`, rejecting the
/// low words below `2⁶⁴ mod n`.
pub(crate) fn uniform_below<R: Rng>(rng: &mut R, n: u64) -> u64 {
    debug_assert!(n > 0);
    let mut m = u128::from(rng.next_u64()) * u128::from(n);
    if (m as u64) < n {
        let threshold = n.wrapping_neg() % n;
        while (m as u64) < threshold {
            m = u128::from(rng.next_u64()) * u128::from(n);
        }
    }
    (m >> 64) as u64
}

/// Draws `x.len()` values of `x` with replacement into `buf` and returns `statistic(buf)`.
fn resampled<R: Rng>(
    rng: &mut R,
    x: &[f64],
    buf: &mut Vec<f64>,
    statistic: fn(&mut [f64]) -> f64,
) -> f64 {
    buf.clear();
    let n = x.len() as u64;
    buf.extend((0..x.len()).map(|_| x[uniform_below(rng, n) as usize]));
    statistic(buf)
}

fn sorted_median(buf: &mut [f64]) -> f64 {
    buf.sort_by(f64::total_cmp);
    quantile_sorted(buf, 0.5)
}

/// `Σ xᵢ / n`, summed in order (the resample is never empty).
fn plain_mean(buf: &mut [f64]) -> f64 {
    buf.iter().sum::<f64>() / buf.len() as f64
}

fn difference(a: f64, b: f64) -> f64 {
    let d = a - b;
    if d.is_nan() { 0.0 } else { d }
}

/// Percentile bootstrap interval of `median(x) - median(y)`, see the module docs.
pub fn bootstrap_median_difference(
    x: &[f64],
    y: &[f64],
    config: &BootstrapConfig,
) -> Result<Interval> {
    let estimate = |x: &[f64], y: &[f64]| Ok(difference(crate::median(x)?, crate::median(y)?));
    bootstrap_difference(x, y, config, sorted_median, estimate)
}

/// Percentile bootstrap interval of `mean(x) - mean(y)`, see the module docs.
pub fn bootstrap_mean_difference(
    x: &[f64],
    y: &[f64],
    config: &BootstrapConfig,
) -> Result<Interval> {
    let estimate = |x: &[f64], y: &[f64]| Ok(difference(crate::mean(x)?, crate::mean(y)?));
    bootstrap_difference(x, y, config, plain_mean, estimate)
}

fn bootstrap_difference(
    x: &[f64],
    y: &[f64],
    config: &BootstrapConfig,
    statistic: fn(&mut [f64]) -> f64,
    estimate: impl Fn(&[f64], &[f64]) -> Result<f64>,
) -> Result<Interval> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    if !(config.level > 0.0 && config.level < 1.0) {
        return Err(StatsError::InvalidLevel(config.level));
    }
    if config.resamples == 0 {
        return Err(StatsError::NoResamples);
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(config.seed);
    let mut buf = Vec::with_capacity(x.len().max(y.len()));
    let mut reps: Vec<f64> = (0..config.resamples)
        .map(|_| {
            let mx = resampled(&mut rng, x, &mut buf, statistic);
            let my = resampled(&mut rng, y, &mut buf, statistic);
            difference(mx, my)
        })
        .collect();
    reps.sort_by(f64::total_cmp);
    let tail = (1.0 - config.level) / 2.0;
    Ok(Interval {
        estimate: estimate(x, y)?,
        low: quantile_sorted(&reps, tail),
        high: quantile_sorted(&reps, 1.0 - tail),
        level: config.level,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lemire_index_is_high_word_of_r_times_n() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut counts = [0u32; 3];
        for _ in 0..30_000 {
            counts[uniform_below(&mut rng, 3) as usize] += 1;
        }
        assert!(
            counts.iter().all(|&c| (9_500..10_500).contains(&c)),
            "{counts:?}"
        );
        assert_eq!(uniform_below(&mut rng, 1), 0);
    }

    #[test]
    fn mean_difference_interval_of_shares_brackets_the_share_difference() {
        // 0/1 outcomes: mean = share of successes; 27/30 − 15/30 = 0.4.
        let x: Vec<f64> = (0..30).map(|i| f64::from(u8::from(i < 27))).collect();
        let y: Vec<f64> = (0..30).map(|i| f64::from(u8::from(i < 15))).collect();
        let cfg = BootstrapConfig::default();
        let a = bootstrap_mean_difference(&x, &y, &cfg).unwrap();
        assert!((a.estimate - 0.4).abs() < 1e-15, "{a:?}");
        assert!(
            a.low > 0.1 && a.low < 0.4 && a.high > 0.4 && a.high < 0.7,
            "{a:?}"
        );
        assert_eq!(a, bootstrap_mean_difference(&x, &y, &cfg).unwrap());
        // Every replicate of a constant sample has the same mean: here the interval is a point.
        let c = bootstrap_mean_difference(&[1.0; 4], &[0.0; 6], &cfg).unwrap();
        assert_eq!((c.low, c.estimate, c.high), (1.0, 1.0, 1.0));
        // Not the median: the medians of these outcomes are 1 and (0 + 1)/2, a difference of 0.5.
        let m = bootstrap_median_difference(&x, &y, &cfg).unwrap();
        assert_eq!(m.estimate, 0.5);
    }

    #[test]
    fn percentile_interval_brackets_median_difference_and_is_deterministic() {
        let x: Vec<f64> = (0..30).map(|i| 10.0 + f64::from(i) * 0.1).collect();
        let y: Vec<f64> = (0..30).map(|i| f64::from(i) * 0.1).collect();
        let cfg = BootstrapConfig::default();
        let a = bootstrap_median_difference(&x, &y, &cfg).unwrap();
        let b = bootstrap_median_difference(&x, &y, &cfg).unwrap();
        assert_eq!(a, b);
        assert!((a.estimate - 10.0).abs() < 1e-12);
        assert!(
            a.low <= 10.0 && 10.0 <= a.high && a.low > 9.0 && a.high < 11.0,
            "{a:?}"
        );
        let c = bootstrap_median_difference(&x, &y, &BootstrapConfig { seed: 1, ..cfg }).unwrap();
        assert_ne!(a, c);
        // Constant samples: every replicate is the same difference.
        let d = bootstrap_median_difference(&[2.0; 5], &[1.0; 4], &cfg).unwrap();
        assert_eq!((d.low, d.estimate, d.high), (1.0, 1.0, 1.0));
        assert!(matches!(
            bootstrap_median_difference(&x, &y, &BootstrapConfig { level: 1.0, ..cfg }),
            Err(StatsError::InvalidLevel(_))
        ));
        assert!(matches!(
            bootstrap_median_difference(
                &x,
                &y,
                &BootstrapConfig {
                    resamples: 0,
                    ..cfg
                }
            ),
            Err(StatsError::NoResamples)
        ));
    }
}
