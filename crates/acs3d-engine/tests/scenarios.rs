//! The built-in scenarios as docs/algorithm.md defines them, and the exact obstacle tests against sampling.

use acs3d_engine::env::Obstacles;
use acs3d_engine::geometry::{
    Sphere, TablePoint, segment_clears_sphere, segment_clears_terrain, segment_point_distance,
};
use acs3d_engine::terrain::book_terrain;
use acs3d_engine::{
    EnvError, Objective, ScenarioError, ScenarioSpec, SeabedSpec, SphereSpec, TableOrientation,
    builtin,
};
use nalgebra::Vector3;
use proptest::prelude::*;

#[test]
fn eq_2_1_sphere_grid_and_planes() {
    let sc = builtin("paper-spheres").unwrap().build().unwrap();
    assert_eq!(sc.planes(), 22, "planes y = 0 … 21");
    assert_eq!(sc.grid(), (21, 21), "(m + 1)² nodes per plane");
    // x = −l + 2l·i/m, z = −l + 2l·k/m, y_j = j·h/N with l = 10, m = 20, h = 21, N = 21.
    assert_eq!(sc.position(3, 0), [-10.0, 3.0, -10.0]);
    assert_eq!(sc.position(3, 5 * 21 + 20), [-5.0, 3.0, 10.0]);
    assert_eq!(sc.position(0, sc.start_slot()), [0.0, 0.0, 0.0], "O");
    assert_eq!(sc.position(21, sc.goal_slot()), [0.0, 21.0, 0.0], "S");
}

#[test]
fn eq_2_2_2_3_path_cost_is_the_sum_of_euclidean_segments() {
    let sc = builtin("paper-spheres").unwrap().build().unwrap();
    let best = sc.optimum().unwrap();
    let mut sum = 0.0;
    for a in 0..sc.segments() {
        let p = sc.position(a, best.slots[a] as usize);
        let q = sc.position(a + 1, best.slots[a + 1] as usize);
        sum += ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt();
    }
    assert!((sum - best.cost).abs() < 1e-12);
    assert!(
        best.cost >= 21.0,
        "no path is shorter than the straight line OS"
    );
}

#[test]
fn paper_seabed_start_and_goal_lie_on_the_seabed_and_costs_are_in_km() {
    let sc = builtin("paper-seabed").unwrap().build().unwrap();
    assert_eq!(sc.planes(), 21);
    assert_eq!(sc.grid(), (21, 21));
    assert_eq!(sc.unit(), "km");
    assert_eq!(sc.position(0, sc.start_slot()), [1.0, 10.0, 0.8]);
    assert_eq!(sc.position(20, sc.goal_slot()), [21.0, 4.0, 1.0]);
    let Obstacles::Seabed { terrain, .. } = sc.obstacles() else {
        panic!("seabed")
    };
    assert_eq!(
        terrain.height(0, 9),
        800.0,
        "H(1, 10) = 800 m under the start"
    );
    assert_eq!(
        terrain.height(20, 3),
        1000.0,
        "H(21, 4) = 1000 m under the goal"
    );
    // A node is free iff 200·h > H(x, y): at x = 1, y = 1 the seabed is at 2000 m.
    let slot = |y: usize, h: usize| (y - 1) * 21 + (h - 1);
    assert!(!sc.is_active(1, slot(1, 10)) || terrain.height(1, 0) < 2000.0);
    assert_eq!(sc.is_active(1, slot(3, 7)), 1400.0 > terrain.height(1, 2));
    // Cost √(Δx² + Δy² + (0.2·Δh)²) in km: one step straight ahead one level up.
    let from = slot(10, 11);
    let to = slot(10, 12);
    assert!((sc.edge_cost(5, from, to) - (1.0f64 + 0.04).sqrt()).abs() < 1e-12);
    let optimum = sc.optimum().unwrap();
    assert!(
        optimum.cost > 20.0 && optimum.cost < 30.0,
        "optimum {}",
        optimum.cost
    );
}

#[test]
fn the_book_orientation_is_available_but_buries_the_papers_goal() {
    // Read as H(y, x), the paper's goal (21, 4, 1000 m) lies 450 m inside the seabed: the
    // paper's coordinates only fit the H(x, y) reading.
    let spec = SeabedSpec::paper(TableOrientation::RowIsLateral);
    match ScenarioSpec::Seabed(spec.clone()).build() {
        Err(ScenarioError::Env(EnvError::InvalidScenario { field, message })) => {
            assert_eq!(field, "goal");
            assert!(message.contains("1450"), "{message}");
        }
        other => panic!("expected the goal to be refused, got {other:?}"),
    }
    let raised = SeabedSpec {
        goal: (21, 4, 8),
        ..spec
    };
    let book = ScenarioSpec::Seabed(raised).build().unwrap();
    let Obstacles::Seabed { orientation, .. } = book.obstacles() else {
        panic!("seabed")
    };
    assert_eq!(*orientation, TableOrientation::RowIsLateral);
    let paper = builtin("paper-seabed").unwrap().build().unwrap();
    assert_ne!(book.optimum().unwrap().cost, paper.optimum().unwrap().cost);
}

#[test]
fn book_case_follows_the_teaching_program() {
    let sc = builtin("book-case").unwrap().build().unwrap();
    assert_eq!(sc.objective(), Objective::BookFitness);
    assert_eq!(sc.grid(), (19, 19), "y, h ∈ 1 … 19");
    assert_eq!(sc.labels(0, sc.start_slot()), [1.0, 10.0, 4.0]);
    assert_eq!(sc.labels(20, sc.goal_slot()), [21.0, 8.0, 5.0]);
    assert_eq!(sc.step_limit(), Some(2));
    assert!(sc.final_jump_unchecked());
    // Steps are limited to ±2 except the last jump, which may come from anywhere.
    for from in 0..sc.slots() {
        for to in 0..sc.slots() {
            if sc.allowed(3, from, to) {
                let (fi, fk) = sc.grid_index(from);
                let (ti, tk) = sc.grid_index(to);
                assert!(fi.abs_diff(ti) <= 2 && fk.abs_diff(tk) <= 2);
            }
        }
        if sc.is_active(19, from) {
            assert!(
                sc.allowed(19, from, sc.goal_slot()),
                "the final jump is not checked"
            );
        }
    }
    // Nodes free iff H(y, x) < 200·h, table read with row = y.
    let terrain = book_terrain();
    for plane in 1..20 {
        for slot in 0..sc.slots() {
            let [x, y, h] = sc.labels(plane, slot);
            let ground = terrain.height(y as usize - 1, x as usize - 1);
            assert_eq!(
                sc.is_active(plane, slot),
                ground < 200.0 * h,
                "x {x} y {y} h {h}"
            );
        }
    }
    // F = Σ [√(1 + Δy² + Δh²) + |h|]: a move (10, 4) → (11, 5) on plane 2 costs √3 + 5.
    let from = sc.start_slot();
    let to = 10 * 19 + 4;
    assert!((sc.edge_cost(0, from, to) - (3.0f64.sqrt() + 5.0)).abs() < 1e-12);
}

#[test]
fn bad_scenarios_are_refused_naming_the_field() {
    let mut off_grid = SphereSpec::paper();
    off_grid.start = (21, 3);
    assert!(
        matches!(ScenarioSpec::Spheres(off_grid).build(), Err(ScenarioError::Env(EnvError::InvalidScenario { field, .. })) if field == "start")
    );
    let mut inside = SphereSpec::paper();
    inside.spheres.push(Sphere {
        centre: Vector3::new(0.0, 21.0, 0.0),
        radius: 1.0,
    });
    assert!(
        matches!(ScenarioSpec::Spheres(inside).build(), Err(ScenarioError::Env(EnvError::InvalidScenario { field, .. })) if field == "goal")
    );
    let mut buried = SeabedSpec::paper(TableOrientation::RowIsTravel);
    buried.start = (1, 10, 3); // 600 m < 800 m of seabed
    assert!(
        matches!(ScenarioSpec::Seabed(buried).build(), Err(ScenarioError::Env(EnvError::InvalidScenario { field, .. })) if field == "start")
    );
    let mut wrong_plane = SeabedSpec::paper(TableOrientation::RowIsTravel);
    wrong_plane.goal = (20, 4, 5);
    assert!(
        matches!(ScenarioSpec::Seabed(wrong_plane).build(), Err(ScenarioError::Env(EnvError::InvalidScenario { field, .. })) if field == "goal")
    );
    assert!(matches!(
        builtin("atlantis"),
        Err(ScenarioError::UnknownScenario(_))
    ));
}

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn table_point() -> impl Strategy<Value = TablePoint> {
    (0.0..20.0f64, 0.0..20.0f64, 0.0..2400.0f64).prop_map(|(row, col, height)| TablePoint {
        row,
        col,
        height,
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, .. ProptestConfig::default() })]

    #[test]
    fn sphere_test_agrees_with_dense_sampling(a in point(), b in point(), c in point(), r in 0.1..4.0f64) {
        let sphere = Sphere { centre: c, radius: r };
        let exact = segment_point_distance(&a, &b, &c);
        let sampled = (0..=20_000)
            .map(|i| (a + (b - a) * (i as f64 / 20_000.0) - c).norm())
            .fold(f64::INFINITY, f64::min);
        prop_assert!(exact <= sampled + 1e-12, "the exact distance is a lower bound");
        prop_assert!(sampled - exact <= (b - a).norm() / 20_000.0 + 1e-12, "and sampling converges to it");
        prop_assert_eq!(segment_clears_sphere(&a, &b, &sphere, 0.0), exact >= r);
    }

    #[test]
    fn seabed_test_agrees_with_dense_sampling(a in table_point(), b in table_point()) {
        let terrain = book_terrain();
        let exact = segment_clears_terrain(&terrain, a, b, 0.0, false, false);
        let samples = 20_000;
        let clearance = (0..=samples)
            .map(|i| {
                let s = i as f64 / samples as f64;
                let z = a.height + (b.height - a.height) * s;
                z - terrain.bilinear(a.row + (b.row - a.row) * s, a.col + (b.col - a.col) * s)
            })
            .fold(f64::INFINITY, f64::min);
        if exact {
            prop_assert!(clearance > 0.0, "exact says clear, a sample is at {clearance} m");
        } else {
            // Blocked: some sample is below the surface, or within what sampling can miss.
            prop_assert!(clearance < 1.0, "exact says blocked, samples clear by {clearance} m");
        }
    }
}
