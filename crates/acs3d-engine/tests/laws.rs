//! Laws every colony and the optimum obey, checked by property tests on small random scenarios.

use acs3d_engine::colony::{BetaMode, Ends, GlobalRule, MeetRule, PheromoneStore, Switches};
use acs3d_engine::geometry::Sphere;
use acs3d_engine::{
    Algorithm, ColonyError, ColonyParams, EnvError, Heuristic, Scenario, ScenarioError,
    ScenarioSpec, SphereSpec, run,
};
use nalgebra::Vector3;
use proptest::prelude::*;

fn tiny_spheres(
    divisions: usize,
    segments: usize,
    spheres: Vec<(f64, f64, f64, f64)>,
    step_limit: Option<usize>,
) -> Result<Scenario, ScenarioError> {
    let spec = SphereSpec {
        name: "tiny".into(),
        half_width: 2.0,
        divisions,
        length: segments as f64,
        segments,
        spheres: spheres
            .into_iter()
            .map(|(x, y, z, r)| Sphere {
                centre: Vector3::new(x, y, z),
                radius: r,
            })
            .collect(),
        margin: 0.0,
        start: (divisions / 2, divisions / 2),
        goal: (divisions / 2, divisions / 2),
        step_limit,
        limits: acs3d_engine::VehicleLimits::NONE,
    };
    ScenarioSpec::Spheres(spec).build()
}

fn sphere_strategy(segments: usize) -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (
        -2.0..2.0f64,
        0.8..(segments as f64 - 0.8),
        -2.0..2.0f64,
        0.2..1.2f64,
    )
}

/// Every ACS combination of switches, Ant System and MAX–MIN Ant System.
fn any_switches() -> impl Strategy<Value = Algorithm> {
    prop_oneof![
        6 => any_acs(),
        1 => Just(Algorithm::AntSystem),
        1 => Just(Algorithm::MaxMin),
    ]
}

fn any_acs() -> impl Strategy<Value = Algorithm> {
    (
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(e, s, g, t, m)| {
            Algorithm::Acs(Switches {
                store: if e {
                    PheromoneStore::Edge
                } else {
                    PheromoneStore::Node
                },
                beta: if s {
                    BetaMode::Schedule
                } else {
                    BetaMode::Constant
                },
                global: if g {
                    GlobalRule::AllAnts
                } else {
                    GlobalRule::BestTour
                },
                ends: if t { Ends::TwoEnded } else { Ends::StartOnly },
                meet: if m {
                    MeetRule::SameStep
                } else {
                    MeetRule::SharedNode
                },
            })
        })
}

/// Exhaustive search over every node sequence (tiny grids only).
fn brute_force(sc: &Scenario) -> Option<f64> {
    let slots = sc.slots() as u32;
    let interior = sc.segments() - 1;
    let mut best: Option<f64> = None;
    let mut path = vec![0u32; sc.planes()];
    path[0] = sc.start_slot() as u32;
    path[sc.segments()] = sc.goal_slot() as u32;
    let total = (slots as u64).pow(interior as u32);
    for code in 0..total {
        let mut c = code;
        for node in &mut path[1..=interior] {
            *node = (c % slots as u64) as u32;
            c /= slots as u64;
        }
        if let Some(cost) = sc.path_cost(&path)
            && best.is_none_or(|b| cost < b)
        {
            best = Some(cost);
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn optimum_equals_brute_force_on_tiny_grids(
        spheres in prop::collection::vec(sphere_strategy(4), 0..3),
        limit in prop::option::of(1usize..2),
    ) {
        let sc = match tiny_spheres(2, 4, spheres, limit) {
            Ok(sc) => sc,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => return Ok(()), // start or goal inside a sphere
            Err(e) => panic!("{e}"),
        };
        let brute = brute_force(&sc);
        let dp = sc.optimum().map(|p| p.cost);
        match (brute, dp) {
            (None, None) => {}
            (Some(b), Some(d)) => {
                prop_assert!((b - d).abs() <= 1e-12 * b.max(1.0), "brute {b} vs dp {d}");
                let path = &sc.optimum().unwrap().slots;
                prop_assert_eq!(sc.path_cost(path), Some(d));
            }
            other => prop_assert!(false, "feasibility disagrees: {:?}", other),
        }
    }

    #[test]
    fn colony_paths_are_feasible_recompute_and_never_beat_the_optimum(
        spheres in prop::collection::vec(sphere_strategy(6), 0..4),
        algorithm in any_switches(),
        q0 in 0.0..1.0f64,
        heuristic_goal in any::<bool>(),
        limit in prop::option::of(1usize..3),
        seed in any::<u64>(),
    ) {
        let sc = match tiny_spheres(4, 6, spheres, limit) {
            Ok(sc) => sc,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        let params = ColonyParams {
            ants: 6,
            iterations: 12,
            q0,
            critical_t: 5,
            heuristic: if heuristic_goal { Heuristic::Goal } else { Heuristic::Segment },
            ..ColonyParams::default()
        };
        match run(&sc, &algorithm, &params, seed) {
            Err(ColonyError::NoFeasiblePath { .. }) => prop_assert!(sc.optimum().is_none()),
            Err(e) => panic!("{e}"),
            Ok(record) => {
                let optimum = sc.optimum().unwrap().cost;
                prop_assert_eq!(record.iterations.len(), 12);
                if let Some(best) = &record.best {
                    prop_assert_eq!(sc.path_cost(&best.slots), Some(best.cost), "cost recomputes exactly");
                    prop_assert!(best.cost >= optimum - 1e-12, "{} < optimum {}", best.cost, optimum);
                }
                let mut previous = f64::INFINITY;
                for it in &record.iterations {
                    if let Some(b) = it.best_so_far {
                        prop_assert!(b <= previous, "best-so-far never worsens");
                        prop_assert!(b >= optimum - 1e-12);
                        previous = b;
                    }
                    if let (Some(ib), Some(mean)) = (it.iteration_best, it.iteration_mean) {
                        prop_assert!(ib <= mean + 1e-12);
                    }
                    prop_assert!(it.ants_finished as usize <= params.ants);
                }
                // Same seed, same record; the record is a pure function of its inputs.
                let again = run(&sc, &algorithm, &params, seed).unwrap();
                prop_assert_eq!(&again, &record);
            }
        }
    }
}

#[test]
fn another_seed_gives_another_run() {
    let sc = acs3d_engine::builtin("paper-spheres")
        .unwrap()
        .build()
        .unwrap();
    let params = ColonyParams {
        ants: 10,
        iterations: 30,
        ..ColonyParams::default()
    };
    for variant in ["basic", "improved", "as", "mmas"] {
        let algorithm = Algorithm::preset(variant).unwrap();
        let a = run(&sc, &algorithm, &params, 1).unwrap();
        let b = run(&sc, &algorithm, &params, 1).unwrap();
        let c = run(&sc, &algorithm, &params, 2).unwrap();
        assert_eq!(a, b, "{variant}: same seed, same record");
        assert_ne!(
            a.iterations, c.iterations,
            "{variant}: another seed differs"
        );
    }
}

#[test]
fn a_scenario_without_a_feasible_path_is_reported_not_panicked() {
    // A sphere swallows every node of the middle plane (y = 4) but neither end.
    let spec = SphereSpec {
        name: "walled".into(),
        half_width: 2.0,
        divisions: 2,
        length: 8.0,
        segments: 4,
        spheres: vec![Sphere {
            centre: Vector3::new(0.0, 4.0, 0.0),
            radius: 2.9,
        }],
        margin: 0.0,
        start: (1, 1),
        goal: (1, 1),
        step_limit: None,
        limits: acs3d_engine::VehicleLimits::NONE,
    };
    let sc = ScenarioSpec::Spheres(spec).build().unwrap();
    assert!(sc.optimum().is_none());
    let err = run(
        &sc,
        &Algorithm::preset("improved").unwrap(),
        &ColonyParams::default(),
        1,
    )
    .unwrap_err();
    assert!(matches!(err, ColonyError::NoFeasiblePath { .. }), "{err}");
}

/// A tiny seabed: a random 5 × 4 terrain (travel × lateral), levels 1 … 5 of 200 m.
fn tiny_seabed(
    heights: Vec<f64>,
    book_rules: bool,
    step_limit: Option<usize>,
) -> Result<Scenario, ScenarioError> {
    use acs3d_engine::Objective;
    use acs3d_engine::terrain::Terrain;
    use acs3d_engine::{SeabedSpec, TableOrientation};
    let terrain = Terrain::from_elevations(5, 4, heights)?;
    let spec = SeabedSpec {
        name: "tiny-seabed".into(),
        terrain,
        lateral_range: (1, 4),
        level_range: (1, 5),
        start: (1, 2, 4),
        goal: (5, 3, 4),
        step_limit,
        objective: if book_rules {
            Objective::BookFitness
        } else {
            Objective::Length
        },
        segment_test: !book_rules,
        final_jump_unchecked: book_rules,
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    };
    ScenarioSpec::Seabed(spec).build()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    #[test]
    fn seabed_laws_optimum_is_exact_and_colonies_stay_feasible(
        heights in prop::collection::vec(0.0..900.0f64, 20),
        book_rules in any::<bool>(),
        limit in prop::option::of(1usize..3),
        algorithm in any_switches(),
        seed in any::<u64>(),
    ) {
        let sc = match tiny_seabed(heights, book_rules, limit) {
            Ok(sc) => sc,
            Err(ScenarioError::Env(EnvError::InvalidScenario { .. })) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        let brute = brute_force(&sc);
        prop_assert_eq!(brute.is_some(), sc.optimum().is_some());
        let Some(optimum) = sc.optimum().map(|p| p.cost) else { return Ok(()) };
        let b = brute.unwrap();
        prop_assert!((b - optimum).abs() <= 1e-12 * b.max(1.0), "brute {} vs dp {}", b, optimum);
        let params = ColonyParams { ants: 6, iterations: 10, critical_t: 4, ..ColonyParams::default() };
        for alg in [algorithm, Algorithm::preset("book").unwrap()] {
            if alg == Algorithm::Book && !book_rules {
                prop_assert!(run(&sc, &alg, &params, seed).is_err(), "book needs the book's rules");
                continue;
            }
            let record = run(&sc, &alg, &params, seed).unwrap();
            if let Some(best) = &record.best {
                prop_assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
                prop_assert!(best.cost >= optimum - 1e-12);
            }
        }
    }
}
