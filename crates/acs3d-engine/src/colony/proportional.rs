//! The random-proportional construction that Ant System and MAX–MIN Ant System share: ants one
//! after another from the start, each move drawn with probability ∝ τ^α·η^β over the allowed
//! set (no q0, no local update), on edge pheromone. The colonies (`ant_system.rs`, `mmas.rs`)
//! add their pheromone updates on top.

use super::candidates::Filter;
use super::eta::EtaCache;
use super::kernels::{Move, Weight, roulette_weights, sum};
use super::pheromone::{Pheromone, edge_index};
use super::random::UnitRng;
use super::touched::Touched;
use super::trail_powers::TrailPowers;
use super::weighed::WeighedRows;
use super::{ColonyCaches, ColonyParams, IterationRecord, PheromoneStore};
use crate::battery::within_battery;
use crate::model::{Path, PathTimer, Scenario};

/// One ant's path of the iteration, start to goal, and whether it reached the goal.
pub(super) struct Trail {
    pub slots: Vec<u32>,
    pub cost: f64,
    pub alive: bool,
}

/// Below this the scale of the stored trails is folded into them (one pass), so that f32 keeps
/// their precision and 1/scale stays finite (ρ = 1 folds every iteration).
const FOLD_BELOW: f64 = 1e-12;

/// The colony's shared state: edge pheromone, the η^β cache, the ants and their scratch.
///
/// Evaporating every edge every iteration (ACOTSP's `evaporation`) costs a pass over the whole
/// edge store, ten times the construction on paper-seabed; so τ is kept lazily as
/// τ = max(floor, scale·τ'), with τ' the stored values: evaporation multiplies `scale` and
/// `floor` by (1 − ρ), a deposit adds 1/(L·scale) to τ' on a path's edges, and MMAS's lower
/// limit raises `floor` (its upper limit binds only on deposited edges, see `mmas.rs`). The
/// rule weighs τ'^α against the window's η^β: the common factor scale^α cancels in the roulette.
/// [`Proportional::effective`] gives τ itself.
pub(super) struct Proportional<'a> {
    sc: &'a Scenario,
    p: &'a ColonyParams,
    /// The stored τ' (0 on forbidden edges, which the weighing masks anyway).
    pub tau: Pheromone,
    pub scale: f64,
    pub floor: f64,
    eta: EtaCache<'a>,
    /// Dead-end pruning and the turn limit (`candidates.rs`); inactive: never called.
    filter: Filter<'a>,
    /// Whether the turn limit makes a window's weights depend on the ant's previous node.
    by_direction: bool,
    /// One move's weights when they depend on the previous node.
    weights: Vec<Weight>,
    /// The windows weighed so far, while their trails stay as they were.
    rows: WeighedRows,
    /// τ'^α per edge when α ≠ 1, and f^α for the lower limit f of the construction.
    powers: Option<TrailPowers>,
    floor_power: Weight,
    /// The sources' deposited edges (`touched.rs`) and the value τ' every other edge holds; a
    /// window with α = 1 weighs from that value instead of reading its stored trails
    /// (`uniform_reads`, off for the tests' reference colony).
    touched: Touched,
    uniform: Weight,
    uniform_reads: bool,
    pub ants: Vec<Trail>,
    /// The clocks of the last path timed, for the next one's shared prefix.
    timer: PathTimer,
    pub candidates: u64,
    pub dead_ants: u64,
    pub evaluations: u64,
}

/// What one iteration's ants did: how many finished, their cost sum and the cheapest one.
pub(super) struct Summary {
    pub finished: u32,
    pub sum: f64,
    pub best: Option<usize>,
}

impl<'a> Proportional<'a> {
    /// Every allowed edge starts at `tau_init`; η^β is brought to the run's constant β.
    pub(super) fn new(
        sc: &'a Scenario,
        caches: &'a ColonyCaches,
        p: &'a ColonyParams,
        tau_init: f64,
    ) -> Self {
        let mut eta = EtaCache::new(sc, &caches.goal_exponents, p.heuristic);
        eta.refresh(sc, p.beta, true);
        let filter = Filter::new(sc, p.dead_ends);
        Proportional {
            sc,
            p,
            tau: Pheromone::new(sc, PheromoneStore::Edge, tau_init),
            scale: 1.0,
            floor: 0.0,
            eta,
            filter,
            by_direction: sc.turn_limit().is_some() || filter.depends_on_spent(),
            weights: vec![0.0; sc.slots()],
            rows: WeighedRows::new(sc),
            powers: TrailPowers::new(sc, p.alpha as Weight, tau_init as Weight),
            floor_power: 0.0,
            touched: Touched::new(sc.segments() * sc.slots()),
            uniform: tau_init as Weight,
            uniform_reads: true,
            ants: (0..p.ants)
                .map(|_| Trail {
                    slots: vec![0; sc.planes()],
                    cost: 0.0,
                    alive: false,
                })
                .collect(),
            timer: PathTimer::default(),
            candidates: 0,
            dead_ants: 0,
            evaluations: 0,
        }
    }

    /// Builds every ant's path, one ant after another (without a local update the order of the
    /// moves changes nothing but the order of the random draws, fixed here by the ant index).
    ///
    /// As for the ACS, on x86-64 CPUs with AVX2 the construction is compiled a second time for
    /// it: the same IEEE operations in the same order (no fused multiply-add), hence the same bits.
    pub(super) fn construct(&mut self, rng: &mut UnitRng) -> Summary {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the only requirement of a `#[target_feature]` function is that the CPU
            // has the feature, checked just above.
            return unsafe { self.construct_avx2(rng) };
        }
        self.construct_portable(rng)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn construct_avx2(&mut self, rng: &mut UnitRng) -> Summary {
        self.construct_portable(rng)
    }

    #[inline(always)]
    fn construct_portable(&mut self, rng: &mut UnitRng) -> Summary {
        let sc = self.sc;
        self.rows.set_floor((self.floor / self.scale) as Weight);
        if let Some(powers) = &self.powers {
            self.floor_power = powers.floor_power(self.rows.floor());
        }
        let mut summary = Summary {
            finished: 0,
            sum: 0.0,
            best: None,
        };
        let timed = sc.is_time_varying();
        for k in 0..self.ants.len() {
            let mut slot = sc.start_slot();
            let mut cost = 0.0;
            let mut alive = true;
            self.ants[k].slots[0] = slot as u32;
            for a in 0..sc.segments() {
                let previous = a.checked_sub(1).map(|p| self.ants[k].slots[p] as usize);
                let Some(to) = self.choose(rng, a, slot, previous, cost) else {
                    alive = false;
                    break;
                };
                // Timed forward once the path is built when costs depend on time (below).
                if !timed {
                    cost += sc.edge_cost(a, slot, to);
                }
                slot = to;
                self.ants[k].slots[a + 1] = to as u32;
            }
            // Currents that change with time: the path's time flown forward from the departure;
            // an ant whose path does not pass when it gets there dies.
            if alive && timed {
                match sc.path_time_with(&mut self.timer, &self.ants[k].slots) {
                    Some(time) => cost = time,
                    None => alive = false,
                }
            }
            // A path above the battery is infeasible: its ant dies (eq. E5).
            let alive = alive && sc.battery_wh().is_none_or(|b| within_battery(cost, b));
            let ant = &mut self.ants[k];
            ant.alive = alive;
            ant.cost = cost;
            if !alive {
                self.dead_ants += 1;
                continue;
            }
            summary.finished += 1;
            summary.sum += cost;
            if summary.best.is_none_or(|b| cost < self.ants[b].cost) {
                summary.best = Some(k);
            }
        }
        self.evaluations += self.ants.len() as u64;
        summary
    }

    /// The random-proportional rule: a target drawn with probability ∝ τ^α·η^β over the
    /// allowed set of `from` across segment `a`; `None` when nothing has positive weight.
    ///
    /// The window is weighed once and kept ([`WeighedRows`]) unless the turn limit makes its
    /// weights depend on `previous`: then it is weighed for every move, as the ACS does.
    #[inline(always)]
    fn choose(
        &mut self,
        rng: &mut UnitRng,
        a: usize,
        from: usize,
        previous: Option<usize>,
        spent: f64,
    ) -> Option<usize> {
        let sc = self.sc;
        let window = sc.forward_window(a, from);
        if window.is_empty() {
            return None;
        }
        let area = window.area();
        let mv = Move {
            forward: true,
            a,
            from,
            window,
            mask: sc.forward_mask(a, from),
        };
        let (width, nk) = ((window.k1 - window.k0) as usize, sc.grid().1);
        self.candidates += area as u64;
        let (offset, source) = (sc.forward_offset(a, from), a * sc.slots() + from);
        let taus = &self.tau.values()[offset..][..area];
        let beta = self.p.beta;
        let position = if self.by_direction {
            let trails = Trails {
                taus,
                powers: (self.powers.as_mut()).map(|p| p.row(source, offset, taus, mv.mask)),
                floor: self.rows.floor(),
                floor_power: self.floor_power,
                alpha: self.p.alpha as Weight,
                uniform: self
                    .uniform_reads
                    .then(|| (self.uniform, self.touched.trails(source))),
                first: 0,
            };
            let weights = &mut self.weights[..area];
            weigh(sc, &mut self.eta, &mv, beta, trails, weights);
            self.filter
                .apply(true, a, from, previous, spent, window, weights);
            let total = f64::from(sum(weights));
            if total <= 0.0 || !total.is_finite() {
                return None;
            }
            roulette_weights(weights, rng.unit() * total, total)
        } else {
            if !self.rows.is_fresh(source) {
                let trails = Trails {
                    taus,
                    powers: (self.powers.as_mut()).map(|p| p.row(source, offset, taus, mv.mask)),
                    floor: self.rows.floor(),
                    floor_power: self.floor_power,
                    alpha: self.p.alpha as Weight,
                    uniform: self
                        .uniform_reads
                        .then(|| (self.uniform, self.touched.trails(source))),
                    first: 0,
                };
                let weights = self.rows.slot_mut(source, area);
                weigh(sc, &mut self.eta, &mv, beta, trails, weights);
                if self.filter.is_active() && !self.filter.passes_all(true, a, from, None) {
                    self.filter
                        .apply(true, a, from, None, spent, window, weights);
                }
                self.rows.seal(source, area);
            }
            let total = self.rows.total(source);
            if total <= 0.0 || !total.is_finite() {
                return None;
            }
            self.rows.draw(source, area, rng.unit() * total)
        };
        let i = window.i0 as usize + position / width;
        let k = window.k0 as usize + position % width;
        Some(i * nk + k)
    }

    /// Evaporation τ ← (1 − ρ)·τ on every edge, as a factor on `scale` and `floor`; folded
    /// into the stored values when the scale gets small.
    pub(super) fn evaporate(&mut self, rho: f64) {
        self.floor = evaporation_rule(self.floor, rho);
        let scale = evaporation_rule(self.scale, rho);
        if scale >= FOLD_BELOW {
            self.scale = scale;
            return;
        }
        let (old, floor) = (self.scale, self.floor);
        for tau in self.tau.values_mut() {
            *tau = at_least(evaporation_rule(f64::from(*tau) * old, rho), floor) as Weight;
        }
        self.uniform =
            at_least(evaporation_rule(f64::from(self.uniform) * old, rho), floor) as Weight;
        self.scale = 1.0;
        self.rows.clear();
        if let Some(powers) = &mut self.powers {
            powers.rewritten();
        }
    }

    /// τ ← τ + 1/L on every edge of a start-to-goal path of length L, then at most `cap`.
    pub(super) fn deposit(&mut self, slots: &[u32], cost: f64, cap: f64) {
        let (sc, scale, floor) = (self.sc, self.scale, self.floor);
        for a in 0..sc.segments() {
            let (from, to) = (slots[a] as usize, slots[a + 1] as usize);
            let source = a * sc.slots() + from;
            let edge = edge_index(sc, a, from, to);
            if let Some(powers) = &mut self.powers {
                let (offset, area) = (
                    sc.forward_offset(a, from),
                    sc.forward_window(a, from).area(),
                );
                let taus = &self.tau.values()[offset..offset + area];
                powers.row(source, offset, taus, sc.forward_mask(a, from));
            }
            self.touched
                .deposit(source, edge - sc.forward_offset(a, from));
            let t = &mut self.tau.values_mut()[edge];
            let tau = deposit_rule(f64::from(*t).max(floor / scale) * scale, cost);
            *t = (tau.min(cap) / scale) as Weight;
            if let Some(powers) = &mut self.powers {
                powers.set(edge, *t);
            }
            self.rows.invalidate(source);
        }
    }

    /// τ ← min(max(τ, lo), hi) on every edge in one pass, for limits that went down (the
    /// lazy floor can only rise); the floor becomes `lo`.
    pub(super) fn clamp_all(&mut self, lo: f64, hi: f64) {
        let (scale, floor) = (self.scale, self.floor);
        assert!(lo <= hi, "trail limits [{lo}, {hi}]");
        let clamp = |tau: Weight| {
            let tau_lo = at_least(f64::from(tau) * scale, floor);
            (if tau_lo < lo {
                lo
            } else if tau_lo > hi {
                hi
            } else {
                tau_lo
            }) as Weight
        };
        for tau in self.tau.values_mut() {
            *tau = clamp(*tau);
        }
        self.uniform = clamp(self.uniform);
        self.scale = 1.0;
        self.floor = lo;
        self.rows.clear();
        if let Some(powers) = &mut self.powers {
            powers.rewritten();
        }
    }

    /// Every trail to `value` (MMAS's re-initialisation), the lower limit kept as `floor`.
    pub(super) fn reset(&mut self, value: f64) {
        for tau in self.tau.values_mut() {
            *tau = value as Weight;
        }
        self.uniform = value as Weight;
        self.touched.clear();
        self.scale = 1.0;
        self.rows.clear();
        if let Some(powers) = &mut self.powers {
            powers.reset(value as Weight);
        }
    }

    /// The colony as it was before windows and powers were kept: every move weighs its window
    /// with one `powf` per candidate (the tests' reference).
    #[cfg(test)]
    pub(super) fn weigh_every_move(&mut self) {
        self.by_direction = true;
        self.powers = None;
        self.uniform_reads = false;
    }

    /// τ of every edge of the store, max(floor, scale·τ') (forbidden edges read `floor`).
    #[cfg(test)]
    pub(super) fn effective(&self) -> Vec<f64> {
        self.tau
            .values()
            .iter()
            .map(|&t| (f64::from(t) * self.scale).max(self.floor))
            .collect()
    }

    /// The iteration's best ant as a path, when it beats `best` (or there is none yet).
    pub(super) fn improves(&self, summary: &Summary, best: Option<&Path>) -> Option<Path> {
        let ant = &self.ants[summary.best?];
        best.is_none_or(|b| ant.cost < b.cost).then(|| Path {
            slots: ant.slots.clone(),
            cost: ant.cost,
        })
    }

    /// The record of an iteration.
    pub(super) fn record(&self, summary: &Summary, best: Option<&Path>) -> IterationRecord {
        IterationRecord {
            best_so_far: best.map(|b| b.cost),
            iteration_best: summary.best.map(|k| self.ants[k].cost),
            iteration_mean: (summary.finished > 0).then(|| summary.sum / summary.finished as f64),
            ants_finished: summary.finished,
            beta: self.p.beta,
            join_best: false,
            evaluations: self.evaluations,
        }
    }
}

/// max(τ, floor) for the passes over the whole store: `f64::max` on the non-negative, non-NaN
/// values trails hold (the same value), as a comparison that vectorises.
#[inline(always)]
fn at_least(tau: f64, floor: f64) -> f64 {
    if tau > floor { tau } else { floor }
}

/// The evaporation of AS and MMAS: τ ← (1 − ρ)·τ.
#[inline]
pub(crate) fn evaporation_rule(tau: f64, rho: f64) -> f64 {
    (1.0 - rho) * tau
}

/// The deposit of AS and MMAS: τ ← τ + 1/L on every edge of a path of length L.
#[inline]
pub(crate) fn deposit_rule(tau: f64, length: f64) -> f64 {
    tau + 1.0 / length
}

#[path = "proportional_weighing.rs"]
mod weighing;
#[cfg(test)]
use weighing::weigh_run;
use weighing::{Trails, weigh};

#[cfg(test)]
#[path = "proportional_tests.rs"]
mod tests;
