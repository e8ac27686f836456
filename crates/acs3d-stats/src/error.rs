//! The error type shared by every function of this crate.

use thiserror::Error;

/// Why a statistic could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// A sample that must hold at least one value is empty.
    #[error("sample `{name}` is empty")]
    EmptySample {
        /// Which argument (`x`, `y`, `p`, ...).
        name: &'static str,
    },
    /// A sample holds a NaN.
    #[error("sample `{name}` holds NaN at index {index}")]
    NaN {
        /// Which argument.
        name: &'static str,
        /// Index of the first NaN.
        index: usize,
    },
    /// Fewer values than the statistic needs (e.g. a standard deviation of one value).
    #[error("sample `{name}` has {got} values, at least {needed} are needed")]
    TooFewValues {
        /// Which argument.
        name: &'static str,
        /// Values needed.
        needed: usize,
        /// Values given.
        got: usize,
    },
    /// A probability (p-value or quantile) outside `[0, 1]`.
    #[error("`{name}` = {value} is not a probability in [0, 1]")]
    InvalidProbability {
        /// Which argument.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A confidence level not strictly between 0 and 1.
    #[error("confidence level {0} is not strictly between 0 and 1")]
    InvalidLevel(f64),
    /// A bootstrap with zero resamples.
    #[error("a bootstrap needs at least one resample")]
    NoResamples,
    /// A row of a matrix (or the second of two paired samples) whose length differs from the first.
    #[error("row {row} has {got} values, the first has {expected}")]
    Ragged {
        /// Index of the offending row.
        row: usize,
        /// Length of the first row.
        expected: usize,
        /// Length of the offending row.
        got: usize,
    },
    /// The exact Mann-Whitney distribution was requested for samples too large to tabulate.
    #[error(
        "the exact Mann-Whitney U distribution for n1 = {n1}, n2 = {n2} is too large to compute"
    )]
    ExactTooLarge {
        /// Size of the first sample.
        n1: usize,
        /// Size of the second sample.
        n2: usize,
    },
    /// A contingency table whose total is too large for an exact test.
    #[error("the table's total exceeds {max}, too large for an exact test")]
    TableTooLarge {
        /// The largest total accepted.
        max: u64,
    },
}

/// Result alias for this crate.
pub type Result<T> = std::result::Result<T, StatsError>;

/// Checks that `values` is non-empty and free of NaN.
pub(crate) fn check_sample(name: &'static str, values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(StatsError::EmptySample { name });
    }
    if let Some(index) = values.iter().position(|v| v.is_nan()) {
        return Err(StatsError::NaN { name, index });
    }
    Ok(())
}
