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
