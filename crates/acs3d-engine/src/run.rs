//! The validated entry point of a run, and the planner that keeps a scenario with the caches its
//! runs share: a run is a pure function of (scenario, algorithm, parameters, seed).

use crate::colony::{
    Algorithm, ColonyCaches, ColonyError, ColonyParams, RunRecord, check_supported,
};
use crate::model::Scenario;

/// A built scenario with the caches every colony run on it shares (a sweep's or a tuning's runs,
/// on any thread): build it once per scenario and run through it.
#[derive(Debug)]
pub struct Planner {
    scenario: Scenario,
    caches: ColonyCaches,
}

impl Planner {
    pub fn new(scenario: Scenario) -> Self {
        Planner {
            scenario,
            caches: ColonyCaches::default(),
        }
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// One run, as [`run`], sharing this scenario's caches with every other run through it.
    pub fn run(
        &self,
        algorithm: &Algorithm,
        params: &ColonyParams,
        seed: u64,
    ) -> Result<RunRecord, ColonyError> {
        run_with(&self.scenario, &self.caches, algorithm, params, seed)
    }
}

/// One run: a pure function of (scenario, algorithm, parameters, seed). Caches shared with other
/// runs are built for this run alone; [`Planner::run`] shares them across runs.
pub fn run(
    scenario: &Scenario,
    algorithm: &Algorithm,
    params: &ColonyParams,
    seed: u64,
) -> Result<RunRecord, ColonyError> {
    run_with(scenario, &ColonyCaches::default(), algorithm, params, seed)
}

fn run_with(
    scenario: &Scenario,
    caches: &ColonyCaches,
    algorithm: &Algorithm,
    params: &ColonyParams,
    seed: u64,
) -> Result<RunRecord, ColonyError> {
    params.validate()?;
    check_supported(scenario, algorithm)?;
    let optimum = scenario
        .optimum()
        .ok_or_else(|| ColonyError::NoFeasiblePath {
            scenario: scenario.name().to_string(),
        })?
        .cost;
    Ok(algorithm
        .colony()
        .run(scenario, caches, params, seed, optimum))
}
