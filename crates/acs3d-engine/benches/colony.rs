//! Criterion benchmarks of one colony run (20 ants × 400 iterations) per variant and scenario.
//!
//! Throughput is reported in candidates weighed, so criterion's "elem/s" gives ns per candidate.
//! `improved-goal` is improved at the parameters `acs3d tune` chose (goal heuristic, β 2.29 with
//! the schedule up to t = 116, μ 0.46, q0 0.88, ρ 0.24): η^β per source window, recomputed for
//! every new β; `improved-segment` is the same with the segment heuristic (offset table).

use acs3d_engine::{Algorithm, ColonyParams, Heuristic, Planner, builtin};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench_run(c: &mut Criterion, scenario: &Planner, variant: &str) {
    bench_with(c, scenario, variant, variant, &ColonyParams::default());
}

/// The tuned improved configuration with the given heuristic.
fn tuned(heuristic: Heuristic) -> ColonyParams {
    ColonyParams {
        beta: 2.29,
        critical_t: 116,
        mu: 0.46,
        q0: 0.88,
        rho: 0.24,
        heuristic,
        ..ColonyParams::default()
    }
}

fn bench_with(
    c: &mut Criterion,
    scenario: &Planner,
    variant: &str,
    label: &str,
    params: &ColonyParams,
) {
    let algorithm = Algorithm::preset(variant).expect("preset");
    let candidates = scenario
        .run(&algorithm, params, 1)
        .expect("run")
        .candidates_weighed;
    let mut group = c.benchmark_group(format!("run/{}", scenario.scenario().name()));
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(2));
    group.throughput(Throughput::Elements(candidates));
    group.bench_function(label, |b| {
        b.iter(|| black_box(scenario).run(&algorithm, params, black_box(1)))
    });
    group.finish();
}

fn colonies(c: &mut Criterion) {
    // Through a planner, as the runner runs them: the runs share the scenario's colony caches.
    let planner =
        |name: &str| Planner::new(builtin(name).expect("built-in").build().expect("builds"));
    let seabed = planner("paper-seabed");
    let spheres = planner("paper-spheres");
    let book = planner("book-case");
    for variant in ["improved", "basic"] {
        bench_run(c, &seabed, variant);
    }
    for variant in ["improved", "basic"] {
        bench_run(c, &spheres, variant);
    }
    for sc in [&seabed, &spheres] {
        for (label, heuristic) in [
            ("improved-goal", Heuristic::Goal),
            ("improved-segment", Heuristic::Segment),
        ] {
            bench_with(c, sc, "improved", label, &tuned(heuristic));
        }
    }
    for variant in ["book", "improved", "basic"] {
        bench_run(c, &book, variant);
    }
}

fn scenario_build(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for name in ["paper-seabed", "paper-spheres", "book-case"] {
        let spec = builtin(name).expect("built-in");
        group.bench_function(name, |b| b.iter(|| spec.build()));
    }
    group.finish();
}

criterion_group!(benches, colonies, scenario_build);
criterion_main!(benches);
