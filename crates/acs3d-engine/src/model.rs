//! The layered 3-D model (paper §2): planes along a travel axis, a node grid per plane, allowed sets, cost.

use crate::error::EngineError;
use crate::geometry::Sphere;
use crate::terrain::Terrain;

/// What a path costs (paper eq. (2.2)–(2.3), or the book program's fitness).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Sum of Euclidean segment lengths in physical units (eq. (2.2)–(2.3)).
    Length,
    /// The teaching program's fitness, in grid units with heights unscaled:
    /// F = Σ_{j=2..21} [√(1 + Δy_j² + Δh_j²) + |h_j|] (`book-case.md`).
    BookFitness,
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

/// The obstacles a scenario was built from, kept for drawing figures.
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

/// A path: one grid slot per plane, start to goal, with its cost under the scenario's objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub slots: Vec<u32>,
    pub cost: f64,
}

/// What a scenario constructor hands to [`Scenario::assemble`].
pub(crate) struct ScenarioParts<'a> {
    pub name: String,
    pub description: String,
    pub unit: &'static str,
    pub axes: AxisMap,
    /// Travel coordinate of each plane, in cost units (plane 0 holds the start, the last the goal).
    pub travel: Vec<f64>,
    /// Lateral and vertical coordinate of each grid index, in cost units.
    pub lateral: Vec<f64>,
    pub vertical: Vec<f64>,
    /// Grid numbers as the scenario's source counts them (the book objective uses them).
    pub plane_labels: Vec<f64>,
    pub lateral_labels: Vec<f64>,
    pub vertical_labels: Vec<f64>,
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub step_limit: Option<usize>,
    pub final_jump_unchecked: bool,
    pub objective: Objective,
    pub obstacles: Obstacles,
    pub node_free: &'a dyn Fn(usize, usize, usize) -> bool,
    /// Segment test between (plane, i, k) and (plane + 1, i', k'): Definition 1.
    pub segment_clear: &'a (dyn Fn(usize, (usize, usize), (usize, usize)) -> bool + Sync),
}

/// A built scenario: the layered graph with its allowed sets, shared read-only by every run.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    description: String,
    unit: &'static str,
    axes: AxisMap,
    ni: usize,
    nk: usize,
    travel: Vec<f64>,
    lateral: Vec<f64>,
    vertical: Vec<f64>,
    plane_labels: Vec<f64>,
    lateral_labels: Vec<f64>,
    vertical_labels: Vec<f64>,
    start: usize,
    goal: usize,
    step_limit: Option<usize>,
    final_jump_unchecked: bool,
    objective: Objective,
    obstacles: Obstacles,
    active: Vec<bool>,
    forward_mask: Vec<u8>,
    backward_mask: Vec<u8>,
    forward: DirectionIndex,
    backward: DirectionIndex,
    offset_length: Option<Vec<f64>>,
    optimum: Option<Path>,
}

impl Scenario {
    pub(crate) fn assemble(parts: ScenarioParts<'_>) -> Result<Self, EngineError> {
        let ni = parts.lateral.len();
        let nk = parts.vertical.len();
        let planes = parts.travel.len();
        if planes < 2 || ni == 0 || nk == 0 {
            return Err(EngineError::InvalidScenario {
                field: "grid".into(),
                message: format!(
                    "needs at least 2 planes and a non-empty grid, got {planes} planes of {ni} × {nk}"
                ),
            });
        }
        // Allowed sets are dense per plane pair: keep them within a few hundred megabytes.
        if ni * nk > MAX_SLOTS || (planes - 1) * (ni * nk) * (ni * nk) > MAX_MASK_BYTES {
            return Err(EngineError::InvalidScenario {
                field: "grid".into(),
                message: format!(
                    "{planes} planes of {ni} × {nk} nodes is too large (at most {MAX_SLOTS} nodes per plane and {MAX_MASK_BYTES} plane-pair entries)"
                ),
            });
        }
        let slots = ni * nk;
        let start = parts.start.0 * nk + parts.start.1;
        let goal = parts.goal.0 * nk + parts.goal.1;
        let segments = planes - 1;
        let mut active = vec![false; planes * slots];
        active[start] = true;
        active[segments * slots + goal] = true;
        for plane in 1..segments {
            for i in 0..ni {
                for k in 0..nk {
                    active[plane * slots + i * nk + k] = (parts.node_free)(plane, i, k);
                }
            }
        }
        let mut forward_mask = vec![0u8; segments * slots * slots];
        for a in 0..segments {
            let unchecked = a + 1 == segments && parts.final_jump_unchecked;
            for from in (0..slots).filter(|&from| active[a * slots + from]) {
                let (fi, fk) = (from / nk, from % nk);
                for to in (0..slots).filter(|&to| active[(a + 1) * slots + to]) {
                    let (ti, tk) = (to / nk, to % nk);
                    if !unchecked {
                        if let Some(w) = parts.step_limit
                            && (fi.abs_diff(ti) > w || fk.abs_diff(tk) > w)
                        {
                            continue;
                        }
                        if !(parts.segment_clear)(a, (fi, fk), (ti, tk)) {
                            continue;
                        }
                    }
                    forward_mask[(a * slots + from) * slots + to] = 1;
                }
            }
        }
        let mut backward_mask = vec![0u8; segments * slots * slots];
        for a in 0..segments {
            for from in 0..slots {
                for to in 0..slots {
                    backward_mask[(a * slots + from) * slots + to] =
                        forward_mask[(a * slots + to) * slots + from];
                }
            }
        }
        let forward = DirectionIndex::new(&forward_mask, &active, segments, ni, nk, 1);
        let backward = DirectionIndex::new(&backward_mask, &active, segments, ni, nk, 0);
        let offset_length = uniform_offset_lengths(&parts);
        let mut scenario = Scenario {
            name: parts.name,
            description: parts.description,
            unit: parts.unit,
            axes: parts.axes,
            ni,
            nk,
            travel: parts.travel,
            lateral: parts.lateral,
            vertical: parts.vertical,
            plane_labels: parts.plane_labels,
            lateral_labels: parts.lateral_labels,
            vertical_labels: parts.vertical_labels,
            start,
            goal,
            step_limit: parts.step_limit,
            final_jump_unchecked: parts.final_jump_unchecked,
            objective: parts.objective,
            obstacles: parts.obstacles,
            active,
            forward_mask,
            backward_mask,
            forward,
            backward,
            offset_length,
            optimum: None,
        };
        scenario.optimum = crate::optimum::solve(&scenario);
        Ok(scenario)
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn description(&self) -> &str {
        &self.description
    }

    /// Unit of the objective ("km" or "grid units").
    pub fn unit(&self) -> &'static str {
        self.unit
    }

    pub fn axes(&self) -> AxisMap {
        self.axes
    }

    pub fn objective(&self) -> Objective {
        self.objective
    }

    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// Number of planes Π_0 … Π_N, i.e. N + 1.
    pub fn planes(&self) -> usize {
        self.travel.len()
    }

    /// Number of segments N of every path.
    pub fn segments(&self) -> usize {
        self.travel.len() - 1
    }

    /// Grid size of a plane: lateral × vertical node counts.
    pub fn grid(&self) -> (usize, usize) {
        (self.ni, self.nk)
    }

    /// Grid slots per plane (every plane has the same grid; the end planes use one slot).
    pub fn slots(&self) -> usize {
        self.ni * self.nk
    }

    pub fn start_slot(&self) -> usize {
        self.start
    }

    pub fn goal_slot(&self) -> usize {
        self.goal
    }

    pub fn step_limit(&self) -> Option<usize> {
        self.step_limit
    }

    pub fn final_jump_unchecked(&self) -> bool {
        self.final_jump_unchecked
    }

    /// Grid indices (lateral i, vertical k) of a slot.
    #[inline]
    pub fn grid_index(&self, slot: usize) -> (usize, usize) {
        (slot / self.nk, slot % self.nk)
    }

    /// Whether a node exists and is free (the start and goal are the only nodes of their planes).
    #[inline]
    pub fn is_active(&self, plane: usize, slot: usize) -> bool {
        self.active[plane * self.slots() + slot]
    }

    /// Definition 1: whether the move from `from` on plane `a` to `to` on plane `a + 1` is allowed.
    #[inline]
    pub fn allowed(&self, a: usize, from: usize, to: usize) -> bool {
        let s = self.slots();
        self.forward_mask[(a * s + from) * s + to] == 1
    }

    /// The allowed mask row of `from` on plane `a` over plane `a + 1` (1 = allowed).
    #[inline]
    pub fn forward_row(&self, a: usize, from: usize) -> &[u8] {
        let s = self.slots();
        &self.forward_mask[(a * s + from) * s..(a * s + from + 1) * s]
    }

    #[inline]
    pub fn forward_window(&self, a: usize, from: usize) -> Window {
        self.forward.windows[a * self.slots() + from]
    }

    /// Active targets inside the forward window of `from` that are nevertheless not allowed
    /// (blocked segments, step limit): the only ones a colony must zero besides inactive nodes.
    #[inline]
    pub fn forward_exceptions(&self, a: usize, from: usize) -> &[u16] {
        self.forward.exceptions(a * self.slots() + from)
    }

    /// As [`Scenario::forward_exceptions`], for moves from plane `a + 1` towards plane `a`.
    #[inline]
    pub fn backward_exceptions(&self, a: usize, from: usize) -> &[u16] {
        self.backward.exceptions(a * self.slots() + from)
    }

    /// The allowed mask row of `from` on plane `a + 1` over plane `a` (moves towards the start).
    #[inline]
    pub fn backward_row(&self, a: usize, from: usize) -> &[u8] {
        let s = self.slots();
        &self.backward_mask[(a * s + from) * s..(a * s + from + 1) * s]
    }

    #[inline]
    pub fn backward_window(&self, a: usize, from: usize) -> Window {
        self.backward.windows[a * self.slots() + from]
    }

    /// Segment lengths indexed by grid offset when the cost depends on (Δi, Δk) only: see
    /// [`Scenario::offset_index`]. Present for the Length objective on uniform grids.
    pub fn offset_lengths(&self) -> Option<&[f64]> {
        self.offset_length.as_deref()
    }

    /// Index into [`Scenario::offset_lengths`] of the move from slot `from` to slot `to`.
    #[inline]
    pub fn offset_index(&self, from: usize, to: usize) -> usize {
        let (fi, fk) = self.grid_index(from);
        let (ti, tk) = self.grid_index(to);
        (ti + self.ni - 1 - fi) * (2 * self.nk - 1) + (tk + self.nk - 1 - fk)
    }

    /// Physical coordinate of a node in cost units, as (travel, lateral, vertical).
    #[inline]
    pub fn model_position(&self, plane: usize, slot: usize) -> [f64; 3] {
        let (i, k) = self.grid_index(slot);
        [self.travel[plane], self.lateral[i], self.vertical[k]]
    }

    /// Physical coordinate of a node as (x, y, z), following the scenario's axis map.
    pub fn position(&self, plane: usize, slot: usize) -> [f64; 3] {
        let m = self.model_position(plane, slot);
        let mut out = [0.0; 3];
        out[self.axes.travel] = m[0];
        out[self.axes.lateral] = m[1];
        out[self.axes.vertical] = m[2];
        out
    }

    /// Grid numbers of a node as the scenario's source counts them: (plane, lateral, vertical).
    pub fn labels(&self, plane: usize, slot: usize) -> [f64; 3] {
        let (i, k) = self.grid_index(slot);
        [
            self.plane_labels[plane],
            self.lateral_labels[i],
            self.vertical_labels[k],
        ]
    }

    /// Distance between two nodes of any planes, in cost units (eq. (2.2)).
    #[inline]
    pub fn distance(&self, plane_a: usize, slot_a: usize, plane_b: usize, slot_b: usize) -> f64 {
        let a = self.model_position(plane_a, slot_a);
        let b = self.model_position(plane_b, slot_b);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
    }

    /// Cost of the move from `from` on plane `a` to `to` on plane `a + 1` under the objective.
    #[inline]
    pub fn edge_cost(&self, a: usize, from: usize, to: usize) -> f64 {
        match self.objective {
            Objective::Length => match &self.offset_length {
                Some(table) => table[self.offset_index(from, to)],
                None => self.distance(a, from, a + 1, to),
            },
            Objective::BookFitness => {
                let f = self.labels(a, from);
                let t = self.labels(a + 1, to);
                (1.0 + (t[1] - f[1]).powi(2) + (t[2] - f[2]).powi(2)).sqrt() + t[2].abs()
            }
        }
    }

    /// Cost of a whole path given as one slot per plane, or `None` if it is not feasible
    /// (wrong length, wrong ends, or a move outside an allowed set).
    pub fn path_cost(&self, slots: &[u32]) -> Option<f64> {
        if slots.len() != self.planes()
            || slots[0] as usize != self.start
            || slots[self.segments()] as usize != self.goal
        {
            return None;
        }
        let mut cost = 0.0;
        for a in 0..self.segments() {
            let (from, to) = (slots[a] as usize, slots[a + 1] as usize);
            if from >= self.slots() || to >= self.slots() || !self.allowed(a, from, to) {
                return None;
            }
            cost += self.edge_cost(a, from, to);
        }
        Some(cost)
    }

    /// The exact optimum (dynamic programme over the planes), if any path is feasible.
    pub fn optimum(&self) -> Option<&Path> {
        self.optimum.as_ref()
    }
}

const MAX_SLOTS: usize = 4096;
const MAX_MASK_BYTES: usize = 256 << 20;

/// Per source node, for one direction: the window a colony weighs and the exceptions in it.
#[derive(Debug, Clone)]
struct DirectionIndex {
    windows: Vec<Window>,
    exception_start: Vec<u32>,
    exception_slots: Vec<u16>,
}

impl DirectionIndex {
    /// `target_shift` is 1 when moves go from plane a to a + 1, 0 when from a + 1 to a.
    fn new(
        mask: &[u8],
        active: &[bool],
        segments: usize,
        ni: usize,
        nk: usize,
        target_shift: usize,
    ) -> Self {
        let slots = ni * nk;
        let mut windows = vec![Window::default(); segments * slots];
        let mut exception_start = Vec::with_capacity(segments * slots + 1);
        let mut exception_slots = Vec::new();
        for a in 0..segments {
            let target_plane = a + target_shift;
            for from in 0..slots {
                exception_start.push(exception_slots.len() as u32);
                let row = &mask[(a * slots + from) * slots..(a * slots + from + 1) * slots];
                let mut w = Window {
                    i0: u16::MAX,
                    i1: 0,
                    k0: u16::MAX,
                    k1: 0,
                };
                for (to, _) in row.iter().enumerate().filter(|(_, allowed)| **allowed == 1) {
                    let (ti, tk) = ((to / nk) as u16, (to % nk) as u16);
                    w.i0 = w.i0.min(ti);
                    w.i1 = w.i1.max(ti + 1);
                    w.k0 = w.k0.min(tk);
                    w.k1 = w.k1.max(tk + 1);
                }
                if w.i1 == 0 {
                    continue;
                }
                if 2 * (w.k1 - w.k0) as usize > nk {
                    // Whole rows: the window becomes one contiguous run of slots.
                    w.k0 = 0;
                    w.k1 = nk as u16;
                }
                windows[a * slots + from] = w;
                for i in w.i0 as usize..w.i1 as usize {
                    for k in w.k0 as usize..w.k1 as usize {
                        let to = i * nk + k;
                        if row[to] == 0 && active[target_plane * slots + to] {
                            exception_slots.push(to as u16);
                        }
                    }
                }
            }
        }
        exception_start.push(exception_slots.len() as u32);
        DirectionIndex {
            windows,
            exception_start,
            exception_slots,
        }
    }

    fn exceptions(&self, source: usize) -> &[u16] {
        &self.exception_slots
            [self.exception_start[source] as usize..self.exception_start[source + 1] as usize]
    }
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

/// Segment length by grid offset, valid when every plane is equally spaced and the lateral grid is
/// uniform, so that η^β of the segment heuristic depends on the offset only (one small table).
fn uniform_offset_lengths(parts: &ScenarioParts<'_>) -> Option<Vec<f64>> {
    if parts.objective != Objective::Length
        || !uniform_spacing(&parts.travel)
        || !uniform_spacing(&parts.lateral)
        || !uniform_spacing(&parts.vertical)
    {
        return None;
    }
    let (ni, nk) = (parts.lateral.len(), parts.vertical.len());
    let dt = parts.travel[1] - parts.travel[0];
    let du = if ni > 1 {
        parts.lateral[1] - parts.lateral[0]
    } else {
        0.0
    };
    let dv = if nk > 1 {
        parts.vertical[1] - parts.vertical[0]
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
