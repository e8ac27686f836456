//! acs3d-engine: the layered 3-D model, scenarios, ant colony systems and the exact optimum.
//!
//! No I/O, no CLI, no threads: a run is a pure function of (scenario, parameters, seed).
//!
//! ```
//! use acs3d_engine::{Algorithm, ColonyParams, builtin, run};
//!
//! let scenario = builtin("book-case")?.build()?;
//! let params = ColonyParams { ants: 10, iterations: 20, ..ColonyParams::default() };
//! let record = run(&scenario, &Algorithm::preset("improved")?, &params, 7)?;
//! let best = record.best.as_ref().expect("a path");
//! assert_eq!(scenario.path_cost(&best.slots), Some(best.cost));
//! assert!(best.cost >= scenario.optimum().expect("feasible").cost);
//! # Ok::<(), acs3d_engine::EngineError>(())
//! ```

pub mod colony;
pub mod currents;
pub mod env;
pub mod error;
pub mod geometry;
pub mod graph;
pub mod model;
pub mod optimum;
pub mod params;
pub mod profile;
pub mod scenario;
pub mod sea;
pub mod terrain;

pub use colony::{Algorithm, ColonyParams, Heuristic, IterationRecord, RunRecord, run};
pub use env::{Environment, Layer, VehicleLimits};
pub use error::{EngineError, TerrainError};
pub use graph::{BuildOptions, BuildProgress, DEFAULT_MAX_MEMORY_BYTES};
pub use model::{Objective, Path, Scenario, TableOrientation};
pub use scenario::{BUILTIN, ScenarioSpec, SeaSpec, SeabedSpec, SphereSpec, builtin};
