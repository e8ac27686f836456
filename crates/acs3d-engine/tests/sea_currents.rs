//! Sea-level seabeds with currents through the public API: the time objective's optimum against
//! brute force and closed forms, refusals, and colonies under currents.

mod common;

use acs3d_engine::Objective;
use acs3d_engine::VehicleLimits;
use acs3d_engine::currents::{CurrentField, TimeCost, TimeObjective};
use acs3d_engine::sea::CellUnits;
use acs3d_engine::{Algorithm, ColonyParams, ScenarioError, run};
use acs3d_engine::{ScenarioSpec, SeaSpec};
use common::{brute_force, ridge_spec};

/// One current everywhere over the ridge grid (8 × 5 cells of 1 km, 0 … 200 m deep).
fn uniform(u: f64, v: f64, speed: f64) -> TimeObjective {
    let field = CurrentField::new(
        vec![0.0, 7000.0],
        vec![0.0, 4000.0],
        vec![0.0, 200.0],
        vec![u; 8],
        vec![v; 8],
    )
    .expect("valid field");
    TimeObjective {
        field,
        cost: TimeCost::new(speed, 4).expect("valid cost"),
        vehicle: None,
        clock: None,
    }
}

fn ridge(currents: Option<TimeObjective>) -> SeaSpec {
    SeaSpec {
        currents,
        ..ridge_spec(1000.0, 1000.0, VehicleLimits::NONE)
    }
}

fn build(spec: SeaSpec) -> Result<acs3d_engine::Scenario, ScenarioError> {
    ScenarioSpec::Sea(spec).build()
}

#[test]
fn eq_c2_still_water_times_are_the_shortest_route_over_the_speed() {
    let length = build(ridge(None)).expect("builds");
    let time = build(ridge(Some(uniform(0.0, 0.0, 2.0)))).expect("builds");
    assert_eq!(
        (time.objective(), length.objective()),
        (Objective::Time, Objective::Length)
    );
    let (l, t) = (
        length.optimum().expect("feasible").cost,
        time.optimum().expect("feasible").cost,
    );
    // Lengths are in km, times in s at 2 m/s.
    assert!((t - l * 1000.0 / 2.0).abs() <= 1e-9 * t, "{t} s vs {l} km");
}

#[test]
fn eq_c2_the_optimum_under_currents_is_the_best_of_every_path() {
    // A current across and along the line: costs differ by direction and by position.
    let sc = build(ridge(Some(uniform(0.4, -0.3, 1.0)))).expect("builds");
    let optimum = sc.optimum().expect("feasible").cost;
    let brute = brute_force(&sc, 0, sc.start_slot()).expect("a path");
    assert!(
        (optimum - brute).abs() <= 1e-9 * optimum,
        "{optimum} vs {brute}"
    );
    assert!(sc.offset_lengths().is_none());
}

#[test]
fn eq_c2_a_following_current_is_faster_than_a_head_current() {
    let with = build(ridge(Some(uniform(0.5, 0.0, 1.0)))).expect("builds");
    let against = build(ridge(Some(uniform(-0.5, 0.0, 1.0)))).expect("builds");
    let still = build(ridge(Some(uniform(0.0, 0.0, 1.0)))).expect("builds");
    let cost = |sc: &acs3d_engine::Scenario| sc.optimum().expect("feasible").cost;
    assert!(cost(&with) < cost(&still) && cost(&still) < cost(&against));
    // No path is shorter than the still-water optimum's (its time at V = 1 m/s is its
    // length), and no piece is crossed faster than V + |c| over the ground (eq. (C1)).
    let shortest_m = cost(&still);
    assert!(cost(&with) >= shortest_m / 1.5 * (1.0 - 1e-12));
}

#[test]
fn eq_c1_a_cross_current_stronger_than_the_vehicle_leaves_no_route() {
    let sc = build(ridge(Some(uniform(0.0, 3.0, 1.0)))).expect("builds");
    assert!(sc.optimum().is_none());
    // The same across-the-line current at 0.9 of the vehicle's speed leaves one.
    assert!(
        build(ridge(Some(uniform(0.0, 0.9, 1.0))))
            .expect("builds")
            .optimum()
            .is_some()
    );
}

#[test]
fn colonies_run_on_the_time_objective_and_never_beat_the_optimum() {
    let sc = build(ridge(Some(uniform(0.3, 0.2, 1.2)))).expect("builds");
    let params = ColonyParams {
        ants: 8,
        iterations: 15,
        ..ColonyParams::default()
    };
    let algorithm = Algorithm::preset("improved").expect("preset");
    let record = run(&sc, &algorithm, &params, 3).expect("runs");
    let best = record.best.as_ref().expect("a path");
    assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
    assert!(best.cost >= sc.optimum().expect("feasible").cost * (1.0 - 1e-12));
}

#[test]
fn eq_c1_the_goal_heuristic_rest_is_a_time_bound_at_the_fastest_ground_speed() {
    for (u, v, speed) in [
        (0.0, 0.0, 1.0),
        (0.5, 0.0, 1.0),
        (-0.3, 0.4, 1.2),
        (0.0, 0.9, 1.0),
    ] {
        let sc = build(ridge(Some(uniform(u, v, speed)))).expect("builds");
        let fastest = speed + f64::hypot(u, v);
        let (start, goal, last) = (sc.start_slot(), sc.goal_slot(), sc.segments());
        let rest = sc.rest_cost(0, start, last, goal);
        let km = sc.distance(0, start, last, goal);
        assert!((rest - km * 1000.0 / fastest).abs() <= 1e-12 * rest);
        // No route covers the straight line faster than V + |c|.
        assert!(
            rest <= sc.optimum().expect("feasible").cost,
            "({u}, {v}, {speed})"
        );
    }
    // Without currents the rest is the distance itself.
    let sc = build(ridge(None)).expect("builds");
    let (start, goal, last) = (sc.start_slot(), sc.goal_slot(), sc.segments());
    assert_eq!(
        sc.rest_cost(0, start, last, goal),
        sc.distance(0, start, last, goal)
    );
}

#[test]
fn colonies_with_the_goal_heuristic_run_on_the_time_objective() {
    let sc = build(ridge(Some(uniform(0.3, 0.2, 1.2)))).expect("builds");
    let params = ColonyParams {
        ants: 8,
        iterations: 15,
        heuristic: acs3d_engine::Heuristic::Goal,
        ..ColonyParams::default()
    };
    let algorithm = Algorithm::preset("improved").expect("preset");
    let record = run(&sc, &algorithm, &params, 5).expect("runs");
    let best = record.best.as_ref().expect("a path");
    assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
    assert!(best.cost >= sc.optimum().expect("feasible").cost * (1.0 - 1e-12));
}

#[test]
fn currents_bad_input_names_what_is_wrong() {
    let geographic = SeaSpec {
        cell_units: CellUnits::Degrees,
        currents: Some(uniform(0.0, 0.0, 1.0)),
        ..ridge_spec(0.01, 0.01, VehicleLimits::NONE)
    };
    let shallow = {
        let mut t = uniform(0.0, 0.0, 1.0);
        t.field = CurrentField::new(
            vec![0.0, 7000.0],
            vec![0.0, 4000.0],
            vec![0.0, 50.0],
            vec![0.0; 8],
            vec![0.0; 8],
        )
        .expect("valid");
        ridge(Some(t))
    };
    let dry_start = {
        let mut t = uniform(0.0, 0.0, 1.0);
        let mut u = vec![0.0; 8];
        u[0] = f64::NAN; // the south-west corner at the surface
        u[4] = f64::NAN; // and at 200 m
        t.field = CurrentField::new(
            vec![0.0, 1000.0],
            vec![0.0, 4000.0],
            vec![0.0, 200.0],
            u,
            vec![0.0; 8],
        )
        .expect("valid");
        ridge(Some(t))
    };
    for (spec, needle) in [
        (geographic, "cell_units = \"metres\""),
        (shallow, "outside the current field's depths 0 … 50 m"),
        (
            dry_start,
            "the start (east 500, north 2000, depth 60 m) has no current",
        ),
    ] {
        let err = build(spec).map(|_| ()).expect_err(needle).to_string();
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

/// The length twin drops the field (same lattice, objective length); the currents layer gives the
/// current along and across the travel axis at every node; the memory estimate counts the field.
#[test]
fn the_length_twin_the_currents_layer_and_the_field_in_the_memory_estimate() {
    let spec = ScenarioSpec::Sea(ridge(Some(uniform(0.3, 0.0, 1.0))));
    let timed = spec.build().unwrap();
    let twin = spec
        .length_twin()
        .expect("a time scenario has a length twin");
    assert!(twin.length_twin().is_none());
    let twin = twin.build().unwrap();
    assert_eq!(twin.objective(), Objective::Length);
    assert_eq!(
        (twin.planes(), twin.slots()),
        (timed.planes(), timed.slots())
    );
    let field = match &spec {
        ScenarioSpec::Sea(s) => s.currents.as_ref().unwrap().field.memory_bytes(),
        _ => unreachable!(),
    };
    assert!(timed.memory_estimate_bytes() >= twin.memory_estimate_bytes() + field);
    let layer = timed.layers().into_iter().find_map(|l| match l {
        acs3d_engine::Layer::Currents { along, across, .. } => Some((along, across)),
        _ => None,
    });
    let (along, across) = layer.expect("a currents layer");
    assert!(!along.is_empty() && along.len() == across.len());
    // A rotation into the travel and lateral axes: the speed is kept, and the ridge's line runs
    // nearly along x, so a current along x is mostly along the travel axis.
    for (a, c) in along.iter().zip(&across) {
        assert!((a.hypot(*c) - 0.3).abs() < 1e-12, "{a} {c}");
        assert!(a.abs() > 0.29, "{a} {c}");
    }
    assert!(
        twin.layers()
            .iter()
            .all(|l| !matches!(l, acs3d_engine::Layer::Currents { .. }))
    );
}
