//! The ant colony system on the layered graph: lockstep construction, local, join and global updates.
//!
//! One implementation serves `basic`, `improved` and every ablation: each of the paper's four
//! changes is a switch read outside the inner loop. Pheromone lives in `pheromone.rs`, η^β in
//! `eta.rs`, meetings of two-ended ants in `meetings.rs`, the shared kernels in `kernels.rs`.

use super::eta::{EtaCache, eta};
use super::kernels::{
    Move, Weight, max_of, path_cost_unchecked, roulette_weights, sum, track_block_max,
};
use super::meetings::{Meetings, splice};
use super::pheromone::Pheromone;
use super::random::UnitRng;
use super::{
    BetaMode, Colony, ColonyParams, Ends, GlobalRule, IterationRecord, MeetRule, RunRecord,
    Switches, Uses,
};
use crate::graph::{EXCEPTIONS_PER_MASK, for_each_in_window, for_each_window_row};
use crate::model::{Path, Scenario};

/// Every ACS runs on every scenario and reads the ACS parameters; t and the backward share only
/// when its switches use them.
impl Colony for Switches {
    fn unsupported(&self, _scenario: &Scenario) -> Option<&'static str> {
        None
    }

    fn uses(&self, what: Uses) -> bool {
        match what {
            Uses::AcsParameters => true,
            Uses::BetaSchedule => self.beta == super::BetaMode::Schedule,
            Uses::TwoEnded => self.ends == Ends::TwoEnded,
        }
    }

    fn run(&self, sc: &Scenario, p: &ColonyParams, seed: u64, optimum: f64) -> RunRecord {
        Acs::new(sc, *self, p, optimum).run(seed)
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
}

impl<'a> Acs<'a> {
    pub(super) fn new(sc: &'a Scenario, sw: Switches, p: &'a ColonyParams, optimum: f64) -> Self {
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
        let eta = EtaCache::new(sc, p.heuristic);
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
        }
    }

    fn run(mut self, seed: u64) -> RunRecord {
        let mut rng = UnitRng::new(seed);
        let mut records = Vec::with_capacity(self.p.iterations);
        let mut best: Option<Path> = None;
        let mut best_iteration = None;
        let mut dead_ants = 0u64;
        let mut joined = Path {
            slots: vec![0; self.sc.planes()],
            cost: 0.0,
        };
        for it in 0..self.p.iterations {
            let beta = self.p.beta_at(self.sw.beta, it);
            self.eta.refresh(self.sc, beta, self.beta_is_steady(it));
            dead_ants += self.construct(&mut rng, it as u32, beta);

            let mut finished = 0u32;
            let mut sum = 0.0;
            let mut iteration_best: Option<usize> = None;
            let mut iteration_best_cost = f64::INFINITY;
            for (k, ant) in self.ants.iter_mut().enumerate() {
                if !ant.alive {
                    continue;
                }
                if !ant.forward {
                    // Sum in start-to-goal order so that the cost recomputes exactly.
                    ant.cost = path_cost_unchecked(self.sc, &ant.trail);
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
                let Some(to) = self.choose(rng, forward, a, from, beta) else {
                    self.ants[k].alive = false;
                    dead += 1;
                    continue;
                };
                // Eq. (3.9), applied each time an ant selects a node: τ ← (1 − μ)·τ + μ·τ0.
                let tau = self.tau.of_move(sc, forward, a, from, to);
                *tau = local_rule(f64::from(*tau), self.p.mu, self.tau0) as Weight;
                let cost = if forward {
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

    /// Prefetches the per-source records (window, mask offset, exceptions, η^β record) ant
    /// `next` will read first ([`prefetch`]): in lockstep each ant's source is known before the
    /// ants ahead of it move, and the misses on those records, scattered over the scenario,
    /// then overlap with the weighing of the ant before it.
    ///
    /// [`prefetch`]: crate::graph::prefetch
    #[inline(always)]
    fn prefetch_for(&self, next: usize, step: usize) {
        if let Some(ant) = self.ants.get(next).filter(|ant| ant.alive) {
            let a = if ant.forward {
                step
            } else {
                self.sc.segments() - 1 - step
            };
            self.sc.prefetch_move(ant.forward, a, ant.slot);
            self.eta.prefetch(self.sc, ant.forward, a, ant.slot);
        }
    }

    /// Transition rule (3.1)–(3.2): with probability q0 the allowed candidate with the largest
    /// τ·η^β, otherwise one drawn with probability ∝ τ·η^β. `None` when the allowed set is empty.
    #[inline(always)]
    fn choose(
        &mut self,
        rng: &mut UnitRng,
        forward: bool,
        a: usize,
        from: usize,
        beta: f64,
    ) -> Option<usize> {
        let sc = self.sc;
        let (window, mask) = if forward {
            (sc.forward_window(a, from), sc.forward_mask(a, from))
        } else {
            (sc.backward_window(a, from), sc.backward_mask(a, from))
        };
        if window.is_empty() {
            return None;
        }
        let q = rng.unit();
        let exploit = q <= self.p.q0;
        let mv = Move {
            forward,
            a,
            from,
            window,
            mask,
        };
        let (area, best) = self.weigh(&mv, beta, exploit);
        self.candidates += area as u64;
        let position = if exploit {
            let (max, block_start, block_end) = best;
            if max <= 0.0 {
                return None;
            }
            // The first position of the largest weight, searched only in the block that holds it.
            block_start
                + self.weights[block_start..block_end]
                    .iter()
                    .position(|&w| w == max)?
        } else {
            let weights = &self.weights[..area];
            let total = f64::from(sum(weights));
            if total <= 0.0 || !total.is_finite() {
                return None;
            }
            roulette_weights(weights, rng.unit() * total, total)
        };
        let width = (window.k1 - window.k0) as usize;
        let i = window.i0 as usize + position / width;
        let k = window.k0 as usize + position % width;
        Some(i * sc.grid().1 + k)
    }

    /// Fills `weights[..area]` with τ·η^β over the window (0 where the move is not allowed) and
    /// returns the area; with `track_max`, also the largest weight and the block (a run of at
    /// most `MAX_BLOCK`, or a row) that first holds it, so that exploitation needs no second pass.
    #[inline(always)]
    fn weigh(&mut self, mv: &Move, beta: f64, track_max: bool) -> (usize, (Weight, usize, usize)) {
        let sc = self.sc;
        let nk = sc.grid().1;
        let Move {
            forward,
            a,
            from,
            window,
            mask,
        } = *mv;
        let width = (window.k1 - window.k0) as usize;
        let source = sc.grid_index(from);
        let mut best: (Weight, usize, usize) = (0.0, 0, 0);
        let base = window.i0 as usize * nk;
        let len = window.area();
        if width == nk
            && let Some(tau) = self.tau.run(sc, mv, 0, base, len)
        {
            // Fast path: τ and η^β (and the mask, when used) are each one contiguous run, from
            // the offset table or from the source's own row.
            let eta = if self.eta.by_offset() {
                self.eta.whole_rows(sc, source, window.i0 as usize, len)
            } else {
                let row = self.eta.source_row(sc, mv, beta);
                self.eta.row_entries(row, 0, len)
            };
            let out = &mut self.weights[..len];
            // τ is 0 on inactive nodes; what is left to forbid are the blocked segments: a few
            // are zeroed one by one, many are cheaper to mask in the same pass.
            let exceptions = if forward {
                sc.forward_exceptions(a, from)
            } else {
                sc.backward_exceptions(a, from)
            };
            match exceptions {
                Some(exceptions) if exceptions.len() * EXCEPTIONS_PER_MASK <= len => {
                    for c in 0..len {
                        out[c] = tau[c] * eta[c];
                    }
                    for &to in exceptions {
                        out[to as usize - base] = 0.0;
                    }
                }
                _ => {
                    let mask = &mask[..len];
                    for c in 0..len {
                        let w = tau[c] * eta[c];
                        out[c] = if mask[c] != 0 { w } else { 0.0 };
                    }
                }
            }
            if track_max {
                track_block_max(out, 0, &mut best);
            }
            return (len, best);
        }
        let cached = (!self.eta.by_offset()).then(|| self.eta.source_row(sc, mv, beta));
        let Acs {
            tau,
            eta,
            weights,
            scratch_tau,
            ..
        } = self;
        // Forced inline (as `for_each_window_row` and `Pheromone::run` are): left to LLVM, the
        // AVX2 copy of the construction called this row loop out of line, which made narrow
        // windows (book-case, 5 × 5) up to 1.4× slower than before that copy existed.
        for_each_window_row(
            window,
            nk,
            #[inline(always)]
            |position, i, row_start| {
                let mask_row = &mask[position..position + width];
                let tau_row: &[Weight] = match tau.run(sc, mv, position, row_start, width) {
                    Some(row) => row,
                    None => {
                        tau.gather_backward(sc, a, from, row_start, &mut scratch_tau[..width]);
                        &scratch_tau[..width]
                    }
                };
                let eta_row = match cached {
                    None => eta.offset_row(sc, source, i, window.k0 as usize, width),
                    Some(row) => eta.row_entries(row, position, width),
                };
                let out = &mut weights[position..position + width];
                for c in 0..width {
                    let w = tau_row[c] * eta_row[c];
                    out[c] = if mask_row[c] != 0 { w } else { 0.0 };
                }
                if track_max {
                    let row_max = max_of(out);
                    if row_max > best.0 {
                        best = (row_max, position, position + width);
                    }
                }
            },
        );
        (len, best)
    }

    /// The best join of this iteration, written into `out` with its cost summed start to goal.
    pub(super) fn best_join(&self, out: &mut Path) -> bool {
        let Some(join) = self.meetings.as_ref().and_then(Meetings::best) else {
            return false;
        };
        let forward = &self.ants[join.forward_ant as usize].trail;
        let backward = &self.ants[join.backward_ant as usize].trail;
        splice(self.sc, join.plane, forward, backward, out);
        true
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
fn greedy_tau0(sc: &Scenario, p: &ColonyParams, optimum: f64) -> f64 {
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

#[cfg(test)]
#[path = "acs_tests.rs"]
mod tests;
