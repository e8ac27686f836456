//! Tests of the environments through a built scenario: the fast allowed-set paths give the
//! verdicts of the direct segment test.

use acs3d_engine::{ScenarioSpec, SeabedSpec, TableOrientation, VehicleLimits};

/// The threshold search gives the same verdicts as testing every target of every window.
#[test]
fn threshold_levels_match_the_test_of_every_target() {
    for spec in [
        SeabedSpec::paper(TableOrientation::RowIsTravel),
        SeabedSpec {
            clearance_m: 150.0,
            start: (1, 10, 12),
            goal: (21, 4, 12),
            ..SeabedSpec::paper(TableOrientation::RowIsLateral)
        },
        // Vehicle limits: the rows' allowed intervals come from the table shared by the planes.
        SeabedSpec {
            limits: VehicleLimits {
                max_heading_deg: Some(45.0),
                max_pitch_deg: Some(10.0),
                max_turn_deg: None,
            },
            ..SeabedSpec::paper(TableOrientation::RowIsTravel)
        },
        SeabedSpec {
            step_limit: Some(3),
            final_jump_unchecked: true,
            start: (1, 10, 12),
            goal: (21, 4, 12),
            limits: VehicleLimits {
                max_heading_deg: Some(60.0),
                max_pitch_deg: Some(20.0),
                max_turn_deg: None,
            },
            ..SeabedSpec::paper(TableOrientation::RowIsLateral)
        },
    ] {
        let sc = ScenarioSpec::Seabed(spec).build().expect("builds");
        let env = sc.environment();
        let (ni, nk) = sc.grid();
        let slots = ni * nk;
        let mut free = vec![false; slots];
        let mut fast = Vec::new();
        for a in 0..sc.segments() {
            for (to, f) in free.iter_mut().enumerate() {
                *f = sc.is_active(a + 1, to);
            }
            for from in (0..slots).filter(|&s| sc.is_active(a, s)) {
                let from_ik = sc.grid_index(from);
                let window = env.candidate_window(a, from_ik);
                env.allowed_targets(a, from_ik, window, &free, &mut fast);
                let mut position = 0;
                for ti in window.i0 as usize..window.i1 as usize {
                    for tk in window.k0 as usize..window.k1 as usize {
                        let slow = free[ti * nk + tk] && env.segment_allowed(a, from_ik, (ti, tk));
                        assert_eq!(
                            fast[position] == 1,
                            slow,
                            "plane {a} from {from} to ({ti}, {tk})"
                        );
                        position += 1;
                    }
                }
            }
        }
    }
}
