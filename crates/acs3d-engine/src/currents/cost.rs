//! The time a vehicle of fixed speed through the water needs for a straight segment in a
//! current field: the segment is cut into equal pieces, each crossed at the ground speed that
//! the current at its midpoint allows.

use super::series::Missing;
use super::{CurrentError, CurrentField, CurrentSeries, Currents};
use crate::magnitude;

/// Pieces a segment is cut into when the scenario does not say (`current_samples`).
pub const DEFAULT_CURRENT_SAMPLES: usize = 4;

/// The most pieces a segment may be cut into: a segment is costed once per source and target
/// of the build, so `current_samples = 1e9` once held even `--dry-run` for hours. A thousand
/// pieces of a 800 m segment are 0.8 m long, far finer than any ocean model's cells.
pub const MAX_CURRENT_SAMPLES: usize = 1000;

/// Why a segment can't be travelled: the piece (0-based from the segment's start) that fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Impassable {
    /// The field has no current at the piece's midpoint (land, below the seabed, outside).
    NoCurrentData { piece: usize },
    /// The cross-current exceeds the vehicle's speed: V² − |c|² + (c·ê)² < 0, no heading
    /// keeps the vehicle on the line.
    TooStrong { piece: usize },
    /// The vehicle can stay on the line but is carried backwards or stands still (s ≤ 0).
    NoHeadway { piece: usize },
    /// Currents that change with time: the piece is entered, or its corrector step falls,
    /// before the first or after the last time step (eq. C4).
    OutsideTime { piece: usize },
}

impl Impassable {
    /// The same reason for another piece.
    fn at_piece(self, piece: usize) -> Impassable {
        match self {
            Impassable::NoCurrentData { .. } => Impassable::NoCurrentData { piece },
            Impassable::TooStrong { .. } => Impassable::TooStrong { piece },
            Impassable::NoHeadway { .. } => Impassable::NoHeadway { piece },
            Impassable::OutsideTime { .. } => Impassable::OutsideTime { piece },
        }
    }
}

/// Ground speed along the unit direction `e` (3-D, |e| = 1) of a vehicle moving at `speed` m/s
/// through water that moves with the horizontal current `c` = (u, v, 0):
///
/// s = c·ê + √(V² − |c|² + (c·ê)²)   (eq. C1)
///
/// the larger root of |s ê − c| = V, i.e. the vehicle heads so that its velocity through the
/// water plus the current points along ê. An error when the root is imaginary
/// (V² − |c|² + (c·ê)² < 0) or the ground speed is not positive, with piece 0 (the caller
/// names the piece); see [`Impassable`].
pub fn ground_speed(c: [f64; 2], e: [f64; 3], speed: f64) -> Result<f64, Impassable> {
    let along = c[0] * e[0] + c[1] * e[1];
    let discriminant = speed * speed - (c[0] * c[0] + c[1] * c[1]) + along * along;
    if discriminant.is_nan() || discriminant < 0.0 {
        return Err(Impassable::TooStrong { piece: 0 });
    }
    let s = along + discriminant.sqrt();
    if s.is_nan() || s <= 0.0 {
        return Err(Impassable::NoHeadway { piece: 0 });
    }
    Ok(s)
}

/// The time objective's settings: the vehicle's speed through the water and the number of
/// pieces per segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeCost {
    speed_mps: f64,
    samples: usize,
}

impl TimeCost {
    /// `speed_mps` must be finite and positive, within the speeds the model resolves
    /// ([`crate::magnitude`]), `samples` in 1 … [`MAX_CURRENT_SAMPLES`].
    pub fn new(speed_mps: f64, samples: usize) -> Result<Self, CurrentError> {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(CurrentError::InvalidParameter {
                name: "speed_mps",
                value: speed_mps.to_string(),
                reason: "must be a positive number of metres per second",
            });
        }
        if !magnitude::speed_supported(speed_mps) {
            return Err(CurrentError::InvalidParameter {
                name: "speed_mps",
                value: magnitude::shown(speed_mps),
                reason: "must lie in 0.001 … 1000 m/s, the speeds whose times the model resolves",
            });
        }
        if samples == 0 {
            return Err(CurrentError::InvalidParameter {
                name: "current_samples",
                value: samples.to_string(),
                reason: "must be at least 1",
            });
        }
        if samples > MAX_CURRENT_SAMPLES {
            return Err(CurrentError::InvalidParameter {
                name: "current_samples",
                value: samples.to_string(),
                reason: "must be at most 1000 pieces per segment",
            });
        }
        Ok(Self { speed_mps, samples })
    }

    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Seconds to travel the straight segment `a` → `b` (points `[east, north, elevation]`
    /// in metres) through `field`: with length L and n = `samples` pieces, the current c_j at
    /// the midpoint of piece j gives the ground speed s_j of eq. (C1), and
    ///
    /// T = Σ_j (L/n) / s_j   (eq. C2)
    ///
    /// The segment is refused if any piece is impassable. Direction matters: a → b against
    /// the current costs more than b → a, so a colony walking from the goal must still ask for
    /// the start → goal direction. A zero-length segment costs nothing.
    pub fn segment_time(
        &self,
        field: &impl Currents,
        a: [f64; 3],
        b: [f64; 3],
    ) -> Result<f64, Impassable> {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if length == 0.0 {
            return Ok(0.0);
        }
        let e = [d[0] / length, d[1] / length, d[2] / length];
        let n = self.samples;
        let piece = length / n as f64;
        let mut total = 0.0;
        for j in 0..n {
            let t = (j as f64 + 0.5) / n as f64;
            let mid = [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]];
            let c = field
                .current(mid)
                .ok_or(Impassable::NoCurrentData { piece: j })?;
            let s = ground_speed(c, e, self.speed_mps).map_err(|why| match why {
                Impassable::TooStrong { .. } => Impassable::TooStrong { piece: j },
                _ => Impassable::NoHeadway { piece: j },
            })?;
            total += piece / s;
        }
        Ok(total)
    }
    /// Seconds to travel the straight segment `a` → `b` through currents that change with time,
    /// entered at each of `clocks` (seconds on the run's clock, 0 = the departure). With
    /// length L, n = `samples` pieces of length l = L/n and the piece midpoints as in (C2), a
    /// piece entered at time t is crossed by one predictor–corrector step:
    ///
    /// s₁ = (C1) with c(midpoint, t),        τ₁ = l / s₁                       (eq. C4)
    /// s₂ = (C1) with c(midpoint, t + τ₁/2), τ = l / s₂                        (eq. C5)
    ///
    /// and the next piece is entered at t + τ; the segment takes T(t₀) = Σ_j τ_j (eq. C6). A
    /// piece is refused as in (C2), and when t or t + τ₁/2 lies outside the series' times. A
    /// series constant in time gives (C2)'s time bit for bit (s₂ = s₁, the same sums). The
    /// clocks share the pieces' stencils and the steps read there: a FIFO probe at later
    /// clocks costs little more than one time.
    pub fn segment_times_varying<const N: usize>(
        &self,
        series: &CurrentSeries,
        a: [f64; 3],
        b: [f64; 3],
        clocks: [f64; N],
    ) -> [Result<f64, Impassable>; N] {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if length == 0.0 {
            return [Ok(0.0); N];
        }
        let e = [d[0] / length, d[1] / length, d[2] / length];
        let n = self.samples;
        let piece = length / n as f64;
        let mut elapsed = [0.0; N];
        let mut failed: [Option<Impassable>; N] = [None; N];
        for j in 0..n {
            let t = (j as f64 + 0.5) / n as f64;
            let mid = [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]];
            let Some(stencil) = series.stencil(mid) else {
                for f in failed.iter_mut().filter(|f| f.is_none()) {
                    *f = Some(Impassable::NoCurrentData { piece: j });
                }
                break;
            };
            // The steps read at this midpoint: clocks and corrector times mostly share them.
            let mut read: [(usize, Option<[f64; 2]>); 4] = [(usize::MAX, None); 4];
            let mut count = 0usize;
            let mut step = |k: usize| {
                if let Some(&(_, value)) = read[..count.min(4)].iter().find(|(s, _)| *s == k) {
                    return value;
                }
                let value = series.step_value(k, &stencil);
                read[count % 4] = (k, value);
                count += 1;
                value
            };
            for c in 0..N {
                if failed[c].is_some() {
                    continue;
                }
                match self.piece_time(series, &mut step, e, piece, clocks[c] + elapsed[c]) {
                    Ok(tau) => elapsed[c] += tau,
                    Err(why) => failed[c] = Some(why.at_piece(j)),
                }
            }
        }
        std::array::from_fn(|c| match failed[c] {
            Some(why) => Err(why),
            None => Ok(elapsed[c]),
        })
    }

    /// One piece of length `l` entered at `t`: eqs. (C4), (C5).
    fn piece_time(
        &self,
        series: &CurrentSeries,
        step: &mut impl FnMut(usize) -> Option<[f64; 2]>,
        e: [f64; 3],
        l: f64,
        t: f64,
    ) -> Result<f64, Impassable> {
        let missing = |m: Missing| match m {
            Missing::NoData => Impassable::NoCurrentData { piece: 0 },
            Missing::OutsideTime => Impassable::OutsideTime { piece: 0 },
        };
        let c1 = series.value_with(t, &mut *step).map_err(missing)?;
        let tau1 = l / ground_speed(c1, e, self.speed_mps)?;
        let c2 = series
            .value_with(t + tau1 / 2.0, &mut *step)
            .map_err(missing)?;
        Ok(l / ground_speed(c2, e, self.speed_mps)?)
    }

    /// The time-independent estimate of a segment's time under currents that change with time
    /// (the colonies' heuristic, the goal-end ants' weights): (C2) in the series' mean field,
    /// a piece where the mean current gives no ground speed (or there is none) counted at the
    /// still-water speed V. Never the cost of a path: that is always timed forward.
    pub fn estimate_time(&self, mean: &CurrentField, a: [f64; 3], b: [f64; 3]) -> f64 {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if length == 0.0 {
            return 0.0;
        }
        let e = [d[0] / length, d[1] / length, d[2] / length];
        let n = self.samples;
        let piece = length / n as f64;
        let mut total = 0.0;
        for j in 0..n {
            let t = (j as f64 + 0.5) / n as f64;
            let mid = [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]];
            let s = mean
                .current(mid)
                .and_then(|c| ground_speed(c, e, self.speed_mps).ok())
                .unwrap_or(self.speed_mps);
            total += piece / s;
        }
        total
    }
}
