//! `acs3d export DIR --format iohprofiler`: a sweep folder in IOHexperimenter's Analyzer layout,
//! which IOHanalyzer and iohinspector load (`docs/anytime.md`).
//!
//! One folder per algorithm (variant, or `variant@cell` when the variant has several cells),
//! holding per scenario (an IOH "function", numbered in order of first appearance)
//! `IOHprofiler_f<ID>_<name>.json` and `data_f<ID>_<name>/IOHprofiler_f<ID>_DIM<D>.dat`. The
//! objective `raw_y` is the gap to the exact optimum (minimised, 0 = optimal); the budget axis is
//! evaluations (ant constructions). Each run of the `.dat` starts with a header line and a row at
//! evaluation 1 (iohinspector starts a new run where `evaluations == 1`), then one row per
//! improvement and one at the last evaluation. The best-so-far is known at the end of each
//! iteration only, so the row at evaluation 1 holds [`NO_VALUE_YET`] unless the first
//! iteration is one ant long.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Deserialize;
use serde_json::json;

use super::Exporter;
use crate::support::error::input;
use crate::tables::rows::Pinned;
use crate::tables::traces::{Trace, Traces};

/// `raw_y` before any path is known: the largest finite double, so that every reader parses it
/// and it reaches no target.
pub const NO_VALUE_YET: f64 = f64::MAX;

/// The `version` field: the IOHexperimenter JSON layout written (that of IOHexperimenter 0.4.2, checked by scripts/ioh/check.py).
const IOH_VERSION: &str = "0.4.2";

/// A number as the `.dat` and JSON files write it: shortest round trip, exponent for huge values.
fn y_text(y: f64) -> String {
    if y == NO_VALUE_YET {
        format!("{y:e}")
    } else {
        format!("{y}")
    }
}

/// The `.dat` rows of one run: (evaluations, raw_y), starting at 1 and ending at the budget.
pub fn dat_rows(trace: &Trace) -> Vec<(u64, f64)> {
    let mut rows: Vec<(u64, f64)> = Vec::with_capacity(trace.steps.len() + 2);
    let first = trace
        .steps
        .first()
        .filter(|s| s.evaluations <= 1)
        .map_or(NO_VALUE_YET, |s| s.gap);
    rows.push((1, first));
    for s in trace.steps.iter().filter(|s| s.evaluations > 1) {
        rows.push((s.evaluations, s.gap));
    }
    let last = rows.last().map_or((1, NO_VALUE_YET), |r| *r);
    if trace.budget > last.0 {
        rows.push((trace.budget, last.1));
    }
    rows
}

/// The number of planes of each scenario's paths (`paths.csv`), the IOH "dimension".
#[derive(Debug, Deserialize)]
struct PathPoint {
    run_id: u64,
    position: u64,
}

impl Pinned for PathPoint {
    const HEADER: &'static str = "run_id,position";
}

fn dimensions(dir: &Path, traces: &Traces) -> Result<Vec<u64>> {
    let mut by_run = std::collections::HashMap::new();
    for (i, t) in traces.runs.iter().enumerate() {
        by_run.insert(t.run_id, i);
    }
    let mut dims = vec![0u64; traces.groups.len()];
    let paths = dir.join("paths.csv");
    if paths.is_file() {
        crate::tables::rows::read_each(&paths, |_, p: PathPoint| {
            if let Some(&i) = by_run.get(&p.run_id) {
                let g = traces.runs[i].group;
                dims[g] = dims[g].max(p.position + 1);
            }
            Ok(())
        })
        .map_err(|e| input(crate::support::error::report(&e)))?;
    }
    // A scenario without any path (or a folder without paths.csv) gets dimension 1.
    Ok(dims.into_iter().map(|d| d.max(1)).collect())
}

/// One algorithm of the export: its name, folder and the groups (one per scenario).
struct Algorithm {
    name: String,
    folder: String,
    info: String,
    groups: Vec<usize>,
}

fn algorithms(traces: &Traces) -> Vec<Algorithm> {
    let cells_of = |v: &str| {
        traces
            .groups
            .iter()
            .filter(|g| g.variant == v)
            .map(|g| g.cell.to_string())
            .collect::<std::collections::BTreeSet<_>>()
            .len()
    };
    let mut out: Vec<Algorithm> = Vec::new();
    for (gi, g) in traces.groups.iter().enumerate() {
        let name = if cells_of(&g.variant) > 1 {
            format!("{}@{}", g.variant, g.cell)
        } else {
            g.variant.clone()
        };
        match out.iter_mut().find(|a| a.name == name) {
            Some(a) => a.groups.push(gi),
            None => {
                let base = crate::output::plot::slug(&name);
                let taken = out.iter().filter(|a| a.folder.starts_with(&base)).count();
                let folder = if taken == 0 {
                    base
                } else {
                    format!("{base}-{taken}")
                };
                out.push(Algorithm {
                    name,
                    folder,
                    info: format!("acs3d {} {}", env!("CARGO_PKG_VERSION"), g.cell),
                    groups: vec![gi],
                });
            }
        }
    }
    out
}

/// A sweep folder's traces, what the IOHprofiler export is made from.
pub struct SweepTraces {
    /// The folder (its experiment.toml gives each scenario's dimension).
    pub dir: PathBuf,
    pub traces: Traces,
}

/// IOHprofiler: per algorithm and scenario a JSON file and a `.dat` file.
pub struct Iohprofiler;

impl Exporter for Iohprofiler {
    type Records = SweepTraces;

    fn files(&self, sweep: &SweepTraces) -> Result<Vec<(PathBuf, String)>> {
        files(&sweep.dir, &sweep.traces)
    }
}

/// The files of the export, as (path relative to OUT, bytes).
pub fn files(dir: &Path, traces: &Traces) -> Result<Vec<(PathBuf, String)>> {
    let dims = dimensions(dir, traces)?;
    let scenarios = traces.scenarios();
    let mut files = Vec::new();
    for alg in algorithms(traces) {
        for &gi in &alg.groups {
            let g = &traces.groups[gi];
            let fid = scenarios.iter().position(|s| *s == g.scenario).unwrap_or(0) + 1;
            let fname = crate::output::plot::slug(&g.scenario);
            let dim = dims[gi];
            let dat_rel = format!("data_f{fid}_{fname}/IOHprofiler_f{fid}_DIM{dim}.dat");
            let mut dat = String::new();
            let mut runs = Vec::new();
            for &ri in &g.runs {
                let t = &traces.runs[ri];
                let rows = dat_rows(t);
                dat.push_str("evaluations raw_y\n");
                for (e, y) in &rows {
                    let _ = writeln!(dat, "{e} {}", y_text(*y));
                }
                let best = t.steps.last();
                runs.push(json!({
                    "instance": 1,
                    "evals": t.budget,
                    "best": {
                        "evals": best.map_or(t.budget, |s| s.evaluations),
                        "y": best.map_or(NO_VALUE_YET, |s| s.gap),
                        "x": [],
                    },
                    "run_id": t.run_id,
                    "seed_index": t.seed_index,
                }));
            }
            let mut attributes = vec![
                json!({"scenario": g.scenario}),
                json!({"cell": g.cell.to_string()}),
                json!({"optimum": format!("{}", g.optimum)}),
                json!({"objective": "gap = (cost - optimum) / optimum"}),
            ];
            // The optimum's unit (a cost), where runs.csv names it.
            if !g.unit.is_empty() {
                attributes.insert(3, json!({"unit": g.unit}));
            }
            for (name, value) in &g.params {
                attributes.push(json!({ name.clone(): value }));
            }
            let doc = json!({
                "version": IOH_VERSION,
                "suite": "acs3d",
                "function_id": fid,
                "function_name": g.scenario,
                "maximization": false,
                "algorithm": {"name": alg.name, "info": alg.info},
                "attributes": ["evaluations", "raw_y"],
                "experiment_attributes": attributes,
                "scenarios": [{
                    "dimension": dim,
                    "path": dat_rel,
                    "runs": runs,
                }],
            });
            let text = serde_json::to_string_pretty(&doc).context("encoding the IOH JSON")?;
            let folder = PathBuf::from(&alg.folder);
            files.push((
                folder.join(format!("IOHprofiler_f{fid}_{fname}.json")),
                text + "\n",
            ));
            files.push((folder.join(&dat_rel), dat));
        }
    }
    Ok(files)
}

/// Whether `out` holds anything.
fn non_empty(out: &Path) -> Result<bool> {
    Ok(std::fs::read_dir(out)
        .with_context(|| format!("cannot read {}", out.display()))?
        .next()
        .is_some())
}

/// Writes the export of `dir` into `out`. Everything is read and encoded first; the files are
/// written into a temporary sibling folder that is then renamed into place, so a failure leaves
/// `out` as it was. With `force`, a non-empty `out` keeps its other files, and each algorithm
/// folder of the export replaces the folder of the same name.
pub fn export(dir: &Path, out: &Path, force: bool) -> Result<usize> {
    if out.exists() && !out.is_dir() {
        return Err(input(format!("--out {}: not a folder", out.display())));
    }
    if out.is_dir() && !force && non_empty(out)? {
        return Err(input(format!(
            "--out {}: not empty; choose an empty or new folder, or --force to replace the exported algorithm folders in it",
            out.display()
        )));
    }
    // Only the export's own folder is created: a missing parent is refused (the folders up to
    // the root were once created for a mistyped path).
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(input(format!(
            "--out {}: the folder {} does not exist; create it first (only the export's own folder is created)",
            out.display(),
            parent.display()
        )));
    }
    let sweep = SweepTraces {
        dir: dir.to_path_buf(),
        traces: crate::tables::traces::load(dir, "export")?,
    };
    let files = Iohprofiler.files(&sweep)?;
    crate::support::signals::begin_outputs();
    let temp = crate::support::fsutil::temp_name(out);
    if temp.exists() {
        std::fs::remove_dir_all(&temp)
            .with_context(|| format!("cannot remove {}", temp.display()))?;
    }
    let staged = (|| -> Result<()> {
        for (rel, text) in &files {
            let path = temp.join(rel);
            if let Some(p) = path.parent() {
                std::fs::create_dir_all(p)
                    .with_context(|| format!("cannot create {}", p.display()))?;
            }
            // Inside the staging folder, renamed as a whole below: no per-file rename or fsync
            // (192 fsyncs were most of the export's time on a sweep folder).
            std::fs::write(&path, text.as_bytes())
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        Ok(())
    })();
    if let Err(e) = staged {
        let _ = std::fs::remove_dir_all(&temp);
        return Err(e);
    }
    if out.is_dir() && !non_empty(out)? {
        std::fs::remove_dir(out).with_context(|| format!("cannot replace {}", out.display()))?;
    }
    if !out.exists() {
        std::fs::rename(&temp, out)
            .with_context(|| format!("cannot rename to {}", out.display()))?;
    } else {
        for entry in
            std::fs::read_dir(&temp).with_context(|| format!("cannot read {}", temp.display()))?
        {
            let entry = entry?;
            let target = out.join(entry.file_name());
            if target.is_dir() {
                std::fs::remove_dir_all(&target)
                    .with_context(|| format!("cannot replace {}", target.display()))?;
            }
            std::fs::rename(entry.path(), &target)
                .with_context(|| format!("cannot rename to {}", target.display()))?;
        }
        let _ = std::fs::remove_dir(&temp);
    }
    crate::support::fsutil::sync_dir(parent);
    Ok(sweep.traces.runs.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tables::traces::Step;

    fn trace(budget: u64, steps: &[(u64, f64)]) -> Trace {
        Trace {
            run_id: 0,
            seed_index: 0,
            group: 0,
            budget,
            steps: steps
                .iter()
                .map(|&(evaluations, gap)| Step { evaluations, gap })
                .collect(),
        }
    }

    #[test]
    fn a_run_starts_at_evaluation_1_and_ends_at_its_budget() {
        let rows = dat_rows(&trace(100, &[(20, 0.5), (60, 0.0)]));
        assert_eq!(
            rows,
            vec![(1, NO_VALUE_YET), (20, 0.5), (60, 0.0), (100, 0.0)]
        );
        // one ant per iteration: the first row is the first iteration's value
        let rows = dat_rows(&trace(3, &[(1, 0.5), (3, 0.25)]));
        assert_eq!(rows, vec![(1, 0.5), (3, 0.25)]);
        // no path ever
        assert_eq!(
            dat_rows(&trace(40, &[])),
            vec![(1, NO_VALUE_YET), (40, NO_VALUE_YET)]
        );
    }

    proptest::proptest! {
        /// A `.dat` run as iohinspector reads it: starts at evaluation 1, evaluations rise,
        /// raw_y never rises (it is the best-so-far), ends at the budget, and every improvement
        /// of the trace is a row.
        #[test]
        fn dat_rows_are_a_best_so_far_trajectory(
            ants in 1u64..30,
            iterations in 1u64..50,
            drops in proptest::collection::vec((0u64..50, 0.0f64..1.0), 0..12),
        ) {
            let mut steps: Vec<(u64, f64)> = Vec::new();
            let mut gap = 2.0;
            let mut its: Vec<(u64, f64)> = drops.into_iter().filter(|d| d.0 < iterations).collect();
            its.sort_by_key(|d| d.0);
            its.dedup_by_key(|d| d.0);
            for (it, factor) in its {
                gap *= factor;
                steps.push(((it + 1) * ants, gap));
            }
            steps.dedup_by(|b, a| b.1 >= a.1);
            let t = trace(ants * iterations, &steps);
            let rows = dat_rows(&t);
            proptest::prop_assert_eq!(rows[0].0, 1);
            proptest::prop_assert_eq!(rows.last().unwrap().0, ants * iterations);
            for w in rows.windows(2) {
                proptest::prop_assert!(w[0].0 < w[1].0 && w[1].1 <= w[0].1);
            }
            for s in &t.steps {
                proptest::prop_assert!(rows.contains(&(s.evaluations, s.gap)));
            }
        }
    }

    #[test]
    fn the_placeholder_is_written_with_an_exponent() {
        assert_eq!(y_text(NO_VALUE_YET), "1.7976931348623157e308");
        assert_eq!(y_text(0.25), "0.25");
        assert_eq!(
            "1.7976931348623157e308".parse::<f64>().unwrap(),
            NO_VALUE_YET
        );
    }
}
