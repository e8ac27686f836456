//! The experiment file (TOML): scenarios × variants × grid cells × seeds, resolved and expanded.
//!
//! ```toml
//! name = "demo"                       # results go to results/<name>/
//! scenarios = ["paper-spheres", "scenarios/my-seabed.toml"]   # built-ins or files (relative to this file)
//! variants = ["basic", "improved",
//!             { name = "improved-constant-beta", base = "improved", beta = "constant" },
//!             { name = "mmas-tuned", base = "mmas", params = { rho = 0.0143 } }]  # own values
//! seeds = 10                          # seed indices 0 … 9, or a list such as [0, 4, 7]
//! master_seed = 1                     # default 1
//! turning = true                      # runs.csv's turning columns (docs/tables.md); default off
//!
//! [params]                            # fixed values (defaults: ColonyParams::default())
//! ants = 20
//! iterations = 400
//!
//! [grid]                              # axes: every value a list; the runs are the product
//! q0 = [0.5, 0.9]
//! critical_t = [50, 100]              # multiplies only the variants with a β schedule
//! departure = ["2015-11-16T00:00:00Z", "2015-11-16T06:00:00Z"]  # currents that change with time
//! ```
//!
//! Canonical run order: scenario, variant, cell, seed (seeds innermost). Cells enumerate the axes
//! that apply to the variant in the registry's order (`acs3d_engine::params::PARAMS`: ants,
//! iterations, q0, rho, mu, beta, critical_t, heuristic, …; first key outermost), values in the order written;
//! `departure`, a scenario axis that applies to every variant, is outermost of all. Run r's seed is
//! [`run_seed`]`(master_seed, seed_index)`, the same for every scenario, variant and cell.
//!
//! Here: the resolved types, loading with `FILE:LINE:COLUMN` messages, the seeds and the
//! canonical text behind `spec_hash`. The children: [`parse`] (the file as written, deserialised),
//! [`resolve`] (every default filled in and checked, each error located in the file) and
//! [`expand`] (the grid cells of a variant and the runs in canonical order).

mod expand;
mod parse;
mod resolve;

use std::fmt::{self, Write as _};
use std::path::Path;

use acs3d_engine::{Algorithm, ColonyParams, ScenarioSpec};
use anyhow::Result;
use sha2::{Digest, Sha256};

use crate::input::cell_key::CellKey;
pub use crate::input::registry::GridAxes;
use crate::input::registry::{FixedValues, toml_text};
use crate::input::scenario_file::hex;
use crate::support::error::{input, toml_error};
pub use expand::expand_cells;
use parse::ExperimentFile;
use resolve::{Located, Place};

/// The key of the resolved `experiment.toml` that turns the turning columns of runs.csv on (merge
/// reads it there).
pub const TURNING_KEY: &str = "turning_columns";

/// The master seed when the file gives none.
pub const DEFAULT_MASTER_SEED: u64 = 1;

/// The most seeds an experiment may give, as a count or as a list (one rule for both).
pub const MAX_SEEDS: u64 = 1_000_000;
/// The most grid cells (over scenarios × variants) and runs of one experiment: counted before
/// anything is expanded, so that a huge grid is refused without a huge allocation.
pub const MAX_CELLS: u64 = 1_000_000;
pub const MAX_RUNS: u64 = 100_000_000;

/// SplitMix64's finaliser: a bijective mix of 64 bits.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of every run with this seed index: a function of the master seed and the index only.
pub fn run_seed(master_seed: u64, seed_index: u64) -> u64 {
    splitmix64(master_seed ^ splitmix64(seed_index))
}

/// A named variant of the experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub algorithm: Algorithm,
    /// The scenarios (indices into `Experiment::scenarios`) it runs on; `None`: every one.
    pub only: Option<Vec<usize>>,
    /// Its own parameter values, over `[params]` ([`crate::input::variant_params`]).
    pub params: FixedValues,
}

/// A scenario of the experiment: how it was named in the file and its spec.
#[derive(Debug, Clone)]
pub struct ScenarioEntry {
    pub source: String,
    pub spec: ScenarioSpec,
    pub digest: Option<String>,
    /// The spec leaving at each of [`Experiment::departures`], in that order (the file's own
    /// `departure` replaced); empty when the grid has no departure axis.
    pub by_departure: Vec<ScenarioSpec>,
}

impl ScenarioEntry {
    /// The specs the runs of this scenario use: one per departure, or the spec as listed.
    /// [`Cell::departure`] indexes them.
    pub fn specs(&self) -> Vec<&ScenarioSpec> {
        if self.by_departure.is_empty() {
            vec![&self.spec]
        } else {
            self.by_departure.iter().collect()
        }
    }
}

/// One value of the grid's `departure` axis: when the clock of currents that change with time
/// starts (docs/currents.md, "When to leave").
#[derive(Debug, Clone, PartialEq)]
pub struct Departure {
    /// `YYYY-MM-DDThh:mm:ssZ`: the value in the cell key and in the resolved experiment.toml.
    pub label: String,
    /// Seconds since 1970-01-01T00:00:00Z.
    pub epoch_s: f64,
}

/// One grid cell of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// `key=value;…` of the axes that apply, or `default`.
    pub key: CellKey,
    pub params: ColonyParams,
    /// The departure of the cell (an index into [`Experiment::departures`] and
    /// [`ScenarioEntry::by_departure`]); `None` without a departure axis.
    pub departure: Option<usize>,
}

impl Cell {
    /// Which of [`ScenarioEntry::specs`] the cell's runs use.
    pub fn spec_index(&self) -> usize {
        self.departure.unwrap_or(0)
    }
}

/// One run in canonical order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSpec {
    pub id: usize,
    pub scenario: usize,
    pub variant: usize,
    pub cell: usize,
    pub seed_index: u64,
    pub seed: u64,
}

/// A resolved experiment: every default filled in.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub name: String,
    pub master_seed: u64,
    pub seed_indices: Vec<u64>,
    pub scenarios: Vec<ScenarioEntry>,
    pub variants: Vec<Variant>,
    pub fixed: ColonyParams,
    pub grid: GridAxes,
    /// The grid's `departure` axis (empty without one): every variant's cells are multiplied by
    /// it, and each scenario is loaded once per departure.
    pub departures: Vec<Departure>,
    /// `cells[v]`: the cells of variant v.
    pub cells: Vec<Vec<Cell>>,
    /// Whether runs.csv has the turning columns: asked for (`turning = true`) or a scenario with
    /// a turn limit (docs/tables.md).
    pub turning_columns: bool,
}

impl Experiment {
    /// Reads, checks and resolves an experiment file under the default memory limit. Nothing is
    /// written.
    pub fn load(path: &Path) -> Result<Experiment> {
        Experiment::load_within(path, acs3d_engine::DEFAULT_MAX_MEMORY_BYTES)
    }

    /// As [`Experiment::load`]; scenario files are read under `max_memory_bytes`
    /// ([`scenario_file::load_within`]).
    pub fn load_within(path: &Path, max_memory_bytes: u64) -> Result<Experiment> {
        crate::support::fsutil::check_input_file(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| {
            input(format!(
                "cannot read experiment file {}: {e}",
                path.display()
            ))
        })?;
        let file: ExperimentFile =
            toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Experiment::resolve(file, &base, max_memory_bytes).map_err(|e| {
            let offset = match e.downcast_ref::<Located>() {
                Some(Located {
                    place: Place::Key(section, key),
                    ..
                }) => crate::support::error::toml_key_offset(&text, *section, key),
                Some(Located {
                    place: Place::Quoted(value),
                    ..
                }) => crate::support::error::toml_string_offset(&text, value),
                None => None,
            };
            let bad = e.downcast_ref::<Located>().is_some()
                || e.chain().any(|c| {
                    c.is::<crate::support::error::InputError>()
                        || c.is::<crate::support::error::BadInput>()
                });
            if !bad {
                return e;
            }
            let message = crate::support::error::one_line(&format!("{e:#}"));
            match offset {
                Some(offset) => {
                    let (line, column) = crate::support::error::line_column(&text, offset);
                    input(format!("{}:{line}:{column}: {message}", path.display()))
                }
                None => input(format!("{}: {message}", path.display())),
            }
        })
    }

    /// The resolved spec as TOML, without `spec_hash` (the hashed canonical text).
    fn canonical_body(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "name = {}", quote(&self.name));
        let _ = writeln!(s, "master_seed = {}", self.master_seed);
        let _ = writeln!(s, "seeds = [{}]", join(self.seed_indices.iter()));
        let _ = writeln!(s, "runs = {}", self.run_count());
        let _ = writeln!(s, "cells = {}", self.cell_count());
        // Written only when on, so that older experiments keep their resolved files and hashes.
        if self.turning_columns {
            let _ = writeln!(s, "{TURNING_KEY} = true");
        }
        for sc in &self.scenarios {
            let _ = writeln!(s, "\n[[scenario]]");
            let _ = writeln!(s, "name = {}", quote(sc.spec.name()));
            let _ = writeln!(s, "source = {}", quote(&sc.source));
            if let Some(d) = &sc.digest {
                let _ = writeln!(s, "sha256 = {}", quote(d));
            }
        }
        for v in &self.variants {
            let _ = writeln!(s, "\n[[variant]]");
            let _ = writeln!(s, "name = {}", quote(&v.name));
            if let Some(only) = &v.only {
                let names = only
                    .iter()
                    .map(|&i| quote(self.scenarios[i].spec.name()))
                    .collect::<Vec<_>>()
                    .join(", ");
                let _ = writeln!(s, "scenarios = [{names}]");
            }
            match v.algorithm {
                Algorithm::Acs(sw) => {
                    let _ = writeln!(s, "program = \"acs\"");
                    let _ = writeln!(s, "store = {}", quote(&kebab(&sw.store)));
                    let _ = writeln!(s, "beta = {}", quote(&kebab(&sw.beta)));
                    let _ = writeln!(s, "global = {}", quote(&kebab(&sw.global)));
                    let _ = writeln!(s, "ends = {}", quote(&kebab(&sw.ends)));
                    let _ = writeln!(s, "meet = {}", quote(&kebab(&sw.meet)));
                }
                // A colony without switches is named by its preset (book, as, mmas, …).
                other => {
                    let program = other.preset_name().unwrap_or("book");
                    let _ = writeln!(s, "program = {}", quote(program));
                }
            }
            if let Some(line) = crate::input::variant_params::toml_line(&v.params) {
                let _ = writeln!(s, "{line}");
            }
        }
        let _ = writeln!(s, "\n[params]");
        for param in acs3d_engine::params::PARAMS {
            let value = (param.get)(&self.fixed);
            // Parameters added after results were committed are written only where they matter,
            // so that the resolved files (and spec hashes) of older experiments stay the same: an
            // AS/MMAS parameter when a variant reads it, `dead_ends` off its default.
            let written = match param.column {
                acs3d_engine::params::Column::Always => true,
                acs3d_engine::params::Column::WhenUsed => {
                    self.variants.iter().any(|v| param.applies.to(&v.algorithm))
                }
                acs3d_engine::params::Column::Never => !value.same(param.default_value()),
            };
            if written && value != acs3d_engine::params::Value::Auto {
                let _ = writeln!(s, "{} = {}", param.name, toml_text(value));
            }
        }
        let _ = writeln!(s, "\n[grid]");
        // Written only when given, so that older experiments keep their hashes.
        if !self.departures.is_empty() {
            let labels = self.departures.iter().map(|d| quote(&d.label));
            let _ = writeln!(
                s,
                "{} = [{}]",
                crate::input::registry::DEPARTURE_AXIS,
                labels.collect::<Vec<_>>().join(", ")
            );
        }
        for axis in &self.grid.0 {
            let values: Vec<String> = axis.values.iter().map(|&v| toml_text(v)).collect();
            let _ = writeln!(s, "{} = [{}]", axis.param.name, values.join(", "));
        }
        s
    }

    /// Hex SHA-256 of the canonical resolved spec.
    pub fn spec_hash(&self) -> String {
        hex(&Sha256::digest(self.canonical_body().as_bytes()))
    }

    /// The `experiment.toml` written into every output folder.
    pub fn resolved_toml(&self) -> String {
        format!(
            "# acs3d experiment as run, every default resolved (docs/tables.md)\nspec_hash = {}\n{}",
            quote(&self.spec_hash()),
            self.canonical_body()
        )
    }
}

fn kebab<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn quote(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("\"{s}\""))
}

fn join<T: fmt::Display>(values: impl Iterator<Item = T>) -> String {
    values.map(|v| v.to_string()).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_depend_on_master_and_index_only() {
        assert_eq!(run_seed(1, 3), run_seed(1, 3));
        assert_ne!(run_seed(1, 3), run_seed(1, 4));
        assert_ne!(run_seed(1, 3), run_seed(2, 3));
    }
}
