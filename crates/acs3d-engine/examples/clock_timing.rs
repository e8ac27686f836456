//! CPU time of currents that change with time against the same field frozen, on a synthetic
//! tidal series over the tidal example's lattice size (88 planes × 21 lateral × 1 level,
//! heading ≤ 60°, 49 hourly steps): build + exact optimum, and one colony run per variant.
//! `cargo run --release -p acs3d-engine --example clock_timing -- REPEATS` (medians of REPEATS;
//! docs/performance.md). The real example's own numbers come from the runner's
//! `currents_cpu_time` example, which reads the NetCDF series.

use acs3d_engine::currents::{CurrentField, CurrentSeries, TimeCost, TimeObjective};
use acs3d_engine::sea::{CellUnits, FrameSpec, SeaPoint};
use acs3d_engine::terrain::{GeoGrid, GridPlacement};
use acs3d_engine::{Algorithm, ColonyParams, ScenarioSpec, SeaSpec, VehicleLimits, run};

/// CPU seconds of this thread so far (/proc/self/schedstat: other load does not count).
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .unwrap_or(0.0)
        / 1e9
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let (nx, ny) = (90, 75);
    let xs: Vec<f64> = (0..nx).map(|i| i as f64 * 800.0).collect();
    let ys: Vec<f64> = (0..ny).map(|j| j as f64 * 800.0).collect();
    let times: Vec<f64> = (0..49).map(|k| k as f64 * 3600.0).collect();
    let steps: Vec<CurrentField> = times
        .iter()
        .map(|&t| {
            let phase = 2.0 * std::f64::consts::PI * t / 44_712.0;
            let (mut u, mut v) = (Vec::new(), Vec::new());
            for &y in &ys {
                for &x in &xs {
                    u.push(0.35 + 0.3 * phase.cos() + 0.1 * (x / 9000.0).sin());
                    v.push(0.15 * (phase + y / 7000.0).sin());
                }
            }
            CurrentField::new(xs.clone(), ys.clone(), vec![0.0], u, v).expect("a field")
        })
        .collect();
    let series = CurrentSeries::new(times, steps).expect("a series");
    let grid = GeoGrid::new(
        ny,
        nx,
        vec![Some(-1000.0); nx * ny],
        GridPlacement {
            west: 0.0,
            south: 0.0,
            dx: 800.0,
            dy: 800.0,
        },
    )
    .expect("a grid");
    let cost = TimeCost::new(1.0, 4).expect("a cost");
    let spec = |currents: TimeObjective| {
        ScenarioSpec::Sea(SeaSpec {
            name: "clock-timing".into(),
            grid: grid.clone(),
            cell_units: CellUnits::Metres,
            frame: FrameSpec {
                start: SeaPoint {
                    east: 1850.0,
                    north: 30_250.0,
                    depth_m: 5.0,
                },
                goal: SeaPoint {
                    east: 1850.0 + 66_000.0,
                    north: 30_250.0,
                    depth_m: 5.0,
                },
                depth_m: [5.0, 5.0],
                level_m: 10.0,
                plane_spacing_m: Some(750.0),
                lateral_spacing_m: 750.0,
                corridor_m: 7500.0,
                clearance_m: 0.0,
            },
            limits: VehicleLimits {
                max_heading_deg: Some(60.0),
                max_pitch_deg: None,
                max_turn_deg: None,
            },
            currents: Some(currents),
        })
    };
    let frozen = spec(TimeObjective::frozen(
        series.field_at(0.0).expect("inside"),
        cost,
    ));
    let timed = spec(TimeObjective::varying(series, cost));
    let time = |f: &dyn Fn()| {
        let mut samples: Vec<f64> = (0..repeats)
            .map(|_| {
                let t = cpu_seconds();
                f();
                cpu_seconds() - t
            })
            .collect();
        samples.sort_by(f64::total_cmp);
        samples[samples.len() / 2]
    };
    let (fb, tb) = (
        time(&|| drop(frozen.build().expect("builds"))),
        time(&|| drop(timed.build().expect("builds"))),
    );
    println!(
        "build + exact optimum: frozen {:.1} ms, time-varying {:.1} ms, ratio {:.2}",
        fb * 1e3,
        tb * 1e3,
        tb / fb
    );
    let (fs, ts) = (
        frozen.build().expect("builds"),
        timed.build().expect("builds"),
    );
    println!(
        "optimum: frozen {:.1} s, time-varying {:.1} s, FIFO {:?}",
        fs.optimum().expect("a path").cost,
        ts.optimum().expect("a path").cost,
        ts.fifo()
    );
    let params = ColonyParams {
        ants: 20,
        iterations: 400,
        ..ColonyParams::default()
    };
    for variant in ["basic", "improved"] {
        let algorithm = Algorithm::preset(variant).expect("a preset");
        let (f, t) = (
            time(&|| drop(run(&fs, &algorithm, &params, 1).expect("runs"))),
            time(&|| drop(run(&ts, &algorithm, &params, 1).expect("runs"))),
        );
        println!(
            "{variant} 20 × 400: frozen {:.1} ms, time-varying {:.1} ms, ratio {:.2}",
            f * 1e3,
            t * 1e3,
            t / f
        );
    }
}
