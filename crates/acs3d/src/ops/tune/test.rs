//! `acs3d tune --test`: each variant's elite run on the test seeds (disjoint from every training
//! seed), and the comparison of every tuned variant with the first one listed (the baseline):
//! per scenario, median gaps, a one-sided Mann-Whitney U test (Holm-adjusted over the
//! comparisons) and Vargha-Delaney's A12, as `acs3d compare` reports them.

use std::fmt::Write as _;
use std::path::Path;

use acs3d_engine::Planner;
use acs3d_stats::{Alternative, Method, a12_smaller, holm, mann_whitney_u_with, median};
use anyhow::{Result, anyhow};

use super::spec::TuneSpec;
use super::{NO_PATH_COST, VariantOutcome, space};
use crate::input::experiment::{Cell, run_seed};
use crate::support::fsutil::write_atomic;
use crate::tables::one_run::execute;

/// A comparison is an improvement when its adjusted p is below this and A12 at least 0.71
/// (a large effect), as `acs3d compare --require-improvement`.
pub const LARGE_A12: f64 = 0.71;

/// One row of the test comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct TestRow {
    pub scenario: String,
    pub variant: String,
    pub median: f64,
    pub baseline_median: f64,
    pub p_adjusted: f64,
    pub a12: f64,
}

impl TestRow {
    /// Whether the variant beats the baseline here at `alpha`.
    pub fn improves(&self, alpha: f64) -> bool {
        self.p_adjusted < alpha && self.a12 >= LARGE_A12
    }
}

/// Runs the elites on the test seeds, writes `test.csv` and `test.md`, returns the rows.
pub fn test_elites(
    dir: &Path,
    spec: &TuneSpec,
    scenarios: &[Planner],
    outcomes: &[VariantOutcome],
    threads: usize,
) -> Result<Vec<TestRow>> {
    // gaps[v][s] = gaps of variant v's elite on scenario s over the test seeds.
    let mut gaps: Vec<Vec<Vec<f64>>> = Vec::new();
    let mut csv = String::from("variant,scenario,seed_index,seed,gap\n");
    for (name, algorithm, space_v, outcome) in outcomes {
        let best = *outcome
            .elites
            .first()
            .ok_or_else(|| anyhow!("variant {name} has no elite"))?;
        let mut params = spec.fixed.clone();
        space::apply(&mut params, space_v, &outcome.configurations[best].values);
        let cell = Cell {
            key: crate::tables::rows::CellKey::label("elite"),
            params,
            departure: None,
        };
        let jobs: Vec<(usize, u64)> = (0..scenarios.len())
            .flat_map(|s| spec.test_seeds.iter().map(move |&i| (s, i)))
            .collect();
        let results = super::parallel_map(&jobs, threads, |&(s, seed_index)| {
            let seed = run_seed(spec.master_seed, seed_index);
            let record = execute(&scenarios[s], algorithm, &cell, seed)
                .map_err(|e| anyhow!("variant {name}: {e}"))?;
            Ok(record.and_then(|r| r.gap()).unwrap_or(NO_PATH_COST))
        })?;
        let mut per_scenario = vec![Vec::new(); scenarios.len()];
        for (&(s, seed_index), gap) in jobs.iter().zip(&results) {
            per_scenario[s].push(*gap);
            let _ = writeln!(
                csv,
                "{name},{},{seed_index},{},{gap}",
                scenarios[s].scenario().name(),
                run_seed(spec.master_seed, seed_index)
            );
        }
        gaps.push(per_scenario);
    }
    let mut rows = Vec::new();
    let mut raw_p = Vec::new();
    for (v, (name, ..)) in outcomes.iter().enumerate().skip(1) {
        for (s, scenario) in scenarios.iter().enumerate() {
            let (x, y) = (&gaps[v][s], &gaps[0][s]);
            let test = mann_whitney_u_with(x, y, Alternative::Less, Method::Auto)?;
            raw_p.push(test.p);
            rows.push(TestRow {
                scenario: scenario.scenario().name().to_string(),
                variant: name.clone(),
                median: median(x)?,
                baseline_median: median(y)?,
                p_adjusted: f64::NAN,
                a12: a12_smaller(x, y)?,
            });
        }
    }
    for (row, p) in rows.iter_mut().zip(holm(&raw_p)?) {
        row.p_adjusted = p;
    }
    if outcomes.len() >= 3 {
        let names: Vec<String> = outcomes.iter().map(|o| o.0.clone()).collect();
        let scenario_names: Vec<String> = scenarios
            .iter()
            .map(|p| p.scenario().name().to_string())
            .collect();
        let pairs = super::pairs::pair_rows(&names, &scenario_names, &gaps)?;
        let text = super::pairs::markdown(&spec.name, spec.test_seeds.len(), spec.alpha, &pairs);
        write_atomic(&dir.join("pairs.md"), text.as_bytes())?;
    }
    write_atomic(&dir.join("test.csv"), csv.as_bytes())?;
    write_atomic(
        &dir.join("test.md"),
        markdown(spec, outcomes, &rows).as_bytes(),
    )?;
    Ok(rows)
}

fn markdown(spec: &TuneSpec, outcomes: &[VariantOutcome], rows: &[TestRow]) -> String {
    let baseline = &outcomes[0].0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Tuned against tuned: {}\n\nEach variant's elite after {} runs of tuning, on {} test \
         seeds per scenario (disjoint from the training seeds). Gap = (cost − optimum)/optimum. \
         One-sided Mann-Whitney U (variant < {baseline}), {}; \
         A12 = P(variant better).\n",
        spec.name,
        spec.budget,
        spec.test_seeds.len(),
        super::pairs::holm_over(rows.len())
    );
    let _ = writeln!(
        s,
        "| scenario | variant | median gap | {baseline} median gap | p (Holm) | A12 | better at {:.3} |",
        spec.alpha
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.6} | {:.6} | {:.2e} | {:.3} | {} |",
            r.scenario,
            r.variant,
            r.median,
            r.baseline_median,
            r.p_adjusted,
            r.a12,
            if r.improves(spec.alpha) { "yes" } else { "no" }
        );
    }
    s
}
