//! `acs3d sweep`: runs fanned out with rayon, each made durable in the journal as it finishes,
//! final tables assembled in run-id order (see [`crate::tables::journal`]), the folder locked throughout
//! (see [`crate::support::lock`]). `acs3d merge` is in [`crate::ops::merge`].
//! Just over 500 lines because the scenario builds (one per departure of a grid) and the disk
//! estimate joined the run loop here; the builds are the next piece to move (beside `budget.rs`).

use std::ffi::OsStr;
use std::fmt;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use acs3d_engine::{GraphError, Planner, Scenario, ScenarioError};
use anyhow::{Context, Result, anyhow};
use rayon::prelude::*;

use crate::input::experiment::{Experiment, RunSpec};
use crate::support::error::{Interrupted, bad_input, bad_input_in, input};
use crate::support::fsutil::{sync_dir, write_atomic};
use crate::support::lock::FolderLock;
use crate::support::memory_size::MemorySize;
use crate::support::progress::{Progress, note, plural};
use crate::support::signals::InFlight;
use crate::tables::assemble::assemble;
use crate::tables::journal::{self, Meta};
use crate::tables::one_run::{RunLabel, execute, run_rows};

pub(crate) mod budget;
mod folder;

use folder::published_tables_of;
pub use folder::{clear, is_empty_folder};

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
    /// Refuse a scenario whose build and runs are estimated to need more than this.
    pub max_memory_bytes: u64,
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

/// Builds each scenario once (in parallel; once per departure with a departure axis), checks
/// every variant can run on it, and keeps it with the caches its runs share: `planners[s][d]`,
/// `d` a cell's [`Cell::spec_index`](crate::input::experiment::Cell::spec_index). A signal
/// stops the builds (exit 130, with the command that starts the sweep again).
fn build_scenarios(
    exp: &Experiment,
    opts: &SweepOptions,
    interrupt: &AtomicBool,
    again: &str,
) -> Result<Vec<Vec<Planner>>> {
    let jobs: Vec<(usize, usize, &acs3d_engine::ScenarioSpec)> = exp
        .scenarios
        .iter()
        .enumerate()
        .flat_map(|(s, entry)| {
            entry
                .specs()
                .into_iter()
                .enumerate()
                .map(move |(d, spec)| (s, d, spec))
        })
        .collect();
    let built: Vec<Result<Scenario>> = jobs
        .par_iter()
        .map(|&(s_index, d, spec)| {
            let s = &exp.scenarios[s_index];
            // A departure of the grid is named with its scenario.
            let at = exp
                .departures
                .get(d)
                .filter(|_| !s.by_departure.is_empty())
                .map_or_else(String::new, |dep| format!(" leaving at {}", dep.label));
            crate::support::build_progress::build(
                spec,
                opts.quiet,
                opts.max_memory_bytes,
                Some(interrupt),
            )
            .map_err(|e| match e {
                ScenarioError::Graph(GraphError::Cancelled { .. }) => Interrupted(format!(
                    "interrupted while building scenario {}{at}: no run had started; start again with: {again}",
                    s.source
                ))
                .into(),
                e => {
                    let err = bad_input_in(format!("scenario {}{at}", s.source))(e);
                    // A scenario file's field out of range: with its file, line and column.
                    let base = opts.experiment.parent().unwrap_or(Path::new(""));
                    let file = base.join(&s.source);
                    if s.digest.is_some() && file.is_file() {
                        crate::input::scenario_file::locate_field(&file, err)
                    } else {
                        err
                    }
                }
            })
        })
        .collect();
    let scenarios = built.into_iter().collect::<Result<Vec<_>>>()?;
    for (&(s, _, _), scenario) in jobs.iter().zip(&scenarios) {
        for (v, variant) in exp.variants.iter().enumerate() {
            if exp.applies(s, v) {
                acs3d_engine::colony::check_supported(scenario, &variant.algorithm)
                    .map_err(bad_input)?;
            }
        }
    }
    let mut planners: Vec<Vec<Planner>> = exp.scenarios.iter().map(|_| Vec::new()).collect();
    for (&(s, _, _), scenario) in jobs.iter().zip(scenarios) {
        planners[s].push(Planner::new(scenario));
    }
    Ok(planners)
}

/// Longest experiment name: it becomes a folder name (see [`crate::input::scenario_file::MAX_NAME_LEN`]).
pub use crate::input::scenario_file::MAX_NAME_LEN;

/// Checks that an experiment name can be the folder `results/<name>/`.
pub fn check_folder_name(name: &str) -> Result<()> {
    if name == "." || name == ".." {
        return Err(input(format!(
            "experiment name '{name}' cannot be a folder name: choose another name"
        )));
    }
    let length = name.chars().count();
    if length > MAX_NAME_LEN {
        return Err(input(format!(
            "experiment name is {length} characters long: at most {MAX_NAME_LEN}"
        )));
    }
    Ok(())
}

/// What to do with the output folder before running.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FolderPlan {
    /// Write into it as it is (new, empty, resumed, or published tables of this experiment).
    Use,
    /// Clear it first (`--force`).
    Clear,
}

/// Checks whether `dir` may be written by this sweep (nothing is changed: `--dry-run` makes
/// the same check).
fn check_folder(dir: &Path, meta: &Meta, opts: &SweepOptions) -> Result<FolderPlan> {
    crate::support::fsutil::check_folder_target("--out", dir)?;
    if !dir.exists() {
        return Ok(FolderPlan::Use);
    }
    if !dir.is_dir() {
        return Err(input(format!("--out {}: not a folder", dir.display())));
    }
    let show = dir.display();
    match journal::read_meta(dir) {
        Ok(Some(old)) if old == *meta => {
            if opts.resume {
                journal::check_format(dir)?;
                return Ok(FolderPlan::Use);
            }
            if opts.force {
                return Ok(FolderPlan::Clear);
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
                return Ok(FolderPlan::Clear);
            }
            let what = if old.spec_hash != meta.spec_hash {
                format!(
                    "a different experiment ({}, spec_hash {})",
                    old.experiment,
                    &old.spec_hash[..12.min(old.spec_hash.len())]
                )
            } else if (old.shard, old.shards) != (meta.shard, meta.shards) {
                format!("shard {}/{} of this experiment", old.shard, old.shards)
            } else {
                // Same experiment and shard: the journal's meta.toml was edited or damaged.
                format!(
                    "a journal that does not match this experiment: .journal/meta.toml says experiment {:?} with total_runs = {}, this experiment is {:?} with {} runs",
                    old.experiment, old.total_runs, meta.experiment, meta.total_runs
                )
            };
            Err(input(format!(
                "{show} holds {what}: choose another --out or add --force to replace it"
            )))
        }
        Ok(None) | Err(_) => {
            if published_tables_of(dir, &meta.spec_hash) {
                // Tables of this very experiment without their journal (as committed under
                // results/): the sweep runs again and rewrites them, byte for byte.
                return Ok(if opts.force {
                    FolderPlan::Clear
                } else {
                    FolderPlan::Use
                });
            }
            if opts.force {
                Ok(FolderPlan::Clear)
            } else if is_empty_folder(dir) {
                Ok(FolderPlan::Use)
            } else {
                Err(input(format!(
                    "{show} exists and is not an acs3d sweep folder: choose another --out or add --force"
                )))
            }
        }
    }
}

/// The command that continues this sweep, quoted for the shell, with every flag that decides
/// whether it can run (`--max-memory`, `--shard`); `--threads` and `--quiet` change nothing in
/// the tables and are left to the user.
fn resume_command(opts: &SweepOptions, out: &Path) -> String {
    let shard = opts.shard.map(|s| s.to_string());
    let memory = (opts.max_memory_bytes != MemorySize::DEFAULT.0)
        .then(|| MemorySize(opts.max_memory_bytes).to_string());
    let mut words: Vec<&OsStr> = vec![
        OsStr::new("acs3d"),
        OsStr::new("sweep"),
        opts.experiment.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--resume"),
    ];
    if let Some(s) = &shard {
        words.extend([OsStr::new("--shard"), OsStr::new(s)]);
    }
    if let Some(m) = &memory {
        words.extend([OsStr::new("--max-memory"), OsStr::new(m)]);
    }
    crate::support::shell::command(words)
}

/// Prints what `--dry-run` found (every check of a real run has passed by then).
fn print_plan(
    exp: &Experiment,
    meta: &Meta,
    shard: Option<Shard>,
    out: &Path,
    disk: u64,
) -> Result<()> {
    // Absolute: relative to this shell's folder, the path misled a dry run made from elsewhere.
    let out = std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    let out = out.as_path();
    let mut w = std::io::stdout().lock();
    writeln!(
        w,
        "{}: {} in {} ({}, {}, {})",
        exp.name,
        plural(exp.run_count(), "run"),
        plural(exp.cell_count(), "cell"),
        plural(exp.scenarios.len(), "scenario"),
        plural(exp.variants.len(), "variant"),
        plural(exp.seed_indices.len(), "seed")
    )?;
    for (index, (v, cells)) in exp.variants.iter().zip(&exp.cells).enumerate() {
        let runs = cells.len() * exp.seed_indices.len() * exp.scenario_count(index);
        writeln!(
            w,
            "  {}: {} per scenario, {}",
            v.name,
            plural(cells.len(), "cell"),
            plural(runs, "run")
        )?;
    }
    match shard {
        Some(s) => writeln!(
            w,
            "  shard {s}: {} -> {}",
            plural(meta.run_ids().count(), "run"),
            out.display()
        )?,
        None => writeln!(w, "  -> {}", out.display())?,
    }
    writeln!(
        w,
        "  writes an estimated {} (journal, convergence.csv, convergence_summary.csv)",
        budget::size(disk)
    )?;
    Ok(())
}

/// At most this many journal entries are named one by one when they are redone.
const WARN_ENTRIES: usize = 10;

/// Runs a sweep. `interrupt` stops the scheduling of new runs (Ctrl-C, SIGTERM).
pub fn sweep(opts: &SweepOptions, interrupt: &AtomicBool) -> Result<SweepOutcome> {
    crate::support::signals::start_working();
    let exp = Experiment::load_within(&opts.experiment, opts.max_memory_bytes)?;
    check_folder_name(&exp.name)?;
    for axis in exp.unused_axes() {
        let names: Vec<&str> = exp.variants.iter().map(|v| v.name.as_str()).collect();
        note(format_args!(
            "acs3d: warning: {}: [grid] {axis} is read by none of the listed variants ({}): its values add no runs",
            opts.experiment.display(),
            names.join(", ")
        ));
    }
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
    let again = resume_command(opts, &out);
    budget::check(&exp, threads, 0, opts.max_memory_bytes)?;
    let scenarios = pool.install(|| build_scenarios(&exp, opts, interrupt, &again))?;
    let largest = scenarios
        .iter()
        .flatten()
        .map(|p| p.scenario().memory_estimate_bytes())
        .max()
        .unwrap_or(0);
    budget::check(&exp, threads, largest, opts.max_memory_bytes)?;
    check_folder(&out, &meta, opts)?;
    // Every run of this shard counted, done or not (a resumed sweep rewrites the tables).
    let disk = budget::disk_estimate(&exp, |id| meta.owns(id));
    budget::check_disk(&exp.name, disk, &out)?;
    if opts.dry_run {
        print_plan(&exp, &meta, opts.shard, &out, disk)?;
        return Ok(SweepOutcome {
            out,
            runs: meta.run_ids().count(),
            ran: 0,
            skipped: 0,
            seconds: 0.0,
        });
    }

    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let _lock = FolderLock::acquire(&out)?;
    // Checked (again) under the lock: another process may have written the folder meanwhile.
    if check_folder(&out, &meta, opts)? == FolderPlan::Clear {
        clear(&out)?;
    }
    std::fs::create_dir_all(journal::journal_dir(&out))
        .with_context(|| format!("cannot create {}", out.display()))?;
    // Known before the folder shows any sign of the sweep: a signal may arrive from then on.
    crate::support::signals::set_resume_command(again.clone());
    journal::remove_temp_files(&out);
    journal::write_meta(&out, &meta)?;
    write_atomic(&out.join("experiment.toml"), exp.resolved_toml().as_bytes())?;
    sync_dir(&out);

    let mut specs: Vec<RunSpec> = exp.runs().filter(|r| meta.owns(r.id)).collect();
    let total = specs.len();
    let mut redone = 0;
    specs.retain(|r| match journal::read_entry(&out, r.id, &meta.spec_hash) {
        Ok(Some(_)) => false,
        Ok(None) => true,
        Err(e) => {
            redone += 1;
            // Even with --quiet, which hides progress and the summary only: a damaged journal
            // is news the user must see.
            if redone <= WARN_ENTRIES {
                note(format_args!("acs3d: warning: {e}: running it again"));
            }
            true
        }
    });
    if redone > WARN_ENTRIES {
        note(format_args!(
            "acs3d: warning: {} journal entries in all are damaged or not of this experiment: running them again",
            redone
        ));
    }
    let skipped = total - specs.len();
    if !opts.quiet && skipped > 0 {
        note(format_args!(
            "resuming: {skipped} of {} already done in {}",
            plural(total, "run"),
            out.display()
        ));
    }
    let progress = Progress::new(specs.len(), opts.quiet);
    let start = Instant::now();
    let result: Result<()> = pool.install(|| {
        specs.par_iter().try_for_each(|spec| {
            // Counted before the check so that a signal seen after it finds this run in flight.
            let _in_flight = InFlight::start();
            if interrupt.load(Ordering::SeqCst) {
                return Ok(());
            }
            let variant = &exp.variants[spec.variant];
            let cell = &exp.cells[spec.variant][spec.cell];
            let planner = &scenarios[spec.scenario][cell.spec_index()];
            let t = Instant::now();
            let record = execute(planner, &variant.algorithm, cell, spec.seed)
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
            let rows = run_rows(&label, planner.scenario(), record.as_ref(), wall);
            journal::write_entry(&out, spec.id, &meta.spec_hash, &rows)?;
            progress.inc();
            Ok(())
        })
    });
    progress.finish();
    sync_dir(&journal::journal_dir(&out));
    result?;
    let ran = progress.done();
    // Stopped as the signal said (even if its run was the last), or the tables are finished
    // whatever comes now (a signal from here on says so).
    if interrupt.load(Ordering::SeqCst) || !crate::support::signals::enter_finishing() {
        return Err(Interrupted(format!(
            "interrupted: {} of {total} runs done and saved in {}; resume with: {again}",
            skipped + ran,
            journal::journal_dir(&out).display()
        ))
        .into());
    }
    let assembled = assemble(&out, meta.run_ids(), exp.turning_columns, |id| {
        journal::read_entry(&out, id, &meta.spec_hash)?
            .ok_or_else(|| anyhow!("run {id} is missing from the journal"))
    })?;
    let seconds = start.elapsed().as_secs_f64();
    if !opts.quiet {
        // A rate only when runs ran now: a resumed finished sweep only re-assembles.
        let rate = if ran > 0 {
            format!(
                ", {:.1} runs/s on {}",
                ran as f64 / seconds.max(1e-9),
                plural(threads, "thread")
            )
        } else {
            String::new()
        };
        note(format_args!(
            "{}: {} ({ran} run now, {skipped} resumed) in {seconds:.1} s{rate} -> {}",
            exp.name,
            plural(assembled, "run"),
            out.display()
        ));
    }
    Ok(SweepOutcome {
        out,
        runs: assembled,
        ran,
        skipped,
        seconds,
    })
}
