//! `acs3d plot`: the figures of a sweep folder into DIR/figures/.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use acs3d_engine::Scenario;
use anyhow::Result;

use crate::cli::PlotArgs;
use crate::input::sweep_source::sweep_scenario_spec;
use crate::output::plot::{PlotOptions, plot_cells};
use crate::support::error::bad_input_in;

pub fn exec(a: PlotArgs) -> Result<ExitCode> {
    // The tables it draws (runs.csv, convergence.csv, paths.csv) pass the check every analysis
    // command shares.
    super::require_sweep_tables(&a.dir)?;
    let options = PlotOptions {
        per_cell: a.per_cell,
    };
    let report = plot_cells(
        &a.dir,
        &|name: &str, cell: &str| resolve_for_plot(&a.dir, name, cell),
        &options,
    )?;
    writeln!(std::io::stdout().lock(), "{}", report.summary())?;
    Ok(ExitCode::SUCCESS)
}

/// A scenario named in a sweep's tables: a built-in, or a `[[scenario]]` of its experiment.toml,
/// leaving at the cell's departure when it has one; with its length twin when it minimises time.
fn resolve_for_plot(dir: &Path, name: &str, cell: &str) -> Result<(Scenario, Option<Scenario>)> {
    let (spec, _) = sweep_scenario_spec(dir, name, cell)?;
    let built = spec
        .build()
        .map_err(bad_input_in(format!("scenario {name}")))?;
    let twin = match spec.length_twin() {
        Some(twin) => Some(
            twin.build()
                .map_err(bad_input_in(format!("scenario {name} (length objective)")))?,
        ),
        None => None,
    };
    Ok((built, twin))
}
