//! Issue 30 break 2, NetCDF read whole before any memory check: a small file that declares
//! huge variables (a sparse NetCDF-3 file, as a forecast of gigabytes is to the reader) is
//! refused by `--max-memory` from its header, in one line, quickly and without allocating what
//! it declares (the child's peak RSS is measured); currents that change with time read only the
//! corridor's window of a large file.
//!
//! The files are written here byte by byte (CDF-2, the 64-bit-offset NetCDF-3 format: a header,
//! then each variable's values at its `begin`); the data of the large ones is left as a hole
//! of the file (`set_len`), which reads as zeros and takes no disk.

mod common;

use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

const NC_CHAR: u32 = 2;
const NC_FLOAT: u32 = 5;
const NC_DOUBLE: u32 = 6;

fn name(out: &mut Vec<u8>, text: &str) {
    out.extend_from_slice(&(text.len() as u32).to_be_bytes());
    out.extend_from_slice(text.as_bytes());
    out.resize(out.len().div_ceil(4) * 4, 0);
}

/// A text attribute.
fn text_attribute(out: &mut Vec<u8>, key: &str, value: &str) {
    name(out, key);
    out.extend_from_slice(&NC_CHAR.to_be_bytes());
    name(out, value);
}

/// A float attribute of one value.
fn float_attribute(out: &mut Vec<u8>, key: &str, value: f32) {
    name(out, key);
    out.extend_from_slice(&NC_FLOAT.to_be_bytes());
    out.extend_from_slice(&1u32.to_be_bytes());
    out.extend_from_slice(&value.to_be_bytes());
}

struct Var {
    name: &'static str,
    dims: Vec<u32>,
    kind: u32,
    attributes: Vec<(&'static str, &'static str)>,
    /// The values written (the rest of the variable is a hole: zeros).
    values: Vec<f64>,
}

/// Writes a CDF-2 file with dimensions time, y, x of the given lengths and the variables of a
/// currents file (time, y, x, the sea floor h, u and v, all with CF attributes).
fn write_netcdf(path: &Path, nt: u64, ny: u64, nx: u64, coordinates: bool, step_m: f64) {
    let lengths = [nt, ny, nx];
    let axis = |n: u64, origin: f64| -> Vec<f64> {
        if coordinates {
            (0..n).map(|i| origin + step_m * i as f64).collect()
        } else {
            Vec::new()
        }
    };
    let speed = vec![("units", "m/s")];
    let vars = vec![
        Var {
            name: "time",
            dims: vec![0],
            kind: NC_DOUBLE,
            attributes: vec![
                ("standard_name", "time"),
                ("units", "hours since 2015-11-16 00:00:00"),
                ("calendar", "gregorian"),
            ],
            values: (0..nt).map(|t| 24.0 * t as f64).collect(),
        },
        Var {
            name: "y",
            dims: vec![1],
            kind: NC_DOUBLE,
            attributes: vec![("standard_name", "projection_y_coordinate"), ("units", "m")],
            values: axis(ny, -400.0),
        },
        Var {
            name: "x",
            dims: vec![2],
            kind: NC_DOUBLE,
            attributes: vec![("standard_name", "projection_x_coordinate"), ("units", "m")],
            values: axis(nx, -400.0),
        },
        Var {
            name: "h",
            dims: vec![1, 2],
            kind: NC_FLOAT,
            attributes: vec![
                ("standard_name", "sea_floor_depth_below_sea_level"),
                ("units", "m"),
            ],
            values: Vec::new(),
        },
        Var {
            name: "u",
            dims: vec![0, 1, 2],
            kind: NC_FLOAT,
            attributes: [&[("standard_name", "x_sea_water_velocity")][..], &speed].concat(),
            values: Vec::new(),
        },
        Var {
            name: "v",
            dims: vec![0, 1, 2],
            kind: NC_FLOAT,
            attributes: [&[("standard_name", "y_sea_water_velocity")][..], &speed].concat(),
            values: Vec::new(),
        },
    ];
    let width = |kind: u32| if kind == NC_DOUBLE { 8 } else { 4 };
    let size = |v: &Var| -> u64 {
        v.dims.iter().map(|&d| lengths[d as usize]).product::<u64>() * width(v.kind)
    };
    // The header's length does not depend on the offsets (8 bytes each): write it twice.
    let header = |begins: &[u64]| -> Vec<u8> {
        let mut h = b"CDF\x02".to_vec();
        h.extend_from_slice(&0u32.to_be_bytes()); // numrecs
        h.extend_from_slice(&0x0Au32.to_be_bytes());
        h.extend_from_slice(&3u32.to_be_bytes());
        for (n, len) in ["time", "y", "x"].iter().zip(lengths) {
            name(&mut h, n);
            h.extend_from_slice(&(len as u32).to_be_bytes());
        }
        h.extend_from_slice(&[0; 8]); // no global attributes
        h.extend_from_slice(&0x0Bu32.to_be_bytes());
        h.extend_from_slice(&(vars.len() as u32).to_be_bytes());
        for (v, begin) in vars.iter().zip(begins) {
            name(&mut h, v.name);
            h.extend_from_slice(&(v.dims.len() as u32).to_be_bytes());
            for d in &v.dims {
                h.extend_from_slice(&d.to_be_bytes());
            }
            let fill = v.kind == NC_FLOAT;
            h.extend_from_slice(&0x0Cu32.to_be_bytes());
            h.extend_from_slice(&(v.attributes.len() as u32 + u32::from(fill)).to_be_bytes());
            for (k, value) in &v.attributes {
                text_attribute(&mut h, k, value);
            }
            if fill {
                float_attribute(&mut h, "_FillValue", 1e20);
            }
            h.extend_from_slice(&v.kind.to_be_bytes());
            let vsize = size(v).div_ceil(4) * 4;
            h.extend_from_slice(&(vsize.min(u32::MAX as u64) as u32).to_be_bytes());
            h.extend_from_slice(&begin.to_be_bytes());
        }
        h
    };
    let start = header(&vec![0; vars.len()]).len() as u64;
    let mut begins = Vec::new();
    let mut at = start;
    for v in &vars {
        begins.push(at);
        at += size(v).div_ceil(4) * 4;
    }
    let mut file = std::fs::File::create(path).expect("create");
    file.write_all(&header(&begins)).expect("header");
    for (v, &begin) in vars.iter().zip(&begins) {
        if v.values.is_empty() {
            continue;
        }
        let bytes: Vec<u8> = v.values.iter().flat_map(|x| x.to_be_bytes()).collect();
        std::io::Seek::seek(&mut file, std::io::SeekFrom::Start(begin)).expect("seek");
        file.write_all(&bytes).expect("values");
    }
    file.set_len(at).expect("the holes");
}

/// What a child did: its exit status, stderr, peak resident memory (KiB) and wall time.
struct Measured {
    code: Option<i32>,
    stderr: String,
    max_rss_kib: i64,
    elapsed: Duration,
}

/// Runs acs3d in `cwd`, its peak RSS from wait4 (that child's own, not the test's others').
// Reaped by wait4 below (std's `wait` cannot give the child's rusage).
#[allow(clippy::zombie_processes)]
fn measured(cwd: &Path, args: &[&str]) -> Measured {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_acs3d"))
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("acs3d starts");
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut stderr)
        .expect("stderr text");
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value for wait4 to fill in.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: the child is ours and not yet reaped; status and usage are valid pointers.
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32, "wait4");
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    Measured {
        code,
        stderr,
        max_rss_kib: usage.ru_maxrss,
        elapsed: start.elapsed(),
    }
}

/// A sea-level scenario on the grid of the test files: terrain `terrain`, currents `currents`
/// (the value of the key), 6 km from west to east through a corridor of ±800 m.
fn scenario(terrain: &str, currents: &str) -> String {
    format!(
        "kind = \"seabed\"\ndatum = \"sea-level\"\nterrain = \"{terrain}\"\ncurrents = {currents}\n\
         objective = \"time\"\nspeed_mps = 1.0\n\
         start = {{ east = 500.0, north = 2000.0, depth_m = 60.0 }}\n\
         goal = {{ east = 6500.0, north = 2100.0, depth_m = 80.0 }}\n\
         depth_m = [10.0, 100.0]\nlevel_m = 30.0\nplane_spacing_m = 1500.0\n\
         lateral_spacing_m = 400.0\ncorridor_m = 800.0\n"
    )
}

/// An 8 × 5 grid of 1 km cells, all water 120 … 155 m deep.
const SEA_ASC: &str = "ncols 8\nnrows 5\nxllcenter 0\nyllcenter 0\ncellsize 1000\nnodata_value -9999\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n\
-120 -125 -130 -135 -140 -145 -150 -155\n";

/// Peak RSS that no refusal may reach: far below what the files declare (gigabytes).
const REFUSAL_RSS_KIB: i64 = 200 * 1024;

fn assert_refused_small(m: &Measured, needles: &[&str]) {
    // Shown with --nocapture: the figures the docs quote.
    eprintln!(
        "refused in {:?}, peak RSS {} KiB: {}",
        m.elapsed,
        m.max_rss_kib,
        m.stderr.trim_end()
    );
    assert_eq!(m.code, Some(2), "exit status, stderr: {}", m.stderr);
    assert_eq!(m.stderr.lines().count(), 1, "one line: {}", m.stderr);
    for needle in needles {
        assert!(m.stderr.contains(needle), "{needle:?} in {}", m.stderr);
    }
    assert!(
        m.max_rss_kib < REFUSAL_RSS_KIB,
        "peak RSS {} KiB refusing: {}",
        m.max_rss_kib,
        m.stderr
    );
    assert!(m.elapsed < Duration::from_secs(20), "took {:?}", m.elapsed);
}

#[test]
fn a_small_file_declaring_huge_variables_is_refused_from_its_header() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    // x of 100 million values (800 MB of coordinates), u and v of 3.2 GB each: 8.8 GB declared,
    // a few hundred bytes on disk.
    write_netcdf(&d.join("wide.nc"), 2, 4, 100_000_000, false, 800.0);
    // A small file whose currents are real: the sea floor test's land mask.
    write_netcdf(&d.join("small.nc"), 2, 12, 12, true, 800.0);
    write(d, "sea.asc", SEA_ASC);
    let cases = [
        // Frozen currents (one time step of the whole grid).
        (
            "frozen.toml",
            scenario("sea.asc", "{ file = \"wide.nc\", time = 0 }"),
            "wide.nc",
        ),
        // Currents that change with time (only the corridor's window: but its axes first).
        (
            "clock.toml",
            scenario(
                "sea.asc",
                "{ file = \"wide.nc\", departure = \"2015-11-16T00:00:00Z\" }",
            ),
            "wide.nc",
        ),
        // A NetCDF sea floor (read whole: its grid is the terrain).
        (
            "floor.toml",
            scenario("wide.nc", "{ file = \"small.nc\", time = 0 }"),
            "wide.nc",
        ),
    ];
    for (file, text, nc) in &cases {
        write(d, file, text);
        for limit in ["64MiB", "1GiB"] {
            let m = measured(d, &["optimum", "--scenario", file, "--max-memory", limit]);
            assert_refused_small(&m, &[nc, "--max-memory", "estimated"]);
        }
        // The figure is the file's, whatever the limit.
        let figure = |limit: &str| {
            let m = measured(d, &["optimum", "--scenario", file, "--max-memory", limit]);
            let e = m.stderr;
            let at = e.find("estimated").expect("an estimate");
            e[at..].split(',').next().unwrap_or("").to_string()
        };
        assert_eq!(figure("64MiB"), figure("2GiB"), "{file}");
        let exp =
            format!("name = \"e\"\nscenarios = [\"{file}\"]\nvariants = [\"basic\"]\nseeds = 1\n");
        write(d, "e.toml", &exp);
        let m = measured(
            d,
            &["sweep", "e.toml", "--dry-run", "--max-memory", "64MiB"],
        );
        assert_refused_small(&m, &[nc, "--max-memory"]);
    }
}

#[test]
fn currents_that_change_with_time_read_only_the_corridors_window_of_a_large_file() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    // 4 000 × 4 000 cells, two steps: u and v 128 MB each, 320 MB in all (zeros: no current).
    write_netcdf(&d.join("big.nc"), 2, 4000, 4000, true, 800.0);
    write(d, "sea.asc", SEA_ASC);
    write(
        d,
        "clock.toml",
        &scenario(
            "sea.asc",
            "{ file = \"big.nc\", departure = \"2015-11-16T06:00:00Z\" }",
        ),
    );
    let m = measured(
        d,
        &[
            "optimum",
            "--scenario",
            "clock.toml",
            "--max-memory",
            "64MiB",
        ],
    );
    assert_eq!(m.code, Some(0), "{}", m.stderr);
    eprintln!(
        "window read in {:?}, peak RSS {} KiB",
        m.elapsed, m.max_rss_kib
    );
    // Its window is a few cells; the whole grid would be 256 MB of f64 a component.
    assert!(m.max_rss_kib < 120 * 1024, "peak RSS {} KiB", m.max_rss_kib);
    // Frozen, the whole grid is read: refused from the header under the same limit.
    write(
        d,
        "frozen.toml",
        &scenario("sea.asc", "{ file = \"big.nc\", time = 0 }"),
    );
    let m = measured(
        d,
        &[
            "optimum",
            "--scenario",
            "frozen.toml",
            "--max-memory",
            "64MiB",
        ],
    );
    assert_refused_small(&m, &["big.nc", "--max-memory"]);
}

#[test]
fn a_signal_while_a_large_file_is_read_stops_the_read_at_once() {
    let t = tempfile::tempdir().expect("tempdir");
    let d = t.path();
    // 16 000 × 16 000 cells, two steps: 5 GB declared (a hole), which the scenario's digest
    // reads in blocks for seconds after the window is read.
    write_netcdf(&d.join("huge.nc"), 2, 16_000, 16_000, true, 800.0);
    write(d, "sea.asc", SEA_ASC);
    write(
        d,
        "clock.toml",
        &scenario(
            "sea.asc",
            "{ file = \"huge.nc\", departure = \"2015-11-16T06:00:00Z\" }",
        ),
    );
    write(
        d,
        "e.toml",
        "name = \"e\"\nscenarios = [\"clock.toml\"]\nvariants = [\"basic\"]\nseeds = 1\n",
    );
    let child = Command::new(env!("CARGO_BIN_EXE_acs3d"))
        .current_dir(d)
        .args(["sweep", "e.toml", "--out", "o", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("acs3d starts");
    std::thread::sleep(Duration::from_millis(800));
    let signalled = Instant::now();
    // SAFETY: kill with a valid pid and signal number.
    let sent = unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    assert_eq!(sent, 0, "the child is still running");
    let out = child.wait_with_output().expect("exits");
    let after = signalled.elapsed();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("stopped by a signal"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        after < Duration::from_secs(5),
        "exited {after:?} after the signal: {err}"
    );
    assert!(!d.join("o").exists(), "nothing written: {err}");
}
