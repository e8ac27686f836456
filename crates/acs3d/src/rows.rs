//! The rows of the pinned CSV tables (`docs/tables.md`) as types, with the one writer and the one
//! reader that the runner (tables, journal, assembly), `compare` and `plot` share; and the typed
//! cell key of a grid cell.
//!
//! Numbers are written as Rust's shortest round-trip `{}` of `f64` ([`Num`]) and a value that does
//! not apply is an empty field, so the committed tables stay byte for byte what they were when
//! rows were built with `format!`. Names never need CSV quoting (they are checked where they are
//! read), so a row is its fields joined by commas.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{Context, Result, anyhow, bail};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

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

/// A grid cell: the `name=value` pairs of the grid axes that apply to a variant, in axis order;
/// written `q0=0.9;critical_t=100`, or `default` when there are none.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct CellKey {
    pairs: Vec<(String, String)>,
}

impl CellKey {
    /// The key of the cell without grid axes.
    pub fn default_cell() -> CellKey {
        CellKey::default()
    }

    /// This key with one more pair.
    pub fn with(&self, name: &str, value: impl fmt::Display) -> CellKey {
        let mut key = self.clone();
        key.pairs.push((name.to_string(), value.to_string()));
        key
    }

    /// The pairs in order.
    pub fn pairs(&self) -> &[(String, String)] {
        &self.pairs
    }

    /// Whether the cell sets `name`.
    pub fn has(&self, name: &str) -> bool {
        self.pairs.iter().any(|(k, _)| k == name)
    }

    /// Whether every pair of `self` is also a pair of `other` (the default cell is a subset of
    /// every cell).
    pub fn is_subset_of(&self, other: &CellKey) -> bool {
        self.pairs.iter().all(|p| other.pairs.contains(p))
    }
}

impl fmt::Display for CellKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.pairs.is_empty() {
            return f.write_str("default");
        }
        for (n, (name, value)) in self.pairs.iter().enumerate() {
            if n > 0 {
                f.write_str(";")?;
            }
            write!(f, "{name}={value}")?;
        }
        Ok(())
    }
}

impl FromStr for CellKey {
    type Err = String;

    fn from_str(text: &str) -> Result<CellKey, String> {
        let text = text.trim();
        if text.is_empty() || text == "default" {
            return Ok(CellKey::default());
        }
        let pairs = text
            .split(';')
            .filter(|p| !p.trim().is_empty())
            .map(|pair| {
                pair.split_once('=')
                    .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                    .filter(|(k, v)| !k.is_empty() && !v.is_empty())
                    .ok_or_else(|| format!("cell '{text}': '{pair}' is not name=value"))
            })
            .collect::<Result<_, _>>()?;
        Ok(CellKey { pairs })
    }
}

impl Serialize for CellKey {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for CellKey {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<CellKey, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

/// A row type with its pinned header (`docs/tables.md`): every column must be in a table that
/// is read as rows of this type (extra columns are ignored).
pub trait Pinned {
    const HEADER: &'static str;
}

impl Pinned for ConvergenceRow {
    const HEADER: &'static str = crate::tables::CONVERGENCE_HEADER;
}

impl Pinned for PathRow {
    const HEADER: &'static str = crate::tables::PATHS_HEADER;
}

impl Pinned for TimingRow {
    const HEADER: &'static str = crate::tables::TIMINGS_HEADER;
}

impl Pinned for SummaryRow {
    const HEADER: &'static str = crate::tables::SUMMARY_HEADER;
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
/// ([`crate::registry::axes`]), so this row is written and read by column name rather than derived.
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
}

fn opt_text<T: fmt::Display>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

impl RunRow {
    /// The value of parameter column `name` (empty when it does not apply), if it is one.
    pub fn param(&self, name: &str) -> Option<&str> {
        crate::registry::axis_names()
            .iter()
            .position(|c| *c == name)
            .and_then(|i| self.params.get(i))
            .map(String::as_str)
    }

    /// The row as `runs.csv` writes it, without its `\n` (columns of [`crate::tables::runs_columns`]).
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
        ]);
        fields.join(",")
    }

    /// Parses a record of a table whose header is `header`; columns are found by name, a missing
    /// parameter column reads as empty (tables written before the parameter existed).
    fn from_record(header: &Header, rec: &csv::StringRecord) -> Result<RunRow> {
        let params = crate::registry::axis_names()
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
        })
    }

    /// Parses one `runs.csv` line as [`RunRow::line`] writes it.
    pub fn parse_line(line: &str) -> Result<RunRow> {
        let header = Header::of_columns(&crate::tables::runs_columns());
        let rec = record_of_line(line)?;
        RunRow::from_record(&header, &rec)
    }
}

/// One row of a derived table as a line without its `\n`: the one writer of every serde row.
pub fn line<T: Serialize>(row: &T) -> String {
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .buffer_capacity(256)
        .from_writer(Vec::with_capacity(96));
    // Writing into memory fails only for a type csv cannot flatten, which is a bug of this file.
    writer
        .serialize(row)
        .expect("a table row serializes to CSV");
    let mut bytes = writer.into_inner().unwrap_or_default();
    if bytes.last() == Some(&b'\n') {
        bytes.pop();
    }
    String::from_utf8(bytes).unwrap_or_default()
}

/// A whole derived table: `header`, then one line per row.
pub fn table<T: Serialize>(header: &str, rows: &[T]) -> String {
    let mut text = String::with_capacity(64 * (rows.len() + 1));
    text.push_str(header);
    text.push('\n');
    for row in rows {
        text.push_str(&line(row));
        text.push('\n');
    }
    text
}

fn record_of_line(line: &str) -> Result<csv::StringRecord> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .buffer_capacity(256)
        .from_reader(line.as_bytes());
    reader
        .records()
        .next()
        .ok_or_else(|| anyhow!("empty row"))?
        .context("malformed CSV row")
}

/// Parses one line of a derived table as [`line`] writes it.
pub fn parse_line<T: DeserializeOwned + Pinned>(line: &str) -> Result<T> {
    let header = csv::StringRecord::from(T::HEADER.split(',').collect::<Vec<_>>());
    record_of_line(line)?
        .deserialize(Some(&header))
        .map_err(|e| anyhow!("row '{line}': {}", csv_message(&e)))
}

/// Parses lines of a derived table as [`line`] writes them, one reader for all of them.
pub fn parse_lines<'a, T: DeserializeOwned + Pinned>(
    lines: impl IntoIterator<Item = &'a str>,
) -> Result<Vec<T>> {
    let header = csv::StringRecord::from(T::HEADER.split(',').collect::<Vec<_>>());
    let mut text = String::new();
    for l in lines {
        text.push_str(l);
        text.push('\n');
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    let mut rec = csv::StringRecord::new();
    while reader.read_record(&mut rec).context("malformed CSV row")? {
        let row = rec.deserialize(Some(&header)).map_err(|e| {
            let n = rec.position().map_or(0, |p| p.line());
            anyhow!("row {n}: {}", csv_message(&e))
        })?;
        rows.push(row);
    }
    Ok(rows)
}

/// A csv error without its position prefix (the caller names file and line).
fn csv_message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Deserialize { err, .. } => match err.field() {
            Some(field) => format!("field {}: {}", field + 1, err.kind()),
            None => err.kind().to_string(),
        },
        _ => e.to_string(),
    }
}

/// Column lookup by header name, with file-and-line messages.
struct Header {
    path: PathBuf,
    index: std::collections::HashMap<String, usize>,
}

impl Header {
    fn of(path: &Path, headers: &csv::StringRecord) -> Header {
        Header {
            path: path.to_owned(),
            index: headers
                .iter()
                .enumerate()
                .map(|(i, h)| (h.trim().to_string(), i))
                .collect(),
        }
    }

    fn of_columns(columns: &[&str]) -> Header {
        Header::of(
            Path::new("runs.csv"),
            &csv::StringRecord::from(columns.to_vec()),
        )
    }

    fn at(&self, rec: &csv::StringRecord) -> String {
        let line = rec.position().map_or(0, |p| p.line());
        format!("{}: line {line}", self.path.display())
    }

    fn text<'r>(&self, rec: &'r csv::StringRecord, name: &str) -> Option<&'r str> {
        self.index
            .get(name)
            .map(|&i| rec.get(i).unwrap_or("").trim())
    }

    fn required_text<'r>(&self, rec: &'r csv::StringRecord, name: &str) -> Result<&'r str> {
        self.text(rec, name).ok_or_else(|| {
            anyhow!(
                "{}: line 1: missing column `{name}` in the header",
                self.path.display()
            )
        })
    }

    fn optional<T: FromStr>(&self, rec: &csv::StringRecord, name: &str) -> Result<Option<T>> {
        let text = self.required_text(rec, name)?;
        if text.is_empty() {
            return Ok(None);
        }
        text.parse().map(Some).map_err(|_| {
            anyhow!(
                "{}, column `{name}`: `{text}` is not a valid value",
                self.at(rec)
            )
        })
    }

    fn required<T: FromStr>(&self, rec: &csv::StringRecord, name: &str) -> Result<T> {
        self.optional(rec, name)?.ok_or_else(|| {
            anyhow!(
                "{}, column `{name}`: empty, a value is needed",
                self.at(rec)
            )
        })
    }
}

fn open(path: &Path) -> Result<csv::Reader<std::fs::File>> {
    if !path.is_file() {
        bail!(
            "{} not found: a sweep folder must hold it (see docs/tables.md)",
            path.display()
        );
    }
    csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("{}: cannot open", path.display()))
}

/// Every row of a `runs.csv`, in file order.
pub fn read_runs(path: &Path) -> Result<Vec<RunRow>> {
    let mut reader = open(path)?;
    let headers = reader
        .headers()
        .with_context(|| format!("{}: cannot read the header", path.display()))?
        .clone();
    let header = Header::of(path, &headers);
    let mut rows = Vec::new();
    for rec in reader.records() {
        let rec = rec.with_context(|| format!("{}: malformed CSV", path.display()))?;
        rows.push(RunRow::from_record(&header, &rec)?);
    }
    Ok(rows)
}

/// Every row of a derived table (`convergence.csv`, `paths.csv`, …), streamed to `each` with its
/// line number; columns by header name, so extra columns are ignored.
pub fn read_each<T: DeserializeOwned + Pinned>(
    path: &Path,
    mut each: impl FnMut(u64, T) -> Result<()>,
) -> Result<()> {
    let mut reader = open(path)?;
    let headers = reader
        .headers()
        .with_context(|| format!("{}: cannot read the header", path.display()))?
        .clone();
    if let Some(missing) = T::HEADER
        .split(',')
        .find(|c| !headers.iter().any(|h| h == *c))
    {
        bail!(
            "{}: line 1: missing column `{missing}` in the header",
            path.display()
        );
    }
    let mut rec = csv::StringRecord::new();
    loop {
        let more = reader
            .read_record(&mut rec)
            .with_context(|| format!("{}: malformed CSV", path.display()))?;
        if !more {
            return Ok(());
        }
        let line = rec.position().map_or(0, |p| p.line());
        let row = rec
            .deserialize(Some(&headers))
            .map_err(|e| anyhow!("{}: line {line}: {}", path.display(), csv_message(&e)))?;
        each(line, row)?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_keys_round_trip_and_nest() {
        for text in ["default", "q0=0.9", "q0=0.5;critical_t=100", "tau0=auto"] {
            let key: CellKey = text.parse().unwrap();
            assert_eq!(key.to_string(), text);
        }
        let small: CellKey = "q0=0.9".parse().unwrap();
        let big: CellKey = "q0=0.9;critical_t=100".parse().unwrap();
        let other: CellKey = "q0=0.8".parse().unwrap();
        assert!(small.is_subset_of(&big));
        assert!(!big.is_subset_of(&small));
        assert!(!other.is_subset_of(&big));
        assert!(CellKey::default_cell().is_subset_of(&small));
        assert!(big.has("critical_t") && !small.has("critical_t"));
        assert_eq!(
            CellKey::default()
                .with("q0", 0.9)
                .with("rho", 0.1)
                .to_string(),
            "q0=0.9;rho=0.1"
        );
        assert!("q0".parse::<CellKey>().is_err());
        assert!("q0=".parse::<CellKey>().is_err());
    }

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
        };
        let text = line(&row);
        assert_eq!(text, "3,0,,24,0.30000000000000004,7,2,1");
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
            crate::tables::SUMMARY_HEADER.split(',').count()
        );
    }
}
