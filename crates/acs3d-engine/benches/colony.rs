//! Criterion benchmarks of one colony run (20 ants × 400 iterations) per variant and scenario.
//!
//! Throughput is reported in candidates weighed, so criterion's "elem/s" gives ns per candidate.

use acs3d_engine::{Algorithm, ColonyParams, Scenario, builtin, run};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench_run(c: &mut Criterion, scenario: &Scenario, variant: &str) {
    let algorithm = Algorithm::preset(variant).expect("preset");
    let params = ColonyParams::default();
    let candidates = run(scenario, &algorithm, &params, 1)
        .expect("run")
        .candidates_weighed;
    let mut group = c.benchmark_group(format!("run/{}", scenario.name()));
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(2));
    group.throughput(Throughput::Elements(candidates));
    group.bench_function(variant, |b| {
        b.iter(|| run(black_box(scenario), &algorithm, &params, black_box(1)))
    });
    group.finish();
}

fn colonies(c: &mut Criterion) {
    let seabed = builtin("paper-seabed")
        .expect("built-in")
        .build()
        .expect("builds");
    let spheres = builtin("paper-spheres")
        .expect("built-in")
        .build()
        .expect("builds");
    let book = builtin("book-case")
        .expect("built-in")
        .build()
        .expect("builds");
    for variant in ["improved", "basic"] {
        bench_run(c, &seabed, variant);
    }
    for variant in ["improved", "basic"] {
        bench_run(c, &spheres, variant);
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
