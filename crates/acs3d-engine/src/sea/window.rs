//! Prototype of the sea environment's graph: vehicle limits, the per-source candidate window on
//! the next plane, and a layered shortest path over it (length objective), to be adapted to the
//! engine's environment trait.

use super::{SeaError, SeaFrame, SeaGrid, edge_length};

#[cfg(test)]
#[path = "window_tests.rs"]
mod tests;

/// Relative tolerance of the limit tests, so that a step exactly at a limit is allowed.
const LIMIT_TOLERANCE: f64 = 1e-9;

/// Heading and pitch limits of the vehicle, degrees in (0, 90]; `None` = unlimited.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleLimits {
    pub max_heading_deg: Option<f64>,
    pub max_pitch_deg: Option<f64>,
}

impl VehicleLimits {
    pub fn new(max_heading_deg: Option<f64>, max_pitch_deg: Option<f64>) -> Result<Self, SeaError> {
        for (field, value) in [
            ("max_heading_deg", max_heading_deg),
            ("max_pitch_deg", max_pitch_deg),
        ] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0 && v <= 90.0)
            {
                return Err(SeaError::InvalidField {
                    field,
                    value: v.to_string(),
                    reason: "must be more than 0 and at most 90 degrees",
                });
            }
        }
        Ok(Self {
            max_heading_deg,
            max_pitch_deg,
        })
    }

    fn tan(limit: Option<f64>) -> f64 {
        match limit {
            Some(deg) if deg < 90.0 => deg.to_radians().tan(),
            _ => f64::INFINITY,
        }
    }

    /// A step of `forward` metres along the line, `sideways` across it and `vertical` up or down
    /// is allowed iff |sideways| ≤ forward·tan(max_heading) and
    /// |vertical| ≤ √(forward² + sideways²)·tan(max_pitch).
    pub fn allows(&self, forward: f64, sideways: f64, vertical: f64) -> bool {
        let heading = Self::tan(self.max_heading_deg);
        let pitch = Self::tan(self.max_pitch_deg);
        sideways.abs() <= forward * heading * (1.0 + LIMIT_TOLERANCE)
            && vertical.abs() <= forward.hypot(sideways) * pitch * (1.0 + LIMIT_TOLERANCE)
    }

    /// Refuses a frame whose goal cannot be reached from the start under the pitch limit
    /// (the goal is straight ahead, so the heading limit alone never rules it out).
    pub fn check_reachable(&self, frame: &SeaFrame) -> Result<(), SeaError> {
        let length = frame.plane_spacing_m() * (frame.planes() - 1) as f64;
        let climb = (frame.goal()[2] - frame.start()[2]).abs();
        let allowed = length * Self::tan(self.max_pitch_deg);
        if climb > allowed * (1.0 + LIMIT_TOLERANCE) {
            return Err(SeaError::GoalUnreachable {
                limit: "max_pitch_deg",
                message: format!(
                    "the goal is {climb:.1} m deeper or shallower than the start over {length:.0} m; max_pitch {}° allows {allowed:.1} m",
                    self.max_pitch_deg.unwrap_or(90.0)
                ),
            });
        }
        Ok(())
    }
}

/// A node of the layered graph: the start, the goal, or a frame node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Slot {
    Start,
    Goal,
    Node {
        plane: usize,
        lateral: usize,
        level: usize,
    },
}

/// The sea seabed as a graph: grid, frame, clearance (in the frame) and vehicle limits.
#[derive(Debug, Clone, Copy)]
pub struct SeaGraph<'a> {
    pub grid: &'a SeaGrid,
    pub frame: &'a SeaFrame,
    pub limits: VehicleLimits,
}

impl SeaGraph<'_> {
    pub fn plane_of(&self, slot: Slot) -> usize {
        match slot {
            Slot::Start => 0,
            Slot::Goal => self.frame.planes() - 1,
            Slot::Node { plane, .. } => plane,
        }
    }

    /// Position in metres; the start and goal sit on the line at their own depths.
    pub fn position(&self, slot: Slot) -> [f64; 3] {
        match slot {
            Slot::Start => self.frame.start(),
            Slot::Goal => self.frame.goal(),
            Slot::Node {
                plane,
                lateral,
                level,
            } => self.frame.node_position(plane, lateral, level),
        }
    }

    fn offset(&self, slot: Slot) -> f64 {
        match slot {
            Slot::Node { lateral, .. } => self.frame.offset_of_lateral(lateral),
            _ => 0.0,
        }
    }

    /// The step from `a` to `b` (on the next plane) keeps the limits, and the segment keeps
    /// clearance from the original seabed.
    pub fn edge_allowed(&self, a: Slot, b: Slot) -> bool {
        let (pa, pb) = (self.position(a), self.position(b));
        let sideways = self.offset(b) - self.offset(a);
        self.limits
            .allows(self.frame.plane_spacing_m(), sideways, pb[2] - pa[2])
            && self.frame.segment_clear(self.grid, pa, pb)
    }

    /// Lateral and level index ranges (inclusive) on the next plane that the limits can allow
    /// from `from`: a box around the source, so the work per source grows with the window.
    pub fn window(&self, from: Slot) -> ([usize; 2], [usize; 2]) {
        let frame = self.frame;
        let spacing = frame.plane_spacing_m();
        let heading = VehicleLimits::tan(self.limits.max_heading_deg);
        let pitch = VehicleLimits::tan(self.limits.max_pitch_deg);
        let reach_sideways = spacing * heading * (1.0 + LIMIT_TOLERANCE);
        let source_offset = self.offset(from);
        let centre = (frame.laterals() / 2) as f64;
        let lateral_step = frame.offset_of_lateral(1) - frame.offset_of_lateral(0);
        let clamp = |v: f64, top: usize| v.clamp(0.0, top as f64) as usize;
        let lateral_of = |offset: f64| centre + offset / lateral_step;
        let top_lateral = frame.laterals() - 1;
        let lateral_lo = clamp(
            lateral_of(source_offset - reach_sideways).ceil(),
            top_lateral,
        );
        let lateral_hi = clamp(
            lateral_of(source_offset + reach_sideways).floor(),
            top_lateral,
        );
        let widest = reach_sideways.min(frame.laterals() as f64 * lateral_step);
        let reach_vertical = spacing.hypot(widest) * pitch * (1.0 + LIMIT_TOLERANCE);
        let depth = -self.position(from)[2];
        let level_step = frame.depth_of_level(1) - frame.depth_of_level(0);
        let level_of = |d: f64| (d - frame.depth_of_level(0)) / level_step;
        let top_level = frame.levels() - 1;
        let level_lo = clamp(level_of(depth - reach_vertical).ceil(), top_level);
        let level_hi = clamp(level_of(depth + reach_vertical).floor(), top_level);
        ([lateral_lo, lateral_hi], [level_lo, level_hi])
    }

    /// The allowed targets of `from` on the next plane, in lateral-then-level order.
    pub fn candidates(&self, from: Slot) -> Vec<Slot> {
        let next = self.plane_of(from) + 1;
        if next >= self.frame.planes() {
            return Vec::new();
        }
        if next == self.frame.planes() - 1 {
            return if self.edge_allowed(from, Slot::Goal) {
                vec![Slot::Goal]
            } else {
                Vec::new()
            };
        }
        let ([l0, l1], [h0, h1]) = self.window(from);
        let mut out = Vec::new();
        for lateral in l0..=l1 {
            for level in h0..=h1 {
                let to = Slot::Node {
                    plane: next,
                    lateral,
                    level,
                };
                if self.frame.node_free(self.grid, next, lateral, level)
                    && self.edge_allowed(from, to)
                {
                    out.push(to);
                }
            }
        }
        out
    }

    /// Shortest start→goal path by length over the layered graph (plane by plane), or `None`.
    pub fn shortest_path(&self) -> Option<(f64, Vec<Slot>)> {
        let (laterals, levels) = (self.frame.laterals(), self.frame.levels());
        let index = |slot: Slot| match slot {
            Slot::Node { lateral, level, .. } => lateral * levels + level,
            _ => 0,
        };
        let mut best: Vec<Vec<(f64, Option<Slot>)>> = vec![vec![(f64::INFINITY, None); 1]];
        best[0][0] = (0.0, None);
        let mut frontier = vec![Slot::Start];
        for plane in 1..self.frame.planes() {
            let size = if plane == self.frame.planes() - 1 {
                1
            } else {
                laterals * levels
            };
            let mut here = vec![(f64::INFINITY, None); size];
            for &from in &frontier {
                let base = best[plane - 1][index(from)].0;
                for to in self.candidates(from) {
                    let cost = base + edge_length(self.position(from), self.position(to));
                    let entry = &mut here[index(to)];
                    if cost < entry.0 {
                        *entry = (cost, Some(from));
                    }
                }
            }
            frontier = (0..size)
                .filter(|&i| here[i].0.is_finite())
                .map(|i| {
                    if plane == self.frame.planes() - 1 {
                        Slot::Goal
                    } else {
                        Slot::Node {
                            plane,
                            lateral: i / levels,
                            level: i % levels,
                        }
                    }
                })
                .collect();
            best.push(here);
        }
        let last = self.frame.planes() - 1;
        let (cost, _) = best[last][0];
        if !cost.is_finite() {
            return None;
        }
        let mut path = vec![Slot::Goal];
        let mut slot = Slot::Goal;
        for plane in (1..=last).rev() {
            let previous = best[plane][index(slot)].1?;
            path.push(previous);
            slot = previous;
        }
        path.reverse();
        Some((cost, path))
    }
}
