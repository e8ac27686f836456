//! The statistics of one comparison (medians, Mann-Whitney U, A12, bootstrap interval; for
//! `success` the shares, Fisher's exact test, A12 of the 0/1 outcomes and the interval of the
//! share difference) and Holm's correction with the verdicts over a whole report.

use acs3d_stats::{
    Alternative, BootstrapConfig, Interval, a12, a12_smaller, bootstrap_mean_difference,
    bootstrap_median_difference, fisher_exact, holm, mann_whitney_u, quartiles,
};
use anyhow::{Context, Result};

use super::load::Run;
use super::matching::Group;
use super::metrics::metric_value;
use super::{CompareOptions, ComparisonRow, Metric, Verdict};

/// FNV-1a of the comparison's names, mixed into the bootstrap seed.
fn comparison_seed(seed: u64, parts: &[&str]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for b in part.bytes().chain(std::iter::once(0xff)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    seed ^ h
}

/// The test of one comparison, in the direction "variant better".
struct Tested {
    median_variant: f64,
    median_baseline: f64,
    iqr_variant: f64,
    iqr_baseline: f64,
    u: Option<f64>,
    p_two_sided: f64,
    p_better: f64,
    p_worse: f64,
    a12: f64,
    ci: Interval,
}

/// Medians, Mann-Whitney U ("less" is better), A12 of "smaller", bootstrap of the medians.
fn rank_test(xv: &[f64], xb: &[f64], bootstrap: &BootstrapConfig) -> acs3d_stats::Result<Tested> {
    let qv = quartiles(xv)?;
    let qb = quartiles(xb)?;
    let two = mann_whitney_u(xv, xb, Alternative::TwoSided)?;
    Ok(Tested {
        median_variant: qv.median,
        median_baseline: qb.median,
        iqr_variant: qv.iqr(),
        iqr_baseline: qb.iqr(),
        u: Some(two.u),
        p_two_sided: two.p,
        p_better: mann_whitney_u(xv, xb, Alternative::Less)?.p,
        p_worse: mann_whitney_u(xv, xb, Alternative::Greater)?.p,
        a12: a12_smaller(xv, xb)?,
        ci: bootstrap_median_difference(xv, xb, bootstrap)?,
    })
}

/// 0/1 outcomes: shares (in place of the medians; the IQRs are those of the outcomes), Fisher's exact test of `[[ok_v, fail_v], [ok_b, fail_b]]` ("greater"
/// is better), A12 of "larger" (= (1 + share difference) / 2), bootstrap of the shares.
fn success_test(
    xv: &[f64],
    xb: &[f64],
    bootstrap: &BootstrapConfig,
) -> acs3d_stats::Result<Tested> {
    let ok = |x: &[f64]| x.iter().filter(|&&v| v == 1.0).count() as u64;
    let (kv, kb) = (ok(xv), ok(xb));
    let (qv, qb) = (quartiles(xv)?, quartiles(xb)?);
    let table = [[kv, xv.len() as u64 - kv], [kb, xb.len() as u64 - kb]];
    Ok(Tested {
        median_variant: kv as f64 / xv.len() as f64,
        median_baseline: kb as f64 / xb.len() as f64,
        iqr_variant: qv.iqr(),
        iqr_baseline: qb.iqr(),
        u: None,
        p_two_sided: fisher_exact(table, Alternative::TwoSided)?.p,
        p_better: fisher_exact(table, Alternative::Greater)?.p,
        p_worse: fisher_exact(table, Alternative::Less)?.p,
        a12: a12(xv, xb)?,
        ci: bootstrap_mean_difference(xv, xb, bootstrap)?,
    })
}

pub(super) fn compare_groups(
    runs: &[Run],
    g: &Group,
    b: &Group,
    baseline: String,
    metric: Metric,
    options: &CompareOptions,
) -> Result<Option<ComparisonRow>> {
    // A run a turning metric leaves out (no path) counts as censored.
    let values = |grp: &Group| -> (Vec<f64>, usize) {
        let vals: Vec<Option<(f64, bool)>> = grp
            .runs
            .iter()
            .map(|&i| metric_value(&runs[i], metric))
            .collect();
        (
            vals.iter().flatten().map(|v| v.0).collect(),
            vals.iter().filter(|v| v.is_none_or(|v| v.1)).count(),
        )
    };
    let (xv, cv) = values(g);
    let (xb, cb) = values(b);
    if xv.is_empty() || xb.is_empty() {
        // Only a turning metric leaves a side empty (no run with a path): nothing to compare.
        return Ok(None);
    }
    let context = || {
        format!(
            "{} / {} / {} vs {} / {metric}",
            g.scenario, g.variant, g.cell, b.cell
        )
    };
    let seed = comparison_seed(
        options.bootstrap_seed,
        &[
            &g.scenario,
            &g.variant,
            &g.cell,
            &b.variant,
            &b.cell,
            metric.name(),
        ],
    );
    let bootstrap = BootstrapConfig {
        seed,
        ..BootstrapConfig::default()
    };
    let t = if metric == Metric::Success {
        success_test(&xv, &xb, &bootstrap)
    } else {
        rank_test(&xv, &xb, &bootstrap)
    }
    .with_context(context)?;
    let successes = |grp: &Group| grp.runs.iter().filter(|&&i| runs[i].found_path).count();
    Ok(Some(ComparisonRow {
        scenario: g.scenario.clone(),
        cell: g.cell.clone(),
        metric,
        variant: g.variant.clone(),
        baseline,
        baseline_cell: b.cell.clone(),
        n_variant: xv.len(),
        n_baseline: xb.len(),
        successes_variant: successes(g),
        successes_baseline: successes(b),
        median_variant: t.median_variant,
        median_baseline: t.median_baseline,
        iqr_variant: t.iqr_variant,
        iqr_baseline: t.iqr_baseline,
        censored_variant: cv,
        censored_baseline: cb,
        u: t.u,
        p_two_sided: t.p_two_sided,
        p_one_sided: t.p_better,
        p_holm: f64::NAN,
        p_one_sided_worse: t.p_worse,
        p_holm_worse: f64::NAN,
        a12: t.a12,
        ci_low: t.ci.low,
        ci_high: t.ci.high,
        verdict: Verdict::NoSignificantDifference,
        unit: match (metric, g.runs.first()) {
            (Metric::Final, Some(&i)) => runs[i].unit.clone(),
            _ => String::new(),
        },
    }))
}

/// Holm over every comparison, on the one-sided "better" and, separately, "worse" p-values
/// ("smaller" and "larger", the other way round for `success`); then each row's verdict (module
/// docs of [`super`]).
pub(super) fn apply_holm(rows: &mut [ComparisonRow], alpha: f64) -> Result<()> {
    let p_less: Vec<f64> = rows.iter().map(|r| r.p_one_sided).collect();
    let p_greater: Vec<f64> = rows.iter().map(|r| r.p_one_sided_worse).collect();
    let holm_less = holm(&p_less)?;
    let holm_greater = holm(&p_greater)?;
    for ((r, hl), hg) in rows.iter_mut().zip(holm_less).zip(holm_greater) {
        r.p_holm = hl;
        r.p_holm_worse = hg;
        let (ahead, behind) = if r.metric.smaller_is_better() {
            (
                r.median_variant < r.median_baseline,
                r.median_variant > r.median_baseline,
            )
        } else {
            (
                r.median_variant > r.median_baseline,
                r.median_variant < r.median_baseline,
            )
        };
        r.verdict = if hl < alpha && ahead {
            Verdict::Better
        } else if hg < alpha && behind {
            Verdict::Worse
        } else {
            Verdict::NoSignificantDifference
        };
    }

    Ok(())
}
