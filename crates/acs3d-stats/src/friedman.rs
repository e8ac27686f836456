//! Friedman's rank test over blocks and Conover's post-hoc comparisons (the F-race's elimination
//! step that uses them is in [`crate::race`]).
//!
//! Data is a matrix of `n` blocks (rows: instances) by `k` treatments (columns: configurations);
//! lower values are better. Ranks within a row are 1..k with ties given their average rank.
//! Conventions follow R's `friedman.test` / scipy's `friedmanchisquare` (identical statistic)
//! and irace's `aux2_friedman` (Conover, *Practical Nonparametric Statistics*, 1999, pp. 369-371).

use crate::error::{Result, StatsError, check_sample};
use crate::special::{chi2_sf, t_quantile};

/// Ranks of `row` (1-based, ties averaged), as scipy's `rankdata` / R's `rank`.
pub fn average_ranks(row: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..row.len()).collect();
    order.sort_by(|&a, &b| row[a].total_cmp(&row[b]));
    let mut ranks = vec![0.0; row.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && row[order[end]] == row[order[start]] {
            end += 1;
        }
        // Positions start..end (0-based) share the average of ranks start+1..=end.
        let average = (start + end + 1) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = average;
        }
        start = end;
    }
    ranks
}

/// Sizes of the groups of tied values in `ranks` (groups of one included).
fn tie_sizes(ranks: &[f64]) -> Vec<usize> {
    let mut sorted = ranks.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut sizes = Vec::new();
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end] == sorted[start] {
            end += 1;
        }
        sizes.push(end - start);
        start = end;
    }
    sizes
}

/// The Friedman test of a block design.
#[derive(Debug, Clone, PartialEq)]
pub struct Friedman {
    /// Number of blocks (rows).
    pub blocks: usize,
    /// Number of treatments (columns).
    pub treatments: usize,
    /// Sum of each column's within-row ranks.
    pub rank_sums: Vec<f64>,
    /// Sum of the squares of every within-row rank (Conover's `A`).
    pub rank_squares: f64,
    /// The tie-corrected Friedman chi-squared statistic; 0 when every row is entirely tied.
    pub statistic: f64,
    /// Degrees of freedom `k - 1`.
    pub df: usize,
    /// Upper chi-squared tail of the statistic with `k - 1` degrees of freedom.
    pub p_value: f64,
}

/// Checks that `rows` is a non-empty rectangular matrix of at least `min_columns` columns
/// without NaN, and returns its number of columns.
pub(crate) fn check_matrix(rows: &[Vec<f64>], min_columns: usize) -> Result<usize> {
    let first = rows
        .first()
        .ok_or(StatsError::EmptySample { name: "rows" })?;
    let k = first.len();
    if k < min_columns {
        return Err(StatsError::TooFewValues {
            name: "row 0",
            needed: min_columns,
            got: k,
        });
    }
    for (row, values) in rows.iter().enumerate() {
        if values.len() != k {
            return Err(StatsError::Ragged {
                row,
                expected: k,
                got: values.len(),
            });
        }
        check_sample("rows", values)?;
    }
    Ok(k)
}

/// Friedman's test: `χ² = [12/(n k (k+1)) Σ_j R_j² - 3 n (k+1)] / [1 - Σ (t³ - t)/(n k (k² - 1))]`
/// with `R_j` the column rank sums and `t` the sizes of tied groups within rows (scipy's
/// `friedmanchisquare(*columns)`, R's `friedman.test(matrix)`). Needs at least two columns.
pub fn friedman(rows: &[Vec<f64>]) -> Result<Friedman> {
    let k = check_matrix(rows, 2)?;
    let n = rows.len();
    let mut rank_sums = vec![0.0; k];
    let mut rank_squares = 0.0;
    let mut tie_term = 0.0;
    for row in rows {
        let ranks = average_ranks(row);
        for (sum, r) in rank_sums.iter_mut().zip(&ranks) {
            *sum += r;
            rank_squares += r * r;
        }
        tie_term += tie_sizes(&ranks)
            .iter()
            .map(|&t| (t * t * t - t) as f64)
            .sum::<f64>();
    }
    let (nf, kf) = (n as f64, k as f64);
    let centre = nf * (kf + 1.0) / 2.0;
    let spread: f64 = rank_sums.iter().map(|r| (r - centre).powi(2)).sum();
    // R's form 12 Σ(R_j - n(k+1)/2)² / (n k (k+1) - Σ(t³-t)/(k-1)); equal to the docstring's.
    let denominator = nf * kf * (kf + 1.0) - tie_term / (kf - 1.0);
    let (statistic, p_value) = if denominator > 0.0 {
        let statistic = 12.0 * spread / denominator;
        (statistic, chi2_sf(statistic, kf - 1.0))
    } else {
        // Every row entirely tied: no evidence of any difference.
        (0.0, 1.0)
    };
    Ok(Friedman {
        blocks: n,
        treatments: k,
        rank_sums,
        rank_squares,
        statistic,
        df: k - 1,
        p_value,
    })
}

/// Conover's critical difference of rank sums at level `alpha` (two-sided):
/// `t_{1-α/2, (n-1)(k-1)} · √(2 (n A - Σ R_j²) / ((n-1)(k-1)))`, `A` the sum of squared ranks.
/// Infinite when there is only one block (no degrees of freedom).
pub fn conover_critical_difference(test: &Friedman, alpha: f64) -> f64 {
    let (n, k) = (test.blocks as f64, test.treatments as f64);
    let df = (n - 1.0) * (k - 1.0);
    if df <= 0.0 {
        return f64::INFINITY;
    }
    let sum_r2: f64 = test.rank_sums.iter().map(|r| r * r).sum();
    let variance = (2.0 * (n * test.rank_squares - sum_r2) / df).max(0.0);
    t_quantile(1.0 - alpha / 2.0, df) * variance.sqrt()
}

/// Columns ordered by rank sum, best (smallest) first; ties keep column order (R's `order`).
pub fn rank_order(test: &Friedman) -> Vec<usize> {
    let mut order: Vec<usize> = (0..test.treatments).collect();
    order.sort_by(|&a, &b| test.rank_sums[a].total_cmp(&test.rank_sums[b]));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn average_ranks_share_the_mean_rank_of_ties() {
        assert_eq!(
            average_ranks(&[3.0, 1.0, 3.0, 2.0]),
            vec![3.5, 1.0, 3.5, 2.0]
        );
        assert_eq!(average_ranks(&[5.0, 5.0, 5.0]), vec![2.0, 2.0, 2.0]);
    }

    #[test]
    fn friedman_statistic_without_ties_is_12_over_nkk1_sum_r2_minus_3nk1() {
        // n = 3 identical orderings of k = 3: R = (3, 6, 9), χ² = 12/36·126 - 36 = 6.
        let rows = vec![
            vec![1.0, 2.0, 3.0],
            vec![10.0, 20.0, 30.0],
            vec![0.1, 0.2, 0.3],
        ];
        let f = friedman(&rows).unwrap();
        assert_eq!(f.rank_sums, vec![3.0, 6.0, 9.0]);
        assert!((f.statistic - 6.0).abs() < 1e-12);
        // χ²₂ tail at 6 is e^{-3}.
        assert!((f.p_value - (-3.0f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn friedman_of_fully_tied_rows_has_p_one() {
        let rows = vec![vec![1.0, 1.0, 1.0]; 4];
        let f = friedman(&rows).unwrap();
        assert_eq!((f.statistic, f.p_value), (0.0, 1.0));
    }

    #[test]
    fn friedman_rejects_ragged_and_empty_input() {
        assert!(matches!(
            friedman(&[vec![1.0, 2.0], vec![1.0]]),
            Err(StatsError::Ragged { row: 1, .. })
        ));
        assert!(friedman(&[]).is_err());
        assert!(friedman(&[vec![1.0]]).is_err());
        assert!(friedman(&[vec![1.0, f64::NAN]]).is_err());
    }
}
