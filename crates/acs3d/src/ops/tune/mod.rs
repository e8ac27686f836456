//! `acs3d tune`: iterated racing of each variant's parameters on training instances, every
//! evaluation journalled as a sweep run, with the tables and the elites' experiment file.
//! Just over 500 lines because the memory check of the evaluations' traces joined the set-up
//! here; that set-up (builds and estimates) is the next piece to move.

pub mod elitist;
pub mod figures;
pub mod irace;
pub mod jobs;
pub mod model;
pub mod output;
pub mod pairs;
pub mod race;
#[cfg(test)]
mod replay;
pub mod space;
pub mod spec;
pub mod test;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use acs3d_engine::{Algorithm, Planner};
use anyhow::{Context, Result, anyhow};
use sha2::{Digest, Sha256};

use crate::input::experiment::{Cell, run_seed};
use crate::input::scenario_file::{self, hex};
use crate::support::error::{Interrupted, input};
use crate::support::progress::note;
use crate::tables::journal::{self, Meta};
use crate::tables::one_run::{RunLabel, execute, run_rows};
use race::{Configuration, Job, Outcome, Settings};
use spec::TuneSpec;

/// Cost of a run that found no path (gaps are relative, so this is far above any real one).
pub const NO_PATH_COST: f64 = 1e9;

/// What `acs3d tune` was asked to do.
#[derive(Debug, Clone)]
pub struct TuneOptions {
    pub file: PathBuf,
    pub out: Option<PathBuf>,
    pub threads: Option<usize>,
    pub resume: bool,
    pub quiet: bool,
    pub force: bool,
    /// After tuning (or resuming a finished tuning), run the elites on the test seeds.
    pub test: bool,
    /// Refuse a scenario whose build and runs are estimated to need more than this.
    pub max_memory_bytes: u64,
    /// Scenario names `--require-improvement-on` names; each must be one of the file's.
    pub required_scenarios: Vec<String>,
}

/// What a tuning wrote.
pub struct TuneReport {
    pub dir: PathBuf,
    /// The test comparison, with `--test`.
    pub test: Option<Vec<test::TestRow>>,
    pub alpha: f64,
}

/// Runs the tuning and writes its outputs; returns the output folder.
pub fn tune(opts: &TuneOptions, interrupt: &AtomicBool) -> Result<TuneReport> {
    // As in `sweep`: zero threads is a mistake to report, not a request to quietly round up.
    let threads = match opts.threads {
        Some(0) => return Err(input("--threads 0: need at least one thread")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    crate::support::signals::start_working();
    let spec = spec::load(&opts.file)?;
    // Before any scenario is built: the traces alone may be over the limit.
    crate::ops::sweep::budget::check_tune(
        &spec.name,
        spec.fixed.iterations as u64,
        threads,
        spec.budget,
        0,
        opts.max_memory_bytes,
    )?;
    crate::support::fsutil::check_input_file(&opts.file)?;
    let text = std::fs::read(&opts.file).context("cannot read tuning file")?;
    let spec_hash = hex(&Sha256::digest(&text));
    let base = opts
        .file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    // Every scenario is built once per tune.
    let mut scenarios: Vec<Planner> = Vec::new();
    for source in &spec.scenarios {
        let loaded =
            scenario_file::load_within(source, &base, opts.max_memory_bytes).map_err(|e| {
                // As in experiment files: an unknown scenario is shown where it is listed.
                let place = std::str::from_utf8(&text)
                    .ok()
                    .filter(|_| e.to_string().starts_with("unknown scenario"))
                    .and_then(|t| {
                        let offset = crate::support::error::toml_string_offset(t, source)?;
                        Some(crate::support::error::line_column(t, offset))
                    });
                match place {
                    Some((line, column)) => {
                        input(format!("{}:{line}:{column}: {e}", opts.file.display()))
                    }
                    None => e,
                }
            })?;
        let scenario = crate::support::build_progress::build(
            &loaded.spec,
            opts.quiet,
            opts.max_memory_bytes,
            Some(interrupt),
        )
        .map_err(|e| match e {
            acs3d_engine::ScenarioError::Graph(acs3d_engine::GraphError::Cancelled { .. }) => {
                let dir = opts
                    .out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("results").join(&spec.name));
                let journalled = journal::read_meta(&dir)
                    .is_ok_and(|m| m.is_some_and(|m| m.spec_hash == spec_hash));
                let again = continue_command(opts, &dir, journalled && !opts.force);
                Interrupted(format!(
                    "tune interrupted while building scenario {source}: no run had started; start again with: {again}"
                ))
                .into()
            }
            e => input(format!("scenario {source}: {e}")),
        })?;
        for (name, algorithm) in &spec.variants {
            acs3d_engine::colony::check_supported(&scenario, algorithm)
                .map_err(|e| input(format!("{}: variant {name}: {e}", opts.file.display())))?;
        }
        scenarios.push(Planner::new(scenario));
    }
    // The evaluations' per-iteration traces beside the largest scenario, counted before any run
    // (as a sweep counts them).
    let largest = scenarios
        .iter()
        .map(|p| p.scenario().memory_estimate_bytes())
        .max()
        .unwrap_or(0);
    crate::ops::sweep::budget::check_tune(
        &spec.name,
        spec.fixed.iterations as u64,
        threads,
        spec.budget.max(spec.test_seeds.len() * scenarios.len()),
        largest,
        opts.max_memory_bytes,
    )?;
    for name in &opts.required_scenarios {
        if !scenarios.iter().any(|s| s.scenario().name() == name) {
            let known: Vec<&str> = scenarios.iter().map(|s| s.scenario().name()).collect();
            return Err(input(format!(
                "--require-improvement-on {name}: not a scenario of {} ({})",
                opts.file.display(),
                known.join(", ")
            )));
        }
    }
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&spec.name));
    prepare_folder(&dir, &spec, &spec_hash, opts)?;
    // Held until the outputs are written: a second tune (or sweep) of the folder is refused.
    let _lock = crate::support::lock::FolderLock::acquire(&dir)?;
    let again = resume_command(opts, &dir);
    crate::support::signals::set_resume_command(again.clone());
    // Every evaluation of every variant, journalled or run: a tuning was once silent for 45 s.
    let progress =
        crate::support::progress::Progress::new(spec.budget * spec.variants.len(), opts.quiet);
    let mut outcomes = Vec::new();
    for (v, (name, algorithm)) in spec.variants.iter().enumerate() {
        let space = spec.space_for(algorithm);
        let settings = Settings {
            budget: spec.budget,
            test: spec.test,
            alpha: spec.alpha,
        };
        let seed = crate::input::experiment::splitmix64(spec.master_seed ^ (v as u64 + 1));
        let context = EvalContext {
            spec: &spec,
            spec_hash: &spec_hash,
            scenarios: &scenarios,
            dir: &dir,
            variant: name,
            algorithm,
            space: &space,
            id_offset: v * spec.budget,
            threads,
            interrupt,
            resume: &again,
            progress: &progress,
        };
        let outcome = race::tune_variant(&space, &settings, seed, &mut |jobs, configurations| {
            context.evaluate(jobs, configurations)
        })?;
        if !opts.quiet {
            note(format_args!(
                "acs3d: tuned {name}: {} runs, {} configurations, {} races, {} soft restarts",
                outcome.jobs.len(),
                outcome.configurations.len(),
                outcome.traces.len(),
                outcome.soft_restarts.len()
            ));
        }
        outcomes.push((name.clone(), *algorithm, space, outcome));
    }
    progress.finish();
    // As in `sweep`: a signal before this point stops the tuning, one after it lets the
    // outputs be finished, and the message printed says which.
    if interrupt.load(Ordering::SeqCst) || !crate::support::signals::enter_finishing() {
        return Err(Interrupted(format!(
            "tune interrupted: finished runs are in the journal; resume with: {again}"
        ))
        .into());
    }
    output::write_all(&dir, &spec, &scenarios, &outcomes)?;
    figures::write(&dir, &outcomes)?;
    crate::support::fsutil::sync_dir(&journal::journal_dir(&dir));
    let test = if opts.test {
        Some(test::test_elites(
            &dir, &spec, &scenarios, &outcomes, threads,
        )?)
    } else {
        None
    };
    crate::support::fsutil::sync_dir(&dir);
    Ok(TuneReport {
        dir,
        test,
        alpha: spec.alpha,
    })
}

/// `f` over `items` on `threads` threads, results in item order (so independent of `threads`).
pub fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let results: Mutex<Vec<Option<Result<R>>>> =
        Mutex::new((0..items.len()).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..threads.min(items.len()).max(1) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= items.len() {
                        break;
                    }
                    let r = f(&items[i]);
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(r);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .map_err(|_| anyhow!("a worker thread panicked"))?
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(anyhow!("a job did not finish"))))
        .collect()
}

/// The command that continues this tuning, quoted for the shell, with the flags that decide
/// what it does (`--test`, `--max-memory`).
fn resume_command(opts: &TuneOptions, dir: &Path) -> String {
    continue_command(opts, dir, true)
}

/// The command that continues this tuning: with `--resume` when the folder holds its journal,
/// else the command as given (`--force` kept), which starts it.
fn continue_command(opts: &TuneOptions, dir: &Path, resume: bool) -> String {
    use std::ffi::OsStr;
    let memory = (opts.max_memory_bytes != crate::support::memory_size::MemorySize::DEFAULT.0)
        .then(|| crate::support::memory_size::MemorySize(opts.max_memory_bytes).to_string());
    let mut words: Vec<&OsStr> = vec![
        OsStr::new("acs3d"),
        OsStr::new("tune"),
        opts.file.as_os_str(),
        OsStr::new("--out"),
        dir.as_os_str(),
    ];
    if resume {
        words.push(OsStr::new("--resume"));
    } else if opts.force {
        words.push(OsStr::new("--force"));
    }
    if opts.test {
        words.push(OsStr::new("--test"));
    }
    for scenario in &opts.required_scenarios {
        words.extend([OsStr::new("--require-improvement-on"), OsStr::new(scenario)]);
    }
    if let Some(m) = &memory {
        words.extend([OsStr::new("--max-memory"), OsStr::new(m)]);
    }
    crate::support::shell::command(words)
}

/// Checks the output folder against `--resume` / `--force` and writes the journal's meta.
fn prepare_folder(dir: &Path, spec: &TuneSpec, spec_hash: &str, opts: &TuneOptions) -> Result<()> {
    let meta = Meta {
        spec_hash: spec_hash.to_string(),
        experiment: spec.name.clone(),
        shard: 1,
        shards: 1,
        total_runs: spec.budget * spec.variants.len(),
    };
    crate::support::fsutil::check_folder_target("--out", dir)?;
    match journal::read_meta(dir)? {
        Some(existing) if existing == meta && (opts.resume || opts.test) && !opts.force => {
            return Ok(());
        }
        Some(_) if opts.force => {
            std::fs::remove_dir_all(journal::journal_dir(dir))
                .with_context(|| format!("cannot clear {}", dir.display()))?;
        }
        Some(existing) if existing == meta => {
            return Err(input(format!(
                "{} already holds this tuning: use --resume to continue or --force to start over",
                dir.display()
            )));
        }
        Some(existing) => {
            return Err(input(format!(
                "{} holds another tuning or experiment ({}): use --force to replace it",
                dir.display(),
                existing.experiment
            )));
        }
        None if opts.resume => {
            return Err(input(format!(
                "--resume: {} holds no tuning journal",
                dir.display()
            )));
        }
        None => {}
    }
    std::fs::create_dir_all(journal::journal_dir(dir))
        .with_context(|| format!("cannot create {}", dir.display()))?;
    journal::write_meta(dir, &meta)
}

/// Everything an evaluation needs.
struct EvalContext<'a> {
    spec: &'a TuneSpec,
    spec_hash: &'a str,
    scenarios: &'a [Planner],
    dir: &'a Path,
    variant: &'a str,
    algorithm: &'a Algorithm,
    space: &'a [space::Parameter],
    id_offset: usize,
    threads: usize,
    interrupt: &'a AtomicBool,
    /// The command that continues the tuning, printed when it is interrupted.
    resume: &'a str,
    progress: &'a crate::support::progress::Progress,
}

/// Scenario index and seed index of training instance `t`: the stream is made of blocks of one
/// instance per scenario, all at seed index `training_seed + t div S`, in an order shuffled per
/// block (irace's `generateInstances` with `sampleInstances = TRUE`). The order depends on the
/// master seed and the block only, so every variant is raced on the same instances.
pub fn instance(spec: &TuneSpec, scenarios: usize, t: usize) -> (usize, u64) {
    let block = t / scenarios;
    let order = block_order(spec.master_seed, block as u64, scenarios);
    (order[t % scenarios], spec.training_seed + block as u64)
}

/// The scenario order of block `block` of the instance stream (Fisher-Yates).
fn block_order(master_seed: u64, block: u64, scenarios: usize) -> Vec<usize> {
    use crate::input::experiment::splitmix64;
    let mut state = splitmix64(splitmix64(master_seed ^ 0x7475_6e65) ^ block);
    let mut order: Vec<usize> = (0..scenarios).collect();
    for i in (1..scenarios).rev() {
        state = splitmix64(state);
        order.swap(i, (state % (i as u64 + 1)) as usize);
    }
    order
}

impl EvalContext<'_> {
    /// Runs (or reads back from the journal) a batch of evaluations, on `threads` threads; the
    /// costs depend only on the jobs, never on the thread count.
    fn evaluate(&self, jobs: &[Job], configurations: &[Configuration]) -> Result<Vec<f64>> {
        if self.interrupt.load(Ordering::SeqCst) {
            return Err(Interrupted(format!(
                "tune interrupted: finished runs are in the journal; resume with: {}",
                self.resume
            ))
            .into());
        }
        parallel_map(jobs, self.threads, |job| {
            let cost = self.one(job, &configurations[job.configuration]);
            self.progress.inc();
            cost
        })
    }

    /// One evaluation: the journal entry if there is a sound one, else the run, journalled. An
    /// entry is sound only for the same configuration id, seed and parameter values: a journal
    /// written by other racing code (the spec hash is the same) may hold another configuration
    /// under the same job id.
    fn one(&self, job: &Job, configuration: &Configuration) -> Result<f64> {
        let id = self.id_offset + job.id;
        let (s, seed_index) = instance(self.spec, self.scenarios.len(), job.instance);
        let planner = &self.scenarios[s];
        let scenario = planner.scenario();
        let seed = run_seed(self.spec.master_seed, seed_index);
        let mut params = self.spec.fixed.clone();
        space::apply(&mut params, self.space, &configuration.values);
        let cell = Cell {
            key: output::configuration_key(self.variant, configuration.id),
            params,
            departure: None,
        };
        let label = RunLabel {
            run_id: id,
            scenario: scenario.name(),
            variant: self.variant,
            algorithm: self.algorithm,
            cell: &cell,
            seed_index,
            seed,
        };
        match journal::read_entry(self.dir, id, self.spec_hash) {
            Ok(Some(rows)) => {
                let expected = run_rows(&label, scenario, None, 0.0);
                if rows.runs.cell == expected.runs.cell
                    && rows.runs.seed == seed
                    && rows.runs.params == expected.runs.params
                {
                    return Ok(cost_of(&rows.runs));
                }
            }
            Ok(None) => {}
            // As in `sweep`, even with --quiet: a damaged entry is news, not progress.
            Err(e) => note(format_args!("acs3d: warning: {e}: running it again")),
        }
        let record = execute(planner, self.algorithm, &cell, seed)
            .map_err(|e| input(format!("variant {}: {e}", self.variant)))?;
        let mut rows = run_rows(&label, scenario, record.as_ref(), 0.0);
        // Racing needs only the run's row: convergence and paths are not journalled.
        rows.convergence.clear();
        rows.paths.clear();
        journal::write_entry(self.dir, id, self.spec_hash, &rows)?;
        Ok(cost_of(&rows.runs))
    }
}

/// The cost of a run from its `runs.csv` row: the relative gap to the optimum.
fn cost_of(runs_row: &crate::tables::rows::RunRow) -> f64 {
    runs_row.gap.unwrap_or(NO_PATH_COST)
}

/// What the tuning produced for each variant, for the writers.
pub type VariantOutcome = (String, Algorithm, Vec<space::Parameter>, Outcome);

#[cfg(test)]
mod tests {
    #[test]
    fn instance_stream_holds_every_scenario_once_per_block_in_shuffled_orders() {
        let text = "name = \"t\"\nvariants = [\"improved\"]\nscenarios = [\"a\", \"b\", \"c\"]\n\
                    budget = 400\ntest_seeds = [9]\ntraining_seed = 100\n\
                    [parameters]\nq0 = { min = 0.0, max = 1.0 }\n";
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.toml");
        std::fs::write(&path, text).unwrap();
        let spec = super::spec::load(&path).unwrap();
        let mut orders = std::collections::BTreeSet::new();
        for block in 0..40 {
            let mut seen: Vec<usize> = Vec::new();
            for k in 0..3 {
                let (s, seed_index) = super::instance(&spec, 3, block * 3 + k);
                assert_eq!(seed_index, 100 + block as u64);
                seen.push(s);
            }
            orders.insert(seen.clone());
            seen.sort_unstable();
            assert_eq!(seen, vec![0, 1, 2], "block {block}");
        }
        assert!(orders.len() > 3, "orders vary between blocks: {orders:?}");
    }

    #[test]
    fn cost_is_read_from_the_gap_column_of_the_runs_header() {
        let header = crate::tables::one_run::runs_header();
        let row: Vec<String> = header
            .split(',')
            .map(|h| {
                if h == "gap" {
                    "0.25".into()
                } else {
                    "7".into()
                }
            })
            .collect();
        let row = crate::tables::rows::RunRow::parse_line(&row.join(",")).unwrap();
        assert_eq!(super::cost_of(&row), 0.25);
    }
}
