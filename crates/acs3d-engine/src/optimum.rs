//! The exact optimum: a dynamic programme over the planes on the scenario's own allowed sets; over
//! moves (pairs of nodes) instead of nodes when the scenario has a turn limit. Also the least
//! costs from the start and to the goal of every node (or move) that a battery's pruning needs.

use crate::battery::{BatteryBounds, BoundsForm};
use crate::graph::{for_each_in_window, for_each_window_row, position_in};
use crate::junction::{Junction, Move, junction_bytes, turn_ok};
use crate::model::{Path, Scenario};
use crate::reach::Bits;

pub use clock::{solve_nodes_earliest, solve_pairs_earliest};

#[path = "optimum_clock.rs"]
mod clock;

/// Shortest path from the start to the goal under the scenario's additive objective (and its
/// turn limit, if any). `None` when no path is feasible. Ties keep the lowest slot, so the
/// result is deterministic. When costs depend on time: the earliest arrival
/// ([`solve_earliest`]).
pub fn solve(scenario: &Scenario) -> Option<Path> {
    if scenario.is_time_varying() {
        return solve_earliest(scenario).0;
    }
    match scenario.turn_limit() {
        None => solve_nodes(scenario),
        Some(_) => solve_pairs(scenario),
    }
}

/// The earliest-arrival optimum (`optimum_clock.rs`) with what it found about FIFO: over
/// nodes, or over moves under a turn limit.
pub fn solve_earliest(scenario: &Scenario) -> (Option<Path>, crate::model::FifoReport) {
    match scenario.turn_limit() {
        None => solve_nodes_earliest(scenario),
        Some(_) => solve_pairs_earliest(scenario),
    }
}

/// Bytes the pair programme allocates ([`solve`] under a turn limit), known before anything is
/// allocated: a cost (f64) and a parent slot (u32) per entry of the forward windows, the bit of
/// the entries with a prefix that the scenario keeps, and one junction's moves with their order
/// by cost.
pub fn pair_memory_bytes(scenario: &Scenario) -> u64 {
    let (slots, area) = (scenario.slots(), scenario.forward_area());
    let ordered = std::mem::size_of::<(i64, u32, u32)>() + std::mem::size_of::<(Move, f64)>();
    area as u64 * (8 + 4)
        + area.div_ceil(64) as u64 * 8
        + junction_bytes(slots)
        + (slots * ordered) as u64
}

/// An integer whose order is [`f64::total_cmp`]'s, so that sorting by it is sorting by value.
fn order_key(value: f64) -> i64 {
    let bits = value.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// The forward dynamic programme plane by plane over nodes (the layered graph is a DAG),
/// ignoring any turn limit.
pub fn solve_nodes(scenario: &Scenario) -> Option<Path> {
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
            if scenario.offset_lengths().is_some() {
                // Costs by offset: each window row is one slice of the table (no division per
                // move); the same costs, added and compared in the same order.
                let (k0, width) = (window.k0 as usize, (window.k1 - window.k0) as usize);
                let parents = &mut parent[a * slots..(a + 1) * slots];
                for_each_window_row(window, nk, |position, ti, row_start| {
                    let Some(costs) = scenario.offset_cost_row(from, ti) else {
                        return;
                    };
                    let row = mask[position..position + width]
                        .iter()
                        .zip(&costs[k0..k0 + width])
                        .zip(&mut next[row_start..row_start + width])
                        .zip(&mut parents[row_start..row_start + width]);
                    for (((&allowed, &edge), best_to), parent_to) in row {
                        let cost = cost_from + edge;
                        if allowed != 0 && cost < *best_to {
                            *best_to = cost;
                            *parent_to = from as u32;
                        }
                    }
                });
                continue;
            }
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

/// Index of the forward entry `from → to` of segment `a` (forward offset plus window position).
fn entry(scenario: &Scenario, a: usize, from: usize, to: usize) -> Option<usize> {
    let nk = scenario.grid().1;
    position_in(scenario.forward_window(a, from), nk, to)
        .map(|position| scenario.forward_offset(a, from) + position)
}

/// The dynamic programme over moves: the state of segment a is an allowed move `from → to`,
/// its value the cheapest turn-feasible path from the start ending with that move; a move of
/// segment a + 1 out of `to` extends it when the turn at `to` is allowed. Only allowed entries
/// are touched, plane by plane.
fn solve_pairs(scenario: &Scenario) -> Option<Path> {
    solve_pairs_counting(scenario).0
}

/// [`solve_pairs`] with the bytes it allocated, the capacities of its tables (for the test that
/// [`pair_memory_bytes`] bounds them); `(None, 0)` without a turn limit.
pub fn solve_pairs_counting(scenario: &Scenario) -> (Option<Path>, u64) {
    let (path, _, bytes) = solve_pairs_with_prefixes(scenario);
    (path, bytes)
}

/// [`solve_pairs`], with the forward entries that have a turn-allowed prefix from the start (those
/// of finite value: the reachability marks reuse them) and the bytes its tables allocated.
///
/// At each node the moves in are ordered by their value (then slot); a move out takes the first
/// in that order whose turn is allowed, and among the moves whose sum with the move out's cost
/// rounds to the same total, the lowest slot: the value and parent a scan of every move in, in
/// slot order with a strict `<`, would keep, found mostly after a few tests instead of all.
pub(crate) fn solve_pairs_with_prefixes(scenario: &Scenario) -> (Option<Path>, Bits, u64) {
    let Some(limit) = scenario.turn_limit() else {
        return (None, Bits::new(0), 0);
    };
    let g = scenario.layout();
    let slots = scenario.slots();
    let segments = scenario.segments();
    let nk = scenario.grid().1;
    let area = scenario.forward_area();
    let mut best = vec![f64::INFINITY; area];
    // The slot before `from` on the cheapest path ending with the move (u32::MAX on segment 0).
    let mut parent = vec![u32::MAX; area];
    let start = scenario.start_slot();
    let offset = scenario.forward_offset(0, start);
    let mask = scenario.forward_mask(0, start);
    for_each_in_window(scenario.forward_window(0, start), nk, |position, to| {
        if mask[position] == 1 {
            best[offset + position] = scenario.edge_cost(0, start, to);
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
                let cost = scenario.edge_cost(plane, mid, out.slot as usize);
                let mut rest = ranked.iter();
                let Some((first, value)) = rest.find(|(into, _)| turn_ok(&limit, into, out)) else {
                    continue;
                };
                let total = value + cost;
                let mut from = first.slot;
                // A larger value may round to the same total; the lowest slot among them wins.
                for (into, value) in rest {
                    if value + cost > total {
                        break;
                    }
                    if into.slot < from && turn_ok(&limit, into, out) {
                        from = into.slot;
                    }
                }
                best[out.entry] = total;
                parent[out.entry] = from;
            }
        }
    }
    let allocation = (best.capacity() * 8
        + parent.capacity() * 4
        + order.capacity() * std::mem::size_of::<(i64, u32, u32)>()
        + ranked.capacity() * std::mem::size_of::<(Move, f64)>()) as u64
        + junction.bytes();
    let prefixes = Bits::from_fn(area, |e| best[e].is_finite());
    let allocation = allocation + prefixes.bytes() as u64;
    (trace_pairs(scenario, &best, &parent), prefixes, allocation)
}

/// The moves into a node ordered by their value (then slot, distinct, so the order is total
/// and the unstable sort deterministic), with their values, into `ranked`.
pub(super) fn rank_incoming(
    incoming: &[Move],
    best: &[f64],
    order: &mut Vec<(i64, u32, u32)>,
    ranked: &mut Vec<(Move, f64)>,
) {
    order.clear();
    order.extend(
        incoming
            .iter()
            .enumerate()
            .map(|(j, into)| (order_key(best[into.entry]), into.slot, j as u32)),
    );
    order.sort_unstable();
    ranked.clear();
    ranked.extend(order.iter().map(|&(_, _, j)| {
        let into = incoming[j as usize];
        (into, best[into.entry])
    }));
}

/// The path of a pair programme's tables: the cheapest finite move into the goal (lowest slot
/// among equals), then each move's parent back to the start.
pub(super) fn trace_pairs(scenario: &Scenario, best: &[f64], parent: &[u32]) -> Option<Path> {
    let segments = scenario.segments();
    let last = segments - 1;
    let goal = scenario.goal_slot();
    let mut end: Option<(f64, usize)> = None;
    for from in 0..scenario.slots() {
        if let Some(e) = entry(scenario, last, from, goal)
            && scenario.allowed(last, from, goal)
            && best[e].is_finite()
            && end.is_none_or(|(c, _)| best[e] < c)
        {
            end = Some((best[e], from));
        }
    }
    let (cost, from) = end?;
    let mut path = vec![0u32; segments + 1];
    path[segments] = goal as u32;
    path[last] = from as u32;
    for a in (0..last).rev() {
        let e = entry(scenario, a + 1, path[a + 1] as usize, path[a + 2] as usize)?;
        path[a] = parent[e];
    }
    Some(Path { slots: path, cost })
}

/// Bytes [`battery_bounds`] allocates: two f64 per node without a turn limit; under one, an f64
/// per forward and per backward entry and a forward-entry table while it runs.
pub fn battery_bounds_bytes(scenario: &Scenario) -> u64 {
    match scenario.turn_limit() {
        None => 2 * 8 * (scenario.planes() * scenario.slots()) as u64,
        Some(_) => 8 * (2 * scenario.forward_area() + scenario.backward_area()) as u64,
    }
}

/// The least costs that keep ants within `battery_wh` (eq. E6): per node, the cheapest path from
/// the start to it and from it to the goal (a forward and a backward pass of the dynamic
/// programme); under a turn limit, per move, the cheapest turn-limited completion that starts
/// with it and the cheapest turn-limited prefix that ends with it (both passes over moves).
pub fn battery_bounds(scenario: &Scenario, battery_wh: f64) -> BatteryBounds {
    let form = match scenario.turn_limit() {
        None => node_bounds(scenario),
        Some(_) => move_bounds(scenario),
    };
    BatteryBounds { battery_wh, form }
}

fn node_bounds(sc: &Scenario) -> BoundsForm {
    let (slots, segments, nk) = (sc.slots(), sc.segments(), sc.grid().1);
    let mut from_start = vec![f64::INFINITY; (segments + 1) * slots];
    from_start[sc.start_slot()] = 0.0;
    for a in 0..segments {
        for from in 0..slots {
            let here = from_start[a * slots + from];
            if !here.is_finite() {
                continue;
            }
            let mask = sc.forward_mask(a, from);
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                if mask[position] == 1 {
                    let cell = &mut from_start[(a + 1) * slots + to];
                    *cell = cell.min(here + sc.edge_cost(a, from, to));
                }
            });
        }
    }
    let mut to_goal = vec![f64::INFINITY; (segments + 1) * slots];
    to_goal[segments * slots + sc.goal_slot()] = 0.0;
    for a in (0..segments).rev() {
        for from in 0..slots {
            let mask = sc.forward_mask(a, from);
            let mut best = f64::INFINITY;
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                if mask[position] == 1 {
                    best = best.min(sc.edge_cost(a, from, to) + to_goal[(a + 1) * slots + to]);
                }
            });
            to_goal[a * slots + from] = best;
        }
    }
    BoundsForm::Nodes {
        from_start,
        to_goal,
        slots,
    }
}

fn move_bounds(sc: &Scenario) -> BoundsForm {
    let (slots, segments, nk) = (sc.slots(), sc.segments(), sc.grid().1);
    // Completions, by forward entry, from the last segment back.
    let mut to_goal = vec![f64::INFINITY; sc.forward_area()];
    for a in (0..segments).rev() {
        for from in 0..slots {
            let (mask, offset) = (sc.forward_mask(a, from), sc.forward_offset(a, from));
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                let rest = if a + 1 == segments {
                    if to == sc.goal_slot() {
                        0.0
                    } else {
                        f64::INFINITY
                    }
                } else {
                    let (next_mask, next_offset) =
                        (sc.forward_mask(a + 1, to), sc.forward_offset(a + 1, to));
                    let mut best = f64::INFINITY;
                    for_each_in_window(sc.forward_window(a + 1, to), nk, |q, next| {
                        if next_mask[q] == 1 && sc.turn_allowed(a + 1, from, to, next) {
                            best = best.min(to_goal[next_offset + q]);
                        }
                    });
                    best
                };
                to_goal[offset + position] = sc.edge_cost(a, from, to) + rest;
            });
        }
    }
    // Prefixes, by forward entry, from the first segment on; then moved to the backward layout.
    let mut prefix = vec![f64::INFINITY; sc.forward_area()];
    for a in 0..segments {
        for from in 0..slots {
            let (mask, offset) = (sc.forward_mask(a, from), sc.forward_offset(a, from));
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                let before = if a == 0 {
                    if from == sc.start_slot() {
                        0.0
                    } else {
                        f64::INFINITY
                    }
                } else {
                    let back_mask = sc.backward_mask(a - 1, from);
                    let mut best = f64::INFINITY;
                    for_each_in_window(sc.backward_window(a - 1, from), nk, |q, prev| {
                        if back_mask[q] == 1
                            && sc.turn_allowed(a, prev, from, to)
                            && let Some(e) = entry(sc, a - 1, prev, from)
                        {
                            best = best.min(prefix[e]);
                        }
                    });
                    best
                };
                prefix[offset + position] = before + sc.edge_cost(a, from, to);
            });
        }
    }
    let mut from_start = vec![f64::INFINITY; sc.backward_area()];
    for a in 0..segments {
        for to in 0..slots {
            let (mask, offset) = (sc.backward_mask(a, to), sc.backward_offset(a, to));
            for_each_in_window(sc.backward_window(a, to), nk, |position, from| {
                if mask[position] == 1
                    && let Some(e) = entry(sc, a, from, to)
                {
                    from_start[offset + position] = prefix[e];
                }
            });
        }
    }
    BoundsForm::Moves {
        to_goal,
        from_start,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_key_sorts_values_as_total_cmp_does() {
        let values = [
            f64::NEG_INFINITY,
            -3.5,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            2.0,
            2.0 + f64::EPSILON * 2.0,
            1e300,
            f64::INFINITY,
        ];
        for &x in &values {
            for &y in &values {
                assert_eq!(order_key(x).cmp(&order_key(y)), x.total_cmp(&y), "{x} {y}");
            }
        }
    }
}
