//! A bar on stderr for scenario builds that take longer than about a second; silent when quiet.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use acs3d_engine::{BuildOptions, BuildProgress, Scenario, ScenarioError, ScenarioSpec};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Builds shorter than this show nothing.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Watches one build: the bar appears once the build has run for [`SHOW_AFTER`].
struct BuildBar {
    name: String,
    start: Instant,
    bar: Mutex<Option<ProgressBar>>,
}

impl BuildProgress for BuildBar {
    fn advance(&self, done: usize, total: usize) {
        let Ok(mut bar) = self.bar.lock() else {
            return;
        };
        if bar.is_none() {
            if self.start.elapsed() < SHOW_AFTER || done >= total {
                return;
            }
            let new =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) =
                ProgressStyle::with_template("{bar:40} {pos}/{len} plane pairs  ETA {eta}  {msg}")
            {
                new.set_style(style);
            }
            new.set_message(format!("building {}", self.name));
            *bar = Some(new);
        }
        if let Some(b) = bar.as_ref() {
            b.set_position(done as u64);
            if done >= total {
                b.finish_and_clear();
            }
        }
    }
}

/// Builds a scenario under a memory limit, with a progress bar on a terminal unless `quiet`.
pub fn build(
    spec: &ScenarioSpec,
    quiet: bool,
    max_memory_bytes: u64,
) -> Result<Scenario, ScenarioError> {
    if quiet || !std::io::stderr().is_terminal() {
        return spec.build_with(&BuildOptions {
            max_memory_bytes,
            ..BuildOptions::default()
        });
    }
    let bar = BuildBar {
        name: spec.name().to_string(),
        start: Instant::now(),
        bar: Mutex::new(None),
    };
    spec.build_with(&BuildOptions {
        max_memory_bytes,
        progress: Some(&bar),
    })
}
