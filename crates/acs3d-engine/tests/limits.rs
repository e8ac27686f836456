//! Vehicle limits (max_heading_deg, max_pitch_deg): exact optimum against brute force with an
//! independent feasibility check, colony paths within the limits, and near-90° limits = unlimited.

mod common;

use acs3d_engine::{
    Algorithm, ColonyParams, EnvError, Scenario, ScenarioError, ScenarioSpec, SeabedSpec,
    SphereSpec, TableOrientation, VehicleLimits, builtin, run,
};
use common::{paper_cell_km, tiny_seabed, tiny_spheres};
use proptest::prelude::*;

/// The rule of issue 9 from the node positions alone: |dy| ≤ dx·tan h, |dz| ≤ √(dx² + dy²)·tan p.
fn within_limits(sc: &Scenario, limits: &VehicleLimits, a: usize, from: usize, to: usize) -> bool {
    let p = sc.model_position(a, from);
    let q = sc.model_position(a + 1, to);
    let (dx, dy, dz) = (q[0] - p[0], q[1] - p[1], q[2] - p[2]);
    let tol = 1.0 + 1e-9;
    let heading_ok = limits
        .max_heading_deg
        .is_none_or(|h| dy.abs() <= dx.abs() * h.to_radians().tan() * tol);
    let pitch_ok = limits
        .max_pitch_deg
        .is_none_or(|v| dz.abs() <= (dx * dx + dy * dy).sqrt() * v.to_radians().tan() * tol);
    heading_ok && pitch_ok
}

/// Feasibility from first principles: free nodes, the environment's per-segment test and the
/// limit rule, never the built windows.
fn feasible(sc: &Scenario, limits: &VehicleLimits, path: &[u32]) -> bool {
    let env = sc.environment();
    (1..sc.segments()).all(|plane| sc.is_active(plane, path[plane] as usize))
        && (0..sc.segments()).all(|a| {
            let (from, to) = (path[a] as usize, path[a + 1] as usize);
            within_limits(sc, limits, a, from, to)
                && env.segment_allowed(a, sc.grid_index(from), sc.grid_index(to))
        })
}

fn brute_force(sc: &Scenario, limits: &VehicleLimits) -> Option<f64> {
    let slots = sc.slots() as u64;
    let interior = sc.segments() - 1;
    let mut path = vec![0u32; sc.planes()];
    path[0] = sc.start_slot() as u32;
    path[sc.segments()] = sc.goal_slot() as u32;
    let mut best: Option<f64> = None;
    for code in 0..slots.pow(interior as u32) {
        let mut c = code;
        for node in &mut path[1..=interior] {
            *node = (c % slots) as u32;
            c /= slots;
        }
        if feasible(sc, limits, &path) {
            let cost: f64 = (0..sc.segments())
                .map(|a| sc.edge_cost(a, path[a] as usize, path[a + 1] as usize))
                .sum();
            if best.is_none_or(|b| cost < b) {
                best = Some(cost);
            }
        }
    }
    best
}

fn limits_strategy() -> impl Strategy<Value = VehicleLimits> {
    (
        prop::option::of(5.0..90.0f64),
        prop::option::of(5.0..90.0f64),
    )
        .prop_map(|(h, p)| VehicleLimits {
            max_heading_deg: h,
            max_pitch_deg: p,
            max_turn_deg: None,
        })
}

fn check_exact(sc: &Scenario, limits: &VehicleLimits) -> Result<(), TestCaseError> {
    let brute = brute_force(sc, limits);
    let dp = sc.optimum().map(|p| p.cost);
    match (brute, dp) {
        (None, None) => {}
        (Some(b), Some(d)) => {
            prop_assert!(
                (b - d).abs() <= 1e-12 * b.max(1.0),
                "brute {} vs dp {}",
                b,
                d
            );
            prop_assert!(feasible(sc, limits, &sc.optimum().unwrap().slots));
        }
        other => prop_assert!(false, "feasibility disagrees: {:?}", other),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

    #[test]
    fn optimum_equals_brute_force_under_limits_on_tiny_seabeds(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        limits in limits_strategy(),
    ) {
        match tiny_seabed(heights, paper_cell_km(), limits) {
            Ok(sc) => check_exact(&sc, &limits)?,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => {}
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn optimum_equals_brute_force_under_limits_on_tiny_sphere_grids(
        spheres in prop::collection::vec((-2.0..2.0f64, 0.8..3.2f64, -2.0..2.0f64, 0.2..1.2f64), 0..3),
        limits in limits_strategy(),
    ) {
        match tiny_spheres(spheres, limits) {
            Ok(sc) => check_exact(&sc, &limits)?,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => {}
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn every_colony_path_keeps_the_limits(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        limits in limits_strategy(),
        variant in prop::sample::select(vec!["basic", "improved", "improved-literal"]),
        seed in any::<u64>(),
    ) {
        let sc = match tiny_seabed(heights, paper_cell_km(), limits) {
            Ok(sc) => sc,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        if sc.optimum().is_none() {
            return Ok(());
        }
        let params = ColonyParams { ants: 6, iterations: 10, critical_t: 4, ..ColonyParams::default() };
        let record = run(&sc, &Algorithm::preset(variant).unwrap(), &params, seed).unwrap();
        if let Some(best) = &record.best {
            prop_assert!(feasible(&sc, &limits, &best.slots), "{:?}", best.slots);
        }
    }
}

#[test]
fn limits_of_89_999_degrees_give_the_dense_optimum_on_the_paper_scenarios() {
    let near = VehicleLimits {
        max_heading_deg: Some(89.999),
        max_pitch_deg: Some(89.999),
        max_turn_deg: None,
    };
    for name in ["paper-seabed", "paper-spheres", "book-case"] {
        let spec = builtin(name).unwrap();
        let dense = spec.build().unwrap();
        let limited = match spec {
            ScenarioSpec::Seabed(s) => ScenarioSpec::Seabed(SeabedSpec { limits: near, ..s }),
            ScenarioSpec::Spheres(s) => ScenarioSpec::Spheres(SphereSpec { limits: near, ..s }),
            ScenarioSpec::Sea(s) => ScenarioSpec::Sea(acs3d_engine::SeaSpec { limits: near, ..s }),
        }
        .build()
        .unwrap();
        assert_eq!(dense.optimum(), limited.optimum(), "{name}");
        for a in 0..dense.segments() {
            for from in 0..dense.slots() {
                assert_eq!(
                    dense.forward_window(a, from),
                    limited.forward_window(a, from),
                    "{name}: plane {a} slot {from}"
                );
            }
        }
    }
}

#[test]
fn an_unreachable_goal_names_the_limit_and_by_how_much() {
    let spec = SeabedSpec {
        limits: VehicleLimits {
            max_heading_deg: Some(10.0),
            max_pitch_deg: None,
            max_turn_deg: None,
        },
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    };
    let err = ScenarioSpec::Seabed(spec).build().unwrap_err().to_string();
    assert!(
        err.contains("max_heading_deg")
            && err.contains("6.0 km sideways of the start over 20 planes")
            && err.contains("max_heading 10° allows 3.5 km"),
        "{err}"
    );
}

#[test]
fn limits_shrink_the_windows_and_keep_a_feasible_optimum() {
    let spec = SeabedSpec {
        limits: VehicleLimits {
            max_heading_deg: Some(45.0),
            max_pitch_deg: Some(30.0),
            max_turn_deg: None,
        },
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    };
    let limited = ScenarioSpec::Seabed(spec.clone()).build().unwrap();
    let dense = builtin("paper-seabed").unwrap().build().unwrap();
    assert!(limited.forward_area() * 4 < dense.forward_area());
    let optimum = limited.optimum().expect("reachable within 45° and 30°");
    assert!(optimum.cost >= dense.optimum().unwrap().cost - 1e-12);
    assert!(feasible(&limited, &spec.limits, &optimum.slots));
}
