//! Issue 30, corrupt tables: summary, compare, anytime and export read a sweep folder through one
//! reader of the typed rows and refuse the same damage the same way: one line naming the file
//! and the line, exit 2, nothing written.

mod common;

use std::path::Path;

use common::*;

/// A finished tiny sweep (two scenarios, three variants, 3 seeds, 12 iterations) in `d/o`.
fn swept(d: &Path) {
    write(d, "tiny.toml", TINY);
    let o = acs3d(d, &["sweep", "tiny.toml", "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The lines of `file` in `dir` (without the final newline), edited by `edit` and written back.
fn edit_lines(dir: &Path, file: &str, edit: impl FnOnce(&mut Vec<String>)) {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    edit(&mut lines);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
}

/// Sets the field `column` of data line `line` (1 = the first row) of `file`.
fn set_field(dir: &Path, file: &str, line: usize, column: &str, value: &str) {
    edit_lines(dir, file, |lines| {
        let at = lines[0].split(',').position(|c| c == column).expect(column);
        let mut fields: Vec<String> = lines[line].split(',').map(str::to_string).collect();
        fields[at] = value.to_string();
        lines[line] = fields.join(",");
    });
}

/// The line (1-based, header = 1) of the first convergence row of run `id` at `iteration`.
fn convergence_line(dir: &Path, id: usize, iteration: usize) -> usize {
    let text = std::fs::read_to_string(dir.join("convergence.csv")).unwrap();
    let prefix = format!("{id},{iteration},");
    text.lines()
        .position(|l| l.starts_with(&prefix))
        .expect("row")
        + 1
}

type Damage = (&'static str, Box<dyn Fn(&Path)>, &'static str);

/// Each damage, and what the refusal must say (after the file name and line).
fn damages() -> Vec<Damage> {
    vec![
        (
            "duplicated run_id",
            Box::new(|o: &Path| {
                edit_lines(o, "runs.csv", |l| {
                    let copy = l[1].clone();
                    l.insert(2, copy);
                })
            }),
            "runs.csv:3: run_id 0 appears twice (first on line 2)",
        ),
        (
            "header-only runs.csv",
            Box::new(|o: &Path| edit_lines(o, "runs.csv", |l| l.truncate(1))),
            "runs.csv: no runs",
        ),
        (
            "header-only convergence.csv",
            Box::new(|o: &Path| edit_lines(o, "convergence.csv", |l| l.truncate(1))),
            "convergence.csv: no rows for run 0",
        ),
        (
            "truncated convergence.csv",
            Box::new(|o: &Path| {
                let p = o.join("convergence.csv");
                let bytes = std::fs::read(&p).unwrap();
                std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
            }),
            "convergence.csv:",
        ),
        (
            "a missing iteration",
            Box::new(|o: &Path| {
                let at = convergence_line(o, 0, 3) - 1;
                edit_lines(o, "convergence.csv", |l| {
                    l.remove(at);
                })
            }),
            "iteration 4 of run 0 where iteration 3 was due",
        ),
        (
            "an extra iteration",
            Box::new(|o: &Path| {
                let at = convergence_line(o, 0, 11) - 1;
                edit_lines(o, "convergence.csv", |l| {
                    let extra = l[at].replacen("0,11,", "0,12,", 1);
                    l.insert(at + 1, extra);
                })
            }),
            "iteration 12 of run 0, which has 12 iterations",
        ),
        (
            "a best-so-far that increases",
            Box::new(|o: &Path| {
                let at = convergence_line(o, 0, 5) - 1;
                set_field(o, "convergence.csv", at, "best_so_far", "99");
            }),
            "column `best_so_far`: `99` of run 0 rises above",
        ),
        (
            "a best-so-far below the optimum",
            Box::new(|o: &Path| {
                let at = convergence_line(o, 0, 11) - 1;
                set_field(o, "convergence.csv", at, "best_so_far", "1");
            }),
            "column `best_so_far`: `1` of run 0 is below the optimum 23.92820323027551",
        ),
        (
            "a duplicated column",
            Box::new(|o: &Path| {
                edit_lines(o, "runs.csv", |l| {
                    l[0].push_str(",gap");
                    for row in l.iter_mut().skip(1) {
                        row.push_str(",0.1");
                    }
                })
            }),
            "runs.csv:1: column gap appears twice",
        ),
        (
            "an empty best on an ok run",
            Box::new(|o: &Path| set_field(o, "runs.csv", 1, "best", "")),
            "runs.csv:2: run 0 is ok but has no best",
        ),
        (
            "a best below the optimum",
            Box::new(|o: &Path| set_field(o, "runs.csv", 1, "best", "3")),
            "runs.csv:2: column `best`: `3` of run 0 is below the optimum",
        ),
        (
            "a NaN gap",
            Box::new(|o: &Path| set_field(o, "runs.csv", 1, "gap", "NaN")),
            "runs.csv:2: column `gap`: `NaN`",
        ),
        (
            "a negative gap",
            Box::new(|o: &Path| set_field(o, "runs.csv", 1, "gap", "-0.5")),
            "runs.csv:2: column `gap`: `-0.5`",
        ),
        (
            "an unknown status",
            Box::new(|o: &Path| set_field(o, "runs.csv", 1, "status", "weird")),
            "runs.csv:2: column `status`: `weird`, expected ok or no_path",
        ),
        (
            "invalid UTF-8",
            Box::new(|o: &Path| {
                let p = o.join("runs.csv");
                let text = std::fs::read(&p).unwrap();
                let at = text.iter().position(|&b| b == b'\n').unwrap() + 3;
                let mut bytes = text.clone();
                bytes[at] = 0xff;
                std::fs::write(&p, bytes).unwrap();
            }),
            "runs.csv:2: not UTF-8",
        ),
        (
            "a run without convergence rows",
            Box::new(|o: &Path| {
                edit_lines(o, "convergence.csv", |l| {
                    l.retain(|row| !row.starts_with("5,"));
                })
            }),
            "convergence.csv: no rows for run 5",
        ),
        (
            "convergence rows of a run runs.csv does not list",
            Box::new(|o: &Path| {
                edit_lines(o, "convergence.csv", |l| {
                    let extra = l[1].replacen("0,", "999,", 1);
                    l.push(extra);
                })
            }),
            "run 999, which runs.csv does not list",
        ),
        (
            "a final best-so-far that is not the run's best",
            Box::new(|o: &Path| {
                let at = convergence_line(o, 0, 11) - 1;
                edit_lines(o, "convergence.csv", |l| {
                    let mut fields: Vec<String> = l[at].split(',').map(str::to_string).collect();
                    let best: f64 = fields[2].parse().unwrap();
                    fields[2] = format!("{}", best * 0.999_999 + 1e-9);
                    l[at] = fields.join(",");
                })
            }),
            "of run 0 is not its best",
        ),
    ]
}

#[test]
fn every_analysis_command_refuses_the_same_damage_in_the_same_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    swept(d);
    let pristine = d.join("pristine");
    std::fs::rename(d.join("o"), &pristine).unwrap();
    let mut failures = Vec::new();
    for (what, damage, needle) in damages() {
        let o = d.join("o");
        let _ = std::fs::remove_dir_all(&o);
        let _ = std::fs::remove_dir_all(d.join("ioh"));
        copy_dir(&pristine, &o);
        damage(&o);
        refused_alike(
            d,
            &o,
            what,
            needle,
            &[
                &["summary", "o"][..],
                &["compare", "o"][..],
                &["anytime", "o", "--draws", "10"][..],
                &["export", "o", "--format", "iohprofiler", "--out", "ioh"][..],
            ],
            "ioh",
            &mut failures,
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(entry.file_name());
        if entry.path().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The line (1-based, header = 1) of the node of run `id` at `position` in paths.csv.
fn path_line(dir: &Path, id: usize, position: usize) -> usize {
    let text = std::fs::read_to_string(dir.join("paths.csv")).unwrap();
    let prefix = format!("{id},{position},");
    text.lines()
        .position(|l| l.starts_with(&prefix))
        .expect("node")
        + 1
}

/// Damage to paths.csv and what the refusal must say (after the file name and line).
fn path_damages() -> Vec<Damage> {
    vec![
        (
            "a run's nodes again after other runs'",
            Box::new(|o: &Path| {
                edit_lines(o, "paths.csv", |l| {
                    let copy = l[1].clone();
                    l.push(copy);
                })
            }),
            "run_id 0 appears again after other runs' nodes (its path starts on line 2)",
        ),
        (
            "a node twice",
            Box::new(|o: &Path| {
                edit_lines(o, "paths.csv", |l| {
                    let copy = l[3].clone();
                    l.insert(4, copy);
                })
            }),
            "paths.csv:5: position 2 of run 0 where position 3 was due",
        ),
        (
            "a bad number",
            Box::new(|o: &Path| set_field(o, "paths.csv", 3, "x", "1.5e")),
            "paths.csv: line 4:",
        ),
        (
            "a coordinate that is not finite",
            Box::new(|o: &Path| set_field(o, "paths.csv", 2, "east", "NaN")),
            "paths.csv:3: column `east`: `NaN` of run 0 is not a finite number",
        ),
        (
            "a node of a run runs.csv does not list",
            Box::new(|o: &Path| {
                edit_lines(o, "paths.csv", |l| {
                    let extra = l[1].replacen("0,", "999,", 1);
                    l.push(extra);
                })
            }),
            "a node of run 999, which runs.csv does not list",
        ),
        (
            "a path cut short at a line's end",
            Box::new(|o: &Path| {
                let end = path_line(o, 1, 0) - 1;
                edit_lines(o, "paths.csv", |l| {
                    l.drain(end - 3..end);
                })
            }),
            "truncated or damaged",
        ),
        (
            "a file cut in the middle of a line",
            Box::new(|o: &Path| {
                let p = o.join("paths.csv");
                let bytes = std::fs::read(&p).unwrap();
                let cut = bytes.len() / 2;
                // Not at a line's end: inside a number.
                let cut = (cut..bytes.len())
                    .find(|&i| bytes[i].is_ascii_digit())
                    .unwrap();
                std::fs::write(&p, &bytes[..cut]).unwrap();
            }),
            "paths.csv",
        ),
        (
            "a header-only paths.csv",
            Box::new(|o: &Path| edit_lines(o, "paths.csv", |l| l.truncate(1))),
            "paths.csv: no nodes for run 0, which found a path",
        ),
    ]
}

#[test]
fn a_corrupt_paths_csv_is_refused_by_plot_and_every_analysis_command_in_one_line() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    swept(d);
    let pristine = d.join("pristine");
    std::fs::rename(d.join("o"), &pristine).unwrap();
    let mut failures = Vec::new();
    for (what, damage, needle) in path_damages() {
        let o = d.join("o");
        let _ = std::fs::remove_dir_all(&o);
        copy_dir(&pristine, &o);
        damage(&o);
        refused_alike(
            d,
            &o,
            what,
            needle,
            &[
                &["plot", "o"][..],
                &["summary", "o"][..],
                &["compare", "o"][..],
                &["export", "o", "--format", "gpx", "--out", "routes"][..],
            ],
            "routes",
            &mut failures,
        );
    }
    // The pristine folder is drawn.
    let out = acs3d(d, &["plot", "pristine"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Runs each command on the damaged folder `o`: each must refuse in one line naming `needle`,
/// exit 2, all with the same line, and write nothing (no file in `o`, no `out` folder in `d`).
fn refused_alike(
    d: &Path,
    o: &Path,
    what: &str,
    needle: &str,
    commands: &[&[&str]],
    out: &str,
    failures: &mut Vec<String>,
) {
    let before = file_count(o);
    let mut refusals = Vec::new();
    for args in commands {
        let run = acs3d(d, args);
        let err = stderr(&run);
        let one_line = err.lines().count() == 1;
        if run.status.code() != Some(2) || !one_line || !err.contains(needle) {
            failures.push(format!(
                "{what}: {} exited {:?}: {}",
                args[0],
                run.status.code(),
                err.trim()
            ));
        }
        refusals.push(err.trim().to_string());
    }
    if refusals.iter().any(|r| *r != refusals[0]) {
        failures.push(format!("{what}: the commands disagree: {refusals:?}"));
    }
    if file_count(o) != before || d.join(out).exists() {
        failures.push(format!("{what}: a refused command wrote files"));
    }
}
