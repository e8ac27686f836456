//! The energy objective through the public API: the optimum against closed forms (still water,
//! one speed) and enumeration, the battery refused or respected, and colonies that prune with the
//! least energy to the goal.

mod common;

use acs3d_engine::currents::{
    CurrentField, PowerModel, SpeedCost, TimeCost, TimeObjective, Vehicle,
};
use acs3d_engine::{
    Algorithm, ColonyParams, DeadEnds, Objective, Scenario, ScenarioSpec, SeaSpec, VehicleLimits,
    path_measures, run,
};
use common::{brute_force, ridge_spec};
use proptest::prelude::*;

const SPEEDS: [f64; 5] = [0.5, 0.75, 1.0, 1.25, 1.5];
const HOTEL_W: f64 = 40.0;
const DRAG_W: f64 = 20.0;

/// A current over the ridge grid (8 × 5 cells of 1 km, 0 … 200 m deep) that turns and grows from
/// west to east and from the surface down: segments differ by place and direction.
fn field(scale: f64) -> CurrentField {
    let (x, y, depth) = (
        vec![0.0, 4000.0, 8000.0],
        vec![0.0, 5000.0],
        vec![0.0, 200.0],
    );
    let mut u = Vec::new();
    let mut v = Vec::new();
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..3 {
                let s = scale * (1.0 - 0.4 * k as f64);
                u.push(s * [0.4, -0.5, 0.2][i] * (1.0 + 0.3 * j as f64));
                v.push(s * [-0.2, 0.3, 0.35][i]);
            }
        }
    }
    CurrentField::new(x, y, depth, u, v).expect("valid field")
}

fn vehicle(speeds: &[f64], objective: SpeedCost, battery: Option<f64>) -> Vehicle {
    let power = PowerModel::new(HOTEL_W, DRAG_W).expect("valid power");
    Vehicle::new(speeds, 4, Some(power), objective, battery).expect("valid vehicle")
}

fn spec(field: CurrentField, vehicle: Option<Vehicle>, limits: VehicleLimits) -> ScenarioSpec {
    let speed = vehicle.as_ref().map_or(1.0, Vehicle::max_speed_mps);
    ScenarioSpec::Sea(SeaSpec {
        currents: Some(TimeObjective {
            field,
            cost: TimeCost::new(speed, 4).expect("valid cost"),
            vehicle,
            clock: None,
        }),
        ..ridge_spec(1000.0, 1000.0, limits)
    })
}

fn energy(scale: f64, battery: Option<f64>, limits: VehicleLimits) -> Scenario {
    spec(
        field(scale),
        Some(vehicle(&SPEEDS, SpeedCost::Energy, battery)),
        limits,
    )
    .build()
    .expect("builds")
}

fn optimum(sc: &Scenario) -> f64 {
    sc.optimum().expect("feasible").cost
}

#[test]
fn eq_e3_still_water_energy_optimum_is_the_shortest_route_at_the_best_listed_speed() {
    let sc = energy(0.0, None, VehicleLimits::NONE);
    assert_eq!((sc.objective(), sc.unit()), (Objective::Energy, "Wh"));
    let length = ScenarioSpec::Sea(ridge_spec(1000.0, 1000.0, VehicleLimits::NONE))
        .build()
        .expect("builds");
    let km = optimum(&length);
    // In still water a metre at V costs P(V)/V joules: the listed speed nearest
    // V* = (hotel/(2·drag))^(1/3) = 1 m/s is best on every segment.
    let power = PowerModel::new(HOTEL_W, DRAG_W).expect("valid");
    let per_metre = |v: f64| power.power_w(v) / v;
    let best = SPEEDS
        .iter()
        .copied()
        .min_by(|a, b| per_metre(*a).total_cmp(&per_metre(*b)))
        .expect("speeds");
    assert_eq!(best, power.still_water_optimum_mps());
    let analytic = km * 1000.0 * per_metre(best) / 3600.0;
    assert!(
        (optimum(&sc) - analytic).abs() <= 1e-9 * analytic,
        "{} vs {analytic}",
        optimum(&sc)
    );
    let m = path_measures(&sc, &sc.optimum().expect("feasible").slots);
    assert!(m.speeds_mps.iter().all(|&v| v == best));
    assert!((m.length - km).abs() <= 1e-12 * km);
}

#[test]
fn eq_e2_single_speed_energy_optimum_is_power_times_the_time_optimum() {
    for v in [0.75, 1.25] {
        let time = spec(
            field(1.0),
            Some(vehicle(&[v], SpeedCost::Time, None)),
            VehicleLimits::NONE,
        )
        .build()
        .expect("builds");
        let energy = spec(
            field(1.0),
            Some(vehicle(&[v], SpeedCost::Energy, None)),
            VehicleLimits::NONE,
        )
        .build()
        .expect("builds");
        let power = PowerModel::new(HOTEL_W, DRAG_W).expect("valid").power_w(v);
        let expected = power * optimum(&time) / 3600.0;
        assert!(
            (optimum(&energy) - expected).abs() <= 1e-9 * expected,
            "{v}: {} vs {expected}",
            optimum(&energy)
        );
        // The same route, whose measures carry both figures.
        let route = &energy.optimum().expect("feasible").slots;
        assert_eq!(route, &time.optimum().expect("feasible").slots);
        let m = path_measures(&time, route);
        assert!((m.travel_s.expect("time") - optimum(&time)).abs() <= 1e-9 * optimum(&time));
        assert!((m.energy_wh.expect("energy") - expected).abs() <= 1e-9 * expected);
    }
}

#[test]
fn eq_e4_the_energy_optimum_is_the_best_of_every_path_and_its_measures_add_up() {
    for scale in [0.5, 1.0, 1.8] {
        let sc = energy(scale, None, VehicleLimits::NONE);
        let brute = brute_force(&sc, 0, sc.start_slot()).expect("a path");
        let best = optimum(&sc);
        assert!(
            (best - brute).abs() <= 1e-9 * best,
            "{scale}: {best} vs {brute}"
        );
        let path = &sc.optimum().expect("feasible").slots;
        let m = path_measures(&sc, path);
        assert_eq!(m.speeds_mps.len(), sc.segments());
        assert!((m.energy_wh.expect("energy") - best).abs() <= 1e-9 * best);
        // Energy is Σ P(V_a)·T_a over the segments at their speeds.
        assert!(m.travel_s.expect("time") > 0.0);
        assert!(m.speeds_mps.iter().all(|v| SPEEDS.contains(v)));
    }
    // A strong current makes the choice vary along the route.
    let sc = energy(1.8, None, VehicleLimits::NONE);
    let m = path_measures(&sc, &sc.optimum().expect("feasible").slots);
    assert!(
        m.speeds_mps.iter().any(|&v| v != m.speeds_mps[0]),
        "{:?}",
        m.speeds_mps
    );
}

/// The best turn-limited path by enumeration (a reference for the pair programme).
fn brute_force_turns(sc: &Scenario, trail: &mut Vec<usize>) -> Option<f64> {
    let plane = trail.len() - 1;
    let here = trail[plane];
    if plane == sc.segments() {
        return (here == sc.goal_slot()).then_some(0.0);
    }
    let mut best: Option<f64> = None;
    for to in 0..sc.slots() {
        if !sc.allowed(plane, here, to)
            || (plane > 0 && !sc.turn_allowed(plane, trail[plane - 1], here, to))
        {
            continue;
        }
        trail.push(to);
        if let Some(rest) = brute_force_turns(sc, trail) {
            let total = sc.edge_cost(plane, here, to) + rest;
            best = Some(best.map_or(total, |b: f64| b.min(total)));
        }
        trail.pop();
    }
    best
}

fn turn_limit(deg: f64) -> VehicleLimits {
    VehicleLimits {
        max_turn_deg: Some(deg),
        ..VehicleLimits::NONE
    }
}

#[test]
fn eq_e4_with_a_turn_limit_the_pair_programme_finds_the_least_energy() {
    for deg in [25.0, 60.0] {
        let sc = energy(1.0, None, turn_limit(deg));
        let brute = brute_force_turns(&sc, &mut vec![sc.start_slot()]).expect("a path");
        let best = optimum(&sc);
        assert!(
            (best - brute).abs() <= 1e-9 * best,
            "{deg}°: {best} vs {brute}"
        );
    }
}

#[test]
fn a_battery_below_the_least_energy_is_refused_naming_both_figures() {
    let least = optimum(&energy(1.0, None, VehicleLimits::NONE));
    let battery = (least * 0.9).floor();
    let err = spec(
        field(1.0),
        Some(vehicle(&SPEEDS, SpeedCost::Energy, Some(battery))),
        VehicleLimits::NONE,
    )
    .build()
    .map(|_| ())
    .expect_err("refused")
    .to_string();
    assert!(err.contains("battery_wh"), "{err}");
    assert!(err.contains(&format!("{least:.3} Wh")), "{err}");
    assert!(err.contains(&format!("{battery} Wh")), "{err}");
    // At the least energy itself it builds, and the optimum is within the battery.
    let sc = energy(1.0, Some(least), VehicleLimits::NONE);
    assert_eq!(optimum(&sc), least);
}

#[test]
fn a_path_above_the_battery_is_infeasible() {
    let free = energy(1.0, None, VehicleLimits::NONE);
    let least = optimum(&free);
    let sc = energy(1.0, Some(least * 1.001), VehicleLimits::NONE);
    let best = sc.optimum().expect("feasible").slots.clone();
    assert_eq!(sc.path_cost(&best), Some(least));
    // Some allowed path costs more than 0.1 % over the least: it is refused.
    let params = ColonyParams {
        ants: 10,
        iterations: 3,
        ..ColonyParams::default()
    };
    let record = run(&free, &Algorithm::preset("as").expect("preset"), &params, 1).expect("runs");
    let dearer = record.best.as_ref().expect("a path");
    assert!(dearer.cost > least * 1.001, "{} vs {least}", dearer.cost);
    assert_eq!(sc.path_cost(&dearer.slots), None);
    assert_eq!(free.path_cost(&dearer.slots), Some(dearer.cost));
}

#[test]
fn the_least_energies_to_the_goal_and_from_the_start_meet_at_the_optimum() {
    use acs3d_engine::battery::BoundsForm;
    for limits in [VehicleLimits::NONE, turn_limit(40.0)] {
        let least = optimum(&energy(1.0, None, limits));
        let sc = energy(1.0, Some(least * 1.2), limits);
        let bounds = sc.battery_bounds().expect("bounds");
        let (start, goal, last) = (sc.start_slot(), sc.goal_slot(), sc.segments());
        let (to_goal, from_start) = match &bounds.form {
            BoundsForm::Nodes {
                from_start,
                to_goal,
                slots,
            } => (to_goal[start], from_start[last * slots + goal]),
            BoundsForm::Moves {
                to_goal,
                from_start,
            } => {
                let window = sc.forward_window(0, start);
                let offset = sc.forward_offset(0, start);
                let first = (0..window.area())
                    .map(|p| to_goal[offset + p])
                    .fold(f64::INFINITY, f64::min);
                let (bw, bo) = (
                    sc.backward_window(last - 1, goal),
                    sc.backward_offset(last - 1, goal),
                );
                let end = (0..bw.area())
                    .map(|p| from_start[bo + p])
                    .fold(f64::INFINITY, f64::min);
                (first, end)
            }
        };
        for bound in [to_goal, from_start] {
            assert!(
                (bound - least).abs() <= 1e-9 * least,
                "{limits:?}: {bound} vs {least}"
            );
        }
    }
}

const COLONIES: [&str; 4] = ["improved", "basic", "as", "mmas"];

fn colony_run(
    sc: &Scenario,
    name: &str,
    dead_ends: DeadEnds,
    seed: u64,
) -> acs3d_engine::RunRecord {
    let params = ColonyParams {
        ants: 10,
        iterations: 12,
        dead_ends,
        ..ColonyParams::default()
    };
    run(sc, &Algorithm::preset(name).expect("preset"), &params, seed).expect("runs")
}

#[test]
fn with_prune_no_ant_dies_of_an_empty_battery_and_without_it_some_do() {
    for limits in [VehicleLimits::NONE, turn_limit(40.0)] {
        let least = optimum(&energy(1.0, None, limits));
        let sc = energy(1.0, Some(least * 1.02), limits);
        let mut died = 0;
        for name in COLONIES {
            let pruned = colony_run(&sc, name, DeadEnds::Prune, 2);
            assert_eq!(pruned.dead_ants, 0, "{name} {limits:?}");
            let best = pruned.best.as_ref().expect("a path");
            assert_eq!(sc.path_cost(&best.slots), Some(best.cost), "{name}");
            died += colony_run(&sc, name, DeadEnds::Die, 2).dead_ants;
        }
        // The battery binds: ants left to themselves run out of it.
        assert!(died > 0, "{limits:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Every path a colony reports respects the battery, pruned or not, with or without a turn
    /// limit; pruned, no ant dies.
    #[test]
    fn every_colony_path_respects_the_battery(
        slack in 0.0f64..0.25,
        scale in 0.3f64..1.6,
        colony in 0usize..4,
        prune: bool,
        turn in prop::option::of(25.0f64..90.0),
        seed in 0u64..1000,
    ) {
        let limits = turn.map_or(VehicleLimits::NONE, turn_limit);
        let least = optimum(&energy(scale, None, limits));
        let battery = least * (1.0 + slack);
        let sc = energy(scale, Some(battery), limits);
        let dead_ends = if prune { DeadEnds::Prune } else { DeadEnds::Die };
        let record = colony_run(&sc, COLONIES[colony], dead_ends, seed);
        if prune {
            prop_assert_eq!(record.dead_ants, 0);
        }
        if let Some(best) = &record.best {
            prop_assert!(acs3d_engine::battery::within_battery(best.cost, battery));
            prop_assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
            prop_assert!(best.cost >= least * (1.0 - 1e-12));
        }
    }
}
