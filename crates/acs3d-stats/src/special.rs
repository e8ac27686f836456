//! Special functions behind the chi-squared and Student t distributions: `ln Γ`, the regularized
//! incomplete gamma and beta functions, and the tails and quantiles built on them.
//!
//! `ln Γ` uses the Lanczos approximation of Numerical Recipes (3rd ed., g = 671/128, 14 terms,
//! about 1e-15 relative for x > 0). The incomplete gamma function is summed as its power series
//! below `x = a + 1` and as Legendre's continued fraction above (modified Lentz); the incomplete
//! beta function is the continued fraction of Numerical Recipes' `betacf`, applied on the side of
//! the symmetry point where it converges fast, so neither tail is formed by a subtraction from 1.
//! Quantiles invert the tails by bisection to the last bit, which is slow (~100 evaluations) but
//! as accurate as the tail itself; racing calls them a handful of times per step.

// Published coefficients, kept with all their digits.
#[allow(clippy::excessive_precision)]
const LANCZOS: [f64; 14] = [
    57.156_235_665_862_923_5,
    -59.597_960_355_475_491_2,
    14.136_097_974_741_747_1,
    -0.491_913_816_097_620_199,
    0.339_946_499_848_118_887e-4,
    0.465_236_289_270_485_756e-4,
    -0.983_744_753_048_795_646e-4,
    0.158_088_703_224_912_494e-3,
    -0.210_264_441_724_104_883e-3,
    0.217_439_618_115_212_643e-3,
    -0.164_318_106_536_763_890e-3,
    0.844_182_239_838_527_433e-4,
    -0.261_908_384_015_814_087e-4,
    0.368_991_826_595_316_234e-5,
];

/// Relative size of the last term at which a series or continued fraction stops.
const EPS: f64 = 1e-16;
/// Guard against division by zero in the modified Lentz algorithm.
const TINY: f64 = 1e-300;
/// Upper bound on series / continued-fraction terms (never reached for the arguments racing uses).
const MAX_TERMS: usize = 100_000;

/// `ln Γ(x)` for `x > 0` (NaN otherwise).
#[allow(clippy::excessive_precision)]
pub fn ln_gamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    // Small integers and half-integers are common degrees of freedom: use the exact value.
    if x <= 30.0 && (2.0 * x).fract() == 0.0 {
        return exact_gamma_half_integer(x).ln();
    }
    let mut y = x;
    let tmp = x + 5.242_187_5;
    let tmp = (x + 0.5) * tmp.ln() - tmp;
    let mut ser = 0.999_999_999_999_997_092;
    for c in LANCZOS {
        y += 1.0;
        ser += c / y;
    }
    tmp + (2.506_628_274_631_000_5 * ser / x).ln()
}

/// `Γ(x)` for `x` a positive multiple of 1/2 up to 30, by the recurrence `Γ(x+1) = xΓ(x)`.
fn exact_gamma_half_integer(x: f64) -> f64 {
    let (mut value, mut z) = if x.fract() == 0.0 {
        (1.0, 1.0)
    } else {
        (std::f64::consts::PI.sqrt(), 0.5)
    };
    while z < x {
        value *= z;
        z += 1.0;
    }
    value
}

/// `ln B(a, b) = ln Γ(a) + ln Γ(b) - ln Γ(a + b)`.
pub fn ln_beta(a: f64, b: f64) -> f64 {
    ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b)
}

/// Regularized lower incomplete gamma `P(a, x)` and upper `Q(a, x) = 1 - P(a, x)`, both computed
/// directly (the one not summed is `1 -` the other only where it is not small).
fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    let log_prefactor = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P = e^{-x} x^a / Γ(a+1) · Σ_n x^n / ((a+1)…(a+n)).
        let mut ap = a;
        let mut term = 1.0 / a;
        let mut sum = term;
        for _ in 0..MAX_TERMS {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * EPS {
                break;
            }
        }
        let p = sum * log_prefactor.exp();
        (p, 1.0 - p)
    } else {
        // Q = e^{-x} x^a / Γ(a) · 1/(x+1-a- 1·(1-a)/(x+3-a- 2·(2-a)/(x+5-a- …))).
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..MAX_TERMS {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < EPS {
                break;
            }
        }
        let q = log_prefactor.exp() * h;
        (1.0 - q, q)
    }
}

/// Regularized lower incomplete gamma function `P(a, x)`, scipy's `gammainc(a, x)`.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if a.is_nan() || x.is_nan() || a <= 0.0 || x < 0.0 {
        return f64::NAN;
    }
    gamma_pq(a, x).0
}

/// Regularized upper incomplete gamma function `Q(a, x)`, scipy's `gammaincc(a, x)`.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if a.is_nan() || x.is_nan() || a <= 0.0 || x < 0.0 {
        return f64::NAN;
    }
    if x == f64::INFINITY {
        return 0.0;
    }
    gamma_pq(a, x).1
}

/// Continued fraction of the incomplete beta function (Numerical Recipes' `betacf`), which
/// converges fast for `x < (a + 1)/(a + b + 2)`.
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..MAX_TERMS {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// `I_x(a, b)` computed on the side where the continued fraction converges; `x1 = 1 - x` is
/// passed separately so that callers who know it exactly (the t tail) lose nothing.
fn beta_regularized(a: f64, b: f64, x: f64, x1: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x1 <= 0.0 {
        return 1.0;
    }
    let log_front = a * x.ln() + b * x1.ln() - ln_beta(a, b);
    if x < (a + 1.0) / (a + b + 2.0) {
        log_front.exp() * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - log_front.exp() * beta_continued_fraction(b, a, x1) / b
    }
}

/// Regularized incomplete beta function `I_x(a, b)`, scipy's `betainc(a, b, x)`.
pub fn beta_inc(a: f64, b: f64, x: f64) -> f64 {
    if a.is_nan() || b.is_nan() || x.is_nan() || a <= 0.0 || b <= 0.0 || !(0.0..=1.0).contains(&x) {
        return f64::NAN;
    }
    beta_regularized(a, b, x, 1.0 - x)
}

/// Upper tail of the chi-squared distribution with `df` degrees of freedom, scipy's
/// `chi2.sf(x, df)` = `Q(df/2, x/2)`.
pub fn chi2_sf(x: f64, df: f64) -> f64 {
    if x.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    gamma_q(df / 2.0, x / 2.0)
}

/// CDF of the chi-squared distribution, scipy's `chi2.cdf(x, df)` = `P(df/2, x/2)`.
pub fn chi2_cdf(x: f64, df: f64) -> f64 {
    if x.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    gamma_p(df / 2.0, x / 2.0)
}

/// Upper tail of Student's t distribution with `df` degrees of freedom, scipy's `t.sf(t, df)`:
/// for `t > 0`, `½ I_{df/(df+t²)}(df/2, 1/2)`.
pub fn t_sf(t: f64, df: f64) -> f64 {
    if t.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    if t < 0.0 {
        return 1.0 - t_sf(-t, df);
    }
    if t == f64::INFINITY {
        return 0.0;
    }
    // x = df/(df+t²) and 1 - x = t²/(df+t²), both without cancellation.
    let denominator = df + t * t;
    0.5 * beta_regularized(df / 2.0, 0.5, df / denominator, t * t / denominator)
}

/// CDF of Student's t distribution, scipy's `t.cdf(t, df)`.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    t_sf(-t, df)
}

/// The `x > 0` with `upper_tail(x) = p` for a decreasing tail, by bracketing and bisection to
/// adjacent floating-point numbers.
fn invert_decreasing(p: f64, upper_tail: impl Fn(f64) -> f64) -> f64 {
    let mut hi = 1.0;
    while upper_tail(hi) > p {
        hi *= 2.0;
        if hi > 1e300 {
            return f64::INFINITY;
        }
    }
    let mut lo = 0.0;
    for _ in 0..2_000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if upper_tail(mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Quantile of Student's t distribution, scipy's `t.ppf(q, df)` (R's `qt`); NaN outside `[0, 1]`.
pub fn t_quantile(q: f64, df: f64) -> f64 {
    if q.is_nan() || df.is_nan() || df <= 0.0 || !(0.0..=1.0).contains(&q) {
        return f64::NAN;
    }
    if q == 0.5 {
        return 0.0;
    }
    if q < 0.5 {
        return -t_quantile(1.0 - q, df);
    }
    if q == 1.0 {
        return f64::INFINITY;
    }
    invert_decreasing(1.0 - q, |t| t_sf(t, df))
}

/// Quantile of the chi-squared distribution, scipy's `chi2.ppf(q, df)`; NaN outside `[0, 1]`.
pub fn chi2_quantile(q: f64, df: f64) -> f64 {
    if q.is_nan() || df.is_nan() || df <= 0.0 || !(0.0..=1.0).contains(&q) {
        return f64::NAN;
    }
    if q == 0.0 {
        return 0.0;
    }
    if q == 1.0 {
        return f64::INFINITY;
    }
    if q < 0.5 {
        // Invert the lower tail where it is small, so small quantiles keep their accuracy.
        invert_decreasing_lower(q, |x| chi2_cdf(x, df))
    } else {
        invert_decreasing(1.0 - q, |x| chi2_sf(x, df))
    }
}

/// The `x > 0` with `lower_tail(x) = p` for an increasing lower tail.
fn invert_decreasing_lower(p: f64, lower_tail: impl Fn(f64) -> f64) -> f64 {
    invert_decreasing(-p, |x| -lower_tail(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        // Γ(n) = (n-1)!, Γ(1/2) = √π, Γ(5/2) = 3√π/4.
        assert!(rel(ln_gamma(10.0), 362_880f64.ln()) < 1e-15);
        assert!(rel(ln_gamma(0.5), std::f64::consts::PI.sqrt().ln()) < 1e-15);
        assert!(rel(ln_gamma(2.5), (0.75 * std::f64::consts::PI.sqrt()).ln()) < 1e-15);
        // Lanczos branch: Γ(40) = 39!, ln 39! = 106.63176026064346 (mpmath).
        assert!(rel(ln_gamma(40.0), 106.631_760_260_643_46) < 1e-14);
        assert!(ln_gamma(0.0).is_nan() && ln_gamma(-1.0).is_nan());
    }

    #[test]
    fn chi2_tail_with_two_df_is_exp_minus_half_x() {
        for x in [0.1, 1.0, 5.0, 30.0, 200.0] {
            assert!(rel(chi2_sf(x, 2.0), (-x / 2.0).exp()) < 1e-14, "x = {x}");
            assert!(
                rel(chi2_cdf(x, 2.0), -(-x / 2.0f64).exp_m1()) < 1e-13,
                "x = {x}"
            );
        }
        assert_eq!(chi2_sf(0.0, 3.0), 1.0);
        assert_eq!(chi2_sf(f64::INFINITY, 3.0), 0.0);
    }

    #[test]
    fn t_tail_with_one_df_is_cauchy() {
        // t with 1 df is Cauchy: sf(t) = 1/2 - atan(t)/π.
        for t in [0.0f64, 0.3, 1.0, 4.0, 100.0] {
            let want = 0.5 - t.atan() / std::f64::consts::PI;
            assert!(rel(t_sf(t, 1.0), want) < 1e-13, "t = {t}");
        }
        assert!(rel(t_cdf(-2.0, 1.0), 0.5 - 2f64.atan() / std::f64::consts::PI) < 1e-13);
    }

    #[test]
    fn quantiles_invert_the_tails() {
        for df in [1.0, 3.0, 12.0, 95.0] {
            for q in [0.001, 0.05, 0.5, 0.975, 0.999] {
                let t = t_quantile(q, df);
                assert!((t_cdf(t, df) - q).abs() < 1e-14, "t df {df} q {q}");
                let x = chi2_quantile(q, df);
                assert!((chi2_cdf(x, df) - q).abs() < 1e-14, "chi2 df {df} q {q}");
            }
        }
        assert!(t_quantile(1.5, 3.0).is_nan());
        assert_eq!(t_quantile(1.0, 3.0), f64::INFINITY);
    }

    #[test]
    fn beta_inc_is_symmetric_and_matches_closed_forms() {
        // I_x(1, 1) = x; I_x(a, b) = 1 - I_{1-x}(b, a); I_x(2, 1) = x².
        assert!(rel(beta_inc(1.0, 1.0, 0.3), 0.3) < 1e-15);
        assert!(rel(beta_inc(2.0, 1.0, 0.3), 0.09) < 1e-14);
        let s = beta_inc(2.5, 7.0, 0.4) + beta_inc(7.0, 2.5, 0.6);
        assert!((s - 1.0).abs() < 1e-15);
    }
}
