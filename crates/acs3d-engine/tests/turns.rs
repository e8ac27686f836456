//! Turn limits (max_turn_deg) and dead-end pruning: the pair optimum against brute force with an
//! independent turn check, colony paths within every limit, pruned ants that never die, and a
//! limit of 180° that changes nothing.

mod common;

use acs3d_engine::{
    Algorithm, ColonyParams, DeadEnds, EnvError, Scenario, ScenarioError, ScenarioSpec, SeabedSpec,
    SphereSpec, VehicleLimits, builtin, run,
};
use common::{tiny_seabed, tiny_spheres, turn_limits_strategy};
use nalgebra::Vector3;
use proptest::prelude::*;

/// The angle between the segments into and out of every interior node, from the node positions
/// alone (acos of the normalised dot product), in degrees.
fn turns(sc: &Scenario, path: &[u32]) -> Vec<f64> {
    (1..sc.segments())
        .map(|plane| {
            let [p, m, n] =
                [plane - 1, plane, plane + 1].map(|q| sc.model_position(q, path[q] as usize));
            let u = Vector3::new(m[0] - p[0], m[1] - p[1], m[2] - p[2]);
            let v = Vector3::new(n[0] - m[0], n[1] - m[1], n[2] - m[2]);
            (u.dot(&v) / (u.norm() * v.norm()))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        })
        .collect()
}

/// Heading and pitch of every segment from the positions, and every turn within the limit
/// (1e-6° of slack for the cosine tolerance).
fn keeps_limits(sc: &Scenario, limits: &VehicleLimits, path: &[u32]) -> bool {
    let segments_ok = (0..sc.segments()).all(|a| {
        let p = sc.model_position(a, path[a] as usize);
        let q = sc.model_position(a + 1, path[a + 1] as usize);
        let (dx, dy, dz) = (q[0] - p[0], q[1] - p[1], q[2] - p[2]);
        let tol = 1.0 + 1e-9;
        limits
            .max_heading_deg
            .is_none_or(|h| dy.abs() <= dx.abs() * h.to_radians().tan() * tol)
            && limits
                .max_pitch_deg
                .is_none_or(|v| dz.abs() <= (dx * dx + dy * dy).sqrt() * v.to_radians().tan() * tol)
            && sc.environment().segment_allowed(
                a,
                sc.grid_index(path[a] as usize),
                sc.grid_index(path[a + 1] as usize),
            )
    });
    let nodes_ok = (1..sc.segments()).all(|plane| sc.is_active(plane, path[plane] as usize));
    let turns_ok = limits
        .max_turn_deg
        .is_none_or(|t| turns(sc, path).iter().all(|&angle| angle <= t + 1e-6));
    segments_ok && nodes_ok && turns_ok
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
        if keeps_limits(sc, limits, &path) {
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

/// The pair optimum equals brute force; a turn limit no path keeps is refused by the build, and
/// only when heading and pitch alone leave a path.
fn check_exact(
    built: Result<Scenario, ScenarioError>,
    limits: &VehicleLimits,
    without_turn: impl Fn() -> Result<Scenario, ScenarioError>,
) -> Result<(), TestCaseError> {
    let sc = match built {
        Ok(sc) => sc,
        Err(ScenarioError::Env(EnvError::InvalidScenario { field, .. }))
            if field == "max_turn_deg" =>
        {
            let free = without_turn().expect("builds without the turn limit");
            prop_assert!(free.optimum().is_some());
            prop_assert!(
                brute_force(&free, limits).is_none(),
                "a path keeps the turn limit"
            );
            return Ok(());
        }
        Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => return Ok(()),
        Err(e) => panic!("{e}"),
    };
    let brute = brute_force(&sc, limits);
    match (brute, sc.optimum()) {
        (None, None) => {}
        (Some(b), Some(d)) => {
            prop_assert!(
                (b - d.cost).abs() <= 1e-12 * b.max(1.0),
                "brute {} vs dp {}",
                b,
                d.cost
            );
            prop_assert!(keeps_limits(&sc, limits, &d.slots));
            prop_assert_eq!(sc.path_cost(&d.slots), Some(d.cost));
        }
        other => prop_assert!(false, "feasibility disagrees: {:?}", other),
    }
    Ok(())
}

fn no_turn(limits: VehicleLimits) -> VehicleLimits {
    VehicleLimits {
        max_turn_deg: None,
        ..limits
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

    #[test]
    fn pair_optimum_equals_brute_force_on_tiny_seabeds(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        cell_km in prop::sample::select(vec![0.1, 0.3, 1.0, 2.5]),
        limits in turn_limits_strategy(),
    ) {
        let free = || tiny_seabed(heights.clone(), cell_km, no_turn(limits));
        check_exact(tiny_seabed(heights.clone(), cell_km, limits), &limits, free)?;
    }

    #[test]
    fn pair_optimum_equals_brute_force_on_tiny_sphere_grids(
        spheres in prop::collection::vec((-2.0..2.0f64, 0.8..3.2f64, -2.0..2.0f64, 0.2..1.2f64), 0..3),
        limits in turn_limits_strategy(),
    ) {
        let free = || tiny_spheres(spheres.clone(), no_turn(limits));
        check_exact(tiny_spheres(spheres.clone(), limits), &limits, free)?;
    }

    #[test]
    fn every_colony_path_keeps_every_limit_and_pruned_ants_never_die(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        cell_km in prop::sample::select(vec![0.1, 0.3, 1.0]),
        limits in turn_limits_strategy(),
        variant in prop::sample::select(vec!["basic", "improved", "improved-literal", "as", "mmas"]),
        prune in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let Ok(sc) = tiny_seabed(heights, cell_km, limits) else {
            return Ok(());
        };
        if sc.optimum().is_none() {
            return Ok(());
        }
        let dead_ends = if prune { DeadEnds::Prune } else { DeadEnds::Die };
        let params = ColonyParams { ants: 6, iterations: 10, critical_t: 4, dead_ends, ..ColonyParams::default() };
        let record = run(&sc, &Algorithm::preset(variant).unwrap(), &params, seed).unwrap();
        if let Some(best) = &record.best {
            prop_assert!(keeps_limits(&sc, &limits, &best.slots), "{:?}", best.slots);
            prop_assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
        }
        if prune {
            prop_assert_eq!(record.dead_ants, 0);
            prop_assert!(record.best.is_some());
        }
    }
}

fn with_limits(spec: ScenarioSpec, limits: VehicleLimits) -> ScenarioSpec {
    match spec {
        ScenarioSpec::Seabed(s) => ScenarioSpec::Seabed(SeabedSpec { limits, ..s }),
        ScenarioSpec::Spheres(s) => ScenarioSpec::Spheres(SphereSpec { limits, ..s }),
        ScenarioSpec::Sea(s) => ScenarioSpec::Sea(acs3d_engine::SeaSpec { limits, ..s }),
    }
}

#[test]
fn a_turn_limit_of_180_degrees_gives_the_optimum_without_one() {
    let limits = VehicleLimits {
        max_heading_deg: Some(45.0),
        max_pitch_deg: Some(10.0),
        max_turn_deg: None,
    };
    let spec = with_limits(builtin("paper-seabed").unwrap(), limits);
    let free = spec.build().unwrap();
    let turn = VehicleLimits {
        max_turn_deg: Some(180.0),
        ..limits
    };
    let limited = with_limits(spec, turn).build().unwrap();
    // 180° allows every turn: it is normalised to no limit (the node programme, no turn filter).
    assert!(limited.turn_limit().is_none());
    assert_eq!(free.optimum(), limited.optimum());
    assert!(free.optimum().is_some());
}

#[test]
fn a_binding_turn_limit_lengthens_the_optimum_and_keeps_every_turn() {
    let limits = VehicleLimits {
        max_heading_deg: Some(45.0),
        max_pitch_deg: Some(10.0),
        max_turn_deg: Some(45.0),
    };
    let sc = with_limits(builtin("paper-seabed").unwrap(), limits)
        .build()
        .unwrap();
    let free = with_limits(builtin("paper-seabed").unwrap(), no_turn(limits))
        .build()
        .unwrap();
    let (o, f) = (sc.optimum().unwrap(), free.optimum().unwrap());
    assert!(o.cost > f.cost, "{} vs {}", o.cost, f.cost);
    assert!(turns(&free, &f.slots).iter().any(|&t| t > 45.0));
    assert!(turns(&sc, &o.slots).iter().all(|&t| t <= 45.0 + 1e-6));
    assert_eq!(sc.path_cost(&o.slots), Some(o.cost));
    assert_eq!(
        sc.path_cost(&f.slots),
        None,
        "the free optimum breaks the turn limit"
    );
}

#[test]
fn a_turn_limit_no_path_keeps_is_refused_naming_what_heading_and_pitch_allow() {
    let limits = VehicleLimits {
        max_heading_deg: Some(45.0),
        max_pitch_deg: Some(10.0),
        max_turn_deg: Some(10.0),
    };
    let err = with_limits(builtin("paper-seabed").unwrap(), limits)
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("max_turn_deg")
            && err.contains("within 10°")
            && err.contains("heading and pitch limits alone allow one (23.355925 km)"),
        "{err}"
    );
    assert!(!err.contains('\n'));
}

#[test]
fn turning_sums_the_angles_at_interior_nodes_and_counts_those_over_1_degree() {
    let sc = builtin("paper-seabed").unwrap().build().unwrap();
    let path = &sc.optimum().unwrap().slots;
    let angles = turns(&sc, path);
    let t = sc.turning(path);
    assert!((t.total_deg - angles.iter().sum::<f64>()).abs() < 1e-9);
    assert_eq!(t.max_deg, angles.iter().cloned().fold(0.0, f64::max));
    assert_eq!(
        t.turns_over_1deg,
        angles.iter().filter(|&&a| a > 1.0).count()
    );
    assert!(t.turns_over_1deg > 0);
    // A path straight along the planes at one level does not turn.
    let (ni, nk) = sc.grid();
    let straight = vec![(ni / 2 * nk + nk - 1) as u32; sc.planes()];
    assert_eq!(sc.turning(&straight), acs3d_engine::Turning::default());
}
