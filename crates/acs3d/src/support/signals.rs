//! Ctrl-C, SIGTERM (what Slurm sends at a time limit) and SIGHUP: the first signal stops the
//! scheduling of new runs and lets the runs in flight finish, for a bounded time; a second signal,
//! or the end of that time, exits at once. Either way the finished runs are in the journal and the
//! resume command is printed; the exit status is 130 ([`crate::support::error::status::INTERRUPTED`]).
//! A command with nothing to resume ([`stop_at_once`]) exits at the first signal.

use std::sync::atomic::{AtomicBool, AtomicU8, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use anyhow::Result;

use crate::support::error::{input, status};
use crate::support::progress::note;

/// How long the runs in flight may take to finish after the first signal. Slurm's default
/// KillWait (SIGTERM to SIGKILL) is 30 s; 20 s leaves time to print and exit.
pub const DEFAULT_GRACE: Duration = Duration::from_secs(20);

/// Environment variable overriding [`DEFAULT_GRACE`], in seconds (e.g. a longer KillWait).
pub const GRACE_VARIABLE: &str = "ACS3D_STOP_GRACE";

fn resume_command() -> &'static Mutex<Option<String>> {
    static COMMAND: OnceLock<Mutex<Option<String>>> = OnceLock::new();
    COMMAND.get_or_init(|| Mutex::new(None))
}

/// The command that continues the current work, printed if the process must exit early.
pub fn set_resume_command(command: String) {
    if let Ok(mut slot) = resume_command().lock() {
        *slot = Some(command);
    }
}

/// The grace period read by [`check_grace`]; the default until then.
static GRACE: OnceLock<Duration> = OnceLock::new();

/// Reads [`GRACE_VARIABLE`] once, at the start of a command that handles signals: a value that
/// is not a number of seconds (negative, not finite, too large for a duration, not UTF-8) is
/// bad input, refused before any work, rather than silently replaced by the default (or, once,
/// a panic of the signal thread when the grace began).
pub fn check_grace() -> Result<Duration> {
    let grace = match std::env::var_os(GRACE_VARIABLE) {
        None => DEFAULT_GRACE,
        Some(raw) => {
            let text = raw.to_string_lossy();
            raw.to_str()
                .and_then(|v| v.trim().parse::<f64>().ok())
                .and_then(|s| Duration::try_from_secs_f64(s).ok())
                .ok_or_else(|| {
                    input(format!(
                        "{GRACE_VARIABLE}={}: expected a number of seconds, e.g. 30 (unset it for the default {} s)",
                        text.escape_debug(),
                        DEFAULT_GRACE.as_secs()
                    ))
                })?
        }
    };
    Ok(*GRACE.get_or_init(|| grace))
}

/// The grace period: as [`check_grace`] found it, else the default.
pub fn grace() -> Duration {
    GRACE.get().copied().unwrap_or(DEFAULT_GRACE)
}

/// Runs started and not yet saved in the journal. Only they justify the forced exit at the end of
/// the grace period: with none in flight the sweep ends by itself (and prints its own resume line),
/// and a timer firing then would race with it (two messages, or an exit in the middle of table
/// assembly).
static RUNS_IN_FLIGHT: AtomicUsize = AtomicUsize::new(0);

/// Counts one run as in flight from [`InFlight::start`] until the guard is dropped (after the run
/// is saved, or on error).
pub struct InFlight(());

impl InFlight {
    pub fn start() -> InFlight {
        RUNS_IN_FLIGHT.fetch_add(1, Ordering::SeqCst);
        InFlight(())
    }
}

impl Drop for InFlight {
    fn drop(&mut self) {
        RUNS_IN_FLIGHT.fetch_sub(1, Ordering::SeqCst);
    }
}

fn exit_now(why: &str) -> ! {
    let resume = resume_command()
        .lock()
        .ok()
        .and_then(|c| c.clone())
        .map(|c| format!("; resume with: {c}"))
        .unwrap_or_default();
    note(format_args!(
        "acs3d: {why}, exiting now (finished runs are saved){resume}"
    ));
    std::process::exit(i32::from(status::INTERRUPTED));
}

/// What a first signal does, decided once between the handler and the command: stop
/// ([`INTERRUPTED`]), or, once the command has begun writing its final outputs ([`FINISHING`]),
/// let it finish them. One atomic state, so that the message printed and what the command does
/// always agree (a signal while the tables were written once printed "interrupted" and then
/// exited 0).
static PHASE: AtomicU8 = AtomicU8::new(WORKING);
const WORKING: u8 = 0;
const FINISHING: u8 = 1;
const INTERRUPTED: u8 = 2;

/// Called when a command starts its work: a process that runs several (the library's users)
/// starts each one in the working phase.
pub fn start_working() {
    PHASE.store(WORKING, Ordering::SeqCst);
}

/// Set by [`stop_at_once`]: the command has nothing to resume, so a first signal while it works
/// ends the process at once.
static AT_ONCE: AtomicBool = AtomicBool::new(false);

/// For a command with nothing to resume (optimum, run, anytime, export): installs the handler,
/// so that a signal while it works exits at once with status 130 and one line (it once ended
/// with the default action, 143 and no word), and one while it writes its outputs (after
/// [`enter_finishing`]) lets it finish them. Nothing is written before that, so nothing is
/// left half written.
pub fn stop_at_once() {
    AT_ONCE.store(true, Ordering::SeqCst);
    start_working();
    let _ = interrupt_flag();
}

/// Called by a [`stop_at_once`] command before it writes its outputs: from then on a signal lets
/// them finish. A signal that came first is ending the process (its handler exits): the command
/// waits for that rather than write or print anything.
pub fn begin_outputs() {
    if !enter_finishing() {
        loop {
            std::thread::park();
        }
    }
}

/// Called before the final outputs are written: `true` if they may be (a later signal finishes
/// them), `false` if a signal came first (the command must stop as interrupted).
pub fn enter_finishing() -> bool {
    match PHASE.compare_exchange(WORKING, FINISHING, Ordering::SeqCst, Ordering::SeqCst) {
        Ok(_) => true,
        Err(phase) => phase == FINISHING,
    }
}

/// The flag of [`interrupt_flag`], once installed.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// Whether a first signal has come, for long reads to poll (a multi-GB file is read and hashed
/// in blocks). Installs nothing: without a handler a signal ends the process by itself.
pub fn interrupted() -> bool {
    FLAG.get().is_some_and(|f| f.load(Ordering::SeqCst))
}

/// The flag set by the first signal; installs the handler on first use.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let f = Arc::clone(&flag);
        let _ = ctrlc::set_handler(move || {
            if f.swap(true, Ordering::SeqCst) {
                exit_now("second interrupt");
            }
            let at_once = AT_ONCE.load(Ordering::SeqCst);
            if PHASE
                .compare_exchange(WORKING, INTERRUPTED, Ordering::SeqCst, Ordering::SeqCst)
                .is_err()
            {
                if at_once {
                    note(format_args!(
                        "acs3d: interrupted while writing the outputs: finishing them (Ctrl-C again to quit now)"
                    ));
                } else {
                    note(format_args!(
                        "acs3d: interrupted after the last run: finishing the tables, then exiting (Ctrl-C again to quit now)"
                    ));
                }
                return;
            }
            if at_once {
                note(format_args!("acs3d: interrupted: stopped before writing anything"));
                std::process::exit(i32::from(status::INTERRUPTED));
            }
            let grace = grace();
            // Said as it is: a scenario build stops within a plane pair, runs in flight may take
            // the grace, and with no run in flight there is nothing to wait for.
            let in_flight = RUNS_IN_FLIGHT.load(Ordering::SeqCst);
            if in_flight == 0 {
                note(format_args!(
                    "acs3d: interrupted: stopping (Ctrl-C again to quit now)"
                ));
            } else {
                note(format_args!(
                    "acs3d: interrupted: no new runs; letting the {} in flight finish (at most {} s; Ctrl-C again to quit now)",
                    crate::support::progress::plural(in_flight, "run"),
                    grace.as_secs_f64()
                ));
            }
            std::thread::spawn(move || {
                std::thread::sleep(grace);
                if RUNS_IN_FLIGHT.load(Ordering::SeqCst) == 0 {
                    return;
                }
                exit_now(&format!(
                    "the runs in flight did not finish within {} s",
                    grace.as_secs_f64()
                ));
            });
        });
        flag
    })
    .clone()
}
