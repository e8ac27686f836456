//! The rows of the pinned CSV tables (`docs/tables.md`) as types, with the one writer and the one
//! reader that the runner (tables, journal, assembly), `compare` and `plot` share; and the typed
//! cell key of a grid cell.
//!
//! Numbers are written as Rust's shortest round-trip `{}` of `f64` ([`Num`]) and a value that does
//! not apply is an empty field, so the committed tables stay byte for byte what they were when
//! rows were built with `format!`. Names never need CSV quoting (they are checked where they are
//! read), so a row is its fields joined by commas.

use std::fmt;

use anyhow::Result;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

mod io;

pub use crate::input::cell_key::CellKey;
use io::{Header, record_of_line};
pub use io::{line, parse_line, parse_lines, read_each, read_runs, runs_header_of, table};

/// The columns of `runs.csv` before the parameter columns (one per registry parameter, in
/// [`crate::input::registry::axes`] order) and after them.
const RUNS_LEAD: [&str; 4] = ["run_id", "scenario", "variant", "cell"];
const RUNS_TAIL: [&str; 9] = [
    "global_rule",
    "seed_index",
    "seed",
    "best",
    "best_iteration",
    "optimum",
    "gap",
    "dead_ants",
    "status",
];
/// The turning columns of `runs.csv` (the best path's [`acs3d_engine::Turning`]), last, after
/// [`MEASURE_COLUMNS`]; a table has them only when its experiment asks for them ([`table_columns`]).
pub const TURNING_COLUMNS: [&str; 3] = ["turning_deg", "largest_turn_deg", "turns_over_1deg"];
/// The measure columns of `runs.csv`, in every table after [`RUNS_TAIL`]: the unit of `best` and `optimum`, the
/// best path's [`acs3d_engine::path_measures`] (as `run --json` reports them), and whether the
/// earliest-arrival optimum of currents that change with time was exact (FIFO, docs/currents.md).
pub const MEASURE_COLUMNS: [&str; 5] = ["unit", "length_km", "travel_s", "energy_wh", "fifo"];
/// The numeric [`MEASURE_COLUMNS`].
pub const MEASURE_NUMBERS: [&str; 3] = ["length_km", "travel_s", "energy_wh"];
/// The values of `fifo` (the words of `optimum --departures`'s column of that name); empty for a
/// scenario whose costs do not depend on the time.
pub const FIFO_VALUES: [&str; 2] = ["guaranteed", "not-guaranteed"];

/// Every column of `runs.csv`, in order.
pub fn runs_columns() -> Vec<&'static str> {
    let mut columns = RUNS_LEAD.to_vec();
    columns.extend(crate::input::registry::axis_names());
    columns.extend(RUNS_TAIL);
    columns.extend(MEASURE_COLUMNS);
    columns.extend(TURNING_COLUMNS);
    columns
}

/// The columns of a `runs.csv` holding `rows`: every parameter column that is always written,
/// and one added with AS and MMAS ([`Column::WhenUsed`]) only when some row has a value for it
/// (a variant that reads it), so that tables without those variants keep their old columns.
///
/// The [`TURNING_COLUMNS`] come last, with `turning` (the experiment's `turning_columns`,
/// docs/tables.md): a rule of the experiment, not of the rows, so that they are there even when
/// no run found a path. The [`MEASURE_COLUMNS`] come before them, in every table.
///
/// [`Column::WhenUsed`]: acs3d_engine::params::Column::WhenUsed
pub fn table_columns(rows: &[RunRow], turning: bool) -> Vec<&'static str> {
    let names = crate::input::registry::axis_names();
    let mut columns = RUNS_LEAD.to_vec();
    for (i, param) in crate::input::registry::columns().enumerate() {
        let always = param.column == acs3d_engine::params::Column::Always;
        if always
            || rows
                .iter()
                .any(|r| r.params.get(i).is_some_and(|v| !v.is_empty()))
        {
            columns.push(names[i]);
        }
    }
    columns.extend(RUNS_TAIL);
    columns.extend(MEASURE_COLUMNS);
    if turning {
        columns.extend(TURNING_COLUMNS);
    }
    columns
}

/// The header line of `runs.csv`.
pub fn runs_header() -> String {
    runs_columns().join(",")
}

/// Position of `name` in a `runs.csv` row.
pub fn runs_column(name: &str) -> Option<usize> {
    runs_columns().iter().position(|c| *c == name)
}
pub const CONVERGENCE_HEADER: &str = "run_id,iteration,best_so_far,iteration_best,iteration_mean,ants_finished,beta,join_best,evaluations";
pub const SUMMARY_HEADER: &str = "scenario,variant,cell,iteration,n,best_mean,best_sd,best_median,best_q1,best_q3,best_min,best_max,gap_mean,gap_sd,gap_median,gap_q1,gap_q3,gap_min,gap_max";
pub const PATHS_HEADER: &str = "run_id,position,plane,i,k,x,y,z,east,north,elevation_m,speed_mps";
pub const TIMINGS_HEADER: &str = "run_id,wall_seconds";

/// A float as the tables write it: Rust's shortest round-trip `{}` ("1", not "1.0").
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Num, D::Error> {
        let text = String::deserialize(d)?;
        text.trim()
            .parse()
            .map(Num)
            .map_err(|_| serde::de::Error::custom(format!("'{text}' is not a number")))
    }
}

/// An optional float as a [`Num`] field (empty when `None`).
pub fn num(x: Option<f64>) -> Option<Num> {
    x.map(Num)
}

/// The value of an optional [`Num`] field.
pub fn value(x: Option<Num>) -> Option<f64> {
    x.map(|n| n.0)
}

/// A row type with its pinned header (`docs/tables.md`): every column must be in a table that
/// is read as rows of this type (extra columns are ignored).
pub trait Pinned {
    const HEADER: &'static str;
    /// Columns of [`Pinned::HEADER`] that a table written before they existed may lack (their
    /// fields read as `None`).
    const ADDED: &'static [&'static str] = &[];
}

impl Pinned for ConvergenceRow {
    const HEADER: &'static str = CONVERGENCE_HEADER;
    const ADDED: &'static [&'static str] = &["evaluations"];
}

impl Pinned for PathRow {
    const HEADER: &'static str = PATHS_HEADER;
    const ADDED: &'static [&'static str] = &["speed_mps"];
}

impl Pinned for TimingRow {
    const HEADER: &'static str = TIMINGS_HEADER;
}

impl Pinned for SummaryRow {
    const HEADER: &'static str = SUMMARY_HEADER;
}

/// One row of `convergence.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceRow {
    pub run_id: u64,
    pub iteration: u64,
    pub best_so_far: Option<Num>,
    pub iteration_best: Option<Num>,
    pub iteration_mean: Option<Num>,
    pub ants_finished: u64,
    pub beta: Num,
    pub join_best: u8,
    /// Ant constructions so far, this iteration's included (docs/tables.md); `None` only when
    /// read from a table written before the column existed.
    #[serde(default)]
    pub evaluations: Option<u64>,
}

/// One row of `paths.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathRow {
    pub run_id: u64,
    pub position: u64,
    pub plane: u64,
    pub i: u64,
    pub k: u64,
    pub x: Num,
    pub y: Num,
    pub z: Num,
    /// Map coordinates (`Scenario::map_position`, docs/tables.md).
    pub east: Num,
    pub north: Num,
    pub elevation_m: Num,
    /// The through-water speed (m/s) held from this node to the next; empty on the goal, without
    /// a vehicle speed model, or read from a table written before the column existed.
    #[serde(default)]
    pub speed_mps: Option<Num>,
}

/// One row of `timings.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    pub run_id: u64,
    pub wall_seconds: Num,
}

/// The seven statistics of one quantity in a summary row (all empty with no values).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub mean: Option<Num>,
    pub sd: Option<Num>,
    pub median: Option<Num>,
    pub q1: Option<Num>,
    pub q3: Option<Num>,
    pub min: Option<Num>,
    pub max: Option<Num>,
}

/// One row of `convergence_summary.csv` (written flat: the `best_*` then the `gap_*` columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub scenario: String,
    pub variant: String,
    pub cell: CellKey,
    pub iteration: u64,
    pub n: u64,
    pub best_mean: Option<Num>,
    pub best_sd: Option<Num>,
    pub best_median: Option<Num>,
    pub best_q1: Option<Num>,
    pub best_q3: Option<Num>,
    pub best_min: Option<Num>,
    pub best_max: Option<Num>,
    pub gap_mean: Option<Num>,
    pub gap_sd: Option<Num>,
    pub gap_median: Option<Num>,
    pub gap_q1: Option<Num>,
    pub gap_q3: Option<Num>,
    pub gap_min: Option<Num>,
    pub gap_max: Option<Num>,
}

impl SummaryRow {
    /// A row from its identity and the statistics of best and gap.
    pub fn new(
        (scenario, variant, cell): (String, String, CellKey),
        iteration: u64,
        n: u64,
        best: Stats,
        gap: Stats,
    ) -> SummaryRow {
        SummaryRow {
            scenario,
            variant,
            cell,
            iteration,
            n,
            best_mean: best.mean,
            best_sd: best.sd,
            best_median: best.median,
            best_q1: best.q1,
            best_q3: best.q3,
            best_min: best.min,
            best_max: best.max,
            gap_mean: gap.mean,
            gap_sd: gap.sd,
            gap_median: gap.median,
            gap_q1: gap.q1,
            gap_q3: gap.q3,
            gap_min: gap.min,
            gap_max: gap.max,
        }
    }
}

/// One row of `runs.csv`. The parameter columns are those of the registry
/// ([`crate::input::registry::axes`]), so this row is written and read by column name rather than derived.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub run_id: u64,
    pub scenario: String,
    pub variant: String,
    pub cell: CellKey,
    /// One value per registry axis, in registry order; empty when it does not apply.
    pub params: Vec<String>,
    pub global_rule: String,
    pub seed_index: u64,
    pub seed: u64,
    pub best: Option<f64>,
    pub best_iteration: Option<u64>,
    pub optimum: Option<f64>,
    pub gap: Option<f64>,
    pub dead_ants: Option<u64>,
    /// `ok` or `no_path`.
    pub status: String,
    /// The best path's turning (`turning_deg`, `largest_turn_deg`, `turns_over_1deg`); `None`
    /// without a path, or read from a table without those columns.
    pub turning: Option<acs3d_engine::Turning>,
    /// The unit of `best` and `optimum` ([`acs3d_engine::Scenario::unit`]: km, s, Wh, …); empty
    /// when read from a table without the column.
    pub unit: String,
    /// The best path's length (km), time (s) and energy (Wh), each `None` where the scenario
    /// does not define it (docs/tables.md) or without a path.
    pub length_km: Option<f64>,
    pub travel_s: Option<f64>,
    pub energy_wh: Option<f64>,
    /// One of [`FIFO_VALUES`] for currents that change with time, else empty.
    pub fifo: String,
}

fn opt_text<T: fmt::Display>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

impl RunRow {
    /// The value of parameter column `name` (empty when it does not apply), if it is one.
    pub fn param(&self, name: &str) -> Option<&str> {
        crate::input::registry::axis_names()
            .iter()
            .position(|c| *c == name)
            .and_then(|i| self.params.get(i))
            .map(String::as_str)
    }

    /// The row as `runs.csv` writes it, without its `\n` (columns of [`runs_columns`]).
    pub fn line(&self) -> String {
        let mut fields = vec![
            self.run_id.to_string(),
            self.scenario.clone(),
            self.variant.clone(),
            self.cell.to_string(),
        ];
        fields.extend(self.params.iter().cloned());
        fields.extend([
            self.global_rule.clone(),
            self.seed_index.to_string(),
            self.seed.to_string(),
            opt_text(self.best),
            opt_text(self.best_iteration),
            opt_text(self.optimum),
            opt_text(self.gap),
            opt_text(self.dead_ants),
            self.status.clone(),
            self.unit.clone(),
            opt_text(self.length_km),
            opt_text(self.travel_s),
            opt_text(self.energy_wh),
            self.fifo.clone(),
            opt_text(self.turning.map(|t| t.total_deg)),
            opt_text(self.turning.map(|t| t.max_deg)),
            opt_text(self.turning.map(|t| t.turns_over_1deg)),
        ]);
        fields.join(",")
    }

    /// The row restricted to `columns` (a subset of [`runs_columns`], in its order), as a
    /// `runs.csv` of those columns writes it.
    pub fn line_in(&self, columns: &[&str]) -> String {
        let all = runs_columns();
        let line = self.line();
        let fields: Vec<&str> = line.split(',').collect();
        columns
            .iter()
            .filter_map(|c| all.iter().position(|a| a == c).map(|i| fields[i]))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Parses a record of a table whose header is `header`; columns are found by name, a missing
    /// parameter column reads as empty (tables written before the parameter existed).
    fn from_record(header: &Header, rec: &csv::StringRecord) -> Result<RunRow> {
        let params = crate::input::registry::axis_names()
            .into_iter()
            .map(|name| header.text(rec, name).unwrap_or_default().to_string())
            .collect();
        Ok(RunRow {
            run_id: header.required(rec, "run_id")?,
            scenario: header.required_text(rec, "scenario")?.to_string(),
            variant: header.required_text(rec, "variant")?.to_string(),
            cell: header.required(rec, "cell")?,
            params,
            global_rule: header
                .text(rec, "global_rule")
                .unwrap_or_default()
                .to_string(),
            seed_index: header.required(rec, "seed_index")?,
            seed: header.required(rec, "seed")?,
            best: header.optional(rec, "best")?,
            best_iteration: header.optional(rec, "best_iteration")?,
            optimum: header.optional(rec, "optimum")?,
            gap: header.optional(rec, "gap")?,
            dead_ants: header.optional(rec, "dead_ants")?,
            status: header.required_text(rec, "status")?.to_string(),
            turning: match (
                header.added(rec, "turning_deg")?,
                header.added(rec, "largest_turn_deg")?,
                header.added(rec, "turns_over_1deg")?,
            ) {
                (Some(total_deg), Some(max_deg), Some(turns_over_1deg)) => {
                    Some(acs3d_engine::Turning {
                        total_deg,
                        max_deg,
                        turns_over_1deg,
                    })
                }
                _ => None,
            },
            unit: header.text(rec, "unit").unwrap_or_default().to_string(),
            length_km: header.added(rec, "length_km")?,
            travel_s: header.added(rec, "travel_s")?,
            energy_wh: header.added(rec, "energy_wh")?,
            fifo: header.text(rec, "fifo").unwrap_or_default().to_string(),
        })
    }

    /// Parses one `runs.csv` line as [`RunRow::line`] writes it.
    pub fn parse_line(line: &str) -> Result<RunRow> {
        let header = Header::of_columns(&runs_columns());
        let rec = record_of_line(line)?;
        RunRow::from_record(&header, &rec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_as_rust_display_and_absent_values_as_empty_fields() {
        let row = ConvergenceRow {
            run_id: 3,
            iteration: 0,
            best_so_far: None,
            iteration_best: num(Some(24.0)),
            iteration_mean: num(Some(0.1 + 0.2)),
            ants_finished: 7,
            beta: Num(2.0),
            join_best: 1,
            evaluations: Some(20),
        };
        let text = line(&row);
        assert_eq!(text, "3,0,,24,0.30000000000000004,7,2,1,20");
        let back: ConvergenceRow = parse_line(&text).unwrap();
        assert_eq!(back, row);
        assert_eq!(line(&Num(1e21)), format!("{}", 1e21));
    }

    #[test]
    fn a_summary_row_keeps_the_pinned_column_order() {
        let row = SummaryRow::new(
            ("s".into(), "v".into(), "q0=0.9".parse().unwrap()),
            4,
            2,
            Stats {
                mean: num(Some(1.5)),
                ..Stats::default()
            },
            Stats::default(),
        );
        assert_eq!(line(&row), "s,v,q0=0.9,4,2,1.5,,,,,,,,,,,,,");
        assert_eq!(
            line(&row).split(',').count(),
            SUMMARY_HEADER.split(',').count()
        );
    }
}
