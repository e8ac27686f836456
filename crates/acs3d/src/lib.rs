//! The acs3d runner as a library: experiment files, sweeps and their tables, comparison, figures.
//!
//! Public are only the modules the binary, the integration tests and the benchmarks use, plus
//! `geojson` and `progress`, whose items are not all used inside the crate yet (path export for
//! map coordinates, the progress timer).
//!
//! Layers, lowest first (a module names only modules of its own layer or below;
//! `scripts/check-layers.py`, run by `make lint`, checks it):
//! 1. `error`, `fsutil`, `memory_size`, `progress`, `build_progress`, `geojson`, `registry`, `shell`, `file_values`:
//!    exit statuses, atomic writes, sizes, progress on stderr, GeoJSON, the parameter registry's
//!    view, commands quoted for the shell, scenario-file values checked before use
//! 2. `lock`, `signals`, `scenario_file`, `rows`: folder locks, Ctrl-C, scenario files, the rows of
//!    the pinned tables with their headers
//! 3. `experiment`, `compare`, `plot`: experiment files; the comparison and figures of a folder
//! 4. `tables`: one run and the rows it contributes
//! 5. `journal`, `assemble`, `export`: the journal of finished runs, the tables assembled from it,
//!    one exporter per output format
//! 6. `sweep`, `tune`: the sweep and the tuner
//! 7. `merge`, `cli`: merging shards; the command line's definition
//! 8. `app`: the commands, wired to the layers below

pub mod app;
mod assemble;
mod build_progress;
mod cli;
pub mod compare;
mod error;
pub mod experiment;
mod export;
mod file_values;
mod fsutil;
pub mod geojson;
mod journal;
pub mod lock;
mod memory_size;
mod merge;
pub mod plot;
pub mod progress;
mod registry;
mod rows;
mod scenario_file;
mod shell;
mod signals;
pub mod sweep;
pub mod tables;
pub mod tune;
