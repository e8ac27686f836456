//! Scenarios by name or from a TOML file (`kind = "spheres"` or `"seabed"`, a seabed optionally
//! with `datum = "sea-level"`: map-coordinate endpoints and planes along start→goal), and terrain files.
//! About 620 lines because the sea-level file gained the energy, CRS and departure keys and the
//! departure override; its `SeaFile` table and checks are the next split
//! (beside `scenario_file_checks.rs`).
//!
//! Every field of a scenario file is optional and defaults to the paper's value
//! ([`SphereSpec::paper`], [`SeabedSpec::paper`]); unknown keys are refused with file, line and
//! column. A seabed's `terrain` is a CSV matrix or an ESRI ASCII grid (`.asc`), relative to the
//! scenario file; without it the book's terrain is used.

use std::path::Path;

use acs3d_engine::currents::TimeObjective;
use acs3d_engine::geometry::Sphere;
use acs3d_engine::sea::{CellUnits, FrameSpec, SeaPoint};
use acs3d_engine::terrain::{GeoGrid, Terrain, parse_csv_matrix, parse_esri_ascii};
use acs3d_engine::{
    Objective, ScenarioSpec, SeaSpec, SeabedSpec, SphereSpec, TableOrientation, VehicleLimits,
    builtin,
};
use anyhow::Result;
use serde::Deserialize;
use sha2::{Digest, Sha256};

use crate::input::currents_file::MapWindow;
use crate::input::file_values::{Exact, SyntheticKey, check_synthetic};
pub use crate::input::file_values::{MAX_NAME_LEN, check_name};
use crate::input::scenario_currents;
use crate::support::error::{bad_input_in, input, toml_error};

/// A scenario spec and where it came from.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    pub spec: ScenarioSpec,
    /// Hex SHA-256 of the scenario file and its terrain file; `None` for a built-in.
    pub digest: Option<String>,
    /// Currents that change with time: where the clock comes from (`departure`).
    pub clock: Option<Clock>,
}

pub use scenario_currents::Clock;

/// A built-in name, or else a scenario file (relative paths from `base`); what the file makes
/// the loader allocate (a synthetic terrain) is checked against `max_memory_bytes` first.
pub fn load_within(arg: &str, base: &Path, max_memory_bytes: u64) -> Result<LoadedScenario> {
    if let Ok(spec) = builtin(arg) {
        return Ok(LoadedScenario {
            spec,
            digest: None,
            clock: None,
        });
    }
    let path = base.join(arg);
    // A FIFO or a folder exists: said as what it is, not as "no such file".
    if !path.exists() {
        return Err(input(format!(
            "unknown scenario '{arg}': not a built-in (try `acs3d scenarios`) and no such file"
        )));
    }
    load_file_within(&path, max_memory_bytes)
}

/// Reads a scenario file under the default memory limit.
pub fn load_file(path: &Path) -> Result<LoadedScenario> {
    load_file_within(path, acs3d_engine::DEFAULT_MAX_MEMORY_BYTES)
}

/// Reads a scenario file; see [`load_within`].
pub fn load_file_within(path: &Path, max_memory_bytes: u64) -> Result<LoadedScenario> {
    load_file_leaving(path, max_memory_bytes, None)
}

/// A scenario file whose currents change with time, with its `departure` replaced by
/// `departure_s` (epoch seconds): `acs3d optimum --departures`.
pub fn load_departure(
    arg: &str,
    base: &Path,
    max_memory_bytes: u64,
    departure_s: f64,
) -> Result<LoadedScenario> {
    let path = base.join(arg);
    if builtin(arg).is_ok() || !path.is_file() {
        return Err(input(format!(
            "--departures needs a scenario file whose currents have a departure; '{arg}' is not one"
        )));
    }
    load_file_leaving(&path, max_memory_bytes, Some(departure_s))
}

/// A scenario file read as [`load_file`] does, leaving at `departure_s` (epoch seconds) in
/// place of its own `departure`: a cell of a sweep's departure axis, rebuilt by plot and export.
pub fn load_file_departure(path: &Path, departure_s: f64) -> Result<LoadedScenario> {
    load_file_leaving(
        path,
        acs3d_engine::DEFAULT_MAX_MEMORY_BYTES,
        Some(departure_s),
    )
}

/// [`load_file_within`], with a departure that replaces the file's.
fn load_file_leaving(
    path: &Path,
    max_memory_bytes: u64,
    departure_override: Option<f64>,
) -> Result<LoadedScenario> {
    crate::support::fsutil::check_input_file(path)?;
    let text = std::fs::read_to_string(path).map_err(bad_input_in(format!(
        "cannot read scenario file {}",
        path.display()
    )))?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
    refuse_run_parameters(path, &text, &table)?;
    let kind = match table.get("kind") {
        Some(toml::Value::String(kind)) => kind.clone(),
        Some(other) => {
            return Err(input(format!(
                "{}: kind = {other} must be \"spheres\" or \"seabed\"",
                path.display()
            )));
        }
        None => {
            return Err(input(format!(
                "{}: missing key kind (\"spheres\" or \"seabed\")",
                path.display()
            )));
        }
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    let mut hasher = Sha256::new();
    hasher.update(text.as_bytes());
    let mut clock = None;
    let spec = match kind.as_str() {
        "spheres" => {
            let file: SpheresFile =
                toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
            ScenarioSpec::Spheres(file.into_spec(stem))
        }
        "seabed" if sea_level_datum(path, &table)? => {
            let mut file: SeaFile =
                toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
            let rel = file.terrain.as_deref().ok_or_else(|| {
                input(format!(
                    "{}: datum = \"sea-level\" needs terrain = \"FILE.asc\" (an ESRI ASCII grid) or \"FILE.nc\" (CF-NetCDF)",
                    path.display()
                ))
            })?;
            let terrain_path = path.parent().unwrap_or(Path::new(".")).join(rel);
            let keys = file.currents_keys(max_memory_bytes, departure_override);
            if let Some(departure) = departure_override {
                // A replaced departure is part of what the scenario is.
                hasher.update(format!("\0departure\0{departure}").as_bytes());
            }
            let (grid, currents, found) =
                scenario_currents::sea_inputs(path, &text, &terrain_path, keys, &mut hasher)?;
            clock = found;
            ScenarioSpec::Sea(file.into_spec(path, stem, grid, currents)?)
        }
        "seabed" => {
            let file: SeabedFile =
                toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
            if file.synthetic.is_some() && file.terrain.is_some() {
                return Err(input(format!(
                    "{}: synthetic and terrain are both given; a seabed is either synthetic (synthetic = …) or read from a file (terrain = \"FILE\"): remove one",
                    path.display()
                )));
            }
            let terrain = match &file.terrain {
                Some(rel) => {
                    let terrain_path = path.parent().unwrap_or(Path::new(".")).join(rel);
                    let (terrain, bytes) = read_terrain(&terrain_path)?;
                    hasher.update(b"\0terrain\0");
                    hasher.update(&bytes);
                    Some(terrain)
                }
                None => None,
            };
            if let Some(synthetic) = file.synthetic {
                check_synthetic(path, &text, synthetic.size, max_memory_bytes)?;
            }
            ScenarioSpec::Seabed(file.into_spec(stem, terrain))
        }
        other => {
            return Err(input(format!(
                "{}: kind = \"{other}\" must be \"spheres\" or \"seabed\"",
                path.display()
            )));
        }
    };
    check_name("scenario name", spec.name())
        .map_err(|e| input(format!("{}: {e}", path.display())))?;
    Ok(LoadedScenario {
        spec,
        digest: Some(hex(&hasher.finalize())),
        clock,
    })
}

/// Whether a seabed file uses `datum = "sea-level"`; map-coordinate endpoints need it.
fn sea_level_datum(path: &Path, table: &toml::Table) -> Result<bool> {
    let sea = match table.get("datum") {
        None => false,
        Some(toml::Value::String(d)) if d == "sea-level" => true,
        Some(other) => {
            return Err(input(format!(
                "{}: datum = {other} must be \"sea-level\" (or absent: heights above the deepest cell)",
                path.display()
            )));
        }
    };
    if !sea {
        for key in ["start", "goal"] {
            if matches!(table.get(key), Some(toml::Value::Table(_))) {
                return Err(input(format!(
                    "{}: {key} = {{ east, north, depth_m }} needs datum = \"sea-level\"",
                    path.display()
                )));
            }
        }
    }
    Ok(sea)
}

/// Lower-case hex of bytes.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Reads a terrain table: ESRI ASCII grid for `.asc`, else a CSV matrix. Returns the raw bytes too.
pub fn read_terrain(path: &Path) -> Result<(Terrain, Vec<u8>)> {
    crate::support::fsutil::check_input_file(path)?;
    let bytes = std::fs::read(path).map_err(bad_input_in(format!(
        "cannot read terrain file {}",
        path.display()
    )))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| input(format!("terrain file {}: not UTF-8 text", path.display())))?;
    let is_asc = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("asc"));
    let parsed = if is_asc {
        parse_esri_ascii(text)
    } else {
        parse_csv_matrix(text)
    };
    let terrain = parsed.map_err(bad_input_in(format!("terrain file {}", path.display())))?;
    Ok((terrain, bytes))
}

/// Replaces the terrain of a seabed scenario (`--terrain FILE`).
pub fn replace_terrain(loaded: &mut LoadedScenario, path: &Path) -> Result<()> {
    let ScenarioSpec::Seabed(spec) = &mut loaded.spec else {
        return Err(input(format!(
            "--terrain {}: scenario {} is not a seabed read from a table (spheres, or datum = \"sea-level\": set its terrain key)",
            path.display(),
            loaded.spec.name()
        )));
    };
    let (terrain, bytes) = read_terrain(path)?;
    spec.terrain = terrain;
    let misfits = fields_off_the_terrain(spec);
    if !misfits.is_empty() {
        return Err(input(format!(
            "--terrain {}: the terrain is {} × {} (rows × columns); these fields of scenario {} do not fit it: {}; give a scenario file written for this terrain (see experiments/scenarios/demo-seabed.toml)",
            path.display(),
            spec.terrain.rows(),
            spec.terrain.cols(),
            spec.name,
            misfits.join("; ")
        )));
    }
    let mut hasher = Sha256::new();
    hasher.update(
        loaded
            .digest
            .as_deref()
            .unwrap_or(spec.name.as_str())
            .as_bytes(),
    );
    hasher.update(b"\0terrain\0");
    hasher.update(&bytes);
    loaded.digest = Some(hex(&hasher.finalize()));
    Ok(())
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereEntry {
    centre: Exact<f64, 3>,
    radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpheresFile {
    #[allow(dead_code)]
    kind: String,
    name: Option<String>,
    half_width: Option<f64>,
    divisions: Option<usize>,
    length: Option<f64>,
    segments: Option<usize>,
    spheres: Option<Vec<SphereEntry>>,
    margin: Option<f64>,
    start: Option<Exact<usize, 2>>,
    goal: Option<Exact<usize, 2>>,
    step_limit: Option<usize>,
    max_heading_deg: Option<f64>,
    max_pitch_deg: Option<f64>,
    max_turn_deg: Option<f64>,
}

impl SpheresFile {
    fn into_spec(self, stem: String) -> SphereSpec {
        let paper = SphereSpec::paper();
        SphereSpec {
            name: self.name.unwrap_or(stem),
            half_width: self.half_width.unwrap_or(paper.half_width),
            divisions: self.divisions.unwrap_or(paper.divisions),
            length: self.length.unwrap_or(paper.length),
            segments: self.segments.unwrap_or(paper.segments),
            spheres: match self.spheres {
                Some(list) => list
                    .into_iter()
                    .map(|s| Sphere {
                        centre: nalgebra::Vector3::new(s.centre.0[0], s.centre.0[1], s.centre.0[2]),
                        radius: s.radius,
                    })
                    .collect(),
                None => paper.spheres,
            },
            margin: self.margin.unwrap_or(paper.margin),
            start: self.start.map_or(paper.start, Into::into),
            goal: self.goal.map_or(paper.goal, Into::into),
            step_limit: self.step_limit.or(paper.step_limit),
            limits: VehicleLimits {
                max_heading_deg: self.max_heading_deg,
                max_pitch_deg: self.max_pitch_deg,
                max_turn_deg: self.max_turn_deg,
            },
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeabedFile {
    #[allow(dead_code)]
    kind: String,
    name: Option<String>,
    terrain: Option<String>,
    orientation: Option<TableOrientation>,
    cell_km: Option<f64>,
    level_m: Option<f64>,
    lateral_range: Option<Exact<usize, 2>>,
    level_range: Option<Exact<usize, 2>>,
    start: Option<Exact<usize, 3>>,
    goal: Option<Exact<usize, 3>>,
    clearance_m: Option<f64>,
    step_limit: Option<usize>,
    objective: Option<Objective>,
    segment_test: Option<bool>,
    final_jump_unchecked: Option<bool>,
    max_heading_deg: Option<f64>,
    max_pitch_deg: Option<f64>,
    max_turn_deg: Option<f64>,
    /// `[planes, lateral, levels]` (the smooth synthetic seabed of the size benchmarks,
    /// [`SeabedSpec::synthetic`]) or `{ size, relief, seed }` ([`SeabedSpec::synthetic_relief`])
    /// replaces the book terrain and its defaults.
    synthetic: Option<SyntheticKey>,
}

impl SeabedFile {
    fn into_spec(self, stem: String, terrain: Option<Terrain>) -> SeabedSpec {
        let orientation = self.orientation.unwrap_or(TableOrientation::RowIsTravel);
        let paper = match self.synthetic {
            Some(SyntheticKey {
                size: [planes, lateral, levels],
                relief,
            }) => SeabedSpec {
                orientation,
                ..SeabedSpec::synthetic_relief(planes, lateral, levels, relief, VehicleLimits::NONE)
            },
            None => SeabedSpec::paper(orientation),
        };
        SeabedSpec {
            name: self.name.unwrap_or(stem),
            terrain: terrain.unwrap_or(paper.terrain),
            orientation,
            cell_km: self.cell_km.unwrap_or(paper.cell_km),
            level_m: self.level_m.unwrap_or(paper.level_m),
            lateral_range: self.lateral_range.map_or(paper.lateral_range, Into::into),
            level_range: self.level_range.map_or(paper.level_range, Into::into),
            start: self.start.map_or(paper.start, Into::into),
            goal: self.goal.map_or(paper.goal, Into::into),
            clearance_m: self.clearance_m.unwrap_or(paper.clearance_m),
            step_limit: self.step_limit.or(paper.step_limit),
            objective: self.objective.unwrap_or(paper.objective),
            segment_test: self.segment_test.unwrap_or(paper.segment_test),
            final_jump_unchecked: self
                .final_jump_unchecked
                .unwrap_or(paper.final_jump_unchecked),
            limits: VehicleLimits {
                max_heading_deg: self.max_heading_deg,
                max_pitch_deg: self.max_pitch_deg,
                max_turn_deg: self.max_turn_deg,
            },
        }
    }
}

/// A start or goal of a sea-level seabed, in the grid's map coordinates.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapPoint {
    east: f64,
    north: f64,
    depth_m: f64,
}

impl From<MapPoint> for SeaPoint {
    fn from(p: MapPoint) -> Self {
        SeaPoint {
            east: p.east,
            north: p.north,
            depth_m: p.depth_m,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum CellUnitsKey {
    Metres,
    Degrees,
}

/// A seabed with `datum = "sea-level"`: elevations in metres, planes along start→goal.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeaFile {
    #[allow(dead_code)]
    kind: String,
    #[allow(dead_code)]
    datum: String,
    name: Option<String>,
    terrain: Option<String>,
    cell_units: Option<CellUnitsKey>,
    start: Option<MapPoint>,
    goal: Option<MapPoint>,
    depth_m: Option<Exact<f64, 2>>,
    level_m: Option<f64>,
    plane_spacing_m: Option<f64>,
    lateral_spacing_m: Option<f64>,
    corridor_m: Option<f64>,
    clearance_m: Option<f64>,
    max_heading_deg: Option<f64>,
    max_pitch_deg: Option<f64>,
    max_turn_deg: Option<f64>,
    currents: Option<scenario_currents::CurrentsKey>,
    objective: Option<scenario_currents::ObjectiveKey>,
    speed_mps: Option<f64>,
    current_samples: Option<usize>,
    speeds_mps: Option<Vec<f64>>,
    hotel_w: Option<f64>,
    drag_w: Option<f64>,
    battery_wh: Option<f64>,
    /// The projected CRS of the grid's metres (route files, `input::georef`).
    crs: Option<String>,
}

impl SeaFile {
    fn currents_keys(
        &mut self,
        max_memory_bytes: u64,
        departure_override: Option<f64>,
    ) -> scenario_currents::CurrentsKeys {
        let (window, longest_path_m) = self.reach();
        scenario_currents::CurrentsKeys {
            currents: self.currents.take(),
            objective: self.objective,
            speed_mps: self.speed_mps,
            current_samples: self.current_samples,
            speeds_mps: self.speeds_mps.take(),
            hotel_w: self.hotel_w,
            drag_w: self.drag_w,
            battery_wh: self.battery_wh,
            window,
            longest_path_m,
            max_memory_bytes,
            departure_override,
        }
    }

    /// What bounds the read of currents that change with time, from the frame's keys alone
    /// (before the terrain is read): the box of the corridor around the start → goal line on
    /// the map, and the longest path its lattice can hold, each segment as long as the plane
    /// spacing, the corridor's width (or the heading limit) and the depth range (or the pitch
    /// limit) allow; infinite when a key it needs is missing (then every step to the end of
    /// the file is read).
    fn reach(&self) -> (Option<MapWindow>, f64) {
        let (Some(start), Some(goal), Some(corridor)) = (&self.start, &self.goal, self.corridor_m)
        else {
            return (None, f64::INFINITY);
        };
        if matches!(self.cell_units, Some(CellUnitsKey::Degrees)) {
            return (None, f64::INFINITY);
        }
        let corridor = corridor.max(0.0);
        let window = MapWindow {
            west: start.east.min(goal.east) - corridor,
            east: start.east.max(goal.east) + corridor,
            south: start.north.min(goal.north) - corridor,
            north: start.north.max(goal.north) + corridor,
        };
        let length = (goal.east - start.east).hypot(goal.north - start.north);
        let longest = match self.plane_spacing_m {
            Some(requested) if requested > 0.0 && length > 0.0 => {
                let n = ((length / requested) * (1.0 - 1e-12)).ceil().max(1.0);
                let s = length / n;
                let mut dy = 2.0 * corridor;
                if let Some(h) = self.max_heading_deg.filter(|h| *h < 90.0) {
                    dy = dy.min(s * h.to_radians().tan());
                }
                let mut dz = self
                    .depth_m
                    .as_ref()
                    .map_or(f64::INFINITY, |d| (d.0[1] - d.0[0]).abs());
                if let Some(p) = self.max_pitch_deg.filter(|p| *p < 90.0) {
                    dz = dz.min(s.hypot(dy) * p.to_radians().tan());
                }
                n * (s * s + dy * dy + dz * dz).sqrt()
            }
            _ => f64::INFINITY,
        };
        (Some(window), longest)
    }

    fn into_spec(
        self,
        path: &Path,
        stem: String,
        grid: GeoGrid,
        currents: Option<TimeObjective>,
    ) -> Result<SeaSpec> {
        let missing = |key: &str, form: &str| {
            input(format!(
                "{}: datum = \"sea-level\" needs {key} = {form}",
                path.display()
            ))
        };
        let start = self
            .start
            .ok_or_else(|| missing("start", "{ east = E, north = N, depth_m = D }"))?;
        let goal = self
            .goal
            .ok_or_else(|| missing("goal", "{ east = E, north = N, depth_m = D }"))?;
        let depth_m = self
            .depth_m
            .ok_or_else(|| missing("depth_m", "[min, max]"))?
            .0;
        let level_m = self.level_m.ok_or_else(|| missing("level_m", "metres"))?;
        let corridor_m = self
            .corridor_m
            .ok_or_else(|| missing("corridor_m", "metres"))?;
        if let Some(text) = &self.crs {
            crate::input::crs::Crs::parse(text)
                .map_err(|e| input(format!("{}: crs = \"{text}\": {e}", path.display())))?;
        }
        let cell_units = match self.cell_units {
            Some(CellUnitsKey::Degrees) => CellUnits::Degrees,
            Some(CellUnitsKey::Metres) | None => CellUnits::Metres,
        };
        let lateral_spacing_m = match self.lateral_spacing_m {
            Some(v) => v,
            None => {
                let p = grid.placement;
                let (east, north) = match cell_units {
                    CellUnits::Metres => (p.dx, p.dy),
                    // The mean cell size: the frame's default plane spacing too.
                    CellUnits::Degrees => acs3d_engine::sea::SeaGrid::new(&grid, cell_units)
                        .map(|g| g.spacing_m())
                        .map_err(|e| input(format!("{}: {e}", path.display())))?,
                };
                0.5 * (east + north)
            }
        };
        Ok(SeaSpec {
            name: self.name.unwrap_or(stem),
            grid,
            cell_units,
            frame: FrameSpec {
                start: start.into(),
                goal: goal.into(),
                depth_m,
                level_m,
                plane_spacing_m: self.plane_spacing_m,
                lateral_spacing_m,
                corridor_m,
                clearance_m: self.clearance_m.unwrap_or(0.0),
            },
            limits: VehicleLimits {
                max_heading_deg: self.max_heading_deg,
                max_pitch_deg: self.max_pitch_deg,
                max_turn_deg: self.max_turn_deg,
            },
            currents,
        })
    }
}

#[path = "scenario_file_checks.rs"]
mod checks;
#[path = "scenario_file_fit.rs"]
mod fit;
pub use checks::locate_field;
use checks::refuse_run_parameters;
use fit::fields_off_the_terrain;
