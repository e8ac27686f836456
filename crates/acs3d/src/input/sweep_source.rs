//! Where the scenarios of a sweep folder come from: the file its experiment.toml names, leaving
//! at a cell's departure when the sweep had a departure axis.

use std::path::{Path, PathBuf};

use acs3d_engine::{ScenarioSpec, builtin};
use anyhow::{Context, Result};

use crate::input::cell_key::CellKey;
use crate::input::currents_file::parse_iso8601;
use crate::input::registry::DEPARTURE_AXIS;
use crate::input::scenario_file;
use crate::support::error::{bad_input_in, input};

/// The departure of a cell key (`departure=2015-11-16T06:00:00Z;…`, the grid's departure axis),
/// as written there.
pub fn cell_departure(cell: &str) -> Option<String> {
    let key = cell.parse::<CellKey>().ok()?;
    key.pairs()
        .iter()
        .find(|(k, _)| k == DEPARTURE_AXIS)
        .map(|(_, v)| v.clone())
}

/// The spec of a scenario named in a sweep's tables, as its runs of `cell` saw it: leaving at
/// the cell's departure when it has one (each cell of a departure axis has its own exact
/// optimum), and the file it came from (`None`: a built-in).
pub fn sweep_scenario_spec(
    dir: &Path,
    name: &str,
    cell: &str,
) -> Result<(ScenarioSpec, Option<PathBuf>)> {
    let file = sweep_scenario_file(dir, name)?;
    let departure = cell_departure(cell);
    let spec = match (&file, &departure) {
        (None, None) => builtin(name).map_err(bad_input_in(format!("scenario {name}")))?,
        (None, Some(_)) => {
            return Err(input(format!(
                "scenario {name}: cell {cell} has a departure, but {name} is a built-in without currents that change with time"
            )));
        }
        (Some(path), None) => scenario_file::load_file(path)?.spec,
        (Some(path), Some(text)) => {
            let epoch = parse_iso8601(text).map_err(|reason| {
                input(format!(
                    "scenario {name}: cell {cell}: departure '{text}': {reason}"
                ))
            })?;
            scenario_file::load_file_departure(path, epoch)?.spec
        }
    };
    Ok((spec, file))
}

/// The file of a scenario named in a sweep's tables: `None` for a built-in, else the `source`
/// of its `[[scenario]]` in the sweep's experiment.toml (relative to the working folder or its
/// `experiments/`, as the experiment file named it).
pub fn sweep_scenario_file(dir: &Path, name: &str) -> Result<Option<PathBuf>> {
    if builtin(name).is_ok() {
        return Ok(None);
    }
    crate::support::fsutil::check_input_file(dir.join("experiment.toml"))?;
    let text = std::fs::read_to_string(dir.join("experiment.toml"))
        .with_context(|| format!("scenario {name}: no experiment.toml in {}", dir.display()))?;
    let table: toml::Table = toml::from_str(&text).context("experiment.toml")?;
    let source = table
        .get("scenario")
        .and_then(|v| v.as_array())
        .and_then(|list| {
            list.iter()
                .find(|s| s.get("name").and_then(|n| n.as_str()) == Some(name))
        })
        .and_then(|s| s.get("source").and_then(|v| v.as_str()))
        .map(str::to_string)
        .unwrap_or_else(|| name.to_string());
    let candidates = [
        Path::new(".").join(&source),
        Path::new("experiments").join(&source),
    ];
    let path = candidates
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| input(format!("scenario {name}: file {source} not found")))?;
    Ok(Some(path))
}
