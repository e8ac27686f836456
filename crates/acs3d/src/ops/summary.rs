//! `acs3d summary`: the suite table of a sweep folder (docs/suite.md), from its runs.csv alone:
//! per scenario × variant × cell, the runs with a path, the median best cost in the scenario's
//! unit, the median gap, the median turning of the best paths and the median number of dead ants,
//! as Markdown.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use crate::support::digits::{BASE_DIGITS, significant};
use crate::support::error::input;
use crate::tables::rows::{RunRow, TURNING_COLUMNS};

/// One line of the table: the runs of one scenario × variant × cell.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryLine {
    pub scenario: String,
    pub variant: String,
    pub cell: String,
    pub runs: usize,
    pub with_path: usize,
    /// Median best cost over the runs with a path, `None` without one.
    pub median_best: Option<f64>,
    /// The unit of the costs (runs.csv's `unit`: km, s, Wh, …), empty in a table without it.
    pub unit: String,
    /// Median of the relative gaps (a run without a path counts as +∞), `None` when that median
    /// is +∞ (more than half the runs found no path, or half with an even count).
    pub median_gap: Option<f64>,
    /// Median total turning (degrees) over the runs with a path; `None` without one, or without
    /// the turning columns.
    pub median_turning: Option<f64>,
    /// Median dead ants over the runs that have the value.
    pub median_dead_ants: Option<f64>,
}

/// numpy's median (the mean of the two middle values for an even count), where +∞ may occur.
fn median(mut x: Vec<f64>) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    x.sort_by(f64::total_cmp);
    let n = x.len();
    Some(if n % 2 == 1 {
        x[n / 2]
    } else {
        (x[n / 2 - 1] + x[n / 2]) / 2.0
    })
}

/// The lines of `rows`, grouped in order of first appearance (run-id order in a sweep's table).
pub fn lines(rows: &[RunRow]) -> Vec<SummaryLine> {
    let mut groups: Vec<(String, String, String, Vec<&RunRow>)> = Vec::new();
    for row in rows {
        let cell = row.cell.to_string();
        match groups
            .iter_mut()
            .find(|g| g.0 == row.scenario && g.1 == row.variant && g.2 == cell)
        {
            Some(g) => g.3.push(row),
            None => groups.push((row.scenario.clone(), row.variant.clone(), cell, vec![row])),
        }
    }
    groups
        .into_iter()
        .map(|(scenario, variant, cell, runs)| {
            let ok = |r: &RunRow| r.status == "ok";
            let gaps = runs
                .iter()
                .map(|r| match r.gap {
                    Some(g) if ok(r) => g,
                    _ => f64::INFINITY,
                })
                .collect();
            let turning = runs
                .iter()
                .filter(|r| ok(r))
                .filter_map(|r| r.turning.map(|t| t.total_deg))
                .collect();
            let dead = runs
                .iter()
                .filter_map(|r| r.dead_ants.map(|d| d as f64))
                .collect();
            let best = runs
                .iter()
                .filter(|r| ok(r))
                .filter_map(|r| r.best)
                .collect();
            SummaryLine {
                median_best: median(best),
                unit: runs.first().map(|r| r.unit.clone()).unwrap_or_default(),
                with_path: runs.iter().filter(|r| ok(r)).count(),
                runs: runs.len(),
                median_gap: median(gaps).filter(|g| g.is_finite()),
                median_turning: median(turning),
                median_dead_ants: median(dead),
                scenario,
                variant,
                cell,
            }
        })
        .collect()
}

/// The Markdown table of `lines`; the turning column only when the table had turning columns.
pub fn markdown(lines: &[SummaryLine], turning: bool) -> String {
    let mut s = String::new();
    let turning_head = if turning {
        " median turning (°) |"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "| scenario | variant | cell | runs with a path | median best | median gap |{turning_head} median dead ants |"
    );
    let turning_rule = if turning { " ---: |" } else { "" };
    let _ = writeln!(
        s,
        "| --- | --- | --- | ---: | ---: | ---: |{turning_rule} ---: |"
    );
    for l in lines {
        let best = l.median_best.map_or_else(
            || "–".to_string(),
            |b| {
                let value = significant(b, BASE_DIGITS);
                if l.unit.is_empty() {
                    value
                } else {
                    format!("{value} {}", l.unit)
                }
            },
        );
        let gap = l
            .median_gap
            .map_or_else(|| "none".to_string(), |g| format!("{:.4} %", 100.0 * g));
        let turning_cell = if turning {
            let t = l
                .median_turning
                .map_or_else(|| "–".to_string(), |t| format!("{t:.1}"));
            format!(" {t} |")
        } else {
            String::new()
        };
        let dead = l
            .median_dead_ants
            .map_or_else(|| "–".to_string(), |d| format!("{d}"));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}/{} | {best} | {gap} |{turning_cell} {dead} |",
            l.scenario, l.variant, l.cell, l.with_path, l.runs
        );
    }
    s
}

/// The summary of the sweep folder `dir` (its runs.csv), as Markdown.
pub fn summary(dir: &Path) -> Result<String> {
    let runs_csv = dir.join("runs.csv");
    if !runs_csv.is_file() {
        return Err(input(format!(
            "{}: holds no runs.csv, so it is not a sweep folder (acs3d sweep or merge writes one)",
            dir.display()
        )));
    }
    let header = crate::tables::rows::runs_header_of(&runs_csv)?;
    let turning = TURNING_COLUMNS
        .iter()
        .all(|c| header.iter().any(|h| h == c));
    let rows = crate::tables::rows::read_runs(&runs_csv)?;
    if rows.is_empty() {
        return Err(input(format!("{}: no runs", runs_csv.display())));
    }
    Ok(markdown(&lines(&rows), turning))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_with_infinite_gaps_is_numpys_and_none_past_half_the_runs() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(vec![f64::INFINITY, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![f64::INFINITY, 1.0]), Some(f64::INFINITY));
        assert_eq!(median(Vec::new()), None);
    }
}
