//! Where a sea-level scenario's points lie on the Earth, for route files: a geographic grid
//! (`cell_units = "degrees"`) is in longitude and latitude already; a CF-NetCDF sea floor is
//! placed by its `grid_mapping`; an ESRI ASCII grid in metres by the scenario key
//! `crs = "EPSG:…"`; without one the frame has local metres only. Also what a route file says
//! besides its points: the departure time under currents and the vehicle's speed.

use std::path::Path;

use acs3d_engine::ScenarioSpec;
use acs3d_engine::sea::{CellUnits, SeaGrid};
use anyhow::Result;

use crate::input::crs::{CfValue, Crs};
use crate::input::currents_file::{
    CurrentsRequest, TimeSelector, parse_iso8601, read_currents, sea_floor_grid_mapping,
};
use crate::support::error::input;

/// How a frame's map coordinates become longitude and latitude.
#[derive(Debug, Clone)]
pub enum Georef {
    /// Longitude east and latitude north already.
    Geographic,
    /// Metres of a projected CRS.
    Projected(Box<Crs>),
    /// Metres that no key places on the Earth: `why` says which key would.
    Local { why: String },
}

/// A sea-level scenario's frame as route files need it.
#[derive(Debug, Clone)]
pub struct RouteFrame {
    pub scenario: String,
    pub georef: Georef,
    grid: SeaGrid,
    /// Seconds since the epoch of the currents' time step (the departure), under currents.
    pub departure_s: Option<f64>,
    pub speed_mps: Option<f64>,
}

fn number(value: &toml::Value) -> Option<f64> {
    value
        .as_float()
        .or_else(|| value.as_integer().map(|i| i as f64))
}

impl RouteFrame {
    /// The frame of `spec`, read from its scenario file `file` (`None`: a built-in scenario).
    /// Refused in one line for a scenario that is not a sea-level seabed, and for a `crs` key
    /// or `grid_mapping` that is not a CRS.
    pub fn of(file: Option<&Path>, spec: &ScenarioSpec) -> Result<RouteFrame> {
        let ScenarioSpec::Sea(sea) = spec else {
            return Err(input(format!(
                "scenario {}: route files need a sea-level seabed (kind = \"seabed\", datum = \"sea-level\"), whose points are map coordinates in metres or degrees",
                spec.name()
            )));
        };
        let grid = SeaGrid::new(&sea.grid, sea.cell_units)
            .map_err(|e| input(format!("scenario {}: {e}", sea.name)))?;
        let speed_mps = sea.currents.as_ref().map(|t| t.cost.speed_mps());
        let mut frame = RouteFrame {
            scenario: sea.name.clone(),
            georef: Georef::Geographic,
            grid,
            departure_s: None,
            speed_mps,
        };
        let Some(file) = file else {
            if sea.cell_units != CellUnits::Degrees {
                frame.georef = Georef::Local {
                    why: "a built-in scenario in metres has no CRS".into(),
                };
            }
            return Ok(frame);
        };
        let shown = file.display();
        let text = std::fs::read_to_string(file)
            .map_err(|e| input(format!("cannot read scenario file {shown}: {e}")))?;
        let table: toml::Table =
            toml::from_str(&text).map_err(|e| input(format!("{shown}: {e}")))?;
        let dir = file.parent().unwrap_or(Path::new("."));
        let crs_key = table.get("crs").map(|v| v.as_str().map(str::to_string));
        let terrain = table.get("terrain").and_then(|v| v.as_str()).unwrap_or("");
        let netcdf = terrain.to_ascii_lowercase().ends_with(".nc");
        frame.georef = match (sea.cell_units, crs_key) {
            (_, Some(None)) => {
                return Err(input(format!(
                    "{shown}: crs must be a string such as \"EPSG:32610\""
                )));
            }
            (CellUnits::Degrees, Some(Some(_))) => {
                return Err(input(format!(
                    "{shown}: crs: a geographic grid (cell_units = \"degrees\") is in longitude and latitude already; remove the key"
                )));
            }
            (CellUnits::Degrees, None) => Georef::Geographic,
            (CellUnits::Metres, Some(Some(text))) => Georef::Projected(Box::new(
                Crs::parse(&text).map_err(|e| input(format!("{shown}: crs = \"{text}\": {e}")))?,
            )),
            (CellUnits::Metres, None) if netcdf => {
                let path = dir.join(terrain);
                match sea_floor_grid_mapping(&path).map_err(|e| input(e.to_string()))? {
                    Some((name, attributes)) => {
                        let get = |key: &str| {
                            attributes.iter().find(|a| a.name == key).and_then(|a| {
                                match (&a.text, &a.numbers) {
                                    (Some(t), _) => Some(CfValue::Text(t.clone())),
                                    (None, Some(n)) => Some(CfValue::Numbers(n.clone())),
                                    _ => None,
                                }
                            })
                        };
                        let crs = Crs::from_cf(&name, &get)
                            .map_err(|e| input(format!("terrain file {}: {e}", path.display())))?;
                        Georef::Projected(Box::new(crs))
                    }
                    None => Georef::Local {
                        why: format!(
                            "its sea floor in {} has no grid_mapping; add crs = \"EPSG:…\" (the grid's projected CRS) to {shown}",
                            path.display()
                        ),
                    },
                }
            }
            (CellUnits::Metres, None) => Georef::Local {
                why: format!(
                    "add crs = \"EPSG:…\" to {shown}: the EPSG code of the projected CRS of its grid's metres (e.g. EPSG:32610 for WGS 84 / UTM zone 10N)"
                ),
            },
        };
        if sea.currents.is_some()
            && let Some(currents) = table.get("currents").and_then(|v| v.as_table())
        {
            let path = dir.join(currents.get("file").and_then(|v| v.as_str()).unwrap_or(""));
            // Currents that change with time start their clock at the departure (not at a time
            // step of the file, which reading step 0 once gave).
            if let Some(text) = currents.get("departure").and_then(|v| v.as_str()) {
                frame.departure_s = Some(parse_iso8601(text).map_err(|reason| {
                    input(format!("{shown}: currents departure '{text}': {reason}"))
                })?);
                return Ok(frame);
            }
            let time = match currents.get("time") {
                Some(toml::Value::String(s)) => TimeSelector::Iso(s.clone()),
                Some(v) => TimeSelector::Index(number(v).unwrap_or(0.0) as usize),
                None => TimeSelector::Index(0),
            };
            let name = |key: &str| {
                currents
                    .get(key)
                    .and_then(|v| v.as_str())
                    .map(str::to_string)
            };
            let request = CurrentsRequest {
                time,
                u_name: name("u"),
                v_name: name("v"),
            };
            frame.departure_s = read_currents(&path, &request)
                .map_err(|e| input(e.to_string()))?
                .time_s;
        }
        Ok(frame)
    }

    /// Longitude and latitude (WGS 84) of a map point; `Ok(None)` in a local frame; `Err` (one
    /// line) outside the CRS's valid area.
    pub fn lon_lat(&self, east: f64, north: f64) -> Result<Option<(f64, f64)>, String> {
        match &self.georef {
            Georef::Geographic => Ok(Some((east, north))),
            Georef::Projected(crs) => crs.to_wgs84(east, north).map(Some),
            Georef::Local { .. } => Ok(None),
        }
    }

    /// Metres east and north of `origin` (map coordinates) in the scenario frame.
    pub fn local_m(&self, (east, north): (f64, f64), origin: (f64, f64)) -> (f64, f64) {
        let (x, y) = self.grid.to_metres(east, north);
        let (x0, y0) = self.grid.to_metres(origin.0, origin.1);
        (x - x0, y - y0)
    }

    /// What the local metres are, for a file's comment.
    pub fn describe_metres(&self) -> String {
        match &self.georef {
            Georef::Geographic => "metres of the geographic grid mapped equirectangularly at its centre latitude, as the planner measures them".into(),
            Georef::Projected(crs) => format!("the grid's own metres, crs {}", crs.label()),
            Georef::Local { .. } => "the grid's own metres; the scenario gives no CRS".into(),
        }
    }

    /// Refuses a geographic format in a local frame, in one line naming the key to add.
    pub fn require_wgs84(&self, what: &str) -> Result<()> {
        match &self.georef {
            Georef::Local { why } => Err(input(format!(
                "{what}: scenario {} has no CRS, so its points have no longitude and latitude: {why} (the moos format writes local metres without one)",
                self.scenario
            ))),
            _ => Ok(()),
        }
    }
}
