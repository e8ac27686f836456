//! `acs3d::plot::plot` on a small hand-written sweep folder: files, sizes, text, determinism, errors.

use std::cell::RefCell;
use std::fmt::Write as _;
use std::path::Path;

use acs3d::plot::plot;
use acs3d_engine::{Scenario, builtin};
use anyhow::Result;

const SCENARIOS: [&str; 2] = ["paper-spheres", "book-case"];
/// (variant, cell): the schedule variant's cell has the extra `critical_t` key.
const VARIANTS: [(&str, &str); 2] = [
    ("basic", "q0=0.9;rho=0.1"),
    ("beta-schedule", "q0=0.9;rho=0.1;critical_t=100"),
];
const SEEDS: usize = 3;
const ITERATIONS: usize = 60;

fn build(name: &str) -> Result<Scenario> {
    Ok(builtin(name)?.build()?)
}

/// Writes runs.csv, convergence_summary.csv and paths.csv for both scenarios × two variants.
fn write_sweep(dir: &Path) -> Result<()> {
    let mut runs = String::from(
        "run_id,scenario,variant,cell,ants,iterations,q0,rho,mu,beta,critical_t,heuristic,global_rule,seed_index,seed,best,best_iteration,optimum,gap,dead_ants,status\n",
    );
    let mut summary = String::from(
        "scenario,variant,cell,iteration,n,best_mean,best_sd,best_median,best_q1,best_q3,best_min,best_max,gap_mean,gap_sd,gap_median,gap_q1,gap_q3,gap_min,gap_max\n",
    );
    let mut paths = String::from("run_id,position,plane,i,k,x,y,z,east,north,elevation_m\n");
    let mut run_id = 0;
    for name in SCENARIOS {
        let scenario = build(name)?;
        let optimum = scenario.optimum().expect("built-ins have a feasible path");
        let opt = optimum.cost;
        let lateral = scenario.axes().lateral;
        let segments = scenario.segments();
        for (v, (variant, cell)) in VARIANTS.iter().enumerate() {
            let final_gap = [0.06, 0.015][v];
            for seed in 0..SEEDS {
                let gap = final_gap * (1.0 + 0.5 * seed as f64);
                let best = opt * (1.0 + gap);
                let critical_t = if v == 1 { "100" } else { "" };
                writeln!(
                    runs,
                    "{run_id},{name},{variant},{cell},20,{ITERATIONS},0.9,0.1,0.1,2,{critical_t},length,best,{seed},{},{best},{},{opt},{gap},0,ok",
                    1000 + seed,
                    ITERATIONS / 2
                )?;
                // The optimum path bent sideways, more for worse runs.
                let amplitude = 0.4 + 4.0 * gap * if v == 0 { 1.0 } else { -1.0 };
                for (plane, &slot) in optimum.slots.iter().enumerate() {
                    let (i, k) = scenario.grid_index(slot as usize);
                    let mut p = scenario.position(plane, slot as usize);
                    let f = plane as f64 / segments as f64;
                    p[lateral] += amplitude * (std::f64::consts::PI * f).sin();
                    writeln!(
                        paths,
                        "{run_id},{plane},{plane},{i},{k},{},{},{},{},{},{}",
                        p[0], p[1], p[2], p[0], p[1], p[2]
                    )?;
                }
                run_id += 1;
            }
            for it in 0..ITERATIONS {
                let decay = (-(it as f64) / [12.0, 7.0][v]).exp();
                let median = opt * (1.0 + final_gap * 1.5 + 0.6 * decay);
                let (q1, q3) = (
                    median - opt * 0.08 * decay - 0.002 * opt,
                    median + opt * 0.12 * decay + 0.004 * opt,
                );
                let g = |c: f64| (c - opt) / opt;
                writeln!(
                    summary,
                    "{name},{variant},{cell},{it},{SEEDS},{median},0.1,{median},{q1},{q3},{q1},{q3},{},0.01,{},{},{},{},{}",
                    g(median),
                    g(median),
                    g(q1),
                    g(q3),
                    g(q1),
                    g(q3)
                )?;
            }
        }
    }
    std::fs::write(dir.join("runs.csv"), runs)?;
    std::fs::write(dir.join("convergence_summary.csv"), summary)?;
    std::fs::write(dir.join("paths.csv"), paths)?;
    Ok(())
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
    let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
    assert_eq!(
        &bytes[bytes.len() - 8..bytes.len() - 4],
        b"IEND",
        "PNG ends with IEND"
    );
    (w, h)
}

#[test]
fn plot_writes_convergence_and_path_figures() -> Result<()> {
    let tmp = tempfile::tempdir()?;
    // ACS3D_PLOT_OUT keeps the figures for a look.
    let kept = std::env::var_os("ACS3D_PLOT_OUT").map(std::path::PathBuf::from);
    let dir = kept.as_deref().unwrap_or(tmp.path());
    std::fs::create_dir_all(dir)?;
    write_sweep(dir)?;
    let calls = RefCell::new(Vec::new());
    let resolver = |name: &str| {
        calls.borrow_mut().push(name.to_string());
        build(name)
    };
    let written = plot(dir, &resolver)?;
    assert_eq!(*calls.borrow(), SCENARIOS, "each scenario is resolved once");

    let cell = "q0-0.9_rho-0.1_critical_t-100";
    let mut expected = Vec::new();
    for name in SCENARIOS {
        expected.push(format!("convergence_{name}_{cell}"));
        for view in ["3d", "top", "side"] {
            expected.push(format!("paths_{name}_{cell}_{view}"));
        }
    }
    let mut names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut want: Vec<String> = expected
        .iter()
        .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
        .collect();
    want.sort();
    assert_eq!(
        names, want,
        "one figure per maximal cell, each as SVG and PNG"
    );

    for stem in &expected {
        let png = std::fs::read(dir.join("figures").join(format!("{stem}.png")))?;
        assert!(png.len() > 10_000, "{stem}.png is only {} bytes", png.len());
        let (w, h) = png_size(&png);
        if stem.starts_with("convergence") {
            assert_eq!((w, h), (1640, 820), "{stem}.png");
        } else if stem.ends_with("_3d") {
            assert_eq!((w, h), (1630, 1050), "{stem}.png");
        } else {
            assert_eq!(w, 1630, "{stem}.png");
            assert!((600..=1200).contains(&h), "{stem}.png height {h}");
        }
        let svg = std::fs::read_to_string(dir.join("figures").join(format!("{stem}.svg")))?;
        assert!(svg.starts_with("<svg"), "{stem}.svg");
        for text in ["basic", "beta-schedule", "exact optimum"] {
            assert!(svg.contains(text), "{stem}.svg lacks '{text}'");
        }
        if stem.starts_with("paths") {
            for text in ["start", "goal", "seed"] {
                assert!(svg.contains(text), "{stem}.svg lacks '{text}'");
            }
        }
    }

    let read =
        |stem: &str| std::fs::read_to_string(dir.join("figures").join(format!("{stem}.svg")));
    let spheres = read(&format!("convergence_paper-spheres_{cell}"))?;
    for text in [
        "iteration",
        "best-so-far cost (units)",
        "gap to the optimum (%)",
        "paper-spheres",
    ] {
        assert!(spheres.contains(text), "convergence SVG lacks '{text}'");
    }
    assert!(
        read(&format!("convergence_book-case_{cell}"))?.contains("best-so-far cost (grid units)")
    );
    let top = read(&format!("paths_book-case_{cell}_top"))?;
    for text in [
        "x, travel (km)",
        "y, lateral (km)",
        "seabed height (m)",
        "median-cost path",
    ] {
        assert!(top.contains(text), "book-case top view lacks '{text}'");
    }
    let side = read(&format!("paths_paper-spheres_{cell}_side"))?;
    for text in [
        "y, travel (units)",
        "z, vertical (units)",
        "spherical obstacles",
    ] {
        assert!(
            side.contains(text),
            "paper-spheres side view lacks '{text}'"
        );
    }

    // Identical inputs give byte-identical SVG.
    let before: Vec<String> = expected
        .iter()
        .map(|s| read(s))
        .collect::<std::io::Result<_>>()?;
    plot(dir, &resolver)?;
    let after: Vec<String> = expected
        .iter()
        .map(|s| read(s))
        .collect::<std::io::Result<_>>()?;
    assert!(before == after, "SVG output is deterministic");
    Ok(())
}

#[test]
fn missing_summary_is_an_error_naming_the_file() -> Result<()> {
    let tmp = tempfile::tempdir()?;
    write_sweep(tmp.path())?;
    std::fs::remove_file(tmp.path().join("convergence_summary.csv"))?;
    let err = plot(tmp.path(), &build).expect_err("no convergence_summary.csv");
    let message = format!("{err:#}");
    assert!(message.contains("convergence_summary.csv"), "{message}");
    assert!(
        !tmp.path().join("figures").exists(),
        "nothing is written on error"
    );
    Ok(())
}
