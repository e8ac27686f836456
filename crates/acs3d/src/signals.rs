//! Ctrl-C, SIGTERM (what Slurm sends at a time limit) and SIGHUP: the first signal stops the
//! scheduling of new runs and lets the runs in flight finish, for a bounded time; a second signal,
//! or the end of that time, exits at once. Either way the finished runs are in the journal and the
//! resume command is printed; the exit status is 130 ([`crate::error::status::INTERRUPTED`]).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use crate::error::status;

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

/// The grace period: [`GRACE_VARIABLE`] if it holds a number of seconds, else the default.
pub fn grace() -> Duration {
    std::env::var(GRACE_VARIABLE)
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .map_or(DEFAULT_GRACE, Duration::from_secs_f64)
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
    eprintln!("acs3d: {why}, exiting now (finished runs are saved){resume}");
    std::process::exit(i32::from(status::INTERRUPTED));
}

/// The flag set by the first signal; installs the handler on first use.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let f = Arc::clone(&flag);
        let _ = ctrlc::set_handler(move || {
            if f.swap(true, Ordering::SeqCst) {
                exit_now("second interrupt");
            }
            let grace = grace();
            eprintln!(
                "acs3d: interrupted: no new runs; letting the runs in flight finish (at most {} s; Ctrl-C again to quit now)",
                grace.as_secs_f64()
            );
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
