//! The evaluation count of every variant: one evaluation per ant construction, dead or not.

use acs3d_engine::{Algorithm, ColonyParams};

/// `evaluations` after iteration i is (i + 1) × ants for every preset: a two-ended colony's
/// forward and backward ants together are `ants`, and the book program sends `ants` per iteration.
#[test]
fn evaluations_are_iterations_times_ants_for_every_variant() {
    for (variant, scenario, ants) in [
        ("basic", "paper-spheres", 7),
        ("improved", "paper-spheres", 9),
        ("improved-literal", "paper-spheres", 5),
        ("book", "book-case", 6),
    ] {
        let sc = acs3d_engine::builtin(scenario).unwrap().build().unwrap();
        let algorithm = Algorithm::preset(variant).unwrap();
        let params = ColonyParams {
            ants,
            iterations: 6,
            backward_share: 0.5,
            ..ColonyParams::default()
        };
        let record = acs3d_engine::run(&sc, &algorithm, &params, 3).unwrap();
        let counts: Vec<u64> = record.iterations.iter().map(|r| r.evaluations).collect();
        let expected: Vec<u64> = (1..=6).map(|i| i * ants as u64).collect();
        assert_eq!(counts, expected, "{variant}");
        // dead ants are evaluations too: they are among the constructions counted
        let finished: u64 = record
            .iterations
            .iter()
            .map(|r| u64::from(r.ants_finished))
            .sum();
        assert_eq!(finished + record.dead_ants, 6 * ants as u64, "{variant}");
    }
}
