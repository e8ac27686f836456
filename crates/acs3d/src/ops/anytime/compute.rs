//! The rows of `anytime.csv` (ERT per target) and `anytime_ecdf.csv` (runtime ECDF per budget),
//! computed from traces (`docs/anytime.md`).

use acs3d_stats::ert::{Outcome, ecdf_share, ert, ert_range, log_precision_share};
use anyhow::Result;
use rayon::prelude::*;
use serde::Serialize;

use crate::tables::rows::{Num, num};
use crate::tables::traces::{Trace, Traces};

/// The scenario field of ECDF rows aggregated over every scenario of the folder.
pub const ALL_SCENARIOS: &str = "*";

/// How the statistics are computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Gap targets ε (target cost = optimum · (1 + ε)), in table order.
    pub epsilons: Vec<f64>,
    /// Simulated restarts per bootstrap range.
    pub draws: usize,
    /// The range of target k (0-based) uses the seed `seed + k`.
    pub seed: u64,
}

/// The default targets: ε = 10^0, 10^-0.2, …, 10^-4 (21 values), then ε = 0 (the optimum).
pub fn default_epsilons() -> Vec<f64> {
    let mut e: Vec<f64> = (0..=20).map(|k| 10f64.powf(-(k as f64) / 5.0)).collect();
    e.push(0.0);
    e
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            epsilons: default_epsilons(),
            draws: 1000,
            seed: 1,
        }
    }
}

/// One row of `anytime.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErtRow {
    pub scenario: String,
    pub variant: String,
    pub cell: String,
    pub epsilon: Num,
    pub target: Num,
    pub runs: u64,
    pub successes: u64,
    /// Empty when no run reached the target (ERT = ∞).
    pub ert: Option<Num>,
    pub ert_low: Option<Num>,
    pub ert_high: Option<Num>,
    /// The unit of `target` (a cost: runs.csv's `unit`, km, s, Wh, …); empty when read from a
    /// runs.csv without it.
    pub unit: String,
}

pub const ERT_HEADER: &str =
    "scenario,variant,cell,epsilon,target,runs,successes,ert,ert_low,ert_high,unit";

/// One row of `anytime_ecdf.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EcdfRow {
    pub scenario: String,
    pub variant: String,
    pub cell: String,
    pub evaluations: u64,
    pub pairs: u64,
    pub reached: u64,
    pub share: Num,
    /// IOHprofiler's continuous-target ECDF over [min ε > 0, max ε] (empty without two
    /// distinct positive targets).
    pub log_precision: Option<Num>,
}

pub const ECDF_HEADER: &str = "scenario,variant,cell,evaluations,pairs,reached,share,log_precision";

/// The budgets an ECDF is tabulated at: round(10^(j/20)) for j = 0, 1, … up to `max`, and `max`.
pub fn budget_grid(max: u64) -> Vec<u64> {
    let mut grid = Vec::new();
    for j in 0.. {
        let b = 10f64.powf(j as f64 / 20.0).round() as u64;
        if b > max {
            break;
        }
        if grid.last() != Some(&b) {
            grid.push(b);
        }
    }
    if grid.last() != Some(&max) && max > 0 {
        grid.push(max);
    }
    grid
}

/// The bounds of the continuous-target ECDF: the smallest and largest positive ε, if distinct.
pub fn precision_bounds(epsilons: &[f64]) -> Option<(f64, f64)> {
    let positive = epsilons.iter().copied().filter(|e| *e > 0.0);
    let lo = positive.clone().fold(f64::INFINITY, f64::min);
    let hi = positive.fold(f64::NEG_INFINITY, f64::max);
    (lo < hi).then_some((lo, hi))
}

/// ERT rows of one group of runs, one per target.
fn ert_rows(
    (scenario, variant, cell): (&str, &str, &str),
    (optimum, unit): (f64, &str),
    runs: &[&Trace],
    settings: &Settings,
) -> Result<Vec<ErtRow>> {
    let mut rows = Vec::with_capacity(settings.epsilons.len());
    for (k, &epsilon) in settings.epsilons.iter().enumerate() {
        let outcomes: Vec<Outcome> = runs
            .iter()
            .map(|t| Outcome {
                hit: t.first_hit(epsilon),
                budget: t.budget,
            })
            .collect();
        let e = ert(&outcomes)?;
        let range = ert_range(
            &outcomes,
            settings.draws,
            settings.seed.wrapping_add(k as u64),
            (0.1, 0.9),
        )?;
        rows.push(ErtRow {
            scenario: scenario.to_string(),
            variant: variant.to_string(),
            cell: cell.to_string(),
            epsilon: Num(epsilon),
            target: Num(optimum * (1.0 + epsilon)),
            runs: outcomes.len() as u64,
            successes: acs3d_stats::ert::successes(&outcomes) as u64,
            ert: num(e.is_finite().then_some(e)),
            ert_low: num(range.map(|r| r.0)),
            ert_high: num(range.map(|r| r.1)),
            unit: unit.to_string(),
        });
    }
    Ok(rows)
}

/// The ECDFs of a set of runs at one budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EcdfPoint {
    pub evaluations: u64,
    pub pairs: u64,
    pub reached: u64,
    pub share: f64,
    pub log_precision: Option<f64>,
}

/// The ECDF of a set of runs at each budget.
pub fn ecdf_points(runs: &[&Trace], epsilons: &[f64], budgets: &[u64]) -> Result<Vec<EcdfPoint>> {
    let mut hits: Vec<Option<u64>> = Vec::with_capacity(runs.len() * epsilons.len());
    for t in runs {
        hits.extend(epsilons.iter().map(|&e| t.first_hit(e)));
    }
    let bounds = precision_bounds(epsilons);
    let mut points = Vec::with_capacity(budgets.len());
    for &b in budgets {
        let share = ecdf_share(&hits, b)?;
        let reached = hits.iter().filter(|h| h.is_some_and(|e| e <= b)).count() as u64;
        let precision = bounds.map(|(lb, ub)| {
            runs.iter()
                .map(|t| log_precision_share(t.gap_at(b), lb, ub))
                .sum::<f64>()
                / runs.len() as f64
        });
        points.push(EcdfPoint {
            evaluations: b,
            pairs: hits.len() as u64,
            reached,
            share,
            log_precision: precision,
        });
    }
    Ok(points)
}

fn ecdf_rows(label: (&str, &str, &str), runs: &[&Trace], epsilons: &[f64]) -> Result<Vec<EcdfRow>> {
    let max = runs.iter().map(|t| t.budget).max().unwrap_or(0);
    Ok(ecdf_points(runs, epsilons, &budget_grid(max))?
        .into_iter()
        .map(|p| EcdfRow {
            scenario: label.0.to_string(),
            variant: label.1.to_string(),
            cell: label.2.to_string(),
            evaluations: p.evaluations,
            pairs: p.pairs,
            reached: p.reached,
            share: Num(p.share),
            log_precision: num(p.log_precision),
        })
        .collect())
}

/// The (variant, cell) pairs in order of first appearance, each with its runs over all scenarios.
pub fn pooled_over_scenarios(traces: &Traces) -> Vec<((String, String), Vec<&Trace>)> {
    let mut pooled: Vec<((String, String), Vec<&Trace>)> = Vec::new();
    for g in &traces.groups {
        let key = (g.variant.clone(), g.cell.to_string());
        let runs = g.runs.iter().map(|&i| &traces.runs[i]);
        match pooled.iter_mut().find(|(k, _)| *k == key) {
            Some((_, list)) => list.extend(runs),
            None => pooled.push((key, runs.collect())),
        }
    }
    pooled
}

/// Every row of both tables, in group order (then the pooled rows of the ECDF); independent of
/// the number of threads (each group is computed alone and the results keep their order).
pub fn tables(traces: &Traces, settings: &Settings) -> Result<(Vec<ErtRow>, Vec<EcdfRow>)> {
    let per_group: Vec<Result<(Vec<ErtRow>, Vec<EcdfRow>)>> = traces
        .groups
        .par_iter()
        .map(|g| {
            let runs: Vec<&Trace> = g.runs.iter().map(|&i| &traces.runs[i]).collect();
            let cell = g.cell.to_string();
            let label = (g.scenario.as_str(), g.variant.as_str(), cell.as_str());
            Ok((
                ert_rows(label, (g.optimum, &g.unit), &runs, settings)?,
                ecdf_rows(label, &runs, &settings.epsilons)?,
            ))
        })
        .collect();
    let mut erts = Vec::new();
    let mut ecdfs = Vec::new();
    for r in per_group {
        let (e, c) = r?;
        erts.extend(e);
        ecdfs.extend(c);
    }
    let pooled: Vec<Result<Vec<EcdfRow>>> = pooled_over_scenarios(traces)
        .par_iter()
        .map(|((variant, cell), runs)| {
            ecdf_rows((ALL_SCENARIOS, variant, cell), runs, &settings.epsilons)
        })
        .collect();
    for r in pooled {
        ecdfs.extend(r?);
    }
    Ok((erts, ecdfs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_targets_are_21_log_steps_and_the_optimum() {
        let e = default_epsilons();
        assert_eq!(e.len(), 22);
        assert_eq!(e[0], 1.0);
        assert!((e[20] - 1e-4).abs() < 1e-19);
        assert!((e[1] - 10f64.powf(-0.2)).abs() < 1e-16);
        assert_eq!(e[21], 0.0);
        assert_eq!(precision_bounds(&e), Some((e[20], 1.0)));
        assert_eq!(precision_bounds(&[0.5, 0.0]), None);
    }

    fn run(budget: u64, steps: &[(u64, f64)]) -> Trace {
        Trace {
            run_id: 0,
            seed_index: 0,
            group: 0,
            budget,
            steps: steps
                .iter()
                .map(|&(evaluations, gap)| crate::tables::traces::Step { evaluations, gap })
                .collect(),
        }
    }

    #[test]
    fn ert_rows_target_is_optimum_times_one_plus_epsilon_and_infinity_is_empty() {
        let a = run(100, &[(10, 0.5), (40, 0.0)]);
        let b = run(100, &[(20, 0.2)]);
        let settings = Settings {
            epsilons: vec![1.0, 0.2, 0.0],
            draws: 50,
            seed: 1,
        };
        let rows = ert_rows(("s", "v", "default"), (4.0, "km"), &[&a, &b], &settings).unwrap();
        // target = optimum · (1 + ε), in the optimum's unit
        assert!(rows.iter().all(|r| r.unit == "km"));
        assert_eq!(
            rows.iter().map(|r| r.target.0).collect::<Vec<_>>(),
            vec![8.0, 4.8, 4.0]
        );
        // ε = 1: both hit (10, 20) -> 15; ε = 0.2: a at 40, b at 20 -> 30; ε = 0: a at 40, b
        // spends its budget -> 140 / 1.
        assert_eq!(rows[0].ert, Some(Num(15.0)));
        assert_eq!(rows[1].ert, Some(Num(30.0)));
        assert_eq!(rows[2].ert, Some(Num(140.0)));
        assert_eq!(rows[2].successes, 1);
        let none = Settings {
            epsilons: vec![0.0],
            ..settings
        };
        let rows = ert_rows(("s", "v", "default"), (4.0, "km"), &[&b], &none).unwrap();
        assert_eq!(
            (rows[0].ert, rows[0].ert_low, rows[0].ert_high),
            (None, None, None)
        );
    }

    #[test]
    fn ecdf_points_count_pairs_and_average_log_precision() {
        let a = run(100, &[(10, 0.5), (40, 0.0)]);
        let b = run(100, &[(20, 0.01)]);
        let points = ecdf_points(&[&a, &b], &[1.0, 0.01, 0.0], &[5, 10, 20, 40]).unwrap();
        assert_eq!(points[0].reached, 0);
        assert_eq!(points[0].pairs, 6);
        assert_eq!(points[1].reached, 1); // a reaches ε = 1
        assert_eq!(points[2].reached, 3); // b reaches 1 and 0.01
        assert_eq!(points[3].reached, 5); // a reaches all three
        // log precision over [0.01, 1] at 20: a at 0.5 -> 1 − log(50)/2, b at 0.01 -> 1
        let want = ((1.0 - 50f64.log10() / 2.0) + 1.0) / 2.0;
        assert!((points[2].log_precision.unwrap() - want).abs() < 1e-15);
        assert_eq!(points[0].log_precision, Some(0.0));
    }

    #[test]
    fn budget_grid_is_twenty_steps_a_decade_ending_at_the_budget() {
        let g = budget_grid(120);
        assert_eq!(&g[..6], &[1, 2, 3, 4, 5, 6]);
        assert_eq!(*g.last().unwrap(), 120);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
        assert!(g.contains(&100) && g.contains(&10));
        assert_eq!(budget_grid(1), vec![1]);
        assert!(budget_grid(0).is_empty());
    }
}
