//! Tests of the random-proportional weighing: kept powers give the bits of one `powf` per
//! candidate.

use super::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// τ^α·η^β with kept powers: τ'^α above the floor and f^α below it give the bits of
    /// max(τ', f)^α·η^β computed with one `powf` per candidate.
    #[test]
    fn tau_alpha_eta_beta_from_kept_powers_is_the_powf_weight(
        cells in proptest::collection::vec((0.0f32..4.0, 1e-6f32..2.0, 0u8..4), 1..80),
        floor in prop_oneof![Just(0.0f32), 0.0f32..4.0],
        alpha in prop_oneof![Just(0.0f32), Just(2.0f32), 0.0f32..3.0],
    ) {
        let taus: Vec<Weight> = cells.iter().map(|c| c.0).collect();
        let eta: Vec<Weight> = cells.iter().map(|c| c.1).collect();
        // Some trails exactly at the floor, where max(τ', f) ties.
        let taus: Vec<Weight> = taus.iter().enumerate()
            .map(|(i, &t)| if i % 7 == 3 { floor } else { t }).collect();
        let mask: Vec<u8> = cells.iter().map(|c| u8::from(c.2 != 0)).collect();
        let powers: Vec<Weight> = taus.iter().map(|t| t.powf(alpha)).collect();
        let trails = Trails {
            taus: &taus,
            powers: Some(&powers),
            floor,
            floor_power: floor.powf(alpha),
            alpha,
        };
        let mut kept = vec![0.0; taus.len()];
        weigh_run(&mut kept, trails, &eta, &mask);
        let mut reference = vec![0.0; taus.len()];
        weigh_run(&mut reference, Trails { powers: None, ..trails }, &eta, &mask);
        for c in 0..taus.len() {
            let expected = if mask[c] != 0 { taus[c].max(floor).powf(alpha) * eta[c] } else { 0.0 };
            prop_assert_eq!(reference[c].to_bits(), expected.to_bits());
            prop_assert_eq!(kept[c].to_bits(), expected.to_bits(), "at {}", c);
        }
    }
}
