//! The layered 3-D model (paper §2): planes along a travel axis, a node grid per plane, allowed sets, cost.
//!
//! [`Scenario`] is the built graph over an [`Environment`]: what a colony reads (slots, windows,
//! masks, costs) is here; geometry stays in the environment. The exact optimum is solved over it
//! by `optimum.rs` and stored with it by `scenario.rs`, the layer that builds scenarios.
//! About 630 lines because the scenario has one small accessor per table, and the energy work
//! (#27) added the edge-cost table and the battery's bounds beside the others (the clock's
//! accessors are already apart, in `model_clock.rs`); the next split is
//! its memory accounting (estimate, marks and heap bytes) and the edge-cost table into
//! `model/memory.rs` and `model/edge_table.rs`.

use std::sync::{Arc, OnceLock};

use crate::battery::BatteryBounds;
use crate::budget::{self, BudgetError};
use crate::env::{
    AxisMap, Environment, Layer, Objective, Obstacles, ScenarioMeta, TurnLimit, Window, euclid,
};
use crate::graph::{self, AllowedSets, BuildOptions, DirectionIndex, GraphError};
use crate::junction::Layout;
use crate::reach::{self, Bits, Marks};

pub use clock::{FifoReport, PathTimer};

#[path = "model_clock.rs"]
mod clock;

/// A path: one grid slot per plane, start to goal, with its cost under the scenario's objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub slots: Vec<u32>,
    pub cost: f64,
}

/// How much a path turns (docs/algorithm.md, turn limits): the sum and the largest of the angles
/// between consecutive segments at its interior nodes, in degrees, and how many exceed 1°.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Turning {
    pub total_deg: f64,
    pub max_deg: f64,
    pub turns_over_1deg: usize,
}

/// A built scenario: the layered graph with its allowed sets, shared read-only by every run.
#[derive(Debug, Clone)]
pub struct Scenario {
    meta: Arc<ScenarioMeta>,
    env: Arc<dyn Environment>,
    planes: usize,
    ni: usize,
    nk: usize,
    start: usize,
    goal: usize,
    /// Model position of every node, by plane · slots + slot (grid labels are the
    /// environment's, asked when needed: only outputs and the book colony's η read them).
    positions: Vec<[f64; 3]>,
    active: Vec<bool>,
    sets: AllowedSets,
    offset_cost: Option<Vec<f64>>,
    /// Every allowed move's cost by forward entry (infinite where not allowed), when the
    /// environment's costs are dear ([`Environment::tabulate_costs`]): computed once at build.
    edge_table: Option<Vec<f64>>,
    /// Under a battery, the least energy from the start to every node and from every node to
    /// the goal (per move under a turn limit): what pruned colonies keep within the battery.
    battery: Option<Arc<BatteryBounds>>,
    optimum: Option<Path>,
    memory_estimate: u64,
    /// [`Environment::cost_per_distance`], read once.
    cost_per_distance: f64,
    /// Which allowed moves lie on a start → goal path, built when a run first asks for them
    /// (`dead_ends = "prune"`); a function of the graph alone, so which run builds them changes
    /// no result.
    marks: OnceLock<Marks>,
    /// Under a turn limit, the forward entries with a turn-allowed prefix from the start, from
    /// the pair programme (the marks' first half).
    prefixes: Option<Bits>,
    /// [`Environment::time_varying`], read once (`model_clock.rs`).
    time_varying: bool,
    /// What the earliest-arrival optimum found about FIFO (time-varying costs only).
    fifo: Option<clock::FifoReport>,
}

impl Scenario {
    pub(crate) fn assemble(
        env: Arc<dyn Environment>,
        meta: ScenarioMeta,
        options: &BuildOptions<'_>,
    ) -> Result<Self, GraphError> {
        let (ni, nk) = env.grid();
        let planes = env.planes();
        if planes < 2 || ni == 0 || nk == 0 {
            return Err(GraphError::from(BudgetError::InvalidGrid {
                message: format!(
                    "needs at least 2 planes and a non-empty grid, got {planes} planes of {ni} × {nk}"
                ),
            }));
        }
        let slots = ni * nk;
        let start = meta.start.0 * nk + meta.start.1;
        let goal = meta.goal.0 * nk + meta.goal.1;
        let segments = planes - 1;
        // Per-node tables first: they are linear in the nodes, and the estimate needs activity.
        let nodes = budget::check_nodes(&meta.name, planes, (ni, nk), options.max_memory_bytes)?;
        let mut active = vec![false; nodes];
        active[start] = true;
        active[segments * slots + goal] = true;
        for plane in 1..segments {
            for i in 0..ni {
                for k in 0..nk {
                    active[plane * slots + i * nk + k] = env.node_free(plane, i, k);
                }
            }
        }
        let (memory_estimate, _) =
            graph::estimate_memory(env.as_ref(), &active, options.max_memory_bytes);
        budget::check_memory(&meta.name, memory_estimate, options.max_memory_bytes)?;
        let mut positions = Vec::with_capacity(nodes);
        for plane in 0..planes {
            for i in 0..ni {
                for k in 0..nk {
                    positions.push(env.position(plane, i, k));
                }
            }
        }
        let sets = graph::build(env.as_ref(), &active, options.progress).map_err(|_| {
            GraphError::Cancelled {
                scenario: meta.name.clone(),
            }
        })?;
        let offset_cost = env.offset_costs();
        let cost_per_distance = env.cost_per_distance();
        let time_varying = env.time_varying();
        let scenario = Scenario {
            meta: Arc::new(meta),
            env,
            planes,
            ni,
            nk,
            start,
            goal,
            positions,
            active,
            sets,
            offset_cost,
            edge_table: None,
            battery: None,
            optimum: None,
            memory_estimate,
            cost_per_distance,
            marks: OnceLock::new(),
            prefixes: None,
            time_varying,
            fifo: None,
        };
        Ok(scenario)
    }

    pub fn name(&self) -> &str {
        &self.meta.name
    }

    pub fn description(&self) -> &str {
        &self.meta.description
    }

    /// Unit of the objective ("km" or "grid units").
    pub fn unit(&self) -> &'static str {
        self.meta.unit
    }

    pub fn axes(&self) -> AxisMap {
        self.meta.axes
    }

    pub fn objective(&self) -> Objective {
        self.meta.objective
    }

    /// The obstacles the scenario was built from (derived data for the runner's figures).
    pub fn obstacles(&self) -> &Obstacles {
        &self.meta.obstacles
    }

    /// What the figures draw besides the path, from the environment.
    pub fn layers(&self) -> Vec<Layer> {
        self.env.layers()
    }

    /// The environment the scenario was built over.
    pub fn environment(&self) -> &dyn Environment {
        self.env.as_ref()
    }

    /// The estimate of build plus one run's memory that the build checked against its limit:
    /// the allowed sets, one run's state, the reachability marks, and under a turn limit the
    /// pair programme's tables.
    pub fn memory_estimate_bytes(&self) -> u64 {
        self.memory_estimate
    }

    /// An upper bound on the bytes [`Scenario::marks`] allocates, from the windows' areas.
    pub fn marks_memory_bytes(&self) -> u64 {
        reach::marks_memory_bytes(
            self.meta.turn.is_some(),
            self.active.len(),
            self.slots(),
            self.forward_area(),
            self.backward_area(),
        )
    }

    /// The bytes the built scenario holds on the heap, from the capacities of its tables (the
    /// environment's own data and the marks excepted: [`Environment::data_bytes`],
    /// [`Scenario::marks_bytes`]).
    pub fn heap_bytes(&self) -> u64 {
        let optimum = self.optimum.as_ref().map_or(0, |p| p.slots.capacity() * 4);
        let costs = self.offset_cost.as_ref().map_or(0, |c| c.capacity() * 8);
        (self.positions.capacity() * 24
            + self.active.capacity()
            + self.sets.forward.heap_bytes()
            + self.sets.backward_heap_bytes()
            + costs
            + self.edge_table.as_ref().map_or(0, |t| t.capacity() * 8)
            + self.battery.as_ref().map_or(0, |b| b.bytes())
            + optimum
            + self.prefixes.as_ref().map_or(0, Bits::bytes)) as u64
    }

    /// The scenario with the estimate its build checked last.
    pub(crate) fn with_memory_estimate(mut self, bytes: u64) -> Self {
        self.memory_estimate = bytes;
        self
    }

    /// Number of planes Π_0 … Π_N, i.e. N + 1.
    pub fn planes(&self) -> usize {
        self.planes
    }

    /// Number of segments N of every path.
    pub fn segments(&self) -> usize {
        self.planes - 1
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
        self.meta.step_limit
    }

    pub fn final_jump_unchecked(&self) -> bool {
        self.meta.final_jump_unchecked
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

    /// Whether each slot `start..start + len` of `plane` is active: with a window's exceptions,
    /// what its mask says for whole-row windows, from a per-plane row that stays in cache.
    #[inline]
    pub(crate) fn active_run(&self, plane: usize, start: usize, len: usize) -> &[bool] {
        &self.active[plane * self.slots() + start..][..len]
    }

    /// Definition 1: whether the move from `from` on plane `a` to `to` on plane `a + 1` is allowed.
    #[inline]
    pub fn allowed(&self, a: usize, from: usize, to: usize) -> bool {
        let source = a * self.slots() + from;
        let window = self.sets.forward.window(source);
        graph::position_in(window, self.nk, to)
            .is_some_and(|position| self.sets.forward.mask(source)[position] == 1)
    }

    /// The window of `from` on plane `a` over plane `a + 1`: the candidates a colony weighs.
    #[inline]
    pub fn forward_window(&self, a: usize, from: usize) -> Window {
        self.sets.forward.window(a * self.slots() + from)
    }

    /// Prefetches what a move from `from` on plane `a` reads of the allowed sets first.
    #[inline(always)]
    pub(crate) fn prefetch_move(&self, forward: bool, a: usize, from: usize) {
        let source = a * self.slots() + from;
        if forward {
            self.sets.forward.prefetch(source);
        } else {
            self.backward_sets().prefetch(source);
        }
    }

    /// The backward allowed sets, transposed from the forward ones when first asked for.
    #[inline]
    fn backward_sets(&self) -> &DirectionIndex {
        self.sets.backward(&self.active)
    }

    /// The allowed mask of `from` on plane `a` over its forward window (row-major, 1 = allowed).
    #[inline]
    pub fn forward_mask(&self, a: usize, from: usize) -> &[u8] {
        self.sets.forward.mask(a * self.slots() + from)
    }

    /// Where `from`'s forward window starts in the concatenation of all forward windows (plane
    /// by plane, slot by slot): the layout of per-edge state such as edge pheromone.
    #[inline]
    pub fn forward_offset(&self, a: usize, from: usize) -> usize {
        self.sets.forward.offset(a * self.slots() + from)
    }

    /// Total area of all forward windows.
    pub fn forward_area(&self) -> usize {
        self.sets.forward.total_area()
    }

    /// Total area of all backward windows.
    pub fn backward_area(&self) -> usize {
        self.sets.backward_area()
    }

    /// Active targets inside the forward window of `from` that are nevertheless not allowed
    /// (blocked segments, limits): the only ones a colony must zero besides inactive nodes.
    /// `None` when they are too many to be worth zeroing one by one (mask instead).
    #[inline]
    pub fn forward_exceptions(&self, a: usize, from: usize) -> Option<&[u32]> {
        self.sets.forward.exceptions(a * self.slots() + from)
    }

    /// As [`Scenario::forward_exceptions`], for moves from plane `a + 1` towards plane `a`.
    #[inline]
    pub fn backward_exceptions(&self, a: usize, from: usize) -> Option<&[u32]> {
        self.backward_sets().exceptions(a * self.slots() + from)
    }

    /// The allowed mask of `from` on plane `a + 1` over its backward window on plane `a`.
    #[inline]
    pub fn backward_mask(&self, a: usize, from: usize) -> &[u8] {
        self.backward_sets().mask(a * self.slots() + from)
    }

    #[inline]
    pub fn backward_window(&self, a: usize, from: usize) -> Window {
        self.backward_sets().window(a * self.slots() + from)
    }

    /// Where `from`'s backward window starts in the concatenation of all backward windows.
    #[inline]
    pub fn backward_offset(&self, a: usize, from: usize) -> usize {
        self.backward_sets().offset(a * self.slots() + from)
    }

    /// Edge costs indexed by grid offset when they depend on (Δi, Δk) only: see
    /// [`Scenario::offset_index`]. Present for the Length objective on uniform grids.
    pub fn offset_lengths(&self) -> Option<&[f64]> {
        self.offset_cost.as_deref()
    }

    /// Index into [`Scenario::offset_lengths`] of the move from slot `from` to slot `to`.
    #[inline]
    pub fn offset_index(&self, from: usize, to: usize) -> usize {
        let (fi, fk) = self.grid_index(from);
        let (ti, tk) = self.grid_index(to);
        (ti + self.ni - 1 - fi) * (2 * self.nk - 1) + (tk + self.nk - 1 - fk)
    }

    /// The costs of the moves from slot `from` to row `ti` of the next plane, by target level
    /// (entry `tk` is [`Scenario::edge_cost`] to (ti, tk)), when costs depend on the offset only
    /// ([`Scenario::offset_lengths`]): the optimum reads a window row as one slice.
    #[inline]
    pub(crate) fn offset_cost_row(&self, from: usize, ti: usize) -> Option<&[f64]> {
        let table = self.offset_cost.as_ref()?;
        let (fi, fk) = self.grid_index(from);
        let first = (ti + self.ni - 1 - fi) * (2 * self.nk - 1) + (self.nk - 1 - fk);
        Some(&table[first..first + self.nk])
    }

    /// Physical coordinate of a node in cost units, as (travel, lateral, vertical).
    #[inline]
    pub fn model_position(&self, plane: usize, slot: usize) -> [f64; 3] {
        self.positions[plane * self.slots() + slot]
    }

    /// Physical coordinate of a node as (x, y, z), following the scenario's axis map.
    pub fn position(&self, plane: usize, slot: usize) -> [f64; 3] {
        let m = self.model_position(plane, slot);
        let axes = self.meta.axes;
        let mut out = [0.0; 3];
        out[axes.travel] = m[0];
        out[axes.lateral] = m[1];
        out[axes.vertical] = m[2];
        out
    }

    /// Map coordinates of a node: (east, north, elevation in metres) for a sea-level seabed,
    /// the environment's own map form where it has one, else [`Scenario::position`].
    pub fn map_position(&self, plane: usize, slot: usize) -> [f64; 3] {
        let (i, k) = self.grid_index(slot);
        self.env
            .map_position(plane, i, k)
            .unwrap_or_else(|| self.position(plane, slot))
    }

    /// Grid numbers of a node as the scenario's source counts them: (plane, lateral, vertical).
    #[inline]
    pub fn labels(&self, plane: usize, slot: usize) -> [f64; 3] {
        let (i, k) = self.grid_index(slot);
        self.env.labels(plane, i, k)
    }

    /// Distance between two nodes of any planes, in cost units (eq. (2.2)).
    #[inline]
    pub fn distance(&self, plane_a: usize, slot_a: usize, plane_b: usize, slot_b: usize) -> f64 {
        euclid(
            self.model_position(plane_a, slot_a),
            self.model_position(plane_b, slot_b),
        )
    }

    /// A lower bound, in the objective's unit, of the cost from one node to another: their
    /// distance (eq. (2.2)) times [`Environment::cost_per_distance`]. The goal heuristic's rest.
    pub fn rest_cost(&self, plane_a: usize, slot_a: usize, plane_b: usize, slot_b: usize) -> f64 {
        self.distance(plane_a, slot_a, plane_b, slot_b) * self.cost_per_distance
    }

    /// Cost of the move from `from` on plane `a` to `to` on plane `a + 1` under the objective.
    #[inline]
    pub fn edge_cost(&self, a: usize, from: usize, to: usize) -> f64 {
        match (&self.offset_cost, &self.edge_table) {
            (Some(table), _) => table[self.offset_index(from, to)],
            (None, Some(table)) => graph::position_in(self.forward_window(a, from), self.nk, to)
                .map_or(f64::INFINITY, |p| table[self.forward_offset(a, from) + p]),
            (None, None) => self
                .env
                .edge_cost(a, self.grid_index(from), self.grid_index(to)),
        }
    }

    /// Bytes the edge-cost table takes when the environment asks for one (one f64 per forward
    /// entry), 0 otherwise: known once the windows are, before the table is allocated.
    pub fn edge_table_bytes(&self) -> u64 {
        if self.env.tabulate_costs() {
            self.forward_area() as u64 * 8
        } else {
            0
        }
    }

    /// The scenario with its edge-cost table, when the environment asks for one: every allowed
    /// move's [`Environment::edge_cost`] by forward entry, the others infinite.
    pub(crate) fn with_edge_table(mut self) -> Self {
        if !self.env.tabulate_costs() {
            return self;
        }
        let mut table = vec![f64::INFINITY; self.forward_area()];
        let (slots, nk) = (self.slots(), self.nk);
        for a in 0..self.segments() {
            for from in 0..slots {
                let (window, mask) = (self.forward_window(a, from), self.forward_mask(a, from));
                let offset = self.forward_offset(a, from);
                let here = self.grid_index(from);
                graph::for_each_in_window(window, nk, |position, to| {
                    if mask[position] == 1 {
                        table[offset + position] = self.env.edge_cost(a, here, (to / nk, to % nk));
                    }
                });
            }
        }
        self.edge_table = Some(table);
        self
    }

    /// The battery a path's energy must not exceed (watt-hours), if the scenario has one.
    pub fn battery_wh(&self) -> Option<f64> {
        self.env.battery_wh()
    }

    /// The least energies to and from the nodes under a battery, once the build has found them.
    pub fn battery_bounds(&self) -> Option<&BatteryBounds> {
        self.battery.as_deref()
    }

    /// The scenario with its battery bounds (computed by the layer above, `optimum.rs`).
    pub(crate) fn with_battery_bounds(mut self, bounds: BatteryBounds) -> Self {
        self.battery = Some(Arc::new(bounds));
        self
    }

    /// Cost of a whole path given as one slot per plane, or `None` if it is not feasible
    /// (wrong length, wrong ends, a move outside an allowed set, a turn over the turn limit, or
    /// an energy above the battery, [`crate::battery::within_battery`]). When costs depend on
    /// time, the path's time flown forward from the departure (`None` where a move is impassable
    /// when the path reaches it).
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
            cost += match self.time_varying {
                false => self.edge_cost(a, from, to),
                true => self.edge_cost_at(a, from, to, cost)?,
            };
        }
        if self.meta.turn.is_some()
            && !(1..self.segments()).all(|plane| {
                let [prev, mid, next] = [plane - 1, plane, plane + 1].map(|p| slots[p] as usize);
                self.turn_allowed(plane, prev, mid, next)
            })
        {
            return None;
        }
        if let Some(battery) = self.battery_wh()
            && !crate::battery::within_battery(cost, battery)
        {
            return None;
        }
        Some(cost)
    }

    /// The reachability marks of the allowed sets ([`Marks`]), built on the first call: two
    /// passes over the allowed sets, shared read-only by every run afterwards.
    pub fn marks(&self) -> &Marks {
        self.marks
            .get_or_init(|| reach::mark(&self.layout(), self.meta.turn, self.prefixes.as_ref()))
    }

    /// Bytes the marks hold once built, `None` before any run has asked for them.
    pub fn marks_bytes(&self) -> Option<usize> {
        self.marks.get().map(Marks::bytes)
    }

    /// The graph as the passes over moves see it (the marks, the pair programme).
    pub(crate) fn layout(&self) -> Layout<'_> {
        Layout {
            forward: &self.sets.forward,
            backward: self.backward_sets(),
            segments: self.segments(),
            slots: self.slots(),
            nk: self.nk,
            start: self.start,
            goal: self.goal,
            positions: &self.positions,
            active: &self.active,
        }
    }

    /// The turning of a path given as one slot per plane ([`Turning`]), from its node positions.
    pub fn turning(&self, slots: &[u32]) -> Turning {
        let mut t = Turning::default();
        for plane in 1..slots.len().saturating_sub(1) {
            let [p, m, n] =
                [plane - 1, plane, plane + 1].map(|q| self.model_position(q, slots[q] as usize));
            let angle = crate::env::limits::turn_angle_deg(
                [m[0] - p[0], m[1] - p[1], m[2] - p[2]],
                [n[0] - m[0], n[1] - m[1], n[2] - m[2]],
            );
            t.total_deg += angle;
            t.max_deg = t.max_deg.max(angle);
            t.turns_over_1deg += usize::from(angle > 1.0);
        }
        t
    }

    /// `max_turn_deg`, if the scenario has one.
    pub fn turn_limit(&self) -> Option<TurnLimit> {
        self.meta.turn
    }

    /// Whether the turn at node `mid` of plane `plane` between the segment from `prev` (plane
    /// `plane − 1`) and the segment to `next` (plane `plane + 1`) is within the turn limit
    /// ([`TurnLimit::allows`]); always true without one.
    #[inline]
    pub fn turn_allowed(&self, plane: usize, prev: usize, mid: usize, next: usize) -> bool {
        let Some(limit) = self.meta.turn else {
            return true;
        };
        let (p, m, n) = (
            self.model_position(plane - 1, prev),
            self.model_position(plane, mid),
            self.model_position(plane + 1, next),
        );
        limit.allows(
            [m[0] - p[0], m[1] - p[1], m[2] - p[2]],
            [n[0] - m[0], n[1] - m[1], n[2] - m[2]],
        )
    }

    /// The exact optimum (dynamic programme over the planes), if any path is feasible.
    pub fn optimum(&self) -> Option<&Path> {
        self.optimum.as_ref()
    }

    /// The scenario with its exact optimum, solved by the layer above (`optimum.rs`) once the
    /// graph is built.
    pub(crate) fn with_optimum(mut self, optimum: Option<Path>) -> Self {
        self.optimum = optimum;
        self
    }

    /// The scenario with the pair programme's entries that have a prefix, for its marks.
    pub(crate) fn with_prefixes(mut self, prefixes: Bits) -> Self {
        self.prefixes = Some(prefixes);
        self
    }
}
