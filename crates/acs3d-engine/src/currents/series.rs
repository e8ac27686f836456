//! Currents that change with time: a series of fields on one grid at increasing times, linear
//! in time between two steps (docs/currents.md, eq. (C3)); in space each step is a
//! [`CurrentField`].

use super::field::{Stencil, cell_of};
use super::{CurrentError, CurrentField};

/// Why a series has no current at a point and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Missing {
    /// No current at the point (land, below the seabed, outside the grid) in a step needed.
    NoData,
    /// The time lies before the first or after the last step.
    OutsideTime,
}

/// Horizontal currents at increasing times `times` (seconds on the run's clock: 0 is the
/// departure, so steps before it are negative), every step a [`CurrentField`] on the same axes.
///
/// Between steps i and i + 1 the current is linear in time,
///
/// c(p, t) = c_i(p) + f·(c_{i+1}(p) − c_i(p)),   f = (t − t_i) / (t_{i+1} − t_i)   (eq. C3)
///
/// and a step with weight 0 is not needed (as a corner with weight 0 in space): at a step's
/// own time only that step is read, so a missing value in the next step does not hide it.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentSeries {
    times: Vec<f64>,
    steps: Vec<CurrentField>,
}

impl CurrentSeries {
    /// At least one step; times finite and strictly increasing, one per step; every step on
    /// the first step's axes.
    pub fn new(times: Vec<f64>, steps: Vec<CurrentField>) -> Result<Self, CurrentError> {
        let invalid = |reason: String| CurrentError::InvalidAxis {
            axis: "time",
            reason,
        };
        if steps.is_empty() || times.len() != steps.len() {
            return Err(invalid(format!(
                "{} times for {} steps (at least one step, one time each)",
                times.len(),
                steps.len()
            )));
        }
        if let Some(bad) = times.iter().find(|t| !t.is_finite()) {
            return Err(invalid(format!("value {bad} is not finite")));
        }
        if let Some(w) = times.windows(2).find(|w| w[1] <= w[0]) {
            return Err(invalid(format!(
                "not strictly increasing ({} then {})",
                w[0], w[1]
            )));
        }
        if let Some(k) = steps.iter().position(|s| !s.same_axes(&steps[0])) {
            return Err(invalid(format!(
                "step {k} has other x, y or depth axes than step 0"
            )));
        }
        Ok(Self { times, steps })
    }

    /// Seconds of each step on the run's clock (0 = the departure).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    pub fn steps(&self) -> &[CurrentField] {
        &self.steps
    }

    /// The mean of the steps, value by value (missing where any step is missing): the
    /// time-independent estimate of the field (docs/currents.md, "Currents that change with
    /// time").
    pub fn mean_field(&self) -> CurrentField {
        CurrentField::mean_of(&self.steps)
    }

    /// The largest current speed at any node of any step.
    pub fn max_speed(&self) -> f64 {
        self.steps
            .iter()
            .map(CurrentField::max_speed)
            .fold(0.0, f64::max)
    }

    /// Bytes the series holds (its steps and times).
    pub fn memory_bytes(&self) -> u64 {
        self.steps
            .iter()
            .map(CurrentField::memory_bytes)
            .sum::<u64>()
            + (self.times.len() * 8 + std::mem::size_of::<Self>()) as u64
    }

    /// The step interval around `t` (the first one before the first step, the last after the
    /// last; 0 for a one-step series).
    pub fn interval_at(&self, t: f64) -> f64 {
        if self.times.len() < 2 {
            return 0.0;
        }
        let i = (self.times.partition_point(|&s| s <= t).max(1) - 1).min(self.times.len() - 2);
        self.times[i + 1] - self.times[i]
    }

    /// The stencil of a point `[east, north, elevation]`, shared by every step; `None` outside
    /// the grid, above the surface or below the deepest level.
    pub(crate) fn stencil(&self, [east, north, elevation]: [f64; 3]) -> Option<Stencil> {
        self.steps[0].stencil(east, north, -elevation)
    }

    /// Where `t` falls: the step and the weight of the next one (eq. C3).
    fn locate(&self, t: f64) -> Result<(usize, f64), Missing> {
        let (first, last) = (self.times[0], self.times[self.times.len() - 1]);
        if !(first..=last).contains(&t) {
            return Err(Missing::OutsideTime);
        }
        if self.times.len() == 1 {
            return Ok((0, 0.0));
        }
        let i = cell_of(&self.times, t);
        Ok((i, (t - self.times[i]) / (self.times[i + 1] - self.times[i])))
    }

    /// The current at a stencil at time `t` (eq. C3), reading each step through `step`, which
    /// may remember what it read.
    pub(crate) fn value_with(
        &self,
        t: f64,
        mut step: impl FnMut(usize) -> Option<[f64; 2]>,
    ) -> Result<[f64; 2], Missing> {
        let (i, f) = self.locate(t)?;
        if f == 0.0 {
            return step(i).ok_or(Missing::NoData);
        }
        if f == 1.0 {
            return step(i + 1).ok_or(Missing::NoData);
        }
        let a = step(i).ok_or(Missing::NoData)?;
        let b = step(i + 1).ok_or(Missing::NoData)?;
        Ok([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])])
    }

    /// The current at a point `[east, north, elevation]` and time `t` (eq. C3).
    pub fn at(&self, point: [f64; 3], t: f64) -> Result<[f64; 2], Missing> {
        let stencil = self.stencil(point).ok_or(Missing::NoData)?;
        self.value_with(t, |k| self.steps[k].eval(&stencil))
    }

    /// The whole field at time `t` (eq. C3 at every grid value; a step with weight 0 is not
    /// read): the field a plan frozen at `t` uses. `None` outside the steps' times.
    pub fn field_at(&self, t: f64) -> Option<CurrentField> {
        let (i, f) = self.locate(t).ok()?;
        if f == 0.0 {
            return Some(self.steps[i].clone());
        }
        if f == 1.0 {
            return Some(self.steps[i + 1].clone());
        }
        Some(CurrentField::lerp(&self.steps[i], &self.steps[i + 1], f))
    }

    /// The current of step `k` at a stencil.
    pub(crate) fn step_value(&self, k: usize, stencil: &Stencil) -> Option<[f64; 2]> {
        self.steps[k].eval(stencil)
    }
}
