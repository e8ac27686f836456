//! Property tests: p-values are probabilities, two-sided = min(1, 2·min(one-sided)), swapping the
//! samples swaps `Less` and `Greater`, `A12(x, y) = 1 - A12(y, x)`, Holm is monotone and ≥ p.

use acs3d_stats::{
    Alternative, BootstrapConfig, a12, a12_smaller, bootstrap_median_difference, holm,
    mann_whitney_u,
};
use proptest::prelude::*;

/// Samples of 1..=40 values; small integers give plenty of ties, so both methods get exercised.
fn sample() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(-1e3f64..1e3, 1..=40),
        prop::collection::vec((0i32..6).prop_map(f64::from), 1..=40),
    ]
}

proptest! {
    #[test]
    fn p_values_are_probabilities(x in sample(), y in sample()) {
        for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
            let r = mann_whitney_u(&x, &y, alt).unwrap();
            prop_assert!((0.0..=1.0).contains(&r.p), "{alt:?}: {}", r.p);
            prop_assert!(r.u >= 0.0 && r.u <= (x.len() * y.len()) as f64);
        }
    }

    #[test]
    fn two_sided_is_twice_the_smaller_one_sided(x in sample(), y in sample()) {
        // scipy: two-sided = 2·P(U ≥ max(U1, U2)) and the smaller one-sided p is P(U ≥ max(U1, U2)).
        let two = mann_whitney_u(&x, &y, Alternative::TwoSided).unwrap().p;
        let less = mann_whitney_u(&x, &y, Alternative::Less).unwrap().p;
        let greater = mann_whitney_u(&x, &y, Alternative::Greater).unwrap().p;
        let want = (2.0 * less.min(greater)).min(1.0);
        prop_assert!((two - want).abs() <= 1e-15 * want.max(1e-300), "{two} vs {want}");
    }

    #[test]
    fn swapping_samples_swaps_less_and_greater(x in sample(), y in sample()) {
        let xy_less = mann_whitney_u(&x, &y, Alternative::Less).unwrap();
        let yx_greater = mann_whitney_u(&y, &x, Alternative::Greater).unwrap();
        prop_assert_eq!(xy_less.p, yx_greater.p);
        let xy_greater = mann_whitney_u(&x, &y, Alternative::Greater).unwrap();
        let yx_less = mann_whitney_u(&y, &x, Alternative::Less).unwrap();
        prop_assert_eq!(xy_greater.p, yx_less.p);
        prop_assert_eq!(xy_less.u + yx_greater.u, (x.len() * y.len()) as f64);
        let a = mann_whitney_u(&x, &y, Alternative::TwoSided).unwrap().p;
        let b = mann_whitney_u(&y, &x, Alternative::TwoSided).unwrap().p;
        prop_assert_eq!(a, b);
    }

    #[test]
    fn a12_is_antisymmetric(x in sample(), y in sample()) {
        let a = a12(&x, &y).unwrap();
        prop_assert!((0.0..=1.0).contains(&a));
        prop_assert!((a - (1.0 - a12(&y, &x).unwrap())).abs() < 1e-12);
        prop_assert_eq!(a12_smaller(&x, &y).unwrap(), a12(&y, &x).unwrap());
    }

    #[test]
    fn holm_is_monotone_capped_and_not_below_p(p in prop::collection::vec(0.0f64..=1.0, 0..30)) {
        let adj = holm(&p).unwrap();
        for i in 0..p.len() {
            prop_assert!(adj[i] >= p[i] && adj[i] <= 1.0);
            for j in 0..p.len() {
                if p[i] <= p[j] {
                    prop_assert!(adj[i] <= adj[j]);
                }
            }
        }
    }

    #[test]
    fn bootstrap_interval_is_ordered(x in sample(), y in sample(), seed in any::<u64>()) {
        let cfg = BootstrapConfig { resamples: 200, seed, ..BootstrapConfig::default() };
        let ci = bootstrap_median_difference(&x, &y, &cfg).unwrap();
        prop_assert!(ci.low <= ci.high);
        prop_assert_eq!(ci, bootstrap_median_difference(&x, &y, &cfg).unwrap());
    }
}
