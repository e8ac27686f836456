//! Waypoint thinning through the public API: a tolerance of 0 keeps every node and cost, and
//! on the real Salish Sea example every thinned path (of the optimum and of colony runs, under
//! random tolerances) keeps its ends, drops only nodes within the tolerance of their leg, and
//! keeps every leg inside the vehicle limits, the turn limit and the clearance, each checked
//! here by its own computation; legs under a uniform current cost the closed-form time.

mod common;

use acs3d_engine::currents::{CurrentField, TimeCost, TimeObjective};
use acs3d_engine::sea::SeaGrid;
use acs3d_engine::{Algorithm, ColonyParams, Scenario, ScenarioSpec, SeaSpec, ThinError};
use acs3d_engine::{VehicleLimits, run, thin};
use common::ridge_spec;
use proptest::prelude::*;
use std::sync::OnceLock;

const MAX_TURN_DEG: f64 = 50.0;

fn salish_spec() -> SeaSpec {
    let mut spec = SeaSpec::salish_sea();
    spec.limits.max_turn_deg = Some(MAX_TURN_DEG);
    spec
}

fn salish() -> &'static (Scenario, SeaGrid) {
    static BUILT: OnceLock<(Scenario, SeaGrid)> = OnceLock::new();
    BUILT.get_or_init(|| {
        let spec = salish_spec();
        let grid = SeaGrid::new(&spec.grid, spec.cell_units).expect("grid");
        let scenario = ScenarioSpec::Sea(spec).build().expect("builds");
        (scenario, grid)
    })
}

fn sub(b: [f64; 3], a: [f64; 3]) -> [f64; 3] {
    [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|c| c * c).sum::<f64>().sqrt()
}

fn angle_deg(u: [f64; 3], v: [f64; 3]) -> f64 {
    let dot: f64 = (0..3).map(|c| u[c] * v[c]).sum();
    (dot / (norm(u) * norm(v)))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// Checks a thinned path of `slots` by computations of its own; returns the kept count.
fn check_thinned(sc: &Scenario, grid: &SeaGrid, slots: &[u32], tolerance_m: f64) -> usize {
    let thinned = thin(sc, slots, tolerance_m).expect("thins");
    let kept = &thinned.planes;
    assert_eq!(kept.first(), Some(&0));
    assert_eq!(kept.last(), Some(&(slots.len() - 1)));
    assert!(kept.windows(2).all(|w| w[0] < w[1]), "{kept:?}");
    assert_eq!(thinned.leg_costs.len(), kept.len() - 1);
    let model = |p: usize| sc.model_position(p, slots[p] as usize);
    let limits = salish_spec().limits;
    let (heading, pitch) = (
        limits.max_heading_deg.unwrap(),
        limits.max_pitch_deg.unwrap(),
    );
    let slack = 1e-7;
    for (leg, w) in kept.windows(2).enumerate() {
        let (a, b) = (model(w[0]), model(w[1]));
        let d = sub(b, a);
        // Model coordinates are km: (along the line, sideways, elevation).
        assert!(d[0] > 0.0);
        assert!(
            d[1].abs().atan2(d[0]).to_degrees() <= heading + slack,
            "heading {d:?}"
        );
        let horizontal = d[0].hypot(d[1]);
        assert!(
            d[2].abs().atan2(horizontal).to_degrees() <= pitch + slack,
            "pitch {d:?}"
        );
        // The length objective: a leg costs its length (km).
        assert!((thinned.leg_costs[leg] - norm(d)).abs() < 1e-9);
        for m in w[0] + 1..w[1] {
            let p = model(m);
            let t = ((0..3).map(|c| (p[c] - a[c]) * d[c]).sum::<f64>() / norm(d).powi(2))
                .clamp(0.0, 1.0);
            let off = norm(sub(p, [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]]));
            assert!(
                off * 1000.0 < tolerance_m,
                "node {m} is {} m off",
                off * 1000.0
            );
        }
        // Clearance, sampled every 20 m along the leg in the grid's metres.
        let map = |p: usize| sc.map_position(p, slots[p] as usize);
        let (pa, pb) = (map(w[0]), map(w[1]));
        let (xa, ya) = grid.to_metres(pa[0], pa[1]);
        let (xb, yb) = grid.to_metres(pb[0], pb[1]);
        let samples = ((xb - xa).hypot(yb - ya) / 20.0).ceil() as usize + 1;
        for s in 0..=samples {
            let f = s as f64 / samples as f64;
            let q = [
                xa + f * (xb - xa),
                ya + f * (yb - ya),
                pa[2] + f * (pb[2] - pa[2]),
            ];
            assert!(
                grid.point_free(q, 2.0 - 1e-6),
                "leg {leg} hits the seabed at {q:?}"
            );
        }
    }
    for w in kept.windows(3) {
        let (u, v) = (sub(model(w[1]), model(w[0])), sub(model(w[2]), model(w[1])));
        assert!(
            angle_deg(u, v) <= MAX_TURN_DEG + 1e-6,
            "turn {}",
            angle_deg(u, v)
        );
    }
    kept.len()
}

#[test]
fn thinning_with_tolerance_zero_keeps_every_node_and_each_segments_own_cost() {
    let (sc, _) = salish();
    let path = sc.optimum().expect("feasible");
    let thinned = thin(sc, &path.slots, 0.0).expect("thins");
    assert_eq!(thinned.planes, (0..sc.planes()).collect::<Vec<_>>());
    for (a, cost) in thinned.leg_costs.iter().enumerate() {
        let (from, to) = (path.slots[a] as usize, path.slots[a + 1] as usize);
        assert_eq!(*cost, sc.edge_cost(a, from, to), "segment {a}");
    }
}

#[test]
fn thinning_the_salish_optimum_drops_most_nodes_at_a_few_hundred_metres() {
    let (sc, grid) = salish();
    let path = sc.optimum().expect("feasible");
    let kept = check_thinned(sc, grid, &path.slots, 500.0);
    assert!(
        kept < path.slots.len() / 2,
        "{kept} of {}",
        path.slots.len()
    );
}

#[test]
fn eq_c2_a_thinned_leg_under_a_uniform_current_costs_its_length_over_the_ground_speed() {
    let (u, v, speed) = (0.3, -0.2, 1.5);
    let field = CurrentField::new(
        vec![0.0, 7000.0],
        vec![0.0, 4000.0],
        vec![0.0, 200.0],
        vec![u; 8],
        vec![v; 8],
    )
    .expect("valid field");
    let spec = SeaSpec {
        currents: Some(TimeObjective {
            field,
            cost: TimeCost::new(speed, 4).expect("cost"),
            vehicle: None,
            clock: None,
        }),
        ..ridge_spec(1000.0, 1000.0, VehicleLimits::NONE)
    };
    let sc = ScenarioSpec::Sea(spec).build().expect("builds");
    let path = sc.optimum().expect("feasible");
    let thinned = thin(&sc, &path.slots, 1e6).expect("thins");
    assert!(thinned.planes.len() < sc.planes(), "{:?}", thinned.planes);
    for (leg, w) in thinned.planes.windows(2).enumerate() {
        let map = |p: usize| sc.map_position(p, path.slots[p] as usize);
        let d = sub(map(w[1]), map(w[0]));
        let length = norm(d);
        let e = [d[0] / length, d[1] / length, d[2] / length];
        // Ground speed s along e: (s e − c) has length V, c horizontal.
        let along = u * e[0] + v * e[1];
        let s = along + (along * along - (u * u + v * v) + speed * speed).sqrt();
        let expected = length / s;
        let got = thinned.leg_costs[leg];
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{got} vs {expected}"
        );
    }
}

#[test]
fn thinning_refuses_a_bad_tolerance_an_infeasible_path_and_a_kind_without_legs() {
    let (sc, _) = salish();
    let path = sc.optimum().expect("feasible");
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        assert!(matches!(
            thin(sc, &path.slots, bad),
            Err(ThinError::Tolerance(_))
        ));
    }
    let mut broken = path.slots.clone();
    broken.pop();
    assert!(matches!(
        thin(sc, &broken, 10.0),
        Err(ThinError::Infeasible(_))
    ));
    let spheres = acs3d_engine::builtin("paper-spheres")
        .expect("builtin")
        .build()
        .expect("builds");
    let p = spheres.optimum().expect("feasible");
    let err = thin(&spheres, &p.slots, 10.0).expect_err("refused");
    assert!(err.to_string().contains("datum = \"sea-level\""), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Every thinned path of a colony's best path stays feasible and within its tolerance.
    #[test]
    fn thinned_colony_paths_keep_every_vehicle_limit_and_the_tolerance(
        seed in any::<u64>(),
        tolerance_m in prop_oneof![Just(0.0), 0.0..50.0f64, 50.0..5000.0f64],
        variant in prop_oneof![Just("basic"), Just("improved")],
    ) {
        let (sc, grid) = salish();
        let params = ColonyParams { ants: 6, iterations: 8, ..ColonyParams::default() };
        let record = run(sc, &Algorithm::preset(variant).expect("preset"), &params, seed)
            .expect("runs");
        // Too many runs without a path would fail the test (proptest's rejection limit).
        prop_assume!(record.best.is_some());
        let best = record.best.expect("assumed");
        let kept = check_thinned(sc, grid, &best.slots, tolerance_m);
        if tolerance_m == 0.0 {
            prop_assert_eq!(kept, best.slots.len());
        }
    }
}
