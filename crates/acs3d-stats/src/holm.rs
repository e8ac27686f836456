//! Holm's step-down correction of p-values for multiple comparisons.

use crate::error::{Result, StatsError};

/// Holm-adjusted p-values, in the input order, as statsmodels'
/// `multipletests(p, method="holm")[1]`: with `p₍₁₎ ≤ … ≤ p₍ₘ₎` sorted ascending,
/// `p̃₍ᵢ₎ = min(1, max_{j ≤ i} (m - j + 1)·p₍ⱼ₎)` (1-based `i, j`). The result is monotone in `p`
/// and capped at 1. An empty input gives an empty output.
pub fn holm(p: &[f64]) -> Result<Vec<f64>> {
    if let Some(&value) = p.iter().find(|v| !(0.0..=1.0).contains(*v)) {
        return Err(StatsError::InvalidProbability { name: "p", value });
    }
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0f64;
    for (j, &i) in order.iter().enumerate() {
        running = running.max((m - j) as f64 * p[i]);
        adjusted[i] = running.min(1.0);
    }
    Ok(adjusted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_is_running_max_of_m_minus_j_plus_one_times_sorted_p() {
        // Sorted 0.01, 0.02, 0.03, 0.5 → 4·0.01, max(0.04, 3·0.02), max(0.06, 2·0.03), 0.5.
        let adj = holm(&[0.03, 0.01, 0.5, 0.02]).unwrap();
        let want = [0.06, 0.04, 0.5, 0.06];
        for (a, w) in adj.iter().zip(want) {
            assert!((a - w).abs() < 1e-15, "{adj:?}");
        }
        assert_eq!(holm(&[0.6, 0.7]).unwrap(), vec![1.0, 1.0]);
        assert!(holm(&[]).unwrap().is_empty());
        assert!(holm(&[f64::NAN]).is_err());
        assert!(holm(&[1.5]).is_err());
    }
}
