//! Tests of colony/powers.rs: accuracy of the portable log2 and exp2, and the wide paths' bits.

use super::*;

/// Deterministic spread of test points (no dependence on a random-number crate's stream).
fn points(from: f64, to: f64, count: usize) -> impl Iterator<Item = f64> {
    (0..=count).map(move |j| from + (to - from) * j as f64 / count as f64)
}

#[test]
fn exp2_is_exact_at_integers() {
    for n in -1021..=1023 {
        assert_eq!(exp2(f64::from(n)), 2f64.powi(n), "2^{n}");
    }
}

#[test]
fn exp2_relative_error_is_below_1e_8() {
    let mut worst = 0.0f64;
    for x in points(-140.0, 140.0, 2_000_000) {
        let exact = x.exp2();
        worst = worst.max((exp2(x) / exact - 1.0).abs());
    }
    assert!(worst < 1e-8, "max relative error {worst:e}");
}

#[test]
fn exp2_saturates_to_0_and_infinity_in_single_precision() {
    assert_eq!(exp2(-5000.0) as f32, 0.0);
    assert_eq!(exp2(-200.0) as f32, 0.0);
    assert_eq!(exp2(5000.0) as f32, f32::INFINITY);
    assert_eq!(exp2(-0.0), 1.0);
}

#[test]
fn log2_absolute_error_is_below_1_1e_9() {
    let mut worst = 0.0f64;
    // Costs from 1e-3 to 1e4 (grid units and km), and the binade edges.
    for e in points(-10.0, 13.3, 1_000_000) {
        let c = e.exp2();
        worst = worst.max((log2(c) - c.log2()).abs());
    }
    for c in [1.0, 2.0, 0.5, std::f64::consts::SQRT_2, 1.5, 3.0, 1e-300] {
        worst = worst.max((log2(c) - c.log2()).abs());
    }
    assert!(worst < 1.1e-9, "max absolute error {worst:e}");
    assert_eq!(log2(1.0), 0.0);
    assert_eq!(log2(8.0), 3.0);
    assert_eq!(log2(0.0), -1022.0, "taken as the smallest normal");
    assert_eq!(log2(f64::INFINITY), f64::INFINITY);
}

#[test]
fn eta_power_from_logs_is_within_one_f32_ulp_of_powf() {
    // Costs of the paper's scenarios lie in about [1, 60]; β up to 12 (the schedule's 2β).
    let mut worst = 0.0f64;
    for cost in points(0.05, 80.0, 4000) {
        for beta in points(0.0, 12.0, 240) {
            let mut out = [0.0];
            powers_of_inverse(&mut [cost], &[1], beta, &mut out);
            let reference = (1.0 / cost).powf(beta) as f32;
            if reference == 0.0 || reference.is_infinite() {
                assert_eq!(out[0], reference, "cost {cost}, β {beta}");
                continue;
            }
            let error = (f64::from(out[0]) / f64::from(reference) - 1.0).abs();
            worst = worst.max(error);
        }
    }
    assert!(
        worst <= f64::from(f32::EPSILON),
        "max relative error {worst:e}"
    );
    let mut out = [1.0, 1.0];
    powers_of_inverse(&mut [2.0, 2.0], &[0, 1], 2.0, &mut out);
    assert_eq!(out, [0.0, 0.25], "masked entries are 0, (1/2)^2 is exact");
}

#[test]
fn the_wide_paths_give_the_bits_of_the_portable_one() {
    let costs: Vec<f64> = (0..1001).map(|j| 0.01 + 0.07 * j as f64).collect();
    let mask: Vec<u8> = (0..1001).map(|j| u8::from(j % 7 != 3)).collect();
    for beta in [0.0, 0.5, 1.0, 2.0, 2.29, 4.58, 11.9] {
        let bits = |v: &[Weight]| v.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
        let mut portable = vec![0.0; 1001];
        powers_of_inverse_portable(&mut costs.clone(), &mask, beta, &mut portable);
        let mut dispatched = vec![0.0; 1001];
        powers_of_inverse(&mut costs.clone(), &mask, beta, &mut dispatched);
        assert_eq!(bits(&dispatched), bits(&portable), "β {beta}");
        #[cfg(target_arch = "x86_64")]
        for (feature, present) in [
            ("avx2", std::arch::is_x86_feature_detected!("avx2")),
            ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ] {
            if !present {
                continue;
            }
            let mut wide = vec![0.0; 1001];
            // SAFETY: the CPU has the feature (checked just above).
            unsafe {
                if feature == "avx2" {
                    powers_of_inverse_avx2(&mut costs.clone(), &mask, beta, &mut wide);
                } else {
                    powers_of_inverse_avx512(&mut costs.clone(), &mask, beta, &mut wide);
                }
            }
            assert_eq!(bits(&wide), bits(&portable), "{feature}, β {beta}");
        }
    }
}

#[test]
fn exp2f_is_exact_at_integers_and_underflows_to_0() {
    for n in -125..=0 {
        assert_eq!(exp2f(n as f32), 2f32.powi(n), "2^{n}");
    }
    assert_eq!(exp2f(-0.0), 1.0);
    assert_eq!(exp2f(-125.5), 0.0);
    assert_eq!(exp2f(-1e30), 0.0);
}

#[test]
fn exp2f_relative_error_is_below_2_5e_7() {
    let mut worst = 0.0f64;
    for y in points(-125.0, 0.0, 2_000_000) {
        let y = y as f32;
        let exact = f64::from(y).exp2();
        worst = worst.max((f64::from(exp2f(y)) / exact - 1.0).abs());
    }
    assert!(worst < 2.5e-7, "max relative error {worst:e}");
}

#[test]
fn log2_of_ratio_error_is_below_1_2e_7_times_1_plus_the_value_on_cost_ratios() {
    // Ratios of a cost to the smallest of its window: 1 up to 2^12 and the binade edges. The
    // error grows with the value as its f32 rounding does (2^-24 relative).
    let mut worst = 0.0f64;
    let error_of = |x: f64| {
        let exact = x.log2();
        (f64::from(log2_of_ratio(x)) - exact).abs() / (1.0 + exact.abs())
    };
    for e in points(0.0, 12.0, 1_000_000) {
        worst = worst.max(error_of(e.exp2()));
    }
    for x in [
        2.0,
        std::f64::consts::SQRT_2,
        1.5,
        3.0,
        1.0 + 1e-9,
        f64::from(f32::MAX),
    ] {
        worst = worst.max(error_of(x));
    }
    assert!(worst < 1.2e-7, "max error / (1 + log2 x) {worst:e}");
    assert_eq!(log2_of_ratio(1.0), 0.0);
    assert_eq!(log2_of_ratio(8.0), 3.0);
}

/// A window row's costs with the awkward cases: a zero and an infinite cost, a masked cheapest
/// candidate, and a spread like that of the goal heuristic's windows (costs in [5, 60]).
fn awkward_row() -> (Vec<f64>, Vec<u8>) {
    let mut costs: Vec<f64> = (0..203).map(|j| 5.0 + 55.0 * (j as f64 / 202.0)).collect();
    let mut mask: Vec<u8> = (0..203).map(|j| u8::from(j % 9 != 4)).collect();
    costs[3] = 0.0;
    costs[7] = f64::INFINITY;
    costs[40] = 1.0;
    mask[40] = 0;
    (costs, mask)
}

#[test]
fn exponent_rows_give_eta_powers_within_3e_7_times_1_plus_the_exponent_of_powf() {
    let (costs, mask) = awkward_row();
    let mut exponents = vec![0.0; costs.len()];
    let reference = exponents_of_costs(&costs, &mask, &mut exponents);
    assert_eq!(
        reference,
        log2(0.0),
        "the zero cost is allowed and the smallest"
    );
    assert!(exponents.iter().all(|&e| (0.0..=128.0).contains(&e)));
    assert_eq!(exponents[3], 0.0);
    // Without the zero and infinite costs the reference is the cheapest allowed cost, 5.
    let (mut costs, mut mask) = (costs, mask);
    mask[3] = 0;
    mask[7] = 0;
    costs[7] = 60.0;
    let reference = exponents_of_costs(&costs, &mask, &mut exponents);
    assert_eq!(reference, log2(5.0));
    let mut powers = vec![f32::NAN; costs.len()];
    let mut worst = 0.0f64;
    for beta in points(0.0, 12.0, 240) {
        let scale = exp2(-beta * reference) as Weight;
        powers_of_exponents(&exponents, &mask, (beta as Weight, scale), &mut powers);
        for c in 0..costs.len() {
            let expected = (1.0 / costs[c]).powf(beta) as f32;
            if mask[c] == 0 {
                assert_eq!(powers[c], 0.0, "masked: {c}, β {beta}");
            } else {
                let error = (f64::from(powers[c]) / f64::from(expected) - 1.0).abs();
                worst = worst.max(error / (1.0 + beta * f64::from(exponents[c])));
            }
        }
    }
    assert!(
        worst <= EXPONENT_ROW_ERROR,
        "max relative error / (1 + β·exponent) {worst:e}"
    );
}

#[test]
fn exponent_rows_give_finite_powers_and_1_at_beta_0() {
    let (costs, mask) = awkward_row();
    let mut exponents = vec![0.0; costs.len()];
    let reference = exponents_of_costs(&costs, &mask, &mut exponents);
    let mut powers = vec![f32::NAN; costs.len()];
    for beta in [0.0, 3.7, 12.0] {
        // The zero cost makes 2^(−β·r) overflow: it is held at the largest f32.
        let scale = exp2(-beta * reference).min(f64::from(Weight::MAX)) as Weight;
        powers_of_exponents(&exponents, &mask, (beta as Weight, scale), &mut powers);
        for c in 0..costs.len() {
            assert!(powers[c].is_finite(), "{c}, β {beta}: {}", powers[c]);
            assert_eq!(0.0 * powers[c], 0.0, "τ = 0 gives weight 0, not NaN");
            if mask[c] == 0 {
                assert_eq!(powers[c], 0.0, "masked: {c}, β {beta}");
            } else if beta == 0.0 {
                assert_eq!(powers[c], 1.0, "η^0 = 1, the infinite cost included: {c}");
            }
        }
    }
}

#[test]
fn exponent_kernels_wide_paths_give_the_bits_of_the_portable_ones() {
    let (costs, mask) = awkward_row();
    let bits = |v: &[Weight]| v.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
    let mut portable = vec![0.0; costs.len()];
    let reference = exponents_of_costs_portable(&costs, &mask, &mut portable);
    let mut dispatched = vec![0.0; costs.len()];
    assert_eq!(
        exponents_of_costs(&costs, &mask, &mut dispatched),
        reference
    );
    assert_eq!(bits(&dispatched), bits(&portable));
    for beta in [0.0, 2.0, 4.58, 11.9] {
        let beta_scale = (beta as Weight, exp2(-beta * reference).min(1e30) as Weight);
        let mut powers = vec![0.0; costs.len()];
        powers_of_exponents_portable(&portable, &mask, beta_scale, &mut powers);
        let mut dispatched_powers = vec![0.0; costs.len()];
        powers_of_exponents(&portable, &mask, beta_scale, &mut dispatched_powers);
        assert_eq!(bits(&dispatched_powers), bits(&powers), "β {beta}");
        #[cfg(target_arch = "x86_64")]
        for (feature, present) in [
            ("avx2", std::arch::is_x86_feature_detected!("avx2")),
            ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ] {
            if !present {
                continue;
            }
            let mut wide_exponents = vec![0.0; costs.len()];
            let mut wide_powers = vec![0.0; costs.len()];
            // SAFETY: the CPU has the feature (checked just above).
            let wide_reference = unsafe {
                if feature == "avx2" {
                    powers_of_exponents_avx2(&portable, &mask, beta_scale, &mut wide_powers);
                    exponents_of_costs_avx2(&costs, &mask, &mut wide_exponents)
                } else {
                    powers_of_exponents_avx512(&portable, &mask, beta_scale, &mut wide_powers);
                    exponents_of_costs_avx512(&costs, &mask, &mut wide_exponents)
                }
            };
            assert_eq!(wide_reference, reference, "{feature}");
            assert_eq!(bits(&wide_exponents), bits(&portable), "{feature}");
            assert_eq!(bits(&wide_powers), bits(&powers), "{feature}, β {beta}");
        }
    }
}
