//! `acs3d compare`: every variant against the baseline, per scenario × cell, over the seeds.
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
//! # Metrics (smaller is better for all three)
//! * `final`: `best` of `runs.csv`; a run without a path (`status = no_path`) counts as `+∞`.
//! * `hit1`: the first `iteration` at which `best_so_far ≤ 1.01 × optimum`. A run that never gets
//!   there is censored and counts as its `iterations` budget, one more than the last possible
//!   iteration index: censored runs tie with each other and rank after every run that hit.
//! * `auc`: `Σ_t (best_so_far_t − optimum) / optimum` over the run's rows of `convergence.csv`;
//!   an iteration with no best-so-far yet counts as the largest gap seen in that run (the first
//!   one, since the best-so-far only improves); a run that never has a best-so-far counts as `+∞`.
//!
//! # Statistics of one comparison
//! `n`, median and IQR of each side (numpy's linear quartiles); the Mann-Whitney U of the variant
//! (scipy's `U1`, variant first) with the two-sided p and the one-sided p for "variant smaller";
//! A12 as the probability that the variant is better (smaller) than the baseline, ties counting
//! one half; a seeded percentile bootstrap 95 % interval (2000 resamples) of
//! `median(variant) − median(baseline)`, its seed derived from [`CompareOptions::bootstrap_seed`]
//! and the comparison's names so it does not depend on the other rows.
//!
//! Holm's correction runs over **every** comparison in the report (all scenarios, cells, variants
//! and metrics), on the one-sided "smaller" p-values (`p_holm`), and separately on the one-sided
//! "larger" p-values. The verdict is `better` when `p_holm < α` and
//! `median_variant < median_baseline`; `worse` when the Holm-adjusted "larger" p is `< α` and
//! `median_variant > median_baseline`; else `no significant difference`.

use std::collections::HashMap;
use std::fmt::{self, Write as _};
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use acs3d_stats::{
    Alternative, BootstrapConfig, a12_smaller, bootstrap_median_difference, holm, mann_whitney_u,
    quartiles,
};
use anyhow::{Context, Result, anyhow, bail};

/// The parameter columns of `runs.csv` that a variant cell must share with its baseline cell
/// (those for which both have a value): the sweep's grid axes.
pub fn match_columns() -> Vec<&'static str> {
    crate::registry::axis_names()
}

/// Default seed of the bootstrap intervals.
pub const DEFAULT_BOOTSTRAP_SEED: u64 = 0x5EED_AC53_D000_0001;

/// The A12 (probability that the variant is better) that `--require-improvement` asks for:
/// Vargha & Delaney's "large" effect.
pub const REQUIRED_A12: f64 = 0.71;

/// Relative distance to the optimum that counts as a hit for [`Metric::Hit1`].
pub const HIT_TOLERANCE: f64 = 0.01;

/// A per-run quantity to compare; smaller is better for all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Metric {
    /// Final best cost (`best` of `runs.csv`).
    #[value(name = "final")]
    Final,
    /// First iteration within 1 % of the optimum (censored runs rank last).
    #[value(name = "hit1")]
    Hit1,
    /// Area under the relative gap curve.
    #[value(name = "auc")]
    Auc,
}

impl Metric {
    /// All metrics, in report order.
    pub const ALL: [Metric; 3] = [Metric::Final, Metric::Hit1, Metric::Auc];

    /// The name used on the command line and in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Final => "final",
            Metric::Hit1 => "hit1",
            Metric::Auc => "auc",
        }
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Metric {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| anyhow!("unknown metric `{s}` (expected final, hit1 or auc)"))
    }
}

/// Settings of [`compare`].
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// The variant every other variant is compared with (default `basic`).
    pub baseline: String,
    /// Metrics to compare (default all three; an empty list means all three).
    pub metrics: Vec<Metric>,
    /// Significance level for the Holm-adjusted p-values (default 0.05).
    pub alpha: f64,
    /// Whether the caller wants [`CompareReport::enforce`] to apply the improvement rule.
    pub require_improvement: bool,
    /// Seed of the bootstrap intervals.
    pub bootstrap_seed: u64,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            baseline: "basic".to_owned(),
            metrics: Metric::ALL.to_vec(),
            alpha: 0.05,
            require_improvement: false,
            bootstrap_seed: DEFAULT_BOOTSTRAP_SEED,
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
    /// Median of the variant.
    pub median_variant: f64,
    /// Median of the baseline.
    pub median_baseline: f64,
    /// Interquartile range of the variant.
    pub iqr_variant: f64,
    /// Interquartile range of the baseline.
    pub iqr_baseline: f64,
    /// Censored runs of the variant (no hit for `hit1`, no path / no curve otherwise).
    pub censored_variant: usize,
    /// Censored runs of the baseline.
    pub censored_baseline: usize,
    /// Mann-Whitney U of the variant (scipy's `U1` with the variant as the first sample).
    pub u: f64,
    /// Two-sided Mann-Whitney p.
    pub p_two_sided: f64,
    /// One-sided p for "the variant is smaller (better)".
    pub p_one_sided: f64,
    /// Holm-adjusted `p_one_sided` over every comparison of the report.
    pub p_holm: f64,
    /// One-sided p for "the variant is larger (worse)".
    pub p_one_sided_worse: f64,
    /// Holm-adjusted `p_one_sided_worse` over every comparison of the report.
    pub p_holm_worse: f64,
    /// Probability that the variant is better (smaller) than the baseline, ties counting 1/2.
    pub a12: f64,
    /// Lower end of the bootstrap 95 % interval of `median_variant − median_baseline`.
    pub ci_low: f64,
    /// Upper end of that interval.
    pub ci_high: f64,
    /// The verdict.
    pub verdict: Verdict,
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
                    fmt_p(r.p_holm),
                    fmt_num(r.median_variant),
                    fmt_num(r.median_baseline)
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

/// The columns of `comparison.csv`, in order.
pub const COMPARISON_COLUMNS: [&str; 17] = [
    "scenario",
    "cell",
    "metric",
    "variant",
    "baseline",
    "n_variant",
    "n_baseline",
    "median_variant",
    "median_baseline",
    "u",
    "p_two_sided",
    "p_one_sided",
    "p_holm",
    "a12",
    "ci_low",
    "ci_high",
    "verdict",
];

/// Compares every variant with the baseline in the sweep folder `dir`; see the module docs.
/// Writes `dir/comparison.csv` and `dir/comparison.md` and returns the report.
pub fn compare(dir: &Path, options: &CompareOptions) -> Result<CompareReport> {
    if !(options.alpha > 0.0 && options.alpha < 1.0) {
        bail!(
            "alpha must be strictly between 0 and 1, got {}",
            options.alpha
        );
    }
    let mut options = options.clone();
    if options.metrics.is_empty() {
        options.metrics = Metric::ALL.to_vec();
    }
    let mut metrics = Vec::new();
    for m in &options.metrics {
        if !metrics.contains(m) {
            metrics.push(*m);
        }
    }
    options.metrics = metrics;

    let mut runs = read_runs(&dir.join("runs.csv"))?;
    if options
        .metrics
        .iter()
        .any(|m| matches!(m, Metric::Hit1 | Metric::Auc))
    {
        read_convergence(&dir.join("convergence.csv"), &mut runs)?;
    }
    let groups = group_runs(&runs);
    if !groups.iter().any(|g| g.variant == options.baseline) {
        return Err(crate::error::input(format!(
            "{}: no run of the baseline variant `{}`",
            dir.join("runs.csv").display(),
            options.baseline
        )));
    }

    let mut rows = Vec::new();
    let mut unmatched = Vec::new();
    for g in groups.iter().filter(|g| g.variant != options.baseline) {
        let matches: Vec<&Group> = groups
            .iter()
            .filter(|b| b.variant == options.baseline && b.scenario == g.scenario)
            .filter(|b| {
                parameters_match_with(group_params(&runs, g), &g.cell, group_params(&runs, b))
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
                rows.push(compare_groups(
                    &runs,
                    g,
                    b,
                    baseline.clone(),
                    metric,
                    &options,
                )?);
            }
        }
    }

    let p_less: Vec<f64> = rows.iter().map(|r| r.p_one_sided).collect();
    let p_greater: Vec<f64> = rows.iter().map(|r| r.p_one_sided_worse).collect();
    let holm_less = holm(&p_less)?;
    let holm_greater = holm(&p_greater)?;
    for ((r, hl), hg) in rows.iter_mut().zip(holm_less).zip(holm_greater) {
        r.p_holm = hl;
        r.p_holm_worse = hg;
        r.verdict = if hl < options.alpha && r.median_variant < r.median_baseline {
            Verdict::Better
        } else if hg < options.alpha && r.median_variant > r.median_baseline {
            Verdict::Worse
        } else {
            Verdict::NoSignificantDifference
        };
    }

    let markdown = render_markdown(&rows, &unmatched, &options);
    write_atomically(&dir.join("comparison.csv"), &render_csv(&rows)?)?;
    write_atomically(&dir.join("comparison.md"), markdown.as_bytes())?;
    Ok(CompareReport {
        rows,
        unmatched,
        markdown,
        options,
    })
}

/// One row of `runs.csv` plus the per-run metrics from `convergence.csv`.
#[derive(Debug, Clone)]
struct Run {
    run_id: u64,
    scenario: String,
    variant: String,
    cell: String,
    params: Vec<String>,
    iterations: f64,
    best: Option<f64>,
    optimum: f64,
    hit1: Option<f64>,
    max_iteration: Option<f64>,
    gap_sum: f64,
    gap_max: Option<f64>,
    missing: u64,
}

struct Group {
    scenario: String,
    variant: String,
    cell: String,
    runs: Vec<usize>,
}

/// Column lookup by header name, with file-and-line error messages.
struct Columns {
    path: PathBuf,
    index: HashMap<String, usize>,
}

impl Columns {
    fn new(path: &Path, headers: &csv::StringRecord) -> Self {
        Self {
            path: path.to_owned(),
            index: headers
                .iter()
                .enumerate()
                .map(|(i, h)| (h.trim().to_owned(), i))
                .collect(),
        }
    }

    fn require(&self, name: &str) -> Result<usize> {
        self.index.get(name).copied().ok_or_else(|| {
            anyhow!(
                "{}: line 1: missing column `{name}` in the header",
                self.path.display()
            )
        })
    }

    fn field<'r>(&self, rec: &'r csv::StringRecord, col: usize) -> &'r str {
        rec.get(col).unwrap_or("").trim()
    }

    fn number(&self, rec: &csv::StringRecord, col: usize, name: &str) -> Result<Option<f64>> {
        let s = self.field(rec, col);
        if s.is_empty() {
            return Ok(None);
        }
        s.parse::<f64>().map(Some).map_err(|_| {
            anyhow!(
                "{}: line {}, column `{name}`: `{s}` is not a number",
                self.path.display(),
                line(rec)
            )
        })
    }

    fn required_number(&self, rec: &csv::StringRecord, col: usize, name: &str) -> Result<f64> {
        self.number(rec, col, name)?.ok_or_else(|| {
            anyhow!(
                "{}: line {}, column `{name}`: empty, a number is needed",
                self.path.display(),
                line(rec)
            )
        })
    }
}

fn line(rec: &csv::StringRecord) -> u64 {
    rec.position().map_or(0, |p| p.line())
}

fn open_csv(path: &Path) -> Result<(csv::Reader<File>, Columns)> {
    let file = File::open(path).with_context(|| format!("{}: cannot open", path.display()))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(file);
    let headers = reader
        .headers()
        .with_context(|| format!("{}: cannot read the header", path.display()))?
        .clone();
    let cols = Columns::new(path, &headers);
    Ok((reader, cols))
}

fn read_runs(path: &Path) -> Result<Vec<Run>> {
    let (mut reader, cols) = open_csv(path)?;
    let run_id = cols.require("run_id")?;
    let scenario = cols.require("scenario")?;
    let variant = cols.require("variant")?;
    let cell = cols.require("cell")?;
    let iterations = cols.require("iterations")?;
    let best = cols.require("best")?;
    let optimum = cols.require("optimum")?;
    let status = cols.require("status")?;
    let params: Vec<Option<usize>> = match_columns()
        .iter()
        .map(|c| cols.index.get(*c).copied())
        .collect();
    let mut runs = Vec::new();
    for rec in reader.records() {
        let rec = rec.with_context(|| format!("{}: malformed CSV", path.display()))?;
        let id = cols.required_number(&rec, run_id, "run_id")?;
        if id < 0.0 || id.fract() != 0.0 {
            bail!(
                "{}: line {}, column `run_id`: `{id}` is not a run index",
                path.display(),
                line(&rec)
            );
        }
        let status_value = cols.field(&rec, status);
        let best_value = cols.number(&rec, best, "best")?;
        runs.push(Run {
            run_id: id as u64,
            scenario: cols.field(&rec, scenario).to_owned(),
            variant: cols.field(&rec, variant).to_owned(),
            cell: cols.field(&rec, cell).to_owned(),
            params: params
                .iter()
                .map(|c| c.map_or(String::new(), |c| cols.field(&rec, c).to_owned()))
                .collect(),
            iterations: cols.required_number(&rec, iterations, "iterations")?,
            best: if status_value == "no_path" {
                None
            } else {
                best_value
            },
            optimum: cols.required_number(&rec, optimum, "optimum")?,
            hit1: None,
            max_iteration: None,
            gap_sum: 0.0,
            gap_max: None,
            missing: 0,
        });
    }
    if runs.is_empty() {
        bail!("{}: no runs", path.display());
    }
    Ok(runs)
}

fn read_convergence(path: &Path, runs: &mut [Run]) -> Result<()> {
    let by_id: HashMap<u64, usize> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| (r.run_id, i))
        .collect();
    let (mut reader, cols) = open_csv(path)?;
    let run_id = cols.require("run_id")?;
    let iteration = cols.require("iteration")?;
    let best_so_far = cols.require("best_so_far")?;
    let mut rec = csv::StringRecord::new();
    loop {
        let more = reader
            .read_record(&mut rec)
            .with_context(|| format!("{}: malformed CSV", path.display()))?;
        if !more {
            break;
        }
        let id = cols.required_number(&rec, run_id, "run_id")?;
        let Some(&i) = by_id.get(&(id as u64)) else {
            bail!(
                "{}: line {}, column `run_id`: run {id} is not in runs.csv",
                path.display(),
                line(&rec)
            );
        };
        let it = cols.required_number(&rec, iteration, "iteration")?;
        let bsf = cols.number(&rec, best_so_far, "best_so_far")?;
        let run = &mut runs[i];
        run.max_iteration = Some(run.max_iteration.map_or(it, |m: f64| m.max(it)));
        match bsf {
            None => run.missing += 1,
            Some(b) => {
                let gap = (b - run.optimum) / run.optimum;
                run.gap_sum += gap;
                run.gap_max = Some(run.gap_max.map_or(gap, |m: f64| m.max(gap)));
                if b <= (1.0 + HIT_TOLERANCE) * run.optimum {
                    run.hit1 = Some(run.hit1.map_or(it, |h: f64| h.min(it)));
                }
            }
        }
    }
    Ok(())
}

/// Groups by (scenario, variant, cell) in order of first appearance; runs in run-id order.
fn group_runs(runs: &[Run]) -> Vec<Group> {
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by_key(|&i| runs[i].run_id);
    let mut groups: Vec<Group> = Vec::new();
    let mut index: HashMap<(&str, &str, &str), usize> = HashMap::new();
    for i in order {
        let r = &runs[i];
        let key = (r.scenario.as_str(), r.variant.as_str(), r.cell.as_str());
        let g = *index.entry(key).or_insert_with(|| {
            groups.push(Group {
                scenario: r.scenario.clone(),
                variant: r.variant.clone(),
                cell: r.cell.clone(),
                runs: Vec::new(),
            });
            groups.len() - 1
        });
        groups[g].runs.push(i);
    }
    groups
}

/// The parameters of a group: those of its first run (runs of one cell share them).
fn group_params<'a>(runs: &'a [Run], g: &Group) -> &'a [String] {
    &runs[g.runs[0]].params
}

fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

fn cell_has_key(cell: &str, key: &str) -> bool {
    cell.split(';')
        .any(|kv| kv.split('=').next().is_some_and(|k| k.trim() == key))
}

/// Whether a variant group (parameters `vp`, cell `variant_cell`) matches a baseline group
/// (parameters `bp`), see the module docs.
fn parameters_match_with(vp: &[String], variant_cell: &str, bp: &[String]) -> bool {
    let columns = match_columns();
    let critical_t = columns.iter().position(|c| *c == "critical_t");
    let scheduled = critical_t.is_some_and(|i| !vp[i].is_empty());
    columns.iter().enumerate().all(|(i, name)| {
        // A parameter that does not apply to one side (t for a constant β, the ACS parameters
        // for the book program) is not compared.
        if bp[i].is_empty() || vp[i].is_empty() {
            return true;
        }
        if *name == "beta" && scheduled && !cell_has_key(variant_cell, "beta") {
            return true;
        }
        same_value(&vp[i], &bp[i])
    })
}

/// Value of `metric` for `run`, and whether it is censored.
fn metric_value(run: &Run, metric: Metric) -> (f64, bool) {
    match metric {
        Metric::Final => match run.best {
            Some(b) => (b, false),
            None => (f64::INFINITY, true),
        },
        Metric::Hit1 => match run.hit1 {
            Some(h) => (h, false),
            None => {
                let budget = run
                    .max_iteration
                    .map_or(run.iterations, |m| run.iterations.max(m + 1.0));
                (budget, true)
            }
        },
        Metric::Auc => match run.gap_max {
            Some(m) => (run.gap_sum + run.missing as f64 * m, false),
            None => (f64::INFINITY, true),
        },
    }
}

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

fn compare_groups(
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

fn render_csv(rows: &[ComparisonRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COMPARISON_COLUMNS)?;
    for r in rows {
        w.write_record([
            r.scenario.clone(),
            r.cell.clone(),
            r.metric.name().to_owned(),
            r.variant.clone(),
            r.baseline.clone(),
            r.n_variant.to_string(),
            r.n_baseline.to_string(),
            r.median_variant.to_string(),
            r.median_baseline.to_string(),
            r.u.to_string(),
            r.p_two_sided.to_string(),
            r.p_one_sided.to_string(),
            r.p_holm.to_string(),
            r.a12.to_string(),
            r.ci_low.to_string(),
            r.ci_high.to_string(),
            r.verdict.as_str().to_owned(),
        ])?;
    }
    w.into_inner().map_err(|e| anyhow!("cannot write CSV: {e}"))
}

/// p-values: scientific notation, 3 significant digits.
fn fmt_p(p: f64) -> String {
    if p.is_finite() {
        format!("{p:.2e}")
    } else {
        p.to_string()
    }
}

/// Other numbers: 4 significant digits, trailing zeros dropped; scientific when very large or small.
fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let e = x.abs().log10().floor() as i32;
    if !(-3..6).contains(&e) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - e).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn render_markdown(
    rows: &[ComparisonRow],
    unmatched: &[UnmatchedCell],
    options: &CompareOptions,
) -> String {
    let header = [
        "scenario",
        "cell",
        "metric",
        "variant",
        "baseline",
        "n",
        "median (IQR) variant",
        "median (IQR) baseline",
        "U",
        "p two-sided",
        "p one-sided",
        "p Holm",
        "A12",
        "95% CI of median diff",
        "verdict",
    ];
    // Right-align the numeric columns.
    let right = [
        false, false, false, false, false, true, true, true, true, true, true, true, true, true,
        false,
    ];
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.scenario.clone(),
                r.cell.clone(),
                r.metric.name().to_owned(),
                r.variant.clone(),
                r.baseline.clone(),
                format!("{}/{}", r.n_variant, r.n_baseline),
                format!("{} ({})", fmt_num(r.median_variant), fmt_num(r.iqr_variant)),
                format!(
                    "{} ({})",
                    fmt_num(r.median_baseline),
                    fmt_num(r.iqr_baseline)
                ),
                fmt_num(r.u),
                fmt_p(r.p_two_sided),
                fmt_p(r.p_one_sided),
                fmt_p(r.p_holm),
                format!("{:.3}", r.a12),
                format!("[{}, {}]", fmt_num(r.ci_low), fmt_num(r.ci_high)),
                r.verdict.as_str().to_owned(),
            ]
        })
        .collect();
    let widths: Vec<usize> = (0..header.len())
        .map(|c| {
            table
                .iter()
                .map(|row| row[c].chars().count())
                .chain(std::iter::once(header[c].chars().count()))
                .max()
                .unwrap_or(3)
                .max(3)
        })
        .collect();
    let fmt_row = |cells: &[String]| {
        let mut s = String::from("|");
        for (c, cell) in cells.iter().enumerate() {
            let pad = widths[c] - cell.chars().count();
            if right[c] {
                let _ = write!(s, " {}{} |", " ".repeat(pad), cell);
            } else {
                let _ = write!(s, " {}{} |", cell, " ".repeat(pad));
            }
        }
        s.push('\n');
        s
    };
    let mut out = format!(
        "# Comparison with `{}`\n\nMann-Whitney U (variant first), one-sided: variant smaller. \
         Holm over all {} comparisons, α = {}. A12 = P(variant better than baseline). \
         Smaller is better for every metric.\n\n",
        options.baseline,
        rows.len(),
        options.alpha
    );
    out.push_str(&fmt_row(&header.map(str::to_owned)));
    let mut rule = String::from("|");
    for (c, w) in widths.iter().enumerate() {
        if right[c] {
            let _ = write!(rule, " {}: |", "-".repeat(w - 1));
        } else {
            let _ = write!(rule, " {} |", "-".repeat(*w));
        }
    }
    rule.push('\n');
    out.push_str(&rule);
    for row in &table {
        out.push_str(&fmt_row(row));
    }
    out.push_str(
        "\n`final`: final best cost (no path = inf). `hit1`: first iteration within 1 % of the \
         optimum; runs that never get there count as the iteration budget. `auc`: sum over \
         iterations of the relative gap.\n",
    );
    let censored: usize = rows
        .iter()
        .map(|r| r.censored_variant + r.censored_baseline)
        .sum();
    if censored > 0 {
        let _ = writeln!(out, "Censored run values in the table: {censored}.");
    }
    if !unmatched.is_empty() {
        let _ = writeln!(out, "\nNo matching `{}` cell for:", options.baseline);
        for u in unmatched {
            let _ = writeln!(out, "- {} / {} / {}", u.scenario, u.variant, u.cell);
        }
    }
    out
}

/// Writes `bytes` to a temporary file next to `path`, syncs it and renames it over `path`.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> Result<()> {
        let mut f =
            File::create(&tmp).with_context(|| format!("{}: cannot create", tmp.display()))?;
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .with_context(|| format!("{}: cannot write", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("{}: cannot rename to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parameter columns (in [`match_columns`] order) with the given values, the rest empty.
    fn columns_with(values: &[(&str, &str)]) -> Vec<String> {
        match_columns()
            .iter()
            .map(|c| {
                values
                    .iter()
                    .find(|(k, _)| k == c)
                    .map_or(String::new(), |(_, v)| (*v).to_string())
            })
            .collect()
    }

    #[test]
    fn cells_that_differ_only_in_tau0_or_backward_share_do_not_match() {
        let base = [("ants", "20"), ("q0", "0.9"), ("tau0", "auto")];
        let baseline = columns_with(&base);
        assert!(parameters_match_with(
            &columns_with(&base),
            "default",
            &baseline
        ));
        let other_tau0 = columns_with(&[("ants", "20"), ("q0", "0.9"), ("tau0", "0.01")]);
        assert!(!parameters_match_with(&other_tau0, "tau0=0.01", &baseline));
        let a = columns_with(&[("ants", "20"), ("backward_share", "0.25")]);
        let b = columns_with(&[("ants", "20"), ("backward_share", "0.5")]);
        assert!(!parameters_match_with(&a, "backward_share=0.25", &b));
        // A start-only baseline has no backward share: it matches any two-ended cell.
        assert!(parameters_match_with(
            &a,
            "backward_share=0.25",
            &columns_with(&[("ants", "20")])
        ));
    }
}
