//! `acs3d run`: one colony run; its summary on stdout (text or JSON), its tables in `--out`.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use acs3d_engine::{Algorithm, DeadEnds, Planner};
use anyhow::{Context, Result};

use super::{build, check_output_file, load_scenario, write_geojson};
use crate::cli::RunArgs;
use crate::input::cell_key::CellKey;
use crate::input::experiment::Cell;
use crate::output::export::geojson::PathProperties;
use crate::output::report::{MeasuresReport, RunReport, reporter};
use crate::support::error::{bad_input, input};
use crate::support::fsutil::{check_folder_target, write_atomic};
use crate::support::lock::FolderLock;
use crate::support::progress::note;
use crate::tables::journal::JOURNAL_DIR;
use crate::tables::one_run::{
    CONVERGENCE_HEADER, PATHS_HEADER, RunLabel, execute, nodes, run_rows,
};
use crate::tables::rows::table;

/// The tables `run --out` writes (the sweep's `convergence.csv` and `paths.csv` columns).
const RUN_CONVERGENCE: &str = "convergence.csv";
const RUN_PATHS: &str = "paths.csv";

/// Files that only a sweep, merge or compare writes: `run --out` refuses a folder holding one of
/// them unless `--force` (a `run` over a sweep folder once cut its 54 MB convergence.csv).
const NOT_RUN_OUTPUT: [&str; 6] = [
    "runs.csv",
    "experiment.toml",
    "convergence_summary.csv",
    "comparison.csv",
    "comparison.md",
    JOURNAL_DIR,
];

fn check_run_out(dir: &Path, force: bool) -> Result<()> {
    check_folder_target("--out", dir)?;
    if force {
        return Ok(());
    }
    if let Some(found) = NOT_RUN_OUTPUT.iter().find(|name| dir.join(name).exists()) {
        return Err(input(format!(
            "--out {}: holds {found}, the output of a sweep or compare; choose another folder, or --force to replace only {RUN_CONVERGENCE} and {RUN_PATHS}",
            dir.display()
        )));
    }
    Ok(())
}

pub fn exec(args: RunArgs) -> Result<ExitCode> {
    crate::support::signals::stop_at_once();
    check_output_file("--geojson", args.geojson.as_deref())?;
    // Before the colony runs: a folder that cannot be written once cost the whole run.
    if let Some(dir) = &args.out {
        check_run_out(dir, args.force)?;
    }
    let algorithm = Algorithm::preset(&args.variant).map_err(bad_input)?;
    let params = args
        .params
        .resolve(&algorithm, &args.variant)
        .map_err(input)?;
    let loaded = load_scenario(&args.scenario)?;
    let waypoints = super::waypoints::prepare(&args.waypoints, &args.scenario.scenario, &loaded)?;
    let planner = Planner::new(build(&loaded, &args.scenario)?);
    let scenario = planner.scenario();
    acs3d_engine::colony::check_supported(scenario, &algorithm).map_err(bad_input)?;
    let cell = Cell {
        key: CellKey::default_cell(),
        params,
        departure: None,
    };
    note(format_args!(
        "acs3d: {} on {} ({} ants × {} iterations, seed {})",
        args.variant,
        scenario.name(),
        cell.params.ants,
        cell.params.iterations,
        args.seed
    ));
    let t = Instant::now();
    let record = execute(&planner, &algorithm, &cell, args.seed).map_err(bad_input)?;
    let wall = t.elapsed().as_secs_f64();
    crate::support::signals::begin_outputs();
    if let Some(dir) = &args.out {
        let label = RunLabel {
            run_id: 0,
            scenario: scenario.name(),
            variant: &args.variant,
            algorithm: &algorithm,
            cell: &cell,
            seed_index: 0,
            seed: args.seed,
        };
        let rows = run_rows(&label, scenario, record.as_ref(), wall);
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        // As sweep, merge and compare do: a second acs3d writing the folder is refused, and the
        // check of its contents is made again under the lock.
        let _lock = FolderLock::acquire(dir)?;
        check_run_out(dir, args.force)?;
        write_atomic(
            &dir.join(RUN_CONVERGENCE),
            table(CONVERGENCE_HEADER, &rows.convergence).as_bytes(),
        )?;
        write_atomic(
            &dir.join(RUN_PATHS),
            table(PATHS_HEADER, &rows.paths).as_bytes(),
        )?;
    }
    let best = record.as_ref().and_then(|r| r.best.as_ref());
    let report = RunReport {
        scenario: scenario.name().to_string(),
        variant: args.variant.clone(),
        unit: scenario.unit().to_string(),
        seed: args.seed,
        ants: cell.params.ants,
        iterations: cell.params.iterations,
        status: if best.is_some() {
            "ok".into()
        } else {
            "no_path".into()
        },
        best: best.map(|b| b.cost),
        best_iteration: record
            .as_ref()
            .and_then(|r| r.best_iteration)
            .filter(|_| best.is_some()),
        optimum: scenario.optimum().map(|o| o.cost),
        gap: record.as_ref().and_then(|r| r.gap()),
        dead_ants: record.as_ref().map_or(0, |r| r.dead_ants),
        wall_seconds: wall,
        measures: best.map_or_else(MeasuresReport::default, |b| {
            MeasuresReport::of(scenario, &b.slots)
        }),
        path: best.map(|b| nodes(scenario, &b.slots)).unwrap_or_default(),
        turning: best.map(|b| scenario.turning(&b.slots).into()),
    };
    if let Some(file) = &args.geojson {
        match report.best {
            Some(cost) => {
                let properties = PathProperties {
                    scenario: report.scenario.clone(),
                    variant: report.variant.clone(),
                    seed: Some(report.seed),
                    cost,
                    extra: vec![("unit".into(), report.unit.clone().into())],
                };
                write_geojson(file, &report.path, &properties)?;
            }
            None => note(format_args!(
                "acs3d: no ant finished, so --geojson {} is not written",
                file.display()
            )),
        }
    }
    if let Some(w) = &waypoints {
        match best {
            Some(b) => w.write(
                scenario,
                &b.slots,
                format!(
                    "{} · {} · seed {}",
                    scenario.name(),
                    args.variant,
                    args.seed
                ),
            )?,
            None => note(format_args!(
                "acs3d: no ant finished, so --waypoints {} is not written",
                w.file().display()
            )),
        }
    }
    if best.is_none()
        && let Some(hint) = no_path_hint(
            cell.params.dead_ends,
            scenario.optimum().is_some(),
            &algorithm,
        )
    {
        note(format_args!("acs3d: {hint}"));
    }
    reporter(args.json).run(&report, &mut std::io::stdout().lock())?;
    Ok(ExitCode::SUCCESS)
}

/// What to try when no ant found a path: under `die` (an ant at a dead end is lost) with a path
/// that exists, `--dead-ends prune` (ants choose only moves that lie on some start → goal path);
/// a run once ended "no_path" with no word of it.
fn no_path_hint(dead_ends: DeadEnds, path_exists: bool, algorithm: &Algorithm) -> Option<String> {
    if !path_exists {
        return Some("no ant found a path, and none exists: the exact optimum finds none".into());
    }
    let prunes = dead_ends_param().is_some_and(|p| p.applies.to(algorithm));
    (dead_ends == DeadEnds::Die && prunes).then(|| {
        "no ant found a path: with --dead-ends die an ant at a dead end is lost; \
         try --dead-ends prune (ants then choose only moves that lie on some path to the goal)"
            .into()
    })
}

fn dead_ends_param() -> Option<&'static acs3d_engine::params::Param> {
    acs3d_engine::params::param("dead_ends")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_path_under_die_hints_at_prune_and_only_then() {
        let basic = Algorithm::preset("basic").unwrap();
        let hint = no_path_hint(DeadEnds::Die, true, &basic).unwrap();
        assert!(hint.contains("--dead-ends prune"), "{hint}");
        assert_eq!(no_path_hint(DeadEnds::Prune, true, &basic), None);
        let none = no_path_hint(DeadEnds::Die, false, &basic).unwrap();
        assert!(
            !none.contains("prune") && none.contains("none exists"),
            "{none}"
        );
        // The book program has no dead-end rule to change.
        assert_eq!(no_path_hint(DeadEnds::Die, true, &Algorithm::Book), None);
    }
}
