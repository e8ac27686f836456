//! The committed results/paper/ tables are reproducible: re-running some of their runs with
//! `acs3d run` gives exactly the committed rows.

mod common;

use std::collections::HashMap;
use std::path::PathBuf;

use common::*;

fn results_paper() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../results/paper")
}

#[test]
fn committed_paper_runs_are_reproduced_exactly() {
    let runs_csv = results_paper().join("runs.csv");
    let text = std::fs::read_to_string(&runs_csv)
        .unwrap_or_else(|e| panic!("{}: {e} (run `make paper`)", runs_csv.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("runs.csv has no column {name}"))
    };
    let mut checked: HashMap<(String, String), usize> = HashMap::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let key = (
            f[col("scenario")].to_string(),
            f[col("variant")].to_string(),
        );
        // The first two seeds of every scenario × variant.
        let count = checked.entry(key.clone()).or_insert(0);
        if *count == 2 {
            continue;
        }
        *count += 1;
        let mut args = vec![
            "run",
            "--json",
            "--scenario",
            f[col("scenario")],
            "--variant",
            f[col("variant")],
            "--ants",
            f[col("ants")],
            "--iterations",
            f[col("iterations")],
            "--seed",
            f[col("seed")],
        ];
        for (flag, column) in [
            ("--q0", "q0"),
            ("--rho", "rho"),
            ("--mu", "mu"),
            ("--beta", "beta"),
            ("--critical-t", "critical_t"),
            ("--heuristic", "heuristic"),
        ] {
            if !f[col(column)].is_empty() {
                args.push(flag);
                args.push(f[col(column)]);
            }
        }
        let out = acs3d(&results_paper(), &args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        let run_id = f[col("run_id")];
        let expect_f64 = |column: &str| f[col(column)].parse::<f64>().expect("a number");
        assert_eq!(
            json["best"].as_f64(),
            Some(expect_f64("best")),
            "run {run_id}: best"
        );
        assert_eq!(
            json["optimum"].as_f64(),
            Some(expect_f64("optimum")),
            "run {run_id}: optimum"
        );
        assert_eq!(
            json["best_iteration"]
                .as_u64()
                .map(|v| v.to_string())
                .as_deref(),
            Some(f[col("best_iteration")]),
            "run {run_id}: best_iteration"
        );
        assert_eq!(
            json["dead_ants"].as_u64().map(|v| v.to_string()).as_deref(),
            Some(f[col("dead_ants")]),
            "run {run_id}: dead_ants"
        );
    }
    assert!(
        checked.len() >= 10,
        "every scenario × variant of the paper experiment: {checked:?}"
    );
}
