//! The ant colony system on the layered graph: lockstep construction, local, join and global updates.
//!
//! One implementation serves `basic`, `improved` and every ablation: each of the paper's four
//! changes is a switch read outside the inner loop. The transition rule lives in
//! `transition.rs`, pheromone in `pheromone.rs`, η^β in `eta.rs`, meetings of two-ended ants in
//! `meetings.rs`, the shared kernels in `kernels.rs`.

use super::candidates::{Filter, previous_slot};
use super::eta::{EtaCache, eta};
use super::kernels::{Weight, path_cost_unchecked};
use super::meetings::{Meetings, splice};
use super::pheromone::Pheromone;
use super::random::UnitRng;
use super::{
    BetaMode, Colony, ColonyCaches, ColonyParams, Ends, GlobalRule, IterationRecord, MeetRule,
    RunRecord, Switches, Uses,
};
use crate::battery::within_battery;
use crate::graph::for_each_in_window;
use crate::model::{Path, PathTimer, Scenario};

/// Every ACS runs on every scenario and reads the ACS parameters; t and the backward share only
/// when its switches use them.
impl Colony for Switches {
    fn unsupported(&self, _scenario: &Scenario) -> Option<&'static str> {
        None
    }

    fn uses(&self, what: Uses) -> bool {
        match what {
            Uses::AcsParameters | Uses::Pheromone => true,
            Uses::BetaSchedule => self.beta == super::BetaMode::Schedule,
            Uses::TwoEnded => self.ends == Ends::TwoEnded,
            Uses::Alpha | Uses::TrailLimits => false,
        }
    }

    fn global_rule(&self) -> &'static str {
        match self.global {
            GlobalRule::BestTour => "best-tour",
            GlobalRule::AllAnts => "all-ants",
        }
    }

    fn run(
        &self,
        sc: &Scenario,
        caches: &ColonyCaches,
        p: &ColonyParams,
        seed: u64,
        optimum: f64,
    ) -> RunRecord {
        Acs::new(sc, caches, *self, p, optimum).run(seed)
    }
}

/// One ant's state during an iteration. `trail[plane]` is the slot chosen on that plane, so a
/// backward ant's trail reads start-to-goal once complete.
pub(super) struct Ant {
    pub trail: Vec<u32>,
    slot: usize,
    pub cost: f64,
    pub alive: bool,
    pub forward: bool,
    /// Moves made in this iteration (the trail is valid for that many planes from its end).
    pub steps: usize,
}

pub(super) struct Acs<'a> {
    sc: &'a Scenario,
    sw: Switches,
    p: &'a ColonyParams,
    pub tau0: f64,
    optimum: f64,
    pub tau: Pheromone,
    eta: EtaCache<'a>,
    weights: Vec<Weight>,
    scratch_tau: Vec<Weight>,
    pub ants: Vec<Ant>,
    /// Prefixes and suffixes through each node, when the ants are two-ended.
    pub meetings: Option<Meetings>,
    candidates: u64,
    /// Dead-end pruning and the turn limit (`candidates.rs`); inactive by default.
    filter: Filter<'a>,
    /// Currents that change with time and no meetings: every path is timed forward after it is
    /// built ([`retime`]), so its moves' estimates are not summed on the way.
    timed_after: bool,
    /// The clocks of the last path timed, for the next one's shared prefix.
    timer: PathTimer,
}

impl<'a> Acs<'a> {
    pub(super) fn new(
        sc: &'a Scenario,
        caches: &'a ColonyCaches,
        sw: Switches,
        p: &'a ColonyParams,
        optimum: f64,
    ) -> Self {
        let backward = match sw.ends {
            Ends::StartOnly => 0,
            Ends::TwoEnded => (p.ants as f64 * p.backward_share).floor() as usize,
        };
        let ants = (0..p.ants)
            .map(|k| Ant {
                trail: vec![0; sc.planes()],
                slot: 0,
                cost: 0.0,
                alive: false,
                forward: k < p.ants - backward,
                steps: 0,
            })
            .collect();
        let eta = EtaCache::new(sc, &caches.goal_exponents, p.heuristic);
        let tau0 = p.tau0.unwrap_or_else(|| greedy_tau0(sc, p, optimum));
        Acs {
            sc,
            sw,
            p,
            tau0,
            optimum,
            tau: Pheromone::new(sc, sw.store, tau0),
            eta,
            weights: vec![0.0; sc.slots()],
            scratch_tau: vec![0.0; sc.grid().1],
            ants,
            meetings: (sw.ends == Ends::TwoEnded).then(|| Meetings::new(sc.planes(), sc.slots())),
            candidates: 0,
            filter: Filter::new(sc, p.dead_ends),
            timed_after: sc.is_time_varying() && sw.ends != Ends::TwoEnded,
            timer: PathTimer::default(),
        }
    }

    fn run(mut self, seed: u64) -> RunRecord {
        let mut rng = UnitRng::new(seed);
        let mut records = Vec::with_capacity(self.p.iterations);
        let mut best: Option<Path> = None;
        let mut best_iteration = None;
        let mut dead_ants = 0u64;
        // Forward and backward ants together are `p.ants` constructions per iteration.
        let mut evaluations = 0u64;
        let mut joined = Path {
            slots: vec![0; self.sc.planes()],
            cost: 0.0,
        };
        let battery = self.sc.battery_wh();
        for it in 0..self.p.iterations {
            let beta = self.p.beta_at(self.sw.beta, it);
            self.eta.refresh(self.sc, beta, self.beta_is_steady(it));
            dead_ants += self.construct(&mut rng, it as u32, beta);
            let timed = self.sc.is_time_varying();
            if timed {
                dead_ants += retime(self.sc, &mut self.timer, &mut self.ants);
            }
            evaluations += self.ants.len() as u64;

            let mut finished = 0u32;
            let mut sum = 0.0;
            let mut iteration_best: Option<usize> = None;
            let mut iteration_best_cost = f64::INFINITY;
            for (k, ant) in self.ants.iter_mut().enumerate() {
                if !ant.alive {
                    continue;
                }
                if !ant.forward && !timed {
                    // Sum in start-to-goal order so that the cost recomputes exactly.
                    ant.cost = path_cost_unchecked(self.sc, &ant.trail);
                }
                // A path above the battery is infeasible (eq. E5): its ant dies.
                if let Some(b) = battery
                    && !within_battery(ant.cost, b)
                {
                    ant.alive = false;
                    dead_ants += 1;
                    continue;
                }
                finished += 1;
                sum += ant.cost;
                if ant.cost < iteration_best_cost {
                    iteration_best = Some(k);
                    iteration_best_cost = ant.cost;
                }
            }
            if let Some(k) = iteration_best
                && best.as_ref().is_none_or(|b| self.ants[k].cost < b.cost)
            {
                let ant = &self.ants[k];
                best = Some(Path {
                    slots: ant.trail.clone(),
                    cost: ant.cost,
                });
                best_iteration = Some(it);
            }
            let mut join_best = false;
            if self.best_join(&mut joined) && best.as_ref().is_none_or(|b| joined.cost < b.cost) {
                // Eq. (3.10)–(3.12): the joined path replaces the best and reinforces its nodes.
                self.join_update(&joined);
                best = Some(joined.clone());
                best_iteration = Some(it);
                join_best = true;
            }
            if let Some(b) = &best {
                self.global_update(b);
            }
            records.push(IterationRecord {
                best_so_far: best.as_ref().map(|b| b.cost),
                iteration_best: iteration_best.map(|_| iteration_best_cost),
                iteration_mean: (finished > 0).then(|| sum / finished as f64),
                ants_finished: finished,
                beta,
                join_best,
                evaluations,
            });
        }
        RunRecord {
            iterations: records,
            best,
            best_iteration,
            dead_ants,
            tau0: self.tau0,
            optimum: self.optimum,
            candidates_weighed: self.candidates,
        }
    }

    /// Refreshes η^β for `beta` and builds every ant's path of iteration `it` (for tests).
    #[cfg(test)]
    pub(super) fn iterate(&mut self, rng: &mut UnitRng, it: u32, beta: f64) -> u64 {
        self.eta
            .refresh(self.sc, beta, self.beta_is_steady(it as usize));
        self.construct(rng, it, beta)
    }

    /// Whether β stays as it is from iteration `it` to the end of the run.
    fn beta_is_steady(&self, it: usize) -> bool {
        self.sw.beta == BetaMode::Constant || it >= self.p.critical_t
    }

    /// Builds every ant's path in lockstep, one plane per step, with the local update (3.9) right
    /// after each move (§3.4). Returns the number of ants that died on an empty allowed set.
    ///
    /// On x86-64 CPUs with AVX2 the whole construction (weighing, block maximum, lane sums,
    /// roulette) is compiled a second time for it, eight f32 lanes wide instead of SSE2's four:
    /// the same IEEE operations in the same order (no fused multiply-add), hence the same bits.
    fn construct(&mut self, rng: &mut UnitRng, it: u32, beta: f64) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the only requirement of a `#[target_feature]` function is that the CPU
            // has the feature, checked just above.
            return unsafe { self.construct_avx2(rng, it, beta) };
        }
        self.construct_portable(rng, it, beta)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn construct_avx2(&mut self, rng: &mut UnitRng, it: u32, beta: f64) -> u64 {
        self.construct_portable(rng, it, beta)
    }

    #[inline(always)]
    fn construct_portable(&mut self, rng: &mut UnitRng, it: u32, beta: f64) -> u64 {
        let sc = self.sc;
        let (start, goal, segments) = (sc.start_slot(), sc.goal_slot(), sc.segments());
        for ant in &mut self.ants {
            ant.alive = true;
            ant.cost = 0.0;
            ant.steps = 0;
            if ant.forward {
                ant.slot = start;
                ant.trail[0] = start as u32;
            } else {
                ant.slot = goal;
                ant.trail[segments] = goal as u32;
            }
        }
        if let Some(meetings) = &mut self.meetings {
            meetings.start(it);
        }
        let mut dead = 0;
        for step in 0..segments {
            for k in 0..self.ants.len() {
                if !self.ants[k].alive {
                    continue;
                }
                self.prefetch_for(k + 1, step);
                let forward = self.ants[k].forward;
                let from = self.ants[k].slot;
                // Forward ants cross from plane `step` to `step + 1`; backward ants the other way.
                let a = if forward { step } else { segments - 1 - step };
                let target_plane = if forward { a + 1 } else { a };
                let previous = if self.filter.is_active() {
                    previous_slot(&self.ants[k].trail, forward, a)
                } else {
                    None
                };
                let spent = self.ants[k].cost;
                let Some(to) = self.choose(rng, forward, a, from, previous, spent, beta) else {
                    self.ants[k].alive = false;
                    dead += 1;
                    continue;
                };
                // Eq. (3.9), applied each time an ant selects a node: τ ← (1 − μ)·τ + μ·τ0.
                let tau = self.tau.of_move(sc, forward, a, from, to);
                *tau = local_rule(f64::from(*tau), self.p.mu, self.tau0) as Weight;
                let cost = if self.timed_after {
                    0.0
                } else if forward {
                    sc.edge_cost(a, from, to)
                } else {
                    sc.edge_cost(a, to, from)
                };
                let ant = &mut self.ants[k];
                ant.cost += cost;
                ant.slot = to;
                ant.trail[target_plane] = to as u32;
                ant.steps += 1;
                let meets_here = match self.sw.meet {
                    MeetRule::SharedNode => true,
                    MeetRule::SameStep => 2 * target_plane == segments,
                };
                if let Some(meetings) = &mut self.meetings
                    && target_plane > 0
                    && target_plane < segments
                    && meets_here
                {
                    meetings.record(forward, target_plane, to, ant.cost, k as u32);
                }
            }
        }
        dead
    }

    /// The best join of this iteration, written into `out` with its cost summed start to goal;
    /// false when there is none (or it breaks the turn limit or the battery).
    pub(super) fn best_join(&self, out: &mut Path) -> bool {
        let Some(join) = self.meetings.as_ref().and_then(Meetings::best) else {
            return false;
        };
        let forward = &self.ants[join.forward_ant as usize].trail;
        let backward = &self.ants[join.backward_ant as usize].trail;
        splice(self.sc, join.plane, forward, backward, out);
        // Timed forward from the departure, a join may not pass when it gets there.
        if !out.cost.is_finite() {
            return false;
        }
        // Under a turn limit the join must turn within it at the meeting node; the meeting rule
        // keeps one best pair per node, so a pair that turns too sharply there is dropped.
        let (sc, p) = (self.sc, join.plane);
        let s = |plane: usize| out.slots[plane] as usize;
        // A join above the battery is infeasible (eq. E5): two halves each within it may not be.
        (sc.turn_limit().is_none() || sc.turn_allowed(p, s(p - 1), s(p), s(p + 1)))
            && sc.battery_wh().is_none_or(|b| within_battery(out.cost, b))
    }

    /// Eq. (3.11)–(3.12): the nodes (or edges) of a join that beat the best get
    /// τ ← (1 − μ)·τ + μ·Δτ with Δτ = 1/L_new.
    fn join_update(&mut self, path: &Path) {
        let deposit = 1.0 / path.cost;
        let mu = self.p.mu;
        self.tau.for_each_on_trail(self.sc, &path.slots, |tau| {
            *tau = local_rule(f64::from(*tau), mu, deposit) as Weight
        });
    }

    /// Eq. (3.5)–(3.7) in the chosen reading.
    pub(super) fn global_update(&mut self, best: &Path) {
        let rho = self.p.rho;
        match self.sw.global {
            GlobalRule::BestTour => {
                let deposit = 1.0 / best.cost;
                self.tau.for_each_on_trail(self.sc, &best.slots, |tau| {
                    *tau = global_rule(f64::from(*tau), rho, deposit) as Weight
                });
            }
            GlobalRule::AllAnts => {
                for tau in self.tau.values_mut() {
                    *tau = (f64::from(*tau) * (1.0 - rho)) as Weight;
                }
                for ant in self.ants.iter().filter(|ant| ant.alive) {
                    let deposit = rho / ant.cost;
                    self.tau.for_each_on_trail(self.sc, &ant.trail, |tau| {
                        *tau = (f64::from(*tau) + deposit) as Weight
                    });
                }
            }
        }
    }
}

/// τ0 = 1 / (N · L_greedy) (ACS convention), from one greedy path that always takes the
/// candidate with the largest η; if the greedy ant gets stuck, from the exact optimum instead.
pub(super) fn greedy_tau0(sc: &Scenario, p: &ColonyParams, optimum: f64) -> f64 {
    let segments = sc.segments();
    let mut slot = sc.start_slot();
    let mut length = 0.0;
    for a in 0..segments {
        let mask = sc.forward_mask(a, slot);
        let mut best: Option<(f64, usize)> = None;
        for_each_in_window(sc.forward_window(a, slot), sc.grid().1, |position, to| {
            if mask[position] == 1 {
                let eta = eta(sc, p.heuristic, true, a, slot, to);
                if best.is_none_or(|(b, _)| eta > b) {
                    best = Some((eta, to));
                }
            }
        });
        match best {
            Some((_, to)) => {
                length += sc.edge_cost(a, slot, to);
                slot = to;
            }
            None => return 1.0 / (segments as f64 * optimum.max(f64::MIN_POSITIVE)),
        }
    }
    1.0 / (segments as f64 * length)
}

/// Eq. (3.9) (and (3.11) with Δτ in place of τ0): τ ← (1 − μ)·τ + μ·deposit.
#[inline]
pub(crate) fn local_rule(tau: f64, mu: f64, deposit: f64) -> f64 {
    (1.0 - mu) * tau + mu * deposit
}

/// Eq. (3.5): τ ← (1 − ρ)·τ + ρ·Δτ.
#[inline]
pub(crate) fn global_rule(tau: f64, rho: f64, deposit: f64) -> f64 {
    (1.0 - rho) * tau + rho * deposit
}

#[path = "transition.rs"]
mod transition;

#[cfg(test)]
#[path = "acs_tests.rs"]
mod tests;

/// Currents that change with time: every finished ant's path is timed forward from the
/// departure (its moves were weighed and summed by the time-independent estimate; backward
/// ants had no clock at all), and an ant whose path does not pass when it gets there, or runs
/// past the last time step, dies. Returns the ants that died.
fn retime(sc: &Scenario, timer: &mut PathTimer, ants: &mut [Ant]) -> u64 {
    let mut dead = 0;
    for ant in ants.iter_mut().filter(|ant| ant.alive) {
        match sc.path_time_with(timer, &ant.trail) {
            Some(time) => ant.cost = time,
            None => {
                ant.alive = false;
                dead += 1;
            }
        }
    }
    dead
}
