//! Reachability marks and the pair programme: a move is marked iff some feasible start → goal
//! path uses it (every path enumerated on tiny grids, with and without a turn limit); the pair
//! programme's optimum is the one a scan of every pair keeps, path and bits; and the memory
//! estimate bounds what the build, the marks and the pair programme allocate.

mod common;

use std::collections::HashSet;

use acs3d_engine::graph::for_each_in_window;
use acs3d_engine::optimum::{pair_memory_bytes, solve_pairs_counting};
use acs3d_engine::{
    Path, Scenario, ScenarioError, ScenarioSpec, SeabedSpec, TableOrientation, VehicleLimits,
    builtin,
};
use common::{tiny_seabed, tiny_spheres, turn_limits_strategy};
use proptest::prelude::*;

/// Every move (segment, from, to) of some feasible path ([`Scenario::path_cost`]: allowed sets
/// and turn limit), by enumerating every path.
fn moves_on_paths(sc: &Scenario) -> HashSet<(usize, usize, usize)> {
    let slots = sc.slots() as u64;
    let interior = sc.segments() - 1;
    let mut path = vec![0u32; sc.planes()];
    path[0] = sc.start_slot() as u32;
    path[sc.segments()] = sc.goal_slot() as u32;
    let mut on = HashSet::new();
    for code in 0..slots.pow(interior as u32) {
        let mut c = code;
        for node in &mut path[1..=interior] {
            *node = (c % slots) as u32;
            c /= slots;
        }
        if sc.path_cost(&path).is_some() {
            for a in 0..sc.segments() {
                on.insert((a, path[a] as usize, path[a + 1] as usize));
            }
        }
    }
    on
}

/// The marks of every allowed entry of both directions agree with path membership; returns how
/// many forward entries are marked.
fn check_marks(sc: &Scenario) -> Result<usize, TestCaseError> {
    let on = moves_on_paths(sc);
    let marks = sc.marks();
    let nk = sc.grid().1;
    let mut marked = 0;
    for a in 0..sc.segments() {
        for from in 0..sc.slots() {
            let (mask, offset) = (sc.forward_mask(a, from), sc.forward_offset(a, from));
            let mut result = Ok(());
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                if mask[position] == 1 && result.is_ok() {
                    let mark = marks.forward(a, from, to, offset + position);
                    marked += usize::from(mark);
                    if mark != on.contains(&(a, from, to)) {
                        result = Err(TestCaseError::fail(format!("forward {a} {from} → {to}")));
                    }
                }
            });
            result.clone()?;
            let (mask, offset) = (sc.backward_mask(a, from), sc.backward_offset(a, from));
            for_each_in_window(sc.backward_window(a, from), nk, |position, to| {
                if mask[position] == 1 && result.is_ok() {
                    let mark = marks.backward(a, from, to, offset + position);
                    if mark != on.contains(&(a, to, from)) {
                        result = Err(TestCaseError::fail(format!("backward {a} {from} → {to}")));
                    }
                }
            });
            result?;
        }
    }
    prop_assert_eq!(marked, on.len());
    Ok(marked)
}

/// The pair programme as a push over every pair of moves, in slot order with a strict `<`: the
/// value and parent the junction scan must reproduce exactly.
fn reference_pairs(sc: &Scenario) -> Option<Path> {
    let (slots, segments, nk) = (sc.slots(), sc.segments(), sc.grid().1);
    let mut best = vec![f64::INFINITY; sc.forward_area()];
    let mut parent = vec![u32::MAX; sc.forward_area()];
    let start = sc.start_slot();
    let (offset, mask) = (sc.forward_offset(0, start), sc.forward_mask(0, start));
    for_each_in_window(sc.forward_window(0, start), nk, |position, to| {
        if mask[position] == 1 {
            best[offset + position] = sc.edge_cost(0, start, to);
        }
    });
    let entry = |a: usize, from: usize, to: usize| {
        let (w, offset) = (sc.forward_window(a, from), sc.forward_offset(a, from));
        let mut found = None;
        for_each_in_window(w, nk, |position, slot| {
            if slot == to {
                found = Some(offset + position);
            }
        });
        found
    };
    for a in 0..segments - 1 {
        for from in 0..slots {
            let (offset, mask) = (sc.forward_offset(a, from), sc.forward_mask(a, from));
            for_each_in_window(sc.forward_window(a, from), nk, |position, to| {
                let cost = best[offset + position];
                if mask[position] == 0 || !cost.is_finite() {
                    return;
                }
                let (next_offset, next_mask) =
                    (sc.forward_offset(a + 1, to), sc.forward_mask(a + 1, to));
                for_each_in_window(sc.forward_window(a + 1, to), nk, |p, next| {
                    if next_mask[p] == 1 && sc.turn_allowed(a + 1, from, to, next) {
                        let total = cost + sc.edge_cost(a + 1, to, next);
                        if total < best[next_offset + p] {
                            best[next_offset + p] = total;
                            parent[next_offset + p] = from as u32;
                        }
                    }
                });
            });
        }
    }
    let (last, goal) = (segments - 1, sc.goal_slot());
    let mut end: Option<(f64, usize)> = None;
    for from in 0..slots {
        if let Some(e) = entry(last, from, goal)
            && sc.allowed(last, from, goal)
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
        path[a] = parent[entry(a + 1, path[a + 1] as usize, path[a + 2] as usize)?];
    }
    Some(Path { slots: path, cost })
}

fn same_path(a: Option<&Path>, b: Option<&Path>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => a.slots == b.slots && a.cost.to_bits() == b.cost.to_bits(),
        _ => false,
    }
}

/// The marks, and under a turn limit the pair programme against its reference, on a scenario
/// that built; a refused build (a limit no path keeps) has nothing to check.
fn check(built: Result<Scenario, ScenarioError>) -> Result<(), TestCaseError> {
    let Ok(sc) = built else {
        return Ok(());
    };
    let marked = check_marks(&sc)?;
    prop_assert_eq!(marked > 0, sc.optimum().is_some());
    if sc.turn_limit().is_some() {
        let reference = reference_pairs(&sc);
        prop_assert!(
            same_path(sc.optimum(), reference.as_ref()),
            "{:?} vs {:?}",
            sc.optimum(),
            reference
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn marks_are_path_membership_on_tiny_seabeds(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        cell_km in prop::sample::select(vec![0.1, 0.3, 1.0, 2.5]),
        limits in turn_limits_strategy(),
    ) {
        check(tiny_seabed(heights, cell_km, limits))?;
    }

    #[test]
    fn marks_are_path_membership_on_tiny_sphere_grids(
        spheres in prop::collection::vec((-2.0..2.0f64, 0.8..3.2f64, -2.0..2.0f64, 0.2..1.2f64), 0..3),
        limits in turn_limits_strategy(),
    ) {
        check(tiny_spheres(spheres, limits))?;
    }
}

fn paper_seabed(heading: Option<f64>, pitch: Option<f64>, turn: Option<f64>) -> Scenario {
    ScenarioSpec::Seabed(SeabedSpec {
        limits: VehicleLimits {
            max_heading_deg: heading,
            max_pitch_deg: pitch,
            max_turn_deg: turn,
        },
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    })
    .build()
    .expect("builds")
}

#[test]
fn the_pair_programme_keeps_the_reference_optimum_on_the_paper_seabed() {
    for (heading, pitch, turn) in [(45.0, 10.0, 45.0), (60.0, 30.0, 50.0), (60.0, 10.0, 60.0)] {
        let sc = paper_seabed(Some(heading), Some(pitch), Some(turn));
        let reference = reference_pairs(&sc);
        assert!(reference.is_some());
        assert!(
            same_path(sc.optimum(), reference.as_ref()),
            "{heading}/{pitch}/{turn}: {:?} vs {reference:?}",
            sc.optimum()
        );
    }
}

#[test]
fn the_memory_estimate_bounds_the_build_the_marks_and_the_pair_programme() {
    let turned = paper_seabed(Some(45.0), Some(10.0), Some(45.0));
    for sc in [
        builtin("paper-seabed").unwrap().build().unwrap(),
        builtin("paper-spheres").unwrap().build().unwrap(),
        builtin("book-case").unwrap().build().unwrap(),
        turned,
    ] {
        assert_eq!(
            sc.marks_bytes(),
            None,
            "{}: marks are built lazily",
            sc.name()
        );
        let marks = sc.marks().bytes() as u64;
        assert!(marks <= sc.marks_memory_bytes(), "{}", sc.name());
        let (_, pairs) = solve_pairs_counting(&sc);
        if sc.turn_limit().is_some() {
            assert!(
                pairs > 0 && pairs <= pair_memory_bytes(&sc),
                "{}",
                sc.name()
            );
        }
        let held = sc.heap_bytes() + marks + pairs;
        assert!(
            sc.memory_estimate_bytes() >= held,
            "{}: estimate {} below {held}",
            sc.name(),
            sc.memory_estimate_bytes()
        );
    }
}
