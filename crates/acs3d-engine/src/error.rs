//! The engine's error: a scenario that cannot be built or a run that cannot start, each
//! composed of the errors of the layer that owns the failure.

use thiserror::Error;

use crate::colony::ColonyError;
use crate::currents::CurrentError;
use crate::env::EnvError;
use crate::graph::GraphError;
use crate::scenario::ScenarioError;
use crate::sea::SeaError;
use crate::terrain::TerrainError;

/// Everything the engine can refuse. Each message names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EngineError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Colony(#[from] ColonyError),
}

macro_rules! through_scenario {
    ($($lower:ty),*) => {$(
        impl From<$lower> for EngineError {
            fn from(e: $lower) -> Self {
                EngineError::Scenario(e.into())
            }
        }
    )*};
}

through_scenario!(EnvError, GraphError, TerrainError, SeaError, CurrentError);
