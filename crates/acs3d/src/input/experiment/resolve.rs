//! An experiment file resolved: presets and bases filled in, scenarios loaded, every value
//! checked, each refusal located in the file (a key or a quoted string) for its line and column.

use std::collections::BTreeSet;
use std::path::Path;

use acs3d_engine::colony::{MeetRule, Switches};
use acs3d_engine::{Algorithm, ColonyParams};
use anyhow::Result;

use super::expand::{expand_cells, with_departures};
use super::parse::{ExperimentFile, Seeds, VariantEntry};
use super::{
    Cell, DEFAULT_MASTER_SEED, Departure, Experiment, MAX_CELLS, MAX_RUNS, MAX_SEEDS,
    ScenarioEntry, Variant,
};
use crate::input::currents_file::{format_iso8601, parse_iso8601};
use crate::input::registry::{DEPARTURE_AXIS, FixedValues, GridAxes};
use crate::input::scenario_file::{self, check_name};
use crate::support::error::{bad_input, bad_input_in, input};

/// Where in the experiment file a refused value is, for its line and column.
#[derive(Debug)]
pub(super) enum Place {
    /// `key = …` in a section (`None`: the top level).
    Key(Option<&'static str>, String),
    /// A quoted string: a scenario source or a variant name.
    Quoted(String),
}

/// An error of [`Experiment::resolve`] and where in the file it is; [`Experiment::load`] writes
/// it as `FILE:LINE:COLUMN: message`.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub(super) struct Located {
    pub(super) place: Place,
    message: String,
}

/// `err` (its whole chain, on one line) located at `place`.
pub(super) fn at(place: Place) -> impl FnOnce(anyhow::Error) -> anyhow::Error {
    move |err| {
        Located {
            place,
            message: crate::support::error::one_line(&format!("{err:#}")),
        }
        .into()
    }
}

/// The parameter an engine error names, if it is a range error.
pub(super) fn parameter_of(err: &acs3d_engine::ColonyError) -> Option<&'static str> {
    match err {
        acs3d_engine::ColonyError::InvalidParameter { name, .. } => Some(name),
        _ => None,
    }
}

impl Experiment {
    pub(super) fn resolve(
        file: ExperimentFile,
        base: &Path,
        max_memory_bytes: u64,
    ) -> Result<Experiment> {
        check_name("experiment name", &file.name).map_err(at(Place::Key(None, "name".into())))?;
        if file.scenarios.is_empty() {
            return Err(at(Place::Key(None, "scenarios".into()))(input(
                "scenarios is empty: give at least one",
            )));
        }
        let mut scenarios = Vec::new();
        // Whether each scenario's currents change with time (a departure axis needs it).
        let mut clocked = Vec::new();
        let mut names = BTreeSet::new();
        for source in &file.scenarios {
            let loaded =
                scenario_file::load_within(source, base, max_memory_bytes).map_err(|e| {
                    // An error inside the scenario file names its own file and line.
                    if e.to_string().starts_with("unknown scenario") {
                        at(Place::Quoted(source.clone()))(e)
                    } else {
                        e
                    }
                })?;
            if !names.insert(loaded.spec.name().to_string()) {
                return Err(at(Place::Quoted(source.clone()))(input(format!(
                    "scenario {} is listed twice",
                    loaded.spec.name()
                ))));
            }
            clocked.push(loaded.clock.is_some());
            scenarios.push(ScenarioEntry {
                source: source.clone(),
                spec: loaded.spec,
                digest: loaded.digest,
                by_departure: Vec::new(),
            });
        }
        if file.variants.is_empty() {
            return Err(at(Place::Key(None, "variants".into()))(input(
                "variants is empty: give at least one",
            )));
        }
        let mut variants = Vec::new();
        let mut vnames = BTreeSet::new();
        for entry in file.variants {
            let name = match &entry {
                VariantEntry::Preset(name) => name.clone(),
                VariantEntry::Custom(c) => c.name.clone(),
            };
            let variant = resolve_variant(entry, &scenarios).map_err(at(Place::Quoted(name)))?;
            if !vnames.insert(variant.name.clone()) {
                return Err(at(Place::Quoted(variant.name.clone()))(input(format!(
                    "variant {} is listed twice",
                    variant.name
                ))));
            }
            variants.push(variant);
        }
        let seeds_at = || at(Place::Key(None, "seeds".into()));
        let seed_count = match &file.seeds {
            Seeds::Count(n) => *n,
            Seeds::List(list) => list.len() as u64,
        };
        if seed_count > MAX_SEEDS {
            return Err(seeds_at()(input(format!(
                "seeds: {seed_count} seeds, at most {MAX_SEEDS}"
            ))));
        }
        let seed_indices = match file.seeds {
            Seeds::Count(0) => return Err(seeds_at()(input("seeds = 0: need at least one seed"))),
            Seeds::Count(n) => (0..n).collect(),
            Seeds::List(list) => {
                if list.is_empty() {
                    return Err(seeds_at()(input(
                        "seeds = []: need at least one seed index",
                    )));
                }
                let mut seen = BTreeSet::new();
                for &s in &list {
                    if !seen.insert(s) {
                        return Err(seeds_at()(input(format!(
                            "seeds: index {s} is listed twice"
                        ))));
                    }
                }
                list
            }
        };
        let mut fixed = ColonyParams::default();
        for (param, value) in &file.params.0 {
            (param.set)(&mut fixed, *value);
        }
        let departures = resolve_departures(file.grid.departures.as_deref())?;
        let g = &file.grid.axes;
        for axis in &g.0 {
            if file.params.contains(axis.param.name) {
                return Err(at(Place::Key(Some("grid"), axis.param.name.into()))(input(
                    format!(
                        "{} is both in [params] and in [grid]: give it in one of them",
                        axis.param.name
                    ),
                )));
            }
        }
        check_axes(g)?;
        if let Err(e) = fixed.validate() {
            let key = parameter_of(&e).unwrap_or_default().to_string();
            return Err(at(Place::Key(Some("params"), key))(bad_input_in(
                "[params]".to_string(),
            )(e)));
        }
        check_size(
            &variants,
            &scenarios,
            g,
            departures.len().max(1),
            seed_count,
        )?;
        load_departures(
            &mut scenarios,
            &clocked,
            &departures,
            base,
            max_memory_bytes,
        )?;
        let cells: Vec<Vec<Cell>> = variants
            .iter()
            .map(|v| {
                let cells = expand_cells(
                    &v.algorithm,
                    &crate::input::variant_params::apply(&fixed, &v.params),
                    &crate::input::variant_params::axes(g, &v.params),
                );
                with_departures(cells, &departures)
            })
            .collect();
        for (v, list) in variants.iter().zip(&cells) {
            for cell in list {
                if let Err(e) = cell.params.validate() {
                    // The value names the cell; the cell key would spell it out in full.
                    let key = parameter_of(&e).unwrap_or_default();
                    return Err(at(Place::Key(Some("grid"), key.to_string()))(bad_input_in(
                        format!("[grid] {key} of variant {}", v.name),
                    )(
                        e
                    )));
                }
            }
        }
        let turning_columns = file.turning.unwrap_or(false)
            || scenarios.iter().any(|s| s.spec.turn_limit().is_some());
        Ok(Experiment {
            name: file.name,
            master_seed: file.master_seed.unwrap_or(DEFAULT_MASTER_SEED),
            seed_indices,
            scenarios,
            variants,
            fixed,
            grid: file.grid.axes,
            departures,
            cells,
            turning_columns,
        })
    }
}

/// Resolves a variant's `scenarios` list (names or sources) to indices into `scenarios`.
fn resolve_only(
    variant: &str,
    only: Option<Vec<String>>,
    scenarios: &[ScenarioEntry],
) -> Result<Option<Vec<usize>>> {
    let Some(list) = only else {
        return Ok(None);
    };
    if list.is_empty() {
        return Err(input(format!(
            "variant {variant}: scenarios = []: name at least one scenario, or leave the key out"
        )));
    }
    let mut indices = BTreeSet::new();
    for name in &list {
        let index = scenarios
            .iter()
            .position(|s| s.spec.name() == name || &s.source == name)
            .ok_or_else(|| {
                input(format!(
                    "variant {variant}: scenarios: '{name}' is not one of the experiment's scenarios"
                ))
            })?;
        indices.insert(index);
    }
    Ok(Some(indices.into_iter().collect()))
}

fn resolve_variant(entry: VariantEntry, scenarios: &[ScenarioEntry]) -> Result<Variant> {
    match entry {
        VariantEntry::Preset(name) => {
            let algorithm = Algorithm::preset(&name).map_err(bad_input)?;
            Ok(Variant {
                name,
                algorithm,
                only: None,
                params: FixedValues::default(),
            })
        }
        VariantEntry::Custom(c) => {
            check_name("variant name", &c.name)?;
            let only = resolve_only(&c.name, c.scenarios.clone(), scenarios)?;
            let params = c.params.clone();
            let base = match &c.base {
                Some(b) => match Algorithm::preset(b)
                    .map_err(bad_input_in(format!("variant {}: base", c.name)))?
                {
                    Algorithm::Acs(sw) => Some(sw),
                    // A colony without switches (book, as, mmas, any later one).
                    other => {
                        let switches = [
                            c.store.is_some(),
                            c.beta.is_some(),
                            c.global.is_some(),
                            c.ends.is_some(),
                            c.meet.is_some(),
                        ];
                        if switches.contains(&true) {
                            return Err(input(format!(
                                "variant {}: base = \"{b}\" has no switches to change",
                                c.name
                            )));
                        }
                        crate::input::variant_params::check(&c.name, &other, &params)?;
                        return Ok(Variant {
                            name: c.name,
                            algorithm: other,
                            only,
                            params,
                        });
                    }
                },
                None => None,
            };
            let missing = |field: &str| {
                input(format!(
                    "variant {}: missing {field} (give it, or a base preset)",
                    c.name
                ))
            };
            let store = c
                .store
                .or(base.map(|b| b.store))
                .ok_or_else(|| missing("store"))?;
            let beta = c
                .beta
                .or(base.map(|b| b.beta))
                .ok_or_else(|| missing("beta"))?;
            let global = c
                .global
                .or(base.map(|b| b.global))
                .ok_or_else(|| missing("global"))?;
            let ends = c
                .ends
                .or(base.map(|b| b.ends))
                .ok_or_else(|| missing("ends"))?;
            let meet = c
                .meet
                .or(base.map(|b| b.meet))
                .unwrap_or(MeetRule::SharedNode);
            let algorithm = Algorithm::Acs(Switches {
                store,
                beta,
                global,
                ends,
                meet,
            });
            crate::input::variant_params::check(&c.name, &algorithm, &params)?;
            Ok(Variant {
                name: c.name,
                algorithm,
                only,
                params,
            })
        }
    }
}

fn check_axes(g: &GridAxes) -> Result<()> {
    for axis in &g.0 {
        let key = axis.param.name;
        if axis.values.is_empty() {
            return Err(input(format!(
                "[grid] {key} = []: a grid axis needs at least one value"
            )));
        }
        for (i, a) in axis.values.iter().enumerate() {
            if axis.values[..i].iter().any(|b| b.same(*a)) {
                return Err(input(format!("[grid] {key}: value {a} is listed twice")));
            }
        }
    }
    Ok(())
}

/// The grid's `departure` axis as written: each an ISO 8601 instant (the forms the scenario key
/// `currents = { departure = … }` takes), none twice; refused at the value, else at the key.
fn resolve_departures(written: Option<&[String]>) -> Result<Vec<Departure>> {
    let Some(written) = written else {
        return Ok(Vec::new());
    };
    let key = || Place::Key(Some("grid"), DEPARTURE_AXIS.to_string());
    if written.is_empty() {
        return Err(at(key())(input(format!(
            "[grid] {DEPARTURE_AXIS} = []: a grid axis needs at least one value"
        ))));
    }
    let mut departures: Vec<Departure> = Vec::with_capacity(written.len());
    for text in written {
        let epoch_s = parse_iso8601(text).map_err(|reason| {
            at(Place::Quoted(text.clone()))(input(format!(
                "[grid] {DEPARTURE_AXIS} '{text}': {reason}"
            )))
        })?;
        let label = format_iso8601(epoch_s);
        // The label is the cell key: two departures within a second of each other would
        // share one.
        if departures.iter().any(|d| d.label == label) {
            return Err(at(Place::Quoted(text.clone()))(input(format!(
                "[grid] {DEPARTURE_AXIS} '{text}': {label} is listed twice (to the second)"
            ))));
        }
        departures.push(Departure { label, epoch_s });
    }
    Ok(departures)
}

/// Each scenario loaded again at every departure (its own `departure` replaced); a scenario
/// whose currents do not change with time cannot take a departure axis.
fn load_departures(
    scenarios: &mut [ScenarioEntry],
    clocked: &[bool],
    departures: &[Departure],
    base: &Path,
    max_memory_bytes: u64,
) -> Result<()> {
    if departures.is_empty() {
        return Ok(());
    }
    let key = || Place::Key(Some("grid"), DEPARTURE_AXIS.to_string());
    for (entry, &clocked) in scenarios.iter_mut().zip(clocked) {
        if !clocked {
            let name = entry.spec.name();
            let shown = if entry.source == name {
                name.to_string()
            } else {
                format!("{name} ({})", entry.source)
            };
            return Err(at(key())(input(format!(
                "[grid] {DEPARTURE_AXIS}: scenario {shown} has no currents that change with time; a departure axis needs currents = {{ file = \"…\", departure = \"ISO 8601\" }} in every scenario of the experiment"
            ))));
        }
        for departure in departures {
            let loaded = scenario_file::load_departure(
                &entry.source,
                base,
                max_memory_bytes,
                departure.epoch_s,
            )
            .map_err(|e| {
                // A read stopped by a signal is not bad input (exit 130).
                if e.chain()
                    .any(|c| c.is::<crate::support::error::Interrupted>())
                {
                    return e;
                }
                at(key())(input(format!(
                    "[grid] {DEPARTURE_AXIS} {}: scenario {}: {}",
                    departure.label,
                    entry.source,
                    crate::support::error::one_line(&format!("{e:#}"))
                )))
            })?;
            entry.by_departure.push(loaded.spec);
        }
    }
    Ok(())
}

/// Refuses an experiment with more cells or runs than [`MAX_CELLS`] / [`MAX_RUNS`], from the axis
/// lengths alone (`departures`: the departure axis's length, 1 without one).
fn check_size(
    variants: &[Variant],
    scenarios: &[ScenarioEntry],
    g: &GridAxes,
    departures: usize,
    seeds: u64,
) -> Result<()> {
    let mut cells: u64 = 0;
    for v in variants {
        let per_scenario =
            g.0.iter()
                .filter(|a| a.param.applies.to(&v.algorithm))
                .try_fold(departures as u64, |n, a| {
                    n.checked_mul(a.values.len() as u64)
                });
        let on = v.only.as_ref().map_or(scenarios.len(), Vec::len) as u64;
        cells = per_scenario
            .and_then(|n| n.checked_mul(on))
            .and_then(|n| n.checked_add(cells))
            .unwrap_or(u64::MAX);
    }
    if cells > MAX_CELLS {
        return Err(input(format!(
            "[grid]: {cells} cells over scenarios × variants, at most {MAX_CELLS}"
        )));
    }
    let runs = cells.saturating_mul(seeds);
    if runs > MAX_RUNS {
        return Err(input(format!(
            "{runs} runs ({cells} cells × {seeds} seeds), at most {MAX_RUNS}"
        )));
    }
    Ok(())
}
