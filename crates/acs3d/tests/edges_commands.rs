//! Issue 30, commands: a scenario file with both `synthetic` and `terrain` is refused, a forced
//! sweep leaves no file derived from the old experiment, and SIGTERM stops every long command
//! with exit 130 and one line (as it stops a sweep), not 143 in silence.

mod common;

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::*;

#[test]
fn synthetic_and_terrain_together_are_refused_in_one_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "t.csv", "1,2,3\n1,2,3\n1,2,3\n");
    for synthetic in [
        "[6, 5, 4]",
        "{ size = [6, 5, 4], relief = \"ridges\", seed = 1 }",
    ] {
        write(
            d,
            "both.toml",
            &format!("kind = \"seabed\"\nsynthetic = {synthetic}\nterrain = \"t.csv\"\n"),
        );
        for args in [
            &["optimum", "--scenario", "both.toml"][..],
            &["run", "--scenario", "both.toml", "--iterations", "2"][..],
        ] {
            let o = acs3d(d, args);
            assert_bad_input(&o, "both.toml: synthetic and terrain");
        }
    }
}

#[test]
fn a_forced_sweep_removes_every_file_derived_from_the_old_tables() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "tiny.toml", TINY);
    write(d, "other.toml", &TINY.replace("seeds = 3", "seeds = 2"));
    let ok = |o: std::process::Output| assert!(o.status.success(), "{}", stderr(&o));
    ok(acs3d(d, &["sweep", "tiny.toml", "--out", "o", "--quiet"]));
    ok(acs3d(d, &["anytime", "o", "--draws", "10"]));
    ok(acs3d(d, &["compare", "o", "--metric", "success"]));
    assert!(d.join("o/anytime.csv").is_file());
    assert!(d.join("o/anytime_ecdf.csv").is_file());
    write(&d.join("o"), "notes.md", "mine\n");
    ok(acs3d(
        d,
        &["sweep", "other.toml", "--out", "o", "--quiet", "--force"],
    ));
    let left: Vec<String> = std::fs::read_dir(d.join("o"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("anytime") || n.starts_with("comparison"))
        .collect();
    assert!(
        left.is_empty(),
        "derived files of the old experiment: {left:?}"
    );
    assert!(
        !d.join("o/figures").exists(),
        "figures of the old experiment"
    );
    assert!(d.join("o/notes.md").is_file(), "the user's file stays");
}

/// Starts `args` in `cwd`, sends SIGTERM after `after`, and returns the exit status and stderr.
fn terminated(cwd: &Path, args: &[&str], after: Duration) -> (Option<i32>, String, Duration) {
    let child = bin()
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let start = Instant::now();
    let sent = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(
        sent.success(),
        "the command ended before the signal: {args:?}"
    );
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        start.elapsed(),
    )
}

#[test]
fn sigterm_stops_optimum_and_run_with_130_and_a_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    // Dense (no vehicle limits): seconds of building (2.2 s of CPU for the optimum alone since
    // the backward sets are made on demand; 60 planes took 1.5 s, no longer past the signal).
    write(
        d,
        "big.toml",
        "kind = \"seabed\"\nsynthetic = [90, 60, 30]\n",
    );
    let cases: [&[&str]; 3] = [
        &["optimum", "--scenario", "big.toml"],
        &["run", "--scenario", "big.toml"],
        // Built in a moment, then a long colony run.
        &[
            "run",
            "--scenario",
            "paper-spheres",
            "--iterations",
            "10000000",
            "--ants",
            "50",
        ],
    ];
    for args in cases {
        let (status, err, took) = terminated(d, args, Duration::from_millis(1500));
        assert_eq!(status, Some(130), "{args:?}: {err}");
        assert_eq!(
            err.lines().filter(|l| l.contains("interrupted")).count(),
            1,
            "{args:?}: {err}"
        );
        assert!(took < Duration::from_secs(5), "{args:?} took {took:?}");
    }
}

#[test]
fn sigterm_stops_anytime_and_export_with_130_and_a_line_and_nothing_written() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    // Long runs of one ant: 300 000 convergence rows, which anytime and export read for a while.
    write(
        d,
        "long.toml",
        "name = \"long\"\nscenarios = [\"book-case\"]\nvariants = [\"basic\"]\n\
         seeds = 2\n[params]\nants = 1\niterations = 150000\n",
    );
    let o = acs3d(d, &["sweep", "long.toml", "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases: [&[&str]; 2] = [
        &["anytime", "o", "--draws", "100000"],
        &["export", "o", "--format", "iohprofiler", "--out", "ioh"],
    ];
    for args in cases {
        let (status, err, took) = terminated(d, args, Duration::from_millis(150));
        assert_eq!(status, Some(130), "{args:?}: {err}");
        assert_eq!(
            err.lines().filter(|l| l.contains("interrupted")).count(),
            1,
            "{args:?}: {err}"
        );
        assert!(took < Duration::from_secs(5), "{args:?} took {took:?}");
    }
    assert!(!d.join("o/anytime.csv").exists());
    assert!(!d.join("ioh").exists());
}
