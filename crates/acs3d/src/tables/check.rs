//! The one check of a sweep folder's tables that every analysis command (summary, compare,
//! anytime, export) runs first, through the one reader of the typed rows: what it refuses, each
//! of them refuses, in the same line (`FILE:LINE: what is wrong`), exit status 2.
//!
//! runs.csv: UTF-8, no column twice, at least one run, no run id twice, a known status, an ok
//! run with a best no lower than its optimum (when that is proven: FIFO held), finite gaps and turning that are not negative,
//! measures (`length_km`, `travel_s`, `energy_wh`) finite and not negative or empty, and a
//! `fifo` that is empty or one of its two words.
//! convergence.csv (when the folder has it): rows of listed runs only, each run's iterations
//! 0, 1, … in order and all of them, a best-so-far that never rises, never lies below the
//! optimum and ends at the run's best.
//! paths.csv (when the folder has it, [`check_paths`]): rows of listed runs only, each run's
//! nodes together, at positions 0, 1, … (its plane), finite coordinates, a path for every ok
//! run and none for a run without one, and as many nodes as the other paths of its scenario.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Context, Result};

use crate::support::error::input;
use crate::tables::rows::{FIFO_VALUES, MEASURE_NUMBERS, RunRow, TURNING_COLUMNS};

/// The statuses a run of `runs.csv` may have (docs/tables.md).
pub const STATUSES: [&str; 2] = ["ok", "no_path"];

/// Relative slack of "no lower than the optimum": a join of two half-paths sums the same edges
/// in another order than the dynamic programme and may land an ulp away from it.
const BELOW_OPTIMUM_SLACK: f64 = 1e-9;

/// Checks `DIR/runs.csv` and, if present, `DIR/convergence.csv`. A folder without runs.csv is
/// left to each command's own message (not a sweep folder, an unfinished sweep).
pub fn sweep_tables(dir: &Path) -> Result<()> {
    let runs_csv = dir.join("runs.csv");
    if std::fs::symlink_metadata(&runs_csv).is_err() {
        return Ok(());
    }
    crate::support::fsutil::check_input_file(&runs_csv)?;
    text_checks(&runs_csv)?;
    let rows = crate::tables::rows::read_runs(&runs_csv).map_err(as_input)?;
    if rows.is_empty() {
        return Err(input(format!("{}: no runs", runs_csv.display())));
    }
    let mut line_of: HashMap<u64, usize> = HashMap::with_capacity(rows.len());
    for (n, row) in rows.iter().enumerate() {
        let line = n + 2;
        let at = format!("{}:{line}", runs_csv.display());
        if let Some(first) = line_of.insert(row.run_id, line) {
            return Err(input(format!(
                "{at}: run_id {} appears twice (first on line {first})",
                row.run_id
            )));
        }
        check_run(&at, row)?;
    }
    let convergence = dir.join("convergence.csv");
    if std::fs::symlink_metadata(&convergence).is_ok() {
        crate::support::fsutil::check_input_file(&convergence)?;
        text_checks(&convergence)?;
        check_convergence(&convergence, &rows, &line_of)?;
    }
    check_paths(dir, &rows, &line_of)?;
    Ok(())
}

fn as_input(e: anyhow::Error) -> anyhow::Error {
    input(crate::support::error::report(&e))
}

/// Refuses a file that is not UTF-8 (naming the line of the first bad byte) or whose header
/// names a column twice (the reader would take one of them silently).
fn text_checks(path: &Path) -> Result<()> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        input(format!("{}:{line}: not UTF-8", path.display()))
    })?;
    let header = text.lines().next().unwrap_or("");
    let mut seen: Vec<&str> = Vec::new();
    for column in header.split(',').map(str::trim) {
        if seen.contains(&column) {
            return Err(input(format!(
                "{}:1: column {column} appears twice",
                path.display()
            )));
        }
        seen.push(column);
    }
    Ok(())
}

/// One row of runs.csv, at `at` (`FILE:LINE`).
fn check_run(at: &str, row: &RunRow) -> Result<()> {
    let id = row.run_id;
    if !STATUSES.contains(&row.status.as_str()) {
        return Err(input(format!(
            "{at}: column `status`: `{}`, expected {}",
            row.status,
            STATUSES.join(" or ")
        )));
    }
    if let Some(optimum) = row.optimum
        && !(optimum.is_finite() && optimum >= 0.0)
    {
        return Err(input(format!(
            "{at}: column `optimum`: `{optimum}` of run {id}, a finite number ≥ 0 is needed"
        )));
    }
    match (row.status.as_str(), row.best) {
        ("ok", None) => {
            return Err(input(format!("{at}: run {id} is ok but has no best")));
        }
        (_, Some(best)) if !best.is_finite() => {
            return Err(input(format!(
                "{at}: column `best`: `{best}` of run {id} is not finite"
            )));
        }
        ("no_path", Some(best)) => {
            return Err(input(format!(
                "{at}: run {id} found no path (no_path) but has best {best}"
            )));
        }
        _ => {}
    }
    if let (Some(best), Some(optimum)) = (row.best, row.optimum)
        && proven(row)
        && best < optimum * (1.0 - BELOW_OPTIMUM_SLACK)
    {
        return Err(input(format!(
            "{at}: column `best`: `{best}` of run {id} is below the optimum {optimum}"
        )));
    }
    if let Some(gap) = row.gap
        && !(gap.is_finite() && (gap >= -BELOW_OPTIMUM_SLACK || !proven(row)))
    {
        return Err(input(format!(
            "{at}: column `gap`: `{gap}` of run {id}, a finite number ≥ 0 is needed (negative only where fifo is not-guaranteed)"
        )));
    }
    if let Some(t) = &row.turning {
        for (column, value) in
            TURNING_COLUMNS
                .iter()
                .zip([t.total_deg, t.max_deg, t.turns_over_1deg as f64])
        {
            if !(value.is_finite() && value >= 0.0) {
                return Err(input(format!(
                    "{at}: column `{column}`: `{value}` of run {id}, a finite number ≥ 0 is needed"
                )));
            }
        }
    }
    check_measures(at, row)
}

/// Whether the row's optimum is a proven lower bound: not when the earliest-arrival optimum of
/// currents that change with time could not guarantee FIFO (`fifo = not-guaranteed`), where a
/// colony's path may be faster than it (docs/tables.md).
fn proven(row: &RunRow) -> bool {
    row.fifo != FIFO_VALUES[1]
}

/// The measure columns of one row of runs.csv, at `at`.
fn check_measures(at: &str, row: &RunRow) -> Result<()> {
    let id = row.run_id;
    for (column, value) in MEASURE_NUMBERS
        .iter()
        .zip([row.length_km, row.travel_s, row.energy_wh])
    {
        if let Some(value) = value
            && !(value.is_finite() && value >= 0.0)
        {
            return Err(input(format!(
                "{at}: column `{column}`: `{value}` of run {id}, a finite number ≥ 0 or an empty field is needed"
            )));
        }
    }
    if !row.fifo.is_empty() && !FIFO_VALUES.contains(&row.fifo.as_str()) {
        return Err(input(format!(
            "{at}: column `fifo`: `{}` of run {id}, expected {} or an empty field",
            row.fifo,
            FIFO_VALUES.join(" or ")
        )));
    }
    Ok(())
}

/// What convergence.csv has shown of one run so far.
#[derive(Default)]
struct Seen {
    rows: u64,
    best_so_far: Option<(f64, u64)>,
}

fn check_convergence(path: &Path, rows: &[RunRow], line_of: &HashMap<u64, usize>) -> Result<()> {
    let index: HashMap<u64, usize> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| (r.run_id, i))
        .collect();
    let mut seen: Vec<Seen> = (0..rows.len()).map(|_| Seen::default()).collect();
    let iterations = |row: &RunRow| row.param("iterations").and_then(|v| v.parse::<u64>().ok());
    crate::tables::rows::read_each(path, |line, c: crate::tables::rows::ConvergenceRow| {
        let at = format!("{}:{line}", path.display());
        let &i = index.get(&c.run_id).ok_or_else(|| {
            input(format!(
                "{at}: a row of run {}, which runs.csv does not list",
                c.run_id
            ))
        })?;
        let (row, state) = (&rows[i], &mut seen[i]);
        if let Some(n) = iterations(row)
            && c.iteration >= n
        {
            return Err(input(format!(
                "{at}: iteration {} of run {}, which has {n} iterations",
                c.iteration, c.run_id
            )));
        }
        if c.iteration != state.rows {
            return Err(input(format!(
                "{at}: iteration {} of run {} where iteration {} was due",
                c.iteration, c.run_id, state.rows
            )));
        }
        state.rows += 1;
        match (c.best_so_far.map(|n| n.0), state.best_so_far) {
            (None, Some((before, _))) => {
                return Err(input(format!(
                    "{at}: column `best_so_far`: empty in run {} after {before}",
                    c.run_id
                )));
            }
            (Some(b), _) if !b.is_finite() => {
                return Err(input(format!(
                    "{at}: column `best_so_far`: `{b}` of run {} is not finite",
                    c.run_id
                )));
            }
            (Some(b), Some((before, before_line))) if b > before => {
                return Err(input(format!(
                    "{at}: column `best_so_far`: `{b}` of run {} rises above {before} (line {before_line})",
                    c.run_id
                )));
            }
            (Some(b), _) => {
                if let Some(optimum) = row.optimum
                    && proven(row)
                    && b < optimum * (1.0 - BELOW_OPTIMUM_SLACK)
                {
                    return Err(input(format!(
                        "{at}: column `best_so_far`: `{b}` of run {} is below the optimum {optimum}",
                        c.run_id
                    )));
                }
                state.best_so_far = Some((b, line));
            }
            (None, None) => {}
        }
        Ok(())
    })
    .map_err(|e| match e.downcast_ref::<crate::support::error::InputError>() {
        Some(_) => e,
        None => as_input(e),
    })?;
    for (row, state) in rows.iter().zip(&seen) {
        let id = row.run_id;
        let runs_line = line_of.get(&id).copied().unwrap_or(0);
        // A run of a scenario without any path has no rows at all.
        if state.rows == 0 && row.status == "ok" {
            return Err(input(format!(
                "{}: no rows for run {id} (runs.csv line {runs_line})",
                path.display()
            )));
        }
        if let Some(n) = iterations(row)
            && state.rows > 0
            && state.rows < n
        {
            return Err(input(format!(
                "{}: run {id} stops at iteration {} of its {n} (runs.csv line {runs_line})",
                path.display(),
                state.rows - 1
            )));
        }
        if let (Some(best), Some((last, line))) = (row.best, state.best_so_far)
            && last.to_bits() != best.to_bits()
        {
            return Err(input(format!(
                "{}:{line}: the last best_so_far {last} of run {id} is not its best {best} (runs.csv line {runs_line})",
                path.display()
            )));
        }
    }
    Ok(())
}

/// What paths.csv has shown of one run: its nodes so far and the line of its first.
struct PathSeen {
    nodes: u64,
    first_line: u64,
}

/// Checks `DIR/paths.csv` when the folder has it (plot and export read it; see the module
/// comment for what is refused), through the same typed reader as the other tables.
pub fn check_paths(dir: &Path, rows: &[RunRow], line_of: &HashMap<u64, usize>) -> Result<()> {
    let path = dir.join("paths.csv");
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(());
    }
    crate::support::fsutil::check_input_file(&path)?;
    text_checks(&path)?;
    let index: HashMap<u64, usize> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| (r.run_id, i))
        .collect();
    let mut seen: Vec<Option<PathSeen>> = (0..rows.len()).map(|_| None).collect();
    // The run whose nodes the last row was (a run's nodes come together).
    let mut current: Option<usize> = None;
    crate::tables::rows::read_each(&path, |line, p: crate::tables::rows::PathRow| {
        let at = format!("{}:{line}", path.display());
        let &i = index.get(&p.run_id).ok_or_else(|| {
            input(format!(
                "{at}: a node of run {}, which runs.csv does not list",
                p.run_id
            ))
        })?;
        let row = &rows[i];
        if row.status != "ok" {
            return Err(input(format!(
                "{at}: a node of run {}, which found no path ({})",
                p.run_id, row.status
            )));
        }
        if current != Some(i) {
            if let Some(earlier) = &seen[i] {
                return Err(input(format!(
                    "{at}: run_id {} appears again after other runs' nodes (its path starts on line {})",
                    p.run_id, earlier.first_line
                )));
            }
            current = Some(i);
        }
        let state = seen[i].get_or_insert(PathSeen {
            nodes: 0,
            first_line: line,
        });
        if p.position != state.nodes {
            return Err(input(format!(
                "{at}: position {} of run {} where position {} was due",
                p.position, p.run_id, state.nodes
            )));
        }
        if p.plane != p.position {
            return Err(input(format!(
                "{at}: node {} of run {} on plane {}: a path has one node per plane, in order",
                p.position, p.run_id, p.plane
            )));
        }
        let coordinates = [
            ("x", p.x.0),
            ("y", p.y.0),
            ("z", p.z.0),
            ("east", p.east.0),
            ("north", p.north.0),
            ("elevation_m", p.elevation_m.0),
        ];
        if let Some((column, value)) = coordinates.iter().find(|(_, v)| !v.is_finite()) {
            return Err(input(format!(
                "{at}: column `{column}`: `{value}` of run {} is not a finite number",
                p.run_id
            )));
        }
        state.nodes += 1;
        Ok(())
    })
    .map_err(|e| match e.downcast_ref::<crate::support::error::InputError>() {
        Some(_) => e,
        None => as_input(e),
    })?;
    // Every path of a scenario has one node per plane: as many as the first one's.
    let mut nodes_of: HashMap<&str, (u64, u64)> = HashMap::new();
    for (row, state) in rows.iter().zip(&seen) {
        let id = row.run_id;
        let runs_line = line_of.get(&id).copied().unwrap_or(0);
        let Some(state) = state else {
            if row.status == "ok" {
                return Err(input(format!(
                    "{}: no nodes for run {id}, which found a path (runs.csv line {runs_line})",
                    path.display()
                )));
            }
            continue;
        };
        let &mut (nodes, first) = nodes_of
            .entry(row.scenario.as_str())
            .or_insert((state.nodes, id));
        if state.nodes != nodes {
            return Err(input(format!(
                "{}:{}: run {id} has {} nodes where run {first} of scenario {} has {nodes}: truncated or damaged",
                path.display(),
                state.first_line,
                state.nodes,
                row.scenario
            )));
        }
    }
    Ok(())
}
