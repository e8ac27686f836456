//! `comparison.csv` and `comparison.md` from one column table.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Result, anyhow};

use super::{CompareOptions, ComparisonRow, Metric, UnmatchedCell};
use crate::support::digits::{BASE_DIGITS, distinct_digits, significant};

/// The text of one cell of a row.
type Text = fn(&ComparisonRow) -> String;

/// A column of `comparison.md`: header, right-aligned (numbers), cell text.
#[derive(Clone, Copy)]
struct Shown(&'static str, bool, Text);

/// One column of `comparison.csv`, and the Markdown column it is shown in, if any (several CSV
/// columns share one Markdown column: `n`, `median (IQR)`, the interval).
pub struct Column {
    /// The CSV header.
    pub name: &'static str,
    csv: Text,
    markdown: Option<Shown>,
}

const fn col(name: &'static str, csv: Text, markdown: Option<Shown>) -> Column {
    Column {
        name,
        csv,
        markdown,
    }
}

/// The report's columns, in order: both files are rendered from this table.
pub const COLUMNS: [Column; 17] = [
    col(
        "scenario",
        |r| r.scenario.clone(),
        Some(Shown("scenario", false, |r| r.scenario.clone())),
    ),
    col(
        "cell",
        |r| r.cell.clone(),
        Some(Shown("cell", false, |r| r.cell.clone())),
    ),
    col(
        "metric",
        |r| r.metric.name().to_owned(),
        Some(Shown("metric", false, |r| {
            if r.unit.is_empty() {
                r.metric.name().to_owned()
            } else {
                format!("{} ({})", r.metric.name(), r.unit)
            }
        })),
    ),
    col(
        "variant",
        |r| r.variant.clone(),
        Some(Shown("variant", false, |r| r.variant.clone())),
    ),
    col(
        "baseline",
        |r| r.baseline.clone(),
        Some(Shown("baseline", false, |r| r.baseline.clone())),
    ),
    col(
        "n_variant",
        |r| r.n_variant.to_string(),
        Some(Shown("n", true, |r| {
            format!("{}/{}", r.n_variant, r.n_baseline)
        })),
    ),
    col("n_baseline", |r| r.n_baseline.to_string(), None),
    col(
        "median_variant",
        |r| r.median_variant.to_string(),
        Some(Shown("median (IQR) variant", true, |r| {
            if r.metric == Metric::Success {
                format!(
                    "{} ({}/{})",
                    fmt_median(r, r.median_variant),
                    r.successes_variant,
                    r.n_variant
                )
            } else {
                format!(
                    "{} ({})",
                    fmt_median(r, r.median_variant),
                    fmt_num(r.iqr_variant)
                )
            }
        })),
    ),
    col(
        "median_baseline",
        |r| r.median_baseline.to_string(),
        Some(Shown("median (IQR) baseline", true, |r| {
            if r.metric == Metric::Success {
                format!(
                    "{} ({}/{})",
                    fmt_median(r, r.median_baseline),
                    r.successes_baseline,
                    r.n_baseline
                )
            } else {
                format!(
                    "{} ({})",
                    fmt_median(r, r.median_baseline),
                    fmt_num(r.iqr_baseline)
                )
            }
        })),
    ),
    col(
        "u",
        |r| r.u.map_or(String::new(), |u| u.to_string()),
        Some(Shown("U", true, |r| r.u.map_or(String::new(), fmt_num))),
    ),
    col(
        "p_two_sided",
        |r| r.p_two_sided.to_string(),
        Some(Shown("p two-sided", true, |r| fmt_p(r.p_two_sided))),
    ),
    col(
        "p_one_sided",
        |r| r.p_one_sided.to_string(),
        Some(Shown("p one-sided", true, |r| fmt_p(r.p_one_sided))),
    ),
    col(
        "p_holm",
        |r| r.p_holm.to_string(),
        Some(Shown("p Holm", true, |r| fmt_p(r.p_holm))),
    ),
    col(
        "a12",
        |r| r.a12.to_string(),
        Some(Shown("A12", true, |r| format!("{:.3}", r.a12))),
    ),
    col(
        "ci_low",
        |r| r.ci_low.to_string(),
        Some(Shown("95% CI of median diff", true, |r| {
            format!("[{}, {}]", fmt_num(r.ci_low), fmt_num(r.ci_high))
        })),
    ),
    col("ci_high", |r| r.ci_high.to_string(), None),
    col(
        "verdict",
        |r| r.verdict.as_str().to_owned(),
        Some(Shown("verdict", false, |r| r.verdict.as_str().to_owned())),
    ),
];

/// The columns of `comparison.csv`, in order.
pub const COMPARISON_COLUMNS: [&str; COLUMNS.len()] = {
    let mut names = [""; COLUMNS.len()];
    let mut i = 0;
    while i < COLUMNS.len() {
        names[i] = COLUMNS[i].name;
        i += 1;
    }
    names
};

/// `comparison.csv`.
pub(super) fn csv(rows: &[ComparisonRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COMPARISON_COLUMNS)?;
    for r in rows {
        w.write_record(COLUMNS.iter().map(|c| (c.csv)(r)))?;
    }
    w.into_inner().map_err(|e| anyhow!("cannot write CSV: {e}"))
}

/// p-values: scientific notation, 3 significant digits.
pub(super) fn fmt_p(p: f64) -> String {
    if p.is_finite() {
        format!("{p:.2e}")
    } else {
        p.to_string()
    }
}

/// Other numbers: 4 significant digits, trailing zeros dropped; scientific when very large or small.
pub(super) fn fmt_num(x: f64) -> String {
    significant(x, BASE_DIGITS)
}

/// One of a row's two medians, with the digits that print the two apart when they differ
/// (`149.840` against `149.839`, where 4 digits showed `149.8` twice).
pub(super) fn fmt_median(r: &ComparisonRow, x: f64) -> String {
    significant(x, distinct_digits(&[r.median_variant, r.median_baseline]))
}

/// `comparison.md`.
pub(super) fn markdown(
    rows: &[ComparisonRow],
    unmatched: &[UnmatchedCell],
    options: &CompareOptions,
) -> String {
    let shown: Vec<_> = COLUMNS.iter().filter_map(|c| c.markdown).collect();
    let header: Vec<&str> = shown.iter().map(|c| c.0).collect();
    let right: Vec<bool> = shown.iter().map(|c| c.1).collect();
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| shown.iter().map(|c| (c.2)(r)).collect())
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
    let success = options.metrics.contains(&Metric::Success);
    let (test, direction) = if success {
        (
            "Mann-Whitney U (variant first), one-sided: variant smaller; `success`: Fisher's exact \
             test, one-sided: variant succeeds more often.",
            "Smaller is better for every metric but `success`.",
        )
    } else {
        (
            "Mann-Whitney U (variant first), one-sided: variant smaller.",
            "Smaller is better for every metric.",
        )
    };
    let mut out = format!(
        "# Comparison with `{}`\n\n{test} Holm over all {} comparisons, α = {}. \
         A12 = P(variant better than baseline). {direction}\n\n",
        options.baseline,
        rows.len(),
        options.alpha
    );
    out.push_str(&fmt_row(
        &header.iter().map(|h| (*h).to_owned()).collect::<Vec<_>>(),
    ));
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
        "\n`final`: final best cost, in the scenario's unit (no path = inf). `hit1`: first iteration within 1 % of the \
         optimum; runs that never get there count as the iteration budget. `auc`: sum over \
         iterations of the relative gap.\n",
    );
    if success {
        out.push_str(
            "`success`: share of runs that found a path (status ok), shown as share (ok/n); its \
             A12 is that of the 0/1 outcomes, (1 + share difference) / 2, its interval that of \
             the share difference; no U.\n",
        );
    }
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

/// The note of a default selection narrowed to `final` (no convergence.csv): what is compared,
/// how its Holm family of `tests` differs from the committed report's, and whether the report is
/// written (only when asked, with `--out`).
pub(super) fn note_narrowed(dir: &Path, convergence: &Path, tests: usize, asked: bool) {
    let committed = super::with_suffix(&dir.join(super::report_stem(&Metric::ALL)), "csv");
    let family = match std::fs::read_to_string(&committed) {
        Ok(text) => format!(
            " where {} ran over {}, so p_holm and verdicts can differ from it",
            committed.display(),
            text.lines().skip(1).filter(|l| !l.is_empty()).count()
        ),
        Err(_) => String::new(),
    };
    let written = if asked {
        "written to --out"
    } else {
        "printed, not written (--out FILE or --metric final writes it)"
    };
    crate::support::progress::note(format_args!(
        "acs3d: {} is absent (it is not committed): comparing `final` only, from runs.csv; Holm's correction runs over these {tests} tests{family}; this report is {written}",
        convergence.display()
    ));
}

#[cfg(test)]
mod tests {
    use super::super::Verdict;
    use super::*;

    fn row(median_variant: f64, median_baseline: f64) -> ComparisonRow {
        ComparisonRow {
            scenario: "salish-sea".into(),
            cell: "default".into(),
            metric: Metric::Final,
            variant: "improved".into(),
            baseline: "basic".into(),
            baseline_cell: "default".into(),
            n_variant: 30,
            n_baseline: 30,
            successes_variant: 30,
            successes_baseline: 30,
            median_variant,
            median_baseline,
            iqr_variant: 0.3955,
            iqr_baseline: 1.647e-4,
            censored_variant: 0,
            censored_baseline: 0,
            u: Some(830.5),
            p_two_sided: 1.9e-8,
            p_one_sided: 1.0,
            p_holm: 1.0,
            p_one_sided_worse: 1e-8,
            p_holm_worse: 3e-8,
            a12: 0.077,
            ci_low: 3.674e-4,
            ci_high: 0.3956,
            verdict: Verdict::Worse,
            unit: "km".into(),
        }
    }

    #[test]
    fn the_metric_column_names_the_unit_of_a_cost() {
        let md = markdown(&[row(150.0, 149.0)], &[], &CompareOptions::default());
        assert!(md.contains("| final (km) |"), "{md}");
        let none = ComparisonRow {
            unit: String::new(),
            ..row(150.0, 149.0)
        };
        let md = markdown(&[none], &[], &CompareOptions::default());
        assert!(md.contains("| final  |") && !md.contains("final ("), "{md}");
    }

    /// The median cells of one row of `comparison.md`.
    fn medians(r: ComparisonRow) -> (String, String) {
        let md = markdown(&[r], &[], &CompareOptions::default());
        let line = md
            .lines()
            .find(|l| l.starts_with("| salish-sea"))
            .expect("the row");
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        (cells[7].to_owned(), cells[8].to_owned())
    }

    #[test]
    fn medians_that_differ_print_apart() {
        // results/real: once "149.8 (0.3955)" against "149.8 (1.647e-4)".
        let (v, b) = medians(row(149.83979077769726, 149.83895757613413));
        assert_eq!(v, "149.840 (0.3955)");
        assert_eq!(b, "149.839 (1.647e-4)");
    }

    #[test]
    fn medians_apart_at_four_digits_print_as_before() {
        let (v, b) = medians(row(98.30, 98.13));
        assert_eq!(
            (v.as_str(), b.as_str()),
            ("98.3 (0.3955)", "98.13 (1.647e-4)")
        );
        let (v, b) = medians(row(98.13, 98.13));
        assert_eq!(v.split(' ').next(), b.split(' ').next());
    }
}
