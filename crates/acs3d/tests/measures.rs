//! The best path's measures in the tables (issue: energy objective, runner side): runs.csv's
//! `unit,length_km,travel_s,energy_wh,fifo`, paths.csv's `speed_mps`, the cost unit in compare,
//! summary and anytime, the journal format refused on `--resume` and `merge`, and the check of the
//! new columns.

mod common;

use std::path::Path;

use common::*;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// A tiny experiment over `scenarios` (built-in names or absolute paths): 2 variants × 2 seeds,
/// 6 ants × 12 iterations, dead ends pruned so that every run finds a path.
fn experiment(name: &str, scenarios: &[String]) -> String {
    let list: Vec<String> = scenarios.iter().map(|s| format!("{s:?}")).collect();
    format!(
        "name = \"{name}\"\nscenarios = [{}]\nvariants = [\"basic\", \"improved\"]\nseeds = 2\nmaster_seed = 1\n\n[params]\nants = 6\niterations = 12\ndead_ends = \"prune\"\n",
        list.join(", ")
    )
}

fn scenario(file: &str) -> String {
    format!("{ROOT}/experiments/scenarios/{file}")
}

/// The rows of a CSV file as (header, rows of fields).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("table");
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn number(field: &str) -> Option<f64> {
    (!field.is_empty()).then(|| field.parse().expect("a number"))
}

fn sweep(d: &Path, name: &str, scenarios: &[String]) {
    std::fs::write(d.join(format!("{name}.toml")), experiment(name, scenarios)).expect("write");
    let o = acs3d(
        d,
        &["sweep", &format!("{name}.toml"), "--out", name, "--quiet"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn an_energy_sweep_records_length_time_energy_and_speeds_and_names_wh_everywhere() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    sweep(
        d,
        "energy",
        &[scenario("norkyst-energy.toml"), "paper-seabed".into()],
    );
    let dir = d.join("energy");
    let (header, rows) = csv(&dir.join("runs.csv"));
    let tail: Vec<&str> = header[header.len() - 5..]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(
        tail,
        ["unit", "length_km", "travel_s", "energy_wh", "fifo"],
        "the measure columns follow status (no turning columns here)"
    );
    let at = |name| column(&header, name);
    let mut energy_runs = 0;
    for row in &rows {
        let best = number(&row[at("best")]);
        let (length, time, energy) = (
            number(&row[at("length_km")]),
            number(&row[at("travel_s")]),
            number(&row[at("energy_wh")]),
        );
        assert_eq!(
            row[at("fifo")],
            "",
            "steady and still scenarios have no FIFO verdict"
        );
        match row[at("scenario")].as_str() {
            "norkyst-energy" => {
                assert_eq!(row[at("unit")], "Wh");
                let best = best.expect("pruned runs find a path");
                let energy = energy.expect("energy_wh");
                // The energy of the best path is its cost under the energy objective.
                assert!((energy - best).abs() <= 1e-9 * best, "{energy} vs {best}");
                assert!(length.expect("length_km") > 26.0);
                // Flown at 0.5 … 1.5 m/s: between 26 km / 1.5 m/s and 30 km / 0.5 m/s (currents
                // aside, within a factor of 2).
                let time = time.expect("travel_s");
                assert!(
                    time > 26_000.0 / 1.5 / 2.0 && time < 30_000.0 / 0.5 * 2.0,
                    "{time}"
                );
                energy_runs += 1;
            }
            "paper-seabed" => {
                assert_eq!(row[at("unit")], "km");
                // A length scenario in km: its length is its cost; no time, no energy.
                let best = best.expect("a path");
                let length = length.expect("length_km");
                assert!((length - best).abs() <= 1e-9 * best, "{length} vs {best}");
                assert_eq!((time, energy), (None, None));
            }
            other => panic!("scenario {other}"),
        }
    }
    assert_eq!(energy_runs, 4);

    // paths.csv: the speed of each segment on its first node, from the vehicle's list; empty on
    // the goal and without a speed model.
    let (paths_header, paths) = csv(&dir.join("paths.csv"));
    let (run, speed) = (
        column(&paths_header, "run_id"),
        column(&paths_header, "speed_mps"),
    );
    let energy_ids: Vec<String> = rows
        .iter()
        .filter(|r| r[at("scenario")] == "norkyst-energy")
        .map(|r| r[at("run_id")].clone())
        .collect();
    for id in &energy_ids {
        let nodes: Vec<&Vec<String>> = paths.iter().filter(|p| &p[run] == id).collect();
        let (goal, segments) = nodes.split_last().expect("a path");
        assert_eq!(goal[speed], "");
        for n in segments {
            let v = number(&n[speed]).expect("a speed on every segment");
            assert!([0.5, 0.75, 1.0, 1.25, 1.5].contains(&v), "{v}");
        }
    }
    assert!(
        paths
            .iter()
            .filter(|p| !energy_ids.contains(&p[run]))
            .all(|p| p[speed].is_empty()),
        "no speed without a vehicle model"
    );

    // The unit of the cost in compare, summary and anytime.
    let o = acs3d(d, &["compare", "energy", "--metric", "final"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = stdout(&o);
    assert!(md.contains("| final (Wh) |"), "{md}");
    assert!(md.contains("| final (km) |"), "{md}");
    let o = acs3d(d, &["summary", "energy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stdout(&o);
    assert!(summary.contains("| median best |"), "{summary}");
    let energy_line = summary
        .lines()
        .find(|l| l.starts_with("| norkyst-energy | basic |"))
        .expect("a line of the energy scenario");
    assert!(energy_line.contains(" Wh |"), "{energy_line}");
    let o = acs3d(d, &["anytime", "energy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (ert_header, erts) = csv(&dir.join("anytime.csv"));
    let (scenario_at, unit_at) = (column(&ert_header, "scenario"), column(&ert_header, "unit"));
    for r in &erts {
        let expected = if r[scenario_at] == "norkyst-energy" {
            "Wh"
        } else {
            "km"
        };
        assert_eq!(r[unit_at], expected);
    }
    // The figures' cost axis.
    let o = acs3d(d, &["plot", "energy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(
        dir.join("figures")
            .join("convergence_norkyst-energy_default.svg"),
    )
    .expect("convergence figure");
    assert!(svg.contains("best-so-far cost (Wh)"));
}

#[test]
fn currents_that_change_with_time_record_fifo_and_the_time_flown_forward() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    sweep(
        d,
        "tidal",
        &[
            scenario("norkyst-tidal.toml"),
            scenario("norkyst-currents.toml"),
        ],
    );
    let (header, rows) = csv(&d.join("tidal").join("runs.csv"));
    let at = |name| column(&header, name);
    for row in &rows {
        let best = number(&row[at("best")]).expect("a path");
        let time = number(&row[at("travel_s")]).expect("travel_s");
        assert_eq!(row[at("unit")], "s");
        // The cost of a time scenario is its time; on a clock, flown forward from the departure.
        assert!((time - best).abs() <= 1e-9 * best, "{time} vs {best}");
        assert_eq!(row[at("energy_wh")], "");
        let fifo = &row[at("fifo")];
        match row[at("scenario")].as_str() {
            // `optimum` on this scenario reports FIFO not guaranteed (docs/currents.md).
            "norkyst-tidal" => assert_eq!(fifo, "not-guaranteed"),
            _ => assert_eq!(fifo, "", "a frozen field has no FIFO verdict"),
        }
    }
    // run --json times the path as the tables do.
    let o = acs3d(
        d,
        &[
            "run",
            "--scenario",
            &scenario("norkyst-tidal.toml"),
            "--variant",
            "basic",
            "--ants",
            "4",
            "--iterations",
            "4",
            "--dead-ends",
            "prune",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let best = v["best"].as_f64().expect("best");
    let time = v["travel_s"].as_f64().expect("travel_s");
    assert!((time - best).abs() <= 1e-9 * best, "{time} vs {best}");
}

#[test]
fn run_reports_the_measures_and_writes_the_speeds_in_its_paths_table() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let o = acs3d(
        d,
        &[
            "run",
            "--scenario",
            &scenario("norkyst-energy.toml"),
            "--variant",
            "improved",
            "--ants",
            "6",
            "--iterations",
            "6",
            "--dead-ends",
            "prune",
            "--json",
            "--out",
            "one",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["unit"], "Wh");
    let best = v["best"].as_f64().expect("best");
    assert!((v["energy_wh"].as_f64().expect("energy_wh") - best).abs() <= 1e-9 * best);
    assert!(v["length_km"].as_f64().is_some() && v["travel_s"].as_f64().is_some());
    let speeds = v["speeds_mps"].as_array().expect("speeds_mps");
    let (header, paths) = csv(&d.join("one").join("paths.csv"));
    let speed = column(&header, "speed_mps");
    assert_eq!(paths.len(), speeds.len() + 1);
    for (row, s) in paths.iter().zip(speeds) {
        assert_eq!(number(&row[speed]), s.as_f64());
    }
}

#[test]
fn a_journal_of_the_former_format_is_refused_on_resume_and_merge_in_one_line() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    std::fs::write(
        d.join("e.toml"),
        experiment("e", &["paper-seabed".to_string()]),
    )
    .expect("write");
    // A sweep of format 5 interrupted after its runs were saved: no runs.csv yet, every entry
    // of the older format (its checksum is not what is checked first).
    let o = acs3d(d, &["sweep", "e.toml", "--out", "old", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let journal = d.join("old").join(".journal");
    for e in std::fs::read_dir(&journal).expect("journal").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("run-") {
            let text = std::fs::read_to_string(e.path()).expect("entry");
            let (head, rest) = text.split_once(' ').expect("head");
            let (version, rest) = rest.split_once(' ').expect("version");
            assert_eq!((head, version), ("acs3d-journal", "6"));
            std::fs::write(e.path(), format!("acs3d-journal 5 {rest}")).expect("write");
        }
    }
    std::fs::remove_file(d.join("old").join("runs.csv")).expect("runs.csv");
    let o = acs3d(d, &["sweep", "e.toml", "--out", "old", "--resume"]);
    assert_bad_input(&o, "journal of format 5");
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert!(
        !d.join("old").join("runs.csv").exists(),
        "no partial tables"
    );
    let o = acs3d(d, &["merge", "old", "--out", "merged"]);
    assert_bad_input(&o, "journal of format 5");
    assert!(!d.join("merged").exists());
}

#[test]
fn the_table_check_refuses_negative_or_unknown_measures_in_one_line() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    sweep(d, "m", &["paper-seabed".to_string()]);
    let runs = d.join("m").join("runs.csv");
    let good = std::fs::read_to_string(&runs).expect("runs.csv");
    let header: Vec<&str> = good.lines().next().unwrap_or_default().split(',').collect();
    let set = |name: &str, value: &str| -> String {
        let i = header.iter().position(|c| *c == name).expect("column");
        let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
        let mut fields: Vec<&str> = lines[1].split(',').collect();
        fields[i] = value;
        lines[1] = fields.join(",");
        lines.join("\n") + "\n"
    };
    for (name, value, needle) in [
        ("length_km", "-1", "runs.csv:2: column `length_km`: `-1`"),
        ("travel_s", "inf", "column `travel_s`: `inf`"),
        ("energy_wh", "-0.5", "column `energy_wh`: `-0.5`"),
        ("fifo", "maybe", "column `fifo`: `maybe`"),
        (
            "energy_wh",
            "lots",
            "column `energy_wh`: `lots` is not a valid value",
        ),
    ] {
        std::fs::write(&runs, set(name, value)).expect("write");
        for command in ["summary", "compare"] {
            let o = acs3d(d, &[command, "m"]);
            eprintln!("{command} {name}={value}: {}", stderr(&o).trim());
            assert_bad_input(&o, needle);
        }
    }
    // Empty measures are fine (a length scenario without currents has no time or energy).
    std::fs::write(&runs, set("length_km", "")).expect("write");
    let o = acs3d(d, &["summary", "m"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_best_below_an_optimum_that_fifo_did_not_guarantee_is_not_refused() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    sweep(d, "f", &["paper-seabed".to_string()]);
    let dir = d.join("f");
    // Without convergence.csv, whose last best-so-far would no longer be the run's best.
    std::fs::remove_file(dir.join("convergence.csv")).expect("convergence.csv");
    let runs = dir.join("runs.csv");
    let text = std::fs::read_to_string(&runs).expect("runs.csv");
    let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
    let i = |name: &str| header.iter().position(|c| *c == name).expect("column");
    let below = |fifo: &str| -> String {
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let mut fields: Vec<String> = lines[1].split(',').map(str::to_owned).collect();
        let optimum: f64 = fields[i("optimum")].parse().expect("optimum");
        fields[i("best")] = (optimum * 0.99).to_string();
        fields[i("gap")] = "-0.01".into();
        fields[i("fifo")] = fifo.into();
        lines[1] = fields.join(",");
        lines.join("\n") + "\n"
    };
    std::fs::write(&runs, below("")).expect("write");
    assert_bad_input(&acs3d(d, &["summary", "f"]), "is below the optimum");
    std::fs::write(&runs, below("not-guaranteed")).expect("write");
    let o = acs3d(d, &["summary", "f"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
