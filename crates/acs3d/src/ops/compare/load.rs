//! Reading a sweep folder's `runs.csv` and `convergence.csv` into the per-run values compare uses.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Result, anyhow, bail};

use super::HIT_TOLERANCE;
use crate::support::error::input;
use crate::tables::rows::{ConvergenceRow, Num};

/// One run as compare sees it: its identity, parameters and the raw values of every metric.
#[derive(Debug, Clone)]
pub(super) struct Run {
    pub(super) run_id: u64,
    pub(super) scenario: String,
    pub(super) variant: String,
    pub(super) cell: String,
    pub(super) params: Vec<String>,
    pub(super) iterations: f64,
    pub(super) best: Option<f64>,
    /// `status` is `ok` (else `no_path`).
    pub(super) found_path: bool,
    pub(super) optimum: f64,
    pub(super) hit1: Option<f64>,
    pub(super) max_iteration: Option<f64>,
    pub(super) gap_sum: f64,
    pub(super) gap_max: Option<f64>,
    pub(super) missing: u64,
    /// The best path's turning (runs.csv's turning columns), `None` without a path.
    pub(super) turning: Option<acs3d_engine::Turning>,
    /// The unit of `best` and `optimum` (runs.csv's `unit`; empty in a table without it).
    pub(super) unit: String,
}

/// The runs of `runs.csv`; with `need_status` (the metric `success`), a `status` other than `ok`
/// and `no_path` is refused.
pub(super) fn read_runs(path: &Path, need_status: bool) -> Result<Vec<Run>> {
    let mut runs = Vec::new();
    for row in crate::tables::rows::read_runs(path)? {
        let at = || format!("{}: run {}", path.display(), row.run_id);
        if need_status && row.status != "ok" && row.status != "no_path" {
            return Err(input(format!(
                "{}, column `status`: `{}`, expected ok or no_path",
                at(),
                row.status
            )));
        }
        let iterations = row
            .param("iterations")
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| anyhow!("{}, column `iterations`: a number is needed", at()))?;
        let optimum = row
            .optimum
            .ok_or_else(|| anyhow!("{}, column `optimum`: empty, a number is needed", at()))?;
        // Gaps divide by the optimum and medians rank the costs: a non-finite value (a damaged
        // or overwritten table) would print `inf (NaN)` medians instead of failing.
        if !(optimum.is_finite() && optimum > 0.0) {
            return Err(input(format!(
                "{}, column `optimum`: {optimum}, a finite positive number is needed",
                at()
            )));
        }
        if !iterations.is_finite() {
            return Err(input(format!(
                "{}, column `iterations`: {iterations}, a finite number is needed",
                at()
            )));
        }
        if let Some(best) = row.best.filter(|b| !b.is_finite())
            && row.status != "no_path"
        {
            return Err(input(format!(
                "{}, column `best`: {best}, a finite number is needed (a run without a path has status no_path)",
                at()
            )));
        }
        runs.push(Run {
            run_id: row.run_id,
            found_path: row.status == "ok",
            best: if row.status == "no_path" {
                None
            } else {
                row.best
            },
            scenario: row.scenario,
            variant: row.variant,
            cell: row.cell.to_string(),
            params: row.params,
            turning: if row.status == "ok" {
                row.turning
            } else {
                None
            },
            unit: row.unit,
            iterations,
            optimum,
            hit1: None,
            max_iteration: None,
            gap_sum: 0.0,
            gap_max: None,
            missing: 0,
        });
    }
    if runs.is_empty() {
        bail!("{}: no runs", path.display());
    }
    Ok(runs)
}

pub(super) fn read_convergence(path: &Path, runs: &mut [Run]) -> Result<()> {
    let by_id: HashMap<u64, usize> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| (r.run_id, i))
        .collect();
    crate::tables::rows::read_each(path, |line, row: ConvergenceRow| {
        let Some(&i) = by_id.get(&row.run_id) else {
            bail!(
                "{}: line {line}, column `run_id`: run {} is not in runs.csv",
                path.display(),
                row.run_id
            );
        };
        if let Some(Num(b)) = row.best_so_far
            && !b.is_finite()
        {
            return Err(input(format!(
                "{}: line {line}, column `best_so_far`: {b}, a finite number is needed",
                path.display()
            )));
        }
        let it = row.iteration as f64;
        let run = &mut runs[i];
        run.max_iteration = Some(run.max_iteration.map_or(it, |m: f64| m.max(it)));
        match row.best_so_far {
            None => run.missing += 1,
            Some(Num(b)) => {
                let gap = (b - run.optimum) / run.optimum;
                run.gap_sum += gap;
                run.gap_max = Some(run.gap_max.map_or(gap, |m: f64| m.max(gap)));
                if b <= (1.0 + HIT_TOLERANCE) * run.optimum {
                    run.hit1 = Some(run.hit1.map_or(it, |h: f64| h.min(it)));
                }
            }
        }
        Ok(())
    })
}
