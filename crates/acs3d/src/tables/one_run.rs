//! The rows one run contributes to the pinned CSV tables (`docs/tables.md`), and the run itself.
//!
//! The row types, their headers, writer and reader are in [`crate::tables::rows`].

use acs3d_engine::{Algorithm, ColonyError, Planner, RunRecord, Scenario};

use crate::input::experiment::Cell;
use crate::tables::rows::{ConvergenceRow, Num, PathRow, RunRow, TimingRow, num};

pub use crate::tables::rows::{
    CONVERGENCE_HEADER, PATHS_HEADER, SUMMARY_HEADER, TIMINGS_HEADER, runs_column, runs_columns,
    runs_header,
};

/// The rows one run contributes to each table.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRows {
    pub runs: RunRow,
    pub convergence: Vec<ConvergenceRow>,
    pub paths: Vec<PathRow>,
    pub timing: TimingRow,
}

/// A run's identity and settings, for its `runs.csv` row.
pub struct RunLabel<'a> {
    pub run_id: usize,
    pub scenario: &'a str,
    pub variant: &'a str,
    pub algorithm: &'a Algorithm,
    pub cell: &'a Cell,
    pub seed_index: u64,
    pub seed: u64,
}

/// Runs the colony; a scenario without any feasible path is `Ok(None)` (status `no_path`).
pub fn execute(
    planner: &Planner,
    algorithm: &Algorithm,
    cell: &Cell,
    seed: u64,
) -> Result<Option<RunRecord>, ColonyError> {
    match planner.run(algorithm, &cell.params, seed) {
        Ok(record) => Ok(Some(record)),
        Err(ColonyError::NoFeasiblePath { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The rows of one run.
pub fn run_rows(
    label: &RunLabel<'_>,
    scenario: &Scenario,
    record: Option<&RunRecord>,
    wall_seconds: f64,
) -> RunRows {
    let p = &label.cell.params;
    let global = label.algorithm.colony().global_rule();
    let best = record.and_then(|r| r.best.as_ref());
    let status = if best.is_some() { "ok" } else { "no_path" };
    let optimum = record
        .map(|r| r.optimum)
        .or_else(|| scenario.optimum().map(|o| o.cost));
    let measured = best.map(|b| measures(scenario, &b.slots));
    // A parameter that does not apply to the variant is an empty field.
    let params = crate::input::registry::columns()
        .map(|param| {
            if param.applies.to(label.algorithm) {
                (param.get)(p).to_string()
            } else {
                String::new()
            }
        })
        .collect();
    let runs = RunRow {
        run_id: label.run_id as u64,
        scenario: label.scenario.to_string(),
        variant: label.variant.to_string(),
        cell: label.cell.key.clone(),
        params,
        global_rule: global.to_string(),
        seed_index: label.seed_index,
        seed: label.seed,
        best: best.map(|b| b.cost),
        best_iteration: record
            .and_then(|r| r.best_iteration)
            .filter(|_| best.is_some())
            .map(|i| i as u64),
        optimum,
        gap: record.and_then(RunRecord::gap),
        dead_ants: record.map(|r| r.dead_ants),
        status: status.to_string(),
        // Always computed (the journal keeps it); runs.csv shows it only when the experiment asks.
        turning: best.map(|b| scenario.turning(&b.slots)),
        unit: scenario.unit().to_string(),
        length_km: measured.as_ref().and_then(|m| m.length_km),
        travel_s: measured.as_ref().and_then(|m| m.travel_s),
        energy_wh: measured.as_ref().and_then(|m| m.energy_wh),
        fifo: fifo_text(scenario).to_string(),
    };
    let convergence = record
        .map(|r| {
            r.iterations
                .iter()
                .enumerate()
                .map(|(it, rec)| ConvergenceRow {
                    run_id: label.run_id as u64,
                    iteration: it as u64,
                    best_so_far: num(rec.best_so_far),
                    iteration_best: num(rec.iteration_best),
                    iteration_mean: num(rec.iteration_mean),
                    ants_finished: rec.ants_finished as u64,
                    beta: Num(rec.beta),
                    join_best: u8::from(rec.join_best),
                    evaluations: Some(rec.evaluations),
                })
                .collect()
        })
        .unwrap_or_default();
    let paths = best
        .map(|b| {
            let speeds = measured.as_ref().map_or(&[][..], |m| &m.speeds_mps[..]);
            path_rows(label.run_id, scenario, &b.slots, speeds)
        })
        .unwrap_or_default();
    RunRows {
        runs,
        convergence,
        paths,
        timing: TimingRow {
            run_id: label.run_id as u64,
            wall_seconds: Num(wall_seconds),
        },
    }
}

/// What a path measures besides its cost, as the tables and the reports of `run` and `optimum`
/// give it ([`acs3d_engine::path_measures`]): the length in km where the scenario is in km (a
/// length objective in km, or the time and energy objectives, whose model is in km), the time
/// (s) and the speed of each segment (m/s) with a vehicle speed model, and the energy (Wh) with
/// a power model; each `None` (the speeds empty) where the scenario does not define it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measures {
    pub length_km: Option<f64>,
    pub travel_s: Option<f64>,
    pub energy_wh: Option<f64>,
    pub speeds_mps: Vec<f64>,
}

/// The [`Measures`] of the path `slots` of `scenario`.
pub fn measures(scenario: &Scenario, slots: &[u32]) -> Measures {
    use acs3d_engine::Objective;
    let m = acs3d_engine::path_measures(scenario, slots);
    let in_km = scenario.unit() == "km"
        || matches!(scenario.objective(), Objective::Time | Objective::Energy);
    Measures {
        length_km: in_km.then_some(m.length),
        travel_s: m.travel_s,
        energy_wh: m.energy_wh,
        speeds_mps: m.speeds_mps,
    }
}

/// The `fifo` field of `runs.csv`: whether the exact earliest-arrival optimum of currents that
/// change with time held FIFO on every move it probed ([`acs3d_engine::FifoReport`]); empty when
/// costs do not depend on the time (or the optimum was not computed).
pub fn fifo_text(scenario: &Scenario) -> &'static str {
    use crate::tables::rows::FIFO_VALUES;
    match scenario.fifo() {
        Some(f) if f.guaranteed() => FIFO_VALUES[0],
        Some(_) => FIFO_VALUES[1],
        None => "",
    }
}

/// One node of a path: plane, grid indices, model coordinates and map coordinates
/// ([`Scenario::map_position`]: east, north in the grid's map units and the elevation in metres
/// for a sea-level seabed; metres for a table seabed; the scenario's own x, y, z for spheres).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Node {
    pub plane: usize,
    pub i: usize,
    pub k: usize,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub east: f64,
    pub north: f64,
    pub elevation_m: f64,
}

/// The nodes of a path given as one slot per plane.
pub fn nodes(scenario: &Scenario, slots: &[u32]) -> Vec<Node> {
    slots
        .iter()
        .enumerate()
        .map(|(plane, &slot)| {
            let (i, k) = scenario.grid_index(slot as usize);
            let [x, y, z] = scenario.position(plane, slot as usize);
            let [east, north, elevation_m] = scenario.map_position(plane, slot as usize);
            Node {
                plane,
                i,
                k,
                x,
                y,
                z,
                east,
                north,
                elevation_m,
            }
        })
        .collect()
}

/// `paths.csv` rows of a path; `speeds_mps` holds one speed per segment (empty without a speed
/// model), written on the segment's first node.
pub fn path_rows(
    run_id: usize,
    scenario: &Scenario,
    slots: &[u32],
    speeds_mps: &[f64],
) -> Vec<PathRow> {
    nodes(scenario, slots)
        .iter()
        .enumerate()
        .map(|(position, n)| PathRow {
            run_id: run_id as u64,
            position: position as u64,
            plane: n.plane as u64,
            i: n.i as u64,
            k: n.k as u64,
            x: Num(n.x),
            y: Num(n.y),
            z: Num(n.z),
            east: Num(n.east),
            north: Num(n.north),
            elevation_m: Num(n.elevation_m),
            speed_mps: num(speeds_mps.get(position).copied()),
        })
        .collect()
}
