//! The ant colony system on the layered graph: lockstep construction, local, join and global updates.
//!
//! One implementation serves `basic`, `improved` and every ablation: each of the paper's four
//! changes is a switch read outside the inner loop.

use super::random::UnitRng;
use super::{
    ColonyParams, Ends, GlobalRule, Heuristic, IterationRecord, MeetRule, PheromoneStore,
    RunRecord, Switches,
};
use crate::graph::{EXCEPTIONS_PER_MASK, for_each_in_window, position_in};
use crate::model::{Path, Scenario, Window};

/// One ant's state during an iteration. `trail[plane]` is the slot chosen on that plane, so a
/// backward ant's trail reads start-to-goal once complete.
struct Ant {
    trail: Vec<u32>,
    slot: usize,
    cost: f64,
    alive: bool,
    forward: bool,
    /// Moves made in this iteration (the trail is valid for that many planes from its end).
    steps: usize,
}

/// Shortest forward prefix (or backward suffix) through a node in this iteration, and its ant.
/// `iteration` stamps the entry, so that stale entries need no clearing between iterations.
#[derive(Clone, Copy)]
struct Through {
    cost: f64,
    ant: u32,
    iteration: u32,
}

/// Pheromone, η^β and weights are stored in single precision: the transition rule only ranks and
/// samples them, and half-width values halve the memory traffic of the weighing loop.
type Weight = f32;

const NOBODY: Through = Through {
    cost: f64::INFINITY,
    ant: u32::MAX,
    iteration: u32::MAX,
};

/// The best join seen so far in this iteration: total cost, plane, forward and backward ant.
#[derive(Clone, Copy)]
struct Join {
    cost: f64,
    plane: usize,
    forward_ant: u32,
    backward_ant: u32,
}

pub(super) fn run(
    scenario: &Scenario,
    switches: &Switches,
    params: &ColonyParams,
    seed: u64,
    optimum: f64,
) -> RunRecord {
    Colony::new(scenario, *switches, params, optimum).run(seed)
}

struct Colony<'a> {
    sc: &'a Scenario,
    sw: Switches,
    p: &'a ColonyParams,
    segments: usize,
    slots: usize,
    tau0: f64,
    optimum: f64,
    /// Node pheromone τ(plane, slot) (paper §3.1), when the store is `Node`.
    node_tau: Vec<Weight>,
    /// Edge pheromone τ(a, from, to) between planes a and a + 1, when the store is `Edge`.
    edge_tau: Vec<Weight>,
    /// Segment lengths by grid offset, when η^β depends on the offset only.
    offset_lengths: Option<&'a [f64]>,
    /// η^β by grid offset for the β in force (`table_beta`).
    eta_table: Vec<Weight>,
    /// ln of the offset lengths, so that a new β costs one exp per offset.
    log_lengths: Vec<f64>,
    /// The same values laid out per source vertical index fk as [fk][Δi][tk], so that a window
    /// spanning whole rows reads η^β as one contiguous run (one flat loop per step).
    eta_by_source_k: Vec<Weight>,
    table_beta: f64,
    weights: Vec<Weight>,
    scratch_tau: Vec<Weight>,
    /// η^β per source window when it is not a function of the offset (goal heuristic, book
    /// fitness): rows laid out in window order, `eta_row_start` by (direction, plane, source),
    /// `eta_row_beta` the β each row holds (NaN: never computed).
    eta_rows: Vec<Weight>,
    eta_row_start: Vec<usize>,
    eta_row_beta: Vec<f64>,
    ants: Vec<Ant>,
    prefix: Vec<Through>,
    suffix: Vec<Through>,
    iteration: u32,
    join: Option<Join>,
    candidates: u64,
}

impl<'a> Colony<'a> {
    fn new(sc: &'a Scenario, sw: Switches, p: &'a ColonyParams, optimum: f64) -> Self {
        let segments = sc.segments();
        let slots = sc.slots();
        let planes = sc.planes();
        let offset_lengths = match p.heuristic {
            Heuristic::Segment => sc.offset_lengths(),
            Heuristic::Goal => None,
        };
        let backward = match sw.ends {
            Ends::StartOnly => 0,
            Ends::TwoEnded => (p.ants as f64 * p.backward_share).floor() as usize,
        };
        let ants = (0..p.ants)
            .map(|k| Ant {
                trail: vec![0; planes],
                slot: 0,
                cost: 0.0,
                alive: false,
                forward: k < p.ants - backward,
                steps: 0,
            })
            .collect();
        let two_ended = sw.ends == Ends::TwoEnded;
        let mut colony = Colony {
            sc,
            sw,
            p,
            segments,
            slots,
            tau0: 0.0,
            optimum,
            node_tau: Vec::new(),
            edge_tau: Vec::new(),
            offset_lengths,
            log_lengths: offset_lengths
                .map_or_else(Vec::new, |lengths| lengths.iter().map(|l| l.ln()).collect()),
            eta_table: vec![0.0; offset_lengths.map_or(0, <[f64]>::len)],
            eta_by_source_k: vec![
                0.0;
                offset_lengths.map_or(0, |_| {
                    let (ni, nk) = sc.grid();
                    nk * (2 * ni - 1) * nk
                })
            ],
            table_beta: f64::NAN,
            weights: vec![0.0; slots],
            scratch_tau: vec![0.0; sc.grid().1],
            eta_rows: Vec::new(),
            eta_row_start: Vec::new(),
            eta_row_beta: Vec::new(),
            ants,
            prefix: if two_ended {
                vec![NOBODY; planes * slots]
            } else {
                Vec::new()
            },
            suffix: if two_ended {
                vec![NOBODY; planes * slots]
            } else {
                Vec::new()
            },
            iteration: 0,
            join: None,
            candidates: 0,
        };
        if colony.offset_lengths.is_none() {
            let mut starts = Vec::with_capacity(2 * segments * slots + 1);
            let mut total = 0;
            for forward in [true, false] {
                for a in 0..segments {
                    for from in 0..slots {
                        starts.push(total);
                        total += if forward {
                            sc.forward_window(a, from).area()
                        } else {
                            sc.backward_window(a, from).area()
                        };
                    }
                }
            }
            starts.push(total);
            colony.eta_rows = vec![0.0; total];
            colony.eta_row_start = starts;
            colony.eta_row_beta = vec![f64::NAN; 2 * segments * slots];
        }
        colony.tau0 = p.tau0.unwrap_or_else(|| colony.greedy_tau0());
        // τ0 where a move is possible and 0 elsewhere: inactive nodes and forbidden edges then
        // weigh 0 without a mask, and no update ever makes them positive.
        match sw.store {
            PheromoneStore::Node => {
                colony.node_tau = (0..planes * slots)
                    .map(|cell| {
                        if sc.is_active(cell / slots, cell % slots) {
                            colony.tau0 as Weight
                        } else {
                            0.0
                        }
                    })
                    .collect();
            }
            PheromoneStore::Edge => {
                // One entry per candidate of every forward window, in window order.
                colony.edge_tau = vec![0.0; sc.forward_area()];
                for a in 0..segments {
                    for from in 0..slots {
                        let mask = sc.forward_mask(a, from);
                        let taus = &mut colony.edge_tau[sc.forward_offset(a, from)..][..mask.len()];
                        for (tau, &allowed) in taus.iter_mut().zip(mask) {
                            if allowed == 1 {
                                *tau = colony.tau0 as Weight;
                            }
                        }
                    }
                }
            }
        }
        colony
    }

    /// τ0 = 1 / (N · L_greedy) (ACS convention), from one greedy path that always takes the
    /// candidate with the largest η; if the greedy ant gets stuck, from the exact optimum instead.
    fn greedy_tau0(&mut self) -> f64 {
        let mut slot = self.sc.start_slot();
        let mut length = 0.0;
        for a in 0..self.segments {
            let window = self.sc.forward_window(a, slot);
            let mask = self.sc.forward_mask(a, slot);
            let nk = self.sc.grid().1;
            let mut best: Option<(f64, usize)> = None;
            for_each_in_window(window, nk, |position, to| {
                if mask[position] == 1 {
                    let eta = self.eta(true, a, slot, to);
                    if best.is_none_or(|(b, _)| eta > b) {
                        best = Some((eta, to));
                    }
                }
            });
            match best {
                Some((_, to)) => {
                    length += self.sc.edge_cost(a, slot, to);
                    slot = to;
                }
                None => return 1.0 / (self.segments as f64 * self.optimum.max(f64::MIN_POSITIVE)),
            }
        }
        1.0 / (self.segments as f64 * length)
    }

    /// η for a move (eq. (3.3), or the goal-aware option); `from` and `to` in the ant's direction.
    #[inline]
    fn eta(&self, forward: bool, a: usize, from: usize, to: usize) -> f64 {
        let sc = self.sc;
        let segment = if forward {
            sc.edge_cost(a, from, to)
        } else {
            sc.edge_cost(a, to, from)
        };
        let cost = match self.p.heuristic {
            Heuristic::Segment => segment,
            Heuristic::Goal if forward => {
                segment + sc.distance(a + 1, to, self.segments, sc.goal_slot())
            }
            Heuristic::Goal => segment + sc.distance(a, to, 0, sc.start_slot()),
        };
        1.0 / cost.max(f64::MIN_POSITIVE)
    }

    fn refresh_eta_table(&mut self, beta: f64) {
        if let Some(lengths) = self.offset_lengths
            && beta != self.table_beta
        {
            let exact = beta == 1.0 || beta == 2.0;
            for ((value, &length), &log_length) in self
                .eta_table
                .iter_mut()
                .zip(lengths)
                .zip(&self.log_lengths)
            {
                // (1/L)^β = exp(−β·ln L): one exp per offset while β follows the schedule.
                *value = if length <= 0.0 {
                    0.0
                } else if exact {
                    pow(1.0 / length, beta) as Weight
                } else {
                    (-beta * log_length).exp() as Weight
                };
            }
            let (ni, nk) = self.sc.grid();
            let offsets_per_row = 2 * nk - 1;
            let mut out = 0;
            for fk in 0..nk {
                for di in 0..(2 * ni - 1) {
                    let row = &self.eta_table[di * offsets_per_row + (nk - 1 - fk)..][..nk];
                    self.eta_by_source_k[out..out + nk].copy_from_slice(row);
                    out += nk;
                }
            }
            self.table_beta = beta;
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
            self.iteration = it as u32;
            let beta = self.p.beta_at(self.sw.beta, it);
            self.refresh_eta_table(beta);
            dead_ants += self.construct(&mut rng, beta);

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
            if self.sw.ends == Ends::TwoEnded
                && self.best_join(&mut joined)
                && best.as_ref().is_none_or(|b| joined.cost < b.cost)
            {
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

    /// Builds every ant's path in lockstep, one plane per step, with the local update (3.9) right
    /// after each move (§3.4). Returns the number of ants that died on an empty allowed set.
    fn construct(&mut self, rng: &mut UnitRng, beta: f64) -> u64 {
        let (start, goal, segments) = (self.sc.start_slot(), self.sc.goal_slot(), self.segments);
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
        let two_ended = self.sw.ends == Ends::TwoEnded;
        self.join = None;
        let mut dead = 0;
        for step in 0..segments {
            for k in 0..self.ants.len() {
                if !self.ants[k].alive {
                    continue;
                }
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
                self.local_update(forward, a, from, to);
                let cost = if forward {
                    self.sc.edge_cost(a, from, to)
                } else {
                    self.sc.edge_cost(a, to, from)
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
                if two_ended && target_plane > 0 && target_plane < segments && meets_here {
                    let cost = ant.cost;
                    self.record_meeting(forward, target_plane, to, cost, k as u32);
                }
            }
        }
        dead
    }

    /// Transition rule (3.1)–(3.2): with probability q0 the allowed candidate with the largest
    /// τ·η^β, otherwise one drawn with probability ∝ τ·η^β. `None` when the allowed set is empty.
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
        let (area, best) = self.weigh(forward, a, from, window, mask, beta, exploit);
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
            roulette(weights, rng.unit() * total)
        };
        let width = (window.k1 - window.k0) as usize;
        let i = window.i0 as usize + position / width;
        let k = window.k0 as usize + position % width;
        Some(i * sc.grid().1 + k)
    }

    /// Fills `weights[..area]` with τ·η^β over the window (0 where the move is not allowed) and
    /// returns the area; with `track_max`, also the largest weight and the start of its row
    /// (the first row holding it), so that exploitation needs no second pass over the window.
    #[allow(clippy::too_many_arguments)]
    fn weigh(
        &mut self,
        forward: bool,
        a: usize,
        from: usize,
        window: Window,
        mask: &[u8],
        beta: f64,
        track_max: bool,
    ) -> (usize, (Weight, usize, usize)) {
        let sc = self.sc;
        let (ni, nk) = sc.grid();
        let slots = self.slots;
        let target_plane = if forward { a + 1 } else { a };
        let width = (window.k1 - window.k0) as usize;
        let (fi, fk) = sc.grid_index(from);
        let mut best: (Weight, usize, usize) = (0.0, 0, 0);
        let strided_tau = self.sw.store == PheromoneStore::Edge && !forward;
        if width == nk && self.offset_lengths.is_some() && !strided_tau {
            // Fast path: τ and η^β (and the mask, when used) are each one contiguous run.
            let base = window.i0 as usize * nk;
            let len = (window.i1 - window.i0) as usize * nk;
            let tau = match self.sw.store {
                PheromoneStore::Node => &self.node_tau[target_plane * slots + base..][..len],
                PheromoneStore::Edge => &self.edge_tau[sc.forward_offset(a, from)..][..len],
            };
            let eta_start = (fk * (2 * ni - 1) + (window.i0 as usize + ni - 1 - fi)) * nk;
            let eta = &self.eta_by_source_k[eta_start..eta_start + len];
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
                for (block, chunk) in out.chunks(MAX_BLOCK).enumerate() {
                    let block_max = max_of(chunk);
                    if block_max > best.0 {
                        best = (
                            block_max,
                            block * MAX_BLOCK,
                            block * MAX_BLOCK + chunk.len(),
                        );
                    }
                }
            }
            return (len, best);
        }
        let cached = if self.offset_lengths.is_none() {
            Some(self.cached_eta_row(forward, a, from, window, mask, beta))
        } else {
            None
        };
        let mut position = 0;
        for i in window.i0 as usize..window.i1 as usize {
            let row_start = i * nk + window.k0 as usize;
            let mask_row = &mask[position..position + width];
            let tau_row: &[Weight] = match (self.sw.store, forward) {
                (PheromoneStore::Node, _) => {
                    &self.node_tau[target_plane * slots + row_start..][..width]
                }
                (PheromoneStore::Edge, true) => {
                    &self.edge_tau[sc.forward_offset(a, from) + position..][..width]
                }
                (PheromoneStore::Edge, false) => {
                    // The edge target → from of the start-to-goal direction; outside the
                    // target's forward window it is not allowed and weighs 0.
                    for (c, value) in self.scratch_tau[..width].iter_mut().enumerate() {
                        let target = row_start + c;
                        *value = position_in(sc.forward_window(a, target), nk, from)
                            .map_or(0.0, |p| self.edge_tau[sc.forward_offset(a, target) + p]);
                    }
                    &self.scratch_tau[..width]
                }
            };
            let eta_row: &[Weight] = match self.offset_lengths {
                Some(_) => {
                    let start =
                        (i + ni - 1 - fi) * (2 * nk - 1) + (window.k0 as usize + nk - 1 - fk);
                    &self.eta_table[start..start + width]
                }
                None => {
                    let start = cached.unwrap_or(0) + position;
                    &self.eta_rows[start..start + width]
                }
            };
            let out = &mut self.weights[position..position + width];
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
            position += width;
        }
        (position, best)
    }

    /// Where η^β of `from`'s window starts in `eta_rows`, (re)computed when β has changed since
    /// it was last used: the general heuristic then costs one `powf` per candidate per β, not per
    /// move. Values are those the transition rule would compute, so results do not change.
    fn cached_eta_row(
        &mut self,
        forward: bool,
        a: usize,
        from: usize,
        window: Window,
        mask: &[u8],
        beta: f64,
    ) -> usize {
        let source = (usize::from(!forward) * self.segments + a) * self.slots + from;
        let start = self.eta_row_start[source];
        if self.eta_row_beta[source] != beta {
            let nk = self.sc.grid().1;
            for_each_in_window(window, nk, |position, to| {
                let value = if mask[position] == 0 {
                    0.0
                } else {
                    pow(self.eta(forward, a, from, to), beta) as Weight
                };
                self.eta_rows[start + position] = value;
            });
            self.eta_row_beta[source] = beta;
        }
        start
    }

    /// Index in `edge_tau` of the allowed edge `from` (plane a) → `to` (plane a + 1).
    #[inline]
    fn edge_index(&self, a: usize, from: usize, to: usize) -> usize {
        let sc = self.sc;
        let position = position_in(sc.forward_window(a, from), sc.grid().1, to)
            .expect("an allowed edge lies inside its source's window");
        sc.forward_offset(a, from) + position
    }

    /// Eq. (3.9), applied each time an ant selects a node: τ ← (1 − μ)·τ + μ·τ0, on the node or
    /// on the edge just traversed.
    #[inline]
    fn local_update(&mut self, forward: bool, a: usize, from: usize, to: usize) {
        let mu = self.p.mu;
        let tau = match self.sw.store {
            PheromoneStore::Node => {
                &mut self.node_tau[(if forward { a + 1 } else { a }) * self.slots + to]
            }
            PheromoneStore::Edge => {
                let (f, t) = if forward { (from, to) } else { (to, from) };
                let index = self.edge_index(a, f, t);
                &mut self.edge_tau[index]
            }
        };
        *tau = local_rule(f64::from(*tau), mu, self.tau0) as Weight;
    }

    /// Keeps the shortest forward prefix and backward suffix through each node in this
    /// iteration, and the best join (eq. (3.10): L_new = L(k1) + L(k2)) as they arrive. Every
    /// improvement of either side re-adds the pair, so the running minimum equals the minimum
    /// over nodes of best prefix + best suffix, in O(1) per move.
    #[inline]
    fn record_meeting(&mut self, forward: bool, plane: usize, slot: usize, cost: f64, ant: u32) {
        let cell = plane * self.slots + slot;
        let now = self.iteration;
        let (mine, theirs) = if forward {
            (&mut self.prefix[cell], self.suffix[cell])
        } else {
            (&mut self.suffix[cell], self.prefix[cell])
        };
        if mine.iteration == now && mine.cost <= cost {
            return;
        }
        *mine = Through {
            cost,
            ant,
            iteration: now,
        };
        if theirs.iteration != now {
            return;
        }
        let total = cost + theirs.cost;
        if self.join.is_none_or(|j| total < j.cost) {
            let (forward_ant, backward_ant) = if forward {
                (ant, theirs.ant)
            } else {
                (theirs.ant, ant)
            };
            self.join = Some(Join {
                cost: total,
                plane,
                forward_ant,
                backward_ant,
            });
        }
    }

    /// The best join of this iteration, written into `out` with its cost summed start to goal.
    fn best_join(&self, out: &mut Path) -> bool {
        let Some(join) = self.join else {
            return false;
        };
        let plane = join.plane;
        let forward = &self.ants[join.forward_ant as usize];
        let backward = &self.ants[join.backward_ant as usize];
        out.slots[..=plane].copy_from_slice(&forward.trail[..=plane]);
        out.slots[plane..].copy_from_slice(&backward.trail[plane..]);
        out.cost = path_cost_unchecked(self.sc, &out.slots);
        true
    }

    /// Eq. (3.11)–(3.12): the nodes (or edges) of a join that beat the best get
    /// τ ← (1 − μ)·τ + μ·Δτ with Δτ = 1/L_new.
    fn join_update(&mut self, path: &Path) {
        let deposit = 1.0 / path.cost;
        let mu = self.p.mu;
        self.for_each_on_path(path, |tau| {
            *tau = local_rule(f64::from(*tau), mu, deposit) as Weight
        });
    }

    /// Eq. (3.5)–(3.7) in the chosen reading.
    fn global_update(&mut self, best: &Path) {
        let rho = self.p.rho;
        match self.sw.global {
            GlobalRule::BestTour => {
                let deposit = 1.0 / best.cost;
                self.for_each_on_path(best, |tau| {
                    *tau = global_rule(f64::from(*tau), rho, deposit) as Weight
                });
            }
            GlobalRule::AllAnts => {
                let store = match self.sw.store {
                    PheromoneStore::Node => &mut self.node_tau,
                    PheromoneStore::Edge => &mut self.edge_tau,
                };
                for tau in store.iter_mut() {
                    *tau = (f64::from(*tau) * (1.0 - rho)) as Weight;
                }
                for k in 0..self.ants.len() {
                    if !self.ants[k].alive {
                        continue;
                    }
                    let deposit = rho / self.ants[k].cost;
                    let trail = std::mem::take(&mut self.ants[k].trail);
                    self.for_each_on_trail(&trail, |tau| {
                        *tau = (f64::from(*tau) + deposit) as Weight
                    });
                    self.ants[k].trail = trail;
                }
            }
        }
    }

    fn for_each_on_path(&mut self, path: &Path, f: impl FnMut(&mut Weight)) {
        self.for_each_on_trail(&path.slots, f);
    }

    /// Visits the pheromone of every node (interior planes) or every edge of a start-to-goal trail.
    fn for_each_on_trail(&mut self, trail: &[u32], mut f: impl FnMut(&mut Weight)) {
        let slots = self.slots;
        match self.sw.store {
            PheromoneStore::Node => {
                for (plane, &slot) in trail.iter().enumerate().take(self.segments).skip(1) {
                    f(&mut self.node_tau[plane * slots + slot as usize]);
                }
            }
            PheromoneStore::Edge => {
                for a in 0..self.segments {
                    let (from, to) = (trail[a] as usize, trail[a + 1] as usize);
                    let index = self.edge_index(a, from, to);
                    f(&mut self.edge_tau[index]);
                }
            }
        }
    }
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

/// x^β with the common exponents taken exactly (β = 1, 2 give the same bits as a product).
#[inline]
fn pow(x: f64, beta: f64) -> f64 {
    if beta == 2.0 {
        x * x
    } else if beta == 1.0 {
        x
    } else if beta == 0.0 {
        1.0
    } else {
        x.powf(beta)
    }
}

/// Cost of a trail the colony built through allowed moves, summed start to goal.
fn path_cost_unchecked(sc: &Scenario, trail: &[u32]) -> f64 {
    let mut cost = 0.0;
    for a in 0..trail.len() - 1 {
        cost += sc.edge_cost(a, trail[a] as usize, trail[a + 1] as usize);
    }
    cost
}

/// Block length over which exploitation keeps a running maximum before the final scan.
const MAX_BLOCK: usize = 64;

/// The largest weight (0 for none), in eight lanes so that the loop vectorises.
#[inline]
fn max_of(weights: &[Weight]) -> Weight {
    let mut lanes: [Weight; 8] = [0.0; 8];
    let mut chunks = weights.chunks_exact(8);
    for chunk in &mut chunks {
        for lane in 0..8 {
            lanes[lane] = if chunk[lane] > lanes[lane] {
                chunk[lane]
            } else {
                lanes[lane]
            };
        }
    }
    let mut max = lanes.iter().copied().fold(0.0, Weight::max);
    for &w in chunks.remainder() {
        max = if w > max { w } else { max };
    }
    max
}

#[inline]
fn sum(weights: &[Weight]) -> Weight {
    let mut lanes: [Weight; 4] = [0.0; 4];
    let mut chunks = weights.chunks_exact(4);
    for chunk in &mut chunks {
        for lane in 0..4 {
            lanes[lane] += chunk[lane];
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + chunks.remainder().iter().sum::<Weight>()
}

/// Roulette wheel (eq. (3.2)): the first position whose cumulative weight exceeds `target`;
/// rounding at the very end falls back to the last positive weight.
/// Shared by every colony (the book program's weights are f64, the ACS's f32).
#[inline]
pub(super) fn roulette<W: Copy + Into<f64>>(weights: &[W], target: f64) -> usize {
    let mut acc = 0.0;
    let mut last_positive = 0;
    for (position, &w) in weights.iter().enumerate() {
        let w: f64 = w.into();
        if w > 0.0 {
            acc += w;
            last_positive = position;
            if acc > target {
                return position;
            }
        }
    }
    last_positive
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colony::BetaMode;

    #[test]
    fn eq_3_9_local_update_moves_tau_towards_tau0() {
        assert!((local_rule(1.0, 0.1, 0.5) - 0.95).abs() < 1e-15);
        assert_eq!(local_rule(0.5, 0.3, 0.5), 0.5, "τ0 is a fixed point");
        assert_eq!(local_rule(2.0, 1.0, 0.25), 0.25, "μ = 1 resets to τ0");
    }

    #[test]
    fn eq_3_5_global_update_evaporates_and_deposits() {
        assert!(
            (global_rule(1.0, 0.1, 0.0) - 0.9).abs() < 1e-15,
            "no deposit: evaporation only"
        );
        assert!((global_rule(1.0, 0.1, 1.0 / 20.0) - (0.9 + 0.005)).abs() < 1e-15);
    }

    #[test]
    fn eq_3_1_exploitation_maximum_over_lanes() {
        assert_eq!(max_of(&[0.0, 0.3, 0.7, 0.7, 0.1, 0.0, 0.2]), 0.7);
        assert_eq!(max_of(&[0.0, 0.0, 0.0, 0.0, 0.0]), 0.0);
        assert_eq!(max_of(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.5]), 0.5);
        assert_eq!(max_of(&[]), 0.0);
    }

    #[test]
    fn eq_3_2_roulette_draws_in_proportion_to_weight() {
        let weights = [0.0, 1.0, 0.0, 3.0];
        assert_eq!(roulette(&weights, 0.0), 1);
        assert_eq!(roulette(&weights, 0.999), 1);
        assert_eq!(roulette(&weights, 1.0), 3);
        assert_eq!(roulette(&weights, 3.999), 3);
        assert_eq!(
            roulette(&weights, 4.0),
            3,
            "rounding at the end keeps the last positive weight"
        );
        let mut rng = UnitRng::new(3);
        let mut hits = [0usize; 4];
        for _ in 0..40_000 {
            hits[roulette(&weights, rng.unit() * 4.0)] += 1;
        }
        assert_eq!(hits[0] + hits[2], 0);
        let share = hits[3] as f64 / 40_000.0;
        assert!((share - 0.75).abs() < 0.01, "share {share}");
    }

    fn colony_on<'a>(sc: &'a Scenario, sw: Switches, p: &'a ColonyParams) -> Colony<'a> {
        let optimum = sc.optimum().expect("feasible").cost;
        Colony::new(sc, sw, p, optimum)
    }

    /// Cost of the moves of a trail between two planes, summed in start-to-goal order.
    fn cost_between(sc: &Scenario, trail: &[u32], from_plane: usize, to_plane: usize) -> f64 {
        (from_plane..to_plane)
            .map(|a| sc.edge_cost(a, trail[a] as usize, trail[a + 1] as usize))
            .sum()
    }

    #[test]
    fn eq_3_10_best_join_is_the_cheapest_prefix_plus_suffix_over_shared_nodes() {
        let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
        let params = ColonyParams {
            ants: 30,
            q0: 0.3,
            ..ColonyParams::default()
        };
        let mut colony = colony_on(&sc, Switches::IMPROVED, &params);
        let mut rng = UnitRng::new(11);
        let n = sc.segments();
        let mut joins_seen = 0;
        for it in 0..20 {
            colony.iteration = it;
            colony.refresh_eta_table(params.beta_at(BetaMode::Schedule, it as usize));
            colony.construct(&mut rng, params.beta_at(BetaMode::Schedule, it as usize));
            // Brute force over every forward × backward pair and every interior plane.
            let mut brute = f64::INFINITY;
            for f in colony.ants.iter().filter(|a| a.forward) {
                for b in colony.ants.iter().filter(|a| !a.forward) {
                    for plane in 1..n {
                        let f_reached = plane <= f.steps;
                        let b_reached = n - plane <= b.steps;
                        if f_reached && b_reached && f.trail[plane] == b.trail[plane] {
                            let total = cost_between(&sc, &f.trail, 0, plane)
                                + cost_between(&sc, &b.trail, plane, n);
                            brute = brute.min(total);
                        }
                    }
                }
            }
            let mut joined = Path {
                slots: vec![0; sc.planes()],
                cost: 0.0,
            };
            if colony.best_join(&mut joined) {
                joins_seen += 1;
                let recorded = colony.join.unwrap().cost;
                assert!(
                    (recorded - brute).abs() < 1e-9,
                    "join {recorded} vs brute force {brute}"
                );
                assert_eq!(
                    sc.path_cost(&joined.slots),
                    Some(joined.cost),
                    "the joined path is feasible"
                );
                assert!((joined.cost - brute).abs() < 1e-9);
            } else {
                assert!(brute.is_infinite());
            }
        }
        assert!(
            joins_seen > 10,
            "the trails meet in most iterations ({joins_seen})"
        );
    }

    #[test]
    fn eq_3_6_3_7_all_ants_deposit_sums_1_over_l_of_each_ant_through_the_node() {
        let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
        let params = ColonyParams {
            ants: 8,
            rho: 0.2,
            ..ColonyParams::default()
        };
        let mut colony = colony_on(&sc, Switches::IMPROVED_LITERAL, &params);
        let mut rng = UnitRng::new(5);
        colony.refresh_eta_table(4.0);
        colony.construct(&mut rng, 4.0);
        for ant in colony.ants.iter_mut().filter(|a| a.alive) {
            ant.cost = path_cost_unchecked(&sc, &ant.trail);
        }
        let before = colony.node_tau.clone();
        let best = colony
            .ants
            .iter()
            .find(|a| a.alive)
            .map(|a| Path {
                slots: a.trail.clone(),
                cost: a.cost,
            })
            .unwrap();
        colony.global_update(&best);
        let slots = sc.slots();
        for plane in 1..sc.segments() {
            for slot in 0..slots {
                let deposit: f64 = colony
                    .ants
                    .iter()
                    .filter(|a| a.alive && a.trail[plane] as usize == slot)
                    .map(|a| 1.0 / a.cost)
                    .sum();
                let expected =
                    (1.0 - 0.2) * f64::from(before[plane * slots + slot]) + 0.2 * deposit;
                let got = f64::from(colony.node_tau[plane * slots + slot]);
                // τ is stored in single precision.
                assert!(
                    (got - expected).abs() <= 1e-6 * expected.max(1e-30),
                    "plane {plane} slot {slot}"
                );
            }
        }
    }

    #[test]
    fn eq_3_3_segment_heuristic_is_the_inverse_distance_and_goal_adds_the_rest() {
        let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
        let segment = ColonyParams::default();
        let colony = colony_on(&sc, Switches::BASIC, &segment);
        let (from, to) = (sc.start_slot(), sc.start_slot() + 3);
        let d = sc.distance(0, from, 1, to);
        assert!((colony.eta(true, 0, from, to) - 1.0 / d).abs() < 1e-15);
        let goal = ColonyParams {
            heuristic: Heuristic::Goal,
            ..ColonyParams::default()
        };
        let colony = colony_on(&sc, Switches::BASIC, &goal);
        let rest = sc.distance(1, to, sc.segments(), sc.goal_slot());
        assert!((colony.eta(true, 0, from, to) - 1.0 / (d + rest)).abs() < 1e-15);
    }

    #[test]
    fn tau0_follows_the_acs_convention_from_a_greedy_path() {
        let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
        let p = ColonyParams::default();
        let colony = colony_on(&sc, Switches::BASIC, &p);
        // The greedy path on the sphere cube is no shorter than the optimum.
        let optimum = sc.optimum().unwrap().cost;
        let greedy_length = 1.0 / (colony.tau0 * sc.segments() as f64);
        assert!(greedy_length >= optimum - 1e-12);
        let fixed = ColonyParams {
            tau0: Some(0.125),
            ..ColonyParams::default()
        };
        assert_eq!(colony_on(&sc, Switches::BASIC, &fixed).tau0, 0.125);
    }

    #[test]
    fn lane_sum_matches_a_plain_sum() {
        let w: Vec<Weight> = (0..23).map(|i| i as Weight * 0.5).collect();
        assert_eq!(sum(&w), w.iter().sum::<Weight>());
    }
}
