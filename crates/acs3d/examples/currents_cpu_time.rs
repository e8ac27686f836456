//! CPU time (from /proc/self/schedstat, so other load on the machine does not count) of the
//! build plus exact optimum, and of 20 ants × 400 iterations of basic and improved ACS, for the
//! scenarios of an experiment file: the engine's `cpu_time` example takes built-ins only, and
//! the currents example needs the runner's NetCDF reader (docs/performance.md).
//!
//! `cargo run --release -p acs3d --example currents_cpu_time -- experiments/currents.toml 10`
//! (a third argument `prune` runs the colonies with `dead_ends = "prune"`: a field frozen at
//! one hour can leave `die` ants no way through, and such runs end early).
use std::path::Path;

use acs3d::input::experiment::Experiment;
use acs3d_engine::{Algorithm, ColonyParams, DeadEnds, Planner};

fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map_or("experiments/currents.toml", String::as_str);
    let runs: u64 = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let experiment = Experiment::load(Path::new(file))?;
    let dead_ends = match args.get(3).map(String::as_str) {
        Some("prune") => DeadEnds::Prune,
        _ => DeadEnds::Die,
    };
    let params = ColonyParams {
        ants: 20,
        iterations: 400,
        dead_ends,
        ..ColonyParams::default()
    };
    for entry in &experiment.scenarios {
        let start = cpu_ns();
        for _ in 0..runs {
            let scenario = entry.spec.build()?;
            std::hint::black_box(scenario.optimum());
        }
        let build = (cpu_ns() - start) as f64 / runs as f64 / 1e6;
        let scenario = entry.spec.build()?;
        println!(
            "{}: {build:.1} ms CPU per build + exact optimum; memory estimate {} bytes",
            scenario.name(),
            scenario.memory_estimate_bytes()
        );
        let planner = Planner::new(scenario);
        for variant in ["basic", "improved"] {
            let algorithm = Algorithm::preset(variant)?;
            let start = cpu_ns();
            let mut costs = 0.0;
            for seed in 0..runs {
                let record = planner.run(&algorithm, &params, seed)?;
                costs += record.best.map_or(f64::NAN, |best| best.cost);
            }
            let spent = (cpu_ns() - start) as f64 / runs as f64 / 1e6;
            println!(
                "  {variant}: {spent:.1} ms CPU per 20 × 400 run (mean best {:.3})",
                costs / runs as f64
            );
        }
    }
    Ok(())
}
