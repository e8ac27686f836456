//! `dead_ends = "prune"` on the benchmark suite: no ant dies and every run finds a path on every
//! scenario with a feasible optimum (short runs); `max_turn_deg` and `dead_ends` bad input.

use acs3d_engine::{Algorithm, ColonyParams, DeadEnds, run};

/// The suite's scenarios of 2.06 million lattice nodes, left out of tests that build scenarios.
const LARGE: [&str; 2] = ["synthetic-201x201x51", "synthetic-ridges-201x201x51"];

/// Every suite scenario but the two 2.06-million-node synthetic seabeds (too large for a test of
/// seconds: the smooth one's optimum is the straight line at the top level, which no ant can
/// miss; the ridged one's generator is checked at 41 × 41 × 21 in the engine's `tests/relief.rs`).
#[test]
fn pruned_ants_never_die_on_the_suite_and_every_run_finds_a_path() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/suite.toml");
    let suite = acs3d::input::experiment::Experiment::load(std::path::Path::new(file)).unwrap();
    let mut checked = 0;
    for entry in &suite.scenarios {
        if LARGE.contains(&entry.spec.name()) {
            continue;
        }
        let sc = entry.spec.build().unwrap();
        assert!(sc.optimum().is_some(), "{}", sc.name());
        for variant in ["basic", "improved", "as", "mmas"] {
            for seed in 0..3 {
                let params = ColonyParams {
                    ants: 6,
                    iterations: 3,
                    critical_t: 2,
                    dead_ends: DeadEnds::Prune,
                    ..ColonyParams::default()
                };
                let algorithm = Algorithm::preset(variant).unwrap();
                let record = run(&sc, &algorithm, &params, seed).unwrap();
                if sc.is_time_varying() {
                    // Currents that change with time: the marks are structural, and an ant
                    // whose path does not pass when it gets there dies (docs/currents.md);
                    // every finished path is timed forward.
                    let finished: u64 = record
                        .iterations
                        .iter()
                        .map(|it| u64::from(it.ants_finished))
                        .sum();
                    assert_eq!(finished + record.dead_ants, 18, "{} {variant}", sc.name());
                    if let Some(best) = &record.best {
                        assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
                    }
                    continue;
                }
                assert_eq!(record.dead_ants, 0, "{} {variant} seed {seed}", sc.name());
                let best = record.best.as_ref().expect("a path");
                assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
                assert!(record.iterations.iter().all(|it| it.ants_finished == 6));
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 11, "the suite scenarios but the synthetic seabeds");
}

/// Under `die` ants do die on the tight suite scenarios: the property above is not vacuous.
#[test]
fn without_pruning_ants_die_on_paper_seabed_45_10() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/suite.toml");
    let suite = acs3d::input::experiment::Experiment::load(std::path::Path::new(file)).unwrap();
    let entry = suite
        .scenarios
        .iter()
        .find(|e| e.spec.name() == "paper-seabed-45-10")
        .expect("in the suite");
    let sc = entry.spec.build().unwrap();
    let params = ColonyParams {
        ants: 6,
        iterations: 3,
        ..ColonyParams::default()
    };
    let record = run(&sc, &Algorithm::preset("basic").unwrap(), &params, 0).unwrap();
    assert!(record.dead_ants > 0);
}

/// Runs the CLI on a copy of paper-seabed-45-10 with `extra` appended to its file.
fn run_cli(extra: &str, args: &[&str]) -> std::process::Output {
    let dir = std::env::temp_dir().join(format!("acs3d-constraints-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../experiments/scenarios/suite/paper-seabed-45-10.toml"
    );
    let text = std::fs::read_to_string(base).unwrap() + extra;
    let file = dir.join(format!("s{}.toml", text.len()));
    std::fs::write(&file, text).unwrap();
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_acs3d"));
    cmd.args(["run", "--scenario"]).arg(&file).args(args);
    cmd.output().unwrap()
}

fn one_line_exit_2(out: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn bad_turn_limits_and_dead_end_rules_are_one_line_exit_2() {
    let short = ["--ants", "2", "--iterations", "1"];
    one_line_exit_2(
        &run_cli("max_turn_deg = 200\n", &short),
        "max_turn_deg: 200 must lie in (0, 180] degrees",
    );
    one_line_exit_2(
        &run_cli("max_turn_deg = 0\n", &short),
        "max_turn_deg: 0 must lie in (0, 180] degrees",
    );
    one_line_exit_2(
        &run_cli("max_turn_deg = 10\n", &short),
        "no path from start to goal keeps every turn within 10°, although the heading and pitch limits alone allow one",
    );
    // A flag's value is refused by clap, whose whole message (the error line, then its hint) is
    // kept: the reason is on its first line.
    let mut args = short.to_vec();
    args.extend(["--dead-ends", "nope"]);
    let out = run_cli("", &args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.lines()
            .next()
            .is_some_and(|l| l.contains("dead_ends = nope: must be die or prune")),
        "{err}"
    );
    let mut args = short.to_vec();
    args.extend(["--dead-ends", "prune"]);
    let out = run_cli("max_turn_deg = 45\n", &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("dead ants   0"));
}

/// `dead_ends` is tunable: a tuning file may list it, and irace's parameters.txt carries it.
#[test]
fn dead_ends_is_a_categorical_of_the_tuner_and_of_irace() {
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/tune.toml");
    let text = std::fs::read_to_string(base).unwrap() + "dead_ends = [\"die\", \"prune\"]\n";
    let dir = std::env::temp_dir().join(format!("acs3d-tune-dead-ends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("tune.toml");
    std::fs::write(&file, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_acs3d"))
        .arg("tune")
        .arg(&file)
        .args(["--irace-parameters", "basic"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let params = String::from_utf8_lossy(&out.stdout);
    let line = params
        .lines()
        .find(|l| l.starts_with("dead_ends"))
        .expect("a dead_ends line");
    assert!(
        line.contains("\"--dead-ends \" c") && line.contains("(die, prune)"),
        "{line}"
    );
}

/// `run --json` carries the best path's turning; under a turn limit its largest turn keeps it.
#[test]
fn run_json_reports_the_turning_of_the_best_path() {
    let args = [
        "--ants",
        "4",
        "--iterations",
        "2",
        "--dead-ends",
        "prune",
        "--json",
    ];
    let out = run_cli("max_turn_deg = 45\n", &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let turning = &json["turning"];
    let (total, max) = (
        turning["total_deg"].as_f64().unwrap(),
        turning["max_deg"].as_f64().unwrap(),
    );
    let over = turning["turns_over_1deg"].as_u64().unwrap();
    assert!(max <= 45.0 + 1e-6 && max <= total, "{turning}");
    assert!(over >= 1, "{turning}");
}
