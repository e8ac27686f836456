//! Ant System (Dorigo, Maniezzo & Colorni 1996) as ACOTSP runs it, on the edges of the layered
//! graph: random-proportional construction (τ^α·η^β, no q0), no local update, and after each
//! iteration evaporation with ρ on every edge, then a deposit of 1/L_k by every ant k that
//! reached the goal (ACOTSP `as_update`). τ starts at 1/(ρ·L_greedy), ACOTSP's `trail_0` for AS.

use super::proportional::Proportional;
use super::random::UnitRng;
use super::{Colony, ColonyCaches, ColonyParams, RunRecord, Uses};
use crate::model::{Path, Scenario};

/// Ant System: no parameters of its own beyond α (and ρ, β, the heuristic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AntSystem;

impl Colony for AntSystem {
    fn unsupported(&self, _scenario: &Scenario) -> Option<&'static str> {
        None
    }

    fn uses(&self, what: Uses) -> bool {
        matches!(what, Uses::Pheromone | Uses::Alpha)
    }

    fn global_rule(&self) -> &'static str {
        "all-ants"
    }

    fn run(
        &self,
        sc: &Scenario,
        caches: &ColonyCaches,
        p: &ColonyParams,
        seed: u64,
        optimum: f64,
    ) -> RunRecord {
        let tau0 = 1.0 / (p.rho * greedy_length(sc, p, optimum));
        let mut colony = Proportional::new(sc, caches, p, tau0);
        let mut rng = UnitRng::new(seed);
        let mut best: Option<Path> = None;
        let mut best_iteration = None;
        let mut records = Vec::with_capacity(p.iterations);
        for it in 0..p.iterations {
            let summary = colony.construct(&mut rng);
            if let Some(path) = colony.improves(&summary, best.as_ref()) {
                best = Some(path);
                best_iteration = Some(it);
            }
            as_update(&mut colony, p.rho);
            records.push(colony.record(&summary, best.as_ref()));
        }
        RunRecord {
            iterations: records,
            best,
            best_iteration,
            dead_ants: colony.dead_ants,
            tau0,
            optimum,
            candidates_weighed: colony.candidates,
        }
    }
}

/// ACOTSP's `as_update`: evaporation τ ← (1 − ρ)·τ everywhere, then τ ← τ + 1/L_k on the edges
/// of every ant k that finished.
pub(super) fn as_update(colony: &mut Proportional, rho: f64) {
    colony.evaporate(rho);
    for k in 0..colony.ants.len() {
        if colony.ants[k].alive {
            let (slots, cost) = (
                std::mem::take(&mut colony.ants[k].slots),
                colony.ants[k].cost,
            );
            colony.deposit(&slots, cost, f64::INFINITY);
            colony.ants[k].slots = slots;
        }
    }
}

/// The length of the greedy path (always the candidate with the largest η) that ACOTSP's nearest
/// neighbour tour stands for, from the ACS's τ0 = 1/(N·L_greedy) (the optimum when it gets stuck).
pub(super) fn greedy_length(sc: &Scenario, p: &ColonyParams, optimum: f64) -> f64 {
    1.0 / (sc.segments() as f64 * super::acs::greedy_tau0(sc, p, optimum))
}

#[cfg(test)]
mod tests {
    use crate::colony::proportional::{deposit_rule, evaporation_rule};

    #[test]
    fn as_update_evaporates_every_edge_then_every_ant_deposits_1_over_l() {
        // ACOTSP as_update on a hand value: τ = 0.5, ρ = 0.1, two ants of lengths 4 and 5 over
        // the edge: 0.9·0.5 + 1/4 + 1/5.
        let tau = deposit_rule(deposit_rule(evaporation_rule(0.5, 0.1), 4.0), 5.0);
        assert!((tau - (0.45 + 0.25 + 0.2)).abs() < 1e-15);
    }
}
