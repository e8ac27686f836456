//! Builds the final tables from journal entries, in run-id order, streaming: only the rows of one
//! run and the best-so-far values of one run group (scenario × variant × cell) are held at a time.

use std::io::Write;
use std::path::Path;

use acs3d_engine::colony::relative_gap;
use anyhow::{Context, Result, anyhow};

use crate::fsutil::{AtomicFile, sync_dir};
use crate::tables::{
    CONVERGENCE_BEST, CONVERGENCE_HEADER, PATHS_HEADER, RunRows, SUMMARY_HEADER, TIMINGS_HEADER,
    num, runs_column, runs_header,
};

/// The final table files of a sweep folder.
pub const TABLES: [&str; 5] = [
    "runs.csv",
    "convergence.csv",
    "convergence_summary.csv",
    "paths.csv",
    "timings.csv",
];

/// Best-so-far values of one run group, per iteration, with each run's optimum.
#[derive(Default)]
struct Group {
    key: Option<(String, String, String)>,
    /// `values[it]`: (best_so_far, optimum) of every run that has one at iteration `it`.
    values: Vec<Vec<(f64, f64)>>,
}

fn stats_fields(x: &[f64]) -> [String; 7] {
    if x.is_empty() {
        return Default::default();
    }
    let mean = acs3d_stats::mean(x).map(num).unwrap_or_default();
    let sd = acs3d_stats::sd(x).map(num).unwrap_or_default();
    let (q1, median, q3) = acs3d_stats::quartiles(x)
        .map(|q| (num(q.q1), num(q.median), num(q.q3)))
        .unwrap_or_default();
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    [mean, sd, median, q1, q3, num(min), num(max)]
}

impl Group {
    fn flush(&mut self, out: &mut impl Write) -> Result<()> {
        let Some((scenario, variant, cell)) = self.key.take() else {
            return Ok(());
        };
        for (it, vals) in self.values.iter().enumerate() {
            let best: Vec<f64> = vals.iter().map(|v| v.0).collect();
            let gap: Vec<f64> = vals.iter().map(|&(b, o)| relative_gap(b, o)).collect();
            writeln!(
                out,
                "{scenario},{variant},{cell},{it},{},{},{}",
                vals.len(),
                stats_fields(&best).join(","),
                stats_fields(&gap).join(",")
            )?;
        }
        self.values.clear();
        Ok(())
    }

    fn add(&mut self, rows: &RunRows, out: &mut impl Write) -> Result<()> {
        let fields: Vec<&str> = rows.runs.split(',').collect();
        let field = |i: usize| {
            fields
                .get(i)
                .copied()
                .ok_or_else(|| anyhow!("short runs row '{}'", rows.runs))
        };
        let column = |name: &str| runs_column(name).ok_or_else(|| anyhow!("no {name} column"));
        let key = (
            field(column("scenario")?)?.to_string(),
            field(column("variant")?)?.to_string(),
            field(column("cell")?)?.to_string(),
        );
        if self.key.as_ref() != Some(&key) {
            self.flush(out)?;
            self.key = Some(key);
        }
        let optimum: Option<f64> = field(column("optimum")?)?.parse().ok();
        if self.values.len() < rows.convergence.len() {
            self.values.resize_with(rows.convergence.len(), Vec::new);
        }
        for (it, line) in rows.convergence.iter().enumerate() {
            let best = line
                .split(',')
                .nth(CONVERGENCE_BEST)
                .and_then(|s| s.parse::<f64>().ok());
            if let (Some(b), Some(o)) = (best, optimum) {
                self.values[it].push((b, o));
            }
        }
        Ok(())
    }
}

/// Writes the five tables into `out` from the entries of `ids`, each file atomically.
pub fn assemble(
    out: &Path,
    ids: impl Iterator<Item = usize>,
    mut entry: impl FnMut(usize) -> Result<RunRows>,
) -> Result<usize> {
    let mut files = Vec::new();
    for name in TABLES {
        files.push(AtomicFile::create(&out.join(name))?);
    }
    let [runs, convergence, summary, paths, timings] = &mut files[..] else {
        unreachable!("five tables");
    };
    writeln!(runs, "{}", runs_header())?;
    writeln!(convergence, "{CONVERGENCE_HEADER}")?;
    writeln!(summary, "{SUMMARY_HEADER}")?;
    writeln!(paths, "{PATHS_HEADER}")?;
    writeln!(timings, "{TIMINGS_HEADER}")?;
    let mut group = Group::default();
    let mut count = 0;
    for id in ids {
        let rows = entry(id)?;
        writeln!(runs, "{}", rows.runs)?;
        for line in &rows.convergence {
            writeln!(convergence, "{line}")?;
        }
        for line in &rows.paths {
            writeln!(paths, "{line}")?;
        }
        writeln!(timings, "{}", rows.timing)?;
        group.add(&rows, summary)?;
        count += 1;
    }
    group.flush(summary)?;
    // runs.csv last: its presence marks a complete folder (docs/cluster.md).
    for file in files.into_iter().rev() {
        file.commit().context("cannot write the final tables")?;
    }
    sync_dir(out);
    Ok(count)
}
