//! CF-NetCDF current files: u and v found by `standard_name`, projection axes in metres, a
//! depth axis, packed values decoded, one time step chosen (the result is an engine
//! [`CurrentField`]) or, for currents that change with time, the steps a departure needs
//! (`series.rs`).
//!
//! NetCDF-3 classic and NetCDF-4 (HDF5) are both read by the pure-Rust `netcdf-reader` crate,
//! so the default build needs no system library (docs/currents.md says why this reader). The
//! CF decoding (which variable, which axis, masking and unpacking) is done here, on the raw
//! stored numbers, so that its rules are ours and tested against an independent reader.
//!
//! Files on disk are opened, never read whole (classic: memory-mapped; NetCDF-4: by byte
//! ranges), and what a read will hold is estimated from the header (the dimensions of what is
//! read) and refused above `--max-memory` before any value is decoded (issue 30: a small file
//! declaring huge variables was once decoded whole first).

mod attributes;
mod axes;
mod grid_mapping;
mod reader;
mod sea_floor;
mod series;
#[cfg(test)]
mod tests;
mod time;

use reader::Reader;

use std::path::Path;

use acs3d_engine::currents::{CurrentError, CurrentField};
use netcdf_reader::{NcFile, NcSliceInfo, NcSliceInfoElem, NcVariable};
use thiserror::Error;

use axes::{Axis, AxisKind};
pub use grid_mapping::{MappingAttribute, sea_floor_grid_mapping};
pub use sea_floor::{
    SEA_FLOOR_STANDARD_NAME, decode_sea_floor, read_sea_floor, read_sea_floor_within,
};
pub use series::{MapWindow, Series, SeriesRequest, read_series};
pub use time::{format_iso8601, parse_iso8601};

/// CF standard names of the horizontal current components along the grid's x and y axes.
pub const U_STANDARD_NAME: &str = "x_sea_water_velocity";
pub const V_STANDARD_NAME: &str = "y_sea_water_velocity";
/// Geographic alternatives, accepted when the grid is a projection whose x is east.
const U_EASTWARD: &str = "eastward_sea_water_velocity";
const V_NORTHWARD: &str = "northward_sea_water_velocity";

/// Which time step to take: by index along the time axis or by an ISO 8601 instant that must
/// be one of the file's times (to the second).
#[derive(Debug, Clone, PartialEq)]
pub enum TimeSelector {
    Index(usize),
    Iso(String),
}

/// What to read from a currents file; the variable names override the `standard_name` search.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentsRequest {
    pub time: TimeSelector,
    pub u_name: Option<String>,
    pub v_name: Option<String>,
}

impl Default for CurrentsRequest {
    fn default() -> Self {
        Self {
            time: TimeSelector::Index(0),
            u_name: None,
            v_name: None,
        }
    }
}

/// A decoded current field and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Currents {
    pub field: CurrentField,
    /// The names of the u and v variables read.
    pub u_name: String,
    pub v_name: String,
    /// The time step taken and its time in seconds since 1970-01-01Z (`None`: no time axis).
    pub time_index: usize,
    pub time_s: Option<f64>,
}

/// What a currents file can be refused for; each message is one line naming the file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CfError {
    #[error("NetCDF file {path}: cannot read it: {message}")]
    Read { path: String, message: String },
    #[error("NetCDF file {path}: not a NetCDF file ({message})")]
    NotNetcdf { path: String, message: String },
    #[error(
        "NetCDF file {path}: no variable has standard_name {standard_name} (name the variable with {key})"
    )]
    NoStandardName {
        path: String,
        standard_name: &'static str,
        key: &'static str,
    },
    #[error("NetCDF file {path}: no variable named {name}")]
    NoVariable { path: String, name: String },
    #[error("NetCDF file {path}: variable {variable}: {message}")]
    Variable {
        path: String,
        variable: String,
        message: String,
    },
    #[error(
        "NetCDF file {path}: axis {variable} is geographic ({units}); currents need projection coordinates in metres"
    )]
    Degrees {
        path: String,
        variable: String,
        units: String,
    },
    #[error("NetCDF file {path}: time index {index} is outside the file's {count} time steps")]
    TimeIndex {
        path: String,
        index: usize,
        count: usize,
    },
    #[error(
        "NetCDF file {path}: time {requested} is not one of the file's {count} times ({first} … {last})"
    )]
    TimeNotInFile {
        path: String,
        requested: String,
        count: usize,
        first: String,
        last: String,
    },
    #[error("NetCDF file {path}: time '{text}': {reason}")]
    BadTime {
        path: String,
        text: String,
        reason: String,
    },
    #[error("NetCDF file {path}: {source}")]
    Field { path: String, source: CurrentError },
    /// Currents that change with time (`departure`): what the file's times or grid refuse.
    #[error("NetCDF file {path}: {message}")]
    Series { path: String, message: String },
    /// A signal (Ctrl-C, SIGTERM) stopped the read: not bad input (exit 130).
    #[error("NetCDF file {path}: {message}")]
    Interrupted { path: String, message: String },
    /// What a read would hold, estimated from the header, is above the memory limit.
    #[error(
        "NetCDF file {path}: reading {what} needs an estimated {} ({detail}), above --max-memory {}",
        mib(*bytes),
        mib(*limit)
    )]
    Memory {
        path: String,
        what: String,
        bytes: u64,
        detail: String,
        limit: u64,
    },
}

/// A byte count in MiB with one decimal, for the memory refusals.
fn mib(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / (1u64 << 20) as f64)
}

/// Bytes each value read holds at once: the reader's array (f64), our copy and the reordered
/// value (one current component; the other's finished values are held beside it).
const BYTES_PER_VALUE_READ: u64 = 3 * 8;

/// Opens a NetCDF file on disk without reading it whole.
fn open(path: &Path) -> Result<NcFile, CfError> {
    // A file that cannot be read is said as such, not as "not a NetCDF file".
    if let Err(e) = std::fs::File::open(path) {
        return Err(CfError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        });
    }
    NcFile::open(path).map_err(|e| CfError::NotNetcdf {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Reads a currents file from disk (see [`decode_currents`]), without a memory limit.
pub fn read_currents(path: &Path, request: &CurrentsRequest) -> Result<Currents, CfError> {
    read_currents_within(path, request, u64::MAX)
}

/// Reads one time step of a currents file on disk, refused from the header when what it holds
/// while decoded (u and v of the whole grid at that step, and the axes) is estimated above
/// `max_memory_bytes`.
pub fn read_currents_within(
    path: &Path,
    request: &CurrentsRequest,
    max_memory_bytes: u64,
) -> Result<Currents, CfError> {
    let shown = path.display().to_string();
    let file = open(path)?;
    currents_of(&shown, &file, request, max_memory_bytes)
}

/// Decodes the bytes of a CF-NetCDF file (`path` only names it in messages).
pub fn decode_currents(
    path: &str,
    bytes: &[u8],
    request: &CurrentsRequest,
) -> Result<Currents, CfError> {
    let file = NcFile::from_bytes(bytes).map_err(|e| CfError::NotNetcdf {
        path: path.to_string(),
        message: e.to_string(),
    })?;
    currents_of(path, &file, request, u64::MAX)
}

/// One time step of the currents of an open file.
fn currents_of(
    path: &str,
    file: &NcFile,
    request: &CurrentsRequest,
    max_memory_bytes: u64,
) -> Result<Currents, CfError> {
    let reader = Reader { path, file };
    let (u, v) = reader.velocities(request.u_name.as_deref(), request.v_name.as_deref())?;
    let step = reader.values_per_step(u)?;
    reader.check_memory(
        "one time step of its currents",
        reader
            .axes_bytes(u)
            .saturating_add((2 * step).saturating_mul(BYTES_PER_VALUE_READ)),
        format!("u and v: {step} values each, {}", reader.shape(u)),
        max_memory_bytes,
    )?;
    let dims = reader.shared_dimensions(u, v)?;
    let (time_index, time_s) = reader.time_step(dims.time.as_ref(), &request.time)?;
    let [x, y] = [&dims.x, &dims.y];
    let depth = dims.depth.as_ref();
    let nz = depth.map_or(1, |d| d.values.len());
    let (nx, ny) = (x.values.len(), y.values.len());
    let mut components = Vec::new();
    for var in [u, v] {
        let time = dims.time.is_some().then_some(time_index);
        let raw = reader.slab(var, time, nx * ny * nz)?;
        let decode = reader.decoder(var, metres_per_second, "a speed in m/s or cm/s")?;
        // Reorder to increasing x, y and depth: the file's order may run either way.
        let mut out = vec![f64::NAN; nx * ny * nz];
        for k in 0..nz {
            let fk = depth.map_or(k, |d| d.file_index(k));
            for j in 0..ny {
                let fj = y.file_index(j);
                for i in 0..nx {
                    let fi = x.file_index(i);
                    out[(k * ny + j) * nx + i] = decode.apply(raw[(fk * ny + fj) * nx + fi]);
                }
            }
        }
        components.push(out);
    }
    let v_values = components.pop().unwrap_or_default();
    let u_values = components.pop().unwrap_or_default();
    let depths = depth.map_or_else(|| vec![0.0], |d| d.sorted());
    let field = CurrentField::new(x.sorted(), y.sorted(), depths, u_values, v_values).map_err(
        |source| CfError::Field {
            path: path.to_string(),
            source,
        },
    )?;
    Ok(Currents {
        field,
        u_name: u.name().to_string(),
        v_name: v.name().to_string(),
        time_index,
        time_s,
    })
}

/// The axes of a current variable: x and y always, depth and time when it has them.
struct Dimensions {
    x: Axis,
    y: Axis,
    depth: Option<Axis>,
    time: Option<Axis>,
}

/// m/s per unit of a speed unit, `None` if it is not one we take.
fn metres_per_second(units: &str) -> Option<f64> {
    match units {
        "m/s" | "m s-1" | "m s^-1" | "m.s-1" | "meter second-1" | "meters second-1"
        | "metre second-1" | "metres second-1" | "meter/second" | "meters/second" => Some(1.0),
        "cm/s" | "cm s-1" | "cm.s-1" | "centimeter second-1" => Some(0.01),
        _ => None,
    }
}

/// How stored numbers become m/s (or metres): masked raw values, then scale, offset and unit.
struct Decoder {
    fill: Vec<f64>,
    valid: (f64, f64),
    scale: f64,
    offset: f64,
    unit_factor: f64,
}

impl Decoder {
    /// CF order: a raw value equal to a fill or missing value, or outside the valid range, is
    /// missing; others are unpacked as raw · scale_factor + add_offset.
    fn apply(&self, raw: f64) -> f64 {
        if raw.is_nan() || self.fill.contains(&raw) || raw < self.valid.0 || raw > self.valid.1 {
            f64::NAN
        } else {
            (raw * self.scale + self.offset) * self.unit_factor
        }
    }
}

fn attribute_text(var: &NcVariable, name: &str) -> Option<String> {
    var.attribute(name)
        .and_then(|a| a.value.as_string())
        .map(|s| s.trim().to_string())
}

fn attribute_number(var: &NcVariable, name: &str) -> Option<f64> {
    var.attribute(name).and_then(|a| a.value.as_f64())
}
