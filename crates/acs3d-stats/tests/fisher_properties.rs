//! Property tests of Fisher's exact test: p-values are probabilities, a table moved toward the
//! alternative (same margins) never has a larger one-sided p, swapping the rows swaps `Less` and
//! `Greater`, and the two-sided p is at least the smaller one-sided p.

use acs3d_stats::{Alternative, fisher_exact};
use proptest::prelude::*;

/// Two rows (variant, baseline) of `n ≤ 60` runs each, `k ≤ n` of them successes.
fn table() -> impl Strategy<Value = [[u64; 2]; 2]> {
    (0u64..=60, 0u64..=60).prop_flat_map(|(n1, n2)| {
        (0..=n1, 0..=n2).prop_map(move |(a, c)| [[a, n1 - a], [c, n2 - c]])
    })
}

proptest! {
    #[test]
    fn p_values_are_probabilities(t in table()) {
        for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
            let p = fisher_exact(t, alt).unwrap().p;
            prop_assert!((0.0..=1.0).contains(&p), "{t:?} {alt:?}: {p}");
        }
    }

    #[test]
    fn a_table_further_toward_the_alternative_has_no_larger_p(t in table()) {
        // [[a, b], [c, d]] → [[a + 1, b − 1], [c − 1, d + 1]]: same margins, X one larger.
        let [[a, b], [c, d]] = t;
        prop_assume!(b > 0 && c > 0);
        let moved = [[a + 1, b - 1], [c - 1, d + 1]];
        let g = |t| fisher_exact(t, Alternative::Greater).unwrap().p;
        let l = |t| fisher_exact(t, Alternative::Less).unwrap().p;
        prop_assert!(g(moved) <= g(t), "greater {t:?}: {} → {moved:?}: {}", g(t), g(moved));
        prop_assert!(l(moved) >= l(t), "less {t:?}: {} → {moved:?}: {}", l(t), l(moved));
        // The two tails of a ≤ and ≥ overlap in P(X = a): they sum to more than 1.
        prop_assert!(g(t) + l(t) >= 1.0 - 1e-12);
    }

    #[test]
    fn swapping_rows_swaps_less_and_greater(t in table()) {
        let [r1, r2] = t;
        let g = fisher_exact(t, Alternative::Greater).unwrap().p;
        let l = fisher_exact(t, Alternative::Less).unwrap().p;
        let gs = fisher_exact([r2, r1], Alternative::Greater).unwrap().p;
        let ls = fisher_exact([r2, r1], Alternative::Less).unwrap().p;
        prop_assert!((g - ls).abs() <= 1e-13 * g, "{t:?}: {g} vs {ls}");
        prop_assert!((l - gs).abs() <= 1e-13 * l, "{t:?}: {l} vs {gs}");
        let two = fisher_exact(t, Alternative::TwoSided).unwrap().p;
        let two_s = fisher_exact([r2, r1], Alternative::TwoSided).unwrap().p;
        prop_assert!((two - two_s).abs() <= 1e-13 * two, "{t:?}: {two} vs {two_s}");
        prop_assert!(two >= g.min(l) * (1.0 - 1e-13), "{t:?}: {two} < min({g}, {l})");
    }
}
