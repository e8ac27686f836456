//! Issue 30, special files: an output path that is a character device or a FIFO is written into
//! (never renamed over: as root that once replaced /dev/null by a regular file), a FIFO nobody
//! reads and every other non-regular output are refused in one line; a FIFO or a folder given
//! as an input file is refused in one line instead of blocking.
//!
//! The devices are made in a temporary folder (`mknod`, as root only), never the system's.

mod common;

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use common::*;

fn mkfifo(path: &Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(ok.success());
}

/// A character device like /dev/null in `dir`, if this user may make one.
fn null_device(dir: &Path) -> Option<PathBuf> {
    let path = dir.join("null");
    let made = std::process::Command::new("mknod")
        .args(["-m", "666"])
        .arg(&path)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .ok()?;
    made.success().then_some(path)
}

fn is_fifo(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

fn is_char_device(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

/// Runs acs3d, killed after 60 s (a command blocked on a FIFO fails the test, not the suite).
fn bounded(cwd: &Path, args: &[&str]) -> Output {
    let mut child = bin()
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("acs3d starts");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("acs3d {args:?} blocked for 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// Reads everything written into the FIFO at `path` (on another thread), once a writer opens it.
/// A reader of a FIFO, open before the command starts so that the command's check for a reader
/// cannot race a thread's open (it did under load); it reads until [`FifoReader::finish`], called
/// once the command has exited, and what is left in the pipe then.
struct FifoReader {
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
    thread: std::thread::JoinHandle<Vec<u8>>,
}

impl FifoReader {
    fn finish(self) -> Vec<u8> {
        self.done.store(true, std::sync::atomic::Ordering::SeqCst);
        self.thread.join().expect("the reader thread")
    }
}

fn reader(path: &Path) -> FifoReader {
    use std::os::unix::fs::OpenOptionsExt;
    use std::sync::atomic::Ordering;
    // Non-blocking, so that the open does not wait for a writer, nor a read for data.
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .expect("the FIFO opens for reading");
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let finished = done.clone();
    let thread = std::thread::spawn(move || {
        let (mut bytes, mut block) = (Vec::new(), [0u8; 4096]);
        loop {
            // Read after looking at the flag: once the command has exited, one more pass drains it.
            let last = finished.load(Ordering::SeqCst);
            match f.read(&mut block) {
                Ok(n) if n > 0 => bytes.extend_from_slice(&block[..n]),
                Ok(_) => {
                    if last {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    if last {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(_) => break,
            }
        }
        bytes
    });
    FifoReader { done, thread }
}

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// A finished tiny sweep in `d/o`, and the NorKyst example (currents, for `--routes`) in
/// `d/nk.toml`.
fn swept(d: &Path) {
    let example = std::fs::read_to_string(format!(
        "{ROOT}/experiments/scenarios/norkyst-currents.toml"
    ))
    .expect("the example");
    write(
        d,
        "nk.toml",
        &example.replace("\"../../", &format!("\"{ROOT}/")),
    );
    write(d, "tiny.toml", TINY);
    let o = acs3d(d, &["sweep", "tiny.toml", "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Output flags naming one file each, with the text the file must then hold.
fn file_outputs(target: &str) -> Vec<(Vec<String>, &'static str)> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    vec![
        (
            s(&[
                "run",
                "--scenario",
                "paper-spheres",
                "--ants",
                "3",
                "--iterations",
                "5",
                "--geojson",
                target,
            ]),
            "LineString",
        ),
        (
            s(&[
                "optimum",
                "--scenario",
                "paper-spheres",
                "--geojson",
                target,
            ]),
            "LineString",
        ),
        (
            s(&["optimum", "--scenario", "nk.toml", "--routes", target]),
            "|",
        ),
        (s(&["summary", "o", "--out", target]), "|"),
    ]
}

#[test]
fn a_character_device_given_as_an_output_file_is_written_into_not_replaced() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let Some(null) = null_device(d) else {
        eprintln!("not allowed to make a device here: skipped");
        return;
    };
    swept(d);
    let target = null.to_string_lossy().into_owned();
    for (args, _) in file_outputs(&target) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = bounded(d, &args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(is_char_device(&null), "{args:?} replaced the device");
    }
}

#[test]
fn a_fifo_given_as_an_output_file_is_written_into_or_refused_when_nobody_reads() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    swept(d);
    let fifo = d.join("pipe");
    mkfifo(&fifo);
    let target = fifo.to_string_lossy().into_owned();
    for (args, needle) in file_outputs(&target) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let read = reader(&fifo);
        let o = bounded(d, &args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(is_fifo(&fifo), "{args:?} replaced the FIFO");
        let got = String::from_utf8_lossy(&read.finish()).into_owned();
        assert!(got.contains(needle), "{args:?}: the reader got {got:?}");
    }
    // Nobody reading: refused at once, the FIFO left as it is.
    for (args, _) in file_outputs(&target) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = bounded(d, &args);
        // `run` says what it runs before the run: the refusal is the one error line after it.
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        let errors: Vec<&str> = err.lines().filter(|l| l.contains("error")).collect();
        assert_eq!(errors.len(), 1, "{args:?}: {err}");
        assert!(
            errors[0].contains("a FIFO that nobody reads"),
            "{args:?}: {err}"
        );
        assert!(is_fifo(&fifo), "{args:?} replaced the FIFO");
    }
}

#[test]
fn a_fifo_in_place_of_a_table_a_command_writes_is_not_replaced() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    swept(d);
    let fifo = d.join("o/comparison.md");
    mkfifo(&fifo);
    let o = bounded(d, &["compare", "o"]);
    assert_bad_input(&o, "comparison.md: a FIFO that nobody reads");
    assert!(is_fifo(&fifo), "compare replaced the FIFO");
    std::fs::remove_file(&fifo).unwrap();
    let fifo = d.join("o/anytime.csv");
    mkfifo(&fifo);
    let o = bounded(d, &["anytime", "o", "--draws", "10"]);
    assert_bad_input(&o, "anytime.csv: a FIFO that nobody reads");
    assert!(is_fifo(&fifo), "anytime replaced the FIFO");
}

#[test]
fn a_folder_or_socket_given_as_an_output_file_is_refused_in_one_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::create_dir(d.join("folder")).unwrap();
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--geojson",
            "folder",
        ],
    );
    assert_bad_input(&o, "--geojson folder: a folder, not a file");
    let socket = d.join("sock");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let o = acs3d(
        d,
        &[
            "optimum",
            "--scenario",
            "paper-spheres",
            "--geojson",
            "sock",
        ],
    );
    assert_bad_input(&o, "--geojson sock: a socket, not a file");
    assert!(
        std::fs::symlink_metadata(&socket)
            .unwrap()
            .file_type()
            .is_socket()
    );
}

#[test]
fn a_fifo_or_folder_given_as_an_input_file_is_refused_at_once() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    mkfifo(&d.join("in.toml"));
    mkfifo(&d.join("terrain.csv"));
    std::fs::create_dir(d.join("dir.toml")).unwrap();
    write(
        d,
        "ter.toml",
        "kind = \"seabed\"\nterrain = \"terrain.csv\"\n",
    );
    let cases: [(&[&str], &str); 6] = [
        (
            &["run", "--scenario", "in.toml"],
            "in.toml: a FIFO, not a regular file",
        ),
        (
            &["optimum", "--scenario", "in.toml"],
            "in.toml: a FIFO, not a regular file",
        ),
        (
            &["sweep", "in.toml", "--out", "o"],
            "in.toml: a FIFO, not a regular file",
        ),
        (
            &["tune", "in.toml", "--out", "o"],
            "in.toml: a FIFO, not a regular file",
        ),
        (
            &["optimum", "--scenario", "ter.toml"],
            "terrain.csv: a FIFO, not a regular file",
        ),
        (
            &[
                "run",
                "--scenario",
                "paper-seabed",
                "--terrain",
                "terrain.csv",
            ],
            "terrain.csv: a FIFO, not a regular file",
        ),
    ];
    for (args, needle) in cases {
        let o = bounded(d, args);
        assert_bad_input(&o, needle);
    }
    let o = bounded(d, &["sweep", "dir.toml", "--out", "o"]);
    assert_bad_input(&o, "dir.toml: a folder, not a regular file");
    // A table of a sweep folder.
    swept(d);
    std::fs::remove_file(d.join("o/runs.csv")).unwrap();
    mkfifo(&d.join("o/runs.csv"));
    for args in [
        &["summary", "o"][..],
        &["compare", "o"][..],
        &["anytime", "o"][..],
        &["export", "o", "--format", "iohprofiler", "--out", "ioh"][..],
    ] {
        let o = bounded(d, args);
        assert_bad_input(&o, "runs.csv: a FIFO, not a regular file");
    }
}
