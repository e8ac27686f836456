//! The standard normal distribution: density, CDF and upper tail, accurate deep into the tails.
//!
//! The upper tail `Q(z) = 1 - Φ(z)` is computed without the subtraction `1 - Φ(z)`:
//! for `0 ≤ z < 2` from the series `Φ(z) - 1/2 = φ(z) Σ z^(2k+1) / (2k+1)!!` (all terms positive),
//! for `z ≥ 2` from Laplace's continued fraction for the Mills ratio
//! `Q(z)/φ(z) = 1/(z + 1/(z + 2/(z + 3/(z + …))))` (modified Lentz). `exp(-z²/2)` is split
//! as in W. J. Cody's algorithm so that squaring `z` loses no accuracy. Relative accuracy is about
//! `1e-15` for `Q(z)` down to the subnormal range (`z ≈ 37.5`, `Q ≈ 1e-307`).

/// `1/√(2π)`.
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;

/// Below this `z` the series is used, above it the continued fraction.
const SERIES_LIMIT: f64 = 2.0;

/// `exp(-z²/2)`, with `z = hi + lo`, `hi` a multiple of 1/16 so that `hi²` is exact.
fn exp_neg_half_square(z: f64) -> f64 {
    let z = z.abs();
    let hi = (z * 16.0).trunc() / 16.0;
    let del = (z - hi) * (z + hi);
    (-0.5 * hi * hi).exp() * (-0.5 * del).exp()
}

/// Density `φ(z) = exp(-z²/2)/√(2π)`.
pub fn pdf(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    FRAC_1_SQRT_2PI * exp_neg_half_square(z)
}

/// `Φ(z) - 1/2` for `0 ≤ z < SERIES_LIMIT`: `φ(z) Σ_k z^(2k+1)/(1·3·…·(2k+1))`.
fn half_central(z: f64) -> f64 {
    let z2 = z * z;
    let mut term = z;
    let mut sum = z;
    let mut k = 0.0;
    while term > sum * 1e-17 {
        k += 1.0;
        term *= z2 / (2.0 * k + 1.0);
        sum += term;
    }
    pdf(z) * sum
}

/// Mills ratio `Q(z)/φ(z)` for `z ≥ SERIES_LIMIT` by Laplace's continued fraction, modified Lentz.
fn mills_ratio(z: f64) -> f64 {
    const TINY: f64 = 1e-300;
    // R = a1/(b1 + a2/(b2 + …)), a1 = 1, a_j = j - 1, b_j = z.
    let mut f = TINY;
    let mut c = f;
    let mut d = 0.0;
    for j in 1..10_000u32 {
        let a = if j == 1 { 1.0 } else { f64::from(j - 1) };
        d = z + a * d;
        if d == 0.0 {
            d = TINY;
        }
        c = z + a / c;
        if c == 0.0 {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    f
}

/// Upper tail `Q(z) = P(Z > z) = 1 - Φ(z)`, scipy's `norm.sf(z)` / `ndtr(-z)`.
pub fn sf(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    if z < 0.0 {
        return 1.0 - sf(-z);
    }
    if z == f64::INFINITY {
        return 0.0;
    }
    if z < SERIES_LIMIT {
        0.5 - half_central(z)
    } else if z > 40.0 {
        0.0
    } else {
        pdf(z) * mills_ratio(z)
    }
}

/// CDF `Φ(z) = P(Z ≤ z) = Q(-z)`, scipy's `ndtr(z)`.
pub fn cdf(z: f64) -> f64 {
    sf(-z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn pdf_is_exp_minus_half_z_squared_over_sqrt_two_pi() {
        assert!(rel(pdf(0.0), FRAC_1_SQRT_2PI) < 1e-16);
        assert!(rel(pdf(1.0), 0.241_970_724_519_143_37) < 1e-15);
        // φ(30) = exp(-450)/√(2π)
        assert!(rel(pdf(30.0), 1.473_646_134_878_547_6e-196) < 1e-13);
    }

    #[test]
    fn sf_is_one_minus_phi_and_cdf_is_phi() {
        // Values of mpmath.ncdf(-z) at 40 digits.
        let cases = [
            (0.0, 0.5),
            (1.0, 0.158_655_253_931_457_05),
            (1.959_963_984_540_054, 0.025_000_000_000_000_011),
            (3.0, 0.001_349_898_031_630_094_5),
            (10.0, 7.619_853_024_160_526e-24),
            (37.0, 5.725_571_222_524_577e-300),
        ];
        for (z, q) in cases {
            assert!(rel(sf(z), q) < 1e-14, "z = {z}: {} vs {q}", sf(z));
            assert!(rel(cdf(-z), q) < 1e-13);
        }
        assert_eq!(sf(f64::INFINITY), 0.0);
        assert_eq!(sf(f64::NEG_INFINITY), 1.0);
        assert!(sf(f64::NAN).is_nan());
        assert!((sf(-1.0) - 0.841_344_746_068_542_9).abs() < 2e-16);
    }
}
