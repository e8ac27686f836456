//! The acs3d runner as a library: experiment files, sweeps and their tables, comparison, figures.
//!
//! Public are only the modules the binary, the integration tests and the benchmarks use, plus
//! `geojson` and `progress`, whose items are not all used inside the crate yet (path export for
//! map coordinates, the progress timer).

pub mod anytime;
pub mod app;
mod assemble;
mod build_progress;
mod cli;
pub mod compare;
mod error;
pub mod experiment;
mod export;
mod fsutil;
pub mod geojson;
pub mod ioh;
mod journal;
pub mod lock;
mod memory_size;
mod merge;
pub mod plot;
pub mod progress;
mod registry;
mod rows;
mod scenario_file;
mod signals;
pub mod sweep;
pub mod tables;
pub mod traces;
pub mod tune;
