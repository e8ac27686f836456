//! `acs3d plot`: the paper's figures (Fig. 6 convergence, Figs. 7–8 paths) from a sweep folder.
//!
//! [`plot`] reads `DIR/convergence_summary.csv`, `DIR/runs.csv` and `DIR/paths.csv` (schema in
//! `docs/tables.md`; columns are found by header name) and writes every figure twice, as SVG and
//! as PNG, into `DIR/figures/`:
//!
//! * `convergence_<scenario>_<cell>.{svg,png}`: per scenario × cell, the median best-so-far cost
//!   per iteration of each variant with its inter-quartile band (q1–q3), and the exact optimum as
//!   a dashed line; a right-hand axis reads the gap to the optimum in per cent.
//! * `paths_<scenario>_<cell>_{3d,top,side}.{svg,png}`: per scenario × cell, the path of each
//!   variant's **median run** (the run with the median final cost among the variant's seeds; with
//!   an even count the lower of the two middle runs; ties broken by run id), and the exact optimum
//!   path, over the seabed or among the spheres: in 3-D, from above and from the side.
//!
//! # Cells
//! A variant's cell lists only the grid axes that apply to it (`critical_t` only for a β
//! schedule). A figure is drawn for each *maximal* cell of a scenario (one whose `key=value` pairs
//! are not a strict subset of another cell's) and shows every variant whose cell is a subset of it,
//! so a constant-β baseline appears beside the schedule variants of the same grid point.
//!
//! # Determinism
//! Figures are drawn in the order the tables list scenarios, cells and variants, with a bundled
//! font (DejaVu Sans, registered once as `sans-serif`); the SVG text is a pure function of the
//! three tables and the scenarios, with no timestamps.

mod convergence;
mod legend;
mod paths;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use acs3d_engine::Scenario;
use anyhow::{Context, Result, anyhow, bail};

use crate::rows::CellKey;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// The bundled font: DejaVu Sans from Debian's `fonts-dejavu-core` (licence in `assets/`).
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Family name every figure asks for.
pub(crate) const FONT: &str = "sans-serif";

/// Okabe & Ito's colour-blind-safe palette, without black (kept for the optimum) and with yellow
/// last (it reads poorly on white).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0xF0, 0xE4, 0x42), // yellow
];

/// Colour of a variant by its index in the sweep (first appearance in `runs.csv`).
pub(crate) fn variant_colour(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// Registers the bundled font once; every figure function calls this first.
pub(crate) fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        bail!("the bundled font assets/DejaVuSans.ttf could not be loaded")
    }
}

/// Turns a plotters drawing error (whose types differ by backend) into an anyhow error.
pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

/// One row of `convergence_summary.csv` (the columns the figures use).
#[derive(Debug, Clone)]
pub(crate) struct SummaryRow {
    pub variant: String,
    pub cell: String,
    pub iteration: f64,
    pub n: u64,
    pub median: Option<f64>,
    pub q1: Option<f64>,
    pub q3: Option<f64>,
}

/// One row of `runs.csv` (the columns the figures use).
#[derive(Debug, Clone)]
pub(crate) struct RunRow {
    pub run_id: u64,
    pub scenario: String,
    pub variant: String,
    pub cell: String,
    pub seed_index: String,
    pub best: Option<f64>,
    pub optimum: Option<f64>,
}

/// A figure drawn identically on any backend.
pub(crate) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Writes `stem.svg` and `stem.png` into `out`, appending both paths to `written`.
pub(crate) fn write_figure(
    out: &Path,
    stem: &str,
    figure: &impl Figure,
    written: &mut Vec<PathBuf>,
) -> Result<()> {
    let size = figure.size();
    let svg_path = out.join(format!("{stem}.svg"));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        figure
            .draw(&root)
            .with_context(|| format!("drawing {}", svg_path.display()))?;
        root.present().map_err(draw_err)?;
    }
    std::fs::write(&svg_path, svg).with_context(|| format!("writing {}", svg_path.display()))?;
    written.push(svg_path);

    let png_path = out.join(format!("{stem}.png"));
    {
        let root = BitMapBackend::new(&png_path, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        figure
            .draw(&root)
            .with_context(|| format!("drawing {}", png_path.display()))?;
        root.present()
            .map_err(draw_err)
            .with_context(|| format!("writing {}", png_path.display()))?;
    }
    written.push(png_path);
    Ok(())
}

/// Summary rows grouped by scenario, in the order the file lists scenarios.
type Summary = Vec<(String, Vec<SummaryRow>)>;

/// A value the figures can draw: finite, else absent.
fn finite(x: Option<crate::rows::Num>) -> Option<f64> {
    crate::rows::value(x).filter(|v| v.is_finite())
}

fn read_summary(path: PathBuf) -> Result<Summary> {
    let mut out: Summary = Vec::new();
    crate::rows::read_each(&path, |_, r: crate::rows::SummaryRow| {
        let row = SummaryRow {
            variant: r.variant,
            cell: r.cell.to_string(),
            iteration: r.iteration as f64,
            n: r.n,
            median: finite(r.best_median),
            q1: finite(r.best_q1),
            q3: finite(r.best_q3),
        };
        match out.iter_mut().find(|(s, _)| *s == r.scenario) {
            Some((_, rows)) => rows.push(row),
            None => out.push((r.scenario, vec![row])),
        }
        Ok(())
    })?;
    Ok(out)
}

fn read_runs(path: PathBuf) -> Result<Vec<RunRow>> {
    Ok(crate::rows::read_runs(&path)?
        .into_iter()
        .map(|r| RunRow {
            best: r.best.filter(|v| v.is_finite() && r.status == "ok"),
            optimum: r.optimum.filter(|v| v.is_finite()),
            run_id: r.run_id,
            scenario: r.scenario,
            variant: r.variant,
            cell: r.cell.to_string(),
            seed_index: r.seed_index.to_string(),
        })
        .collect())
}

/// Path points of every run: run id → points (x, y, z) ordered by `position`.
type Paths = BTreeMap<u64, Vec<[f64; 3]>>;

fn read_paths(path: PathBuf) -> Result<Paths> {
    let mut raw: BTreeMap<u64, Vec<(u64, [f64; 3])>> = BTreeMap::new();
    crate::rows::read_each(&path, |line, r: crate::rows::PathRow| {
        let p = [r.x.0, r.y.0, r.z.0];
        if let Some(axis) = p.iter().position(|v| !v.is_finite()) {
            bail!(
                "{} line {line}: coordinate '{}' is missing",
                path.display(),
                ["x", "y", "z"][axis]
            );
        }
        raw.entry(r.run_id).or_default().push((r.position, p));
        Ok(())
    })?;
    Ok(raw
        .into_iter()
        .map(|(id, mut pts)| {
            pts.sort_by_key(|&(pos, _)| pos);
            (id, pts.into_iter().map(|(_, p)| p).collect())
        })
        .collect())
}

/// Whether every `key=value` pair of cell `small` is one of cell `big`.
fn cell_subset(small: &str, big: &str) -> bool {
    match (small.parse::<CellKey>(), big.parse::<CellKey>()) {
        (Ok(small), Ok(big)) => small.is_subset_of(&big),
        _ => false,
    }
}

/// The cell as a title fragment: `q0 = 0.9, ρ = 0.1`, or "default parameters".
pub(crate) fn cell_title(cell: &str) -> String {
    let Ok(key) = cell.parse::<CellKey>() else {
        return cell.to_string();
    };
    if key.pairs().is_empty() {
        return "default parameters".into();
    }
    key.pairs()
        .iter()
        .map(|(k, v)| {
            let symbol = acs3d_engine::params::param(k).map_or(k.as_str(), |p| p.symbol);
            format!("{symbol} = {v}")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A file-name-safe form of `text`: letters, digits, `.`, `-` and `_` only.
fn slug(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '.' | '-' | '_' => out.push(ch),
            '=' => out.push('-'),
            ';' => out.push('_'),
            _ => out.push('-'),
        }
    }
    let out = out.trim_matches(|c| c == '-' || c == '_' || c == '.');
    if out.is_empty() {
        "unnamed".into()
    } else {
        out.to_string()
    }
}

/// The scenario's part of a file name: a built-in name as is, a scenario file by its stem.
fn scenario_slug(name: &str) -> String {
    let looks_like_file = name.contains('/') || name.contains('\\') || name.ends_with(".toml");
    if looks_like_file && let Some(stem) = Path::new(name).file_stem() {
        return slug(&stem.to_string_lossy());
    }
    slug(name)
}

/// One figure group: a scenario, a maximal cell and the variant cells it shows.
pub(crate) struct Group<'a> {
    pub scenario: &'a Scenario,
    pub cell: String,
    /// (variant, the variant's own cell, colour index), in sweep order.
    pub variants: Vec<(String, String, usize)>,
    pub stem: String,
}

/// Builds the figures of a sweep folder into `DIR/figures/` and returns the files written, in the
/// order they were written (see the module documentation for the file names).
///
/// `scenarios` resolves a `scenario` field of the tables (a built-in name or a scenario file) to
/// the built scenario; each name is resolved once.
pub fn plot(dir: &Path, scenarios: &dyn Fn(&str) -> Result<Scenario>) -> Result<Vec<PathBuf>> {
    ensure_font()?;
    let summary = read_summary(dir.join("convergence_summary.csv"))?;
    let runs = read_runs(dir.join("runs.csv"))?;
    let paths = read_paths(dir.join("paths.csv"))?;
    let out = dir.join("figures");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;

    // Variant order (and colour) of the whole sweep: first appearance in runs.csv, then summary.
    let mut variant_order: Vec<String> = Vec::new();
    let all_variants = runs.iter().map(|r| &r.variant).chain(
        summary
            .iter()
            .flat_map(|(_, rows)| rows.iter().map(|r| &r.variant)),
    );
    for v in all_variants {
        if !variant_order.contains(v) {
            variant_order.push(v.clone());
        }
    }
    // Scenario order: convergence_summary.csv, then any left in runs.csv.
    let mut scenario_order: Vec<String> = summary.iter().map(|(s, _)| s.clone()).collect();
    for r in &runs {
        if !scenario_order.contains(&r.scenario) {
            scenario_order.push(r.scenario.clone());
        }
    }

    let mut cache: HashMap<String, Scenario> = HashMap::new();
    let mut used_stems: Vec<String> = Vec::new();
    let mut written = Vec::new();
    let no_rows = Vec::new();
    for name in &scenario_order {
        if !cache.contains_key(name) {
            let built = scenarios(name).with_context(|| format!("resolving scenario '{name}'"))?;
            cache.insert(name.clone(), built);
        }
        let scenario = &cache[name];
        let rows = summary
            .iter()
            .find(|(s, _)| s == name)
            .map_or(&no_rows, |(_, r)| r);
        let scenario_runs: Vec<&RunRow> = runs.iter().filter(|r| &r.scenario == name).collect();

        // (variant, cell) pairs of this scenario in sweep order.
        let mut pairs: Vec<(String, String)> = Vec::new();
        let listed = scenario_runs
            .iter()
            .map(|r| (&r.variant, &r.cell))
            .chain(rows.iter().map(|r| (&r.variant, &r.cell)));
        for (v, c) in listed {
            if !pairs.iter().any(|(pv, pc)| pv == v && pc == c) {
                pairs.push((v.clone(), c.clone()));
            }
        }
        let mut cells: Vec<&String> = Vec::new();
        for (_, c) in &pairs {
            if !cells.contains(&c) {
                cells.push(c);
            }
        }
        let maximal: Vec<&String> = cells
            .iter()
            .copied()
            .filter(|c| {
                !cells
                    .iter()
                    .any(|o| o != c && cell_subset(c, o) && !cell_subset(o, c))
            })
            .collect();

        for cell in maximal {
            let mut variants: Vec<(String, String, usize)> = pairs
                .iter()
                .filter(|(_, c)| cell_subset(c, cell))
                .map(|(v, c)| {
                    let colour = variant_order.iter().position(|o| o == v).unwrap_or(0);
                    (v.clone(), c.clone(), colour)
                })
                .collect();
            variants.sort_by_key(|(_, _, colour)| *colour);
            let mut stem = format!("{}_{}", scenario_slug(name), slug(cell));
            if used_stems.contains(&stem) {
                let mut n = 2;
                while used_stems.contains(&format!("{stem}-{n}")) {
                    n += 1;
                }
                stem = format!("{stem}-{n}");
            }
            used_stems.push(stem.clone());
            let group = Group {
                scenario,
                cell: cell.clone(),
                variants,
                stem,
            };
            let optimum = scenario
                .optimum()
                .map(|p| p.cost)
                .or_else(|| scenario_runs.iter().find_map(|r| r.optimum));
            convergence::write(&out, &group, rows, optimum, &mut written)?;
            paths::write(&out, &group, &scenario_runs, &paths, &mut written)?;
        }
    }
    Ok(written)
}

/// Splits `root` into a header strip (for [`draw_header`]) and the rest.
pub(crate) fn split_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    root.split_vertically(92)
}

/// Draws a title and a subtitle, centred, in a header strip.
pub(crate) fn draw_header<DB: DrawingBackend>(
    head: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<()> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let (w, _) = head.dim_in_pixel();
    let centre = Pos::new(HPos::Center, VPos::Center);
    head.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, 32),
        (FONT, 31).into_font().color(&BLACK).pos(centre),
    ))
    .map_err(draw_err)?;
    head.draw(&Text::new(
        subtitle.to_string(),
        (w as i32 / 2, 70),
        (FONT, 20)
            .into_font()
            .color(&RGBColor(70, 70, 70))
            .pos(centre),
    ))
    .map_err(draw_err)?;
    Ok(())
}

/// [`split_header`] and [`draw_header`] in one.
pub(crate) fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>> {
    let (head, body) = split_header(root);
    draw_header(&head, title, subtitle)?;
    Ok(body)
}

/// "Nice" bounds: `[lo, hi]` widened by `pad` of its span on both sides (a unit span if empty).
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    let span = hi - lo;
    if !(span.is_finite()) || span <= 0.0 {
        let w = if lo.abs() > 0.0 { lo.abs() * 0.05 } else { 0.5 };
        return (lo - w, hi + w);
    }
    (lo - pad * span, hi + pad * span)
}

/// Tick label formatting: as few decimals as ticks a tenth of `span` apart need.
pub(crate) fn tick_format(span: f64) -> impl Fn(&f64) -> String {
    let step = span / 10.0;
    let decimals = if step >= 1.0 {
        0
    } else if step >= 0.1 {
        1
    } else if step >= 0.01 {
        2
    } else {
        3
    };
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        // Avoid "-0".
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_file_safe() {
        assert_eq!(slug("q0=0.9;rho=0.1"), "q0-0.9_rho-0.1");
        assert_eq!(slug("default"), "default");
        assert_eq!(scenario_slug("scenarios/my seabed.toml"), "my-seabed");
        assert_eq!(scenario_slug("paper-spheres"), "paper-spheres");
    }

    #[test]
    fn cells_nest() {
        assert!(cell_subset("q0=0.9", "q0=0.9;critical_t=100"));
        assert!(!cell_subset("q0=0.8", "q0=0.9;critical_t=100"));
        assert!(cell_subset("default", "q0=0.9"));
        assert_eq!(cell_title("q0=0.9;rho=0.1"), "q₀ = 0.9, ρ = 0.1");
    }
}
