//! Sea-level seabed scenario files (`datum = "sea-level"`): the real example and bad input.

mod common;

use common::*;

/// An 8 × 5 metre grid, 1 km cells: deep water with a land cell (+5 m) at the south edge.
const RIDGE_ASC: &str = "ncols 8\nnrows 5\nxllcenter 0\nyllcenter 0\ncellsize 1000\nnodata_value -9999\n\
-120 -125 -130 -135 -30 -145 -9999 -155\n\
-120 -125 -130 -135 -30 -145 -150 -155\n\
-120 -125 -130 -135 -30 -145 -150 -155\n\
-120 -125 -130 -135 -30 -145 -150 -155\n\
-120 -125 5 -135 -30 -145 -150 -155\n";

/// A valid sea scenario on [`RIDGE_ASC`], with `extra` lines replacing keys of the same name.
fn sea_file(extra: &[(&str, &str)]) -> String {
    let mut keys = vec![
        ("kind", "\"seabed\""),
        ("datum", "\"sea-level\""),
        ("terrain", "\"ridge.asc\""),
        ("start", "{ east = 500.0, north = 2000.0, depth_m = 60.0 }"),
        ("goal", "{ east = 6500.0, north = 2100.0, depth_m = 80.0 }"),
        ("depth_m", "[10.0, 100.0]"),
        ("level_m", "30.0"),
        ("plane_spacing_m", "1500.0"),
        ("lateral_spacing_m", "400.0"),
        ("corridor_m", "800.0"),
        ("clearance_m", "3.0"),
    ];
    for (key, value) in extra {
        match keys.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value,
            None => keys.push((key, value)),
        }
    }
    keys.iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(k, v)| format!("{k} = {v}\n"))
        .collect()
}

#[test]
fn the_real_example_loads_and_its_optimum_is_pinned() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/scenarios");
    let t = tempfile::tempdir().unwrap();
    let p = format!("{root}/salish-sea.toml");
    let o = acs3d(t.path(), &["optimum", "--scenario", &p, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let optimum = v["optimum"].as_f64().unwrap();
    assert!((optimum - 149.838_745).abs() < 1e-6, "{optimum}");
    assert_eq!(v["path"].as_array().unwrap().len(), 62);
}

#[test]
fn a_small_sea_file_builds_and_bad_sea_input_is_one_line_exit_2() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "ridge.asc", RIDGE_ASC);
    write(d, "ok.toml", &sea_file(&[]));
    let o = acs3d(d, &["optimum", "--scenario", "ok.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases: &[(&[(&str, &str)], &str)] = &[
        (&[("max_heading_deg", "95.0")], "max_heading_deg"),
        (&[("max_pitch_deg", "0.0")], "max_pitch_deg"),
        (
            &[(
                "start",
                "{ east = -5000.0, north = 2000.0, depth_m = 60.0 }",
            )],
            "start (east -5000, north 2000) lies outside the grid",
        ),
        (
            &[("goal", "{ east = 2000.0, north = 0.0, depth_m = 20.0 }")],
            "goal (east 2000, north 0) lies on land",
        ),
        (
            &[("goal", "{ east = 6000.0, north = 4000.0, depth_m = 20.0 }")],
            "NODATA",
        ),
        (&[("depth_m", "[200.0, 300.0]")], "outside the water column"),
        (
            &[("start", "{ east = 500.0, north = 2000.0, depth_m = 121.0 }")],
            "start at depth 121 m is not in the water column",
        ),
        (&[("max_pitch_deg", "0.1")], "max_pitch 0.1° allows"),
        (
            &[("datum", "\"geoid\"")],
            "datum = \"geoid\" must be \"sea-level\"",
        ),
        (&[("datum", "")], "needs datum = \"sea-level\""),
        (&[("corridor_m", "")], "needs corridor_m"),
        (
            &[("cell_units", "\"furlongs\"")],
            "unknown variant `furlongs`",
        ),
        (&[("start", "{ east = 500.0, north = 2000.0 }")], "depth_m"),
        (&[("lateral_range", "[1, 3]")], "lateral_range"),
    ];
    for (n, (extra, needle)) in cases.iter().enumerate() {
        let name = format!("bad{n}.toml");
        write(d, &name, &sea_file(extra));
        let o = acs3d(d, &["run", "--scenario", &name, "--out", "out"]);
        eprintln!("{name} {extra:?}: {}", stderr(&o).trim());
        assert_bad_input(&o, needle);
        assert!(!d.join("out").exists(), "{name}: nothing may be written");
    }
}

#[test]
fn paths_carry_map_coordinates_and_geojson_is_written_for_gis_tools() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/scenarios");
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let p = format!("{root}/salish-sea.toml");
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            &p,
            "--json",
            "--geojson",
            "best.geojson",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let path = report["path"].as_array().unwrap();
    let first = &path[0];
    assert!((first["east"].as_f64().unwrap() - -124.916640129).abs() < 1e-9);
    assert!((first["north"].as_f64().unwrap() - 48.435719918).abs() < 1e-9);
    assert_eq!(first["elevation_m"].as_f64().unwrap(), -20.0);
    let feature: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("best.geojson")).unwrap()).unwrap();
    assert_eq!(feature["geometry"]["type"], "LineString");
    let coordinates = feature["geometry"]["coordinates"].as_array().unwrap();
    assert_eq!(coordinates.len(), path.len());
    for (c, n) in coordinates.iter().zip(path) {
        let c: Vec<f64> = c
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(
            c,
            [
                n["east"].as_f64().unwrap(),
                n["north"].as_f64().unwrap(),
                n["elevation_m"].as_f64().unwrap()
            ]
        );
        assert!(c[2] < 0.0, "every node under the surface: {c:?}");
    }
    assert_eq!(feature["properties"]["cost"], report["optimum"]);
    // A run: paths.csv and --json carry the columns; spheres keep their own x, y, z.
    let o = acs3d(
        d,
        &[
            "run",
            "--scenario",
            "paper-spheres",
            "--iterations",
            "5",
            "--json",
            "--out",
            "out",
            "--geojson",
            "run.geojson",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(d.join("out/paths.csv")).unwrap();
    assert!(
        csv.starts_with("run_id,position,plane,i,k,x,y,z,east,north,elevation_m,speed_mps\n"),
        "{csv}"
    );
    let run: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for n in run["path"].as_array().unwrap() {
        assert_eq!(
            (&n["x"], &n["y"], &n["z"]),
            (&n["east"], &n["north"], &n["elevation_m"])
        );
    }
    assert!(d.join("run.geojson").is_file());
    // A seabed read from a table: metres, heights above the deepest cell.
    let o = acs3d(d, &["optimum", "--scenario", "paper-seabed", "--json"]);
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let start = &report["path"][0];
    assert_eq!(
        (
            start["east"].as_f64(),
            start["north"].as_f64(),
            start["elevation_m"].as_f64()
        ),
        (Some(1000.0), Some(10_000.0), Some(800.0))
    );
    // A --geojson file in a missing folder is refused before anything runs.
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "paper-seabed",
            "--geojson",
            "no/such/x.geojson",
        ],
    );
    assert_bad_input(&o, "--geojson no/such/x.geojson");
}

/// Allowed (source, target) pairs between consecutive planes.
fn allowed_edges(sc: &acs3d_engine::Scenario) -> usize {
    (0..sc.segments())
        .flat_map(|a| (0..sc.slots()).map(move |s| (a, s)))
        .filter(|&(a, s)| sc.is_active(a, s))
        .map(|(a, s)| sc.forward_mask(a, s).iter().filter(|&&m| m == 1).count())
        .sum()
}

/// The benchmark suite parses, has at least 8 scenarios, and every one but the two
/// 2.06-million-node synthetic seabeds builds with a feasible exact optimum (those are checked by
/// their specs only).
#[test]
fn the_benchmark_suite_parses_and_its_scenarios_build() {
    use acs3d_engine::{ScenarioSpec, VehicleLimits};
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/suite.toml");
    let suite = acs3d::input::experiment::Experiment::load(std::path::Path::new(file)).unwrap();
    assert!(suite.scenarios.len() >= 8, "{}", suite.scenarios.len());
    assert_eq!((suite.fixed.ants, suite.fixed.iterations), (20, 400));
    let mut real = 0;
    let mut slow = 0;
    for entry in &suite.scenarios {
        if let ScenarioSpec::Seabed(spec) = &entry.spec
            && ["synthetic-201x201x51", "synthetic-ridges-201x201x51"].contains(&spec.name.as_str())
        {
            assert_eq!((spec.terrain.rows(), spec.terrain.cols()), (201, 201));
            assert_eq!((spec.lateral_range, spec.level_range), ((1, 201), (1, 51)));
            let limits = VehicleLimits {
                max_heading_deg: Some(45.0),
                max_pitch_deg: Some(30.0),
                max_turn_deg: None,
            };
            assert_eq!(spec.limits, limits);
            continue;
        }
        real += usize::from(matches!(entry.spec, ScenarioSpec::Sea(_)));
        let sc = entry.spec.build().unwrap();
        assert!(sc.optimum().is_some(), "{} has an optimum", sc.name());
        // The slow currents scenario: the current beats the vehicle on some crossings that its
        // length twin (the same lattice without currents) allows.
        if sc.name() == "norkyst-currents-slow" {
            let twin = entry.spec.length_twin().unwrap().build().unwrap();
            assert!(allowed_edges(&sc) < allowed_edges(&twin));
            slow += 1;
        }
    }
    assert!(real >= 2, "{real} real-data scenarios");
    assert_eq!(slow, 1, "the slow currents scenario is in the suite");
}
