//! CPU time of runs of one variant (from /proc/self/schedstat, so other load on the machine
//! does not count), and ns per candidate weighed. A quick check beside the criterion benchmark.
//!
//! `cargo run --release -p acs3d-engine --example cpu_time -- paper-seabed improved 10`;
//! further `name=value` arguments set registry parameters (`beta=2.29 heuristic=goal`);
//! variant `build` times the scenario build (allowed sets and exact optimum) instead.
use acs3d_engine::params::param;
use acs3d_engine::{Algorithm, ColonyParams, Planner, builtin};

fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let spec = builtin(args.get(1).map_or("paper-seabed", String::as_str))?;
    let variant = args.get(2).map_or("improved", String::as_str);
    let runs: u64 = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let mut params = ColonyParams::default();
    for assignment in args.iter().skip(4) {
        let (name, text) = assignment
            .split_once('=')
            .ok_or_else(|| format!("{assignment}: expected name=value"))?;
        let entry = param(name).ok_or_else(|| format!("{name}: no such parameter"))?;
        let value = entry.parse(text)?;
        entry.check(value)?;
        (entry.set)(&mut params, value);
    }
    if variant == "build" {
        let start = cpu_ns();
        for _ in 0..runs {
            let scenario = spec.build()?;
            std::hint::black_box(scenario.optimum());
        }
        let spent = (cpu_ns() - start) as f64;
        println!("{:.1} ms CPU per build", spent / runs as f64 / 1e6);
        return Ok(());
    }
    let scenario = Planner::new(spec.build()?);
    let algorithm = Algorithm::preset(variant)?;
    let start = cpu_ns();
    let mut candidates = 0;
    let mut costs = 0.0;
    for seed in 0..runs {
        let record = scenario.run(&algorithm, &params, seed)?;
        candidates += record.candidates_weighed;
        costs += record.best.map_or(0.0, |best| best.cost);
    }
    let spent = (cpu_ns() - start) as f64;
    println!(
        "{:.1} ms CPU per run, {:.2} ns per candidate (mean best cost {:.6})",
        spent / runs as f64 / 1e6,
        spent / candidates as f64,
        costs / runs as f64
    );
    Ok(())
}
