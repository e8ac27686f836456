//! The exact optimum: a dynamic programme over the planes on the scenario's own allowed sets.

use crate::graph::for_each_in_window;
use crate::model::{Path, Scenario};

/// Shortest path from the start to the goal under the scenario's additive objective, by a
/// forward dynamic programme plane by plane (the layered graph is a DAG). `None` when no path
/// is feasible. Ties keep the lowest slot, so the result is deterministic.
pub fn solve(scenario: &Scenario) -> Option<Path> {
    let slots = scenario.slots();
    let segments = scenario.segments();
    let nk = scenario.grid().1;
    let mut best = vec![f64::INFINITY; slots];
    best[scenario.start_slot()] = 0.0;
    let mut parent = vec![u32::MAX; segments * slots];
    let mut next = vec![f64::INFINITY; slots];
    for a in 0..segments {
        next.fill(f64::INFINITY);
        for (from, &cost_from) in best.iter().enumerate() {
            if !cost_from.is_finite() {
                continue;
            }
            let mask = scenario.forward_mask(a, from);
            let window = scenario.forward_window(a, from);
            for_each_in_window(window, nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                let cost = cost_from + scenario.edge_cost(a, from, to);
                if cost < next[to] {
                    next[to] = cost;
                    parent[a * slots + to] = from as u32;
                }
            });
        }
        std::mem::swap(&mut best, &mut next);
    }
    let goal = scenario.goal_slot();
    let cost = best[goal];
    if !cost.is_finite() {
        return None;
    }
    let mut path = vec![0u32; segments + 1];
    path[segments] = goal as u32;
    for a in (0..segments).rev() {
        path[a] = parent[a * slots + path[a + 1] as usize];
    }
    Some(Path { slots: path, cost })
}
