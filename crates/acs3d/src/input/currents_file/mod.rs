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
mod sea_floor;
mod series;
#[cfg(test)]
mod tests;
mod time;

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

struct Reader<'a> {
    path: &'a str,
    file: &'a NcFile,
}

fn attribute_text(var: &NcVariable, name: &str) -> Option<String> {
    var.attribute(name)
        .and_then(|a| a.value.as_string())
        .map(|s| s.trim().to_string())
}

fn attribute_number(var: &NcVariable, name: &str) -> Option<f64> {
    var.attribute(name).and_then(|a| a.value.as_f64())
}

impl Reader<'_> {
    /// The coordinate variable of a dimension of `var` (1-D, on that dimension), if any.
    fn coordinate(&self, dim: &str) -> Result<Option<&NcVariable>, CfError> {
        Ok(self.variables()?.iter().find(|c| {
            c.name() == dim && c.dimensions().len() == 1 && c.dimensions()[0].name == dim
        }))
    }

    /// Bytes the axes of `var` hold once read, from the header: each coordinate variable read
    /// whole, with its values and their sorted copy.
    fn axes_bytes(&self, var: &NcVariable) -> u64 {
        var.dimensions()
            .iter()
            .map(|d| d.size)
            .fold(0u64, |sum, n| sum.saturating_add(n.saturating_mul(3 * 8)))
    }

    /// How many values of `var` one time step holds, from the header: the product of its
    /// dimensions but a leading time axis (a coordinate that says it is time, as
    /// [`Axis::classify`] reads it; all of them without one).
    fn values_per_step(&self, var: &NcVariable) -> Result<u64, CfError> {
        let dims = var.dimensions();
        let timed = match dims.first() {
            Some(first) if dims.len() > 2 => {
                self.coordinate(&first.name)?.is_some_and(axes::says_time)
            }
            _ => false,
        };
        Ok(dims
            .iter()
            .skip(usize::from(timed))
            .fold(1u64, |n, d| n.saturating_mul(d.size)))
    }

    /// `var`'s dimensions as the header gives them (`time 2 × y 4 × x 100000000`).
    fn shape(&self, var: &NcVariable) -> String {
        var.dimensions()
            .iter()
            .map(|d| format!("{} {}", d.name, d.size))
            .collect::<Vec<_>>()
            .join(" × ")
    }

    /// Refuses a read estimated (from the header) to hold more than `limit` bytes.
    fn check_memory(
        &self,
        what: &str,
        bytes: u64,
        detail: String,
        limit: u64,
    ) -> Result<(), CfError> {
        if bytes <= limit {
            return Ok(());
        }
        Err(CfError::Memory {
            path: self.path.to_string(),
            what: what.to_string(),
            bytes,
            detail,
            limit,
        })
    }

    fn variable_error(&self, var: &NcVariable, message: String) -> CfError {
        CfError::Variable {
            path: self.path.to_string(),
            variable: var.name().to_string(),
            message,
        }
    }

    fn variables(&self) -> Result<&[NcVariable], CfError> {
        self.file.variables().map_err(|e| CfError::NotNetcdf {
            path: self.path.to_string(),
            message: e.to_string(),
        })
    }

    /// The eastward and northward velocities: named, else found by standard name.
    fn velocities(
        &self,
        u_name: Option<&str>,
        v_name: Option<&str>,
    ) -> Result<(&NcVariable, &NcVariable), CfError> {
        let u = self.find(u_name, &[U_STANDARD_NAME, U_EASTWARD], "u")?;
        let v = self.find(v_name, &[V_STANDARD_NAME, V_NORTHWARD], "v")?;
        Ok((u, v))
    }

    /// The dimensions of `u` (their coordinate axes read), which `v` must share.
    fn shared_dimensions(&self, u: &NcVariable, v: &NcVariable) -> Result<Dimensions, CfError> {
        let u_dims: Vec<&str> = u.dimensions().iter().map(|d| d.name.as_str()).collect();
        let v_dims: Vec<&str> = v.dimensions().iter().map(|d| d.name.as_str()).collect();
        if u_dims != v_dims {
            return Err(self.variable_error(
                v,
                format!(
                    "dimensions {v_dims:?} differ from {}'s {u_dims:?}",
                    u.name()
                ),
            ));
        }
        self.dimensions(u)
    }

    /// The variable named `name`, else the first with one of `standard_names` (in order).
    fn find(
        &self,
        name: Option<&str>,
        standard_names: &[&'static str],
        key: &'static str,
    ) -> Result<&NcVariable, CfError> {
        let vars = self.variables()?;
        if let Some(name) = name {
            return vars
                .iter()
                .find(|v| v.name() == name)
                .ok_or_else(|| CfError::NoVariable {
                    path: self.path.to_string(),
                    name: name.to_string(),
                });
        }
        standard_names
            .iter()
            .find_map(|sn| {
                vars.iter()
                    .find(|v| attribute_text(v, "standard_name").as_deref() == Some(sn))
            })
            .ok_or(CfError::NoStandardName {
                path: self.path.to_string(),
                standard_name: standard_names[0],
                key,
            })
    }

    /// Every dimension of `var` classified by its coordinate variable; CF order (T, Z, Y, X)
    /// with T and Z optional.
    fn dimensions(&self, var: &NcVariable) -> Result<Dimensions, CfError> {
        let mut axes = Vec::new();
        for dim in var.dimensions() {
            let coord = self
                .variables()?
                .iter()
                .find(|c| {
                    c.name() == dim.name
                        && c.dimensions().len() == 1
                        && c.dimensions()[0].name == dim.name
                })
                .ok_or_else(|| {
                    self.variable_error(
                        var,
                        format!("dimension {} has no coordinate variable", dim.name),
                    )
                })?;
            let values = self.read_all(coord)?;
            axes.push(Axis::classify(coord, values).map_err(|e| e.into_cf(self.path))?);
        }
        let kinds: Vec<AxisKind> = axes.iter().map(|a| a.kind).collect();
        let mut it = axes.into_iter();
        let order_error = || {
            self.variable_error(
                var,
                format!("dimensions must be [time,] [depth,] y, x; found {kinds:?}"),
            )
        };
        let (mut time, mut depth) = (None, None);
        let mut next = it.next();
        if next.as_ref().is_some_and(|a| a.kind == AxisKind::Time) {
            time = next;
            next = it.next();
        }
        if next.as_ref().is_some_and(|a| a.kind == AxisKind::Depth) {
            depth = next;
            next = it.next();
        }
        let (Some(y), Some(x), None) = (next, it.next(), it.next()) else {
            return Err(order_error());
        };
        if y.kind != AxisKind::Y || x.kind != AxisKind::X {
            return Err(order_error());
        }
        Ok(Dimensions { x, y, depth, time })
    }

    fn read_all(&self, var: &NcVariable) -> Result<Vec<f64>, CfError> {
        let data = self
            .file
            .read_variable_as_f64(var.name())
            .map_err(|e| self.variable_error(var, e.to_string()))?;
        Ok(data.iter().copied().collect())
    }

    /// The raw numbers of `var` at one time index (all of it without a time axis), in the
    /// file's order; there must be `expected` of them (the product of its other axes).
    fn slab(
        &self,
        var: &NcVariable,
        time: Option<usize>,
        expected: usize,
    ) -> Result<Vec<f64>, CfError> {
        let selections = (0..var.ndim())
            .map(|d| match (d, time) {
                (0, Some(t)) => NcSliceInfoElem::Index(t as u64),
                _ => NcSliceInfoElem::Slice {
                    start: 0,
                    end: u64::MAX,
                    step: 1,
                },
            })
            .collect();
        let data = self
            .file
            .read_variable_slice_as_f64(var.name(), &NcSliceInfo { selections })
            .map_err(|e| self.variable_error(var, e.to_string()))?;
        if data.len() != expected {
            return Err(self.variable_error(
                var,
                format!("holds {} values where its axes give {expected}", data.len()),
            ));
        }
        Ok(data.iter().copied().collect())
    }

    /// The decoder of `var`, whose `units` must be one that `per_unit` converts (to m/s for
    /// currents, metres for depths); `what` names the quantity in the message.
    fn decoder(
        &self,
        var: &NcVariable,
        per_unit: fn(&str) -> Option<f64>,
        what: &str,
    ) -> Result<Decoder, CfError> {
        if let Some(message) = attributes::wrong_type(var) {
            return Err(self.variable_error(var, message));
        }
        let unit_factor = match attribute_text(var, "units") {
            Some(units) => per_unit(&units).ok_or_else(|| {
                self.variable_error(var, format!("units '{units}' are not {what}"))
            })?,
            None => return Err(self.variable_error(var, "has no units".to_string())),
        };
        let mut fill: Vec<f64> = ["_FillValue", "missing_value"]
            .iter()
            .filter_map(|name| var.attribute(name).and_then(|a| a.value.as_f64_vec()))
            .flatten()
            .collect();
        if var.attribute("_FillValue").is_none() {
            fill.extend(axes::default_fill(var.dtype()));
        }
        let mut valid = (f64::NEG_INFINITY, f64::INFINITY);
        if let Some(range) = var
            .attribute("valid_range")
            .and_then(|a| a.value.as_f64_vec())
            && let [lo, hi] = range[..]
        {
            valid = (lo, hi);
        }
        if let Some(lo) = attribute_number(var, "valid_min") {
            valid.0 = lo;
        }
        if let Some(hi) = attribute_number(var, "valid_max") {
            valid.1 = hi;
        }
        Ok(Decoder {
            fill,
            valid,
            scale: attribute_number(var, "scale_factor").unwrap_or(1.0),
            offset: attribute_number(var, "add_offset").unwrap_or(0.0),
            unit_factor,
        })
    }

    /// The time index asked for and its time (seconds since the epoch).
    fn time_step(
        &self,
        time: Option<&Axis>,
        selector: &TimeSelector,
    ) -> Result<(usize, Option<f64>), CfError> {
        let times = time.map(|t| t.values.clone()).unwrap_or_default();
        let count = times.len().max(1);
        let path = self.path.to_string();
        match selector {
            TimeSelector::Index(index) if *index < count => {
                Ok((*index, times.get(*index).copied()))
            }
            TimeSelector::Index(index) => Err(CfError::TimeIndex {
                path,
                index: *index,
                count,
            }),
            TimeSelector::Iso(text) => {
                let wanted = parse_iso8601(text).map_err(|reason| CfError::BadTime {
                    path: path.clone(),
                    text: text.clone(),
                    reason,
                })?;
                let found = times.iter().position(|t| (t - wanted).abs() < 0.5);
                match found {
                    Some(index) => Ok((index, Some(times[index]))),
                    None => Err(CfError::TimeNotInFile {
                        path,
                        requested: format_iso8601(wanted),
                        count: times.len(),
                        first: times.first().map_or("none".into(), |t| format_iso8601(*t)),
                        last: times.last().map_or("none".into(), |t| format_iso8601(*t)),
                    }),
                }
            }
        }
    }
}
