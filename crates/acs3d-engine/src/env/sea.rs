//! A sea-level seabed as an environment (`datum = "sea-level"`): planes perpendicular to any
//! start→goal line over a georeferenced grid, depth levels below the surface, land never entered.
//!
//! Geometry and the exact tests live in [`crate::sea`]; this module maps them onto the layered
//! graph. Model coordinates are (distance along the line, signed offset to the left of it,
//! elevation) in km, so edge lengths are the Euclidean lengths of the segments in the map.
//! Just over 500 lines because the `Environment` impl carries the currents' methods (time cost,
//! energy, the clock) beside the geometry's, each a short delegation to `sea_currents.rs`; the
//! allowed-target verdicts are the next piece to move.

use std::sync::Arc;

use super::{AxisMap, EnvError, Objective, Obstacles, ScenarioMeta, VehicleLimits, Window};
use super::{Environment, Layer, Span, euclid, lattice_offset_lengths, limits::PreparedLimits};
use crate::currents::{SegmentChoice, TimeObjective};
use crate::sea::SeaPoint;
use crate::sea::{CellUnits, FrameSpec, SeaError, SeaFrame, SeaGrid};
use crate::terrain::{GeoGrid, SALISH_SEA_ASC, parse_esri_ascii_georeferenced};

/// A sea-level seabed: a georeferenced grid of elevations in metres (negative below the sea
/// surface), the frame along its start→goal line, and vehicle limits.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaSpec {
    pub name: String,
    pub grid: GeoGrid,
    pub cell_units: CellUnits,
    pub frame: FrameSpec,
    pub limits: VehicleLimits,
    /// Currents and the time objective; `None`: the length objective.
    pub currents: Option<TimeObjective>,
}

use sea_currents::check_currents;

#[path = "sea_currents.rs"]
mod sea_currents;

#[path = "sea_span.rs"]
mod sea_span;

/// The sea seabed: grid (original values), frame, limits; lateral index `half` is the line.
#[derive(Debug)]
pub struct SeaEnv {
    grid: SeaGrid,
    frame: SeaFrame,
    limit_test: PreparedLimits,
    half: usize,
    /// Grid slots (i, k) of the start on plane 0 and of the goal on the last plane.
    start_slot: (usize, usize),
    goal_slot: (usize, usize),
    /// Model coordinates of the lattice, km: plane distance, lateral offset, level elevation.
    travel: Vec<f64>,
    lateral: Vec<f64>,
    vertical: Vec<f64>,
    /// Currents and the time objective (`None`: length); see `sea_currents.rs`.
    currents: Option<TimeObjective>,
}

impl SeaEnv {
    fn last_plane(&self) -> usize {
        self.travel.len() - 1
    }

    /// Metres (x east, y north, z up) of a node; the start and goal slots are the true endpoints.
    fn metres(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        if plane == 0 && (i, k) == self.start_slot {
            self.frame.start()
        } else if plane == self.last_plane() && (i, k) == self.goal_slot {
            self.frame.goal()
        } else {
            self.frame.node_position(plane, i, k)
        }
    }

    /// Signed lateral offset (m) of a node: the endpoints lie on the line.
    fn offset_m(&self, plane: usize, i: usize, k: usize) -> f64 {
        let endpoint = (plane == 0 && (i, k) == self.start_slot)
            || (plane == self.last_plane() && (i, k) == self.goal_slot);
        if endpoint {
            0.0
        } else {
            self.frame.offset_of_lateral(i)
        }
    }

    /// The vehicle limits for one segment (forward step = the plane spacing).
    fn within_limits(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> bool {
        self.limit_test.is_unlimited() || {
            let (p, q) = (self.metres(a, fi, fk), self.metres(a + 1, ti, tk));
            self.limit_test.allows(
                self.frame.plane_spacing_m(),
                self.offset_m(a + 1, ti, tk) - self.offset_m(a, fi, fk),
                q[2] - p[2],
            )
        }
    }

    fn clears(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> bool {
        self.frame.segment_clear(
            &self.grid,
            self.metres(a, fi, fk),
            self.metres(a + 1, ti, tk),
        )
    }

    /// Index range `[lo, hi)` of the values `lo_m ..= hi_m` on an axis `origin + n·step`
    /// (`n < count`), widened by one on each side so that rounding never cuts a member.
    fn index_range(origin: f64, step: f64, count: usize, lo_m: f64, hi_m: f64) -> (usize, usize) {
        let (a, b) = ((lo_m - origin) / step, (hi_m - origin) / step);
        let (a, b) = (a.min(b), a.max(b));
        let lo = (a.floor() - 1.0).max(0.0);
        let hi = (b.ceil() + 2.0).min(count as f64);
        if hi <= lo {
            (0, 0)
        } else {
            (lo as usize, hi as usize)
        }
    }
}

impl Environment for SeaEnv {
    fn planes(&self) -> usize {
        self.travel.len()
    }

    fn grid(&self) -> (usize, usize) {
        (self.lateral.len(), self.vertical.len())
    }

    fn position(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        [
            self.travel[plane],
            self.offset_m(plane, i, k) / 1000.0,
            self.metres(plane, i, k)[2] / 1000.0,
        ]
    }

    /// (plane, lateral offset in spacings from the line, level from the shallowest).
    fn labels(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        [plane as f64, i as f64 - self.half as f64, k as f64]
    }

    fn node_free(&self, plane: usize, i: usize, k: usize) -> bool {
        self.frame.node_free(&self.grid, plane, i, k)
    }

    fn candidate_window(&self, a: usize, from: (usize, usize)) -> Window {
        let (ni, nk) = self.grid();
        if a + 1 == self.last_plane() {
            let (gi, gk) = self.goal_slot;
            return Window {
                i0: gi as u16,
                i1: gi as u16 + 1,
                k0: gk as u16,
                k1: gk as u16 + 1,
            };
        }
        let dx = self.frame.plane_spacing_m();
        let p = self.metres(a, from.0, from.1);
        let offset = self.offset_m(a, from.0, from.1);
        let spacing = self.frame.offset_of_lateral(1) - self.frame.offset_of_lateral(0);
        let origin = self.frame.offset_of_lateral(0);
        let (i0, i1) = match self.limit_test.max_lateral(dx) {
            Some(reach) => Self::index_range(origin, spacing, ni, offset - reach, offset + reach),
            None => (0, ni),
        };
        if i0 >= i1 {
            return Window::default();
        }
        let dys = (i0..i1).map(|i| self.frame.offset_of_lateral(i) - offset);
        let (k0, k1) = match self.limit_test.max_vertical(dx, dys) {
            Some(reach) => {
                let top = -self.frame.depth_of_level(0);
                let step = -(self.frame.depth_of_level(1) - self.frame.depth_of_level(0));
                Self::index_range(top, step, nk, p[2] - reach, p[2] + reach)
            }
            None => (0, nk),
        };
        Window {
            i0: i0 as u16,
            i1: i1 as u16,
            k0: k0 as u16,
            k1: k1 as u16,
        }
    }

    fn segment_allowed(&self, a: usize, from: (usize, usize), to: (usize, usize)) -> bool {
        self.within_limits(a, from, to) && self.clears(a, from, to) && self.passable(a, from, to)
    }

    /// Per target column one bisection: raising a segment's far end (a shallower level) keeps
    /// it clear of the seabed, and every level is under the surface, so the clear levels of a
    /// column are the shallowest ones up to a threshold.
    fn allowed_targets(
        &self,
        a: usize,
        from: (usize, usize),
        window: Window,
        target_free: &[bool],
        out: &mut Vec<u8>,
    ) {
        let nk = self.vertical.len();
        let (k0, k1) = (window.k0 as usize, window.k1 as usize);
        out.clear();
        for ti in window.i0 as usize..window.i1 as usize {
            let clear = |tk: usize| self.clears(a, from, (ti, tk));
            // The number of clear levels from k0 on: clear(k) holds for k0 ≤ k < threshold.
            let threshold = if k0 >= k1 || !clear(k0) {
                k0
            } else {
                let (mut lo, mut hi) = (k0 + 1, k1);
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if clear(mid) {
                        lo = mid + 1;
                    } else {
                        hi = mid;
                    }
                }
                lo
            };
            for tk in k0..k1 {
                // The currents' test is not monotone in the level: taken per target, last.
                out.push(u8::from(
                    tk < threshold
                        && target_free[ti * nk + tk]
                        && self.within_limits(a, from, (ti, tk))
                        && self.passable(a, from, (ti, tk)),
                ));
            }
        }
    }

    fn edge_cost(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> f64 {
        match &self.currents {
            Some(t) if t.clock.is_some() => self.estimate_time(a, (fi, fk), (ti, tk), t),
            // Only allowed segments are costed, and those are passable.
            Some(_) => self
                .travel_cost(a, (fi, fk), (ti, tk))
                .unwrap_or(f64::INFINITY),
            None => euclid(self.position(a, fi, fk), self.position(a + 1, ti, tk)),
        }
    }

    /// The offset table holds only when the start and goal sit exactly on lattice nodes, and
    /// never under currents (a segment's time depends on where it lies).
    fn offset_costs(&self) -> Option<Vec<f64>> {
        if self.currents.is_some() {
            return None;
        }
        let last = self.last_plane();
        let on_lattice = |plane: usize, (i, k): (usize, usize)| {
            self.position(plane, i, k) == [self.travel[plane], self.lateral[i], self.vertical[k]]
        };
        if on_lattice(0, self.start_slot) && on_lattice(last, self.goal_slot) {
            lattice_offset_lengths(&self.travel, &self.lateral, &self.vertical)
        } else {
            None
        }
    }

    /// Under currents: seconds per km at the fastest ground speed, V + max |c| (eq. (C1)), or
    /// the least watt-hours per km over the vehicle's speeds at that ground speed.
    fn cost_per_distance(&self) -> f64 {
        self.currents
            .as_ref()
            .map_or(1.0, TimeObjective::cost_per_km_bound)
    }

    fn segment_choice(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
    ) -> Option<SegmentChoice> {
        self.choice(a, from, to)
    }

    /// Under currents every cost is dear: (C2) takes four field interpolations and a square
    /// root per piece, a vehicle speed model tries several speeds, and a field that changes with
    /// time gives the estimate in the mean field that every candidate of every ant weighs (the
    /// clocked time of the move taken is computed apart). The table holds the same values the
    /// environment computes, so results do not change, only the memory estimate (8 bytes per
    /// allowed move).
    fn tabulate_costs(&self) -> bool {
        self.currents.is_some()
    }

    fn battery_wh(&self) -> Option<f64> {
        self.currents.as_ref().and_then(TimeObjective::battery_wh)
    }

    fn data_bytes(&self) -> u64 {
        self.currents.as_ref().map_or(0, |t| {
            t.field.memory_bytes() + t.clock.as_ref().map_or(0, |s| s.memory_bytes())
        })
    }

    fn time_varying(&self) -> bool {
        self.currents.as_ref().is_some_and(|t| t.clock.is_some())
    }

    fn edge_costs_at(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
        clocks: [f64; 3],
    ) -> [Option<f64>; 3] {
        match self.currents.as_ref().and_then(|t| t.clock.as_ref()) {
            Some(_) => self.travel_times_at(a, from, to, clocks),
            None => {
                let cost = Some(self.edge_cost(a, from, to));
                clocks.map(|_| cost)
            }
        }
    }

    fn edge_cost_at(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
        clock: f64,
    ) -> Option<f64> {
        match self.currents.as_ref().and_then(|t| t.clock.as_ref()) {
            Some(_) => self.travel_time_at(a, from, to, clock),
            None => Some(self.edge_cost(a, from, to)),
        }
    }

    fn clock_step(&self, clock: f64) -> f64 {
        self.currents
            .as_ref()
            .and_then(|t| t.clock.as_ref())
            .map_or(0.0, |s| s.interval_at(clock))
    }

    fn span(&self, from: (usize, usize, usize), to: (usize, usize, usize)) -> Span {
        self.leg(from, to)
    }

    /// Model coordinates are km.
    fn metres_per_unit(&self) -> Option<f64> {
        Some(1000.0)
    }

    fn map_position(&self, plane: usize, i: usize, k: usize) -> Option<[f64; 3]> {
        let [x, y, z] = self.metres(plane, i, k);
        let (east, north) = self.grid.to_map(x, y);
        Some([east, north, z])
    }

    /// The seabed under the node columns (elevation in km, NaN where the grid has no value).
    fn layers(&self) -> Vec<Layer> {
        let mut heights = Vec::with_capacity(self.travel.len() * self.lateral.len());
        for plane in 0..self.travel.len() {
            for i in 0..self.lateral.len() {
                let [x, y, _] = self.frame.node_position(plane, i, 0);
                heights.push(self.grid.seabed(x, y).map_or(f64::NAN, |s| s / 1000.0));
            }
        }
        let surface = Layer::Surface {
            travel: self.travel.clone(),
            lateral: self.lateral.clone(),
            heights,
            clearance: self.frame.clearance_m() / 1000.0,
        };
        std::iter::once(surface)
            .chain(self.currents_layer())
            .collect()
    }
}

impl SeaSpec {
    /// The shipped real example (`experiments/scenarios/salish-sea.toml`): the Pacific off Vancouver Island
    /// to the east end of the Strait of Juan de Fuca under 45° heading and 30° pitch.
    pub fn salish_sea() -> SeaSpec {
        let geo = parse_esri_ascii_georeferenced(SALISH_SEA_ASC).expect("the shipped grid parses");
        let p = geo.placement;
        let at = |col: f64, row: f64, depth_m: f64| SeaPoint {
            east: p.west + col * p.dx,
            north: p.south + row * p.dy,
            depth_m,
        };
        SeaSpec {
            name: "salish-sea".into(),
            grid: geo,
            cell_units: CellUnits::Degrees,
            frame: FrameSpec {
                start: at(2.0, 19.0, 20.0),
                goal: at(62.0, 12.0, 20.0),
                depth_m: [5.0, 65.0],
                level_m: 20.0,
                plane_spacing_m: None,
                lateral_spacing_m: 1000.0,
                corridor_m: 30_000.0,
                clearance_m: 2.0,
            },
            limits: VehicleLimits {
                max_heading_deg: Some(45.0),
                max_pitch_deg: Some(30.0),
                max_turn_deg: None,
            },
            currents: None,
        }
    }
}

/// Refuses a goal that the pitch limit cannot reach. The goal lies on the line, so the heading
/// limit alone never rules it out; the steepest climb a segment can make is over its longest
/// horizontal run, the plane spacing and a sideways step bounded by the heading and the corridor.
fn check_reachable(spec: &SeaSpec, frame: &SeaFrame) -> Result<(), EnvError> {
    let limits = spec.limits.prepared();
    let dx = frame.plane_spacing_m();
    let across = 2.0 * frame.offset_of_lateral(frame.laterals() - 1);
    let sideways = limits.max_lateral(dx).map_or(across, |r| r.min(across));
    let segments = frame.planes() - 1;
    let Some(per_segment) = limits.max_vertical(dx, std::iter::once(sideways)) else {
        return Ok(());
    };
    let climb = (frame.goal()[2] - frame.start()[2]).abs();
    let allowed = per_segment * segments as f64;
    if climb > allowed {
        return Err(SeaError::GoalUnreachable {
            limit: "max_pitch_deg",
            message: format!(
                "the goal is {climb:.1} m deeper or shallower than the start over {segments} segments of {dx:.1} m; max_pitch {}° allows {:.1} m",
                spec.limits.max_pitch_deg.unwrap_or(90.0),
                allowed / (1.0 + crate::env::limits::LIMIT_TOLERANCE)
            ),
        }
        .into());
    }
    Ok(())
}

/// Validates a sea spec and builds its environment, for the layered graph (`scenario.rs`); the
/// frame's node counts are held to `max_memory_bytes` before its band check visits every column.
pub(crate) fn build(
    spec: &SeaSpec,
    max_memory_bytes: u64,
) -> Result<(Arc<dyn Environment>, ScenarioMeta), EnvError> {
    spec.limits.validate()?;
    let grid = SeaGrid::new(&spec.grid, spec.cell_units)?;
    let frame = SeaFrame::new_within(&grid, &spec.frame, &spec.name, max_memory_bytes)?;
    if frame.planes() < 3 {
        return Err(SeaError::InvalidField {
            field: "plane_spacing_m",
            value: format!("{}", frame.plane_spacing_m()),
            reason: "start and goal must be at least two planes apart",
        }
        .into());
    }
    check_reachable(spec, &frame)?;
    if let Some(currents) = &spec.currents {
        check_currents(spec, &grid, &frame, currents)?;
    }
    let (ni, nk) = (frame.laterals(), frame.levels());
    let half = ni / 2;
    // The endpoints' slots: on the line, at the level nearest their depth.
    let level_of = |depth: f64| {
        let step = frame.depth_of_level(1) - frame.depth_of_level(0);
        let k = ((depth - frame.depth_of_level(0)) / step).round();
        (k.max(0.0) as usize).min(nk - 1)
    };
    let start_slot = (half, level_of(spec.frame.start.depth_m));
    let goal_slot = (half, level_of(spec.frame.goal.depth_m));
    let spacing_km = frame.plane_spacing_m() / 1000.0;
    let env = SeaEnv {
        travel: (0..frame.planes()).map(|p| p as f64 * spacing_km).collect(),
        lateral: (0..ni)
            .map(|i| frame.offset_of_lateral(i) / 1000.0)
            .collect(),
        vertical: (0..nk).map(|k| -frame.depth_of_level(k) / 1000.0).collect(),
        grid,
        frame,
        limit_test: spec.limits.prepared(),
        half,
        start_slot,
        goal_slot,
        currents: spec.currents.clone(),
    };
    let (dx, dy) = env.grid.spacing_m();
    let meta = ScenarioMeta {
        name: spec.name.clone(),
        description: format!(
            "sea-level seabed {} × {} cells of {dx:.1} × {dy:.1} m, {} planes {:.1} m apart, {ni} lateral × {nk} levels",
            env.grid.cols(),
            env.grid.rows(),
            env.frame.planes(),
            env.frame.plane_spacing_m(),
        ),
        unit: match &env.currents {
            Some(t) if t.is_energy() => "Wh",
            Some(_) => "s",
            None => "km",
        },
        axes: AxisMap {
            travel: 0,
            lateral: 1,
            vertical: 2,
        },
        start: start_slot,
        goal: goal_slot,
        step_limit: None,
        final_jump_unchecked: false,
        objective: match &env.currents {
            Some(t) if t.is_energy() => Objective::Energy,
            Some(_) => Objective::Time,
            None => Objective::Length,
        },
        obstacles: Obstacles::Sea,
        turn: spec.limits.turn(),
    };
    Ok((Arc::new(env), meta))
}
