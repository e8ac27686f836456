//! Scenarios by kind and name: the spec of any kind, the built-in `paper-spheres`,
//! `paper-seabed`, `book-case`, and the build of a scenario (environment, layered graph, exact
//! optimum). Each kind's spec lives with its environment (`env/`).

use thiserror::Error;

use crate::currents::{CurrentError, SpeedCost, TimeCost, TimeObjective, Vehicle};
use crate::env::sea::SeaSpec;
use crate::env::seabed::SeabedSpec;
use crate::env::spheres::SphereSpec;
use crate::env::{EnvError, TableOrientation};
use crate::graph::{BuildOptions, GraphError};
use crate::model::Scenario;
use crate::sea::SeaError;
use crate::terrain::TerrainError;

/// Why a scenario cannot be built: its spec (the environment's), its graph, or its name.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    #[error(transparent)]
    Env(#[from] EnvError),
    #[error(transparent)]
    Graph(#[from] GraphError),
    #[error("unknown scenario '{0}' (try `acs3d scenarios`)")]
    UnknownScenario(String),
}

impl From<TerrainError> for ScenarioError {
    fn from(e: TerrainError) -> Self {
        ScenarioError::Env(e.into())
    }
}

impl From<CurrentError> for ScenarioError {
    fn from(e: CurrentError) -> Self {
        ScenarioError::Env(e.into())
    }
}

impl From<SeaError> for ScenarioError {
    fn from(e: SeaError) -> Self {
        ScenarioError::Env(e.into())
    }
}

/// The built-in scenarios: name and one-line description.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "paper-spheres",
        "paper §2: 21 × 21 nodes per plane (l = 10, m = 20), 22 planes y = 0 … 21, three spheres",
    ),
    (
        "paper-seabed",
        "paper §4: book terrain read as H(x, y), 21 planes x = 1 … 21 km, 21 × 21 nodes per plane (lateral y × levels h), start (1, 10, 4), goal (21, 4, 5)",
    ),
    (
        "book-case",
        "teaching program's rules: terrain as H(y, x), y, h in 1 … 19, step ±2, book fitness, goal (21, 8, 5)",
    ),
];

/// A scenario described by data: built with [`ScenarioSpec::build`].
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioSpec {
    Spheres(SphereSpec),
    Seabed(SeabedSpec),
    /// A sea-level seabed (`datum = "sea-level"`) with planes along its start→goal line.
    Sea(SeaSpec),
}

/// The spec of a built-in scenario by name.
pub fn builtin(name: &str) -> Result<ScenarioSpec, ScenarioError> {
    match name {
        "paper-spheres" => Ok(ScenarioSpec::Spheres(SphereSpec::paper())),
        "paper-seabed" => Ok(ScenarioSpec::Seabed(SeabedSpec::paper(
            TableOrientation::RowIsTravel,
        ))),
        "book-case" => Ok(ScenarioSpec::Seabed(SeabedSpec::book_case())),
        other => Err(ScenarioError::UnknownScenario(other.to_string())),
    }
}

impl ScenarioSpec {
    pub fn name(&self) -> &str {
        match self {
            ScenarioSpec::Spheres(s) => &s.name,
            ScenarioSpec::Seabed(s) => &s.name,
            ScenarioSpec::Sea(s) => &s.name,
        }
    }

    /// The scenario's turn limit ([`crate::env::VehicleLimits::turn`]: none at 180°), read from
    /// the spec, before any build.
    pub fn turn_limit(&self) -> Option<crate::env::limits::TurnLimit> {
        match self {
            ScenarioSpec::Spheres(s) => s.limits.turn(),
            ScenarioSpec::Seabed(s) => s.limits.turn(),
            ScenarioSpec::Sea(s) => s.limits.turn(),
        }
    }

    /// The same scenario under the length objective, for a scenario with another objective
    /// (a sea with currents: the same grid, land and lattice, without the current field);
    /// `None` for a scenario that already minimises length.
    pub fn length_twin(&self) -> Option<ScenarioSpec> {
        match self {
            ScenarioSpec::Sea(spec) if spec.currents.is_some() => {
                let mut twin = spec.clone();
                twin.currents = None;
                Some(ScenarioSpec::Sea(twin))
            }
            _ => None,
        }
    }

    /// The same scenario flown at one speed through the water under the time objective, its
    /// power model (if any) kept so that its routes' energy can be reported and its battery
    /// dropped: the "fastest at V" beside an energy scenario's least-energy route. `None` for a
    /// scenario without currents.
    pub fn speed_twin(&self, speed_mps: f64) -> Result<Option<ScenarioSpec>, ScenarioError> {
        let ScenarioSpec::Sea(spec) = self else {
            return Ok(None);
        };
        let Some(currents) = &spec.currents else {
            return Ok(None);
        };
        let mut twin = spec.clone();
        let samples = currents.cost.samples();
        let power = currents.vehicle.as_ref().and_then(|v| v.power());
        let vehicle = Vehicle::new(&[speed_mps], samples, power, SpeedCost::Time, None)?;
        twin.currents = Some(TimeObjective {
            cost: TimeCost::new(speed_mps, samples)?,
            vehicle: Some(vehicle),
            ..currents.clone()
        });
        Ok(Some(ScenarioSpec::Sea(twin)))
    }

    /// Validates the spec and builds the scenario: nodes, allowed sets and the exact optimum.
    pub fn build(&self) -> Result<Scenario, ScenarioError> {
        self.build_with(&BuildOptions::default())
    }

    /// As [`ScenarioSpec::build`], with a memory limit and a progress observer.
    pub fn build_with(&self, options: &BuildOptions<'_>) -> Result<Scenario, ScenarioError> {
        let (env, meta) = match self {
            ScenarioSpec::Spheres(spec) => crate::env::spheres::build(spec)?,
            ScenarioSpec::Seabed(spec) => crate::env::seabed::build(spec)?,
            ScenarioSpec::Sea(spec) => crate::env::sea::build(spec, options.max_memory_bytes)?,
        };
        let scenario = Scenario::assemble(env, meta, options)?;
        // The windows' exact areas now bound what comes on top of the build and one run: the
        // marks a pruned run builds and, under a turn limit, the pair programme's tables; both
        // are checked here, before either is allocated.
        let pairs = match scenario.turn_limit() {
            Some(_) => crate::optimum::pair_memory_bytes(&scenario),
            None => 0,
        };
        let battery = match scenario.battery_wh() {
            Some(_) => crate::optimum::battery_bounds_bytes(&scenario),
            None => 0,
        };
        let estimate = scenario.memory_estimate_bytes()
            + scenario.marks_memory_bytes()
            + pairs
            + scenario.edge_table_bytes()
            + battery;
        crate::budget::check_memory(scenario.name(), estimate, options.max_memory_bytes)
            .map_err(GraphError::from)?;
        let scenario = scenario.with_memory_estimate(estimate).with_edge_table();
        if scenario.is_time_varying() {
            // Under a turn limit the marks' prefixes come from the pair programme on the
            // time-independent estimate: which moves have a turn-allowed prefix is a property
            // of the graph, not of the hour.
            let scenario = match scenario.turn_limit() {
                Some(_) => {
                    let (_, prefixes, _) = crate::optimum::solve_pairs_with_prefixes(&scenario);
                    scenario.with_prefixes(prefixes)
                }
                None => scenario,
            };
            let (optimum, fifo) = crate::optimum::solve_earliest(&scenario);
            return Ok(scenario.with_optimum(optimum).with_fifo(Some(fifo)));
        }
        let Some(turn) = scenario.turn_limit() else {
            let optimum = crate::optimum::solve(&scenario);
            return with_battery(scenario.with_optimum(optimum));
        };
        let (optimum, prefixes, _) = crate::optimum::solve_pairs_with_prefixes(&scenario);
        let scenario = scenario.with_prefixes(prefixes);
        if optimum.is_none()
            && let Some(free) = crate::optimum::solve_nodes(&scenario)
        {
            return Err(EnvError::InvalidScenario {
                field: "max_turn_deg".into(),
                message: format!(
                    "no path from start to goal keeps every turn within {}°, although the heading and pitch limits alone allow one ({:.6} {})",
                    turn.max_turn_deg,
                    free.cost,
                    scenario.unit()
                ),
            }
            .into());
        }
        with_battery(scenario.with_optimum(optimum))
    }
}

/// Under a battery: refuses a scenario whose least energy exceeds it (eq. E5) and adds the
/// least energies that keep pruned ants within it (eq. E6).
fn with_battery(scenario: Scenario) -> Result<Scenario, ScenarioError> {
    let Some(battery_wh) = scenario.battery_wh() else {
        return Ok(scenario);
    };
    if let Some(best) = scenario.optimum()
        && !crate::battery::within_battery(best.cost, battery_wh)
    {
        return Err(EnvError::InvalidScenario {
            field: "battery_wh".into(),
            message: format!(
                "the least energy of any path, {:.3} Wh, exceeds the battery of {battery_wh} Wh",
                best.cost
            ),
        }
        .into());
    }
    let bounds = crate::optimum::battery_bounds(&scenario, battery_wh);
    Ok(scenario.with_battery_bounds(bounds))
}

#[cfg(test)]
mod tests {
    use super::BUILTIN;

    /// "21 × 21 levels" once read as 441 levels: a product of counts names what each counts.
    #[test]
    fn descriptions_name_what_each_count_counts() {
        for (name, text) in BUILTIN {
            let words: Vec<&str> = text.split_whitespace().collect();
            for w in words.windows(4) {
                let counts = w[0].parse::<u32>().is_ok() && w[2].parse::<u32>().is_ok();
                assert!(
                    !(counts && w[1] == "×" && w[3].trim_end_matches(',') == "levels"),
                    "{name}: '{}'",
                    w.join(" ")
                );
            }
        }
    }
}
