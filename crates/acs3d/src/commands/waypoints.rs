//! `--waypoints FILE` of `optimum` and `run`: the route format from the file's extension or
//! `--waypoints-format`, the target and the scenario's frame checked before any work, and the
//! route written after it (docs/routes.md).

use std::path::{Path, PathBuf};

use acs3d_engine::Scenario;
use anyhow::Result;
use clap::ValueEnum;

use crate::cli::WaypointArgs;
use crate::input::georef::RouteFrame;
use crate::input::scenario_file::LoadedScenario;
use crate::output::export::route::RouteFormat;
use crate::output::export::route_build::{RouteRequest, route_of};
use crate::output::export::route_formats::{by_extension, by_name};
use crate::output::export::{Exporter, write};
use crate::support::error::input;
use crate::support::fsutil::check_file_target;

/// A route file to write, checked.
pub(super) struct Waypoints {
    file: PathBuf,
    format: &'static dyn RouteFormat,
    simplify_m: Option<f64>,
    frame: RouteFrame,
}

/// The route format of `--waypoints FILE` (or `--waypoints-format`), refused in one line.
fn format_of(args: &WaypointArgs, file: &Path) -> Result<&'static dyn RouteFormat> {
    if let Some(name) = args.waypoints_format {
        let name = name
            .to_possible_value()
            .map(|v| v.get_name().to_string())
            .unwrap_or_default();
        return by_name(&name).ok_or_else(|| input(format!("--waypoints-format {name}: unknown")));
    }
    let extension = file
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    by_extension(&extension).ok_or_else(|| {
        input(format!(
            "--waypoints {}: the extension {} names no route format (.gpx, .kml, .plan, .waypoints, .bhv); give --waypoints-format gpx|kml|qgc-plan|qgc-wpl|moos",
            file.display(),
            if extension.is_empty() { "(none)".to_string() } else { format!(".{extension}") }
        ))
    })
}

/// Checks `--waypoints` against the scenario before it is built: the format, the target (a
/// folder or a path through nothing is refused), a thinning tolerance, and for a format in
/// longitude and latitude that the scenario's frame has a CRS. `None` without `--waypoints`.
pub(super) fn prepare(
    args: &WaypointArgs,
    scenario_arg: &str,
    loaded: &LoadedScenario,
) -> Result<Option<Waypoints>> {
    let Some(file) = &args.waypoints else {
        return Ok(None);
    };
    let format = format_of(args, file)?;
    if file.is_dir() {
        return Err(input(format!(
            "--waypoints {}: is a folder",
            file.display()
        )));
    }
    check_file_target("--waypoints", file)?;
    if let Some(tol) = args.simplify_m
        && !(tol.is_finite() && tol >= 0.0)
    {
        return Err(input(format!(
            "--simplify-m {tol}: the tolerance must be a finite number of metres, 0 or more"
        )));
    }
    let source = acs3d_engine::builtin(scenario_arg)
        .is_err()
        .then(|| Path::new(scenario_arg));
    let mut frame = RouteFrame::of(source, &loaded.spec)?;
    if let Some(clock) = &loaded.clock {
        frame.departure_s = Some(clock.departure_s);
    }
    if format.geographic() {
        frame.require_wgs84(&format!("--waypoints {}", file.display()))?;
    }
    Ok(Some(Waypoints {
        file: file.clone(),
        format,
        simplify_m: args.simplify_m,
        frame,
    }))
}

impl Waypoints {
    /// Writes the route of `slots` (a path of `scenario`) titled `title`, atomically; a file
    /// that cannot be written is refused in one line and leaves nothing behind.
    pub(super) fn write(&self, scenario: &Scenario, slots: &[u32], title: String) -> Result<()> {
        let request = RouteRequest {
            title,
            format: self.format,
            simplify_m: self.simplify_m,
        };
        let route = route_of(&self.frame, scenario, slots, &request)?;
        let files = self.format.files(&route)?;
        write(&self.file, &files)
            .map_err(|e| input(format!("--waypoints {}: {e:#}", self.file.display())))
    }

    pub(super) fn file(&self) -> &Path {
        &self.file
    }
}
