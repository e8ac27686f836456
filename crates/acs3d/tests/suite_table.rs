//! Issue 18 (smoothness in every table, the suite re-run): runs.csv's turning columns and the rule
//! that decides when a table has them, `compare --metric turning|max-turn|turns`, `acs3d summary`
//! and docs/suite.md's copy of it, and a variant's own parameter values in an experiment file.

mod common;

use std::fmt::Write as _;
use std::path::Path;

use acs3d::ops::compare::{CompareOptions, Matching, Metric, Verdict, compare};
use acs3d_engine::ScenarioSpec;
use acs3d_stats::{Alternative, mann_whitney_u, median};
use common::{acs3d, assert_bad_input, assert_same_tables, stdout, write};

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

const SEABED_45_10: &str =
    "kind = \"seabed\"\nname = \"t\"\nmax_heading_deg = 45.0\nmax_pitch_deg = 10.0\n";

/// An experiment over scenario file `t.toml` of `dir` (basic and improved, short runs).
fn experiment(extra_top: &str, extra_variants: &str, grid: &str) -> String {
    format!(
        "name = \"x\"\nscenarios = [\"t.toml\"]\nvariants = [\"basic\", \"improved\"{extra_variants}]\n\
         seeds = 3\n{extra_top}\n[params]\nants = 6\niterations = 8\n{grid}"
    )
}

fn sweep(dir: &Path, scenario: &str, exp: &str) -> String {
    write(dir, "t.toml", scenario);
    write(dir, "x.toml", exp);
    let out = acs3d(
        dir,
        &["sweep", "x.toml", "--out", "out", "--quiet", "--force"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    std::fs::read_to_string(dir.join("out/runs.csv")).unwrap()
}

fn header(runs: &str) -> Vec<&str> {
    runs.lines().next().unwrap().split(',').collect()
}

const TURNING: [&str; 3] = ["turning_deg", "largest_turn_deg", "turns_over_1deg"];

#[test]
fn turning_columns_come_with_turning_true_or_a_turn_limit_and_not_at_180_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let plain = sweep(d, SEABED_45_10, &experiment("", "", ""));
    assert!(TURNING.iter().all(|c| !header(&plain).contains(c)));

    // max_turn_deg = 180 is no limit: the very same runs.csv.
    let at_180 = sweep(
        d,
        &format!("{SEABED_45_10}max_turn_deg = 180.0\n"),
        &experiment("", "", ""),
    );
    assert_eq!(at_180, plain);

    let asked = sweep(d, SEABED_45_10, &experiment("turning = true", "", ""));
    assert_eq!(header(&asked)[header(&asked).len() - 3..], TURNING);
    // The runs are the same; only the columns are added.
    for (a, p) in asked.lines().zip(plain.lines()).skip(1) {
        assert!(a.starts_with(p), "{a} vs {p}");
    }

    let limited = sweep(
        d,
        &format!("{SEABED_45_10}max_turn_deg = 60.0\n"),
        &experiment("", "", "[grid]\ndead_ends = [\"prune\"]\n"),
    );
    assert_eq!(header(&limited)[header(&limited).len() - 3..], TURNING);
}

/// The turning columns are the engine's `Scenario::turning` of the best path of paths.csv.
#[test]
fn turning_columns_are_the_turning_of_the_best_path() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scenario_text = format!("{SEABED_45_10}max_turn_deg = 60.0\n");
    let runs = sweep(
        d,
        &scenario_text,
        &experiment("", "", "[grid]\ndead_ends = [\"prune\"]\n"),
    );
    let spec: toml::Table = toml::from_str(&scenario_text).unwrap();
    assert_eq!(spec["max_turn_deg"].as_float(), Some(60.0));
    let scenario = acs3d_engine::builtin("paper-seabed").unwrap();
    let ScenarioSpec::Seabed(mut seabed) = scenario else {
        panic!("paper-seabed is a seabed")
    };
    seabed.limits.max_heading_deg = Some(45.0);
    seabed.limits.max_pitch_deg = Some(10.0);
    seabed.limits.max_turn_deg = Some(60.0);
    let built = ScenarioSpec::Seabed(seabed).build().unwrap();
    let paths = std::fs::read_to_string(d.join("out/paths.csv")).unwrap();
    let h = header(&runs);
    let col = |name: &str| h.iter().position(|c| *c == name).unwrap();
    let mut checked = 0;
    for line in runs.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[col("status")], "ok", "prune finds a path: {line}");
        let id = f[col("run_id")];
        let slots: Vec<u32> = paths
            .lines()
            .skip(1)
            .filter(|l| l.split(',').next() == Some(id))
            .map(|l| {
                let p: Vec<&str> = l.split(',').collect();
                let (i, k): (usize, usize) = (p[3].parse().unwrap(), p[4].parse().unwrap());
                (0..built.slots())
                    .find(|&slot| built.grid_index(slot) == (i, k))
                    .unwrap() as u32
            })
            .collect();
        let t = built.turning(&slots);
        assert_eq!(f[col("turning_deg")], t.total_deg.to_string());
        assert_eq!(f[col("largest_turn_deg")], t.max_deg.to_string());
        assert_eq!(f[col("turns_over_1deg")], t.turns_over_1deg.to_string());
        assert!(
            t.max_deg <= 60.0 + 1e-6,
            "the turn limit holds: {}",
            t.max_deg
        );
        checked += 1;
    }
    assert_eq!(checked, 6);
}

#[test]
fn merged_shards_keep_the_turning_columns() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, SEABED_45_10, &experiment("turning = true", "", ""));
    for k in ["1/2", "2/2"] {
        let name = format!("shard-{}", &k[..1]);
        let out = acs3d(
            d,
            &["sweep", "x.toml", "--out", &name, "--shard", k, "--quiet"],
        );
        assert!(out.status.success(), "{}", common::stderr(&out));
    }
    let out = acs3d(d, &["merge", "--out", "merged", "shard-1", "shard-2"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_same_tables(&d.join("out"), &d.join("merged"));
}

/// A variant's own `params` override `[params]`, fix a grid axis to their value (one cell, keyed
/// as the grid's), and are refused where the variant does not read them.
#[test]
fn a_variant_carries_its_own_parameter_values() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let runs = sweep(
        d,
        SEABED_45_10,
        &experiment(
            "",
            ", { name = \"mmas-t\", base = \"mmas\", params = { rho = 0.02, p_best = 0.01, dead_ends = \"prune\" } }",
            "rho = 0.1\n[grid]\ndead_ends = [\"die\", \"prune\"]\n",
        ),
    );
    let h = header(&runs);
    let col = |name: &str| h.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = runs
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let cells = |v: &str| {
        let mut c: Vec<&str> = rows
            .iter()
            .filter(|r| r[col("variant")] == v)
            .map(|r| r[col("cell")])
            .collect();
        c.dedup();
        c
    };
    assert_eq!(cells("basic"), ["dead_ends=die", "dead_ends=prune"]);
    assert_eq!(cells("mmas-t"), ["dead_ends=prune"]);
    for r in rows.iter().filter(|r| r[col("variant")] == "mmas-t") {
        assert_eq!((r[col("rho")], r[col("p_best")]), ("0.02", "0.01"));
        assert_eq!(r[col("dead_ants")], "0", "prune applies to MMAS");
        assert_eq!(r[col("status")], "ok");
    }
    for r in rows.iter().filter(|r| r[col("variant")] == "basic") {
        assert_eq!(r[col("rho")], "0.1");
    }
    let resolved = std::fs::read_to_string(d.join("out/experiment.toml")).unwrap();
    assert!(resolved.contains("params = { rho = 0.02, dead_ends = \"prune\", p_best = 0.01 }"));

    write(
        d,
        "bad.toml",
        &experiment(
            "",
            ", { name = \"mmas-q\", base = \"mmas\", params = { q0 = 0.5 } }",
            "",
        )
        .replace("name = \"x\"", "name = \"bad\""),
    );
    let out = acs3d(d, &["sweep", "bad.toml", "--out", "bad", "--dry-run"]);
    assert_bad_input(&out, "variant mmas-q: params: q0 does not apply");
    assert!(!d.join("bad").exists());
}

/// `(variant, turning of each run; None = no path)`, scenario `s`, cell `default`.
fn write_turning_runs(dir: &Path, groups: &[(&str, Vec<Option<f64>>)]) {
    let mut r = String::from(
        "run_id,scenario,variant,cell,ants,iterations,q0,rho,mu,beta,critical_t,heuristic,\
         global_rule,seed_index,seed,best,best_iteration,optimum,gap,dead_ants,status,\
         turning_deg,largest_turn_deg,turns_over_1deg\n",
    );
    let mut id = 0;
    for (variant, turning) in groups {
        for (s, t) in turning.iter().enumerate() {
            let (best, gap, status, t_text) = match t {
                Some(t) => {
                    let b = 100.0 + (id % 5) as f64;
                    (
                        b.to_string(),
                        ((b - 100.0) / 100.0).to_string(),
                        "ok",
                        format!("{t},{},{}", t / 4.0, (t / 10.0).floor()),
                    )
                }
                None => (String::new(), String::new(), "no_path", ",,".to_string()),
            };
            writeln!(
                r,
                "{id},s,{variant},default,10,20,0.9,0.1,0.1,2,,segment,best-tour,{s},{},{best},3,100,{gap},{},{status},{t_text}",
                1000 + s,
                id % 3
            )
            .unwrap();
            id += 1;
        }
    }
    std::fs::write(dir.join("runs.csv"), r).unwrap();
}

#[test]
fn compare_turning_is_a_rank_test_over_the_runs_with_a_path_smaller_better() {
    let dir = tempfile::tempdir().unwrap();
    let basic: Vec<Option<f64>> = (0..12).map(|i| Some(300.0 + 7.0 * i as f64)).collect();
    // Smoother, but 4 of its 12 runs find no path: those are left out, not counted as worst.
    let smooth: Vec<Option<f64>> = (0..12)
        .map(|i| (i % 3 != 0).then_some(200.0 + 5.0 * i as f64))
        .collect();
    let lost: Vec<Option<f64>> = vec![None; 12];
    write_turning_runs(
        dir.path(),
        &[
            ("basic", basic.clone()),
            ("smooth", smooth.clone()),
            ("lost", lost),
        ],
    );
    let options = CompareOptions {
        metrics: vec![Metric::Turning, Metric::MaxTurn, Metric::Turns],
        ..CompareOptions::default()
    };
    let report = compare(dir.path(), &options).unwrap();
    // `lost` has no run with a path: no turning comparison for it, and it is not "unmatched".
    assert!(report.rows.iter().all(|r| r.variant == "smooth"));
    assert!(report.unmatched.is_empty());
    assert_eq!(report.rows.len(), 3);
    let xv: Vec<f64> = smooth.iter().flatten().copied().collect();
    let xb: Vec<f64> = basic.iter().flatten().copied().collect();
    let r = &report.rows[0];
    assert_eq!(r.metric, Metric::Turning);
    assert_eq!((r.n_variant, r.n_baseline), (8, 12));
    assert_eq!((r.censored_variant, r.censored_baseline), (4, 0));
    assert_eq!(r.median_variant, median(&xv).unwrap());
    assert_eq!(r.median_baseline, median(&xb).unwrap());
    let p = mann_whitney_u(&xv, &xb, Alternative::Less).unwrap().p;
    assert!(
        (r.p_one_sided - p).abs() < 1e-12,
        "{} vs {p}",
        r.p_one_sided
    );
    assert_eq!(r.verdict, Verdict::Better);
    assert_eq!(r.a12, 1.0);
    // max-turn (a quarter of the total here) ranks the same way.
    assert_eq!(report.rows[1].metric, Metric::MaxTurn);
    assert_eq!(report.rows[1].median_variant, median(&xv).unwrap() / 4.0);
    assert_eq!(report.rows[1].verdict, Verdict::Better);
    assert!(
        dir.path()
            .join("comparison-turning-max-turn-turns.csv")
            .is_file()
    );

    // The other way round, smooth is the baseline and basic is worse.
    let report = compare(
        dir.path(),
        &CompareOptions {
            baseline: "smooth".into(),
            metrics: vec![Metric::Turning],
            report: Some(dir.path().join("other")),
            ..CompareOptions::default()
        },
    )
    .unwrap();
    let r = report.rows.iter().find(|r| r.variant == "basic").unwrap();
    assert_eq!(r.verdict, Verdict::Worse);
}

#[test]
fn compare_turning_without_the_columns_is_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, SEABED_45_10, &experiment("", "", ""));
    let before = common::file_count(&d.join("out"));
    let out = acs3d(d, &["compare", "out", "--metric", "turning"]);
    assert_bad_input(&out, "no column `turning_deg`");
    assert_eq!(common::file_count(&d.join("out")), before);
}

/// `--match cell` pairs cells by key whatever their parameters: a tuned baseline with its own
/// values; the default (parameters) finds no cell of it.
#[test]
fn match_cell_compares_with_a_tuned_baseline_of_the_same_cell() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(
        d,
        SEABED_45_10,
        &experiment(
            "",
            ", { name = \"as-t\", base = \"as\", params = { rho = 0.02, dead_ends = \"prune\" } }",
            "[grid]\ndead_ends = [\"die\", \"prune\"]\n",
        ),
    );
    let by_parameters = CompareOptions {
        baseline: "as-t".into(),
        metrics: vec![Metric::Success],
        report: Some(d.join("p")),
        ..CompareOptions::default()
    };
    let report = compare(&d.join("out"), &by_parameters).unwrap();
    assert!(report.rows.is_empty());
    assert_eq!(report.unmatched.len(), 4);
    let by_cell = CompareOptions {
        matching: Matching::Cell,
        report: Some(d.join("c")),
        ..by_parameters
    };
    let report = compare(&d.join("out"), &by_cell).unwrap();
    let pairs: Vec<(&str, &str, &str)> = report
        .rows
        .iter()
        .map(|r| {
            (
                r.variant.as_str(),
                r.cell.as_str(),
                r.baseline_cell.as_str(),
            )
        })
        .collect();
    assert_eq!(
        pairs,
        [
            ("basic", "dead_ends=prune", "dead_ends=prune"),
            ("improved", "dead_ends=prune", "dead_ends=prune")
        ]
    );
    assert_eq!(report.unmatched.len(), 2, "the die cells have no as-t cell");
}

#[test]
fn summary_gives_runs_with_a_path_median_gap_turning_and_dead_ants() {
    let dir = tempfile::tempdir().unwrap();
    let basic: Vec<Option<f64>> = (0..5).map(|i| Some(10.0 * i as f64)).collect();
    // 3 of 5 without a path: the median gap is +∞, shown as "none".
    let lost: Vec<Option<f64>> = vec![None, Some(40.0), None, Some(20.0), None];
    write_turning_runs(dir.path(), &[("basic", basic), ("lost", lost)]);
    let out = acs3d(dir.path(), &["summary", "."]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[0].contains("median turning (°)"));
    // basic: gaps (100 + id % 5 − 100) / 100 for ids 0..5 = 0 … 4 %: median 2 %; turning median
    // 20; dead ants id % 3 = 0 1 2 0 1: median 1.
    assert_eq!(
        lines[2],
        "| s | basic | default | 5/5 | 102 | 2.0000 % | 20.0 | 1 |"
    );
    // lost: ids 5..10, dead ants 2 0 1 2 0 → median 1; turning median of 40 and 20 = 30.
    assert_eq!(
        lines[3],
        "| s | lost | default | 2/5 | 102 | none | 30.0 | 1 |"
    );
    let out = acs3d(dir.path(), &["summary", ".", "--out", "t.md"]);
    assert!(out.status.success());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("t.md")).unwrap(),
        text
    );
    assert_bad_input(&acs3d(dir.path(), &["summary", "nowhere"]), "nowhere");
}

/// docs/suite.md shows the committed suite table itself, so that it cannot go stale.
#[test]
fn docs_suite_shows_the_committed_summary_table() {
    let table = std::fs::read_to_string(repo().join("results/suite/summary.md")).unwrap();
    let doc = std::fs::read_to_string(repo().join("docs/suite.md")).unwrap();
    assert!(table.lines().count() > 2, "a table");
    assert!(
        doc.contains(&table),
        "docs/suite.md does not hold results/suite/summary.md: run make suite and copy it"
    );
    let runs = std::fs::read_to_string(repo().join("results/suite/runs.csv")).unwrap();
    assert_eq!(header(&runs)[header(&runs).len() - 3..], TURNING);
}
