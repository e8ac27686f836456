//! The inputs of a sea-level scenario file besides its frame: the terrain (an ESRI ASCII grid,
//! or a NetCDF sea floor), the currents keys `currents = { file, time | departure, u, v }`,
//! `objective`, `speed_mps`, `current_samples`, and the vehicle's `speeds_mps`, `hotel_w`,
//! `drag_w` and `battery_wh` (docs/currents.md, "Energy"). With `departure` the currents change
//! with time (docs/currents.md): only the corridor's window and the steps the route can reach
//! are read.
//!
//! `objective` defaults to `"time"` when `currents` is given and to `"length"` otherwise;
//! `"time"` and `"energy"` need `currents` and a speed (`speed_mps` or `speeds_mps`),
//! `"energy"` also `hotel_w` and `drag_w`; `currents` are used only by those two.

use std::path::Path;

use acs3d_engine::currents::{
    CurrentError, CurrentField, DEFAULT_CURRENT_SAMPLES, PowerModel, SpeedCost, TimeCost,
    TimeObjective, Vehicle,
};
use acs3d_engine::terrain::{GeoGrid, parse_esri_ascii_georeferenced};
use anyhow::Result;
use serde::Deserialize;
use sha2::{Digest, Sha256};

use crate::input::currents_file::{
    CurrentsRequest, MapWindow, SeriesRequest, TimeSelector, parse_iso8601, read_currents_within,
    read_sea_floor_within, read_series,
};
use crate::support::error::{input, line_column, toml_key_offset};

/// `currents = { file = "PATH.nc", time = 0 | "ISO 8601" | departure = "ISO 8601", u = "NAME",
/// v = "NAME" }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CurrentsKey {
    file: String,
    time: Option<TimeKey>,
    departure: Option<String>,
    u: Option<String>,
    v: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum TimeKey {
    Index(usize),
    Iso(String),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ObjectiveKey {
    Length,
    Time,
    Energy,
}

impl ObjectiveKey {
    fn name(self) -> &'static str {
        match self {
            ObjectiveKey::Length => "length",
            ObjectiveKey::Time => "time",
            ObjectiveKey::Energy => "energy",
        }
    }
}

/// The keys of a sea-level scenario file that concern currents.
#[derive(Debug)]
pub(crate) struct CurrentsKeys {
    pub currents: Option<CurrentsKey>,
    pub objective: Option<ObjectiveKey>,
    pub speed_mps: Option<f64>,
    pub current_samples: Option<usize>,
    pub speeds_mps: Option<Vec<f64>>,
    pub hotel_w: Option<f64>,
    pub drag_w: Option<f64>,
    pub battery_wh: Option<f64>,
    /// What bounds the read of currents that change with time: the corridor's window on the
    /// map and the longest path its lattice can hold (metres; infinite when unknown).
    pub window: Option<MapWindow>,
    pub longest_path_m: f64,
    pub max_memory_bytes: u64,
    /// `--departures`: a departure that replaces the file's (epoch seconds).
    pub departure_override: Option<f64>,
}

impl CurrentsKeys {
    /// The vehicle keys given, by name, for the message that refuses them.
    fn vehicle_keys(&self) -> Vec<&'static str> {
        [
            ("speed_mps", self.speed_mps.is_some()),
            ("current_samples", self.current_samples.is_some()),
            ("speeds_mps", self.speeds_mps.is_some()),
            ("hotel_w", self.hotel_w.is_some()),
            ("drag_w", self.drag_w.is_some()),
            ("battery_wh", self.battery_wh.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, given)| given.then_some(name))
        .collect()
    }
}

/// Where the clock of currents that change with time comes from: the file, the departure (the
/// clock's 0), the last step read and the file's first and last times (epoch seconds).
#[derive(Debug, Clone, PartialEq)]
pub struct Clock {
    pub file: std::path::PathBuf,
    pub departure_s: f64,
    pub last_read_s: f64,
    pub file_first_s: f64,
    pub file_last_s: f64,
}

impl Default for CurrentsKeys {
    fn default() -> Self {
        Self {
            currents: None,
            objective: None,
            speed_mps: None,
            current_samples: None,
            speeds_mps: None,
            hotel_w: None,
            drag_w: None,
            battery_wh: None,
            window: None,
            longest_path_m: f64::INFINITY,
            max_memory_bytes: u64::MAX,
            departure_override: None,
        }
    }
}

/// What a file adds to a scenario's digest: bytes already held (a small text file, a digest),
/// or a file streamed through the hasher in blocks (a NetCDF file may be gigabytes: never held
/// whole; the digest is the same as of its bytes).
pub(crate) enum DigestPart {
    Bytes(Vec<u8>),
    File(std::path::PathBuf),
}

impl DigestPart {
    fn feed(&self, hasher: &mut Sha256) -> Result<()> {
        match self {
            DigestPart::Bytes(bytes) => hasher.update(bytes),
            DigestPart::File(path) => stream(path, |block| hasher.update(block))?,
        }
        Ok(())
    }
}

/// The terrain grid and the time objective (`None`: length) of the sea-level file `scenario`,
/// with the bytes of their files added to `hasher`.
pub(crate) fn sea_inputs(
    scenario: &Path,
    text: &str,
    terrain: &Path,
    keys: CurrentsKeys,
    hasher: &mut Sha256,
) -> Result<(GeoGrid, Option<TimeObjective>, Option<Clock>)> {
    let max_memory_bytes = keys.max_memory_bytes;
    let (time, clock) = match time_objective(scenario, text, keys)? {
        Some((objective, bytes, clock)) => (Some((objective, bytes)), clock),
        None => (None, None),
    };
    let land = time.as_ref().map(|(t, _)| &t.field);
    let (grid, bytes) = if is_netcdf(terrain) {
        read_netcdf_terrain(terrain, land, max_memory_bytes)?
    } else {
        let (grid, bytes) = read_geo_grid(terrain)?;
        (grid, DigestPart::Bytes(bytes))
    };
    hasher.update(b"\0terrain\0");
    bytes.feed(hasher)?;
    let currents = match time {
        Some((objective, bytes)) => {
            hasher.update(b"\0currents\0");
            bytes.feed(hasher)?;
            Some(objective)
        }
        None => None,
    };
    Ok((grid, currents, clock))
}

/// Reads a georeferenced ESRI ASCII grid (NODATA kept) for a sea-level seabed, with its bytes.
fn read_geo_grid(path: &Path) -> Result<(GeoGrid, Vec<u8>)> {
    crate::support::fsutil::check_input_file(path)?;
    let bytes = std::fs::read(path)
        .map_err(|e| input(format!("cannot read terrain file {}: {e}", path.display())))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| input(format!("terrain file {}: not UTF-8 text", path.display())))?;
    let grid = parse_esri_ascii_georeferenced(text)
        .map_err(|e| input(format!("terrain file {}: {e}", path.display())))?;
    Ok((grid, bytes))
}

/// `file:line:col` of the key `name` in the scenario's text (the file alone if it is not found).
fn key_place(scenario: &Path, text: &str, name: &str) -> String {
    match toml_key_offset(text, None, name) {
        Some(offset) => {
            let (line, column) = line_column(text, offset);
            format!("{}:{line}:{column}", scenario.display())
        }
        None => scenario.display().to_string(),
    }
}

/// The time or energy objective of a scenario file (`None`: length), the bytes of the currents
/// file for the scenario's digest, and the clock when the currents change with time. `scenario` names the file in messages (with the line
/// and column of a refused value); paths are relative to it.
#[allow(clippy::type_complexity)]
fn time_objective(
    scenario: &Path,
    text: &str,
    keys: CurrentsKeys,
) -> Result<Option<(TimeObjective, DigestPart, Option<Clock>)>> {
    let shown = scenario.display();
    let at = |e: CurrentError| match &e {
        CurrentError::InvalidParameter { name, .. } => {
            input(format!("{}: {e}", key_place(scenario, text, name)))
        }
        _ => input(format!("{shown}: {e}")),
    };
    let objective = keys.objective.unwrap_or(if keys.currents.is_some() {
        ObjectiveKey::Time
    } else {
        ObjectiveKey::Length
    });
    let given = keys.vehicle_keys();
    let currents = match (objective, keys.currents) {
        (ObjectiveKey::Length, None) => {
            if !given.is_empty() {
                return Err(input(format!(
                    "{shown}: {} need objective = \"time\" or \"energy\" and currents",
                    given.join(", ")
                )));
            }
            return Ok(None);
        }
        (ObjectiveKey::Length, Some(_)) => {
            return Err(input(format!(
                "{shown}: currents are used only by objective = \"time\" or \"energy\""
            )));
        }
        (ObjectiveKey::Time | ObjectiveKey::Energy, None) => {
            return Err(input(format!(
                "{shown}: objective = \"{}\" needs currents = {{ file = \"FILE.nc\" }}",
                objective.name()
            )));
        }
        (_, Some(c)) => c,
    };
    let speeds = match (keys.speed_mps, &keys.speeds_mps) {
        (Some(_), Some(_)) => {
            return Err(input(format!(
                "{}: give speed_mps (one speed) or speeds_mps (the speeds to choose from per segment), not both",
                key_place(scenario, text, "speeds_mps")
            )));
        }
        (Some(v), None) => vec![v],
        (None, Some(list)) => list.clone(),
        (None, None) => {
            return Err(input(format!(
                "{shown}: objective = \"{}\" needs speed_mps (the vehicle's speed through the water) or speeds_mps (a list to choose from per segment)",
                objective.name()
            )));
        }
    };
    let power = match (keys.hotel_w, keys.drag_w) {
        (Some(hotel), Some(drag)) => Some(PowerModel::new(hotel, drag).map_err(at)?),
        (None, None) if objective == ObjectiveKey::Energy => {
            return Err(input(format!(
                "{shown}: objective = \"energy\" needs hotel_w and drag_w, the power model P(V) = hotel_w + drag_w·V³ in W (docs/currents.md lists REMUS 100-like values)"
            )));
        }
        (None, None) => None,
        (Some(_), None) | (None, Some(_)) => {
            return Err(input(format!(
                "{shown}: hotel_w and drag_w come together (the power model P(V) = hotel_w + drag_w·V³)"
            )));
        }
    };
    let samples = keys.current_samples.unwrap_or(DEFAULT_CURRENT_SAMPLES);
    let speed_cost = match objective {
        ObjectiveKey::Energy => SpeedCost::Energy,
        _ => SpeedCost::Time,
    };
    // A vehicle model only when one of its keys is used: single-speed time scenarios stay as
    // they were, bit for bit.
    let vehicle = if objective == ObjectiveKey::Energy
        || power.is_some()
        || keys.speeds_mps.is_some()
        || keys.battery_wh.is_some()
    {
        Some(Vehicle::new(&speeds, samples, power, speed_cost, keys.battery_wh).map_err(at)?)
    } else {
        None
    };
    let fastest = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let cost = TimeCost::new(fastest, samples).map_err(at)?;
    let path = scenario
        .parent()
        .unwrap_or(Path::new("."))
        .join(&currents.file);
    let departure = match (&currents.time, &currents.departure, keys.departure_override) {
        (Some(_), Some(_), _) => {
            return Err(input(format!(
                "{shown}: currents: time and departure together (time freezes one step of {}, departure makes the currents change with time from that instant): give one",
                path.display()
            )));
        }
        (Some(_), None, Some(_)) => {
            return Err(input(format!(
                "{shown}: --departures needs currents = {{ file, departure = \"ISO 8601\" }}; this file freezes one step (time)"
            )));
        }
        (None, _, Some(epoch)) => Some(epoch),
        (_, Some(text), None) => {
            Some(parse_iso8601(text).map_err(|reason| {
                input(format!("{shown}: currents departure '{text}': {reason}"))
            })?)
        }
        (_, None, None) => None,
    };
    if let Some(departure_s) = departure {
        if vehicle.is_some() {
            // A speed chosen per segment on a clock is not exact: the least-energy (or
            // fastest-at-a-slower-speed) move into a node is not the best start for the next
            // one when arriving later costs less later (docs/currents.md, "Energy").
            let model = vehicle_model_keys(&given, objective);
            return Err(input(format!(
                "{shown}: currents that change with time (departure) take one speed and the time objective; {} {} not exact there (docs/currents.md, \"Energy\"): use speed_mps with objective = \"time\", or time = N to freeze the field",
                model.join(", "),
                if model.len() == 1 { "is" } else { "are" },
            )));
        }
        let interrupted = crate::support::signals::interrupted;
        let request = SeriesRequest {
            departure_s,
            window: keys.window,
            speed_mps: fastest,
            longest_path_m: keys.longest_path_m,
            u_name: currents.u,
            v_name: currents.v,
            max_memory_bytes: keys.max_memory_bytes,
            interrupted: &interrupted,
        };
        let series = read_series(&path, &request).map_err(cf_error)?;
        let digest = file_digest(&path)?;
        let clock = Clock {
            file: path.clone(),
            departure_s,
            last_read_s: series.times_s.last().copied().unwrap_or(departure_s),
            file_first_s: series.file_first_s,
            file_last_s: series.file_last_s,
        };
        return Ok(Some((
            TimeObjective::varying(series.series, cost),
            DigestPart::Bytes(digest),
            Some(clock),
        )));
    }
    let request = CurrentsRequest {
        time: match currents.time {
            None => TimeSelector::Index(0),
            Some(TimeKey::Index(i)) => TimeSelector::Index(i),
            Some(TimeKey::Iso(text)) => TimeSelector::Iso(text),
        },
        u_name: currents.u,
        v_name: currents.v,
    };
    crate::support::fsutil::check_input_file(&path)?;
    let field = read_currents_within(&path, &request, keys.max_memory_bytes)
        .map_err(|e| input(e.to_string()))?
        .field;
    // Hashed as it is streamed after the decode (which reads only what it needs).
    let bytes = DigestPart::File(path.clone());
    Ok(Some((
        TimeObjective {
            field,
            cost,
            vehicle,
            clock: None,
        },
        bytes,
        None,
    )))
}

/// The vehicle-model keys that a clock refuses, by name (`objective = "energy"` among them).
fn vehicle_model_keys(given: &[&'static str], objective: ObjectiveKey) -> Vec<&'static str> {
    let energy = (objective == ObjectiveKey::Energy).then_some("objective = \"energy\"");
    energy
        .into_iter()
        .chain(
            given
                .iter()
                .copied()
                .filter(|k| !matches!(*k, "speed_mps" | "current_samples")),
        )
        .collect()
}

/// The SHA-256 of a file read in blocks (a forecast may be gigabytes: never held whole), as
/// the bytes the scenario's digest takes for it.
fn file_digest(path: &Path) -> Result<Vec<u8>> {
    let mut hasher = Sha256::new();
    stream(path, |block| hasher.update(block))?;
    Ok(hasher.finalize().to_vec())
}

/// A refusal of the NetCDF reader as bad input, or a read stopped by a signal as such.
fn cf_error(e: crate::input::currents_file::CfError) -> anyhow::Error {
    match e {
        crate::input::currents_file::CfError::Interrupted { .. } => {
            crate::support::error::Interrupted(e.to_string()).into()
        }
        e => input(e.to_string()),
    }
}

/// A file's bytes in blocks of 1 MiB, to `take` in order; a signal between blocks stops it (a
/// forecast of gigabytes takes seconds to hash).
fn stream(path: &Path, mut take: impl FnMut(&[u8])) -> Result<()> {
    let mut file =
        std::fs::File::open(path).map_err(|e| input(format!("{}: {e}", path.display())))?;
    let mut block = vec![0u8; 1 << 20];
    loop {
        if crate::support::signals::interrupted() {
            return Err(crate::support::error::Interrupted(format!(
                "{}: reading stopped by a signal; nothing was written",
                path.display()
            ))
            .into());
        }
        let n = std::io::Read::read(&mut file, &mut block)
            .map_err(|e| input(format!("{}: {e}", path.display())))?;
        if n == 0 {
            return Ok(());
        }
        take(&block[..n]);
    }
}

/// Whether a terrain path names a NetCDF file (read as a sea floor, not as an ESRI grid).
fn is_netcdf(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("nc") || e.eq_ignore_ascii_case("nc4"))
}

/// A NetCDF terrain: its sea floor, land where the currents have no surface current; with its
/// bytes. Ocean models give land a shallow depth rather than a fill value, so without currents
/// land could not be told from water, and such a terrain is refused.
fn read_netcdf_terrain(
    path: &Path,
    land: Option<&CurrentField>,
    max_memory_bytes: u64,
) -> Result<(GeoGrid, DigestPart)> {
    let Some(field) = land else {
        return Err(input(format!(
            "terrain file {}: a NetCDF sea floor needs currents (land is where they are missing)",
            path.display()
        )));
    };
    crate::support::fsutil::check_input_file(path)?;
    let grid = read_sea_floor_within(path, Some(field), max_memory_bytes)
        .map_err(|e| input(e.to_string()))?;
    Ok((grid, DigestPart::File(path.to_path_buf())))
}
