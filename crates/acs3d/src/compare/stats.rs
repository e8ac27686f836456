//! The statistics of one comparison (medians, Mann-Whitney U, A12, bootstrap interval) and
//! Holm's correction with the verdicts over a whole report.

use acs3d_stats::{
    Alternative, BootstrapConfig, a12_smaller, bootstrap_median_difference, holm, mann_whitney_u,
    quartiles,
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

pub(super) fn compare_groups(
    runs: &[Run],
    g: &Group,
    b: &Group,
    baseline: String,
    metric: Metric,
    options: &CompareOptions,
) -> Result<ComparisonRow> {
    let values = |grp: &Group| -> (Vec<f64>, usize) {
        let vals: Vec<(f64, bool)> = grp
            .runs
            .iter()
            .map(|&i| metric_value(&runs[i], metric))
            .collect();
        (
            vals.iter().map(|v| v.0).collect(),
            vals.iter().filter(|v| v.1).count(),
        )
    };
    let (xv, cv) = values(g);
    let (xb, cb) = values(b);
    let context = || {
        format!(
            "{} / {} / {} vs {} / {metric}",
            g.scenario, g.variant, g.cell, b.cell
        )
    };
    let qv = quartiles(&xv).with_context(context)?;
    let qb = quartiles(&xb).with_context(context)?;
    let two = mann_whitney_u(&xv, &xb, Alternative::TwoSided).with_context(context)?;
    let less = mann_whitney_u(&xv, &xb, Alternative::Less).with_context(context)?;
    let greater = mann_whitney_u(&xv, &xb, Alternative::Greater).with_context(context)?;
    let a12 = a12_smaller(&xv, &xb).with_context(context)?;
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
    let ci = bootstrap_median_difference(
        &xv,
        &xb,
        &BootstrapConfig {
            seed,
            ..BootstrapConfig::default()
        },
    )
    .with_context(context)?;
    Ok(ComparisonRow {
        scenario: g.scenario.clone(),
        cell: g.cell.clone(),
        metric,
        variant: g.variant.clone(),
        baseline,
        baseline_cell: b.cell.clone(),
        n_variant: xv.len(),
        n_baseline: xb.len(),
        median_variant: qv.median,
        median_baseline: qb.median,
        iqr_variant: qv.iqr(),
        iqr_baseline: qb.iqr(),
        censored_variant: cv,
        censored_baseline: cb,
        u: two.u,
        p_two_sided: two.p,
        p_one_sided: less.p,
        p_holm: f64::NAN,
        p_one_sided_worse: greater.p,
        p_holm_worse: f64::NAN,
        a12,
        ci_low: ci.low,
        ci_high: ci.high,
        verdict: Verdict::NoSignificantDifference,
    })
}

/// Holm over every comparison, on the one-sided "smaller" and, separately, "larger" p-values;
/// then each row's verdict (module docs of [`super`]).
pub(super) fn apply_holm(rows: &mut [ComparisonRow], alpha: f64) -> Result<()> {
    let p_less: Vec<f64> = rows.iter().map(|r| r.p_one_sided).collect();
    let p_greater: Vec<f64> = rows.iter().map(|r| r.p_one_sided_worse).collect();
    let holm_less = holm(&p_less)?;
    let holm_greater = holm(&p_greater)?;
    for ((r, hl), hg) in rows.iter_mut().zip(holm_less).zip(holm_greater) {
        r.p_holm = hl;
        r.p_holm_worse = hg;
        r.verdict = if hl < alpha && r.median_variant < r.median_baseline {
            Verdict::Better
        } else if hg < alpha && r.median_variant > r.median_baseline {
            Verdict::Worse
        } else {
            Verdict::NoSignificantDifference
        };
    }

    Ok(())
}
