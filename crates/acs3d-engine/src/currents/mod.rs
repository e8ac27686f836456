//! Ocean currents: a gridded 3-D field of horizontal currents, the time cost of a segment
//! travelled through it at a fixed speed through the water, and the vehicle's choice of speed
//! per segment with its power model (time or energy).
//!
//! Pure types and functions, no I/O: a file reader (the runner's CF-NetCDF reader) builds a
//! [`CurrentField`] from plain arrays. Points are `[east, north, elevation]` in metres in the
//! field's own map coordinates, elevation up (negative below the sea surface), as in
//! [`crate::sea`]; the field itself is indexed by depth (positive down), as ocean models give it.
//! Depends on nothing else of the engine, so that environments may build on it.

mod cost;
mod field;
mod series;
#[cfg(test)]
mod tests;
mod vehicle;
#[cfg(test)]
mod vehicle_tests;

pub use cost::{DEFAULT_CURRENT_SAMPLES, Impassable, MAX_CURRENT_SAMPLES, TimeCost, ground_speed};
pub use field::CurrentField;
pub use series::{CurrentSeries, Missing};
pub use vehicle::{PowerModel, SegmentChoice, SpeedCost, Vehicle};

use thiserror::Error;

/// What a current field or a time cost refuses. Each message names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CurrentError {
    #[error("current field axis {axis}: {reason}")]
    InvalidAxis { axis: &'static str, reason: String },
    #[error("current field {component}: {found} values, expected {expected} (depth × y × x)")]
    Count {
        component: &'static str,
        expected: usize,
        found: usize,
    },
    #[error("current field {component}: value {value} at index {index} is infinite")]
    NotFinite {
        component: &'static str,
        index: usize,
        value: f64,
    },
    #[error(
        "node depths {min_m} … {max_m} m lie outside the current field's depths {first_m} … {last_m} m"
    )]
    DepthsOutside {
        min_m: f64,
        max_m: f64,
        first_m: f64,
        last_m: f64,
    },
    #[error("invalid current parameter {name} = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
}

/// The time objective of a scenario: the current field and how a segment's time is taken.
/// The field's x and y are the scenario grid's own map coordinates in metres.
///
/// Without a `vehicle` every segment is flown at `cost`'s one speed and costs its time; with one,
/// at the speed of least time or energy among the vehicle's speeds ([`Vehicle::choose`]), and
/// `cost` gives only the pieces per segment.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeObjective {
    /// The field a segment's time is taken in; with a `clock`, the clock's mean field (the
    /// time-independent estimate, [`TimeCost::estimate_time`]).
    pub field: CurrentField,
    pub cost: TimeCost,
    pub vehicle: Option<Vehicle>,
    /// Currents that change with time (`departure`), `None`: the field is frozen. Only with one
    /// speed and the time objective: a speed choice per segment is not exact on a clock
    /// (docs/currents.md).
    pub clock: Option<std::sync::Arc<CurrentSeries>>,
}

impl TimeObjective {
    /// A frozen field flown at one speed: today's time objective.
    pub fn frozen(field: CurrentField, cost: TimeCost) -> Self {
        Self {
            field,
            cost,
            vehicle: None,
            clock: None,
        }
    }

    /// Currents that change with time, flown at one speed: the series on the run's clock, its
    /// mean field the time-independent estimate.
    pub fn varying(series: CurrentSeries, cost: TimeCost) -> Self {
        Self {
            field: series.mean_field(),
            cost,
            vehicle: None,
            clock: Some(std::sync::Arc::new(series)),
        }
    }

    /// The segment `a` → `b` as the vehicle flies it: its speed, time and (with a power model)
    /// energy.
    pub fn choose(&self, a: [f64; 3], b: [f64; 3]) -> Result<SegmentChoice, Impassable> {
        match &self.vehicle {
            Some(v) => v.choose(&self.field, a, b),
            None => Ok(SegmentChoice {
                speed_mps: self.cost.speed_mps(),
                time_s: self.cost.segment_time(&self.field, a, b)?,
                energy_wh: None,
            }),
        }
    }

    /// Whether some speed holds the line `a` → `b`: the fastest does wherever a slower one does
    /// (eq. C1: the root and the ground speed grow with V), so only it is tried.
    pub fn passable(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        match &self.vehicle {
            Some(v) => v.fastest().segment_time(&self.field, a, b).is_ok(),
            None => self.cost.segment_time(&self.field, a, b).is_ok(),
        }
    }

    /// The cost of a chosen segment under the objective: seconds, or watt-hours.
    pub fn cost_of(&self, choice: &SegmentChoice) -> f64 {
        self.vehicle
            .as_ref()
            .map_or(choice.time_s, |v| v.cost_of(choice))
    }

    /// Whether the objective is energy (watt-hours) rather than time.
    pub fn is_energy(&self) -> bool {
        self.vehicle
            .as_ref()
            .is_some_and(|v| v.objective() == SpeedCost::Energy)
    }

    /// The battery a path's energy must not exceed, if any.
    pub fn battery_wh(&self) -> Option<f64> {
        self.vehicle.as_ref().and_then(Vehicle::battery_wh)
    }

    /// A lower bound of the cost per km of straight-line distance (the goal heuristic's rest):
    /// seconds at V + max |c|, or the least watt-hours over the speeds (eq. C1, E2).
    pub fn cost_per_km_bound(&self) -> f64 {
        // With a clock, the largest |c| of any time step.
        let c = match &self.clock {
            Some(series) => series.max_speed().max(self.field.max_speed()),
            None => self.field.max_speed(),
        };
        match &self.vehicle {
            None => 1000.0 / (self.cost.speed_mps() + c),
            Some(v) => 1000.0 * v.cost_per_metre_bound(c),
        }
    }
}

/// Anything that gives the horizontal current `[u east, v north]` (m/s) at a point
/// `[east, north, elevation]` (m), or `None` where there is none (land, below the seabed,
/// outside the data): such a point can't be crossed.
pub trait Currents {
    fn current(&self, point: [f64; 3]) -> Option<[f64; 2]>;
}

/// The same current everywhere: for tests, and for a scenario that states one current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformCurrent(pub [f64; 2]);

impl Currents for UniformCurrent {
    fn current(&self, _point: [f64; 3]) -> Option<[f64; 2]> {
        Some(self.0)
    }
}

impl Currents for CurrentField {
    /// The elevation is turned into a depth below the surface (depth = −elevation).
    fn current(&self, [east, north, elevation]: [f64; 3]) -> Option<[f64; 2]> {
        self.at(east, north, -elevation)
    }
}
