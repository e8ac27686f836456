//! The batch runner end to end: determinism across threads, shards and merge, kill and resume,
//! refusing foreign folders, pinned headers.

mod common;

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::*;

fn sweep(cwd: &Path, exp: &str, out: &str, extra: &[&str]) {
    let mut args = vec!["sweep", exp, "--out", out, "--quiet"];
    args.extend_from_slice(extra);
    let o = acs3d(cwd, &args);
    assert!(o.status.success(), "sweep {extra:?} failed: {}", stderr(&o));
}

#[test]
fn one_and_two_threads_give_identical_tables() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    sweep(t.path(), "tiny.toml", "one", &["--threads", "1"]);
    sweep(t.path(), "tiny.toml", "two", &["--threads", "2"]);
    assert_same_tables(&t.path().join("one"), &t.path().join("two"));
    // 2 scenarios × (basic 2 cells + improved 4 + improved-edge 4) × 3 seeds, + header
    let runs = std::fs::read_to_string(t.path().join("one/runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 2 * 10 * 3);
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    sweep(t.path(), "tiny.toml", "whole", &["--threads", "2"]);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = format!("s{k}");
        sweep(
            t.path(),
            "tiny.toml",
            &out,
            &["--shard", &shard, "--threads", "1"],
        );
    }
    // the shards' own runs.csv hold runs k-1, k-1+3, …
    let s2 = std::fs::read_to_string(t.path().join("s2/runs.csv")).unwrap();
    let ids: Vec<&str> = s2
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(&ids[..3], ["1", "4", "7"]);
    let o = acs3d(t.path(), &["merge", "--out", "merged", "s3", "s1", "s2"]);
    assert!(o.status.success(), "merge: {}", stderr(&o));
    assert_same_tables(&t.path().join("whole"), &t.path().join("merged"));

    // missing, duplicated and foreign shards are refused, and nothing is written
    let o = acs3d(t.path(), &["merge", "--out", "m2", "s1", "s2"]);
    assert_bad_input(&o, "missing shards of 3: 3");
    let o = acs3d(t.path(), &["merge", "--out", "m2", "s1", "s2", "s2", "s3"]);
    assert_bad_input(&o, "given twice");
    let other = TINY.replace("seeds = 3", "seeds = 4");
    write(t.path(), "other.toml", &other);
    sweep(t.path(), "other.toml", "o1", &["--shard", "1/3"]);
    let o = acs3d(t.path(), &["merge", "--out", "m2", "o1", "s2", "s3"]);
    assert_bad_input(&o, "spec_hash differs");
    assert!(!t.path().join("m2").exists());
}

#[test]
fn a_killed_sweep_resumed_equals_an_uninterrupted_one() {
    let t = tempfile::tempdir().unwrap();
    let exp = r#"
name = "kill"
scenarios = ["paper-spheres"]
variants = ["basic", "improved"]
seeds = 60
[params]
ants = 10
iterations = 60
"#;
    write(t.path(), "kill.toml", exp);
    let mut child = bin()
        .current_dir(t.path())
        .args([
            "sweep",
            "kill.toml",
            "--out",
            "killed",
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let journal = t.path().join("killed/.journal");
    let start = Instant::now();
    let done = |p: &Path| {
        std::fs::read_dir(p)
            .map(|d| {
                d.flatten()
                    .filter(|e| e.file_name().to_string_lossy().starts_with("run-"))
                    .count()
            })
            .unwrap_or(0)
    };
    while done(&journal) < 5 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "sweep made no progress"
        );
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let finished = done(&journal);
    assert!(
        finished < 120,
        "the sweep should have been killed part-way ({finished} runs)"
    );
    assert!(!t.path().join("killed/runs.csv").exists());
    // without --resume the folder is refused
    let o = acs3d(t.path(), &["sweep", "kill.toml", "--out", "killed"]);
    assert_bad_input(&o, "--resume");
    sweep(
        t.path(),
        "kill.toml",
        "killed",
        &["--resume", "--threads", "2"],
    );
    sweep(t.path(), "kill.toml", "clean", &["--threads", "2"]);
    assert_same_tables(&t.path().join("clean"), &t.path().join("killed"));
}

#[test]
fn a_folder_of_another_experiment_is_refused_unless_forced() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    write(
        t.path(),
        "other.toml",
        &TINY.replace("iterations = 12", "iterations = 10"),
    );
    sweep(t.path(), "tiny.toml", "out", &[]);
    let before = std::fs::read(t.path().join("out/runs.csv")).unwrap();
    let o = acs3d(t.path(), &["sweep", "other.toml", "--out", "out"]);
    assert_bad_input(&o, "different experiment");
    assert_eq!(
        std::fs::read(t.path().join("out/runs.csv")).unwrap(),
        before
    );
    sweep(t.path(), "other.toml", "out", &["--force"]);
    assert_ne!(
        std::fs::read(t.path().join("out/runs.csv")).unwrap(),
        before
    );
    // resuming a complete folder rewrites the same tables
    let again = std::fs::read(t.path().join("out/convergence_summary.csv")).unwrap();
    sweep(t.path(), "other.toml", "out", &["--resume"]);
    assert_eq!(
        std::fs::read(t.path().join("out/convergence_summary.csv")).unwrap(),
        again
    );
}

#[test]
fn csv_headers_are_pinned() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    sweep(t.path(), "tiny.toml", "out", &[]);
    let header = |name: &str| {
        std::fs::read_to_string(t.path().join("out").join(name))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    assert_eq!(
        header("runs.csv"),
        "run_id,scenario,variant,cell,ants,iterations,q0,rho,mu,beta,critical_t,heuristic,tau0,backward_share,global_rule,seed_index,seed,best,best_iteration,optimum,gap,dead_ants,status,unit,length_km,travel_s,energy_wh,fifo"
    );
    assert_eq!(
        header("convergence.csv"),
        "run_id,iteration,best_so_far,iteration_best,iteration_mean,ants_finished,beta,join_best,evaluations"
    );
    assert_eq!(
        header("convergence_summary.csv"),
        "scenario,variant,cell,iteration,n,best_mean,best_sd,best_median,best_q1,best_q3,best_min,best_max,gap_mean,gap_sd,gap_median,gap_q1,gap_q3,gap_min,gap_max"
    );
    assert_eq!(
        header("paths.csv"),
        "run_id,position,plane,i,k,x,y,z,east,north,elevation_m,speed_mps"
    );
    assert_eq!(header("timings.csv"), "run_id,wall_seconds");
    let exp = std::fs::read_to_string(t.path().join("out/experiment.toml")).unwrap();
    assert!(exp.contains("spec_hash = \""), "{exp}");
    // cells: critical_t only for the schedule variants; runs rows have the documented shape
    let runs = std::fs::read_to_string(t.path().join("out/runs.csv")).unwrap();
    let row1: Vec<&str> = runs.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row1.len(), 28);
    assert_eq!(&row1[..4], ["0", "paper-spheres", "basic", "q0=0.5"]);
    assert_eq!(row1[10], "", "critical_t is empty for basic");
    assert!(runs.contains(",improved,q0=0.9;critical_t=8,"));
    // the summary has one row per scenario × variant × cell × iteration
    let summary = std::fs::read_to_string(t.path().join("out/convergence_summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + 2 * 10 * 12);
}

#[test]
fn dry_run_counts_and_writes_nothing() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    let o = acs3d(t.path(), &["sweep", "tiny.toml", "--dry-run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("tiny: 60 runs in 20 cells"),
        "{}",
        stdout(&o)
    );
    let o = acs3d(
        t.path(),
        &["sweep", "tiny.toml", "--dry-run", "--shard", "2/4"],
    );
    assert!(
        stdout(&o).contains("shard 2/4: 15 runs -> /")
            && stdout(&o).contains("/results/tiny/shards/2-of-4\n"),
        "{}",
        stdout(&o)
    );
    assert!(!t.path().join("results").exists());
}

#[test]
fn a_variant_can_name_the_scenarios_it_runs_on() {
    let t = tempfile::tempdir().unwrap();
    let exp = r#"
name = "only"
scenarios = ["book-case", "paper-spheres"]
variants = ["basic", { name = "book", base = "book", scenarios = ["book-case"] }]
seeds = 2
[params]
ants = 3
iterations = 5
"#;
    write(t.path(), "only.toml", exp);
    sweep(t.path(), "only.toml", "out", &[]);
    let runs = std::fs::read_to_string(t.path().join("out/runs.csv")).unwrap();
    let pairs: Vec<(String, String)> = runs
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].to_string(), f[2].to_string())
        })
        .collect();
    let count = |s: &str, v: &str| pairs.iter().filter(|(a, b)| a == s && b == v).count();
    assert_eq!(count("book-case", "basic"), 2);
    assert_eq!(count("book-case", "book"), 2);
    assert_eq!(count("paper-spheres", "basic"), 2);
    assert_eq!(
        count("paper-spheres", "book"),
        0,
        "book runs only where it is named"
    );
    let resolved = std::fs::read_to_string(t.path().join("out/experiment.toml")).unwrap();
    assert!(
        resolved.contains("scenarios = [\"book-case\"]"),
        "{resolved}"
    );
}

#[test]
fn bad_experiment_files_are_refused_on_one_line_and_write_nothing() {
    let t = tempfile::tempdir().unwrap();
    let cases: &[(&str, &str, &str)] = &[
        (
            "variant on an unknown scenario",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [{ name = \"b\", base = \"basic\", scenarios = [\"atlantis\"] }]\nseeds = 2\n",
            "'atlantis' is not one of the experiment's scenarios",
        ),
        (
            "unknown key",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\ncolour = 3\n",
            "bad.toml:5:1",
        ),
        (
            "unknown grid key",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[grid]\ngamma = [1.0]\n",
            "bad.toml:6:1",
        ),
        (
            "wrong type",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[params]\nants = \"many\"\n",
            "bad.toml:6:8",
        ),
        ("malformed", "name = \"x\nscenarios = []\n", "bad.toml:1:"),
        (
            "empty axis",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[grid]\nq0 = []\n",
            "q0 = []",
        ),
        (
            "q0 out of range",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[grid]\nq0 = [0.5, 1.5]\n",
            "q0 = 1.5",
        ),
        (
            "rho zero",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[params]\nrho = 0.0\n",
            "rho = 0",
        ),
        (
            "t zero",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"improved\"]\nseeds = 2\n[grid]\ncritical_t = [0]\n",
            "critical_t = 0",
        ),
        (
            "zero seeds",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 0\n",
            "seeds = 0",
        ),
        (
            "unknown scenario",
            "name = \"x\"\nscenarios = [\"nowhere.toml\"]\nvariants = [\"basic\"]\nseeds = 2\n",
            "unknown scenario 'nowhere.toml'",
        ),
        (
            "unknown variant",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"fancy\"]\nseeds = 2\n",
            "variant = fancy",
        ),
        (
            "bad switch",
            "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [{ name = \"v\", base = \"basic\", store = \"leaf\" }]\nseeds = 2\n",
            "bad.toml:3:",
        ),
        (
            "book on paper-seabed",
            "name = \"x\"\nscenarios = [\"paper-seabed\"]\nvariants = [\"book\"]\nseeds = 2\n",
            "variant book cannot run on scenario paper-seabed",
        ),
        (
            "broken scenario file",
            "name = \"x\"\nscenarios = [\"s.toml\"]\nvariants = [\"basic\"]\nseeds = 2\n",
            "s.toml:2:1",
        ),
    ];
    write(t.path(), "s.toml", "kind = \"spheres\"\nradius = 3\n");
    for (what, text, needle) in cases {
        write(t.path(), "bad.toml", text);
        let o = acs3d(t.path(), &["sweep", "bad.toml", "--out", "out"]);
        eprintln!("{what}: {}", stderr(&o).trim());
        assert_bad_input(&o, needle);
        assert!(
            !t.path().join("out").exists(),
            "{what}: nothing may be written"
        );
    }
    write(t.path(), "tiny.toml", TINY);
    for shard in ["3/2", "0/0", "0/4", "1-4", "a/b"] {
        let o = acs3d(
            t.path(),
            &["sweep", "tiny.toml", "--shard", shard, "--out", "out"],
        );
        assert_usage_error(&o, &[shard]);
        assert!(!t.path().join("out").exists());
    }
    assert!(!t.path().join("results").exists());
}

#[test]
fn huge_experiments_are_refused_before_anything_is_expanded() {
    let t = tempfile::tempdir().unwrap();
    let values = |scale: f64| {
        (1..=1000)
            .map(|i| format!("{}", i as f64 / scale))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let head = "name = \"x\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\n";
    let seed_list = (0..1_000_001)
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let cases = [
        (
            "a 10^9-cell grid, even with --dry-run",
            format!(
                "{head}seeds = 2\n[grid]\nq0 = [{}]\nrho = [{}]\nmu = [{}]\n",
                values(1000.0),
                values(1000.0),
                values(1000.0)
            ),
            "1000000000 cells",
        ),
        (
            "too many iterations",
            format!("{head}seeds = 2\n[params]\niterations = 1000000000000\n"),
            "iterations = 1000000000000",
        ),
        (
            "a seed count above the limit",
            format!("{head}seeds = 1000001\n"),
            "1000001 seeds",
        ),
        (
            "a seed list above the same limit",
            format!("{head}seeds = [{seed_list}]\n"),
            "1000001 seeds",
        ),
    ];
    for (what, text, needle) in cases {
        write(t.path(), "big.toml", &text);
        let o = acs3d(
            t.path(),
            &["sweep", "big.toml", "--out", "out", "--dry-run"],
        );
        eprintln!("{what}: {}", stderr(&o).trim());
        assert_bad_input(&o, needle);
        assert!(!t.path().join("out").exists(), "{what}: nothing written");
    }
}

#[test]
fn ctrl_c_stops_scheduling_and_says_how_to_resume() {
    let t = tempfile::tempdir().unwrap();
    let exp = "name = \"int\"\nscenarios = [\"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 400\n[params]\nants = 10\niterations = 60\n";
    write(t.path(), "int.toml", exp);
    let child = bin()
        .current_dir(t.path())
        .args([
            "sweep",
            "int.toml",
            "--out",
            "o",
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let journal = t.path().join("o/.journal");
    let start = Instant::now();
    while std::fs::read_dir(&journal).map(|d| d.count()).unwrap_or(0) < 4 {
        assert!(start.elapsed() < Duration::from_secs(60), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("--resume"), "{err}");
    assert!(!t.path().join("o/runs.csv").exists());
}

#[test]
fn a_scenario_without_a_path_gives_no_path_rows_not_an_abort() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "block.toml",
        "kind = \"spheres\"\nname = \"blocked\"\nlength = 40.0\nsegments = 20\nspheres = [{ centre = [0.0, 20.0, 0.0], radius = 14.5 }]\n",
    );
    write(
        t.path(),
        "e.toml",
        "name = \"np\"\nscenarios = [\"block.toml\", \"paper-spheres\"]\nvariants = [\"basic\"]\nseeds = 2\n[params]\nants = 3\niterations = 3\n",
    );
    sweep(t.path(), "e.toml", "o", &[]);
    let runs = std::fs::read_to_string(t.path().join("o/runs.csv")).unwrap();
    let at = runs
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "status")
        .unwrap();
    let status: Vec<&str> = runs
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(at).unwrap())
        .collect();
    assert_eq!(status, ["no_path", "no_path", "ok", "ok"]);
    // No best, iteration or gap, and no measures of a path (the unit of the spheres remains).
    assert!(
        runs.lines()
            .nth(1)
            .unwrap()
            .ends_with(",,,,,,no_path,units,,,,")
    );
}

#[test]
fn published_tables_of_the_same_experiment_are_rerun_in_place() {
    // results/ commits the tables without the journal: `make sweep` / `make paper` on a fresh
    // clone must run again into that folder, and write the same bytes.
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "tiny.toml", TINY);
    sweep(t.path(), "tiny.toml", "reference", &[]);
    sweep(t.path(), "tiny.toml", "published", &[]);
    let published = t.path().join("published");
    std::fs::remove_dir_all(published.join(".journal")).unwrap();
    std::fs::remove_file(published.join("convergence.csv")).unwrap();
    sweep(t.path(), "tiny.toml", "published", &[]);
    assert_same_tables(&t.path().join("reference"), &published);
    // The tables of another experiment are still refused.
    write(
        t.path(),
        "other.toml",
        &TINY.replace("seeds = 3", "seeds = 2"),
    );
    let o = acs3d(
        t.path(),
        &["sweep", "other.toml", "--out", "published", "--quiet"],
    );
    assert_bad_input(&o, "published");
}
