//! The departure as a sweep axis (docs/currents.md, "When to leave"; issue #26): one cell per
//! departure of an experiment's `[grid]`, each cell's exact optimum the one `acs3d optimum`
//! gives for the scenario leaving then, the cells told apart by compare, plot and export, and a
//! departure axis on a scenario without currents that change with time refused in one line.

mod common;

use common::*;

use std::collections::BTreeMap;
use std::path::Path;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Two departures, neither the scenario file's own (06:00).
const DEPARTURES: [&str; 2] = ["2015-11-16T00:00:00Z", "2015-11-16T12:00:00Z"];

fn tidal_example() -> String {
    format!("{ROOT}/experiments/scenarios/norkyst-tidal.toml")
}

/// A small experiment over `scenario` with the grid's departure axis `DEPARTURES`.
fn experiment(dir: &Path, scenario: &str) -> std::path::PathBuf {
    let departures = DEPARTURES.map(|d| format!("\"{d}\"")).join(", ");
    write(
        dir,
        "leave.toml",
        &format!(
            r#"
name = "leave"
scenarios = ["{scenario}"]
variants = ["basic", "improved"]
seeds = 2

[params]
ants = 3
iterations = 4

[grid]
departure = [{departures}]
"#
        ),
    )
}

/// The tidal example leaving at `departure` (its `currents` key rewritten, absolute data paths).
fn tidal_leaving(dir: &Path, departure: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(tidal_example()).expect("the example");
    let nc = format!("{ROOT}/crates/acs3d/data/norkyst-800m-tidal.nc");
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("currents") {
                format!("currents = {{ file = \"{nc}\", departure = \"{departure}\" }}")
            } else if l.starts_with("terrain") {
                format!("terrain = \"{nc}\"")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    write(dir, &format!("tidal-{}.toml", &departure[11..13]), &text)
}

/// The rows of a CSV table as maps from column name to value.
fn rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut reader = csv::Reader::from_path(path).expect("a table");
    let header = reader.headers().expect("a header").clone();
    reader
        .records()
        .map(|r| {
            let r = r.expect("a row");
            header
                .iter()
                .zip(r.iter())
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn each_departure_of_the_grid_is_a_cell_whose_optimum_is_the_optimum_leaving_then() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let exp = experiment(d, &tidal_example());
    let out = d.join("leave");
    let o = acs3d(
        d,
        &[
            "sweep",
            exp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--threads",
            "2",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let runs = rows(&out.join("runs.csv"));
    // 2 departures × 2 variants × 2 seeds, departure-major within each variant.
    assert_eq!(runs.len(), 8);
    let mut optimum_by_cell: BTreeMap<String, String> = BTreeMap::new();
    for r in &runs {
        let seen = optimum_by_cell
            .entry(r["cell"].clone())
            .or_insert_with(|| r["optimum"].clone());
        assert_eq!(seen, &r["optimum"], "one optimum per cell: {r:?}");
        assert_eq!(r["status"], "ok", "{r:?}");
        // A colony's cost is a path's time flown from the departure: never below the optimum.
        let best: f64 = r["best"].parse().expect("best");
        let optimum: f64 = r["optimum"].parse().expect("optimum");
        assert!(best >= optimum, "{r:?}");
    }
    let cells: Vec<String> = DEPARTURES.map(|d| format!("departure={d}")).to_vec();
    assert_eq!(
        optimum_by_cell.keys().cloned().collect::<Vec<_>>(),
        cells,
        "{runs:?}"
    );
    for departure in DEPARTURES {
        let file = tidal_leaving(d, departure);
        let o = acs3d(
            d,
            &["optimum", "--scenario", file.to_str().unwrap(), "--json"],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
        let expected = v["optimum"].as_f64().expect("an optimum");
        let cell = format!("departure={departure}");
        let got: f64 = optimum_by_cell[&cell].parse().expect("a number");
        assert_eq!(got, expected, "{cell}");
    }
    let [early, late] = DEPARTURES.map(|d| optimum_by_cell[&format!("departure={d}")].clone());
    assert_ne!(early, late, "the two departures take different times");

    // The same tables on one thread.
    let one = d.join("leave-1");
    let o = acs3d(
        d,
        &[
            "sweep",
            exp.to_str().unwrap(),
            "--out",
            one.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_tables(&out, &one);
    let resolved = std::fs::read_to_string(out.join("experiment.toml")).expect("resolved");
    assert!(
        resolved.contains("departure = [\"2015-11-16T00:00:00Z\", \"2015-11-16T12:00:00Z\"]"),
        "{resolved}"
    );

    // compare: each departure's improved runs against basic's of the same departure only.
    let o = acs3d(d, &["compare", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let comparison = rows(&out.join("comparison.csv"));
    let final_rows: Vec<_> = comparison
        .iter()
        .filter(|r| r["metric"] == "final")
        .collect();
    assert_eq!(final_rows.len(), 2, "{comparison:?}");
    for (row, cell) in final_rows.iter().zip(&cells) {
        assert_eq!(&row["cell"], cell);
        assert_eq!(row["baseline"], "basic", "one baseline cell each: {row:?}");
    }

    // export: each cell's route timed from its own departure, as its runs were.
    let routes = d.join("routes");
    let o = acs3d(
        d,
        &[
            "export",
            out.to_str().unwrap(),
            "--format",
            "gpx",
            "--out",
            routes.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let index = rows(&routes.join("index.csv"));
    assert_eq!(index.len(), 4);
    for r in &index {
        let cost: f64 = r["cost"].parse().expect("cost");
        let route: f64 = r["route_cost"].parse().expect("route cost");
        assert!((cost - route).abs() <= 1e-6 * cost, "{r:?}");
        let departure = r["cell"].trim_start_matches("departure=");
        let gpx = std::fs::read_to_string(routes.join(&r["file"])).expect("the route");
        let first = format!("<time>{}.000Z</time>", departure.trim_end_matches('Z'));
        assert!(gpx.contains(&first), "{first} in {}", r["file"]);
    }
}

#[test]
fn plot_draws_each_departure_cell_with_the_optimum_of_that_departure() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let exp = experiment(d, &tidal_example());
    let out = d.join("leave");
    let o = acs3d(
        d,
        &[
            "sweep",
            exp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = acs3d(d, &["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let runs = rows(&out.join("runs.csv"));
    for departure in DEPARTURES {
        let cell = format!("departure={departure}");
        let optimum: f64 = runs
            .iter()
            .find(|r| r["cell"] == cell)
            .expect("a run of the cell")["optimum"]
            .parse()
            .expect("a number");
        let slug = format!("departure-{}", departure.replace(':', "-"));
        let svg = out
            .join("figures")
            .join(format!("paths_norkyst-tidal_{slug}_top.svg"));
        let text = std::fs::read_to_string(&svg).expect("the cell's path figure");
        let label = format!("dynamic programme) {optimum:.0} s");
        assert!(text.contains(&label), "{label} in {}", svg.display());
    }
}

#[test]
fn a_departure_axis_on_a_scenario_whose_currents_do_not_change_with_time_is_refused() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    let frozen = format!("{ROOT}/experiments/scenarios/norkyst-currents.toml");
    for (scenario, name) in [
        ("paper-spheres", "paper-spheres"),
        (frozen.as_str(), "norkyst-currents"),
    ] {
        let exp = experiment(d, scenario);
        let out = d.join("refused");
        let o = acs3d(
            d,
            &[
                "sweep",
                exp.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_bad_input(&o, "leave.toml:");
        let err = stderr(&o);
        assert!(
            err.contains(&format!("scenario {name}"))
                && err.contains("no currents that change with time"),
            "{err}"
        );
        assert!(!out.exists(), "nothing written: {err}");
        let o = acs3d(d, &["sweep", exp.to_str().unwrap(), "--dry-run"]);
        assert_bad_input(&o, "[grid] departure");
    }
    // A departure outside the file: one line naming the experiment, the scenario and the times.
    let exp = experiment(d, &tidal_example());
    let text = std::fs::read_to_string(&exp)
        .expect("experiment")
        .replace("2015-11-16T12:00:00Z", "2015-11-20T00:00:00Z");
    std::fs::write(&exp, text).expect("rewrite");
    let o = acs3d(d, &["sweep", exp.to_str().unwrap(), "--dry-run"]);
    assert_bad_input(&o, "leave.toml:");
    let err = stderr(&o);
    assert!(
        err.contains("2015-11-20T00:00:00Z") && err.contains("norkyst-tidal"),
        "{err}"
    );
}
