//! The registry's words about one parameter: its range and refusal texts, parsing a value from
//! text, its default and its flag. A child of `params.rs`, kept apart so that the registry file
//! holds the table itself.

use super::{Bound, ColonyParams, Kind, Param, ParamError, Value};

fn bound_text(b: Bound, low: bool) -> String {
    match (b, low) {
        (Bound::Inclusive(x), true) => format!("[{x}"),
        (Bound::Exclusive(x), true) => format!("({x}"),
        (Bound::Inclusive(x), false) => format!("{x}]"),
        (Bound::Exclusive(x), false) => format!("{x})"),
        (Bound::Open, true) => "(-∞".into(),
        (Bound::Open, false) => "∞)".into(),
    }
}

impl Param {
    /// The range in words: `[0, 1]`, `(0, ∞)`, or the names.
    pub fn range_text(&self) -> String {
        match self.kind {
            Kind::Categorical(names) => names.join(" or "),
            Kind::Integer | Kind::Real => format!(
                "{}, {}",
                bound_text(self.low, true),
                bound_text(self.high, false)
            ),
        }
    }

    /// Why a value outside the range is refused, from `kind`, `low`, `high` and `auto`.
    pub fn derived_reason(&self) -> String {
        let auto = if self.auto.is_some() {
            " or be auto"
        } else {
            ""
        };
        match self.kind {
            Kind::Categorical(names) => format!("must be {}{auto}", names.join(" or ")),
            Kind::Integer => format!("must be an integer in {}{auto}", self.range_text()),
            Kind::Real => format!("must lie in {}{auto}", self.range_text()),
        }
    }

    /// Checks a value against the kind and range; the error names the parameter and the value.
    pub fn check(&self, value: Value) -> Result<(), ParamError> {
        let bad = |reason: String| ParamError {
            name: self.name,
            value: value.message_text(),
            reason,
        };
        match (self.kind, value) {
            (_, Value::Auto) if self.auto.is_some() => Ok(()),
            (Kind::Categorical(names), Value::Choice(c)) if names.contains(&c) => Ok(()),
            (Kind::Integer, Value::Int(_)) | (Kind::Real, Value::Real(_) | Value::Int(_)) => {
                let x = value.number().unwrap_or(f64::NAN);
                let above_low = match self.low {
                    Bound::Inclusive(l) => x >= l,
                    Bound::Exclusive(l) => x > l,
                    Bound::Open => true,
                };
                let below_high = match self.high {
                    Bound::Inclusive(h) => x <= h,
                    Bound::Exclusive(h) => x < h,
                    Bound::Open => true,
                };
                if x.is_finite() && above_low && below_high {
                    Ok(())
                } else {
                    Err(bad(self.derived_reason()))
                }
            }
            _ => Err(bad(format!("must be {}", self.expected()))),
        }
    }

    /// What a value must look like, in words.
    pub fn expected(&self) -> String {
        let base = match self.kind {
            Kind::Categorical(names) => names.join(" or "),
            Kind::Integer => "an integer".into(),
            Kind::Real => "a number".into(),
        };
        if self.auto.is_some() {
            format!("{base} or auto")
        } else {
            base
        }
    }

    /// Parses the text of a flag, a cell key or a table field (kind only; [`Param::check`] does
    /// the range).
    pub fn parse(&self, text: &str) -> Result<Value, ParamError> {
        let text = text.trim();
        let bad = || ParamError {
            name: self.name,
            value: text.to_string(),
            reason: format!("must be {}", self.expected()),
        };
        if text == "auto" && self.auto.is_some() {
            return Ok(Value::Auto);
        }
        match self.kind {
            Kind::Integer => text.parse::<u64>().map(Value::Int).map_err(|_| bad()),
            Kind::Real => text
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Value::Real)
                .ok_or_else(bad),
            Kind::Categorical(names) => names
                .iter()
                .find(|n| **n == text)
                .map(|n| Value::Choice(n))
                .ok_or_else(bad),
        }
    }

    /// The default value, from [`ColonyParams::default`].
    pub fn default_value(&self) -> Value {
        (self.get)(&ColonyParams::default())
    }

    /// The CLI flag without dashes: `critical-t`.
    pub fn flag(&self) -> String {
        self.name.replace('_', "-")
    }
}
