//! The engine's parameter registry seen from the runner: the experiment file's `[params]` and
//! `[grid]` tables, the `run` flags, and the parameter columns of `runs.csv` and of compare.

use std::fmt;

use acs3d_engine::params::{Column, Kind, PARAMS, Param, Value};
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};

/// The parameters that are grid axes, `runs.csv` columns and cell keys, in registry order.
pub fn axes() -> impl Iterator<Item = &'static Param> {
    PARAMS.iter()
}

/// The parameters that may be `runs.csv` columns (every axis but those whose registry entry is
/// [`Column::Never`]; a `WhenUsed` one is written only when a run has a value), in registry order.
pub fn columns() -> impl Iterator<Item = &'static Param> {
    axes().filter(|p| p.column != Column::Never)
}

/// Names of [`columns`]: the parameter columns of `runs.csv` and compare's matching columns.
pub fn axis_names() -> Vec<&'static str> {
    columns().map(|p| p.name).collect()
}

/// Whether `name` is one of [`axes`].
fn axis(name: &str) -> Option<&'static Param> {
    axes().find(|p| p.name == name)
}

fn names_text() -> String {
    axes()
        .map(|p| format!("`{}`", p.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A parameter value written in TOML, as its registry kind reads it (the range is checked later,
/// by `ColonyParams::validate`, so that the message names the cell).
struct ValueSeed(&'static Param);

impl<'de> DeserializeSeed<'de> for ValueSeed {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for ValueSeed {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} for {}", self.0.expected(), self.0.name)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        match self.0.kind {
            Kind::Integer => Ok(Value::Int(v)),
            Kind::Real => Ok(Value::Real(v as f64)),
            Kind::Categorical(_) => Err(E::invalid_type(de::Unexpected::Unsigned(v), &self)),
        }
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        match (self.0.kind, u64::try_from(v)) {
            (Kind::Real, _) => Ok(Value::Real(v as f64)),
            (Kind::Integer, Ok(n)) => Ok(Value::Int(n)),
            _ => Err(E::invalid_value(de::Unexpected::Signed(v), &self)),
        }
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        match self.0.kind {
            Kind::Real => Ok(Value::Real(v)),
            _ => Err(E::invalid_type(de::Unexpected::Float(v), &self)),
        }
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        let named = matches!(self.0.kind, Kind::Categorical(_)) || v == "auto";
        if !named {
            return Err(E::invalid_type(de::Unexpected::Str(v), &self));
        }
        self.0
            .parse(v)
            .map_err(|_| E::invalid_value(de::Unexpected::Str(v), &self))
    }
}

/// A key of `[params]` (any parameter) or `[grid]` (an axis).
struct KeySeed {
    grid: bool,
}

impl<'de> DeserializeSeed<'de> for KeySeed {
    type Value = &'static Param;
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for KeySeed {
    type Value = &'static Param;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a parameter name")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        let found = if self.grid {
            axis(v)
        } else {
            PARAMS.iter().find(|p| p.name == v)
        };
        found.ok_or_else(|| {
            // Quoted as serde quotes fields, so that the did-you-mean of a TOML error applies.
            let names = if self.grid {
                names_text()
            } else {
                PARAMS
                    .iter()
                    .map(|p| format!("`{}`", p.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            E::custom(format!("unknown parameter `{v}`, expected one of {names}"))
        })
    }
}

/// The values of `[params]`: at most one per parameter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FixedValues(pub Vec<(&'static Param, Value)>);

impl FixedValues {
    pub fn contains(&self, name: &str) -> bool {
        self.0.iter().any(|(p, _)| p.name == name)
    }
}

impl<'de> Deserialize<'de> for FixedValues {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = FixedValues;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of parameter values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<FixedValues, A::Error> {
                let mut out = Vec::new();
                while let Some(param) = map.next_key_seed(KeySeed { grid: false })? {
                    out.push((param, map.next_value_seed(ValueSeed(param))?));
                }
                Ok(FixedValues(out))
            }
        }
        deserializer.deserialize_map(V)
    }
}

/// One grid axis: a parameter and its values, in the order written.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub param: &'static Param,
    pub values: Vec<Value>,
}

/// The grid axes in registry order; each multiplies the runs of the variants it applies to.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GridAxes(pub Vec<Axis>);

impl GridAxes {
    /// Axes given as `(name, values)`; unknown names are an error.
    pub fn from_pairs(pairs: &[(&str, &[Value])]) -> Result<GridAxes, String> {
        let mut axes = Vec::new();
        for (name, values) in pairs {
            let param = axis(name).ok_or_else(|| format!("unknown parameter `{name}`"))?;
            axes.push(Axis {
                param,
                values: values.to_vec(),
            });
        }
        Ok(GridAxes::sorted(axes))
    }

    fn sorted(mut axes: Vec<Axis>) -> GridAxes {
        let rank = |a: &Axis| PARAMS.iter().position(|p| p.name == a.param.name);
        axes.sort_by_key(rank);
        GridAxes(axes)
    }

    pub fn contains(&self, name: &str) -> bool {
        self.0.iter().any(|a| a.param.name == name)
    }
}

impl<'de> Deserialize<'de> for GridAxes {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GridAxes;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of grid axes (lists of values)")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GridAxes, A::Error> {
                let mut axes = Vec::new();
                while let Some(param) = map.next_key_seed(KeySeed { grid: true })? {
                    let values = map.next_value_seed(AxisValues(param))?;
                    axes.push(Axis { param, values });
                }
                Ok(GridAxes::sorted(axes))
            }
        }
        deserializer.deserialize_map(V)
    }
}

/// The key of `[grid]` that is not a colony parameter: the departures of currents that change
/// with time (docs/currents.md, "When to leave"), one cell per departure.
pub const DEPARTURE_AXIS: &str = "departure";

/// The experiment file's `[grid]`: the parameter axes and, when given, the departures as written
/// (ISO 8601 instants, parsed and checked with the scenarios they apply to).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GridTable {
    pub axes: GridAxes,
    pub departures: Option<Vec<String>>,
}

/// A key of `[grid]`: a parameter axis, or `None` for [`DEPARTURE_AXIS`].
struct GridKeySeed;

impl<'de> DeserializeSeed<'de> for GridKeySeed {
    type Value = Option<&'static Param>;
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for GridKeySeed {
    type Value = Option<&'static Param>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a parameter name or {DEPARTURE_AXIS}")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        if v == DEPARTURE_AXIS {
            return Ok(None);
        }
        axis(v).map(Some).ok_or_else(|| {
            E::custom(format!(
                "unknown parameter `{v}`, expected one of {}, `{DEPARTURE_AXIS}`",
                names_text()
            ))
        })
    }
}

impl<'de> Deserialize<'de> for GridTable {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GridTable;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of grid axes (lists of values)")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GridTable, A::Error> {
                let mut axes = Vec::new();
                let mut departures = None;
                while let Some(key) = map.next_key_seed(GridKeySeed)? {
                    match key {
                        Some(param) => {
                            let values = map.next_value_seed(AxisValues(param))?;
                            axes.push(Axis { param, values });
                        }
                        None => departures = Some(map.next_value::<Vec<String>>()?),
                    }
                }
                Ok(GridTable {
                    axes: GridAxes::sorted(axes),
                    departures,
                })
            }
        }
        deserializer.deserialize_map(V)
    }
}

/// The values of one grid axis, each read as its registry kind reads it.
struct AxisValues(&'static Param);

impl<'de> DeserializeSeed<'de> for AxisValues {
    type Value = Vec<Value>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Vec<Value>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for AxisValues {
    type Value = Vec<Value>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a list of values for {}", self.0.name)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Value>, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(ValueSeed(self.0))? {
            out.push(v);
        }
        Ok(out)
    }
}

/// A value as the resolved `experiment.toml` writes it (reals always with a `.` or an exponent,
/// names quoted), so that the spec hash is stable.
pub fn toml_text(value: Value) -> String {
    match value {
        Value::Real(x) => {
            let s = format!("{x}");
            if s.contains(['.', 'e', 'E']) || !x.is_finite() {
                s
            } else {
                format!("{s}.0")
            }
        }
        Value::Choice(name) => format!("\"{name}\""),
        Value::Int(_) | Value::Auto => value.to_string(),
    }
}

/// The `run` flags of the parameters (`--q0 X`, `--critical-t N`, …), one per registry entry,
/// each checked against its range as it is parsed; holds the values given on the command line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamArgs(pub Vec<(&'static Param, Value)>);

fn value_name(param: &Param) -> &'static str {
    match param.kind {
        Kind::Integer => "N",
        Kind::Real => "X",
        Kind::Categorical(_) => "NAME",
    }
}

fn flag_help(param: &'static Param) -> String {
    let default = match param.default_value() {
        Value::Auto => format!("auto = {}", param.auto.unwrap_or("chosen by the colony")),
        v => v.to_string(),
    };
    let unit = if param.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", param.unit)
    };
    let applies = match param.applies {
        acs3d_engine::params::Applies::All => String::new(),
        a => format!("; used only by {}", a.describe()),
    };
    let symbol = if param.symbol == param.name || param.symbol.contains(' ') {
        String::new()
    } else {
        format!(" ({})", param.symbol)
    };
    let range = match param.kind {
        Kind::Categorical(_) => format!(": {}", param.range_text()),
        Kind::Integer | Kind::Real => format!(", in {}", param.range_text()),
    };
    format!(
        "{}{symbol}{range}{unit} [default: {default}{applies}]",
        param.help
    )
}

impl clap::Args for ParamArgs {
    fn augment_args(mut cmd: clap::Command) -> clap::Command {
        for param in PARAMS {
            let parse = move |text: &str| -> Result<Value, String> {
                let value = param.parse(text).map_err(|e| e.to_string())?;
                param.check(value).map_err(|e| e.to_string())?;
                Ok(value)
            };
            cmd = cmd.arg(
                clap::Arg::new(param.name)
                    .long(param.flag())
                    .value_name(value_name(param))
                    .help(flag_help(param))
                    .allow_negative_numbers(true)
                    .value_parser(parse),
            );
        }
        cmd
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for ParamArgs {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut given = ParamArgs::default();
        given.update_from_arg_matches(matches)?;
        Ok(given)
    }
    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for param in PARAMS {
            if let Some(value) = matches.get_one::<Value>(param.name) {
                self.0.retain(|(p, _)| p.name != param.name);
                self.0.push((param, *value));
            }
        }
        Ok(())
    }
}

impl ParamArgs {
    /// The default parameters with the given values, each refused (one line, naming the flag and
    /// the variant) when it does not apply to `algorithm`: the sweep's rule for axes.
    pub fn resolve(
        &self,
        algorithm: &acs3d_engine::Algorithm,
        variant: &str,
    ) -> Result<acs3d_engine::ColonyParams, String> {
        let mut params = acs3d_engine::ColonyParams::default();
        for (param, value) in &self.0 {
            if !param.applies.to(algorithm) {
                return Err(format!(
                    "--{} does not apply to variant {variant}: {} is used only by {}",
                    param.flag(),
                    param.name,
                    param.applies.describe()
                ));
            }
            (param.set)(&mut params, *value);
        }
        params.validate().map_err(|e| e.to_string())?;
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_axes_take_registry_order_whatever_the_file_order() {
        let g: GridAxes = toml::from_str("critical_t = [50]\nq0 = [0.5, 0.9]\n").expect("parses");
        let names: Vec<_> = g.0.iter().map(|a| a.param.name).collect();
        assert_eq!(names, ["q0", "critical_t"]);
        assert_eq!(g.0[0].values, [Value::Real(0.5), Value::Real(0.9)]);
    }

    #[test]
    fn kinds_are_enforced_when_reading() {
        assert!(toml::from_str::<FixedValues>("ants = 2.5\n").is_err());
        assert!(toml::from_str::<FixedValues>("ants = -1\n").is_err());
        assert!(toml::from_str::<FixedValues>("heuristic = \"nope\"\n").is_err());
        assert!(toml::from_str::<FixedValues>("colour = 1\n").is_err());
        let f: FixedValues = toml::from_str("beta = 2\nheuristic = \"goal\"\n").expect("parses");
        assert_eq!(f.0[0].1, Value::Real(2.0));
        assert_eq!(f.0[1].1, Value::Choice("goal"));
    }
}
