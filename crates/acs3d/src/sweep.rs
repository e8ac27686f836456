//! `acs3d sweep` and `acs3d merge`: runs fanned out with rayon, each made durable in the journal
//! as it finishes, final tables assembled in run-id order (see [`crate::journal`]).

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use acs3d_engine::Scenario;
use anyhow::{Context, Result, anyhow};
use rayon::prelude::*;

use crate::assemble::{TABLES, assemble};
use crate::error::{Interrupted, input};
use crate::experiment::{Experiment, RunSpec};
use crate::fsutil::{sync_dir, write_atomic};
use crate::journal::{self, Meta};
use crate::progress::Progress;
use crate::tables::{RunLabel, execute, run_rows};

/// Shard K of N, 1-based: run r belongs to shard (r mod N) + 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { k: 1, n: 1 };
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("shard '{s}' must be K/N with 1 ≤ K ≤ N, e.g. 1/4");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// Settings of one sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub experiment: PathBuf,
    pub out: Option<PathBuf>,
    pub threads: Option<usize>,
    pub shard: Option<Shard>,
    pub resume: bool,
    pub dry_run: bool,
    pub quiet: bool,
    pub force: bool,
}

/// What a finished sweep did.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    pub out: PathBuf,
    pub runs: usize,
    pub ran: usize,
    pub skipped: usize,
    pub seconds: f64,
}

/// The folder a sweep writes to by default.
pub fn default_out(name: &str, shard: Option<Shard>) -> PathBuf {
    let base = Path::new("results").join(name);
    match shard {
        Some(s) => base.join("shards").join(format!("{}-of-{}", s.k, s.n)),
        None => base,
    }
}

/// Builds each scenario once (in parallel) and checks every variant can run on it.
fn build_scenarios(exp: &Experiment, quiet: bool) -> Result<Vec<Scenario>> {
    let built: Vec<Result<Scenario>> = exp
        .scenarios
        .par_iter()
        .map(|s| {
            crate::build_progress::build(&s.spec, quiet)
                .map_err(|e| input(format!("scenario {}: {e}", s.source)))
        })
        .collect();
    let scenarios = built.into_iter().collect::<Result<Vec<_>>>()?;
    for (s, scenario) in scenarios.iter().enumerate() {
        for (v, variant) in exp.variants.iter().enumerate() {
            if exp.applies(s, v) {
                acs3d_engine::colony::check_supported(scenario, &variant.algorithm)
                    .map_err(|e| input(e.to_string()))?;
            }
        }
    }
    Ok(scenarios)
}

/// Removes what a sweep wrote into `dir` (journal and tables), for `--force`.
fn clear(dir: &Path) -> Result<()> {
    let j = journal::journal_dir(dir);
    if j.exists() {
        std::fs::remove_dir_all(&j).with_context(|| format!("cannot remove {}", j.display()))?;
    }
    for name in TABLES.iter().chain(["experiment.toml"].iter()) {
        let p = dir.join(name);
        if p.exists() {
            std::fs::remove_file(&p).with_context(|| format!("cannot remove {}", p.display()))?;
        }
    }
    Ok(())
}

/// Whether `dir` holds the `experiment.toml` of the experiment with this spec hash (tables kept
/// without their journal, e.g. committed results).
fn published_tables_of(dir: &Path, spec_hash: &str) -> bool {
    std::fs::read_to_string(dir.join("experiment.toml")).is_ok_and(|text| {
        text.lines()
            .any(|line| line.trim() == format!("spec_hash = \"{spec_hash}\""))
    })
}

/// Checks whether `dir` may be written by this sweep, clearing it for `--force`.
fn prepare_folder(dir: &Path, meta: &Meta, opts: &SweepOptions) -> Result<()> {
    if !dir.exists() {
        return Ok(());
    }
    let show = dir.display();
    match journal::read_meta(dir) {
        Ok(Some(old)) if old == *meta => {
            if opts.resume {
                return Ok(());
            }
            if opts.force {
                return clear(dir);
            }
            let done = meta
                .run_ids()
                .filter(|&id| journal::entry_path(dir, id).exists())
                .count();
            Err(input(format!(
                "{show} already holds this experiment ({done} of {} runs done): add --resume to continue or --force to start over",
                meta.run_ids().count()
            )))
        }
        Ok(Some(old)) => {
            if opts.force {
                return clear(dir);
            }
            let what = if old.spec_hash != meta.spec_hash {
                format!(
                    "a different experiment ({}, spec_hash {})",
                    old.experiment,
                    &old.spec_hash[..12.min(old.spec_hash.len())]
                )
            } else {
                format!("shard {}/{} of this experiment", old.shard, old.shards)
            };
            Err(input(format!(
                "{show} holds {what}: choose another --out or add --force to replace it"
            )))
        }
        Ok(None) | Err(_) => {
            let empty = std::fs::read_dir(dir)
                .map(|mut d| d.next().is_none())
                .unwrap_or(false);
            if published_tables_of(dir, &meta.spec_hash) {
                // Tables of this very experiment without their journal (as committed under
                // results/): the sweep runs again and rewrites them, byte for byte.
                return Ok(());
            }
            if empty || opts.force {
                if opts.force {
                    clear(dir)?;
                }
                Ok(())
            } else {
                Err(input(format!(
                    "{show} exists and is not an acs3d sweep folder: choose another --out or add --force"
                )))
            }
        }
    }
}

/// Runs a sweep. `interrupt` stops the scheduling of new runs (Ctrl-C).
pub fn sweep(opts: &SweepOptions, interrupt: &AtomicBool) -> Result<SweepOutcome> {
    let exp = Experiment::load(&opts.experiment)?;
    let shard = opts.shard.unwrap_or(Shard::WHOLE);
    let meta = Meta {
        spec_hash: exp.spec_hash(),
        experiment: exp.name.clone(),
        shard: shard.k,
        shards: shard.n,
        total_runs: exp.run_count(),
    };
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(&exp.name, opts.shard));
    if opts.dry_run {
        println!(
            "{}: {} runs in {} cells ({} scenarios, {} variants, {} seeds)",
            exp.name,
            exp.run_count(),
            exp.cell_count(),
            exp.scenarios.len(),
            exp.variants.len(),
            exp.seed_indices.len()
        );
        for (index, (v, cells)) in exp.variants.iter().zip(&exp.cells).enumerate() {
            println!(
                "  {}: {} cells per scenario, {} runs",
                v.name,
                cells.len(),
                cells.len() * exp.seed_indices.len() * exp.scenario_count(index)
            );
        }
        if opts.shard.is_some() {
            println!(
                "  shard {shard}: {} runs -> {}",
                meta.run_ids().count(),
                out.display()
            );
        } else {
            println!("  -> {}", out.display());
        }
        return Ok(SweepOutcome {
            out,
            runs: meta.run_ids().count(),
            ran: 0,
            skipped: 0,
            seconds: 0.0,
        });
    }
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 {
        return Err(input("--threads 0: need at least one thread"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the thread pool")?;
    let scenarios = pool.install(|| build_scenarios(&exp, opts.quiet))?;
    prepare_folder(&out, &meta, opts)?;

    std::fs::create_dir_all(journal::journal_dir(&out))
        .with_context(|| format!("cannot create {}", out.display()))?;
    journal::remove_temp_files(&out);
    journal::write_meta(&out, &meta)?;
    write_atomic(&out.join("experiment.toml"), exp.resolved_toml().as_bytes())?;
    sync_dir(&out);

    let mut specs: Vec<RunSpec> = exp.runs().filter(|r| meta.owns(r.id)).collect();
    let total = specs.len();
    specs.retain(|r| !journal::is_done(&out, r.id));
    let skipped = total - specs.len();
    if !opts.quiet && skipped > 0 {
        eprintln!(
            "resuming: {skipped} of {total} runs already done in {}",
            out.display()
        );
    }
    let progress = Progress::new(specs.len(), opts.quiet);
    let start = Instant::now();
    let result: Result<()> = pool.install(|| {
        specs.par_iter().try_for_each(|spec| {
            if interrupt.load(Ordering::SeqCst) {
                return Ok(());
            }
            let variant = &exp.variants[spec.variant];
            let cell = &exp.cells[spec.variant][spec.cell];
            let scenario = &scenarios[spec.scenario];
            let t = Instant::now();
            let record = execute(scenario, &variant.algorithm, cell, spec.seed)
                .map_err(|e| anyhow!("run {}: {e}", spec.id))?;
            let wall = t.elapsed().as_secs_f64();
            let label = RunLabel {
                run_id: spec.id,
                scenario: exp.scenarios[spec.scenario].spec.name(),
                variant: &variant.name,
                algorithm: &variant.algorithm,
                cell,
                seed_index: spec.seed_index,
                seed: spec.seed,
            };
            let rows = run_rows(&label, scenario, record.as_ref(), wall);
            journal::write_entry(&out, spec.id, &rows)?;
            progress.inc();
            Ok(())
        })
    });
    progress.finish();
    sync_dir(&journal::journal_dir(&out));
    result?;
    let ran = progress.done();
    if interrupt.load(Ordering::SeqCst) && ran < specs.len() {
        let mut again = format!(
            "acs3d sweep {} --out {} --resume",
            opts.experiment.display(),
            out.display()
        );
        if let Some(s) = opts.shard {
            again.push_str(&format!(" --shard {s}"));
        }
        return Err(Interrupted(format!(
            "interrupted: {} of {total} runs done and saved in {}; resume with: {again}",
            skipped + ran,
            journal::journal_dir(&out).display()
        ))
        .into());
    }
    let assembled = assemble(&out, meta.run_ids(), |id| {
        journal::read_entry(&out, id)?
            .ok_or_else(|| anyhow!("run {id} is missing from the journal"))
    })?;
    let seconds = start.elapsed().as_secs_f64();
    if !opts.quiet {
        eprintln!(
            "{}: {assembled} runs ({ran} run now, {skipped} resumed) in {seconds:.1} s, {:.1} runs/s on {threads} threads -> {}",
            exp.name,
            ran as f64 / seconds.max(1e-9),
            out.display()
        );
    }
    Ok(SweepOutcome {
        out,
        runs: assembled,
        ran,
        skipped,
        seconds,
    })
}

/// `acs3d merge`: checks the shards belong to one experiment, none missing or duplicated, and
/// writes the tables an unsharded sweep writes.
pub fn merge(out: &Path, shard_dirs: &[PathBuf], force: bool) -> Result<usize> {
    if shard_dirs.is_empty() {
        return Err(input("merge: give the shard folders"));
    }
    let mut metas: Vec<(Meta, &PathBuf)> = Vec::new();
    for dir in shard_dirs {
        let meta = journal::read_meta(dir)
            .map_err(|e| input(format!("{}: {e}", dir.display())))?
            .ok_or_else(|| {
                input(format!(
                    "{} is not an acs3d sweep folder (no {}/{})",
                    dir.display(),
                    journal::JOURNAL_DIR,
                    journal::META_FILE
                ))
            })?;
        metas.push((meta, dir));
    }
    let (first, first_dir) = metas[0].clone();
    for (m, dir) in &metas[1..] {
        if m.spec_hash != first.spec_hash {
            return Err(input(format!(
                "{} and {} hold different experiments ({} and {}): spec_hash differs",
                first_dir.display(),
                dir.display(),
                first.experiment,
                m.experiment
            )));
        }
        if m.shards != first.shards {
            return Err(input(format!(
                "{} is a shard of {} but {} of {}: shards of one merge must share N",
                first_dir.display(),
                first.shards,
                dir.display(),
                m.shards
            )));
        }
    }
    let n = first.shards;
    let mut by_shard: Vec<Option<&PathBuf>> = vec![None; n];
    for (m, dir) in &metas {
        if let Some(prev) = by_shard[m.shard - 1] {
            return Err(input(format!(
                "shard {}/{n} is given twice: {} and {}",
                m.shard,
                prev.display(),
                dir.display()
            )));
        }
        by_shard[m.shard - 1] = Some(dir);
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| by_shard[k - 1].is_none())
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(input(format!(
            "missing shards of {n}: {}",
            missing.join(", ")
        )));
    }
    let dirs: Vec<&PathBuf> = by_shard.into_iter().flatten().collect();
    for id in 0..first.total_runs {
        let dir = dirs[id % n];
        if !journal::entry_path(dir, id).exists() {
            return Err(input(format!(
                "shard {}/{n} ({}) has not finished run {id}: resume it first",
                id % n + 1,
                dir.display()
            )));
        }
    }
    let spec = std::fs::read(first_dir.join("experiment.toml"))
        .with_context(|| format!("cannot read {}/experiment.toml", first_dir.display()))?;
    if out.exists() {
        match journal::read_meta(out) {
            Ok(Some(_)) if !force => {
                return Err(input(format!(
                    "{} is a sweep folder: merge into a new folder or add --force",
                    out.display()
                )));
            }
            _ => {}
        }
        if !force
            && let Ok(existing) = std::fs::read(out.join("experiment.toml"))
            && existing != spec
        {
            return Err(input(format!(
                "{} holds a different experiment: choose another --out or add --force",
                out.display()
            )));
        }
    }
    let created = !out.exists();
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let result = (|| {
        write_atomic(&out.join("experiment.toml"), &spec)?;
        assemble(out, 0..first.total_runs, |id| {
            let dir = dirs[id % n];
            journal::read_entry(dir, id)?
                .ok_or_else(|| anyhow!("{}: run {id} is missing", dir.display()))
        })
    })();
    if result.is_err() && created {
        let _ = std::fs::remove_dir_all(out);
    }
    result
}
