//! The acs3d runner as a library: experiment files, sweeps and their tables, comparison, figures.

pub mod app;
pub mod assemble;
pub mod build_progress;
pub mod cli;
pub mod compare;
pub mod error;
pub mod experiment;
pub mod export;
pub mod fsutil;
pub mod geojson;
pub mod journal;
pub mod lock;
pub mod memory_size;
pub mod merge;
pub mod plot;
pub mod progress;
pub mod registry;
pub mod scenario_file;
pub mod signals;
pub mod sweep;
pub mod tables;
pub mod tune;
