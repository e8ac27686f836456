//! Issue 21, sizes and values from files: every size that drives an allocation refused within
//! the memory limit before allocating (no abort), bounded checks first, and values that were
//! silently accepted (extra numbers, repeated ASC keys, repeated test seeds, long names).

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::*;

/// An 8 × 5 metre grid, 1 km cells, all water.
const SEA_ASC: &str = "ncols 8\nnrows 5\nxllcenter 0\nyllcenter 0\ncellsize 1000\nnodata_value -9999\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n";

fn sea_file(key: &str, value: &str) -> String {
    let mut text = String::from(
        "kind = \"seabed\"\ndatum = \"sea-level\"\nterrain = \"sea.asc\"\n\
         start = { east = 500.0, north = 2000.0, depth_m = 60.0 }\n\
         goal = { east = 6500.0, north = 2100.0, depth_m = 80.0 }\n",
    );
    for (k, v) in [
        ("depth_m", "[10.0, 100.0]"),
        ("level_m", "30.0"),
        ("plane_spacing_m", "1500.0"),
        ("lateral_spacing_m", "400.0"),
        ("corridor_m", "800.0"),
    ] {
        let v = if k == key { value } else { v };
        text.push_str(&format!("{k} = {v}\n"));
    }
    text
}

/// `optimum` (with `extra` flags) and `sweep --dry-run` of the scenario file `file` are refused
/// on one line naming `needle`, quickly, with nothing written.
fn refused_fast(d: &Path, file: &str, extra: &[&str], needle: &str) {
    let start = Instant::now();
    let mut args = vec!["optimum", "--scenario", file];
    args.extend_from_slice(extra);
    assert_bad_input(&acs3d(d, &args), needle);
    let exp =
        format!("name = \"e\"\nscenarios = [\"{file}\"]\nvariants = [\"basic\"]\nseeds = 1\n");
    write(d, "e.toml", &exp);
    let mut args = vec!["sweep", "e.toml", "--dry-run", "--out", "o"];
    args.extend_from_slice(extra);
    assert_bad_input(&acs3d(d, &args), needle);
    assert!(!d.join("o").exists() && !d.join("results").exists());
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{file}: took {:?}",
        start.elapsed()
    );
}

#[test]
fn sizes_from_files_are_refused_before_they_are_allocated() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    for key in ["ncols", "nrows"] {
        let asc = SEA_ASC.replacen(&format!("{key} "), &format!("{key} 1000000000000\n#"), 1);
        let asc = asc.replacen("\n#8\n", "\n", 1).replacen("\n#5\n", "\n", 1);
        write(d, "big.asc", &asc);
        write(d, "big.toml", "kind = \"seabed\"\nterrain = \"big.asc\"\n");
        for extra in [&[][..], &["--max-memory", "1MiB"][..]] {
            refused_fast(d, "big.toml", extra, "big.asc");
        }
    }
    write(
        d,
        "synth.toml",
        "kind = \"seabed\"\nsynthetic = [1000000, 1000000, 1000]\n",
    );
    refused_fast(
        d,
        "synth.toml",
        &["--max-memory", "1MiB"],
        "synth.toml:2:1: synthetic",
    );
    refused_fast(d, "synth.toml", &[], "above the limit");
    write(d, "sea.asc", SEA_ASC);
    write(d, "fine.toml", &sea_file("", ""));
    assert!(
        acs3d(d, &["optimum", "--scenario", "fine.toml"])
            .status
            .success()
    );
    for (key, value, why) in [
        ("level_m", "1e-9", "level_m = 0.000000001"),
        ("plane_spacing_m", "0.001", "above the limit"),
        ("corridor_m", "1e12", "corridor_m = 1000000000000"),
    ] {
        write(d, "s.toml", &sea_file(key, value));
        refused_fast(d, "s.toml", &["--max-memory", "1MiB"], "scenario s");
        refused_fast(d, "s.toml", &[], why);
    }
}

#[test]
fn extra_numbers_repeated_keys_and_data_rows_are_refused_where_they_are() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "sp.toml", "kind = \"spheres\"\nstart = [5, 5, 5]\n");
    assert_bad_input(
        &acs3d(d, &["optimum", "--scenario", "sp.toml"]),
        "sp.toml:2:9",
    );
    write(d, "sb.toml", "kind = \"seabed\"\nstart = [1, 5, 3, 9]\n");
    assert_bad_input(
        &acs3d(d, &["optimum", "--scenario", "sb.toml"]),
        "exactly 3 numbers",
    );
    write(
        d,
        "sc.toml",
        "kind = \"spheres\"\nspheres = [{ centre = [1.0, 2.0], radius = 1.0 }]\n",
    );
    assert_bad_input(
        &acs3d(d, &["optimum", "--scenario", "sc.toml"]),
        "exactly 3 numbers",
    );
    write(d, "g.toml", "kind = \"seabed\"\nterrain = \"g.asc\"\n");
    write(
        d,
        "g.asc",
        &SEA_ASC.replace("cellsize 1000\n", "cellsize 1000\nncols 9\n"),
    );
    assert_bad_input(
        &acs3d(d, &["optimum", "--scenario", "g.toml"]),
        "key 'ncols' is given again (first on line 1)",
    );
    let nan_row = SEA_ASC.replacen("-120 -125", "nan -125", 1);
    write(d, "g.asc", &nan_row);
    let o = acs3d(d, &["optimum", "--scenario", "g.toml"]);
    assert_bad_input(&o, "nan");
    assert!(!stderr(&o).contains("header key"), "{}", stderr(&o));
}

#[test]
fn names_too_long_for_a_file_name_are_refused_before_anything_is_written() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let long = "n".repeat(300);
    write(
        d,
        "sp.toml",
        &format!("kind = \"spheres\"\nname = \"{long}\"\n"),
    );
    assert_bad_input(
        &acs3d(d, &["optimum", "--scenario", "sp.toml"]),
        "is 300 characters long: at most 100",
    );
    let tune = format!(
        "name = \"{long}\"\nvariants = [\"basic\"]\nscenarios = [\"paper-spheres\"]\nbudget = 90\ntest_seeds = [1]\n[fixed]\nants = 3\niterations = 5\n[parameters]\nq0 = {{ min = 0.0, max = 1.0 }}\n"
    );
    write(d, "t.toml", &tune);
    assert_bad_input(&acs3d(d, &["tune", "t.toml"]), "300 characters long");
    assert!(!d.join("results").exists());
}

#[test]
fn a_test_seed_listed_twice_is_refused() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let tune = "name = \"t\"\nvariants = [\"basic\"]\nscenarios = [\"paper-spheres\"]\nbudget = 90\ntest_seeds = [5000, 5001, 5000]\n[fixed]\nants = 3\niterations = 5\n[parameters]\nq0 = { min = 0.0, max = 1.0 }\n";
    write(d, "t.toml", tune);
    assert_bad_input(
        &acs3d(d, &["tune", "t.toml", "--out", "o"]),
        "t.toml:5:14: test_seeds: seed index 5000 is listed twice",
    );
    assert!(!d.join("o").exists());
}

#[test]
fn sea_and_terrain_errors_say_their_text_once() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "sea.asc", SEA_ASC);
    write(d, "s.toml", &sea_file("level_m", "-1"));
    let o = acs3d(d, &["optimum", "--scenario", "s.toml"]);
    assert_bad_input(&o, "level_m");
    assert_eq!(stderr(&o).matches("level_m").count(), 1, "{}", stderr(&o));
    write(d, "g.toml", "kind = \"seabed\"\nterrain = \"g.asc\"\n");
    write(d, "g.asc", &SEA_ASC.replace("-155\n", "-155 -160\n"));
    let o = acs3d(d, &["optimum", "--scenario", "g.toml"]);
    assert_bad_input(&o, "values");
    assert_eq!(stderr(&o).matches("expected").count(), 1, "{}", stderr(&o));
}

#[test]
fn the_first_memory_check_counts_every_per_node_table() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    // 200 million nodes: 9.1 GiB of first tables passed a 16 GiB limit, and the full estimate
    // (238 GiB) came only after minutes of counting.
    write(
        d,
        "y.toml",
        "kind = \"seabed\"\nsynthetic = [1000, 1000, 200]\n",
    );
    let mut child = bin()
        .current_dir(d)
        .args(["optimum", "--scenario", "y.toml", "--max-memory", "16GiB"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(2) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("not refused within 2 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    assert_bad_input(&o, "above the limit of 16.0 GiB");
}
