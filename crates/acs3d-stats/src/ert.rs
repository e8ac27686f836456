//! Anytime statistics of runs against a target (COCO's conventions): the expected running time
//! (ERT), its bootstrap range by simulated restarts, the runtime ECDF over (run, target) pairs,
//! and the continuous-target ECDF of IOHprofiler (the mean normalised log precision).
//!
//! A run is an [`Outcome`]: the evaluations it spent until it first reached the target (`hit`,
//! `None` if it never did) and its whole budget. Everything is a pure function of its inputs; the
//! bootstrap draws come from one `Xoshiro256PlusPlus::seed_from_u64(seed)` stream with Lemire's
//! exactly uniform indices (as [`crate::bootstrap`]), so a range is the same on every platform
//! and for any number of threads of the caller. The independent reference is
//! `scripts/anytime_reference.py` (its own Xoshiro256++ and numpy's quantiles), checked through
//! `acs3d anytime` in `crates/acs3d/tests/anytime.rs`.

use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::bootstrap::uniform_below;
use crate::descriptive::quantile_sorted;
use crate::error::{Result, StatsError};

/// One run against one target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Evaluations until the target was first reached (`None`: never within the budget).
    pub hit: Option<u64>,
    /// Evaluations the run spent in all.
    pub budget: u64,
}

impl Outcome {
    /// Evaluations the run spent on this target: until the hit, or the whole budget.
    pub fn spent(&self) -> u64 {
        self.hit.unwrap_or(self.budget)
    }
}

fn check_runs(runs: &[Outcome]) -> Result<()> {
    if runs.is_empty() {
        Err(StatsError::EmptySample { name: "runs" })
    } else {
        Ok(())
    }
}

/// Runs that reached the target.
pub fn successes(runs: &[Outcome]) -> usize {
    runs.iter().filter(|r| r.hit.is_some()).count()
}

/// COCO's expected running time: `ERT = (Σ_successful hit + Σ_unsuccessful budget) / #successes`,
/// the evaluations spent over all runs per success; `+∞` when no run reached the target.
pub fn ert(runs: &[Outcome]) -> Result<f64> {
    check_runs(runs)?;
    let s = successes(runs);
    if s == 0 {
        return Ok(f64::INFINITY);
    }
    // Summed in u128 so that no realistic budget overflows; one division at the end.
    let total: u128 = runs.iter().map(|r| u128::from(r.spent())).sum();
    Ok(total as f64 / s as f64)
}

/// `draws` simulated restarted runs (COCO's bootstrap of run lengths): draw runs uniformly with
/// replacement until one reached the target; the simulated run length is the budgets of the
/// unsuccessful draws plus the successful one's hit. Their mean tends to [`ert`]. Empty when no
/// run reached the target (a restart would never end).
pub fn simulated_restarts(runs: &[Outcome], draws: usize, seed: u64) -> Result<Vec<f64>> {
    check_runs(runs)?;
    if draws == 0 {
        return Err(StatsError::NoResamples);
    }
    if successes(runs) == 0 {
        return Ok(Vec::new());
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let n = runs.len() as u64;
    let mut lengths = Vec::with_capacity(draws);
    for _ in 0..draws {
        let mut length: u128 = 0;
        loop {
            let run = runs[uniform_below(&mut rng, n) as usize];
            match run.hit {
                Some(h) => {
                    length += u128::from(h);
                    break;
                }
                None => length += u128::from(run.budget),
            }
        }
        lengths.push(length as f64);
    }
    Ok(lengths)
}

/// The `low` and `high` quantiles (linear interpolation, numpy's default) of [`simulated_restarts`];
/// `None` when no run reached the target (the range is then `[∞, ∞]`).
pub fn ert_range(
    runs: &[Outcome],
    draws: usize,
    seed: u64,
    (low, high): (f64, f64),
) -> Result<Option<(f64, f64)>> {
    for (name, q) in [("low", low), ("high", high)] {
        if !(0.0..=1.0).contains(&q) {
            return Err(StatsError::InvalidProbability { name, value: q });
        }
    }
    let mut lengths = simulated_restarts(runs, draws, seed)?;
    if lengths.is_empty() {
        return Ok(None);
    }
    lengths.sort_by(f64::total_cmp);
    Ok(Some((
        quantile_sorted(&lengths, low),
        quantile_sorted(&lengths, high),
    )))
}

/// Runtime ECDF at `budget`: the share of (run, target) pairs whose first hit came within
/// `budget` evaluations, `#{hit ≤ budget} / #pairs`; pairs never solved stay in the denominator.
/// `hits` holds one entry per pair.
pub fn ecdf_share(hits: &[Option<u64>], budget: u64) -> Result<f64> {
    if hits.is_empty() {
        return Err(StatsError::EmptySample { name: "hits" });
    }
    let reached = hits
        .iter()
        .filter(|h| h.is_some_and(|e| e <= budget))
        .count();
    Ok(reached as f64 / hits.len() as f64)
}

/// IOHprofiler's continuous-target ECDF value of one run (iohinspector's `get_data_ecdf`, the
/// "eaf" column): `1 − clip((log10 y − log10 lb) / (log10 ub − log10 lb), 0, 1)` for the
/// best-so-far `y` (a gap; `y = 0` gives 1, no value yet is `None` and gives 0). It is the share of
/// infinitely many log-uniform targets in `[lb, ub]` that `y` reaches, the limit of
/// [`ecdf_share`] over a finer and finer target grid. Needs `0 < lb < ub`.
pub fn log_precision_share(y: Option<f64>, lb: f64, ub: f64) -> f64 {
    let Some(y) = y else { return 0.0 };
    let (l, u) = (lb.log10(), ub.log10());
    let norm = ((y.log10() - l) / (u - l)).clamp(0.0, 1.0);
    // NaN only for a NaN y, which the callers never pass; count it as nothing reached.
    if norm.is_nan() { 0.0 } else { 1.0 - norm }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn run(hit: Option<u64>, budget: u64) -> Outcome {
        Outcome { hit, budget }
    }

    #[test]
    fn ert_is_spent_evaluations_over_successes() {
        // COCO's ERT: (10 + 30 + 100 + 100) / 2.
        let runs = [
            run(Some(10), 100),
            run(Some(30), 100),
            run(None, 100),
            run(None, 100),
        ];
        assert_eq!(ert(&runs).unwrap(), 120.0);
        assert_eq!(ert(&[run(None, 5)]).unwrap(), f64::INFINITY);
        assert!(ert(&[]).is_err());
    }

    #[test]
    fn ert_with_every_run_successful_is_the_mean_hit() {
        let runs = [run(Some(4), 9), run(Some(8), 9)];
        assert_eq!(ert(&runs).unwrap(), 6.0);
    }

    #[test]
    fn restarts_of_always_successful_runs_are_the_hits_themselves() {
        let runs = [run(Some(7), 10), run(Some(7), 10)];
        let lengths = simulated_restarts(&runs, 50, 3).unwrap();
        assert!(lengths.iter().all(|&l| l == 7.0));
        assert_eq!(
            ert_range(&runs, 50, 3, (0.1, 0.9)).unwrap(),
            Some((7.0, 7.0))
        );
    }

    #[test]
    fn restarts_without_success_give_no_range() {
        let runs = [run(None, 10)];
        assert!(simulated_restarts(&runs, 10, 1).unwrap().is_empty());
        assert_eq!(ert_range(&runs, 10, 1, (0.1, 0.9)).unwrap(), None);
        assert!(simulated_restarts(&runs, 0, 1).is_err());
        assert!(ert_range(&runs, 10, 1, (0.1, 1.5)).is_err());
    }

    #[test]
    fn simulated_restart_lengths_average_to_the_ert() {
        // One success in four: E[length] = 3 · 100 + 10 = ERT = 310 (geometric restarts).
        let runs = [
            run(Some(10), 100),
            run(None, 100),
            run(None, 100),
            run(None, 100),
        ];
        let lengths = simulated_restarts(&runs, 20_000, 11).unwrap();
        let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
        assert!((mean - 310.0).abs() < 10.0, "{mean}");
        // every simulated length is a success's hit plus whole budgets
        assert!(lengths.iter().all(|&l| (l - 10.0) % 100.0 == 0.0));
    }

    #[test]
    fn ecdf_counts_unsolved_pairs_in_the_denominator() {
        let hits = [Some(5), Some(20), None, None];
        assert_eq!(ecdf_share(&hits, 4).unwrap(), 0.0);
        assert_eq!(ecdf_share(&hits, 5).unwrap(), 0.25);
        assert_eq!(ecdf_share(&hits, 1000).unwrap(), 0.5);
        assert!(ecdf_share(&[], 1).is_err());
    }

    #[test]
    fn log_precision_share_is_iohinspectors_normalisation() {
        // lb = 1e-4, ub = 1: y = 1e-2 is half way in log10, so half the targets are reached.
        assert!((log_precision_share(Some(1e-2), 1e-4, 1.0) - 0.5).abs() < 1e-15);
        assert_eq!(log_precision_share(Some(0.0), 1e-4, 1.0), 1.0);
        assert_eq!(log_precision_share(Some(5.0), 1e-4, 1.0), 0.0);
        assert_eq!(log_precision_share(None, 1e-4, 1.0), 0.0);
    }

    proptest! {
        /// The ECDF is a distribution function: non-decreasing in the budget, from 0 to the
        /// share of solved pairs.
        #[test]
        fn ecdf_is_monotone(hits in proptest::collection::vec(proptest::option::of(1u64..1000), 1..40),
                            a in 0u64..1200, b in 0u64..1200) {
            let (lo, hi) = (a.min(b), a.max(b));
            prop_assert!(ecdf_share(&hits, lo).unwrap() <= ecdf_share(&hits, hi).unwrap());
            let solved = hits.iter().filter(|h| h.is_some()).count() as f64 / hits.len() as f64;
            prop_assert_eq!(ecdf_share(&hits, 1000).unwrap(), solved);
        }

        /// ERT is at least the smallest hit and never decreases when a success becomes a failure.
        #[test]
        fn ert_grows_when_a_run_fails(hits in proptest::collection::vec(1u64..100, 2..20)) {
            let budget = 100;
            let runs: Vec<Outcome> = hits.iter().map(|&h| run(Some(h), budget)).collect();
            let e = ert(&runs).unwrap();
            prop_assert!(e >= *hits.iter().min().unwrap() as f64);
            let mut worse = runs.clone();
            worse[0].hit = None;
            prop_assert!(ert(&worse).unwrap() >= e);
        }

        /// The bootstrap range is ordered and lies within the possible simulated lengths.
        #[test]
        fn range_is_ordered(outcomes in proptest::collection::vec((proptest::option::of(1u64..50), 50u64..60), 1..12),
                            seed in 0u64..1000) {
            let runs: Vec<Outcome> = outcomes.iter().map(|&(h, b)| run(h, b)).collect();
            match ert_range(&runs, 200, seed, (0.1, 0.9)).unwrap() {
                Some((lo, hi)) => {
                    prop_assert!(lo <= hi);
                    prop_assert!(lo >= 1.0);
                }
                None => prop_assert_eq!(successes(&runs), 0),
            }
        }
    }
}
