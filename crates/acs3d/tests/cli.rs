//! `acs3d scenarios`, `optimum` and `run`: output shape, tables of `run --out`, bad input.

mod common;

use assert_cmd::Command;
use common::*;
use predicates::prelude::*;

#[test]
fn every_command_has_help_and_a_bad_command_is_refused() {
    for command in [
        "scenarios",
        "optimum",
        "run",
        "sweep",
        "merge",
        "compare",
        "plot",
    ] {
        Command::cargo_bin("acs3d")
            .unwrap()
            .args([command, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Usage: acs3d"));
    }
    Command::cargo_bin("acs3d")
        .unwrap()
        .arg("fly")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("unrecognized subcommand"));
}

#[test]
fn run_help_lists_every_registry_parameter_with_its_default() {
    let o = acs3d(std::path::Path::new("."), &["run", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    for param in acs3d_engine::params::PARAMS {
        let flag = format!("--{}", param.flag());
        let line = help
            .lines()
            .skip_while(|l| !l.contains(&flag))
            .take(3)
            .collect::<Vec<_>>()
            .join(" ");
        assert!(!line.is_empty(), "{flag} missing from run --help");
        let default = match param.default_value() {
            acs3d_engine::params::Value::Auto => "auto".to_string(),
            v => v.to_string(),
        };
        assert!(
            line.contains(&format!("[default: {default}")),
            "{flag}: no default in `{line}`"
        );
    }
}

#[test]
fn the_book_program_runs_on_its_own_case_and_is_refused_elsewhere() {
    Command::cargo_bin("acs3d")
        .unwrap()
        .args([
            "run",
            "--scenario",
            "book-case",
            "--variant",
            "book",
            "--iterations",
            "5",
            "--json",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("\"variant\":\"book\""));
    Command::cargo_bin("acs3d")
        .unwrap()
        .args(["run", "--scenario", "paper-spheres", "--variant", "book"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "variant book cannot run on scenario paper-spheres",
        ));
}

#[test]
fn scenarios_lists_one_line_each() {
    let t = tempfile::tempdir().unwrap();
    let o = acs3d(t.path(), &["scenarios"]);
    assert!(o.status.success());
    let text = stdout(&o);
    let names: Vec<&str> = text
        .lines()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert!(
        names.contains(&"paper-spheres")
            && names.contains(&"paper-seabed")
            && names.contains(&"book-case")
    );
}

#[test]
fn optimum_json_has_the_path() {
    let t = tempfile::tempdir().unwrap();
    let o = acs3d(
        t.path(),
        &["optimum", "--scenario", "paper-spheres", "--json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["scenario"], "paper-spheres");
    assert!(v["optimum"].as_f64().unwrap() > 21.0);
    let path = v["path"].as_array().unwrap();
    assert_eq!(path.len(), 22);
    for key in ["plane", "i", "k", "x", "y", "z"] {
        assert!(path[0].get(key).is_some(), "node has {key}");
    }
}

#[test]
fn run_json_and_out_tables() {
    let t = tempfile::tempdir().unwrap();
    let o = acs3d(
        t.path(),
        &[
            "run",
            "--scenario",
            "paper-spheres",
            "--variant",
            "improved",
            "--ants",
            "5",
            "--iterations",
            "15",
            "--seed",
            "3",
            "--json",
            "--out",
            "r",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "best",
        "best_iteration",
        "optimum",
        "gap",
        "path",
        "dead_ants",
        "wall_seconds",
    ] {
        assert!(v.get(key).is_some(), "run JSON has {key}");
    }
    let conv = std::fs::read_to_string(t.path().join("r/convergence.csv")).unwrap();
    assert_eq!(
        conv.lines().next().unwrap(),
        "run_id,iteration,best_so_far,iteration_best,iteration_mean,ants_finished,beta,join_best,evaluations"
    );
    assert_eq!(conv.lines().count(), 16);
    let path = std::fs::read_to_string(t.path().join("r/paths.csv")).unwrap();
    assert_eq!(
        path.lines().next().unwrap(),
        "run_id,position,plane,i,k,x,y,z,east,north,elevation_m,speed_mps"
    );
    assert_eq!(path.lines().count(), 23);
    // the text summary
    let o = acs3d(
        t.path(),
        &[
            "run",
            "--scenario",
            "book-case",
            "--variant",
            "book",
            "--ants",
            "5",
            "--iterations",
            "10",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for word in ["best", "optimum", "gap", "dead ants", "wall time"] {
        assert!(text.contains(word), "{text}");
    }
}

#[test]
fn scenario_files_of_both_kinds_load() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/scenarios");
    let t = tempfile::tempdir().unwrap();
    for f in ["demo-seabed.toml", "demo-spheres.toml"] {
        let p = format!("{root}/{f}");
        let o = acs3d(t.path(), &["optimum", "--scenario", &p, "--json"]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
    }
    // --terrain replaces the terrain of a seabed
    write(t.path(), "flat.csv", &"0,0,0,0,0,0,0,0,0,0\n".repeat(12));
    let p = format!("{root}/demo-seabed.toml");
    let o = acs3d(
        t.path(),
        &[
            "optimum",
            "--scenario",
            &p,
            "--terrain",
            "flat.csv",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Runs `args` and expects a one-line bad-input error mentioning `needle`, and no `out` folder.
fn refused(dir: &std::path::Path, args: &[&str], needle: &str) {
    let mut all = args.to_vec();
    all.extend_from_slice(&["--out", "out"]);
    let o = acs3d(dir, &all);
    eprintln!("{args:?}: {}", stderr(&o).trim());
    if stderr(&o).lines().count() > 1 {
        // clap's own errors keep their hints and the usage (issue 21), so span several lines.
        assert_usage_error(&o, &[needle]);
    } else {
        assert_bad_input(&o, needle);
    }
    assert!(
        !dir.join("out").exists(),
        "{args:?}: nothing may be written"
    );
}

#[test]
fn bad_run_input_is_one_line_exit_2_nothing_written() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let run = |extra: &[&str], needle: &str| {
        let mut args = vec!["run", "--scenario", "paper-spheres"];
        if !extra.contains(&"--iterations") {
            args.extend_from_slice(&["--iterations", "5"]);
        }
        args.extend_from_slice(extra);
        refused(d, &args, needle);
    };
    run(&["--variant", "fancy"], "variant = fancy");
    run(&["--q0", "1.5"], "q0 = 1.5");
    run(&["--q0", "-0.1"], "q0 = -0.1");
    run(&["--rho", "0"], "rho = 0");
    run(&["--rho", "1.5"], "rho = 1.5");
    run(&["--mu", "0"], "mu = 0");
    run(&["--ants", "0"], "ants = 0");
    run(&["--iterations", "0"], "iterations = 0");
    run(&["--critical-t", "0"], "critical_t = 0");
    run(&["--beta", "-1"], "beta = -1");
    run(&["--heuristic", "magic"], "magic");
    run(&["--seed", "x"], "'x'");
    // Hard bounds of the registry: no giant allocation (issue 11, unbounded values).
    run(
        &["--iterations", "1000000000000"],
        "iterations = 1000000000000",
    );
    run(&["--ants", "100001"], "ants = 100001");
    // An option that does not apply to the variant is refused, as a sweep ignores such an axis.
    run(
        &["--variant", "book", "--q0", "0.5"],
        "--q0 does not apply to variant book",
    );
    run(
        &["--variant", "basic", "--critical-t", "50"],
        "--critical-t does not apply to variant basic",
    );
    refused(
        d,
        &["run", "--scenario", "nowhere", "--variant", "basic"],
        "unknown scenario 'nowhere'",
    );
    refused(
        d,
        &["run", "--scenario", "paper-seabed", "--variant", "book"],
        "variant book cannot run on scenario paper-seabed",
    );
    refused(
        d,
        &["run", "--scenario", "paper-spheres", "--terrain", "x.csv"],
        "not a seabed",
    );
}

#[test]
fn bad_terrain_and_scenario_files_are_named_with_line_and_column() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let seabed = |terrain: &str| {
        format!(
            "kind = \"seabed\"\nterrain = \"{terrain}\"\nlateral_range = [1, 3]\nlevel_range = [1, 5]\nstart = [1, 2, 3]\ngoal = [3, 2, 3]\n"
        )
    };
    let cases: &[(&str, &str, &str)] = &[
        (
            "ragged.csv",
            "1,2,3\n1,2\n1,2,3\n",
            "terrain line 2: 2 values, expected 3",
        ),
        ("empty.csv", "\n", "terrain is empty"),
        (
            "word.csv",
            "1,2,3\n1,x,3\n1,2,3\n",
            "terrain line 2, column 2: 'x' is not a number",
        ),
        ("nan.csv", "1,2,3\n1,NaN,3\n1,2,3\n", "not finite"),
        (
            "header.asc",
            "ncols 3\nnrows x\n1 2 3\n",
            "ESRI ASCII header, line 2",
        ),
        (
            "nodata.asc",
            "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n1 2 3\n1 -9999 3\n1 2 3\n",
            "NODATA",
        ),
    ];
    for (name, text, needle) in cases {
        write(d, name, text);
        write(d, "s.toml", &seabed(name));
        refused(
            d,
            &["run", "--scenario", "s.toml", "--iterations", "5"],
            needle,
        );
        let o = acs3d(
            d,
            &["optimum", "--scenario", "paper-seabed", "--terrain", name],
        );
        assert_bad_input(&o, needle);
    }
    write(d, "ok.csv", "0,0,0\n0,0,0\n0,0,0\n");
    let scen = |extra: &str| {
        format!(
            "kind = \"seabed\"\nterrain = \"ok.csv\"\nlateral_range = [1, 3]\nlevel_range = [1, 5]\n{extra}"
        )
    };
    write(d, "s.toml", &scen("start = [1, 9, 3]\ngoal = [3, 2, 3]\n"));
    refused(d, &["run", "--scenario", "s.toml"], "start");
    write(
        d,
        "s.toml",
        &scen("start = [1, 2, 3]\ngoal = [3, 2, 3]\ncolour = 1\n"),
    );
    refused(d, &["run", "--scenario", "s.toml"], "s.toml:7:1");
    write(
        d,
        "s.toml",
        &scen("start = [1, 2, 3]\ngoal = [3, 2, \"top\"]\n"),
    );
    refused(d, &["run", "--scenario", "s.toml"], "s.toml:6:");
    write(
        d,
        "sp.toml",
        "kind = \"spheres\"\nspheres = [{ centre = [0.0, 0.0, 0.0], radius = 2.0 }]\n",
    );
    refused(d, &["run", "--scenario", "sp.toml"], "inside an obstacle");
    write(d, "sp.toml", "kind = \"cubes\"\n");
    refused(d, &["run", "--scenario", "sp.toml"], "kind = \"cubes\"");
}
