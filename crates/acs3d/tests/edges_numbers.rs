//! Issue 30, absurd numbers and the memory estimate: pieces per segment, speeds, scales and
//! years outside what the model resolves are refused in one line and at once (never a hang);
//! the estimate in a memory refusal is the scenario's, whatever the limit; a sweep's
//! per-iteration traces count in it.

mod common;

use std::path::Path;
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use common::*;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Runs acs3d with `args` in `cwd`, killed after `limit` (a hang fails the test, not the suite).
fn within(cwd: &Path, args: &[&str], limit: Duration) -> Output {
    let mut child = bin()
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("acs3d starts");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().expect("output");
            panic!(
                "acs3d {args:?} still ran after {limit:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// The shipped NorKyst example with absolute data paths and `key = value` replaced.
fn norkyst(key: &str, value: &str) -> String {
    let text = std::fs::read_to_string(format!(
        "{ROOT}/experiments/scenarios/norkyst-currents.toml"
    ))
    .expect("the example");
    let text = text.replace("\"../../", &format!("\"{ROOT}/"));
    let mut found = false;
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            if line.split('=').next().map(str::trim) == Some(key) {
                found = true;
                format!("{key} = {value}")
            } else {
                line.to_string()
            }
        })
        .collect();
    assert!(found, "{key} is a key of the example");
    lines.join("\n") + "\n"
}

#[test]
fn absurd_pieces_and_speeds_are_refused_at_once_in_one_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let cases = [
        (
            "current_samples",
            "1000000000",
            "current_samples = 1000000000",
        ),
        ("current_samples", "1001", "at most 1000"),
        ("speed_mps", "1e20", "speed_mps = 1e20"),
        ("speed_mps", "1e-20", "0.001 … 1000 m/s"),
        ("speed_mps", "5000.0", "0.001 … 1000 m/s"),
    ];
    for (n, (key, value, needle)) in cases.iter().enumerate() {
        let name = format!("n{n}.toml");
        write(d, &name, &norkyst(key, value));
        for command in [
            &["optimum", "--scenario", &name][..],
            &[
                "run",
                "--scenario",
                &name,
                "--iterations",
                "1",
                "--ants",
                "1",
            ][..],
        ] {
            let o = within(d, command, Duration::from_secs(60));
            assert_bad_input(&o, needle);
        }
    }
    // The experiment's dry run builds nothing, so it must not hang either.
    write(d, "n0.toml", &norkyst("current_samples", "1000000000"));
    write(
        d,
        "e.toml",
        "name = \"e\"\nscenarios = [\"n0.toml\"]\nvariants = [\"basic\"]\nseeds = 1\n",
    );
    let o = within(
        d,
        &["sweep", "e.toml", "--out", "o", "--dry-run"],
        Duration::from_secs(60),
    );
    assert_bad_input(&o, "current_samples");
}

/// demo-spheres with every length multiplied by `factor`.
fn spheres_scaled(factor: f64) -> String {
    let f = |x: f64| format!("{:?}", x * factor);
    format!(
        "kind = \"spheres\"\nname = \"scaled\"\nhalf_width = {}\ndivisions = 10\nlength = {}\n\
         segments = 11\nmargin = {}\nstart = [5, 5]\ngoal = [5, 5]\nspheres = [\n\
         {{ centre = [0.0, {}, 0.0], radius = {} }},\n{{ centre = [{}, {}, {}], radius = {} }},\n]\n",
        f(10.0),
        f(12.0),
        f(0.5),
        f(4.0),
        f(3.0),
        f(2.0),
        f(8.5),
        f(-1.0),
        f(2.5)
    )
}

#[test]
fn scales_beyond_what_the_model_resolves_are_refused_and_those_within_run() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    for (factor, needle) in [
        (1e20, "half_width"),
        (1e9, "the largest length the model resolves"),
        (1e-20, "the smallest spacing the model resolves"),
        (1e-8, "half_width"),
    ] {
        write(d, "s.toml", &spheres_scaled(factor));
        let o = within(
            d,
            &["optimum", "--scenario", "s.toml"],
            Duration::from_secs(60),
        );
        assert_bad_input(&o, needle);
    }
    // One sphere far off (a centre at 1e12) is as unresolvable as a huge cube.
    let far = spheres_scaled(1.0).replace("centre = [0.0, 4.0, 0.0]", "centre = [0.0, 4e12, 0.0]");
    write(d, "far.toml", &far);
    let o = acs3d(d, &["optimum", "--scenario", "far.toml"]);
    assert_bad_input(&o, "spheres[0]");
    for factor in [1e-5, 1e4] {
        write(d, "s.toml", &spheres_scaled(factor));
        let o = acs3d(
            d,
            &[
                "run",
                "--scenario",
                "s.toml",
                "--json",
                "--iterations",
                "30",
            ],
        );
        assert!(o.status.success(), "{factor}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
        assert_eq!(v["status"], "ok", "{factor}: {v}");
        assert_eq!(v["dead_ants"], 0, "{factor}: {v}");
    }
    // A sea-level frame: spacings of a micrometre, a band deeper than any ocean.
    for (key, value, needle) in [
        ("plane_spacing_m", "1e-9", "plane_spacing_m"),
        ("lateral_spacing_m", "1e12", "lateral_spacing_m"),
        ("depth_m", "[5.0, 1e9]", "deeper than any ocean"),
    ] {
        write(d, "sea.toml", &norkyst(key, value));
        let o = within(
            d,
            &["optimum", "--scenario", "sea.toml"],
            Duration::from_secs(60),
        );
        assert_bad_input(&o, needle);
    }
}

#[test]
fn a_year_beyond_the_calendar_is_refused_as_such_not_echoed_as_another() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    for year in [
        "99999999999",
        "9223372036854775807",
        "292277026596",
        "10000",
    ] {
        let time = format!(
            "{{ file = \"{ROOT}/crates/acs3d/data/norkyst-800m-crop.nc\", time = \"{year}-01-14T01:00:00Z\" }}"
        );
        write(d, "y.toml", &norkyst("currents", &time));
        let o = acs3d(d, &["optimum", "--scenario", "y.toml"]);
        assert_bad_input(&o, &format!("year {year} is outside 0 … 9999"));
        assert!(
            !stderr(&o).contains("is not one of the file's"),
            "{}",
            stderr(&o)
        );
    }
}

/// A sphere cube without limits: every node sees the whole next plane, so the allowed sets are
/// far larger than the nodes (the count stops early under a small limit).
const WIDE: &str = "kind = \"spheres\"\nname = \"wide\"\nhalf_width = 10.0\ndivisions = 60\n\
length = 60.0\nsegments = 60\nstart = [30, 30]\ngoal = [30, 30]\nspheres = []\n";

/// The figure in "needs an estimated X to build and run".
fn estimate(o: &Output) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let rest = err
        .split("needs an estimated ")
        .nth(1)
        .unwrap_or_else(|| panic!("no estimate: {err}"));
    rest.split(" to build").next().unwrap_or("").to_string()
}

#[test]
fn the_estimate_of_a_refused_scenario_does_not_grow_with_the_limit() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "wide.toml", WIDE);
    let figures: Vec<String> = ["64MiB", "300MiB", "600MiB", "1GiB"]
        .iter()
        .map(|limit| {
            estimate(&acs3d(
                d,
                &["optimum", "--scenario", "wide.toml", "--max-memory", limit],
            ))
        })
        .collect();
    assert!(
        figures.iter().all(|f| *f == figures[0]),
        "one scenario, one estimate: {figures:?}"
    );
}

#[test]
fn a_sweep_whose_traces_exceed_the_limit_is_refused_before_it_runs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(
        d,
        "long.toml",
        "name = \"long\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 1\n\
         [params]\nants = 1\niterations = 2000000\n",
    );
    for extra in [&["--dry-run"][..], &[][..]] {
        let mut args = vec!["sweep", "long.toml", "--out", "o", "--max-memory", "64MiB"];
        args.extend_from_slice(extra);
        let o = within(d, &args, Duration::from_secs(60));
        assert_bad_input(&o, "needs an estimated");
        assert!(stderr(&o).contains("traces"), "{}", stderr(&o));
        assert!(!d.join("o").exists(), "nothing written");
    }
}

/// The figure after "needs an estimated " in a refusal.
fn needs(o: &Output) -> String {
    let err = stderr(o);
    err.split("needs an estimated ")
        .nth(1)
        .and_then(|rest| rest.split(':').next())
        .unwrap_or_else(|| panic!("no estimate: {err}"))
        .to_string()
}

#[test]
fn a_tuning_whose_traces_exceed_the_limit_is_refused_before_it_runs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(
        d,
        "long.toml",
        "name = \"long\"\nvariants = [\"basic\"]\nscenarios = [\"paper-spheres\"]\nbudget = 40\n\
         test_seeds = [9]\n[fixed]\nants = 1\niterations = 2000000\n\
         [parameters]\nq0 = { min = 0.0, max = 1.0 }\n",
    );
    let mut figures = Vec::new();
    for limit in ["64MiB", "512MiB"] {
        let o = within(
            d,
            &[
                "tune",
                "long.toml",
                "--out",
                "o",
                "--max-memory",
                limit,
                "--quiet",
            ],
            Duration::from_secs(60),
        );
        assert_bad_input(&o, "tuning long needs an estimated");
        assert!(stderr(&o).contains("traces"), "{}", stderr(&o));
        assert!(!d.join("o").exists(), "nothing written");
        figures.push(needs(&o));
    }
    assert_eq!(figures[0], figures[1], "the estimate is the tuning's");
    // The sweep's figure does not grow with the limit either.
    write(
        d,
        "long-sweep.toml",
        "name = \"long\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 1\n\
         [params]\nants = 1\niterations = 2000000\n",
    );
    let sweep_figures: Vec<String> = ["64MiB", "300MiB", "600MiB"]
        .iter()
        .map(|limit| {
            needs(&acs3d(
                d,
                &[
                    "sweep",
                    "long-sweep.toml",
                    "--dry-run",
                    "--max-memory",
                    limit,
                ],
            ))
        })
        .collect();
    assert!(
        sweep_figures.iter().all(|f| *f == sweep_figures[0]),
        "{sweep_figures:?}"
    );
}

#[test]
fn a_sweep_says_the_disk_it_will_write_and_refuses_more_than_is_free() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let experiment = |seeds: u64, iterations: u64| {
        format!(
            "name = \"disk\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = {seeds}\n\
             [params]\nants = 1\niterations = {iterations}\n"
        )
    };
    write(d, "small.toml", &experiment(2, 20000));
    let o = acs3d(d, &["sweep", "small.toml", "--dry-run", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan = stdout(&o);
    assert!(plan.contains("writes an estimated"), "{plan}");
    // 2 runs × 20 000 iterations × 160 bytes and one cell × 20 000 × 400 bytes: 13.7 MiB, a
    // little above what such a sweep writes (about 11.7 MiB: 1.5 MB of journal and 1.5 MB of
    // convergence.csv a run, 6.25 MB of convergence_summary.csv for the cell).
    assert!(plan.contains("writes an estimated 13.7 MiB"), "{plan}");
    // 100 000 seeds × 10 million iterations: about 145 TiB, more than any disk here.
    write(d, "huge.toml", &experiment(100_000, 10_000_000));
    for extra in [&["--dry-run"][..], &[][..]] {
        let mut args = vec![
            "sweep",
            "huge.toml",
            "--out",
            "o",
            "--max-memory",
            "1TiB",
            "--quiet",
        ];
        args.extend_from_slice(extra);
        let o = within(d, &args, Duration::from_secs(60));
        assert_bad_input(&o, "experiment disk will write an estimated");
        assert!(
            stderr(&o).contains("free on the file system"),
            "{}",
            stderr(&o)
        );
        assert!(!d.join("o").exists(), "nothing written");
    }
}
