//! What a sweep's (and a tuning's) runs hold and write besides their scenario: the
//! per-iteration traces of each run in flight (its iteration records, convergence rows and
//! journal text) and of the assembly, counted before any run starts (1 ant × 2 000 000
//! iterations under 64 MiB once used 720 MB), and the disk the journal and the tables will take
//! (the same sweep once wrote 1.2 GB unannounced).

use std::path::Path;

use anyhow::Result;

use crate::input::experiment::Experiment;
use crate::support::error::input;

/// Bytes one iteration of one run holds while it runs, is saved and assembled, rounded up from
/// what was measured (peak RSS over 200 000 iterations of one paper-spheres run with one ant:
/// 340 bytes each; eight such runs on two threads: 967 bytes per iteration in all).
pub const TRACE_BYTES_PER_ITERATION: u64 = 384;

/// Bytes one iteration of one run takes on disk: its row of the journal entry and of
/// convergence.csv, rounded up from what was measured (paper-spheres, 1 ant × 20 000
/// iterations: 75 bytes in each).
pub const DISK_BYTES_PER_RUN_ITERATION: u64 = 160;

/// Bytes one iteration of one cell takes in convergence_summary.csv (its 19 columns of
/// statistics, measured at 312 bytes on the same sweep), rounded up.
pub const DISK_BYTES_PER_CELL_ITERATION: u64 = 400;

/// The most iterations any cell of the experiment runs.
fn most_iterations(exp: &Experiment) -> u64 {
    exp.cells
        .iter()
        .flatten()
        .map(|c| c.params.iterations as u64)
        .max()
        .unwrap_or(0)
}

/// Refuses an experiment whose runs in flight (at most `threads` at once) and the assembly after
/// them would hold more per-iteration traces than `limit` allows beside `largest_scenario` (the
/// largest scenario's own estimate, 0 before the builds).
pub fn check(exp: &Experiment, threads: usize, largest_scenario: u64, limit: u64) -> Result<()> {
    let in_flight = (threads as u64).min(exp.run_count() as u64).max(1);
    check_traces(
        &format!("experiment {}", exp.name),
        "its runs",
        in_flight,
        1,
        most_iterations(exp),
        largest_scenario,
        limit,
    )
}

/// Refuses a tuning whose evaluations in flight (at most `threads` at once, `jobs` in all) hold
/// more per-iteration traces than `limit` allows beside `largest_scenario`; nothing is assembled
/// (its journal keeps each run's row only).
pub fn check_tune(
    name: &str,
    iterations: u64,
    threads: usize,
    jobs: usize,
    largest_scenario: u64,
    limit: u64,
) -> Result<()> {
    let in_flight = (threads as u64).min(jobs as u64).max(1);
    check_traces(
        &format!("tuning {name}"),
        "its evaluations",
        in_flight,
        0,
        iterations,
        largest_scenario,
        limit,
    )
}

/// The one refusal of [`check`] and [`check_tune`]: `in_flight` runs and `assembly` more
/// traces of `iterations` iterations each, beside `largest_scenario`.
fn check_traces(
    what: &str,
    whose: &str,
    in_flight: u64,
    assembly: u64,
    iterations: u64,
    largest_scenario: u64,
    limit: u64,
) -> Result<()> {
    let traces = (in_flight + assembly)
        .saturating_mul(iterations)
        .saturating_mul(TRACE_BYTES_PER_ITERATION);
    let total = traces.saturating_add(largest_scenario);
    if total <= limit {
        return Ok(());
    }
    let scenario = if largest_scenario > 0 {
        format!(" and {} for its largest scenario", size(largest_scenario))
    } else {
        String::new()
    };
    let held = if assembly > 0 {
        format!("{in_flight} in flight and the assembly")
    } else {
        format!("{in_flight} in flight")
    };
    Err(input(format!(
        "{what} needs an estimated {}: {} for the per-iteration traces of {whose} ({held}, {iterations} iterations each, {TRACE_BYTES_PER_ITERATION} bytes an iteration){scenario}, above the limit of {} (max_memory)",
        size(total),
        size(traces),
        size(limit)
    )))
}

/// The bytes the runs `owned` (this shard's) of `exp` will write: the per-iteration rows of the
/// journal and of convergence.csv, and of convergence_summary.csv for each cell (the runs.csv,
/// paths.csv and timings.csv rows are small beside them and not counted).
pub fn disk_estimate(exp: &Experiment, owns: impl Fn(usize) -> bool) -> u64 {
    let mut bytes: u64 = 0;
    // Runs come in canonical order, a cell's seeds together: a cell is new when it changes.
    let mut last = None;
    for run in exp.runs().filter(|r| owns(r.id)) {
        let iterations = exp.cells[run.variant][run.cell].params.iterations as u64;
        bytes = bytes.saturating_add(iterations.saturating_mul(DISK_BYTES_PER_RUN_ITERATION));
        let cell = Some((run.scenario, run.variant, run.cell));
        if cell != last {
            last = cell;
            bytes = bytes.saturating_add(iterations.saturating_mul(DISK_BYTES_PER_CELL_ITERATION));
        }
    }
    bytes
}

/// Refuses a sweep whose estimated writes (`bytes`) exceed the space free where `out` is (its
/// nearest existing folder); said before any run, in one line.
pub fn check_disk(name: &str, bytes: u64, out: &Path) -> Result<()> {
    let Some((free, at)) = free_space(out) else {
        return Ok(());
    };
    if bytes <= free {
        return Ok(());
    }
    Err(input(format!(
        "experiment {name} will write an estimated {} (the per-iteration rows of the journal, convergence.csv and convergence_summary.csv), more than the {} free on the file system of {}: free space, fewer iterations or seeds, or another --out",
        size(bytes),
        size(free),
        at.display()
    )))
}

/// The bytes an unprivileged process may still write on the file system holding `path` (its
/// nearest existing ancestor), and that folder; `None` when it cannot be asked.
fn free_space(path: &Path) -> Option<(u64, std::path::PathBuf)> {
    let absolute = std::path::absolute(path).ok()?;
    let existing = absolute.ancestors().find(|p| p.exists())?.to_path_buf();
    let text = std::ffi::CString::new(existing.as_os_str().as_encoded_bytes()).ok()?;
    // SAFETY: statvfs fills the struct it is given; an all-zero one is a valid value.
    let mut stat: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `text` is a NUL-terminated path and `stat` a valid pointer.
    if unsafe { libc::statvfs(text.as_ptr(), &mut stat) } != 0 {
        return None;
    }
    let free = (stat.f_bavail as u64).saturating_mul(stat.f_frsize as u64);
    Some((free, existing))
}

/// A byte count for messages: GiB or MiB with one decimal, or bytes below 1 MiB (as the
/// scenario's own refusal says them).
pub fn size(bytes: u64) -> String {
    const MIB: u64 = 1 << 20;
    if bytes >= 1 << 30 {
        format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
    } else if bytes >= MIB {
        format!("{:.1} MiB", bytes as f64 / MIB as f64)
    } else {
        format!("{bytes} bytes")
    }
}
