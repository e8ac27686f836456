//! acs3d-engine: the layered 3-D model, scenarios, ant colony systems and the exact optimum.
//!
//! No I/O, no CLI, no threads: a run is a pure function of (scenario, parameters, seed).
//!
//! Layers, lowest first (a module names only modules of its own layer or below;
//! `scripts/check-layers.py`, run by `make lint` and `make test`, checks it):
//! 1. `terrain`, `budget`, `relief`, `magnitude`: height grids, their parsers and their errors;
//!    the memory budget of a build (bytes per node and entry, the refusals above the limit); the
//!    seeded synthetic relief of the synthetic seabeds (ridges, canyons, pinnacles); the lengths,
//!    spacings and speeds the colonies' arithmetic resolves
//! 2. `geometry`, `profile`, `sea`, `currents`: segment tests against spheres and terrain;
//!    sea-level grids and the frame along a start→goal line; current fields and the time cost
//! 3. `env`: the environment seam (geometry, segment test, edge cost, layers, the objective, the
//!    window type), each kind with its own spec and vehicle limits
//! 4. `graph`, `junction`, `reach`, `battery`: windowed allowed sets, the memory estimate and the
//!    build options; the moves into and out of a node under a turn limit; the reachability marks
//!    over the allowed sets (which moves lie on a start → goal path); the battery test and the
//!    least energies to and from the nodes that keep pruned ants within it
//! 5. `model`: the built layered graph over an environment ([`Scenario`]), paths
//! 6. `optimum`, `measures`, `thin`: the exact optimum over a built graph, and the battery's least
//!    energies; a path's length, time, energy and speeds; waypoint thinning of a path
//! 7. `scenario`: scenarios by kind and name, and their build (environment, graph, optimum)
//! 8. `colony`: the colonies, their parameters and the caches shared by runs on one scenario
//! 9. `params`: the parameter registry (names, ranges, validation) over the colonies' parameters
//! 10. `run`: the validated entry point of a run, and the [`Planner`] that shares caches
//! 11. `error`: [`EngineError`], either a scenario's or a colony's error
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

pub mod battery;
pub mod budget;
pub mod colony;
pub mod currents;
pub mod env;
pub mod error;
pub mod geometry;
pub mod graph;
pub(crate) mod junction;
pub mod magnitude;
pub mod measures;
pub mod model;
pub mod optimum;
pub mod params;
pub mod profile;
pub mod reach;
pub mod relief;
pub mod run;
pub mod scenario;
pub mod sea;
pub mod terrain;
pub mod thin;

pub use budget::BudgetError;
pub use colony::{
    Algorithm, ColonyError, ColonyParams, DeadEnds, Heuristic, IterationRecord, RunRecord,
};
pub use env::sea::SeaSpec;
pub use env::seabed::SeabedSpec;
pub use env::spheres::SphereSpec;
pub use env::{EnvError, Environment, Layer, Objective, Span, TableOrientation, VehicleLimits};
pub use error::EngineError;
pub use graph::{BuildOptions, BuildProgress, DEFAULT_MAX_MEMORY_BYTES, GraphError};
pub use measures::{PathMeasures, path_measures};
pub use model::{FifoReport, Path, PathTimer, Scenario, Turning};
pub use relief::Relief;
pub use run::{Planner, run};
pub use scenario::{BUILTIN, ScenarioError, ScenarioSpec, builtin};
pub use sea::SeaError;
pub use terrain::TerrainError;
pub use thin::{ThinError, Thinned, thin};
