//! Currents that change with time through the runner (docs/currents.md, issue #26): the shipped
//! tidal series decoded as netCDF4-python decodes the original file, the earliest-arrival
//! optimum against an independent implementation (scripts/data/clock_reference.py), and the
//! `departure` key's refusals and outputs.

mod common;

use common::*;

use std::path::{Path, PathBuf};

use acs3d::input::currents_file::{SeriesRequest, parse_iso8601, read_series};
use acs3d_engine::currents::{TimeCost, TimeObjective};
use acs3d_engine::sea::{CellUnits, FrameSpec, SeaPoint};
use acs3d_engine::terrain::{GeoGrid, GridPlacement};
use acs3d_engine::{ScenarioSpec, SeaSpec, VehicleLimits};
use serde_json::Value;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name)
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("readable")).expect("JSON")
}

fn never() -> bool {
    false
}

fn request(departure: &str) -> SeriesRequest<'static> {
    SeriesRequest {
        departure_s: parse_iso8601(departure).expect("an instant"),
        window: None,
        speed_mps: 1.0,
        longest_path_m: f64::INFINITY,
        u_name: None,
        v_name: None,
        max_memory_bytes: 1 << 30,
        interrupted: &never,
    }
}

#[test]
fn the_shipped_tidal_series_decodes_as_netcdf4_python_decodes_the_original_file() {
    let check = json(&data("norkyst-800m-tidal-check.json"));
    let series = read_series(
        &data("norkyst-800m-tidal.nc"),
        &request("2015-11-16T00:00:00Z"),
    )
    .expect("reads");
    let times = check["time"].as_array().expect("times");
    assert_eq!(series.times_s.len(), times.len());
    for (a, b) in series.times_s.iter().zip(times) {
        assert_eq!(*a, b.as_f64().expect("a time"));
    }
    let steps = series.series.steps();
    for p in check["points"].as_array().expect("points") {
        let idx = |k: &str| p[k].as_u64().expect("index") as usize;
        let c = steps[idx("t")].value(idx("i"), idx("j"), idx("k"));
        match (p["u"].as_f64(), p["v"].as_f64(), c) {
            (Some(u), Some(v), Some([cu, cv])) => {
                assert!(
                    (u - cu).abs() < 1e-6 && (v - cv).abs() < 1e-6,
                    "{p} vs {cu} {cv}"
                );
            }
            (None, None, None) => {}
            other => panic!("{p}: {other:?}"),
        }
    }
    let masked = check["masked_u_or_v_per_time_and_level"]
        .as_array()
        .expect("counts");
    for (t, levels) in masked.iter().enumerate() {
        let f = &steps[t];
        let (nx, ny) = (f.x().len(), f.y().len());
        let count = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .filter(|&(i, j)| f.value(i, j, 0).is_none())
            .count();
        assert_eq!(
            count as u64,
            levels[0].as_u64().expect("a count"),
            "step {t}"
        );
    }
}

/// The lattice of scripts/data/clock_reference.py through the engine: a flat deep sea floor
/// over the field's grid, the line along X at row `row` + 250 m, one level at 5 m.
fn reference_scenario(expected: &Value, departure: &str) -> acs3d_engine::Scenario {
    let series = read_series(&data("norkyst-800m-tidal.nc"), &request(departure)).expect("reads");
    let first = &series.series.steps()[0];
    let (xs, ys) = (first.x().to_vec(), first.y().to_vec());
    let n = |k: &str| expected[k].as_f64().expect("a number");
    let (row, col0, offset) = (n("row") as usize, n("first_column") as usize, n("offset_m"));
    let (intervals, spacing, half) = (n("intervals"), n("spacing_m"), n("half_width"));
    let grid = GeoGrid::new(
        ys.len(),
        xs.len(),
        vec![Some(-1000.0); xs.len() * ys.len()],
        GridPlacement {
            west: xs[0],
            south: ys[0],
            dx: xs[1] - xs[0],
            dy: ys[1] - ys[0],
        },
    )
    .expect("a grid");
    let (x0, y0) = (xs[col0] + offset, ys[row] + offset);
    let cost = TimeCost::new(n("speed_mps"), n("samples") as usize).expect("a cost");
    let spec = SeaSpec {
        name: "clock-reference".into(),
        grid,
        cell_units: CellUnits::Metres,
        frame: FrameSpec {
            start: SeaPoint {
                east: x0,
                north: y0,
                depth_m: n("depth_m"),
            },
            goal: SeaPoint {
                east: x0 + intervals * spacing,
                north: y0,
                depth_m: n("depth_m"),
            },
            depth_m: [n("depth_m"), n("depth_m")],
            level_m: 10.0,
            plane_spacing_m: Some(spacing),
            lateral_spacing_m: spacing,
            corridor_m: half * spacing,
            clearance_m: 0.0,
        },
        limits: VehicleLimits {
            max_heading_deg: Some(n("max_heading_deg")),
            max_pitch_deg: None,
            max_turn_deg: None,
        },
        currents: Some(TimeObjective::varying(series.series, cost)),
    };
    ScenarioSpec::Sea(spec).build().expect("builds")
}

#[test]
fn clock_reference_matches_an_independent_implementation() {
    let expected = json(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/currents/clock-expected.json"),
    );
    for d in expected["departures"].as_array().expect("departures") {
        let departure = d["departure"].as_str().expect("an instant");
        let sc = reference_scenario(&expected, departure);
        assert_eq!(
            sc.planes() - 1,
            expected["intervals"].as_u64().expect("n") as usize
        );
        let travel = d["travel_s"].as_f64().expect("a time");
        let optimum = sc.optimum().expect("a path");
        // netCDF4-python unpacks in float32, we in f64: 1e-7 m/s on the currents.
        assert!(
            (optimum.cost - travel).abs() < 1e-6 * travel,
            "{departure}: {} vs {travel}",
            optimum.cost
        );
        let offsets: Vec<i64> = d["lateral_offsets"]
            .as_array()
            .expect("offsets")
            .iter()
            .map(|o| o.as_i64().expect("an offset"))
            .collect();
        let ours: Vec<i64> = (0..sc.planes())
            .map(|p| sc.labels(p, optimum.slots[p] as usize)[1] as i64)
            .collect();
        assert_eq!(ours, offsets, "{departure}");
    }
}

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// The tidal example with `currents` replaced (absolute data paths: the file may live anywhere).
fn tidal(currents: &str) -> String {
    let text = std::fs::read_to_string(format!("{ROOT}/experiments/scenarios/norkyst-tidal.toml"))
        .expect("the example");
    let nc = format!("{ROOT}/crates/acs3d/data/norkyst-800m-tidal.nc");
    text.lines()
        .map(|l| {
            if l.starts_with("currents") {
                format!("currents = {}", currents.replace("NC", &nc))
            } else if l.starts_with("terrain") {
                format!("terrain = \"{nc}\"")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_tidal_example_prints_its_departure_arrival_and_fifo_check() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let example = format!("{ROOT}/experiments/scenarios/norkyst-tidal.toml");
    let o = acs3d(d, &["optimum", "--scenario", &example, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let clock = &v["clock"];
    assert_eq!(clock["departure"], "2015-11-16T06:00:00Z");
    let travel = clock["travel_s"].as_f64().expect("travel");
    assert_eq!(v["optimum"].as_f64(), Some(travel));
    let arrival = parse_iso8601(clock["arrival"].as_str().expect("arrival")).expect("an instant");
    let departure = parse_iso8601("2015-11-16T06:00:00Z").expect("an instant");
    assert!(
        (arrival - (departure + travel)).abs() <= 0.5,
        "{arrival} vs {travel}"
    );
    assert!(clock["fifo_moves_checked"].as_u64().expect("moves") > 0);
    let text = stdout(&acs3d(d, &["optimum", "--scenario", &example]));
    assert!(
        text.contains("departure 2015-11-16T06:00:00Z") && text.contains("FIFO"),
        "{text}"
    );
    // A frozen field has no clock lines.
    let frozen = stdout(&acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            &format!("{ROOT}/experiments/scenarios/norkyst-currents.toml"),
        ],
    ));
    assert!(
        !frozen.contains("departure") && !frozen.contains("FIFO"),
        "{frozen}"
    );
}

#[test]
fn departures_are_tabulated_as_csv_with_the_best_named() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let example = format!("{ROOT}/experiments/scenarios/norkyst-tidal.toml");
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            &example,
            "--departures",
            "2015-11-16T00:00Z..2015-11-16T02:00Z/1h",
            "--frozen",
            "--figure",
            "fig",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "departure,arrival,travel_s,fifo,frozen_plan_s,frozen_route_s,frozen_plan_error"
    );
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(lines[1].starts_with("2015-11-16T00:00:00Z,"));
    let times: Vec<f64> = lines[1..]
        .iter()
        .map(|l| {
            l.split(',')
                .nth(2)
                .expect("travel")
                .parse()
                .expect("a number")
        })
        .collect();
    let best = times.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(stderr(&o).contains("best departure"), "{}", stderr(&o));
    // Each row is the optimum of the scenario with that departure, and no frozen plan's route
    // beats it in the changing field.
    for (line, time) in lines[1..].iter().zip(&times) {
        let f: Vec<&str> = line.split(',').collect();
        let route: f64 = f[5].parse().expect("a frozen route time");
        assert!(
            route >= *time * (1.0 - 1e-12) || f[3] == "not-guaranteed",
            "{line}"
        );
    }
    assert!(best > 40_000.0 && best < 60_000.0, "{best}");
    assert!(d.join("fig/departures.svg").is_file() && d.join("fig/departures.png").is_file());
}

#[test]
fn bad_departures_are_refused_in_one_line_naming_the_file_and_the_times() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let cases = [
        (
            "both.toml",
            "{ file = \"NC\", time = 0, departure = \"2015-11-16T06:00:00Z\" }",
            "time and departure together",
        ),
        (
            "outside.toml",
            "{ file = \"NC\", departure = \"2015-11-19T06:00:00Z\" }",
            "outside the file's 49 times 2015-11-16T00:00:00Z … 2015-11-18T00:00:00Z",
        ),
        (
            "late.toml",
            "{ file = \"NC\", departure = \"2015-11-17T20:00:00Z\" }",
            "arrives before the last time step",
        ),
        (
            "bad.toml",
            "{ file = \"NC\", departure = \"16 Nov 2015\" }",
            "departure '16 Nov 2015'",
        ),
    ];
    for (name, currents, needle) in cases {
        write(d, name, &tidal(currents));
        assert_bad_input(&acs3d(d, &["optimum", "--scenario", name]), needle);
    }
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "both.toml",
            "--departures",
            "2015-11-16T00:00Z..2015-11-15T00:00Z/1h",
        ],
    );
    assert_bad_input(&o, "END is before START");
}

/// A vehicle model (the energy objective, several speeds, power or battery keys) with a
/// departure is not exact in a field that changes with time (docs/currents.md, "Energy"):
/// refused in one line naming the keys, before anything is read.
#[test]
fn a_vehicle_model_with_a_departure_is_refused_in_one_line() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let departure = "{ file = \"NC\", departure = \"2015-11-16T06:00:00Z\" }";
    let cases = [
        (
            "energy.toml",
            "objective = \"energy\"\nhotel_w = 24.0\ndrag_w = 6.0",
            "objective = \"energy\"",
        ),
        (
            "speeds.toml",
            "speeds_mps = [0.5, 1.0]",
            "speeds_mps is not exact",
        ),
        (
            "battery.toml",
            "objective = \"energy\"\nhotel_w = 24.0\ndrag_w = 6.0\nbattery_wh = 500.0",
            "battery_wh",
        ),
    ];
    for (name, keys, needle) in cases {
        let text = tidal(departure)
            .lines()
            .filter(|l| {
                !(l.starts_with("objective")
                    || keys.contains("speeds") && l.starts_with("speed_mps"))
            })
            .collect::<Vec<_>>()
            .join("\n");
        write(d, name, &format!("{text}\n{keys}\n"));
        let o = acs3d(d, &["optimum", "--scenario", name]);
        assert_bad_input(&o, needle);
        assert_bad_input(&o, "currents that change with time");
    }
}
