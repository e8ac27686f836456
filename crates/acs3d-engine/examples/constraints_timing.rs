//! Times the constraints of issue 18 (docs/performance.md): the build of a scenario, its
//! reachability marks (`dead_ends = "prune"`) and the build with a turn limit (the pair
//! optimum plus its marks), median of 5, release build:
//! `cargo run --release -p acs3d-engine --example constraints_timing`.

use std::time::Instant;

use acs3d_engine::{ScenarioSpec, SeabedSpec, TableOrientation, VehicleLimits, builtin};

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

fn seabed(h: Option<f64>, p: Option<f64>, t: Option<f64>) -> ScenarioSpec {
    ScenarioSpec::Seabed(SeabedSpec {
        limits: VehicleLimits {
            max_heading_deg: h,
            max_pitch_deg: p,
            max_turn_deg: t,
        },
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cases = [
        ("paper-seabed", builtin("paper-seabed")?),
        ("paper-spheres", builtin("paper-spheres")?),
        ("paper-seabed-45-10", seabed(Some(45.0), Some(10.0), None)),
        (
            "paper-seabed-45-10-turn-45",
            seabed(Some(45.0), Some(10.0), Some(45.0)),
        ),
        ("paper-seabed-turn-45", seabed(None, None, Some(45.0))),
    ];
    println!("scenario | build (s) | marks (s) | marks / build | marks (bytes)");
    for (name, spec) in cases {
        let (mut builds, mut marks) = (Vec::new(), Vec::new());
        let mut bytes = 0;
        for _ in 0..5 {
            let t = Instant::now();
            let sc = spec.build()?;
            builds.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            bytes = sc.marks().bytes();
            marks.push(t.elapsed().as_secs_f64());
        }
        let (b, m) = (median(builds), median(marks));
        println!(
            "{name} | {b:.4} | {m:.4} | {:.1} % | {bytes}",
            100.0 * m / b
        );
    }
    Ok(())
}
