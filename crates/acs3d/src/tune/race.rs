//! Iterated racing (irace's scheme) for one variant, as a pure function of the space, the
//! settings, a seed and an evaluator: sample configurations, race them over the instance stream
//! with statistical elimination, keep the elites, sample around them, until the budget cannot pay
//! for another race.
//!
//! Budget split as irace: `I = ⌊2 + log2 d⌋` iterations planned; iteration `j` may spend
//! `⌊B_left / (I - j + 1)⌋` runs on `⌊B_j / (μ + min(5, j))⌋` configurations (μ = 5, the first
//! test), elites included; at least `⌊2 + log2 d⌋` configurations survive a race. Instances are
//! one stream (instance `t` is scenario `t mod S` at training seed `t div S`); every race
//! starts from instance 0, and an elite's earlier result on an instance is reused, not re-run.

use acs3d_stats::{Adjust, RaceStep, friedman_race_step, t_race_step};
use anyhow::Result;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::space::{
    Model, Parameter, Value, child_model, initial_model, sample_child, sample_uniform,
};

/// Instances evaluated before the first elimination test (irace's `firstTest`).
pub const FIRST_TEST: usize = 5;

/// The elimination test of a race.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TestKind {
    /// Friedman + Conover post-hoc (Wilcoxon for two), irace's default `F-test`.
    Friedman,
    /// Paired t-tests against the best, no correction (irace's `t-test`).
    T,
    /// Paired t-tests against the best, Holm-corrected (irace's `t-test-holm`).
    THolm,
}

/// How a variant is raced.
#[derive(Debug, Clone)]
pub struct Settings {
    pub budget: usize,
    pub test: TestKind,
    /// `1 - confidence`.
    pub alpha: f64,
}

/// One evaluation the racer asks for: configuration `configuration` on instance `instance`,
/// numbered `id` in the order they are asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    pub id: usize,
    pub iteration: usize,
    pub configuration: usize,
    pub instance: usize,
}

/// A configuration met during the tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    pub id: usize,
    pub iteration: usize,
    pub parent: Option<usize>,
    pub values: Vec<Value>,
    pub model: Model,
    /// Costs by instance (`None`: not evaluated there).
    pub costs: Vec<Option<f64>>,
    /// The instance step (instances seen) of the race of its last iteration at which it was
    /// eliminated; `None` while it is alive or an elite.
    pub eliminated_at: Option<usize>,
}

/// Alive configurations per instance step, per iteration (for the race figure).
#[derive(Debug, Clone, PartialEq)]
pub struct RaceTrace {
    pub iteration: usize,
    pub alive_per_step: Vec<usize>,
}

/// The outcome of tuning one variant.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub configurations: Vec<Configuration>,
    pub jobs: Vec<(Job, f64)>,
    /// Elites of the last race, best first.
    pub elites: Vec<usize>,
    pub traces: Vec<RaceTrace>,
}

/// Runs a batch of jobs (the configurations met so far are given for their values) and returns
/// the costs in job order.
pub type Evaluator<'a> = dyn FnMut(&[Job], &[Configuration]) -> Result<Vec<f64>> + 'a;

/// Iterations planned and configurations that survive a race, for `d` parameters.
pub fn plan(d: usize) -> (usize, usize) {
    let n = (2.0 + (d.max(1) as f64).log2()).floor() as usize;
    (n, n)
}

/// The smallest budget that can pay for one race: the first iteration's configurations
/// (`min_survival + 1`, so a race can eliminate) on `FIRST_TEST` instances, times the iterations
/// planned (the first iteration gets `1/I` of the budget).
pub fn minimum_budget(d: usize) -> usize {
    let (iterations, survivors) = plan(d);
    iterations * (FIRST_TEST + 1) * (survivors + 1)
}

/// One elimination step on the costs of `alive` over instances `0..steps`.
fn eliminate(settings: &Settings, rows: &[Vec<f64>]) -> Result<RaceStep> {
    Ok(match settings.test {
        TestKind::Friedman => friedman_race_step(rows, settings.alpha)?,
        TestKind::T => t_race_step(rows, settings.alpha, Adjust::None)?,
        TestKind::THolm => t_race_step(rows, settings.alpha, Adjust::Holm)?,
    })
}

/// Costs of `alive` over the first `steps` instances, one row per instance.
fn matrix(configurations: &[Configuration], alive: &[usize], steps: usize) -> Vec<Vec<f64>> {
    (0..steps)
        .map(|t| {
            alive
                .iter()
                .map(|&c| configurations[c].costs[t].unwrap_or(f64::INFINITY))
                .collect()
        })
        .collect()
}

/// Ranks `alive` by their mean within-instance rank over instances `0..steps` (best first), ties
/// by id.
fn rank_alive(configurations: &[Configuration], alive: &[usize], steps: usize) -> Vec<usize> {
    let rows = matrix(configurations, alive, steps);
    let mut sums = vec![0.0; alive.len()];
    for row in &rows {
        for (s, r) in sums
            .iter_mut()
            .zip(acs3d_stats::friedman::average_ranks(row))
        {
            *s += r;
        }
    }
    let mut order: Vec<usize> = (0..alive.len()).collect();
    order.sort_by(|&a, &b| sums[a].total_cmp(&sums[b]).then(alive[a].cmp(&alive[b])));
    order.into_iter().map(|i| alive[i]).collect()
}

/// Tunes one variant. `evaluate` receives batches of jobs and returns their costs in order
/// (lower is better); it decides how they are run (threads, journal).
pub fn tune_variant(
    space: &[Parameter],
    settings: &Settings,
    seed: u64,
    evaluate: &mut Evaluator<'_>,
) -> Result<Outcome> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let d = space.len();
    let (planned, min_survival) = plan(d);
    let mut configurations: Vec<Configuration> = Vec::new();
    let mut jobs: Vec<(Job, f64)> = Vec::new();
    let mut elites: Vec<usize> = Vec::new();
    let mut traces = Vec::new();
    let mut used = 0usize;
    let mut iteration = 0usize;
    loop {
        iteration += 1;
        let left = settings.budget - used;
        let iteration_budget = left / planned.saturating_sub(iteration - 1).max(1);
        let wanted = iteration_budget / (FIRST_TEST + iteration.min(5));
        // A race needs more configurations than survive it, and its first test must be payable.
        let new_count = wanted.saturating_sub(elites.len());
        if wanted <= min_survival || new_count == 0 || new_count * FIRST_TEST > iteration_budget {
            break;
        }
        // Sample the new configurations.
        let mut alive = elites.clone();
        for _ in 0..new_count {
            let id = configurations.len();
            let (values, parent, model) = if elites.is_empty() {
                (sample_uniform(&mut rng, space), None, initial_model(space))
            } else {
                // Parent by rank: weight (E - r + 1) for the elite of rank r (1-based).
                let e = elites.len();
                let total = e * (e + 1) / 2;
                let mut u = (rng_next(&mut rng) % total as u64) as usize;
                let mut pick = 0;
                for (r, _) in elites.iter().enumerate() {
                    let w = e - r;
                    if u < w {
                        pick = r;
                        break;
                    }
                    u -= w;
                }
                let parent = &configurations[elites[pick]];
                let model = child_model(
                    &parent.model,
                    &parent.values,
                    space,
                    iteration,
                    planned,
                    new_count,
                );
                let values = sample_child(&mut rng, space, &parent.values, &model);
                (values, Some(parent.id), model)
            };
            configurations.push(Configuration {
                id,
                iteration,
                parent,
                values,
                model,
                costs: Vec::new(),
                eliminated_at: None,
            });
            alive.push(id);
        }
        // Race.
        let mut spent = 0usize;
        let mut steps = 0usize;
        let mut trace = vec![];
        loop {
            let missing: Vec<usize> = alive
                .iter()
                .copied()
                .filter(|&c| {
                    configurations[c]
                        .costs
                        .get(steps)
                        .copied()
                        .flatten()
                        .is_none()
                })
                .collect();
            if spent + missing.len() > iteration_budget {
                break;
            }
            let batch: Vec<Job> = missing
                .iter()
                .enumerate()
                .map(|(k, &c)| Job {
                    id: jobs.len() + k,
                    iteration,
                    configuration: c,
                    instance: steps,
                })
                .collect();
            let costs = evaluate(&batch, &configurations)?;
            for (job, cost) in batch.iter().zip(costs) {
                let c = &mut configurations[job.configuration];
                if c.costs.len() <= steps {
                    c.costs.resize(steps + 1, None);
                }
                c.costs[steps] = Some(cost);
                jobs.push((*job, cost));
            }
            spent += batch.len();
            steps += 1;
            for &c in &alive {
                if configurations[c].costs.len() < steps {
                    configurations[c].costs.resize(steps, None);
                }
            }
            if steps >= FIRST_TEST && alive.len() > min_survival {
                let rows = matrix(&configurations, &alive, steps);
                let step = eliminate(settings, &rows)?;
                let survivors: Vec<usize> = alive
                    .iter()
                    .zip(&step.alive)
                    .filter(|(_, keep)| **keep)
                    .map(|(&c, _)| c)
                    .collect();
                for (&c, keep) in alive.iter().zip(&step.alive) {
                    if !keep {
                        configurations[c].eliminated_at = Some(steps);
                    }
                }
                alive = survivors;
            }
            trace.push(alive.len());
            if alive.len() <= min_survival && steps >= FIRST_TEST {
                break;
            }
        }
        used += spent;
        traces.push(RaceTrace {
            iteration,
            alive_per_step: trace,
        });
        if steps == 0 {
            break;
        }
        let ranked = rank_alive(&configurations, &alive, steps);
        for &c in &ranked[min_survival.min(ranked.len())..] {
            configurations[c].eliminated_at = Some(steps);
        }
        elites = ranked.into_iter().take(min_survival).collect();
        for &c in &elites {
            configurations[c].eliminated_at = None;
        }
    }
    Ok(Outcome {
        configurations,
        jobs,
        elites,
        traces,
    })
}

fn rng_next(rng: &mut Xoshiro256PlusPlus) -> u64 {
    use rand_core::Rng;
    rng.next_u64()
}

#[cfg(test)]
mod tests {
    use super::super::space::Domain;
    use super::*;

    fn one_real() -> Vec<Parameter> {
        vec![Parameter {
            name: "q0".into(),
            domain: Domain::Real {
                min: 0.0,
                max: 1.0,
                log: false,
            },
        }]
    }

    /// A noisy bowl with its minimum at q0 = 0.7: racing must end near it.
    fn bowl(jobs: &[Job], configurations: &[Configuration]) -> Result<Vec<f64>> {
        Ok(jobs
            .iter()
            .map(|j| {
                let x = configurations[j.configuration].values[0];
                let noise = ((j.instance as f64 * 12.9898).sin() * 43_758.545).fract() * 0.01;
                (x - 0.7).powi(2) + noise
            })
            .collect())
    }

    fn settings(budget: usize) -> Settings {
        Settings {
            budget,
            test: TestKind::Friedman,
            alpha: 0.05,
        }
    }

    #[test]
    fn racing_respects_the_budget_and_finds_the_bowl_minimum() {
        let out = tune_variant(&one_real(), &settings(300), 9, &mut bowl).unwrap();
        assert!(out.jobs.len() <= 300);
        assert!(
            out.jobs.len() > 200,
            "budget mostly spent: {}",
            out.jobs.len()
        );
        let best = &out.configurations[out.elites[0]];
        assert!(
            (best.values[0] - 0.7).abs() < 0.1,
            "best q0 {}",
            best.values[0]
        );
        assert!(out.traces.len() >= 2);
    }

    #[test]
    fn racing_is_a_pure_function_of_the_seed() {
        let a = tune_variant(&one_real(), &settings(200), 5, &mut bowl).unwrap();
        let b = tune_variant(&one_real(), &settings(200), 5, &mut bowl).unwrap();
        assert_eq!(a.jobs, b.jobs);
        assert_eq!(a.elites, b.elites);
    }

    #[test]
    fn job_ids_are_consecutive() {
        let out = tune_variant(&one_real(), &settings(200), 1, &mut bowl).unwrap();
        for (i, (j, _)) in out.jobs.iter().enumerate() {
            assert_eq!(j.id, i);
        }
    }

    #[test]
    fn minimum_budget_pays_for_one_race() {
        let b = minimum_budget(1);
        let out = tune_variant(&one_real(), &settings(b), 1, &mut bowl).unwrap();
        assert!(!out.elites.is_empty());
        let below = tune_variant(&one_real(), &settings(b / 4), 1, &mut bowl).unwrap();
        assert!(below.elites.is_empty());
    }
}
