//! Issue 21, messages: clap's errors whole (hints, possible values, usage), the stop grace and
//! `--max-memory` refused with what is wrong, and a merge that names the shards to run.

mod common;

use common::*;

#[test]
fn clap_errors_keep_their_hints_and_the_usage() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    assert_usage_error(&acs3d(d, &["plot"]), &["<DIR>", "Usage: acs3d plot"]);
    assert_usage_error(
        &acs3d(
            d,
            &["run", "--scenario", "paper-spheres", "--iteration", "5"],
        ),
        &["--iterations", "Usage: acs3d run"],
    );
    assert_usage_error(
        &acs3d(d, &["compare", "x", "--metric", "speed"]),
        &["speed", "possible values", "final", "hit1", "auc"],
    );
    assert_usage_error(&acs3d(d, &["runn"]), &["'runn'", "'run'", "Usage"]);
}

#[test]
fn a_stop_grace_that_is_not_a_number_of_seconds_is_refused_before_any_work() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    for bad in ["99999999999999999999", "abc", "-1", "inf", ""] {
        let o = bin()
            .current_dir(t.path())
            .args(["sweep", "tiny.toml", "--out", "o", "--quiet"])
            .env("ACS3D_STOP_GRACE", bad)
            .output()
            .unwrap();
        assert_bad_input(&o, &format!("ACS3D_STOP_GRACE={bad}:"));
        assert!(!t.path().join("o").exists(), "{bad}: the sweep ran");
    }
    let o = bin()
        .current_dir(t.path())
        .args(["sweep", "tiny.toml", "--out", "o", "--dry-run"])
        .env("ACS3D_STOP_GRACE", "2.5")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_memory_limit_too_large_is_not_called_too_small() {
    let t = tempfile::tempdir().unwrap();
    let o = acs3d(
        t.path(),
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--max-memory",
            "18446744073709551616",
        ],
    );
    assert_usage_error(&o, &["too large"]);

    assert!(!stderr(&o).contains("at least 1 byte"), "{}", stderr(&o));
    // The largest count is a limit like any other.
    let o = acs3d(
        t.path(),
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--max-memory",
            "18446744073709551615",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn merge_names_the_missing_shard_and_the_flag_that_runs_it() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    let o = acs3d(
        t.path(),
        &[
            "sweep",
            "tiny.toml",
            "--out",
            "s1",
            "--shard",
            "1/2",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = acs3d(t.path(), &["merge", "--out", "m", "s1"]);
    assert_bad_input(&o, "--shard 2/2");
    assert!(stderr(&o).contains("s1 (1/2)"), "{}", stderr(&o));
    assert!(stderr(&o).contains("experiment tiny"), "{}", stderr(&o));
    assert!(!t.path().join("m").exists());
}

fn experiment(body: &str) -> String {
    format!(
        "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 1\n{body}"
    )
}

#[test]
fn experiment_errors_found_after_parsing_name_file_line_and_column() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let cases = [
        (
            experiment("[params]\nants = 0\n"),
            "x.toml:6:1: [params]: invalid parameter ants = 0",
        ),
        (
            experiment("[params]\nrho = 1e308\n"),
            "x.toml:6:1: [params]: invalid parameter rho = 1e308: must lie in (0, 1]",
        ),
        (
            experiment("[grid]\nrho = [0.1, 1e308]\n"),
            "x.toml:6:1: [grid] rho of variant basic: invalid parameter rho = 1e308",
        ),
        (
            experiment("").replace("seeds = 1", "seeds = \"ten\""),
            "x.toml:4:9: invalid type: string \"ten\", expected a number of seeds",
        ),
        (
            experiment("").replace("[\"paper-spheres\"]", "[\"paper-spheres\", \"nowhere\"]"),
            "x.toml:2:31: unknown scenario 'nowhere'",
        ),
        (
            experiment("").replace("[\"basic\"]", "[\"basic\", \"fancy\"]"),
            "x.toml:3:22: invalid parameter variant = fancy",
        ),
    ];
    for (text, needle) in cases {
        write(d, "x.toml", &text);
        let o = acs3d(d, &["sweep", "x.toml", "--dry-run"]);
        assert_bad_input(&o, needle);
        assert!(!stderr(&o).contains("0000000000"), "{}", stderr(&o));
    }
}

#[test]
fn tune_errors_found_after_parsing_name_file_line_and_column() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let tune = "name = \"t\"\nvariants = [\"basic\"]\nscenarios = [\"paper-spheres\"]\nbudget = 90\ntest_seeds = [5000]\n[fixed]\nants = 3\niterations = 0\n[parameters]\nq0 = { min = 0.0, max = 1.0 }\n";
    write(d, "t.toml", tune);
    assert_bad_input(
        &acs3d(d, &["tune", "t.toml", "--out", "o"]),
        "t.toml:8:1: [fixed]: invalid parameter iterations = 0",
    );
    write(
        d,
        "t.toml",
        &tune
            .replace("iterations = 0", "iterations = 5")
            .replace("[\"paper-spheres\"]", "[\"nowhere\"]"),
    );
    assert_bad_input(
        &acs3d(d, &["tune", "t.toml", "--out", "o"]),
        "t.toml:3:14: unknown scenario 'nowhere'",
    );
    assert!(!d.join("o").exists());
}
