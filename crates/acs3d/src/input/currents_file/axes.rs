//! Coordinate axes of a CF current variable: which dimension is x, y, depth or time (by
//! `standard_name`, `axis`, `positive` and `units`), in metres, metres down or epoch seconds.

use netcdf_reader::{NcType, NcVariable};

use super::CfError;
use super::time::parse_cf_time_units;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum AxisKind {
    X,
    Y,
    Depth,
    Time,
}

/// One coordinate axis in our units: x and y in metres, depth in metres positive down, time in
/// seconds since 1970-01-01Z. `reversed`: the file stores it decreasing (x, y, depth only).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axis {
    pub kind: AxisKind,
    pub values: Vec<f64>,
    reversed: bool,
}

/// Why a coordinate variable is refused, before the file's path is known.
pub(super) enum AxisError {
    Degrees { variable: String, units: String },
    Other { variable: String, message: String },
}

impl AxisError {
    pub fn into_cf(self, path: &str) -> CfError {
        let path = path.to_string();
        match self {
            AxisError::Degrees { variable, units } => CfError::Degrees {
                path,
                variable,
                units,
            },
            AxisError::Other { variable, message } => CfError::Variable {
                path,
                variable,
                message,
            },
        }
    }
}

fn text(var: &NcVariable, name: &str) -> String {
    var.attribute(name)
        .and_then(|a| a.value.as_string())
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// Whether a coordinate variable is a time axis, from its attributes alone (the header): the
/// rule [`Axis::classify`] applies, so that a read can be estimated before any value is read.
pub(super) fn says_time(coord: &NcVariable) -> bool {
    text(coord, "standard_name") == "time"
        || text(coord, "axis").eq_ignore_ascii_case("T")
        || text(coord, "units")
            .to_ascii_lowercase()
            .contains(" since ")
}

/// Metres per unit of a length unit, `None` if it is not one we take.
pub(super) fn metres_per(units: &str) -> Option<f64> {
    match units {
        "m" | "meter" | "metre" | "meters" | "metres" => Some(1.0),
        "km" | "kilometer" | "kilometre" | "kilometers" | "kilometres" => Some(1000.0),
        _ => None,
    }
}

/// Whether a vertical axis counts up (a height) or down (a depth), `None` if the axis is not
/// vertical. `positive` and the `standard_name` both say it: when they disagree the file is
/// refused, naming both (a height read as a depth once put every current upside down); with
/// neither, `axis = "Z"` is a depth, as ocean models write it.
fn vertical_up(standard: &str, axis: &str, positive: &str) -> Result<Option<bool>, String> {
    let by_name = if standard == "depth" || standard.starts_with("depth_below") {
        Some(false)
    } else if standard == "height" || standard.starts_with("height_above") || standard == "altitude"
    {
        Some(true)
    } else {
        None
    };
    let by_positive = match positive {
        "" => None,
        "up" => Some(true),
        "down" => Some(false),
        other => {
            return Err(format!(
                "positive = \"{other}\" is neither \"up\" nor \"down\""
            ));
        }
    };
    match (by_name, by_positive) {
        (Some(a), Some(b)) if a != b => Err(format!(
            "standard_name = \"{standard}\" (positive {}) contradicts positive = \"{positive}\"",
            if a { "up" } else { "down" }
        )),
        (Some(up), _) | (None, Some(up)) => Ok(Some(up)),
        (None, None) => Ok((axis == "Z").then_some(false)),
    }
}

impl Axis {
    /// Classifies a coordinate variable and converts its values (`raw`, as stored).
    pub fn classify(coord: &NcVariable, raw: Vec<f64>) -> Result<Self, AxisError> {
        let name = coord.name().to_string();
        if let Some(message) = super::attributes::wrong_type(coord) {
            return Err(AxisError::Other {
                variable: name,
                message,
            });
        }
        let standard = text(coord, "standard_name");
        let axis = text(coord, "axis").to_ascii_uppercase();
        let units = text(coord, "units");
        let lower = units.to_ascii_lowercase();
        let positive = text(coord, "positive").to_ascii_lowercase();
        let other = |message: String| AxisError::Other {
            variable: name.clone(),
            message,
        };
        let geographic = matches!(
            standard.as_str(),
            "longitude" | "latitude" | "grid_longitude" | "grid_latitude"
        ) || lower.starts_with("degree");
        if geographic {
            return Err(AxisError::Degrees {
                variable: name,
                units: if units.is_empty() { standard } else { units },
            });
        }
        if says_time(coord) {
            let calendar = text(coord, "calendar").to_ascii_lowercase();
            if !matches!(
                calendar.as_str(),
                "" | "gregorian" | "standard" | "proleptic_gregorian"
            ) {
                return Err(other(format!(
                    "calendar '{calendar}' is not the standard Gregorian calendar"
                )));
            }
            let (per_unit, reference) = parse_cf_time_units(&units).map_err(other)?;
            let values = raw.iter().map(|t| reference + t * per_unit).collect();
            return Self::checked(AxisKind::Time, values, false, &name);
        }
        let (kind, sign) = if standard == "projection_x_coordinate" || axis == "X" {
            (AxisKind::X, 1.0)
        } else if standard == "projection_y_coordinate" || axis == "Y" {
            (AxisKind::Y, 1.0)
        } else if let Some(up) = vertical_up(&standard, &axis, &positive).map_err(other)? {
            (AxisKind::Depth, if up { -1.0 } else { 1.0 })
        } else {
            return Err(other(
                "is not an x, y, depth or time axis (no standard_name, axis or positive saying which)"
                    .to_string(),
            ));
        };
        let Some(scale) = metres_per(&lower) else {
            return Err(other(format!("units '{units}' are not metres")));
        };
        let values: Vec<f64> = raw.iter().map(|v| v * scale * sign).collect();
        let reversed = values.len() >= 2 && values[1] < values[0];
        Self::checked(kind, values, reversed, &name)
    }

    fn checked(
        kind: AxisKind,
        values: Vec<f64>,
        reversed: bool,
        name: &str,
    ) -> Result<Self, AxisError> {
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(AxisError::Other {
                variable: name.to_string(),
                message: format!("coordinate value {bad} is not finite"),
            });
        }
        Ok(Self {
            kind,
            values,
            reversed,
        })
    }

    /// The file's index of the `i`-th value in increasing order.
    pub fn file_index(&self, i: usize) -> usize {
        if self.reversed {
            self.values.len() - 1 - i
        } else {
            i
        }
    }

    /// The values in increasing order (if the file's run one way; the field checks that).
    pub fn sorted(&self) -> Vec<f64> {
        (0..self.values.len())
            .map(|i| self.values[self.file_index(i)])
            .collect()
    }
}

/// The NetCDF default fill value of a type, which marks unwritten values when a variable has
/// no `_FillValue` attribute (NetCDF Users Guide, "Fill Values").
pub(super) fn default_fill(dtype: &NcType) -> Option<f64> {
    match dtype {
        NcType::Byte => Some(-127.0),
        NcType::Short => Some(-32767.0),
        NcType::Int => Some(-2_147_483_647.0),
        NcType::Float => Some(f64::from(9.969_21e36_f32)),
        NcType::Double => Some(9.969_209_968_386_869e36),
        NcType::UByte => Some(255.0),
        NcType::UShort => Some(65535.0),
        NcType::UInt => Some(4_294_967_295.0),
        _ => None,
    }
}
