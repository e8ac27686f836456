//! `acs3d export DIR --format gpx|kml|qgc-plan|qgc-wpl|moos`: the best path of every scenario ×
//! variant × cell of a sweep folder as a route file each, named `SCENARIO--VARIANT--CELL--runID`
//! with the format's extension, and `index.csv` listing them.
//!
//! The best run of a cell is the one with the lowest cost, the lowest run id among equals. Its
//! path is read from `paths.csv` and checked against the scenario as the sweep's
//! experiment.toml names it (rebuilt here): a scenario file changed since the sweep is refused
//! rather than exported at coordinates it no longer gives. Every file is made before any is
//! written, so a refused route leaves no export behind.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use acs3d_engine::Scenario;
use anyhow::{Context, Result};

use super::Exporter;
use super::route::RouteFormat;
use super::route_build::{RouteRequest, route_of};
use crate::input::georef::RouteFrame;
use crate::input::sweep_source::{cell_departure, sweep_scenario_spec};
use crate::support::error::{bad_input_in, input};
use crate::tables::rows::{PathRow, RunRow, read_each, read_runs};

/// A file name part: letters, digits and `._=,+-` kept, anything else `_`.
fn part(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=,+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The best run of each (scenario, variant, cell), in the order the cells first appear.
fn best_runs(runs: &[RunRow]) -> Vec<&RunRow> {
    let mut best: Vec<&RunRow> = Vec::new();
    for run in runs.iter().filter(|r| r.status == "ok") {
        let Some(cost) = run.best else { continue };
        let same = |b: &&RunRow| {
            b.scenario == run.scenario && b.variant == run.variant && b.cell == run.cell
        };
        match best.iter_mut().find(|b| same(b)) {
            None => best.push(run),
            Some(b) => {
                let held = b.best.unwrap_or(f64::INFINITY);
                if cost < held || (cost == held && run.run_id < b.run_id) {
                    *b = run;
                }
            }
        }
    }
    best
}

/// One scenario of the sweep, built, with its route frame.
struct Built {
    scenario: Scenario,
    frame: RouteFrame,
}

/// The scenario as the runs of `cell` saw it (leaving at its departure when it has one).
fn build(dir: &Path, name: &str, cell: &str) -> Result<Built> {
    let (spec, file) = sweep_scenario_spec(dir, name, cell)?;
    let mut frame = RouteFrame::of(file.as_deref(), &spec)?;
    if let Some(text) = cell_departure(cell) {
        // A departure cell's clock starts at its own departure, not the file's.
        frame.departure_s = crate::input::currents_file::parse_iso8601(&text).ok();
    }
    let scenario = spec
        .build()
        .map_err(bad_input_in(format!("scenario {name}")))?;
    Ok(Built { scenario, frame })
}

/// The slots of a run's path from its `paths.csv` rows, checked against the scenario's nodes.
fn slots_of(built: &Built, run: &RunRow, rows: &[PathRow]) -> Result<Vec<u32>> {
    let sc = &built.scenario;
    let nk = sc.grid().1 as u64;
    let mut slots = Vec::with_capacity(rows.len());
    for (plane, row) in rows.iter().enumerate() {
        let slot = row.i * nk + row.k;
        let fits = row.plane == plane as u64 && slot < sc.slots() as u64 && {
            let [e, n, z] = sc.map_position(plane, slot as usize);
            (e - row.east.0).abs() <= 1e-6 * e.abs().max(1.0)
                && (n - row.north.0).abs() <= 1e-6 * n.abs().max(1.0)
                && (z - row.elevation_m.0).abs() <= 1e-6
        };
        if !fits {
            return Err(input(format!(
                "run {} of {}: node {plane} of paths.csv is not the scenario's node (plane {}, i {}, k {}); was the scenario file changed after the sweep?",
                run.run_id, run.scenario, row.plane, row.i, row.k
            )));
        }
        slots.push(slot as u32);
    }
    if sc.path_cost(&slots).is_none() {
        return Err(input(format!(
            "run {} of {}: its path in paths.csv is not a feasible path of the scenario",
            run.run_id, run.scenario
        )));
    }
    Ok(slots)
}

/// The files of the export, as (name in OUT, text), `index.csv` last; the number of routes.
pub fn files(
    dir: &Path,
    format: &dyn RouteFormat,
    simplify_m: Option<f64>,
) -> Result<Vec<(PathBuf, String)>> {
    let runs = read_runs(&dir.join("runs.csv"))?;
    let best = best_runs(&runs);
    let wanted: BTreeMap<u64, usize> = best
        .iter()
        .enumerate()
        .map(|(n, r)| (r.run_id, n))
        .collect();
    let mut paths: Vec<Vec<PathRow>> = vec![Vec::new(); best.len()];
    read_each(&dir.join("paths.csv"), |_, row: PathRow| {
        if let Some(&n) = wanted.get(&row.run_id) {
            paths[n].push(row);
        }
        Ok(())
    })?;
    // One build per scenario and departure (a sweep's departure axis: `departure=…` cells).
    let mut built: BTreeMap<(String, Option<String>), Built> = BTreeMap::new();
    let mut files = Vec::new();
    let mut index = String::from(
        "file,format,scenario,variant,cell,run_id,seed,cost,path_points,waypoints,route_cost\n",
    );
    for (run, mut rows) in best.into_iter().zip(paths) {
        rows.sort_by_key(|r| r.position);
        if rows.is_empty() {
            return Err(input(format!(
                "{}: run {} (the best of {} / {} / {}) has no path rows",
                dir.join("paths.csv").display(),
                run.run_id,
                run.scenario,
                run.variant,
                run.cell
            )));
        }
        let cell = run.cell.to_string();
        let at = (run.scenario.clone(), cell_departure(&cell));
        if !built.contains_key(&at) {
            built.insert(at.clone(), build(dir, &run.scenario, &cell)?);
        }
        let b = &built[&at];
        let slots = slots_of(b, run, &rows)?;
        let title = format!(
            "{} · {} · {} · run {} (seed {})",
            run.scenario, run.variant, run.cell, run.run_id, run.seed
        );
        let request = RouteRequest {
            title,
            format,
            simplify_m,
        };
        let route = route_of(&b.frame, &b.scenario, &slots, &request)?;
        let name = format!(
            "{}--{}--{}--run{}.{}",
            part(&run.scenario),
            part(&run.variant),
            part(&run.cell.to_string()),
            run.run_id,
            format.extension()
        );
        let _ = writeln!(
            index,
            "{name},{},{},{},\"{}\",{},{},{},{},{},{}",
            format.name(),
            run.scenario,
            run.variant,
            run.cell.to_string().replace('"', "\"\""),
            run.run_id,
            run.seed,
            run.best.unwrap_or(f64::NAN),
            slots.len(),
            route.waypoints.len(),
            route.cost
        );
        for (_, text) in format.files(&route)? {
            files.push((PathBuf::from(&name), text));
        }
    }
    files.push((PathBuf::from("index.csv"), index));
    Ok(files)
}

/// Writes the export into the folder `out` (new or empty unless `force`); the number of routes.
pub fn export(
    dir: &Path,
    out: &Path,
    format: &dyn RouteFormat,
    simplify_m: Option<f64>,
    force: bool,
) -> Result<usize> {
    if out.exists() && !out.is_dir() {
        return Err(input(format!("--out {}: not a folder", out.display())));
    }
    let non_empty = out.is_dir()
        && std::fs::read_dir(out)
            .with_context(|| format!("cannot read {}", out.display()))?
            .next()
            .is_some();
    if non_empty && !force {
        return Err(input(format!(
            "--out {}: not empty; choose an empty or new folder, or --force to replace the route files of the same names in it",
            out.display()
        )));
    }
    crate::support::fsutil::check_folder_target("--out", out)?;
    let files = files(dir, format, simplify_m)?;
    std::fs::create_dir_all(out)
        .map_err(|e| input(format!("--out {}: cannot create it: {e}", out.display())))?;
    super::write(out, &files).map_err(|e| input(format!("--out {}: {e:#}", out.display())))?;
    Ok(files.len() - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_name_parts_keep_only_safe_characters() {
        assert_eq!(part("salish-sea"), "salish-sea");
        assert_eq!(part("ants=20;rho=0.1 x/y"), "ants=20_rho=0.1_x_y");
    }
}
