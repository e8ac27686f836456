//! acs3d-engine: the layered 3-D model, scenarios, ant colony systems and the exact optimum.
//!
//! No I/O, no CLI, no threads: a run is a pure function of (scenario, parameters, seed).

pub mod colony;
pub mod error;
pub mod geometry;
pub mod model;
pub mod optimum;
pub mod scenario;
pub mod terrain;

pub use colony::{Algorithm, ColonyParams, Heuristic, IterationRecord, RunRecord, run};
pub use error::{EngineError, TerrainError};
pub use model::{Objective, Path, Scenario, TableOrientation};
pub use scenario::{BUILTIN, ScenarioSpec, SeabedSpec, SphereSpec, builtin};
