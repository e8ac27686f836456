//! The ridged synthetic seabed (`Relief::Ridges`) built as a scenario: its optimum is forced off
//! the straight line and the top level, the spec is a pure function of its inputs, the smooth
//! relief is today's synthetic seabed, and pruned ants never die on it.

use acs3d_engine::{
    Algorithm, ColonyParams, DeadEnds, Relief, Scenario, ScenarioSpec, SeabedSpec, VehicleLimits,
    run,
};

/// The suite's limits: 45° heading, 30° pitch.
const LIMITS: VehicleLimits = VehicleLimits {
    max_heading_deg: Some(45.0),
    max_pitch_deg: Some(30.0),
    max_turn_deg: None,
};

fn ridged(seed: u64) -> SeabedSpec {
    SeabedSpec::synthetic_relief(41, 41, 21, Relief::Ridges { seed }, LIMITS)
}

fn build(spec: &SeabedSpec) -> Scenario {
    ScenarioSpec::Seabed(spec.clone()).build().unwrap()
}

/// Issue #18, 5 (a): under 45°/30° the exact optimum is at least 2 % longer than the straight
/// start–goal line, leaves the line's column and the ends' level, and is not at the top level
/// (with both ends at the top level no optimum would ever leave it; here they lie on the floor
/// and the interior of the path is not all at the top either).
#[test]
fn the_ridged_optimum_is_2_percent_above_the_straight_line_and_off_the_top_level() {
    for seed in [1, 2, 3] {
        let sc = build(&ridged(seed));
        let best = sc.optimum().expect("a feasible optimum");
        let last = sc.segments();
        let a = sc.model_position(0, best.slots[0] as usize);
        let b = sc.model_position(last, best.slots[last] as usize);
        let line = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        assert!(
            best.cost >= 1.02 * line,
            "seed {seed}: {} vs line {line}",
            best.cost
        );
        let cells: Vec<(usize, usize)> = best
            .slots
            .iter()
            .map(|&s| sc.grid_index(s as usize))
            .collect();
        let (start_i, start_k) = cells[0];
        let top = sc.grid().1 - 1;
        assert!(
            cells.iter().any(|&(i, _)| i != start_i),
            "seed {seed}: never leaves the line"
        );
        assert!(
            cells.iter().any(|&(_, k)| k != start_k),
            "seed {seed}: never climbs"
        );
        let interior = &cells[1..cells.len() - 1];
        assert!(
            interior.iter().any(|&(_, k)| k < top),
            "seed {seed}: at the top level"
        );
    }
}

/// The same size, relief and seed give the same terrain bit for bit and the same scenario; a
/// different seed gives a different terrain.
#[test]
fn the_ridged_seabed_is_a_pure_function_of_size_relief_and_seed() {
    let (a, b) = (ridged(7), ridged(7));
    assert_eq!(a, b);
    let bits = |s: &SeabedSpec| {
        let t = &s.terrain;
        (0..t.rows())
            .flat_map(|r| (0..t.cols()).map(move |c| t.height(r, c).to_bits()))
            .collect::<Vec<u64>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&ridged(8)));
    let (sa, sb) = (build(&a), build(&b));
    assert_eq!(
        sa.optimum().map(|p| &p.slots),
        sb.optimum().map(|p| &p.slots)
    );
    assert_eq!(
        sa.optimum().map(|p| p.cost.to_bits()),
        sb.optimum().map(|p| p.cost.to_bits())
    );
}

/// `Relief::Smooth` is the smooth synthetic seabed of the size benchmarks, unchanged (ends at
/// the top level), and the ridged one keeps its grid and line but puts the ends on the floor.
#[test]
fn smooth_relief_is_todays_synthetic_seabed() {
    for (p, l, v) in [(41, 41, 21), (201, 201, 51), (5, 3, 2)] {
        let smooth = SeabedSpec::synthetic_relief(p, l, v, Relief::Smooth, LIMITS);
        assert_eq!(smooth, SeabedSpec::synthetic(p, l, v, LIMITS));
        assert_eq!(smooth.start, (1, l / 2 + 1, v));
        let ridges = SeabedSpec::synthetic_relief(p, l, v, Relief::Ridges { seed: 1 }, LIMITS);
        assert_eq!(
            (ridges.lateral_range, ridges.level_range),
            (smooth.lateral_range, smooth.level_range)
        );
        assert_eq!(ridges.start, (1, l / 2 + 1, v.div_ceil(5)));
        assert_eq!(ridges.goal, (p, l / 2 + 1, v.div_ceil(5)));
    }
}

/// With `dead_ends = "prune"` no ant dies on the ridged seabed and every run finds a path; with
/// `die` ants do die there (the canyons are narrow), so the check is not vacuous.
#[test]
fn pruned_ants_never_die_on_the_ridged_seabed() {
    let sc = build(&ridged(1));
    let mut died = 0;
    for variant in ["basic", "improved"] {
        for dead_ends in [DeadEnds::Prune, DeadEnds::Die] {
            let params = ColonyParams {
                ants: 8,
                iterations: 4,
                critical_t: 2,
                dead_ends,
                ..ColonyParams::default()
            };
            let record = run(&sc, &Algorithm::preset(variant).unwrap(), &params, 5).unwrap();
            if dead_ends == DeadEnds::Prune {
                assert_eq!(record.dead_ants, 0, "{variant}");
                let best = record.best.as_ref().expect("a path");
                assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
            } else {
                died += record.dead_ants;
            }
        }
    }
    assert!(died > 0, "no ant died under die");
}
