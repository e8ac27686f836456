//! Builds a synthetic seabed and times the build and one improved run (for peak RSS, run it under
//! `/usr/bin/time -v`).
//!
//! `cargo run --release -p acs3d-engine --example large_build -- 201 201 51 45 30`
use std::time::Instant;

use acs3d_engine::{Algorithm, ColonyParams, ScenarioSpec, SeabedSpec, VehicleLimits, run};

/// CPU time of this thread so far (other load on the machine does not count).
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map_or(f64::NAN, |ns| ns as f64 / 1e9)
}

/// Peak resident memory of the process so far, in MiB (`VmHWM`).
fn peak_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let get = |n: usize, default: f64| args.get(n).copied().unwrap_or(default);
    let limit = |v: f64| (v > 0.0).then_some(v);
    let limits = VehicleLimits {
        max_heading_deg: limit(get(3, 45.0)),
        max_pitch_deg: limit(get(4, 30.0)),
        max_turn_deg: None,
    };
    let spec = ScenarioSpec::Seabed(SeabedSpec::synthetic(
        get(0, 201.0) as usize,
        get(1, 201.0) as usize,
        get(2, 51.0) as usize,
        limits,
    ));
    let t = Instant::now();
    let cpu = cpu_seconds();
    let sc = spec.build()?;
    let build = t.elapsed();
    let build_cpu = cpu_seconds() - cpu;
    println!(
        "{}: build + optimum {:.3} s ({build_cpu:.3} s CPU), peak {:.1} MiB, estimate {} MiB, forward entries {}, optimum {:?}",
        sc.name(),
        build.as_secs_f64(),
        peak_mib(),
        sc.memory_estimate_bytes() >> 20,
        sc.forward_area(),
        sc.optimum().map(|p| p.cost)
    );
    let t = Instant::now();
    let record = run(
        &sc,
        &Algorithm::preset("improved")?,
        &ColonyParams::default(),
        1,
    )?;
    println!(
        "improved 20 × 400: {:.3} s, gap {:?}, {:.2} ns per candidate, peak {:.1} MiB",
        t.elapsed().as_secs_f64(),
        record.gap(),
        t.elapsed().as_secs_f64() * 1e9 / record.candidates_weighed.max(1) as f64,
        peak_mib()
    );
    Ok(())
}
