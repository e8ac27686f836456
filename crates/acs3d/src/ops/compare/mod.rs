//! `acs3d compare`: every variant against the baseline, per scenario × cell, over the seeds.
//!
//! The parts: [`load`] (the tables into runs), [`metrics`] (a run's value of a metric),
//! [`matching`] (run groups and which baseline cells a variant cell is compared with), [`stats`]
//! (one comparison, Holm and the verdicts), [`render`] (one column table for CSV and Markdown).
//!
//! [`compare`] reads `DIR/runs.csv` and `DIR/convergence.csv` (schema in `docs/tables.md`; columns
//! are found by header name, so extra columns are ignored) and writes `DIR/comparison.csv` and
//! `DIR/comparison.md`, each atomically (a temporary file in `DIR`, then a rename).
//!
//! # Matching cells
//! A variant's run group (scenario, variant, cell) is compared with each baseline run group of the
//! same scenario whose parameters agree on every column of [`match_columns`] for which **both**
//! have a value: a baseline with an empty `critical_t` matches variant cells with any
//! `critical_t`, and the book program (no ACS parameters) matches on ants and iterations. Values are compared as numbers when both parse as numbers, else as strings. One
//! exception: a variant with a β schedule (non-empty `critical_t`) whose cell has no `beta=` key
//! reports the schedule's final β in `beta`, which is not a setting, so `beta` is not compared for
//! it. `global_rule` is not compared (it is part of what makes a variant). When a variant cell
//! matches several baseline cells, there is one comparison for each and the `baseline` column reads
//! `basic@<baseline cell>`; otherwise it is the baseline's name. Variant cells that match no
//! baseline cell are listed in [`CompareReport::unmatched`].
//!
//! # Metrics (smaller is better for the first three)
//! * `final`: `best` of `runs.csv`; a run without a path (`status = no_path`) counts as `+∞`.
//! * `hit1`: the first `iteration` at which `best_so_far ≤ 1.01 × optimum`. A run that never gets
//!   there is censored and counts as its `iterations` budget, one more than the last possible
//!   iteration index: censored runs tie with each other and rank after every run that hit.
//! * `auc`: `Σ_t (best_so_far_t − optimum) / optimum` over the run's rows of `convergence.csv`;
//!   an iteration with no best-so-far yet counts as the largest gap seen in that run (the first
//!   one, since the best-so-far only improves); a run that never has a best-so-far counts as `+∞`.
//! * `success` (only with `--metric success`, never in the default selection): 1 for a run whose
//!   `status` is `ok`, 0 for `no_path` (any other status is refused); larger is better.
//! * `turning`, `max-turn`, `turns` (only when named; they need runs.csv's turning columns): the
//!   best path's total turning, largest turn and turns over 1°. A run without a path has none and
//!   is left out (counted in `censored_*`); a comparison with no run left on one side is not made.
//!
//! With [`Matching::Cell`] (`--match cell`) a variant cell is compared with the baseline's cell of
//! the same key whatever the parameters, for a baseline with its own tuned values.
//!
//! # Statistics of one comparison
//! `n`, median and IQR of each side (numpy's linear quartiles); the Mann-Whitney U of the variant
//! (scipy's `U1`, variant first) with the two-sided p and the one-sided p for "variant smaller";
//! A12 as the probability that the variant is better (smaller) than the baseline, ties counting
//! one half; a seeded percentile bootstrap 95 % interval (2000 resamples) of
//! `median(variant) − median(baseline)`, its seed derived from [`CompareOptions::bootstrap_seed`]
//! and the comparison's names so it does not depend on the other rows. For `success`: the shares
//! in place of the medians, Fisher's exact test of `[[ok_v, no_path_v], [ok_b, no_path_b]]`
//! (two-sided, and one-sided "variant succeeds more often", scipy's `greater`), no U, A12 of the
//! 0/1 outcomes (`= (1 + share_v − share_b) / 2`) and the bootstrap interval of the share
//! difference.
//!
//! Holm's correction runs over **every** comparison in the report (all scenarios, cells, variants
//! and metrics), on the one-sided "better" p-values (`p_holm`), and separately on the one-sided
//! "worse" p-values. The verdict is `better` when `p_holm < α` and the variant is ahead
//! (`median_variant < median_baseline`; `>` for `success`); `worse` when the Holm-adjusted "worse"
//! p is `< α` and the variant is behind; else `no significant difference`.

use std::fmt;
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

use crate::support::fsutil::write_atomic;

mod headline;
mod load;
mod matching;
mod metrics;
mod render;
mod stats;

pub use metrics::Metric;
pub use render::COMPARISON_COLUMNS;

/// The parameter columns of `runs.csv` that a variant cell must share with its baseline cell
/// (those for which both have a value): the sweep's grid axes.
pub fn match_columns() -> Vec<&'static str> {
    crate::input::registry::axis_names()
}

/// Default seed of the bootstrap intervals.
pub const DEFAULT_BOOTSTRAP_SEED: u64 = 0x5EED_AC53_D000_0001;

/// The A12 (probability that the variant is better) that `--require-improvement` asks for:
/// Vargha & Delaney's "large" effect.
pub const REQUIRED_A12: f64 = 0.71;

/// Relative distance to the optimum that counts as a hit for [`Metric::Hit1`].
pub const HIT_TOLERANCE: f64 = 0.01;

/// Settings of [`compare`].
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// The variant every other variant is compared with (default `basic`).
    pub baseline: String,
    /// Metrics to compare (default [`Metric::ALL`], without `success`). An empty list means
    /// those three, or `final` alone when the folder has no `convergence.csv` (a committed
    /// folder).
    pub metrics: Vec<Metric>,
    /// Where the report goes: `REPORT.csv` and `REPORT.md`; default [`report_stem`].
    pub report: Option<PathBuf>,
    /// Significance level for the Holm-adjusted p-values (default 0.05).
    pub alpha: f64,
    /// Whether the caller wants [`CompareReport::enforce`] to apply the improvement rule.
    pub require_improvement: bool,
    /// Seed of the bootstrap intervals.
    pub bootstrap_seed: u64,
    /// Which baseline cells a variant cell is compared with.
    pub matching: Matching,
}

/// How a variant cell finds its baseline cells (module docs, "Matching cells").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Matching {
    /// Cells whose parameters agree where both have one (a sweep's grid).
    #[default]
    Parameters,
    /// The baseline's cell of the same key, whatever the parameters: for a baseline with its own
    /// (tuned) values, such as the suite's `as-tuned` and `mmas-tuned`.
    Cell,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            baseline: "basic".to_owned(),
            metrics: Metric::ALL.to_vec(),
            report: None,
            alpha: 0.05,
            require_improvement: false,
            bootstrap_seed: DEFAULT_BOOTSTRAP_SEED,
            matching: Matching::Parameters,
        }
    }
}

/// Outcome of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// Holm-adjusted one-sided p < α and the variant's median is smaller.
    Better,
    /// Holm-adjusted p of the opposite one-sided test < α and the variant's median is larger.
    Worse,
    /// Neither.
    NoSignificantDifference,
}

impl Verdict {
    /// The text written to the tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Worse => "worse",
            Verdict::NoSignificantDifference => "no significant difference",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One comparison: a variant's cell against a baseline cell on one metric.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// Scenario name.
    pub scenario: String,
    /// The variant's cell.
    pub cell: String,
    /// The metric.
    pub metric: Metric,
    /// The variant's name.
    pub variant: String,
    /// The baseline's name, or `name@cell` when the variant cell matched several baseline cells.
    pub baseline: String,
    /// The baseline's cell.
    pub baseline_cell: String,
    /// Runs (seeds) of the variant.
    pub n_variant: usize,
    /// Runs (seeds) of the baseline.
    pub n_baseline: usize,
    /// Runs of the variant that found a path (`status` `ok`).
    pub successes_variant: usize,
    /// Runs of the baseline that found a path.
    pub successes_baseline: usize,
    /// Median of the variant; for `success`, its share of runs that found a path.
    pub median_variant: f64,
    /// Median of the baseline; for `success`, its share.
    pub median_baseline: f64,
    /// Interquartile range of the variant (for `success`, of its 0/1 outcomes).
    pub iqr_variant: f64,
    /// Interquartile range of the baseline (for `success`, of its 0/1 outcomes).
    pub iqr_baseline: f64,
    /// Censored runs of the variant (no hit for `hit1`, no path / no curve otherwise).
    pub censored_variant: usize,
    /// Censored runs of the baseline.
    pub censored_baseline: usize,
    /// Mann-Whitney U of the variant (scipy's `U1` with the variant as the first sample); `None`
    /// for `success`.
    pub u: Option<f64>,
    /// Two-sided Mann-Whitney p (Fisher's exact test for `success`).
    pub p_two_sided: f64,
    /// One-sided p for "the variant is better": smaller, or for `success` a larger share.
    pub p_one_sided: f64,
    /// Holm-adjusted `p_one_sided` over every comparison of the report.
    pub p_holm: f64,
    /// One-sided p for "the variant is worse": larger, or for `success` a smaller share.
    pub p_one_sided_worse: f64,
    /// Holm-adjusted `p_one_sided_worse` over every comparison of the report.
    pub p_holm_worse: f64,
    /// Probability that the variant is better than the baseline (smaller; for `success`, a path
    /// where the baseline has none), ties counting 1/2.
    pub a12: f64,
    /// Lower end of the bootstrap 95 % interval of `median_variant − median_baseline` (for
    /// `success`, of the share difference).
    pub ci_low: f64,
    /// Upper end of that interval.
    pub ci_high: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// The unit of the medians of `final` (a cost: runs.csv's `unit`, km, s, Wh, …), shown in
    /// comparison.md's metric column; empty for the other metrics and for a table without it.
    pub unit: String,
}

/// A variant cell without a matching baseline cell.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnmatchedCell {
    /// Scenario name.
    pub scenario: String,
    /// Variant name.
    pub variant: String,
    /// The variant's cell.
    pub cell: String,
}

/// Why `--require-improvement` failed: the failing cells, by name, each with its reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "--require-improvement failed: not every variant is better than the baseline on `final` \
     (Holm-adjusted one-sided p < {alpha}, A12 >= {REQUIRED_A12}) in {} cell(s):\n  {}",
    failures.len(),
    failures.join("\n  ")
)]
pub struct RequireImprovementError {
    /// The significance level used.
    pub alpha: f64,
    /// One line per failing cell: `scenario / variant / cell: reason`.
    pub failures: Vec<String>,
}

/// Everything [`compare`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareReport {
    /// The comparisons, in run order of the variant cells, metrics in option order.
    pub rows: Vec<ComparisonRow>,
    /// Variant cells that match no baseline cell.
    pub unmatched: Vec<UnmatchedCell>,
    /// The Markdown table also written to `comparison.md`.
    pub markdown: String,
    /// The options the report was made with.
    pub options: CompareOptions,
}

impl RequireImprovementError {
    /// One line: how many cells failed and the rule (the cells are in [`Self::failures`]).
    pub fn summary(&self) -> String {
        format!(
            "--require-improvement failed in {}: not every variant is better than the baseline on `final` (Holm-adjusted one-sided p < {}, A12 >= {REQUIRED_A12})",
            crate::support::progress::plural(self.failures.len(), "cell"),
            self.alpha
        )
    }
}

impl CompareReport {
    /// The `--require-improvement` rule, whatever `options.require_improvement` says: in every
    /// cell, every variant must be `better` than the baseline on `final` (Holm-adjusted one-sided
    /// p < α and smaller median) with A12 ≥ 0.71. Unmatched variant cells fail, and so does a
    /// report without any `final` comparison.
    pub fn check_require_improvement(&self) -> std::result::Result<(), RequireImprovementError> {
        let alpha = self.options.alpha;
        let mut failures = Vec::new();
        let finals: Vec<&ComparisonRow> = self
            .rows
            .iter()
            .filter(|r| r.metric == Metric::Final)
            .collect();
        if finals.is_empty() {
            failures.push("no comparison on the metric `final` in the report".to_owned());
        }
        for r in finals {
            let mut reasons = Vec::new();
            if r.verdict != Verdict::Better {
                reasons.push(format!(
                    "verdict {} (p_holm = {}, median {} vs {})",
                    r.verdict,
                    render::fmt_p(r.p_holm),
                    render::fmt_median(r, r.median_variant),
                    render::fmt_median(r, r.median_baseline)
                ));
            }
            if r.a12.is_nan() || r.a12 < REQUIRED_A12 {
                reasons.push(format!("A12 = {:.3} < {REQUIRED_A12}", r.a12));
            }
            if !reasons.is_empty() {
                failures.push(format!(
                    "{} / {} / {} vs {}: {}",
                    r.scenario,
                    r.variant,
                    r.cell,
                    r.baseline,
                    reasons.join("; ")
                ));
            }
        }
        for u in &self.unmatched {
            failures.push(format!(
                "{} / {} / {}: no matching `{}` cell",
                u.scenario, u.variant, u.cell, self.options.baseline
            ));
        }
        if failures.is_empty() {
            Ok(())
        } else {
            Err(RequireImprovementError { alpha, failures })
        }
    }

    /// [`Self::check_require_improvement`] if `options.require_improvement` is set, else `Ok`.
    /// [`compare`] never fails on the rule itself, so the caller can print the table first.
    pub fn enforce(&self) -> std::result::Result<(), RequireImprovementError> {
        if self.options.require_improvement {
            self.check_require_improvement()
        } else {
            Ok(())
        }
    }
}

/// The report's file name without extension: `comparison` for the default three metrics in their
/// order, else `comparison-<metric>-…` (`comparison-success`, …), so that a report of another
/// selection never replaces the committed `comparison.csv`.
pub fn report_stem(metrics: &[Metric]) -> String {
    if metrics == Metric::ALL {
        "comparison".to_string()
    } else {
        let names: Vec<&str> = metrics.iter().map(|m| m.name()).collect();
        format!("comparison-{}", names.join("-"))
    }
}

/// `stem.extension`, keeping any dots of the stem (`out/report.v2` → `out/report.v2.csv`).
fn with_suffix(stem: &Path, extension: &str) -> PathBuf {
    let mut name = stem.as_os_str().to_owned();
    name.push(".");
    name.push(extension);
    PathBuf::from(name)
}

/// Compares every variant with the baseline in the sweep folder `dir`; see the module docs.
/// Writes `dir/comparison.csv` and `dir/comparison.md` and returns the report.
pub fn compare(dir: &Path, options: &CompareOptions) -> Result<CompareReport> {
    if !(options.alpha > 0.0 && options.alpha < 1.0) {
        bail!(
            "alpha must be strictly between 0 and 1, got {}",
            options.alpha
        );
    }
    // Checked first: without runs.csv nothing below applies, not even the note about
    // convergence.csv (which once was the first line of this failure).
    let runs_csv = dir.join("runs.csv");
    if !runs_csv.is_file() {
        return Err(crate::support::error::input(format!(
            "{}: holds no runs.csv, so it is not a sweep folder (acs3d sweep or merge writes one)",
            dir.display()
        )));
    }
    let mut options = options.clone();
    let convergence = dir.join("convergence.csv");
    // The default selection narrowed to `final` in a committed folder: a report the user did not
    // ask for, over a smaller Holm family than the committed one, so it is printed, not written
    // (it once left an untracked comparison-final.* beside the committed report).
    let narrowed = options.metrics.is_empty() && !convergence.is_file();
    if options.metrics.is_empty() {
        options.metrics = if narrowed {
            vec![Metric::Final]
        } else {
            Metric::ALL.to_vec()
        };
    }
    let mut metrics = Vec::new();
    for m in &options.metrics {
        if !metrics.contains(m) {
            metrics.push(*m);
        }
    }
    options.metrics = metrics;

    let need_status = options.metrics.contains(&Metric::Success);
    if let Some(m) = options.metrics.iter().find(|m| m.is_turning()) {
        let header = crate::tables::rows::runs_header_of(&runs_csv)?;
        let missing = crate::tables::rows::TURNING_COLUMNS
            .iter()
            .find(|c| !header.iter().any(|h| h == *c));
        if let Some(column) = missing {
            return Err(crate::support::error::input(format!(
                "{}: no column `{column}`, which the metric {m} needs: runs.csv has the turning columns when its experiment says `turning = true` or has a turn-limited scenario (docs/tables.md)",
                runs_csv.display()
            )));
        }
    }
    let mut runs = load::read_runs(&runs_csv, need_status)?;
    if options
        .metrics
        .iter()
        .any(|m| matches!(m, Metric::Hit1 | Metric::Auc))
    {
        if !convergence.is_file() {
            return Err(crate::support::error::input(format!(
                "{}: not found; hit1 and auc need it (it is not committed: re-run the sweep, or --metric final)",
                convergence.display()
            )));
        }
        load::read_convergence(&convergence, &mut runs)?;
    }
    let groups = matching::group_runs(&runs);
    if !groups.iter().any(|g| g.variant == options.baseline) {
        return Err(crate::support::error::input(format!(
            "{}: no run of the baseline variant `{}`",
            dir.join("runs.csv").display(),
            options.baseline
        )));
    }

    let mut rows = Vec::new();
    let mut unmatched = Vec::new();
    for g in groups.iter().filter(|g| g.variant != options.baseline) {
        let matches: Vec<&matching::Group> = groups
            .iter()
            .filter(|b| b.variant == options.baseline && b.scenario == g.scenario)
            .filter(|b| match options.matching {
                Matching::Parameters => matching::parameters_match_with(
                    matching::group_params(&runs, g),
                    &g.cell,
                    matching::group_params(&runs, b),
                    &b.cell,
                ),
                Matching::Cell => g.cell == b.cell,
            })
            .collect();
        if matches.is_empty() {
            unmatched.push(UnmatchedCell {
                scenario: g.scenario.clone(),
                variant: g.variant.clone(),
                cell: g.cell.clone(),
            });
            continue;
        }
        for b in &matches {
            let baseline = if matches.len() == 1 {
                options.baseline.clone()
            } else {
                format!("{}@{}", options.baseline, b.cell)
            };
            for &metric in &options.metrics {
                let row = stats::compare_groups(&runs, g, b, baseline.clone(), metric, &options)?;
                rows.extend(row);
            }
        }
    }

    stats::apply_holm(&mut rows, options.alpha)?;

    let markdown = render::markdown(&rows, &unmatched, &options);
    if narrowed {
        render::note_narrowed(dir, &convergence, rows.len(), options.report.is_some());
    }
    let stem = match &options.report {
        Some(stem) => Some(stem.clone()),
        None if narrowed => None,
        None => Some(dir.join(report_stem(&options.metrics))),
    };
    if let Some(stem) = stem {
        write_atomic(&with_suffix(&stem, "csv"), &render::csv(&rows)?)?;
        write_atomic(&with_suffix(&stem, "md"), markdown.as_bytes())?;
    }
    Ok(CompareReport {
        rows,
        unmatched,
        markdown,
        options,
    })
}
