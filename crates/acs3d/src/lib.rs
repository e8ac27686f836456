//! The acs3d runner as a library: experiment files, sweeps and their tables, comparison, figures.
//!
//! Public are only the modules the binary, the integration tests and the benchmarks use, plus
//! `geojson` and `progress`, whose items are not all used inside the crate yet (path export for
//! map coordinates, the progress timer), and `currents_file` (CF-NetCDF currents and sea floors
//! from bytes or files, for tools beside the scenario loader).
//!
//! Layers, lowest first (a module names only modules of its own layer or below;
//! `scripts/check-layers.py`, run by `make lint`, checks it):
//! 1. `error`, `fsutil`, `memory_size`, `progress`, `build_progress`, `geojson`, `registry`,
//!    `currents_file`, `shell`, `file_values`, `digits`: exit statuses, atomic writes, sizes,
//!    progress on stderr, GeoJSON, the parameter registry's view, CF-NetCDF currents and sea
//!    floors, commands quoted for the shell, scenario-file values checked before use, numbers
//!    printed with the digits that tell compared values apart
//! 2. `lock`, `signals`, `rows`, `scenario_currents`, `variant_params`: folder locks, Ctrl-C, the
//!    rows of the pinned tables with their headers, the sea-level inputs of a scenario file (grids,
//!    currents), a variant's own parameter values in an experiment file
//! 3. `scenario_file`, `experiment`, `compare`, `plot`, `traces`, `routes`, `summary`: scenario and
//!    experiment files; the comparison and figures of a folder; the best-so-far traces of its
//!    runs by evaluations; a time scenario's optimum beside its length twin's; the suite table of
//!    a folder
//! 4. `anytime`, `ioh`: ERT and runtime ECDFs of a folder; its IOHprofiler export
//! 5. `tables`: one run and the rows it contributes
//! 6. `journal`, `assemble`, `export`: the journal of finished runs, the tables assembled from it,
//!    one exporter per output format
//! 7. `sweep`, `tune`: the sweep and the tuner
//! 8. `merge`, `cli`: merging shards; the command line's definition
//! 9. `app`: the commands, wired to the layers below

pub mod anytime;
pub mod app;
mod assemble;
mod build_progress;
mod cli;
pub mod compare;
pub mod currents_file;
mod digits;
mod error;
pub mod experiment;
mod export;
mod file_values;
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
mod routes;
mod rows;
mod scenario_currents;
mod scenario_file;
mod shell;
mod signals;
mod summary;
pub mod sweep;
pub mod tables;
pub mod traces;
pub mod tune;
mod variant_params;
