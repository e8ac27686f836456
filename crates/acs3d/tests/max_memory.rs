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
