//! Small, self-contained statistics for comparing colonies: Mann-Whitney U, Vargha-Delaney A12,
//! Fisher's exact test of a 2×2 table, a seeded bootstrap of the median (or mean) difference,
//! Holm's correction, descriptive statistics, and the
//! racing tests (Friedman with Conover's post-hoc, Wilcoxon signed-rank, paired t) with the
//! chi-squared and t distributions they need; and the anytime statistics of runs against targets
//! (ERT with its bootstrap range by simulated restarts, runtime ECDFs).
//!
//! Everything here is a pure function of its inputs (no I/O, no global state). The conventions
//! follow scipy / numpy / statsmodels, so results can be checked against them: see
//! `scripts/stats_reference.py` and `tests/data/` for the reference values the tests use.
//!
//! Layers, lowest first (a module names only modules of its own layer or below;
//! `scripts/check-layers.py`, run by `make lint`, checks it):
//! 1. `error`, `special`: the error type; the special functions (gamma, beta, the t and χ²
//!    distributions)
//! 2. `descriptive`, `normal`, `holm`: sample summaries and ranks' building blocks, the normal
//!    distribution, Holm's correction
//! 3. `mannwhitney`, `effect`, `bootstrap`, `friedman`, `fisher`: the two-sample and block tests,
//!    A12, the seeded bootstrap, Fisher's exact test (its `Alternative` is Mann-Whitney's)
//! 4. `ert`: expected running time, its simulated-restart range and the runtime ECDF
//! 5. `paired`: the paired tests (signed-rank, paired t)
//! 6. `race`: a race's elimination step (F-race, t-race), built on the tests below it

pub mod bootstrap;
pub mod descriptive;
pub mod effect;
pub mod error;
pub mod ert;
pub mod fisher;
pub mod friedman;
pub mod holm;
pub mod mannwhitney;
pub mod normal;
pub mod paired;
pub mod race;
pub mod special;

pub use bootstrap::{
    BootstrapConfig, Interval, bootstrap_mean_difference, bootstrap_median_difference,
};
pub use descriptive::{Quartiles, iqr, mean, median, quantile, quartiles, sd};
pub use effect::{a12, a12_smaller};
pub use error::{Result, StatsError};
pub use ert::{Outcome, ecdf_share, ert, ert_range, log_precision_share, simulated_restarts};
pub use fisher::{FisherExact, fisher_exact};
pub use friedman::{Friedman, friedman};
pub use holm::holm;
pub use mannwhitney::{
    Alternative, MannWhitney, Method, mann_whitney_u, mann_whitney_u_with, u_statistic,
};
pub use paired::{PairedT, SignedRank, paired_t_test, wilcoxon_signed_rank};
pub use race::{Adjust, RaceStep, friedman_race_step, t_race_step};
