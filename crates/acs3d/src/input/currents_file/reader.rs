//! The reader of one open CF-NetCDF file: variables found by name or standard name, their
//! dimensions and coordinate axes, what a read will hold estimated from the header, and values
//! read and decoded (scale, offset, fill) whole or by slab.

use super::*;

pub(super) struct Reader<'a> {
    pub(super) path: &'a str,
    pub(super) file: &'a NcFile,
}

impl Reader<'_> {
    /// The coordinate variable of a dimension of `var` (1-D, on that dimension), if any.
    pub(super) fn coordinate(&self, dim: &str) -> Result<Option<&NcVariable>, CfError> {
        Ok(self.variables()?.iter().find(|c| {
            c.name() == dim && c.dimensions().len() == 1 && c.dimensions()[0].name == dim
        }))
    }

    /// Bytes the axes of `var` hold once read, from the header: each coordinate variable read
    /// whole, with its values and their sorted copy.
    pub(super) fn axes_bytes(&self, var: &NcVariable) -> u64 {
        var.dimensions()
            .iter()
            .map(|d| d.size)
            .fold(0u64, |sum, n| sum.saturating_add(n.saturating_mul(3 * 8)))
    }

    /// How many values of `var` one time step holds, from the header: the product of its
    /// dimensions but a leading time axis (a coordinate that says it is time, as
    /// [`Axis::classify`] reads it; all of them without one).
    pub(super) fn values_per_step(&self, var: &NcVariable) -> Result<u64, CfError> {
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
    pub(super) fn shape(&self, var: &NcVariable) -> String {
        var.dimensions()
            .iter()
            .map(|d| format!("{} {}", d.name, d.size))
            .collect::<Vec<_>>()
            .join(" × ")
    }

    /// Refuses a read estimated (from the header) to hold more than `limit` bytes.
    pub(super) fn check_memory(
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

    pub(super) fn variable_error(&self, var: &NcVariable, message: String) -> CfError {
        CfError::Variable {
            path: self.path.to_string(),
            variable: var.name().to_string(),
            message,
        }
    }

    pub(super) fn variables(&self) -> Result<&[NcVariable], CfError> {
        self.file.variables().map_err(|e| CfError::NotNetcdf {
            path: self.path.to_string(),
            message: e.to_string(),
        })
    }

    /// The eastward and northward velocities: named, else found by standard name.
    pub(super) fn velocities(
        &self,
        u_name: Option<&str>,
        v_name: Option<&str>,
    ) -> Result<(&NcVariable, &NcVariable), CfError> {
        let u = self.find(u_name, &[U_STANDARD_NAME, U_EASTWARD], "u")?;
        let v = self.find(v_name, &[V_STANDARD_NAME, V_NORTHWARD], "v")?;
        Ok((u, v))
    }

    /// The dimensions of `u` (their coordinate axes read), which `v` must share.
    pub(super) fn shared_dimensions(
        &self,
        u: &NcVariable,
        v: &NcVariable,
    ) -> Result<Dimensions, CfError> {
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
    pub(super) fn find(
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
    pub(super) fn dimensions(&self, var: &NcVariable) -> Result<Dimensions, CfError> {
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

    pub(super) fn read_all(&self, var: &NcVariable) -> Result<Vec<f64>, CfError> {
        let data = self
            .file
            .read_variable_as_f64(var.name())
            .map_err(|e| self.variable_error(var, e.to_string()))?;
        Ok(data.iter().copied().collect())
    }

    /// The raw numbers of `var` at one time index (all of it without a time axis), in the
    /// file's order; there must be `expected` of them (the product of its other axes).
    pub(super) fn slab(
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
    pub(super) fn decoder(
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
    pub(super) fn time_step(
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
