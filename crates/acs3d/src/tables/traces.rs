//! A sweep folder's runs as anytime traces: per run, the evaluations at which its gap to the
//! exact optimum improved, read from `runs.csv` and `convergence.csv` (for `anytime` and the
//! IOHprofiler export).
//!
//! The gap is the runner's `(best − optimum) / optimum`; a gap within [`OPTIMAL_TOLERANCE`] of 0
//! is 0 (the path is optimal): a join of two half-paths sums the same edges in another order
//! than the dynamic programme and lands one ulp above the optimum (`results/paper`, book-case).

use std::collections::HashMap;
use std::path::Path;

use acs3d_engine::colony::relative_gap;
use anyhow::{Context, Result, anyhow};

use crate::support::error::input;
use crate::tables::rows::{CellKey, Num};

/// Gaps at most this large count as 0 (optimal): rounding, not a worse path.
pub const OPTIMAL_TOLERANCE: f64 = 1e-12;

/// The gap of `cost` to `optimum`, snapped to 0 within [`OPTIMAL_TOLERANCE`].
pub fn gap(cost: f64, optimum: f64) -> f64 {
    let g = relative_gap(cost, optimum);
    if g <= OPTIMAL_TOLERANCE { 0.0 } else { g }
}

/// The runs of one scenario × variant × cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub scenario: String,
    pub variant: String,
    pub cell: CellKey,
    pub optimum: f64,
    /// The unit of the costs (runs.csv's `unit`), empty in a table without it.
    pub unit: String,
    /// The parameter columns of runs.csv that apply (name, value), for export attributes.
    pub params: Vec<(String, String)>,
    /// Indices into [`Traces::runs`], in run-id order.
    pub runs: Vec<usize>,
}

/// One improvement of a run's best-so-far: evaluations spent when it was known, and the gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub evaluations: u64,
    pub gap: f64,
}

/// One run: its improvements (strictly decreasing gaps) and its whole budget.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub run_id: u64,
    pub seed_index: u64,
    pub group: usize,
    pub budget: u64,
    pub steps: Vec<Step>,
}

impl Trace {
    /// Evaluations until the gap was first at most `epsilon` (`None`: never).
    pub fn first_hit(&self, epsilon: f64) -> Option<u64> {
        self.steps
            .iter()
            .find(|s| s.gap <= epsilon)
            .map(|s| s.evaluations)
    }

    /// The best gap known after `budget` evaluations (`None`: no path yet).
    pub fn gap_at(&self, budget: u64) -> Option<f64> {
        let known = self.steps.partition_point(|s| s.evaluations <= budget);
        known.checked_sub(1).map(|i| self.steps[i].gap)
    }
}

/// Every run of a folder, grouped in the order the groups first appear in `runs.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Traces {
    pub groups: Vec<Group>,
    pub runs: Vec<Trace>,
}

impl Traces {
    /// The distinct scenarios, in order of first appearance.
    pub fn scenarios(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for g in &self.groups {
            if !out.contains(&g.scenario.as_str()) {
                out.push(&g.scenario);
            }
        }
        out
    }
}

/// The columns of `convergence.csv` a trace needs (`evaluations` is absent in older tables).
#[derive(Debug)]
struct Point {
    run_id: u64,
    iteration: u64,
    best_so_far: Option<Num>,
    evaluations: Option<u64>,
}

/// Streams the [`Point`]s of `convergence.csv` with their line numbers. Columns by header name
/// (extra columns ignored), as `rows::read_each`, but on byte records with the four column
/// positions found once: a sweep's 768 000 rows are read several times faster than through serde.
fn each_point(path: &Path, mut each: impl FnMut(u64, Point) -> Result<()>) -> Result<()> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .with_context(|| format!("{}: cannot open", path.display()))?;
    let headers = reader
        .byte_headers()
        .with_context(|| format!("{}: cannot read the header", path.display()))?
        .clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim_ascii() == name.as_bytes())
    };
    let required = |name: &str| {
        column(name).ok_or_else(|| {
            anyhow!(
                "{}: line 1: missing column `{name}` in the header",
                path.display()
            )
        })
    };
    let (c_run, c_it, c_best) = (
        required("run_id")?,
        required("iteration")?,
        required("best_so_far")?,
    );
    let c_evals = column("evaluations");
    let mut rec = csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut rec)
        .with_context(|| format!("{}: malformed CSV", path.display()))?
    {
        let line = rec.position().map_or(0, |p| p.line());
        let text = |c: usize, name: &str| -> Result<&str> {
            std::str::from_utf8(rec.get(c).unwrap_or_default())
                .map(str::trim)
                .map_err(|_| {
                    anyhow!(
                        "{}: line {line}, column `{name}`: not UTF-8",
                        path.display()
                    )
                })
        };
        fn value<T: std::str::FromStr>(path: &Path, line: u64, name: &str, s: &str) -> Result<T> {
            s.parse().map_err(|_| {
                anyhow!(
                    "{}: line {line}, column `{name}`: `{s}` is not a valid value",
                    path.display()
                )
            })
        }
        let optional = |c: usize, name: &str| -> Result<Option<&str>> {
            let s = text(c, name)?;
            Ok((!s.is_empty()).then_some(s))
        };
        let point = Point {
            run_id: value(path, line, "run_id", text(c_run, "run_id")?)?,
            iteration: value(path, line, "iteration", text(c_it, "iteration")?)?,
            best_so_far: optional(c_best, "best_so_far")?
                .map(|s| value(path, line, "best_so_far", s).map(Num))
                .transpose()?,
            evaluations: match c_evals {
                Some(c) => optional(c, "evaluations")?
                    .map(|s| value(path, line, "evaluations", s))
                    .transpose()?,
                None => None,
            },
        };
        each(line, point)?;
    }
    Ok(())
}

struct Pending {
    ants: u64,
    last_iteration: Option<u64>,
    best: Option<f64>,
}

/// Reads `DIR/runs.csv` and `DIR/convergence.csv`. Every problem is bad input (exit 2): the
/// folder is not what the command needs.
pub fn load(dir: &Path, command: &str) -> Result<Traces> {
    let runs_csv = dir.join("runs.csv");
    let convergence = dir.join("convergence.csv");
    for file in [&runs_csv, &convergence] {
        if !file.is_file() {
            return Err(input(format!(
                "{}: not found; `acs3d {command}` needs the per-iteration best-so-far of a sweep folder (`acs3d sweep` writes runs.csv and convergence.csv; convergence.csv is not committed, so re-run the sweep)",
                file.display()
            )));
        }
    }
    read(&runs_csv, &convergence).map_err(|e| input(crate::support::error::report(&e)))
}

fn read(runs_csv: &Path, convergence: &Path) -> Result<Traces> {
    let mut groups: Vec<Group> = Vec::new();
    let mut group_of: HashMap<(String, String, String), usize> = HashMap::new();
    let mut runs = Vec::new();
    let mut pending = Vec::new();
    let mut index_of: HashMap<u64, usize> = HashMap::new();
    for row in crate::tables::rows::read_runs(runs_csv)? {
        let at = || format!("{}: run {}", runs_csv.display(), row.run_id);
        let optimum = row
            .optimum
            .filter(|o| o.is_finite())
            .ok_or_else(|| anyhow!("{}, column `optimum`: a finite number is needed", at()))?;
        let number = |name: &str| -> Result<u64> {
            row.param(name)
                .and_then(|v| v.parse::<u64>().ok())
                .ok_or_else(|| anyhow!("{}, column `{name}`: a whole number is needed", at()))
        };
        let (ants, iterations) = (number("ants")?, number("iterations")?);
        let key = (
            row.scenario.clone(),
            row.variant.clone(),
            row.cell.to_string(),
        );
        let group = *group_of.entry(key).or_insert_with(|| {
            let params = crate::input::registry::axis_names()
                .into_iter()
                .zip(&row.params)
                .filter(|(_, v)| !v.is_empty())
                .map(|(n, v)| (n.to_string(), v.clone()))
                .collect();
            groups.push(Group {
                scenario: row.scenario.clone(),
                variant: row.variant.clone(),
                cell: row.cell.clone(),
                optimum,
                unit: row.unit.clone(),
                params,
                runs: Vec::new(),
            });
            groups.len() - 1
        });
        if groups[group].optimum.to_bits() != optimum.to_bits() {
            return Err(anyhow!(
                "{}, column `optimum`: {optimum}, but other runs of scenario {} state {}",
                at(),
                row.scenario,
                groups[group].optimum
            ));
        }
        if index_of.insert(row.run_id, runs.len()).is_some() {
            return Err(anyhow!(
                "{}: run {} appears twice",
                runs_csv.display(),
                row.run_id
            ));
        }
        groups[group].runs.push(runs.len());
        runs.push(Trace {
            run_id: row.run_id,
            seed_index: row.seed_index,
            group,
            budget: ants.saturating_mul(iterations),
            steps: Vec::new(),
        });
        pending.push(Pending {
            ants,
            last_iteration: None,
            best: None,
        });
    }
    if runs.is_empty() {
        return Err(anyhow!("{}: no runs", runs_csv.display()));
    }
    // A run without rows (a scenario without any path) keeps ants × iterations as its budget.
    each_point(convergence, |line, p: Point| {
        let at = || format!("{}: line {line}", convergence.display());
        let &i = index_of.get(&p.run_id).ok_or_else(|| {
            anyhow!(
                "{}, column `run_id`: run {} is not in runs.csv",
                at(),
                p.run_id
            )
        })?;
        let state = &mut pending[i];
        if state.last_iteration.is_some_and(|l| p.iteration <= l) {
            return Err(anyhow!(
                "{}, column `iteration`: {} after {:?}; rows of a run must be in iteration order",
                at(),
                p.iteration,
                state.last_iteration
            ));
        }
        state.last_iteration = Some(p.iteration);
        let evaluations = match p.evaluations {
            Some(e) => e,
            // A table written before the column existed: every variant sends `ants` per iteration.
            None => (p.iteration + 1).saturating_mul(state.ants),
        };
        let trace = &mut runs[i];
        if let Some(last) = trace.steps.last()
            && evaluations < last.evaluations
        {
            return Err(anyhow!(
                "{}, column `evaluations`: {evaluations} decreases",
                at()
            ));
        }
        trace.budget = evaluations;
        if let Some(Num(b)) = p.best_so_far {
            if !b.is_finite() {
                return Err(anyhow!(
                    "{}, column `best_so_far`: {b}, a finite number is needed",
                    at()
                ));
            }
            if state.best.is_none_or(|old| b < old) {
                state.best = Some(b);
                let g = gap(b, groups[trace.group].optimum);
                if trace.steps.last().is_none_or(|s| g < s.gap) {
                    trace.steps.push(Step {
                        evaluations,
                        gap: g,
                    });
                }
            }
        }
        Ok(())
    })?;
    Ok(Traces { groups, runs })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace(steps: &[(u64, f64)]) -> Trace {
        Trace {
            run_id: 0,
            seed_index: 0,
            group: 0,
            budget: 100,
            steps: steps
                .iter()
                .map(|&(evaluations, gap)| Step { evaluations, gap })
                .collect(),
        }
    }

    #[test]
    fn first_hit_is_the_first_improvement_within_the_target() {
        let t = trace(&[(10, 0.5), (30, 0.05), (70, 0.0)]);
        assert_eq!(t.first_hit(1.0), Some(10));
        assert_eq!(t.first_hit(0.1), Some(30));
        assert_eq!(t.first_hit(0.05), Some(30));
        assert_eq!(t.first_hit(0.0), Some(70));
        assert_eq!(trace(&[(10, 0.5)]).first_hit(0.1), None);
    }

    #[test]
    fn gap_at_a_budget_is_the_last_improvement_known_by_then() {
        let t = trace(&[(10, 0.5), (30, 0.05)]);
        assert_eq!(t.gap_at(9), None);
        assert_eq!(t.gap_at(10), Some(0.5));
        assert_eq!(t.gap_at(29), Some(0.5));
        assert_eq!(t.gap_at(1000), Some(0.05));
    }

    #[test]
    fn a_gap_of_rounding_is_optimal() {
        // book-case in results/paper: the join's cost is one ulp above the optimum.
        assert_eq!(gap(98.13092353972837, 98.13092353972836), 0.0);
        assert_eq!(gap(2.0, 1.0), 1.0);
        assert!(gap(1.0 + 1e-9, 1.0) > 0.0);
    }
}
