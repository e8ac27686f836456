//! CPU time (from /proc/self/schedstat, so other load on the machine does not count) of the
//! reachability marks of `dead_ends = "prune"` against the build of each scenario of an
//! experiment file, their size per allowed entry, the pair programme under a turn limit, and
//! paired die / prune runs of basic and improved ACS at the experiment's parameters
//! (docs/performance.md).
//!
//! `cargo run --release -p acs3d --example marks_timing -- experiments/suite.toml BUILDS SEEDS`
//! (medians of BUILDS batches, each the mean over ≥ 250 ms of CPU, 0 for none; SEEDS seeds per
//! variant and mode, 0 for none; a run shorter than 250 ms of CPU is timed as a batch of repeats).
use std::path::Path;

use acs3d::input::experiment::Experiment;
use acs3d_engine::optimum::solve_pairs_counting;
use acs3d_engine::{Algorithm, ColonyParams, DeadEnds, Planner, Scenario};

fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    }
}

/// Allowed forward entries.
fn allowed(sc: &Scenario) -> usize {
    (0..sc.segments())
        .flat_map(|a| (0..sc.slots()).map(move |from| (a, from)))
        .map(|(a, from)| sc.forward_mask(a, from).iter().filter(|&&m| m == 1).count())
        .sum()
}

/// Wall-clock milliseconds of one call of `f`, to size a batch.
fn wall_ms<T>(f: impl FnOnce() -> T) -> f64 {
    let start = std::time::Instant::now();
    std::hint::black_box(f());
    start.elapsed().as_secs_f64() * 1e3
}

/// CPU milliseconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = cpu_ns();
    let value = f();
    (value, (cpu_ns() - start) as f64 / 1e6)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let file = args.get(1).map_or("experiments/suite.toml", String::as_str);
    let builds: usize = args.get(2).map_or(Ok(5), |s| s.parse())?;
    let seeds: u64 = args.get(3).map_or(Ok(0), |s| s.parse())?;
    let experiment = Experiment::load(Path::new(file))?;
    println!(
        "| scenario | allowed entries | build (ms) | marks (ms) | marks / build | marks (bytes) | bits per allowed entry | pair programme (ms) |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    let mut planners = Vec::new();
    for entry in &experiment.scenarios {
        let sc = entry.spec.build()?;
        if builds == 0 {
            sc.marks();
            planners.push(Planner::new(sc));
            continue;
        }
        // schedstat advances by scheduler ticks, so each figure is the mean over a batch long
        // enough (≥ 250 ms of CPU) to make a tick negligible; the median of `builds` batches.
        let batch = |one: f64| ((250.0 / one.max(1e-3)).ceil() as usize).max(1);
        let once = wall_ms(|| entry.spec.build());
        let (mut build, mut marks, mut pairs) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..builds {
            let n = batch(once);
            let (built, ms) = timed(|| (0..n).map(|_| entry.spec.build()).collect::<Vec<_>>());
            build.push(ms / n as f64);
            drop(built);
            let fresh = sc.clone();
            let one = wall_ms(|| fresh.marks().bytes());
            // Copies cloned before their marks exist; at most 4 of a large scenario at once.
            let copies = vec![sc.clone(); batch(one).min(if one > 10.0 { 4 } else { 1000 })];
            let (_, ms) = timed(|| {
                for copy in &copies {
                    std::hint::black_box(copy.marks().bytes());
                }
            });
            marks.push(ms / copies.len() as f64);
            if sc.turn_limit().is_some() {
                let one = wall_ms(|| solve_pairs_counting(&sc));
                let n = batch(one);
                let (_, ms) = timed(|| {
                    for _ in 0..n {
                        std::hint::black_box(solve_pairs_counting(&sc));
                    }
                });
                pairs.push(ms / n as f64);
            }
        }
        let (b, m) = (median(build), median(marks));
        let bytes = sc.marks().bytes();
        let entries = allowed(&sc);
        let pairs = if pairs.is_empty() {
            "–".to_string()
        } else {
            format!("{:.1}", median(pairs))
        };
        println!(
            "| {} | {entries} | {b:.2} | {m:.3} | {:.1} % | {bytes} | {:.3} | {pairs} |",
            sc.name(),
            100.0 * m / b,
            bytes as f64 * 8.0 / entries as f64
        );
        planners.push(Planner::new(sc));
    }
    if seeds == 0 {
        return Ok(());
    }
    println!();
    println!(
        "| scenario | variant | die (ms) | prune (ms) | median prune / die | dead ants (die, median) |"
    );
    println!("| --- | --- | ---: | ---: | ---: | ---: |");
    let batch = |one: f64| ((250.0 / one.max(1e-3)).ceil() as usize).max(1);
    for planner in &planners {
        for variant in ["basic", "improved"] {
            let algorithm = Algorithm::preset(variant)?;
            let (mut die, mut prune, mut ratio, mut dead) = (vec![], vec![], vec![], vec![]);
            for seed in 0..seeds {
                let mut one = |dead_ends| -> anyhow::Result<f64> {
                    let params = ColonyParams {
                        dead_ends,
                        ..experiment.fixed.clone()
                    };
                    let (record, once) = timed(|| planner.run(&algorithm, &params, seed));
                    // A run of a few ticks is timed again as a batch of ≥ 250 ms of CPU (the
                    // same run: it is a function of its seed), so that a tick is negligible.
                    let n = batch(once);
                    let ms = if n > 1 {
                        let (_, total) = timed(|| {
                            for _ in 0..n {
                                std::hint::black_box(planner.run(&algorithm, &params, seed).ok());
                            }
                        });
                        total / n as f64
                    } else {
                        once
                    };
                    if dead_ends == DeadEnds::Die {
                        dead.push(record?.dead_ants as f64);
                    } else {
                        record?;
                    }
                    Ok(ms)
                };
                // Alternate which mode goes first, so that drift in the machine's load is shared.
                let (d, p) = if seed % 2 == 0 {
                    let d = one(DeadEnds::Die)?;
                    (d, one(DeadEnds::Prune)?)
                } else {
                    let p = one(DeadEnds::Prune)?;
                    (one(DeadEnds::Die)?, p)
                };
                die.push(d);
                prune.push(p);
                ratio.push(p / d);
            }
            println!(
                "| {} | {variant} | {:.1} | {:.1} | {:.3} | {} |",
                planner.scenario().name(),
                median(die),
                median(prune),
                median(ratio),
                median(dead)
            );
        }
    }
    Ok(())
}
