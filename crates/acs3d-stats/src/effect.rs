//! The Vargha-Delaney A12 effect size (probability of superiority, ties counting one half).
//!
//! Direction: [`a12`]`(x, y)` is the probability that a value drawn from `x` is **larger** than one
//! drawn from `y`, `P(X > Y) + P(X = Y)/2 = U1/(n1·n2)`. When smaller is better (costs, iterations
//! to a target), use [`a12_smaller`]`(variant, baseline)`, the probability that the variant is
//! **smaller** (better) than the baseline, `P(X < Y) + P(X = Y)/2 = a12(y, x) = 1 - a12(x, y)`.
//! 0.5 means no effect; Vargha & Delaney's thresholds are 0.56 (small), 0.64 (medium) and 0.71
//! (large), for the distance from 0.5 in either direction.

use crate::error::{Result, check_sample};
use crate::mannwhitney::u_statistic;

/// `A12(x, y) = P(X > Y) + P(X = Y)/2 = U1/(n1·n2)`: probability that `x` is larger than `y`.
pub fn a12(x: &[f64], y: &[f64]) -> Result<f64> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    Ok(u_statistic(x, y)? / (x.len() as f64 * y.len() as f64))
}

/// `P(X < Y) + P(X = Y)/2 = A12(y, x)`: probability that `x` is **smaller** than `y`;
/// with costs, the probability that `x` is better than `y`.
pub fn a12_smaller(x: &[f64], y: &[f64]) -> Result<f64> {
    check_sample("x", x)?;
    check_sample("y", y)?;
    a12(y, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a12_is_p_greater_plus_half_p_tie() {
        // Pairs (x, y): (1,1) tie, (1,2) less, (3,1) greater, (3,2) greater → (2 + 0.5)/4.
        assert_eq!(a12(&[1.0, 3.0], &[1.0, 2.0]).unwrap(), 0.625);
        assert_eq!(a12_smaller(&[1.0, 3.0], &[1.0, 2.0]).unwrap(), 0.375);
        assert_eq!(a12(&[5.0, 6.0], &[1.0, 2.0, 3.0]).unwrap(), 1.0);
        assert_eq!(a12_smaller(&[5.0, 6.0], &[1.0, 2.0, 3.0]).unwrap(), 0.0);
        assert!(a12(&[], &[1.0]).is_err());
    }
}
