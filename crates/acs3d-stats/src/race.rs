//! The elimination step of a race as irace performs it: the F-race (Friedman + Conover for three
//! or more candidates, the Wilcoxon signed-rank test for two) and the t-test race.

use crate::error::{Result, StatsError, check_sample};
use crate::friedman::{check_matrix, conover_critical_difference, friedman, rank_order};
use crate::holm::holm;
use crate::mannwhitney::Alternative;
use crate::paired::{paired_t_test, wilcoxon_signed_rank};
use crate::{mean, sd};

/// What one elimination step of a race decided.
#[derive(Debug, Clone, PartialEq)]
pub struct RaceStep {
    /// For each column, whether it survives.
    pub alive: Vec<bool>,
    /// The column currently judged best.
    pub best: usize,
    /// The p-value of the test that was run (0 when the answer was obvious, see
    /// [`friedman_race_step`]).
    pub p_value: f64,
}

/// One F-race elimination step exactly as irace's `aux_friedman` does it, at `alpha = 1 -
/// conf.level`:
/// - three or more columns: the Friedman test; if `p < alpha`, keep the best column by rank sum
///   and, walking the rank order, every column whose rank sum is within Conover's critical
///   difference of the best, stopping at the first one that is not; otherwise keep all;
/// - two columns: if one is never worse on any row, the other is dropped without a test;
///   otherwise the two-sided Wilcoxon signed-rank test (exact unless there are zero differences
///   or ties) drops the one with the larger pseudo-median difference when `p < alpha`.
pub fn friedman_race_step(rows: &[Vec<f64>], alpha: f64) -> Result<RaceStep> {
    let k = check_matrix(rows, 2)?;
    if !(0.0..=1.0).contains(&alpha) {
        return Err(StatsError::InvalidProbability {
            name: "alpha",
            value: alpha,
        });
    }
    if k == 2 {
        return two_candidate_step(rows, alpha);
    }
    let test = friedman(rows)?;
    let order = rank_order(&test);
    let best = order[0];
    let mut alive = vec![true; k];
    if test.p_value < alpha {
        let critical = conover_critical_difference(&test, alpha);
        alive = vec![false; k];
        alive[best] = true;
        for &j in &order[1..] {
            if (test.rank_sums[j] - test.rank_sums[best]).abs() > critical {
                break;
            }
            alive[j] = true;
        }
    }
    Ok(RaceStep {
        alive,
        best,
        p_value: test.p_value,
    })
}

/// irace's two-candidate branch of `aux_friedman`.
fn two_candidate_step(rows: &[Vec<f64>], alpha: f64) -> Result<RaceStep> {
    let diffs: Vec<f64> = rows.iter().map(|r| r[0] - r[1]).collect();
    let first_better = if diffs.iter().all(|&d| d <= 0.0) {
        // Never worse (irace checks this first, so all-equal rows keep column 0).
        return Ok(RaceStep {
            alive: vec![true, false],
            best: 0,
            p_value: 0.0,
        });
    } else if diffs.iter().all(|&d| d >= 0.0) {
        return Ok(RaceStep {
            alive: vec![false, true],
            best: 1,
            p_value: 0.0,
        });
    } else {
        // The sign of the Hodges-Lehmann pseudo-median of the non-zero differences
        // (median of the Walsh averages), as irace decides which one is better.
        let nonzero: Vec<f64> = diffs.iter().copied().filter(|&d| d != 0.0).collect();
        let mut walsh = Vec::with_capacity(nonzero.len() * (nonzero.len() + 1) / 2);
        for i in 0..nonzero.len() {
            for j in i..nonzero.len() {
                walsh.push((nonzero[i] + nonzero[j]) / 2.0);
            }
        }
        crate::descriptive::median(&walsh)? <= 0.0
    };
    let column = |i: usize| rows.iter().map(|r| r[i]).collect::<Vec<f64>>();
    let test = wilcoxon_signed_rank(&column(0), &column(1))?;
    let best = if first_better { 0 } else { 1 };
    let mut alive = vec![true, true];
    if test.p_value < alpha {
        alive[1 - best] = false;
    }
    Ok(RaceStep {
        alive,
        best,
        p_value: test.p_value,
    })
}

/// How the p-values of a t-test race step are corrected (irace's `test = "t.none"`, `"t.holm"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Adjust {
    /// No correction.
    None,
    /// Holm's step-down correction.
    Holm,
}

/// One race elimination step as irace's `aux_ttest`: the column with the smallest mean is best;
/// every other column is compared with it by a two-sided paired t-test and dropped when its
/// (adjusted) p-value is below `alpha`. As in irace, a column with the same mean as the best is
/// kept without a test (p = 1), and a column is dropped without a test (p = 0) when either
/// variance is below `10 ε` or the best is never worse on any row.
pub fn t_race_step(rows: &[Vec<f64>], alpha: f64, adjust: Adjust) -> Result<RaceStep> {
    let first = rows
        .first()
        .ok_or(StatsError::EmptySample { name: "rows" })?;
    let k = first.len();
    let column = |j: usize| -> Result<Vec<f64>> {
        rows.iter()
            .enumerate()
            .map(|(row, r)| {
                r.get(j).copied().ok_or(StatsError::Ragged {
                    row,
                    expected: k,
                    got: r.len(),
                })
            })
            .collect()
    };
    let columns: Vec<Vec<f64>> = (0..k).map(column).collect::<Result<_>>()?;
    for c in &columns {
        check_sample("rows", c)?;
    }
    let means: Vec<f64> = columns.iter().map(|c| mean(c)).collect::<Result<_>>()?;
    let mut best = 0;
    for (j, m) in means.iter().enumerate() {
        if *m < means[best] {
            best = j;
        }
    }
    let variance = |c: &[f64]| -> f64 { sd(c).map(|s| s * s).unwrap_or(0.0) };
    let mut p = vec![0.0; k];
    for j in 0..k {
        // R's all.equal tolerance: relative difference below 1.5e-8.
        let scale = means[best].abs().max(f64::MIN_POSITIVE);
        if (means[j] - means[best]).abs() / scale < 1.5e-8 {
            p[j] = 1.0;
            continue;
        }
        let (xb, xj) = (&columns[best], &columns[j]);
        if variance(xb).min(variance(xj)) < 10.0 * f64::EPSILON {
            continue;
        }
        if xb.iter().zip(xj).all(|(b, v)| b <= v) {
            continue;
        }
        p[j] = paired_t_test(xb, xj, Alternative::TwoSided)?.p_value;
    }
    if adjust == Adjust::Holm {
        p = holm(&p)?;
    }
    let alive: Vec<bool> = p.iter().map(|&pj| pj >= alpha).collect();
    let p_value = p.iter().copied().fold(1.0, f64::min);
    Ok(RaceStep {
        alive,
        best,
        p_value,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn race_step_keeps_everything_when_friedman_is_not_significant() {
        let rows = vec![
            vec![1.0, 2.0, 3.0],
            vec![3.0, 1.0, 2.0],
            vec![2.0, 3.0, 1.0],
        ];
        let step = friedman_race_step(&rows, 0.05).unwrap();
        assert_eq!(step.alive, vec![true, true, true]);
    }

    #[test]
    fn race_step_drops_a_clearly_worse_configuration_by_conover() {
        // Column 2 is worst on all 10 rows; columns 0 and 1 alternate.
        let rows: Vec<Vec<f64>> = (0..10)
            .map(|i| {
                if i % 2 == 0 {
                    vec![1.0, 2.0, 9.0]
                } else {
                    vec![2.0, 1.0, 9.0]
                }
            })
            .collect();
        let step = friedman_race_step(&rows, 0.05).unwrap();
        assert_eq!(step.alive, vec![true, true, false]);
        assert_eq!(step.best, 0);
    }

    #[test]
    fn two_candidates_dominated_is_dropped_without_test() {
        let rows = vec![vec![1.0, 2.0], vec![1.0, 1.0], vec![0.5, 3.0]];
        let step = friedman_race_step(&rows, 0.05).unwrap();
        assert_eq!(
            (step.alive, step.best, step.p_value),
            (vec![true, false], 0, 0.0)
        );
    }

    #[test]
    fn t_race_step_keeps_the_best_and_drops_a_significantly_worse_column() {
        let rows: Vec<Vec<f64>> = (0..10)
            .map(|i| {
                let e = (i as f64 * 0.37).sin();
                vec![
                    1.0 + e,
                    1.0 + e + 0.01 * (i % 3) as f64,
                    5.0 + e + 0.1 * (i % 2) as f64,
                ]
            })
            .collect();
        let step = t_race_step(&rows, 0.05, Adjust::None).unwrap();
        assert_eq!(step.best, 0);
        assert!(step.alive[0] && !step.alive[2]);
    }
}
