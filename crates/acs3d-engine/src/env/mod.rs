//! The environment seam: what a scenario kind owns (geometry, segment test, edge cost, layers).
//!
//! The layered graph ([`crate::graph`]) and every colony see a scenario only through slot
//! indices, windows, allowed tests and costs; where nodes lie, which segments are clear and what
//! a move costs is the environment's business. Spheres ([`spheres`]) and seabeds ([`seabed`])
//! are the two kinds today; a new kind is one more implementation of [`Environment`].

pub mod limits;
pub mod sea;
pub mod seabed;
pub mod spheres;

use std::fmt;

use thiserror::Error;

use crate::currents::{CurrentError, SegmentChoice};
use crate::geometry::Sphere;
use crate::sea::SeaError;
use crate::terrain::{Terrain, TerrainError};

pub use limits::{TurnLimit, VehicleLimits};

/// What a scenario kind refuses in its spec: a bad terrain, a bad sea-level grid or frame, or a
/// field out of range. Each message names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EnvError {
    #[error(transparent)]
    Terrain(#[from] TerrainError),
    #[error(transparent)]
    Sea(#[from] SeaError),
    #[error(transparent)]
    Currents(#[from] CurrentError),
    #[error("invalid scenario field {field}: {message}")]
    InvalidScenario { field: String, message: String },
}

/// The error of a scenario field out of range.
pub(crate) fn invalid(field: &str, message: String) -> EnvError {
    EnvError::InvalidScenario {
        field: field.to_string(),
        message,
    }
}

/// What a path costs (paper eq. (2.2)–(2.3), or the book program's fitness).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Sum of Euclidean segment lengths in physical units (eq. (2.2)–(2.3)).
    Length,
    /// The teaching program's fitness, in grid units with heights unscaled:
    /// F = Σ_{j=2..21} [√(1 + Δy_j² + Δh_j²) + |h_j|] (docs/algorithm.md, "The book program").
    BookFitness,
    /// Sum of segment times in seconds through a current field (docs/currents.md, eq. (C2));
    /// sea-level seabeds with currents only.
    Time,
    /// Sum of segment energies in watt-hours, each segment flown at the vehicle's speed of
    /// least energy P(V)·T(V) (docs/currents.md, eqs. (E1)–(E4)); sea-level seabeds with
    /// currents and a power model only.
    Energy,
}

/// How the seabed table's rows and columns map onto the travel and lateral axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TableOrientation {
    /// H(x, y) = row x, column y: the paper's reading, where its start and goal lie on the seabed.
    RowIsTravel,
    /// H(y, x) = row y, column x: the book program's reading.
    RowIsLateral,
}

/// Which physical axis (0 = x, 1 = y, 2 = z) each model axis is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisMap {
    pub travel: usize,
    pub lateral: usize,
    pub vertical: usize,
}

/// The bounding box, in target grid indices (half-open), of one node's allowed set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Window {
    pub i0: u16,
    pub i1: u16,
    pub k0: u16,
    pub k1: u16,
}

impl Window {
    pub fn is_empty(&self) -> bool {
        self.i0 >= self.i1 || self.k0 >= self.k1
    }

    /// How many candidates a colony weighs from this node.
    pub fn area(&self) -> usize {
        if self.is_empty() {
            0
        } else {
            (self.i1 - self.i0) as usize * (self.k1 - self.k0) as usize
        }
    }
}

/// What a scenario kind hands to the layered graph besides its environment (`model.rs`).
pub(crate) struct ScenarioMeta {
    pub name: String,
    pub description: String,
    pub unit: &'static str,
    pub axes: AxisMap,
    /// Grid indices (i, k) of the start on plane 0 and of the goal on the last plane.
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub step_limit: Option<usize>,
    pub final_jump_unchecked: bool,
    pub objective: Objective,
    pub obstacles: Obstacles,
    /// `max_turn_deg`, applied along paths (not by the allowed sets).
    pub turn: Option<TurnLimit>,
}

impl std::fmt::Debug for ScenarioMeta {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ScenarioMeta")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// One scenario kind's geometry on a layered grid of `planes()` planes of `grid()` nodes each.
///
/// Node (plane, i, k) has lateral index i and vertical index k; slot = i · nk + k. Planes 0 and
/// N hold only the start and the goal (the graph builder ignores [`Environment::node_free`] there).
///
/// The exact optimum needs nothing beyond this trait: it runs a dynamic programme over the
/// allowed sets with [`Environment::edge_cost`], which must be additive over segments.
pub trait Environment: fmt::Debug + Send + Sync {
    /// Number of planes Π_0 … Π_N.
    fn planes(&self) -> usize;

    /// Lateral × vertical node counts of every plane.
    fn grid(&self) -> (usize, usize);

    /// Model coordinates (travel, lateral, vertical) of a node, in the scenario's cost unit.
    fn position(&self, plane: usize, i: usize, k: usize) -> [f64; 3];

    /// Grid numbers of a node as the scenario's source counts them: (plane, lateral, vertical).
    fn labels(&self, plane: usize, i: usize, k: usize) -> [f64; 3];

    /// Whether an interior node exists and is free of obstacles.
    fn node_free(&self, plane: usize, i: usize, k: usize) -> bool;

    /// The box of targets on plane `a + 1` worth testing from `from` on plane `a` (half-open
    /// grid indices). Targets outside it are never allowed; limits shrink it.
    fn candidate_window(&self, a: usize, from: (usize, usize)) -> Window;

    /// Definition 1 plus the scenario's rules (step limit, vehicle limits) for one segment
    /// between free nodes (plane a, from) and (plane a + 1, to).
    fn segment_allowed(&self, a: usize, from: (usize, usize), to: (usize, usize)) -> bool;

    /// Writes, for every target of `window` in row-major order, 1 if the move is allowed and the
    /// target is free (`target_free[slot]`), else 0. The default tests target by target; a kind
    /// with structure (a seabed: raising a target keeps a segment clear) may do it faster, but
    /// must give the same answers as [`Environment::segment_allowed`].
    fn allowed_targets(
        &self,
        a: usize,
        from: (usize, usize),
        window: Window,
        target_free: &[bool],
        out: &mut Vec<u8>,
    ) {
        let nk = self.grid().1;
        out.clear();
        for i in window.i0 as usize..window.i1 as usize {
            for k in window.k0 as usize..window.k1 as usize {
                out.push(u8::from(
                    target_free[i * nk + k] && self.segment_allowed(a, from, (i, k)),
                ));
            }
        }
    }

    /// Cost of the move from (plane a, from) to (plane a + 1, to). It need not be symmetric:
    /// a colony moving towards the start still pays `edge_cost(a, to_node, from_node)` of the
    /// start-to-goal direction, so direction-dependent costs (currents) fit.
    fn edge_cost(&self, a: usize, from: (usize, usize), to: (usize, usize)) -> f64;

    /// Whether a move's cost depends on the time it starts (currents that change with time):
    /// then [`Environment::edge_cost`] is a time-independent estimate and
    /// [`Environment::edge_costs_at`] the cost.
    fn time_varying(&self) -> bool {
        false
    }

    /// The cost of the move from (plane a, from) to (plane a + 1, to) started at each of
    /// `clocks` (seconds after the departure), `None` where it is impassable then. The
    /// default, for costs that do not depend on time: [`Environment::edge_cost`] at each.
    fn edge_costs_at(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
        clocks: [f64; 3],
    ) -> [Option<f64>; 3] {
        let cost = Some(self.edge_cost(a, from, to));
        clocks.map(|_| cost)
    }

    /// [`Environment::edge_costs_at`] at one start only (a colony's path timed forward).
    fn edge_cost_at(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
        _clock: f64,
    ) -> Option<f64> {
        Some(self.edge_cost(a, from, to))
    }

    /// The interval between the time steps around `clock` (0 without time steps): the scale of
    /// the exact optimum's FIFO probes.
    fn clock_step(&self, _clock: f64) -> f64 {
        0.0
    }

    /// When every edge cost depends on the grid offset (Δi, Δk) only: the costs indexed by
    /// `(Δi + ni − 1) · (2nk − 1) + (Δk + nk − 1)`, so colonies can use one small table.
    fn offset_costs(&self) -> Option<Vec<f64>> {
        None
    }

    /// What the figures draw besides the path, as plain data in model coordinates.
    fn layers(&self) -> Vec<Layer>;

    /// The objective's cost per model unit of straight-line distance, as a lower bound of the
    /// cost of covering it (the goal heuristic adds the distance still to go): 1 when costs are
    /// lengths; seconds per km at the fastest ground speed under currents.
    fn cost_per_distance(&self) -> f64 {
        1.0
    }

    /// Map coordinates of a node for GIS tools: (east, north) in the grid's own map units and
    /// the elevation in metres. `None`: the scenario's own (x, y, z) serve.
    fn map_position(&self, _plane: usize, _i: usize, _k: usize) -> Option<[f64; 3]> {
        None
    }

    /// The segment from (plane a, from) to (plane a + 1, to) as the vehicle flies it: its speed,
    /// time and energy. `None` for an environment without a vehicle speed model (or a segment no
    /// speed can fly).
    fn segment_choice(
        &self,
        _a: usize,
        _from: (usize, usize),
        _to: (usize, usize),
    ) -> Option<SegmentChoice> {
        None
    }

    /// Whether edge costs are dear enough (several speeds tried per segment) that the layered
    /// graph should compute each allowed one once, at build, into a table.
    fn tabulate_costs(&self) -> bool {
        false
    }

    /// The battery (watt-hours) that a path's energy must not exceed, under the energy
    /// objective.
    fn battery_wh(&self) -> Option<f64> {
        None
    }

    /// Bytes of the environment's own data that a run keeps (a current field), for the
    /// memory estimate; node and window tables are counted by the graph.
    fn data_bytes(&self) -> u64 {
        0
    }

    /// A straight leg from node `from` = (plane, i, k) to node `to` on a later plane, skipping
    /// the planes between (a thinned route's leg): the same segment test, vehicle limits and
    /// cost as [`Environment::segment_allowed`] and [`Environment::edge_cost`] give for one
    /// plane apart. [`Span::Unsupported`] for a kind without such a test.
    fn span(&self, _from: (usize, usize, usize), _to: (usize, usize, usize)) -> Span {
        Span::Unsupported
    }

    /// Metres per model unit of length, where the kind's model coordinates are lengths on the
    /// ground (a sea-level seabed: 1000, its model unit is the km); `None` elsewhere.
    fn metres_per_unit(&self) -> Option<f64> {
        None
    }
}

/// What [`Environment::span`] says of a leg across several planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// The leg is allowed and costs this much in the objective's unit.
    Allowed(f64),
    /// The leg breaks a vehicle limit, the clearance, or (under currents) has no headway.
    Refused,
    /// The scenario kind has no leg test across planes.
    Unsupported,
}

/// A drawing layer of a scenario, in model coordinates (travel, lateral, vertical).
#[derive(Debug, Clone, PartialEq)]
pub enum Layer {
    /// Spherical obstacles; `radius` includes the safety margin.
    Spheres(Vec<LayerSphere>),
    /// A surface height over (travel, lateral): `heights[t * lateral.len() + l]` at
    /// (`travel[t]`, `lateral[l]`), in the vertical model unit, plus the clearance kept above it.
    Surface {
        travel: Vec<f64>,
        lateral: Vec<f64>,
        heights: Vec<f64>,
        clearance: f64,
    },
    /// The horizontal current at every node, in m/s along the model's travel and lateral axes:
    /// `along[(t * lateral.len() + l) * depth_m.len() + k]` at (`travel[t]`, `lateral[l]`) and
    /// the node level `k`, `depth_m[k]` metres below the surface; NaN where there is none.
    Currents {
        travel: Vec<f64>,
        lateral: Vec<f64>,
        depth_m: Vec<f64>,
        along: Vec<f64>,
        across: Vec<f64>,
    },
}

/// One sphere of a [`Layer::Spheres`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerSphere {
    pub centre: [f64; 3],
    pub radius: f64,
}

/// The obstacles a scenario was built from, kept for the runner's figures until they draw
/// [`Environment::layers`] (a new kind describes itself through layers only).
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacles {
    Spheres {
        spheres: Vec<Sphere>,
        margin: f64,
    },
    Seabed {
        terrain: Terrain,
        orientation: TableOrientation,
        /// Kilometres between table cells, on both horizontal axes.
        cell_km: f64,
        clearance_m: f64,
    },
    /// A sea-level seabed: figures draw it from [`Environment::layers`].
    Sea,
}

/// Euclidean distance between two model positions (eq. (2.2)); one formula for every caller so
/// that costs computed in different places agree to the last bit.
#[inline]
pub fn euclid(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
}

fn uniform_spacing(values: &[f64]) -> bool {
    if values.len() < 3 {
        return true;
    }
    let step = values[1] - values[0];
    values
        .windows(2)
        .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-12 * step.abs().max(1.0))
}

/// Segment length by grid offset on an axis-aligned lattice, when every axis is uniformly spaced
/// (so that η^β of the segment heuristic depends on the offset only: one small table).
pub(crate) fn lattice_offset_lengths(
    travel: &[f64],
    lateral: &[f64],
    vertical: &[f64],
) -> Option<Vec<f64>> {
    if !uniform_spacing(travel) || !uniform_spacing(lateral) || !uniform_spacing(vertical) {
        return None;
    }
    let (ni, nk) = (lateral.len(), vertical.len());
    let dt = travel[1] - travel[0];
    let du = if ni > 1 { lateral[1] - lateral[0] } else { 0.0 };
    let dv = if nk > 1 {
        vertical[1] - vertical[0]
    } else {
        0.0
    };
    let mut table = Vec::with_capacity((2 * ni - 1) * (2 * nk - 1));
    for di in 0..(2 * ni - 1) {
        for dk in 0..(2 * nk - 1) {
            let u = (di as f64 - (ni - 1) as f64) * du;
            let v = (dk as f64 - (nk - 1) as f64) * dv;
            table.push((dt * dt + u * u + v * v).sqrt());
        }
    }
    Some(table)
}

/// The candidate box of a lattice source under a step limit and vehicle limits: Δi, Δk within
/// `step_limit`, and within what the limits allow for the forward step `dx` (with the same
/// tolerance as the limit test, so that the box never cuts an allowed target).
pub(crate) fn lattice_candidate_window(
    lateral: &[f64],
    vertical: &[f64],
    from: (usize, usize),
    dx: f64,
    step_limit: Option<usize>,
    limits: &limits::PreparedLimits,
) -> Window {
    let (ni, nk) = (lateral.len(), vertical.len());
    let (fi, fk) = from;
    let (mut i0, mut i1, mut k0, mut k1) = (0, ni, 0, nk);
    if let Some(w) = step_limit {
        i0 = fi.saturating_sub(w);
        i1 = (fi + w + 1).min(ni);
        k0 = fk.saturating_sub(w);
        k1 = (fk + w + 1).min(nk);
    }
    if let Some(max_dy) = limits.max_lateral(dx) {
        while i0 < fi && (lateral[i0] - lateral[fi]).abs() > max_dy {
            i0 += 1;
        }
        while i1 > fi + 1 && (lateral[i1 - 1] - lateral[fi]).abs() > max_dy {
            i1 -= 1;
        }
    }
    if let Some(max_dz) = limits.max_vertical(dx, lateral[i0..i1].iter().map(|y| y - lateral[fi])) {
        while k0 < fk && (vertical[k0] - vertical[fk]).abs() > max_dz {
            k0 += 1;
        }
        while k1 > fk + 1 && (vertical[k1 - 1] - vertical[fk]).abs() > max_dz {
            k1 -= 1;
        }
    }
    Window {
        i0: i0 as u16,
        i1: i1 as u16,
        k0: k0 as u16,
        k1: k1 as u16,
    }
}
