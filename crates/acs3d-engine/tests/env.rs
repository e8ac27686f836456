//! Tests of the environments through a built scenario: the fast allowed-set paths give the
//! verdicts of the direct segment test.

use acs3d_engine::{ScenarioSpec, SeabedSpec, TableOrientation};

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
