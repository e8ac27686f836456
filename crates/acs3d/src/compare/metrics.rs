//! The value of a metric for one run, and whether that value is censored.

use super::Metric;
use super::load::Run;

/// Value of `metric` for `run`, and whether it is censored.
pub(super) fn metric_value(run: &Run, metric: Metric) -> (f64, bool) {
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
