//! `acs3d optimum`: the exact optimum of a scenario and its path (text or JSON, GeoJSON, the
//! routes table, a route file); with currents that change with time its departure, arrival and
//! FIFO check, and `--departures` (`optimum_clock.rs`).

#[path = "optimum_clock.rs"]
mod clock;

use std::process::ExitCode;

use anyhow::Result;

use super::{build, check_output_file, load_scenario, write_geojson};
use crate::cli::OptimumArgs;
use crate::output::export::geojson::PathProperties;
use crate::output::report::{MeasuresReport, OptimumReport, reporter};
use crate::output::routes;
use crate::support::error::input;
use crate::tables::one_run::nodes;

pub fn exec(args: OptimumArgs) -> Result<ExitCode> {
    crate::support::signals::stop_at_once();
    check_output_file("--geojson", args.geojson.as_deref())?;
    check_output_file("--routes", args.routes.as_deref())?;
    if let Some(range) = &args.departures {
        return clock::departures(&args, range);
    }
    let loaded = load_scenario(&args.scenario)?;
    let waypoints = super::waypoints::prepare(&args.waypoints, &args.scenario.scenario, &loaded)?;
    let scenario = build(&loaded, &args.scenario)?;
    let best = scenario.optimum().ok_or_else(|| {
        input(match &loaded.clock {
            Some(c) => clock::no_arrival_message(&loaded, c),
            None => routes::no_path_message(&loaded.spec, &scenario),
        })
    })?;
    crate::support::signals::begin_outputs();
    if let Some(file) = &args.routes {
        routes::write(file, &loaded.spec, &scenario, &args.scenario.scenario)?;
    }
    let report = OptimumReport {
        scenario: scenario.name().to_string(),
        unit: scenario.unit().to_string(),
        optimum: best.cost,
        measures: MeasuresReport::of(&scenario, &best.slots),
        path: nodes(&scenario, &best.slots),
        clock: loaded
            .clock
            .as_ref()
            .and_then(|c| clock::clock_report(c, &scenario, best.cost)),
    };
    if let Some(file) = &args.geojson {
        let properties = PathProperties {
            scenario: report.scenario.clone(),
            variant: "optimum".into(),
            seed: None,
            cost: report.optimum,
            extra: vec![("unit".into(), report.unit.clone().into())],
        };
        write_geojson(file, &report.path, &properties)?;
    }
    if let Some(w) = &waypoints {
        w.write(
            &scenario,
            &best.slots,
            format!("{} · exact optimum", scenario.name()),
        )?;
    }
    reporter(args.json).optimum(&report, &mut std::io::stdout().lock())?;
    Ok(ExitCode::SUCCESS)
}
