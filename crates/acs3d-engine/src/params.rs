//! The parameter registry: every colony parameter once, with its name, symbol, kind, range, default,
//! unit, natural scale and the variants it applies to, plus get/set on [`ColonyParams`].
//!
//! Everything that lists parameters (the `run` flags, the experiment file's `[params]` and `[grid]`,
//! the cell keys, the `runs.csv` columns, compare's matching, the figures' labels and
//! [`ColonyParams::validate`]) iterates over [`PARAMS`], so adding a parameter is one entry here
//! (plus its field in `ColonyParams`).
//!
//! Over 500 lines because the one table holds every parameter of every colony (ACS, book, AS,
//! MMAS, dead ends), one entry of ~15 lines each; it stays in one file so that an addition is one
//! place. The range texts and parsing are in `params_text.rs`, the tests apart.

use std::fmt;

use thiserror::Error;

use crate::colony::{Algorithm, ColonyError, ColonyParams, DeadEnds, Heuristic, Uses};

/// A value a parameter does not take: the parameter, the value as given and what it must be.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter {name} = {value}: {reason}")]
pub struct ParamError {
    pub name: &'static str,
    pub value: String,
    pub reason: String,
}

/// What values a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A whole number (a count of ants, iterations…).
    Integer,
    /// A real number.
    Real,
    /// One of a fixed list of names.
    Categorical(&'static [&'static str]),
}

/// One end of a parameter's valid range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Inclusive(f64),
    Exclusive(f64),
    /// No limit at this end (only finite values are accepted).
    Open,
}

/// Which variants a parameter matters for; for the others it is not applied, not written to
/// `runs.csv` and refused on the `run` command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Applies {
    /// Every colony, the book program included.
    All,
    /// Every ACS (not the book program, AS or MMAS): q0, μ, τ0.
    Acs,
    /// Every colony that weighs pheromone against a heuristic (not the book program): ρ, β, η.
    Pheromone,
    /// The random-proportional colonies (AS, MMAS): α.
    Alpha,
    /// MAX–MIN Ant System: p_best and the stagnation rule.
    TrailLimits,
    /// An ACS with the β schedule (eq. (3.4)).
    BetaSchedule,
    /// An ACS whose ants start at both ends (eq. (3.10)–(3.12)).
    TwoEnded,
}

impl Applies {
    pub fn to(self, algorithm: &Algorithm) -> bool {
        let colony = algorithm.colony();
        match self {
            Applies::All => true,
            Applies::Acs => colony.uses(Uses::AcsParameters),
            Applies::Pheromone => colony.uses(Uses::Pheromone),
            Applies::Alpha => colony.uses(Uses::Alpha),
            Applies::TrailLimits => colony.uses(Uses::TrailLimits),
            Applies::BetaSchedule => colony.uses(Uses::BetaSchedule),
            Applies::TwoEnded => colony.uses(Uses::TwoEnded),
        }
    }

    /// The variants, in words, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Applies::All => "every variant",
            Applies::Acs => "the ACS variants (not the book program, as or mmas)",
            Applies::Pheromone => "the pheromone colonies (not the book program)",
            Applies::Alpha => "as and mmas",
            Applies::TrailLimits => "mmas",
            Applies::BetaSchedule => "the variants with a β schedule",
            Applies::TwoEnded => "the two-ended variants",
        }
    }
}

/// When a parameter has a `runs.csv` column and a line in a resolved `experiment.toml`. Parameters
/// added after results were committed must leave those tables and spec hashes byte for byte as
/// they were: the AS and MMAS parameters are `WhenUsed`; `dead_ends`, which every colony but the book program reads, is
/// `Never` a column and is written to `experiment.toml` only off its default (a run off its
/// default is recorded by its cell key when it is a grid axis, or by `experiment.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    Always,
    /// Only when a variant of the experiment reads it.
    WhenUsed,
    /// No column; in `experiment.toml` only off its default.
    Never,
}

/// A parameter value. `Auto` is the absent optional value (τ0 from the ACS convention).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Int(u64),
    Real(f64),
    Choice(&'static str),
    Auto,
}

impl fmt::Display for Value {
    /// The text of the tables and cell keys: Rust's shortest round-trip `{}` for reals.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Int(v) => write!(f, "{v}"),
            Value::Real(v) => write!(f, "{v}"),
            Value::Choice(v) => f.write_str(v),
            Value::Auto => f.write_str("auto"),
        }
    }
}

impl Value {
    /// The value as an error message shows it: as in the tables, except that a real of 16
    /// digits or more is written with an exponent (`1e308`, not its 309 digits).
    pub fn message_text(self) -> String {
        match self {
            Value::Real(v) if v.is_finite() && v.abs() >= 1e16 => format!("{v:e}"),
            other => other.to_string(),
        }
    }

    /// The value as a number, for range checks (`None` for names and `auto`).
    pub fn number(self) -> Option<f64> {
        match self {
            Value::Int(v) => Some(v as f64),
            Value::Real(v) => Some(v),
            Value::Choice(_) | Value::Auto => None,
        }
    }

    /// Same value: reals by bits (so a grid may not list 0.1 twice), the rest by equality.
    pub fn same(self, other: Value) -> bool {
        match (self, other) {
            (Value::Real(a), Value::Real(b)) => a.to_bits() == b.to_bits(),
            (a, b) => a == b,
        }
    }
}

/// One colony parameter.
#[derive(Debug, Clone, Copy)]
pub struct Param {
    /// The key of the CLI (`--critical-t`), the TOML files, the cell keys and `runs.csv`.
    pub name: &'static str,
    /// The symbol of the figures and docs ("q₀", "ρ", "t").
    pub symbol: &'static str,
    /// One line for `--help`.
    pub help: &'static str,
    pub kind: Kind,
    pub low: Bound,
    /// A hard upper bound keeps memory sane even for numbers that are "valid" in theory.
    pub high: Bound,
    /// [`Param::check`]'s reason as a constant, for [`crate::EngineError::InvalidParameter`]; a
    /// test keeps it equal to the text derived from `kind`, `low` and `high`.
    pub reason: &'static str,
    pub unit: &'static str,
    /// Whether a tuner should sample on a log scale.
    pub log_scale: bool,
    /// Whether `auto` (no value) is allowed, and what it means.
    pub auto: Option<&'static str>,
    /// When its `runs.csv` column is written ([`Column`]).
    pub column: Column,
    pub applies: Applies,
    pub get: fn(&ColonyParams) -> Value,
    pub set: fn(&mut ColonyParams, Value),
}

fn int(v: Value) -> usize {
    match v {
        Value::Int(n) => usize::try_from(n).unwrap_or(usize::MAX),
        Value::Real(x) => x as usize,
        Value::Choice(_) | Value::Auto => 0,
    }
}

fn real(v: Value) -> f64 {
    match v {
        Value::Real(x) => x,
        Value::Int(n) => n as f64,
        Value::Choice(_) | Value::Auto => f64::NAN,
    }
}

const HEURISTICS: &[&str] = &["segment", "goal"];
const DEAD_ENDS: &[&str] = &["die", "prune"];

/// Every colony parameter, in the order of the cell keys, the `run` flags and `runs.csv`.
pub const PARAMS: &[Param] = &[
    Param {
        name: "ants",
        reason: "must be an integer in [1, 100000]",
        symbol: "ants",
        help: "Ants per iteration",
        kind: Kind::Integer,
        low: Bound::Inclusive(1.0),
        high: Bound::Inclusive(100_000.0),
        unit: "",
        log_scale: true,
        auto: None,
        column: Column::Always,
        applies: Applies::All,
        get: |p| Value::Int(p.ants as u64),
        set: |p, v| p.ants = int(v),
    },
    Param {
        name: "iterations",
        reason: "must be an integer in [1, 10000000]",
        symbol: "iterations",
        help: "Iterations of the colony",
        kind: Kind::Integer,
        low: Bound::Inclusive(1.0),
        high: Bound::Inclusive(10_000_000.0),
        unit: "",
        log_scale: true,
        auto: None,
        column: Column::Always,
        applies: Applies::All,
        get: |p| Value::Int(p.iterations as u64),
        set: |p, v| p.iterations = int(v),
    },
    Param {
        name: "q0",
        reason: "must lie in [0, 1]",
        symbol: "q₀",
        help: "Exploitation probability of the pseudo-random proportional rule",
        kind: Kind::Real,
        low: Bound::Inclusive(0.0),
        high: Bound::Inclusive(1.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::Always,
        applies: Applies::Acs,
        get: |p| Value::Real(p.q0),
        set: |p, v| p.q0 = real(v),
    },
    Param {
        name: "rho",
        reason: "must lie in (0, 1]",
        symbol: "ρ",
        help: "Evaporation of the global update",
        kind: Kind::Real,
        low: Bound::Exclusive(0.0),
        high: Bound::Inclusive(1.0),
        unit: "",
        log_scale: true,
        auto: None,
        column: Column::Always,
        applies: Applies::Pheromone,
        get: |p| Value::Real(p.rho),
        set: |p, v| p.rho = real(v),
    },
    Param {
        name: "mu",
        reason: "must lie in (0, 1]",
        symbol: "μ",
        help: "Evaporation of the local update",
        kind: Kind::Real,
        low: Bound::Exclusive(0.0),
        high: Bound::Inclusive(1.0),
        unit: "",
        log_scale: true,
        auto: None,
        column: Column::Always,
        applies: Applies::Acs,
        get: |p| Value::Real(p.mu),
        set: |p, v| p.mu = real(v),
    },
    Param {
        name: "beta",
        reason: "must lie in [0, 1000]",
        symbol: "β",
        help: "Weight of the heuristic (the schedule's final value)",
        kind: Kind::Real,
        low: Bound::Inclusive(0.0),
        high: Bound::Inclusive(1_000.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::Always,
        applies: Applies::Pheromone,
        get: |p| Value::Real(p.beta),
        set: |p, v| p.beta = real(v),
    },
    Param {
        name: "critical_t",
        reason: "must be an integer in [1, 10000000]",
        symbol: "t",
        help: "Critical moment of the β schedule",
        kind: Kind::Integer,
        low: Bound::Inclusive(1.0),
        high: Bound::Inclusive(10_000_000.0),
        unit: "iterations",
        log_scale: true,
        auto: None,
        column: Column::Always,
        applies: Applies::BetaSchedule,
        get: |p| Value::Int(p.critical_t as u64),
        set: |p, v| p.critical_t = int(v),
    },
    Param {
        name: "heuristic",
        reason: "must be segment or goal",
        symbol: "η",
        help: "Heuristic",
        kind: Kind::Categorical(HEURISTICS),
        low: Bound::Open,
        high: Bound::Open,
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::Always,
        applies: Applies::Pheromone,
        get: |p| Value::Choice(p.heuristic.name()),
        set: |p, v| {
            p.heuristic = match v {
                Value::Choice("goal") => Heuristic::Goal,
                _ => Heuristic::Segment,
            }
        },
    },
    Param {
        name: "tau0",
        reason: "must lie in (0, ∞) or be auto",
        symbol: "τ₀",
        help: "Initial pheromone",
        kind: Kind::Real,
        low: Bound::Exclusive(0.0),
        high: Bound::Open,
        unit: "",
        log_scale: true,
        auto: Some("1 / (N · L_greedy)"),
        column: Column::Always,
        applies: Applies::Acs,
        get: |p| p.tau0.map_or(Value::Auto, Value::Real),
        set: |p, v| {
            p.tau0 = match v {
                Value::Auto => None,
                v => Some(real(v)),
            }
        },
    },
    Param {
        name: "backward_share",
        reason: "must lie in [0, 1)",
        symbol: "backward share",
        help: "Share of the ants that start at the goal when two-ended",
        kind: Kind::Real,
        low: Bound::Inclusive(0.0),
        high: Bound::Exclusive(1.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::Always,
        applies: Applies::TwoEnded,
        get: |p| Value::Real(p.backward_share),
        set: |p, v| p.backward_share = real(v),
    },
    Param {
        name: "dead_ends",
        reason: "must be die or prune",
        symbol: "dead ends",
        help: "What an ant does in a dead end: die (the paper) or prune (choose only moves on a start-goal path)",
        kind: Kind::Categorical(DEAD_ENDS),
        low: Bound::Open,
        high: Bound::Open,
        unit: "",
        log_scale: false,
        auto: None,
        // AS and MMAS filter their candidates like every ACS (`proportional.rs`), so a grid axis
        // over `dead_ends` multiplies them too; only the book program has no filter.
        applies: Applies::Pheromone,
        column: Column::Never,
        get: |p| Value::Choice(p.dead_ends.name()),
        set: |p, v| {
            p.dead_ends = match v {
                Value::Choice("prune") => DeadEnds::Prune,
                _ => DeadEnds::Die,
            }
        },
    },
    Param {
        name: "alpha",
        reason: "must lie in [0, 100]",
        symbol: "α",
        help: "Weight of the pheromone in the random-proportional rule (τ^α·η^β)",
        kind: Kind::Real,
        low: Bound::Inclusive(0.0),
        high: Bound::Inclusive(100.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::WhenUsed,
        applies: Applies::Alpha,
        get: |p| Value::Real(p.alpha),
        set: |p, v| p.alpha = real(v),
    },
    Param {
        name: "p_best",
        reason: "must lie in (0, 1)",
        symbol: "p_best",
        help: "MMAS: probability that a converged colony builds the best path (sets τmin)",
        kind: Kind::Real,
        low: Bound::Exclusive(0.0),
        high: Bound::Exclusive(1.0),
        unit: "",
        log_scale: true,
        auto: None,
        column: Column::WhenUsed,
        applies: Applies::TrailLimits,
        get: |p| Value::Real(p.p_best),
        set: |p, v| p.p_best = real(v),
    },
    Param {
        name: "branching_lambda",
        reason: "must lie in (0, 1)",
        symbol: "λ",
        help: "MMAS: λ of the λ-branching factor of the stagnation test",
        kind: Kind::Real,
        low: Bound::Exclusive(0.0),
        high: Bound::Exclusive(1.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::WhenUsed,
        applies: Applies::TrailLimits,
        get: |p| Value::Real(p.branching_lambda),
        set: |p, v| p.branching_lambda = real(v),
    },
    Param {
        name: "branching_limit",
        reason: "must lie in [1, 1000]",
        symbol: "branching limit",
        help: "MMAS: trails are re-initialised when the λ-branching factor is below this",
        kind: Kind::Real,
        low: Bound::Inclusive(1.0),
        high: Bound::Inclusive(1_000.0),
        unit: "",
        log_scale: false,
        auto: None,
        column: Column::WhenUsed,
        applies: Applies::TrailLimits,
        get: |p| Value::Real(p.branching_limit),
        set: |p, v| p.branching_limit = real(v),
    },
    Param {
        name: "restart_wait",
        reason: "must be an integer in [0, 10000000]",
        symbol: "restart wait",
        help: "MMAS: …and the restart-best has not improved for more than this many iterations",
        kind: Kind::Integer,
        low: Bound::Inclusive(0.0),
        high: Bound::Inclusive(10_000_000.0),
        unit: "iterations",
        log_scale: false,
        auto: None,
        column: Column::WhenUsed,
        applies: Applies::TrailLimits,
        get: |p| Value::Int(p.restart_wait as u64),
        set: |p, v| p.restart_wait = int(v),
    },
];

/// Parameters are identified by their name (the registry holds each name once).
impl PartialEq for Param {
    fn eq(&self, other: &Param) -> bool {
        self.name == other.name
    }
}

/// The registry entry called `name`.
pub fn param(name: &str) -> Option<&'static Param> {
    PARAMS.iter().find(|p| p.name == name)
}

/// The registry validates colony parameters: it is where their ranges are written.
impl ColonyParams {
    /// Refuses values outside their ranges (the registry's [`PARAMS`]), naming the
    /// parameter and the value.
    pub fn validate(&self) -> Result<(), ColonyError> {
        for param in PARAMS {
            let value = (param.get)(self);
            if param.check(value).is_err() {
                return Err(ColonyError::InvalidParameter {
                    name: param.name,
                    value: value.message_text(),
                    reason: param.reason,
                });
            }
        }
        Ok(())
    }
}

#[path = "params_text.rs"]
mod text;

#[cfg(test)]
#[path = "params_tests.rs"]
mod tests;
