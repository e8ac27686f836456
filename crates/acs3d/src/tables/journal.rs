//! The per-run journal: each finished run is one file `DIR/.journal/run-<id>.csv`, written under a
//! temporary name and renamed, so a sweep killed at any moment loses only runs in flight.
//!
//! An entry holds the run's id and its experiment's `spec_hash`, then the run's rows of every
//! table in sections with counts, and ends with the SHA-256 of everything before it, so an entry
//! copied from another experiment or renamed to another run is detected and redone:
//!
//! ```text
//! acs3d-journal 6 run 17 spec <spec_hash>
//! runs 1
//! <runs.csv row>
//! convergence 400
//! <convergence.csv rows>
//! paths 22
//! <paths.csv rows>
//! timings 1
//! <timings.csv row>
//! sha256 <hex>
//! ```
//!
//! `DIR/.journal/meta.toml` names the experiment (`spec_hash`) and the shard of the folder.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::input::scenario_file::hex;
use crate::support::fsutil::{write_atomic, write_atomic_unsynced};
use crate::tables::one_run::RunRows;
use crate::tables::rows::{self, RunRow};

pub const JOURNAL_DIR: &str = ".journal";
pub const META_FILE: &str = "meta.toml";

/// What a sweep folder holds: which experiment, which shard, how many runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    pub spec_hash: String,
    pub experiment: String,
    /// Shard K of N (1-based); 1 of 1 for an unsharded sweep.
    pub shard: usize,
    pub shards: usize,
    /// Runs of the whole experiment.
    pub total_runs: usize,
}

impl Meta {
    /// Whether run `id` belongs to this folder's shard: shard (id mod N) + 1.
    pub fn owns(&self, id: usize) -> bool {
        id % self.shards + 1 == self.shard
    }

    /// The run ids of this shard, ascending.
    pub fn run_ids(&self) -> impl Iterator<Item = usize> + use<> {
        (self.shard - 1..self.total_runs).step_by(self.shards)
    }
}

pub fn journal_dir(dir: &Path) -> PathBuf {
    dir.join(JOURNAL_DIR)
}

pub fn entry_path(dir: &Path, id: usize) -> PathBuf {
    journal_dir(dir).join(format!("run-{id}.csv"))
}

/// What to say of a folder holding an interrupted sweep (its journal, no `runs.csv` yet): how
/// many runs are saved and the command that resumes it. `None` for any other folder.
pub fn unfinished(dir: &Path) -> Option<String> {
    if dir.join("runs.csv").exists() {
        return None;
    }
    let meta = read_meta(dir).ok().flatten()?;
    let saved = std::fs::read_dir(journal_dir(dir))
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .filter(|e| {
                    let name = e.file_name();
                    let name = name.to_string_lossy();
                    name.starts_with("run-") && name.ends_with(".csv")
                })
                .count()
        })
        .unwrap_or(0);
    let shard = if meta.shards > 1 {
        format!(" --shard {}/{}", meta.shard, meta.shards)
    } else {
        String::new()
    };
    Some(format!(
        "{}: unfinished sweep of experiment '{}' ({saved} of {} runs saved, no runs.csv yet): \
         resume with: acs3d sweep EXPERIMENT.toml --out {}{shard} --resume (EXPERIMENT.toml: \
         the file it was started from), then run this again",
        dir.display(),
        meta.experiment,
        meta.total_runs,
        crate::support::shell::command([dir.as_os_str()])
    ))
}

pub fn read_meta(dir: &Path) -> Result<Option<Meta>> {
    let path = journal_dir(dir).join(META_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let meta: Meta = toml::from_str(&text).map_err(|e| {
        anyhow!(
            "{}: {}",
            path.display(),
            crate::support::error::one_line(e.message())
        )
    })?;
    Ok(Some(meta))
}

pub fn write_meta(dir: &Path, meta: &Meta) -> Result<()> {
    let text = toml::to_string(meta).context("cannot encode journal meta")?;
    write_atomic(&journal_dir(dir).join(META_FILE), text.as_bytes())
}

/// The format version written in the first line of every entry; entries of another version are
/// redone. 3: paths rows carry `east,north,elevation_m`; 4: convergence rows carry `evaluations`;
/// 5: runs rows carry the turning columns; 6: runs rows carry the measure columns (`unit`,
/// `length_km`, `travel_s`, `energy_wh`, `fifo`) and paths rows `speed_mps`.
pub const FORMAT: u32 = 6;

/// What changed in the tables at [`FORMAT`], for the message that refuses an older journal.
const FORMAT_CHANGE: &str = "runs.csv gained the columns unit, length_km, travel_s, energy_wh and fifo, paths.csv the column speed_mps";

/// Refuses, in one line, a folder whose journal was written in another [`FORMAT`] (an
/// unfinished sweep of another acs3d version): its entries would be run again or misread, so
/// `sweep --resume` and `merge` stop instead. Only the first line of one entry is read.
pub fn check_format(dir: &Path) -> Result<()> {
    use std::io::BufRead as _;
    let Ok(entries) = std::fs::read_dir(journal_dir(dir)) else {
        return Ok(());
    };
    let entry = entries.flatten().find(|e| {
        let name = e.file_name();
        let name = name.to_string_lossy();
        name.starts_with("run-") && name.ends_with(".csv")
    });
    let Some(file) = entry.and_then(|e| std::fs::File::open(e.path()).ok()) else {
        return Ok(());
    };
    let mut head = String::new();
    let _ = std::io::BufReader::new(file).read_line(&mut head);
    let mut words = head.split(' ');
    match (words.next(), words.next()) {
        (Some("acs3d-journal"), Some(version)) if version != FORMAT.to_string() => {
            Err(crate::support::error::input(format!(
                "{}: journal of format {version}, written by another acs3d version (this one reads format {FORMAT}: {FORMAT_CHANGE}): its runs cannot be resumed or merged; start the sweep again with --force, or finish it with the acs3d that started it",
                dir.display()
            )))
        }
        // This format, or damaged: each entry's own check redoes a damaged one.
        _ => Ok(()),
    }
}

/// The bytes of run `id`'s journal entry, for the experiment with this spec hash.
pub fn encode(id: usize, spec_hash: &str, rows: &RunRows) -> String {
    let mut s = String::with_capacity(64 * (rows.convergence.len() + rows.paths.len() + 4));
    let _ = writeln!(s, "acs3d-journal {FORMAT} run {id} spec {spec_hash}");
    let _ = writeln!(s, "runs 1\n{}", rows.runs.line());
    let _ = writeln!(s, "convergence {}", rows.convergence.len());
    for row in &rows.convergence {
        s.push_str(&rows::line(row));
        s.push('\n');
    }
    let _ = writeln!(s, "paths {}", rows.paths.len());
    for row in &rows.paths {
        s.push_str(&rows::line(row));
        s.push('\n');
    }
    let _ = writeln!(s, "timings 1\n{}", rows::line(&rows.timing));
    let digest = hex(&Sha256::digest(s.as_bytes()));
    let _ = writeln!(s, "sha256 {digest}");
    s
}

fn short(hash: &str) -> &str {
    hash.get(..12).unwrap_or(hash)
}

/// Parses and checks a journal entry: its checksum, then that it is run `id` of the experiment
/// with `spec_hash`.
pub fn decode(id: usize, spec_hash: &str, text: &str) -> Result<RunRows> {
    let body_end = text
        .rfind("sha256 ")
        .ok_or_else(|| anyhow!("no checksum line"))?;
    let (body, trailer) = text.split_at(body_end);
    let expected = trailer.trim_end().trim_start_matches("sha256 ");
    if hex(&Sha256::digest(body.as_bytes())) != expected {
        bail!("checksum mismatch");
    }
    let mut lines = body.lines();
    let head = lines.next().unwrap_or_default();
    let fields: Vec<&str> = head.split(' ').collect();
    match fields[..] {
        ["acs3d-journal", version, "run", run, "spec", spec] if version == FORMAT.to_string() => {
            if run != id.to_string() {
                bail!("holds run {run}, not run {id}");
            }
            if spec != spec_hash {
                bail!(
                    "belongs to another experiment (spec_hash {}, this one {})",
                    short(spec),
                    short(spec_hash)
                );
            }
        }
        ["acs3d-journal", version, ..] => {
            bail!("journal format {version}, this acs3d writes format {FORMAT}")
        }
        _ => bail!("not an acs3d journal entry"),
    }
    let mut section = |name: &str| -> Result<Vec<&str>> {
        let head = lines
            .next()
            .ok_or_else(|| anyhow!("missing section {name}"))?;
        let count: usize = head
            .strip_prefix(name)
            .and_then(|r| r.trim().parse().ok())
            .ok_or_else(|| anyhow!("bad section header '{head}', expected {name}"))?;
        (0..count)
            .map(|_| {
                lines
                    .next()
                    .ok_or_else(|| anyhow!("section {name} is short"))
            })
            .collect()
    };
    let runs = section("runs")?;
    let runs = match runs[..] {
        [line] => RunRow::parse_line(line).context("section runs")?,
        _ => bail!("section runs must hold one row"),
    };
    if runs.run_id != id as u64 {
        bail!("its runs row is not run {id}");
    }
    let convergence = rows::parse_lines(section("convergence")?).context("section convergence")?;
    let paths = rows::parse_lines(section("paths")?).context("section paths")?;
    let timing = section("timings")?;
    let timing = match timing[..] {
        [line] => rows::parse_line(line).context("section timings")?,
        _ => bail!("section timings must hold one row"),
    };
    Ok(RunRows {
        runs,
        convergence,
        paths,
        timing,
    })
}

/// Makes run `id` durable: written under a temporary name and renamed, so a killed process
/// leaves either the whole entry or none. Entries are not fsynced one by one (an fsync per run
/// costs far more than writing it; docs/performance.md): after a power cut an entry may be damaged, and its checksum then sends the
/// run back to the queue on `--resume`. The folder is synced when the sweep ends.
pub fn write_entry(dir: &Path, id: usize, spec_hash: &str, rows: &RunRows) -> Result<()> {
    write_atomic_unsynced(&entry_path(dir, id), encode(id, spec_hash, rows).as_bytes())
}

/// Reads run `id`'s entry: `Ok(None)` when absent, an error when it is damaged or belongs to
/// another run or experiment.
pub fn read_entry(dir: &Path, id: usize, spec_hash: &str) -> Result<Option<RunRows>> {
    let path = entry_path(dir, id);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    decode(id, spec_hash, &text)
        .map(Some)
        .map_err(|e| anyhow!("journal entry {}: {e}", path.display()))
}

/// Whether `name` is a temporary file left by [`crate::support::fsutil::AtomicFile`] (`.NAME.tmp-PID`).
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.')
        && name
            .rsplit_once(".tmp-")
            .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

/// Removes leftovers of writes interrupted by a kill: in the journal and, from an interrupted
/// table assembly, in the folder itself. Called only while the folder is locked, so no live
/// process is writing them.
pub fn remove_temp_files(dir: &Path) {
    for folder in [journal_dir(dir), dir.to_path_buf()] {
        if let Ok(entries) = std::fs::read_dir(folder) {
            for e in entries.flatten() {
                if is_temp_name(&e.file_name().to_string_lossy()) && e.path().is_file() {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::tables::rows::{ConvergenceRow, Num, TimingRow};

    fn sample(id: u64, iterations: &[f64]) -> RunRows {
        RunRows {
            runs: RunRow {
                run_id: id,
                scenario: "a".into(),
                variant: "b".into(),
                cell: Default::default(),
                params: vec![String::new(); crate::input::registry::axis_names().len()],
                global_rule: String::new(),
                seed_index: 0,
                seed: 1,
                best: iterations.last().copied(),
                best_iteration: None,
                optimum: Some(1.0),
                gap: None,
                dead_ants: Some(0),
                status: "ok".into(),
                turning: Some(acs3d_engine::Turning {
                    total_deg: 90.5,
                    max_deg: 45.25,
                    turns_over_1deg: 2,
                }),
                unit: "Wh".into(),
                length_km: Some(26.5),
                travel_s: None,
                energy_wh: Some(0.125),
                fifo: "not-guaranteed".into(),
            },
            convergence: iterations
                .iter()
                .enumerate()
                .map(|(it, &b)| ConvergenceRow {
                    run_id: id,
                    iteration: it as u64,
                    best_so_far: Some(Num(b)),
                    iteration_best: None,
                    iteration_mean: None,
                    ants_finished: 1,
                    beta: Num(2.0),
                    join_best: 0,
                    evaluations: Some(it as u64 + 1),
                })
                .collect(),
            paths: vec![],
            timing: TimingRow {
                run_id: id,
                wall_seconds: Num(0.25),
            },
        }
    }

    #[test]
    fn entries_round_trip_and_detect_damage() {
        let rows = sample(3, &[1.5, 1.25]);
        let text = encode(3, "abc", &rows);
        assert_eq!(decode(3, "abc", &text).unwrap(), rows);
        assert!(decode(4, "abc", &text).is_err());
        let damaged = text.replace("1.25", "1.24");
        assert!(decode(3, "abc", &damaged).is_err());
        assert!(decode(3, "abc", &text[..text.len() / 2]).is_err());
    }

    #[test]
    fn an_entry_of_another_experiment_or_run_is_refused_even_with_a_valid_checksum() {
        let rows = sample(3, &[]);
        let text = encode(3, "abc", &rows);
        let err = decode(3, "def", &text).unwrap_err().to_string();
        assert!(err.contains("another experiment"), "{err}");
        // renamed to another run: the header names run 3 and the checksum still matches
        let err = decode(5, "abc", &text).unwrap_err().to_string();
        assert!(err.contains("holds run 3"), "{err}");
        // a runs row of another run inside a consistent header and checksum
        let foreign = RunRows {
            runs: sample(9, &[]).runs,
            ..rows.clone()
        };
        assert!(decode(3, "abc", &encode(3, "abc", &foreign)).is_err());
    }

    #[test]
    fn temp_names_are_those_of_atomic_writes() {
        assert!(is_temp_name(".convergence.csv.tmp-1234"));
        assert!(is_temp_name(".run-3.csv.tmp-7"));
        assert!(!is_temp_name("convergence.csv"));
        assert!(!is_temp_name(".convergence.csv.tmp-"));
        assert!(!is_temp_name(".notes.tmp-draft"));
    }

    #[test]
    fn shards_interleave() {
        let meta = Meta {
            spec_hash: String::new(),
            experiment: "x".into(),
            shard: 2,
            shards: 3,
            total_runs: 8,
        };
        assert_eq!(meta.run_ids().collect::<Vec<_>>(), vec![1, 4, 7]);
        assert!(meta.owns(4) && !meta.owns(5));
    }
}
