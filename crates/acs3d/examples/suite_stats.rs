//! Prints the benchmark suite's table (docs/suite.md): per scenario of an experiment file its
//! nodes, allowed edges, build time (allowed sets + exact optimum) and exact optimum; then, for
//! each scenario with currents, how many of its length twin's allowed edges the currents make
//! impassable.
//!
//! `cargo run --release -p acs3d --example suite_stats -- experiments/suite.toml`
use std::path::Path;
use std::time::Instant;

use acs3d::experiment::Experiment;

fn main() -> anyhow::Result<()> {
    let file = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "experiments/suite.toml".into());
    let experiment = Experiment::load(Path::new(&file))?;
    println!(
        "| scenario | planes | lateral × vertical | nodes | allowed edges | build (s) | exact optimum |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    let mut notes = Vec::new();
    for entry in &experiment.scenarios {
        let started = Instant::now();
        let sc = entry.spec.build()?;
        let build = started.elapsed().as_secs_f64();
        let (ni, nk) = sc.grid();
        let (nodes, edges) = count(&sc);
        if let Some(twin) = entry.spec.length_twin() {
            let (_, twin_edges) = count(&twin.build()?);
            notes.push(format!(
                "- `{}`: {} of the length twin's {twin_edges} allowed edges are impassable in the currents",
                sc.name(),
                twin_edges - edges
            ));
        }
        let optimum = sc
            .optimum()
            .map_or_else(|| "none".into(), |p| format!("{:.6} {}", p.cost, sc.unit()));
        println!(
            "| {} | {} | {ni} × {nk} | {nodes} | {edges} | {build:.3} | {optimum} |",
            sc.name(),
            sc.planes()
        );
    }
    if !notes.is_empty() {
        println!();
    }
    for note in notes {
        println!("{note}");
    }
    Ok(())
}

/// Free nodes (start and goal included) and allowed edges between consecutive planes.
fn count(sc: &acs3d_engine::Scenario) -> (usize, usize) {
    let mut nodes = 0usize;
    let mut edges = 0usize;
    {
        for plane in 0..sc.planes() {
            for slot in 0..sc.slots() {
                if !sc.is_active(plane, slot) {
                    continue;
                }
                nodes += 1;
                if plane < sc.segments() {
                    edges += sc
                        .forward_mask(plane, slot)
                        .iter()
                        .filter(|&&m| m == 1)
                        .count();
                }
            }
        }
    }
    (nodes, edges)
}
