//! The exact optimum when costs depend on time (currents that change with time): earliest
//! arrival, plane by plane (docs/currents.md, "The exact optimum in time"). Each node's label is
//! the earliest time a move from an allowed predecessor ends there, each move started at its
//! source's label; over moves (pairs) under a turn limit. Exact when a later start never
//! arrives earlier (FIFO), which every relaxed move is probed for ([`FifoReport`]).

use super::{rank_incoming, trace_pairs};
use crate::graph::for_each_in_window;
use crate::junction::{Junction, Move, turn_ok};
use crate::model::{FifoReport, Path, Scenario};

/// A move out of a node whose label is `clock`, timed at the label and probed at two later
/// starts within the time step (1/16 and 1/2 of it).
fn probed(
    sc: &Scenario,
    a: usize,
    from: usize,
    to: usize,
    clock: f64,
    fifo: &mut FifoReport,
) -> Option<f64> {
    let step = sc.clock_step(clock);
    let clocks = [clock, clock + step / 16.0, clock + step / 2.0];
    let costs = sc.edge_costs_at(a, from, to, clocks);
    fifo.record(clocks, costs);
    costs[0]
}

/// Earliest arrival over nodes (no turn limit). With costs constant in time it is the
/// length-style programme of [`super::solve_nodes`] step for step: the same sums, the same
/// parents.
pub fn solve_nodes_earliest(scenario: &Scenario) -> (Option<Path>, FifoReport) {
    let mut fifo = FifoReport::default();
    let slots = scenario.slots();
    let segments = scenario.segments();
    let nk = scenario.grid().1;
    let mut best = vec![f64::INFINITY; slots];
    best[scenario.start_slot()] = 0.0;
    let mut parent = vec![u32::MAX; segments * slots];
    let mut next = vec![f64::INFINITY; slots];
    for a in 0..segments {
        next.fill(f64::INFINITY);
        for (from, &label) in best.iter().enumerate() {
            if !label.is_finite() {
                continue;
            }
            let mask = scenario.forward_mask(a, from);
            let window = scenario.forward_window(a, from);
            for_each_in_window(window, nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                let Some(cost) = probed(scenario, a, from, to, label, &mut fifo) else {
                    return;
                };
                let arrival = label + cost;
                if arrival < next[to] {
                    next[to] = arrival;
                    parent[a * slots + to] = from as u32;
                }
            });
        }
        std::mem::swap(&mut best, &mut next);
    }
    let goal = scenario.goal_slot();
    let cost = best[goal];
    if !cost.is_finite() {
        return (None, fifo);
    }
    let mut path = vec![0u32; segments + 1];
    path[segments] = goal as u32;
    for a in (0..segments).rev() {
        path[a] = parent[a * slots + path[a + 1] as usize];
    }
    (Some(Path { slots: path, cost }), fifo)
}

/// Earliest arrival over moves under a turn limit: the state of segment a is an allowed move
/// `from → to`, its label the earliest arrival at `to` by a turn-feasible path ending with it.
/// A move out of `to` starts at the earliest turn-allowed label in; among labels whose arrival
/// rounds to the same total the lowest slot wins, as in [`super::solve_pairs_with_prefixes`]
/// (which it is, step for step, when costs are constant in time).
pub fn solve_pairs_earliest(scenario: &Scenario) -> (Option<Path>, FifoReport) {
    let mut fifo = FifoReport::default();
    let Some(limit) = scenario.turn_limit() else {
        return (None, fifo);
    };
    let g = scenario.layout();
    let slots = scenario.slots();
    let segments = scenario.segments();
    let nk = scenario.grid().1;
    let area = scenario.forward_area();
    let mut best = vec![f64::INFINITY; area];
    let mut parent = vec![u32::MAX; area];
    let start = scenario.start_slot();
    let offset = scenario.forward_offset(0, start);
    let mask = scenario.forward_mask(0, start);
    for_each_in_window(scenario.forward_window(0, start), nk, |position, to| {
        if mask[position] == 1
            && let Some(cost) = probed(scenario, 0, start, to, 0.0, &mut fifo)
        {
            best[offset + position] = 0.0 + cost;
        }
    });
    let mut junction = Junction::default();
    let mut order: Vec<(i64, u32, u32)> = Vec::with_capacity(slots);
    let mut ranked: Vec<(Move, f64)> = Vec::with_capacity(slots);
    for plane in 1..segments {
        for mid in 0..slots {
            if scenario.forward_window(plane, mid).is_empty() {
                continue;
            }
            junction.gather_incoming(&g, plane, mid, |e| best[e].is_finite());
            if junction.incoming.is_empty() {
                continue;
            }
            junction.gather_outgoing(&g, plane, mid, |_| true);
            rank_incoming(&junction.incoming, &best, &mut order, &mut ranked);
            for out in &junction.outgoing {
                let to = out.slot as usize;
                let mut rest = ranked.iter();
                let Some((first, label)) = rest.find(|(into, _)| turn_ok(&limit, into, out)) else {
                    continue;
                };
                let Some(cost) = probed(scenario, plane, mid, to, *label, &mut fifo) else {
                    continue;
                };
                let total = label + cost;
                let mut from = first.slot;
                for (into, later) in rest {
                    // A later label arrives no earlier under FIFO; it can only tie by rounding.
                    if later + cost > total {
                        break;
                    }
                    if into.slot < from
                        && turn_ok(&limit, into, out)
                        && scenario
                            .edge_cost_at(plane, mid, to, *later)
                            .is_some_and(|c| later + c <= total)
                    {
                        from = into.slot;
                    }
                }
                best[out.entry] = total;
                parent[out.entry] = from;
            }
        }
    }
    (trace_pairs(scenario, &best, &parent), fifo)
}
