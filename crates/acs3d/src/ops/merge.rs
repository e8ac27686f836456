//! `acs3d merge`: the shard folders of one sweep into the tables an unsharded sweep writes.
//!
//! Nothing in a shard folder is trusted: the experiment is derived from each shard's
//! `experiment.toml` and checked against the `spec_hash` it states; `meta.toml` must agree with
//! that spec (name, run count, a shard number within 1…N); every journal entry of every run is
//! read and checked (checksum, run id, spec hash) before anything is written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use sha2::{Digest, Sha256};

use crate::input::scenario_file::hex;
use crate::ops::sweep::{clear, is_empty_folder};
use crate::support::error::{bad_input_in, input};
use crate::support::fsutil::write_atomic;
use crate::support::lock::FolderLock;
use crate::tables::assemble::assemble;
use crate::tables::journal::{self, Meta};

/// The experiment of a shard folder, as its `experiment.toml` states and hashes it.
#[derive(Debug, Clone)]
struct Spec {
    bytes: Vec<u8>,
    spec_hash: String,
    name: String,
    runs: usize,
    /// runs.csv has the turning columns ([`crate::input::experiment::TURNING_KEY`]).
    turning: bool,
}

/// Reads `DIR/experiment.toml` and checks that its content hashes to the `spec_hash` it states.
fn read_spec(dir: &Path) -> Result<Spec> {
    let path = dir.join("experiment.toml");
    crate::support::fsutil::check_input_file(&path)?;
    let bytes = std::fs::read(&path).map_err(bad_input_in(format!("{}", path.display())))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| input(format!("{}: not UTF-8 text", path.display())))?;
    let edited = || {
        input(format!(
            "{}: edited or damaged (its content does not match its spec_hash)",
            path.display()
        ))
    };
    // The hashed body is everything after the `spec_hash = "…"` line (Experiment::resolved_toml).
    let (head, body) = text
        .split_once("\nspec_hash = \"")
        .and_then(|(_, rest)| rest.split_once("\"\n"))
        .ok_or_else(edited)?;
    if hex(&Sha256::digest(body.as_bytes())) != head {
        return Err(edited());
    }
    let table: toml::Table = toml::from_str(body).map_err(|_| edited())?;
    let name = table
        .get("name")
        .and_then(|v| v.as_str())
        .ok_or_else(edited)?
        .to_string();
    let runs = table
        .get("runs")
        .and_then(|v| v.as_integer())
        .and_then(|r| usize::try_from(r).ok())
        .ok_or_else(edited)?;
    let turning = table
        .get(crate::input::experiment::TURNING_KEY)
        .and_then(toml::Value::as_bool)
        .unwrap_or(false);
    Ok(Spec {
        bytes: bytes.clone(),
        spec_hash: head.to_string(),
        name,
        runs,
        turning,
    })
}

/// Reads a shard's meta and checks it against the shard's own spec.
fn read_shard(dir: &Path) -> Result<(Meta, Spec)> {
    let meta_path = journal::journal_dir(dir).join(journal::META_FILE);
    let meta = journal::read_meta(dir)
        .map_err(|e| input(format!("{}: {e}", dir.display())))?
        .ok_or_else(|| {
            input(format!(
                "{} is not an acs3d sweep folder (no {})",
                dir.display(),
                meta_path.display()
            ))
        })?;
    let spec = read_spec(dir)?;
    let wrong = |what: String| input(format!("{}: {what}", meta_path.display()));
    if meta.spec_hash != spec.spec_hash {
        return Err(wrong(format!(
            "spec_hash {} is not that of {}/experiment.toml",
            meta.spec_hash,
            dir.display()
        )));
    }
    if meta.experiment != spec.name {
        return Err(wrong(format!(
            "experiment = \"{}\" but the experiment is {}",
            meta.experiment, spec.name
        )));
    }
    if meta.total_runs != spec.runs {
        return Err(wrong(format!(
            "total_runs = {} but the experiment has {} runs",
            meta.total_runs, spec.runs
        )));
    }
    if meta.shards == 0 || meta.shard == 0 || meta.shard > meta.shards {
        return Err(wrong(format!(
            "shard {} of {} is not a shard: K of N needs 1 ≤ K ≤ N",
            meta.shard, meta.shards
        )));
    }
    Ok((meta, spec))
}

/// Whether two paths name the same folder.
fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Checks whether the merge may write into `out`; `Ok(true)` when it must be cleared first.
fn check_out(out: &Path, spec: &Spec, force: bool) -> Result<bool> {
    let show = out.display();
    if !out.exists() {
        return Ok(false);
    }
    if !out.is_dir() {
        return Err(input(format!("--out {show}: not a folder")));
    }
    if is_empty_folder(out) || holds_only_shards(out) {
        return Ok(false);
    }
    if force {
        return Ok(true);
    }
    if journal::journal_dir(out).join(journal::META_FILE).exists() {
        return Err(input(format!(
            "{show} is a sweep folder: merge into a new folder or add --force"
        )));
    }
    match std::fs::read(out.join("experiment.toml")) {
        Ok(existing) if existing == spec.bytes => Ok(false),
        Ok(_) => Err(input(format!(
            "{show} holds a different experiment: choose another --out or add --force"
        ))),
        Err(_) => Err(input(format!(
            "{show} exists and is not an acs3d folder: choose another --out or add --force"
        ))),
    }
}

/// Whether `out` holds only the `shards/` folder of the documented layout
/// (`results/<name>/shards/K-of-N/`, merged into `results/<name>/`), besides a lock and
/// temporary files.
fn holds_only_shards(out: &Path) -> bool {
    std::fs::read_dir(out).is_ok_and(|mut d| {
        d.all(|e| {
            e.is_ok_and(|e| {
                let name = e.file_name();
                (name == "shards" && e.path().is_dir())
                    || crate::support::lock::is_lock_file(&name)
                    || journal::is_temp_name(&name.to_string_lossy())
            })
        })
    })
}

/// Names at most this many missing shards.
const LIST_MISSING: usize = 10;

/// Merges `shard_dirs` into `out`; returns the number of runs written.
pub fn merge(out: &Path, shard_dirs: &[PathBuf], force: bool) -> Result<usize> {
    let Some(first_dir) = shard_dirs.first() else {
        return Err(input("merge: give the shard folders"));
    };
    crate::support::fsutil::check_folder_target("--out", out)?;
    let mut shards: Vec<(Meta, &PathBuf)> = Vec::new();
    let (first_meta, spec) = read_shard(first_dir)?;
    shards.push((first_meta.clone(), first_dir));
    for dir in &shard_dirs[1..] {
        let (meta, other) = read_shard(dir)?;
        if other.spec_hash != spec.spec_hash {
            return Err(input(format!(
                "{} and {} hold different experiments ({} and {}): spec_hash differs",
                first_dir.display(),
                dir.display(),
                spec.name,
                other.name
            )));
        }
        if meta.shards != first_meta.shards {
            return Err(input(format!(
                "{} is a shard of {} but {} of {}: shards of one merge must share N",
                first_dir.display(),
                first_meta.shards,
                dir.display(),
                meta.shards
            )));
        }
        shards.push((meta, dir));
    }
    if let Some(dir) = shard_dirs.iter().find(|d| same_folder(d, out)) {
        return Err(input(format!(
            "--out {} is one of the shard folders ({}): merge into another folder",
            out.display(),
            dir.display()
        )));
    }
    let n = first_meta.shards;
    let mut by_shard: BTreeMap<usize, &PathBuf> = BTreeMap::new();
    for (meta, dir) in &shards {
        if let Some(prev) = by_shard.insert(meta.shard, dir) {
            return Err(input(format!(
                "shard {}/{n} is given twice: {} and {}",
                meta.shard,
                prev.display(),
                dir.display()
            )));
        }
    }
    if by_shard.len() < n {
        let missing: Vec<String> = (1..=n)
            .filter(|k| !by_shard.contains_key(k))
            .take(LIST_MISSING)
            .map(|k| k.to_string())
            .collect();
        let more = n - by_shard.len() - missing.len();
        let tail = if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        };
        let given: Vec<String> = shards
            .iter()
            .map(|(m, d)| format!("{} ({}/{n})", d.display(), m.shard))
            .collect();
        let first_missing = missing.first().cloned().unwrap_or_default();
        return Err(input(format!(
            "experiment {}: missing shards of {n}: {}{tail} (given: {}); run each with acs3d sweep EXPERIMENT --shard K/{n} (here --shard {first_missing}/{n}), then merge all {n}",
            spec.name,
            missing.join(", "),
            given.join(", ")
        )));
    }
    let dirs: Vec<&PathBuf> = by_shard.into_values().collect();
    let owner = |id: usize| dirs[id % n];
    for dir in &dirs {
        journal::check_format(dir)?;
    }
    // Every entry is checked before anything is written.
    for id in 0..spec.runs {
        let dir = owner(id);
        match journal::read_entry(dir, id, &spec.spec_hash) {
            Ok(Some(_)) => {}
            Ok(None) => {
                return Err(input(format!(
                    "shard {}/{n} ({}) has not finished run {id}: resume it first",
                    id % n + 1,
                    dir.display()
                )));
            }
            Err(e) => {
                return Err(input(format!(
                    "{e}: resume shard {}/{n} ({}) to run it again",
                    id % n + 1,
                    dir.display()
                )));
            }
        }
    }
    check_out(out, &spec, force)?;

    let created = !out.exists();
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    // A refused lock leaves the folder alone: it is another process's.
    let lock = FolderLock::acquire(out)?;
    let result = (|| {
        if check_out(out, &spec, force)? {
            clear(out)?;
        }
        journal::remove_temp_files(out);
        write_atomic(&out.join("experiment.toml"), &spec.bytes)?;
        assemble(out, 0..spec.runs, spec.turning, |id| {
            let dir = owner(id);
            journal::read_entry(dir, id, &spec.spec_hash)?
                .ok_or_else(|| anyhow!("{}: run {id} is missing", dir.display()))
        })
    })();
    if result.is_err() && created {
        let _ = std::fs::remove_dir_all(out);
    }
    drop(lock);
    result
}
