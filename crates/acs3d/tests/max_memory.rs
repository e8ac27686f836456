//! `--max-memory` on `run`, `optimum`, `sweep` and `tune`: a build estimated above the limit is refused
//! in one line with the estimate and the limit, exit status 2, nothing written.

mod common;

use common::*;

const SMALL: &str = "name = \"tiny\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 1\n[params]\nants = 2\niterations = 2\n";

#[test]
fn a_build_over_the_memory_limit_is_refused_with_estimate_and_limit() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(d.join("tiny.toml"), SMALL).unwrap();
    let tuning = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/tune.toml");
    std::fs::copy(tuning, d.join("tune.toml")).unwrap();
    let cases: [&[&str]; 4] = [
        &["run", "--scenario", "paper-spheres", "--out", "out"],
        &["optimum", "--scenario", "paper-spheres"],
        &["sweep", "tiny.toml", "--out", "out", "--quiet"],
        &["tune", "tune.toml", "--out", "out", "--quiet"],
    ];
    for args in cases {
        let mut all = args.to_vec();
        all.extend_from_slice(&["--max-memory", "64KiB"]);
        let o = acs3d(d, &all);
        assert_bad_input(&o, "above the limit of 65536 bytes");
        assert!(
            stderr(&o).contains("needs an estimated"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert!(stdout(&o).is_empty(), "{args:?}: nothing on stdout");
        assert!(!d.join("out").exists(), "{args:?}: nothing may be written");
    }
}

#[test]
fn a_generous_limit_runs_and_a_bad_size_is_refused() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let ok = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--max-memory",
            "512MiB",
        ],
    );
    assert!(ok.status.success(), "{}", stderr(&ok));
    let bytes = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "book-case",
            "--max-memory",
            "1073741824",
        ],
    );
    assert!(bytes.status.success(), "{}", stderr(&bytes));
    let bad = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--max-memory",
            "4GB",
        ],
    );
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("unknown unit"), "{}", stderr(&bad));
}

/// The estimate counts the reachability marks and, under a turn limit, the pair programme's
/// tables: a limit one byte below it is refused in one line, the estimate itself is enough.
#[test]
fn a_limit_one_byte_below_the_estimate_with_marks_and_pair_tables_is_refused() {
    use acs3d_engine::{ScenarioSpec, SeabedSpec, TableOrientation, VehicleLimits, builtin};
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let turned = "kind = \"seabed\"\nname = \"turned\"\nmax_heading_deg = 45.0\nmax_pitch_deg = 10.0\nmax_turn_deg = 45.0\n";
    std::fs::write(d.join("turned.toml"), turned).unwrap();
    let limits = VehicleLimits {
        max_heading_deg: Some(45.0),
        max_pitch_deg: Some(10.0),
        max_turn_deg: Some(45.0),
    };
    let turned_spec = ScenarioSpec::Seabed(SeabedSpec {
        limits,
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    });
    for (scenario, spec) in [
        ("turned.toml", turned_spec),
        ("paper-spheres", builtin("paper-spheres").unwrap()),
    ] {
        let sc = spec.build().unwrap();
        let extra = sc.marks_memory_bytes()
            + sc.turn_limit()
                .map_or(0, |_| acs3d_engine::optimum::pair_memory_bytes(&sc));
        assert!(extra > 0, "{scenario}");
        let need = sc.memory_estimate_bytes();
        let below = (need - 1).to_string();
        let o = acs3d(
            d,
            &["optimum", "--scenario", scenario, "--max-memory", &below],
        );
        assert_bad_input(&o, &format!("above the limit of {below} bytes"));
        assert!(stdout(&o).is_empty(), "{scenario}: nothing on stdout");
        let enough = need.to_string();
        let o = acs3d(
            d,
            &["optimum", "--scenario", scenario, "--max-memory", &enough],
        );
        assert!(o.status.success(), "{scenario}: {}", stderr(&o));
    }
}
