//! Criterion benchmarks of scenario builds (allowed sets + exact optimum) at growing sizes, one
//! improved run on the large limited seabed, and the cost per candidate of narrow windows.

use acs3d_engine::{
    Algorithm, ColonyParams, Planner, ScenarioSpec, SeabedSpec, VehicleLimits, builtin,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn synthetic(planes: usize, lateral: usize, levels: usize, limits: VehicleLimits) -> ScenarioSpec {
    ScenarioSpec::Seabed(SeabedSpec::synthetic(planes, lateral, levels, limits))
}

fn builds(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for name in ["paper-seabed", "paper-spheres", "book-case"] {
        let spec = builtin(name).expect("built-in");
        group.bench_function(name, |b| b.iter(|| spec.build().expect("builds")));
    }
    let dense = synthetic(41, 41, 31, VehicleLimits::NONE);
    group.bench_function("dense-41x41x31", |b| {
        b.iter(|| dense.build().expect("builds"))
    });
    group.finish();

    let mut group = c.benchmark_group("large");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(30));
    let limits = VehicleLimits {
        max_heading_deg: Some(45.0),
        max_pitch_deg: Some(30.0),
        max_turn_deg: None,
    };
    let large = synthetic(201, 201, 51, limits);
    group.bench_function("build-201x201x51-limited", |b| {
        b.iter(|| large.build().expect("builds"))
    });
    let scenario = Planner::new(large.build().expect("builds"));
    let improved = Algorithm::preset("improved").expect("preset");
    let params = ColonyParams::default();
    group.bench_function("improved-20x400-201x201x51-limited", |b| {
        b.iter(|| {
            black_box(&scenario)
                .run(&improved, &params, 1)
                .expect("runs")
        })
    });
    group.finish();
}

/// ns per candidate weighed with windows of (2w + 1)² candidates on paper-seabed's grid.
fn narrow_windows(c: &mut Criterion) {
    let mut group = c.benchmark_group("narrow");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for w in [1usize, 2, 3, 4, 5] {
        let ScenarioSpec::Seabed(paper) = builtin("paper-seabed").expect("built-in") else {
            unreachable!("paper-seabed is a seabed")
        };
        let spec = ScenarioSpec::Seabed(SeabedSpec {
            step_limit: Some(w),
            ..paper
        });
        let scenario = Planner::new(spec.build().expect("builds"));
        for variant in ["improved", "basic"] {
            let algorithm = Algorithm::preset(variant).expect("preset");
            let params = ColonyParams::default();
            let candidates = scenario
                .run(&algorithm, &params, 1)
                .expect("runs")
                .candidates_weighed;
            group.throughput(Throughput::Elements(candidates));
            let side = 2 * w + 1;
            group.bench_function(format!("{variant}-{side}x{side}"), |b| {
                b.iter(|| black_box(&scenario).run(&algorithm, &params, 1))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, builds, narrow_windows);
criterion_main!(benches);
