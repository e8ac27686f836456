//! MAX–MIN Ant System (Stützle & Hoos 2000) as ACOTSP runs it for the TSP (`mmas_update`,
//! `update_statistics`, `search_control_and_statistics`), on the edges of the layered graph:
//! random-proportional construction; τ starts at τmax's estimate 1/(ρ·L_greedy); after each
//! iteration evaporation, then one deposit of 1/L by the iteration-best ant or, every u_gb-th
//! iteration, by the best since the last restart (the best-so-far once u_gb = 1 and the
//! restart-best is over 50 iterations old); trails clamped to [τmin, τmax]; all trails back to
//! τmax when the colony stagnates. docs/algorithm.md ("MAX–MIN Ant System") gives every reading.

use super::ant_system::greedy_length;
use super::proportional::Proportional;
use super::random::UnitRng;
use super::{Colony, ColonyCaches, ColonyParams, RunRecord, Uses};
use crate::graph::for_each_in_window;
use crate::model::{Path, Scenario};

/// MAX–MIN Ant System: α, p_best and the stagnation rule's numbers besides ρ, β, the heuristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MaxMin;

/// ACOTSP computes the λ-branching factor (and so checks for stagnation) every 100 iterations.
pub const BRANCHING_EVERY: usize = 100;

/// ACOTSP switches a u_gb of 1 from the restart-best to the best-so-far ant once the
/// restart-best is older than this many iterations.
const BEST_SO_FAR_AFTER: usize = 50;

impl Colony for MaxMin {
    fn unsupported(&self, _scenario: &Scenario) -> Option<&'static str> {
        None
    }

    fn uses(&self, what: Uses) -> bool {
        matches!(what, Uses::Pheromone | Uses::Alpha | Uses::TrailLimits)
    }

    fn global_rule(&self) -> &'static str {
        "iteration-or-best"
    }

    fn run(
        &self,
        sc: &Scenario,
        caches: &ColonyCaches,
        p: &ColonyParams,
        seed: u64,
        optimum: f64,
    ) -> RunRecord {
        let mut state = MmasState::new(sc, p, greedy_length(sc, p, optimum));
        let mut colony = Proportional::new(sc, caches, p, state.tau_max);
        colony.floor = state.tau_min;
        let mut rng = UnitRng::new(seed);
        let mut records = Vec::with_capacity(p.iterations);
        for it in 0..p.iterations {
            let summary = colony.construct(&mut rng);
            let iteration_best = colony.improves(&summary, None);
            state.update(sc, &mut colony, it, iteration_best);
            records.push(colony.record(&summary, state.best.as_ref()));
        }
        RunRecord {
            iterations: records,
            best: state.best,
            best_iteration: state.best_iteration,
            dead_ants: colony.dead_ants,
            tau0: state.tau_init,
            optimum,
            candidates_weighed: colony.candidates,
        }
    }
}

/// τmax = 1/(ρ·L_best) (Stützle & Hoos 2000, eq. 9; ACOTSP `trail_max`).
#[inline]
pub(crate) fn tau_max_rule(rho: f64, best_length: f64) -> f64 {
    1.0 / (rho * best_length)
}

/// τmin = τmax·(1 − p_x)/(p_x·a) with p_x = p_best^(1/n), n the decisions of a path and a the
/// candidates' half-count (ACOTSP `trail_min` without local search), at most τmax.
#[inline]
pub(crate) fn tau_min_rule(tau_max: f64, p_best: f64, decisions: usize, a: f64) -> f64 {
    let p_x = p_best.powf(1.0 / decisions as f64);
    (tau_max * (1.0 - p_x) / (p_x * a)).min(tau_max)
}

/// ACOTSP's schedule of u_gb (`mmas_update` with local search): the restart-best ant deposits
/// every u_gb-th iteration, more often the longer the colony runs since its last restart.
#[inline]
pub(crate) fn u_gb_schedule(since_restart: usize) -> usize {
    match since_restart {
        0..25 => 25,
        25..75 => 5,
        75..125 => 3,
        125..250 => 2,
        _ => 1,
    }
}

/// ACOTSP's restart test: the λ-branching factor below the limit and no improvement of the
/// restart-best for more than `wait` iterations.
#[inline]
pub(crate) fn stagnates(branching: f64, limit: f64, since_improvement: usize, wait: usize) -> bool {
    branching < limit && since_improvement > wait
}

/// Half the mean number of allowed candidates per decision, at least 1: the `a` of
/// [`tau_min_rule`]. Per decision (segment) the mean over the sources of its plane that have a
/// candidate, then the mean over the decisions of a path, so that every decision weighs the same.
pub(crate) fn half_mean_candidates(sc: &Scenario) -> f64 {
    let mut per_decision = 0.0;
    for a in 0..sc.segments() {
        let (mut sources, mut candidates) = (0usize, 0usize);
        for from in 0..sc.slots() {
            let mask = sc.forward_mask(a, from);
            // A sum rather than a filtered count, so that it vectorises (once per run).
            let allowed: usize = mask.iter().map(|&m| usize::from(m == 1)).sum();
            if allowed > 0 {
                sources += 1;
                candidates += allowed;
            }
        }
        per_decision += candidates as f64 / sources.max(1) as f64;
    }
    (per_decision / (2.0 * sc.segments() as f64)).max(1.0)
}

/// The λ-branching factor on the decisions of `path`: per source of the path, the allowed
/// edges with τ ≥ τ_lo + λ·(τ_hi − τ_lo) (all of them when τ is uniform there), averaged over
/// the path's sources; 1 when the colony has converged on the path.
pub(super) fn branching_on(sc: &Scenario, colony: &Proportional, path: &[u32], lambda: f64) -> f64 {
    // Comparisons within a source are scale-free: τ' against floor/scale is τ against floor.
    let floor = colony.floor / colony.scale;
    let taus = colony.tau.values();
    let nk = sc.grid().1;
    let mut total = 0usize;
    for a in 0..sc.segments() {
        let from = path[a] as usize;
        let (window, mask) = (sc.forward_window(a, from), sc.forward_mask(a, from));
        let run = &taus[sc.forward_offset(a, from)..][..window.area()];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for_each_in_window(window, nk, |position, _| {
            if mask[position] == 1 {
                let tau = f64::from(run[position]).max(floor);
                lo = lo.min(tau);
                hi = hi.max(tau);
            }
        });
        let cutoff = lo + lambda * (hi - lo);
        for_each_in_window(window, nk, |position, _| {
            if mask[position] == 1 && f64::from(run[position]).max(floor) >= cutoff {
                total += 1;
            }
        });
    }
    total as f64 / sc.segments() as f64
}

/// What MMAS keeps between iterations beyond the pheromone.
pub(super) struct MmasState<'a> {
    p: &'a ColonyParams,
    pub tau_init: f64,
    pub tau_max: f64,
    pub tau_min: f64,
    half_candidates: f64,
    pub best: Option<Path>,
    pub best_iteration: Option<usize>,
    restart_best: Option<Path>,
    /// 1-based iterations (ACOTSP's counter) of the restart-best's finding and of the restart.
    restart_found: usize,
    restart_iteration: usize,
    u_gb: usize,
    pub restarts: usize,
}

impl<'a> MmasState<'a> {
    pub(super) fn new(sc: &Scenario, p: &'a ColonyParams, greedy: f64) -> Self {
        let half_candidates = half_mean_candidates(sc);
        let tau_max = tau_max_rule(p.rho, greedy);
        MmasState {
            p,
            tau_init: tau_max,
            tau_max,
            tau_min: tau_min_rule(tau_max, p.p_best, sc.segments(), half_candidates),
            half_candidates,
            best: None,
            best_iteration: None,
            restart_best: None,
            restart_found: 1,
            restart_iteration: 1,
            u_gb: u_gb_schedule(0),
            restarts: 0,
        }
    }

    /// One iteration's bookkeeping and pheromone update, given its best ant (if any finished):
    /// best-so-far and limits (ACOTSP `update_statistics`), `mmas_update` with the trail
    /// limits, then the stagnation test (`search_control_and_statistics`).
    pub(super) fn update(
        &mut self,
        sc: &Scenario,
        colony: &mut Proportional,
        it: usize,
        iteration_best: Option<Path>,
    ) {
        let i = it + 1;
        let previous_max = self.tau_max;
        if let Some(ib) = &iteration_best {
            if self.best.as_ref().is_none_or(|b| ib.cost < b.cost) {
                self.best = Some(ib.clone());
                self.best_iteration = Some(it);
                self.tau_max = tau_max_rule(self.p.rho, ib.cost);
                self.tau_min = tau_min_rule(
                    self.tau_max,
                    self.p.p_best,
                    sc.segments(),
                    self.half_candidates,
                );
            }
            if self.restart_best.as_ref().is_none_or(|b| ib.cost < b.cost) {
                self.restart_best = Some(ib.clone());
                self.restart_found = i;
            }
        }
        colony.evaporate(self.p.rho);
        let depositor = if !i.is_multiple_of(self.u_gb) {
            iteration_best.as_ref()
        } else if self.u_gb == 1 && i - self.restart_found > BEST_SO_FAR_AFTER {
            self.best.as_ref()
        } else {
            self.restart_best.as_ref()
        };
        // The deposit is capped at τmax; off the deposited edges τmax binds only when it went
        // down: τ ≤ τmax before and evaporation only lowers it. τmax grows as L_bs falls, and
        // goes down only when the first best-so-far is longer than the greedy path behind the
        // initial estimate: then every edge is clamped in one pass, as ACOTSP clamps always.
        if let Some(path) = depositor {
            colony.deposit(&path.slots, path.cost, self.tau_max);
        }
        self.u_gb = u_gb_schedule(i - self.restart_iteration);
        if self.tau_max < previous_max {
            colony.clamp_all(self.tau_min, self.tau_max);
        } else {
            // The lower limit: max(τmin, ·) on every edge at once. τmin grows with τmax, so the
            // clamps of earlier iterations are all below it and max(τmin, scale·τ') is exact.
            colony.floor = self.tau_min;
        }
        if i.is_multiple_of(BRANCHING_EVERY)
            && let Some(rb) = &self.restart_best
        {
            let branching = branching_on(sc, colony, &rb.slots, self.p.branching_lambda);
            if stagnates(
                branching,
                self.p.branching_limit,
                i - self.restart_found,
                self.p.restart_wait,
            ) {
                self.restart(colony, i);
            }
        }
    }

    /// Every trail back to τmax, and a new restart-best from the next iteration on.
    fn restart(&mut self, colony: &mut Proportional, i: usize) {
        colony.reset(self.tau_max);
        self.restart_best = None;
        self.restart_iteration = i;
        self.restarts += 1;
    }
}

#[cfg(test)]
#[path = "mmas_tests.rs"]
mod tests;
