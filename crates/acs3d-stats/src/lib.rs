//! Small, self-contained statistics for comparing colonies: Mann-Whitney U, Vargha-Delaney A12,
//! a seeded bootstrap of the median difference, Holm's correction, descriptive statistics, and the
//! racing tests (Friedman with Conover's post-hoc, Wilcoxon signed-rank, paired t) with the
//! chi-squared and t distributions they need; and the anytime statistics of runs against targets
//! (ERT with its bootstrap range by simulated restarts, runtime ECDFs).
//!
//! Everything here is a pure function of its inputs (no I/O, no global state). The conventions
//! follow scipy / numpy / statsmodels, so results can be checked against them: see
//! `scripts/stats_reference.py` and `tests/data/` for the reference values the tests use.

pub mod bootstrap;
pub mod descriptive;
pub mod effect;
pub mod error;
pub mod ert;
pub mod friedman;
pub mod holm;
pub mod mannwhitney;
pub mod normal;
pub mod paired;
pub mod special;

pub use bootstrap::{BootstrapConfig, Interval, bootstrap_median_difference};
pub use descriptive::{Quartiles, iqr, mean, median, quantile, quartiles, sd};
pub use effect::{a12, a12_smaller};
pub use error::{Result, StatsError};
pub use ert::{Outcome, ecdf_share, ert, ert_range, log_precision_share, simulated_restarts};
pub use friedman::{Friedman, RaceStep, friedman, friedman_race_step};
pub use holm::holm;
pub use mannwhitney::{
    Alternative, MannWhitney, Method, mann_whitney_u, mann_whitney_u_with, u_statistic,
};
pub use paired::{Adjust, PairedT, SignedRank, paired_t_test, t_race_step, wilcoxon_signed_rank};
