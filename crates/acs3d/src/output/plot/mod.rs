//! `acs3d plot`: a sweep folder's figures, each written as SVG and PNG into `DIR/figures/`, and an
//! index page `DIR/figures/index.md` linking every one.
//!
//! Just over 500 lines because it dispatches every figure kind and writes the index; the figures
//! themselves are in `plot/`.
//!
//! * `sweep_<scenario>_a12_<variant>`, `sweep_<scenario>_gap_<variant>` (a grid sweep, from the
//!   committed `runs.csv` and `comparison.csv`; [`sweep`]): heat maps over the grid axes of A12 of
//!   each variant against the baseline (final cost) and of each variant's median gap.
//! * `convergence_<scenario>_<cell>`: per scenario × cell, the median best-so-far cost per
//!   iteration of each variant with its inter-quartile band (q1–q3), and the exact optimum as a
//!   dashed line; a right-hand axis reads the gap to the optimum in per cent.
//! * `paths_<scenario>_<cell>_{3d,top,side}`: per scenario × cell, the path of each variant's
//!   **median run** (the run with the median final cost among the variant's seeds; with an even
//!   count the lower of the two middle runs; ties broken by run id), and the exact optimum path,
//!   over the seabed or among the spheres: in 3-D, from above and from the side.
//!
//! The per-cell figures need `convergence_summary.csv` and `paths.csv` (schema in
//! `docs/tables.md`; columns are found by header name, [`read`]); they are drawn when asked for
//! (`--per-cell`) or when no scenario has more than [`PER_CELL_DEFAULT_MAX`] cells.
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
//! tables and the scenarios, with no timestamps.

mod cells;
mod convergence;
pub mod departures;
mod grid;
mod heatmap;
mod index;
mod layout;
pub(crate) mod legend;
mod palette;
mod paths;
mod read;
mod sweep;

pub(crate) use cells::{cell_pairs, cell_subset, cell_title, scenario_slug, slug, symbol};
pub(crate) use layout::{
    draw_header, header, house_mesh, line_chart, padded, split_header, tick_format,
};
pub use palette::PALETTE;
pub(crate) use palette::{VariantStyle, variant_styles};
pub(crate) use read::{Paths, RunRow, SummaryRow};
use read::{read_paths, read_runs, read_summary};

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use acs3d_engine::Scenario;
use anyhow::{Context, Result, anyhow, bail};

use crate::support::progress::plural;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// The bundled font: DejaVu Sans from Debian's `fonts-dejavu-core` (licence in `assets/`).
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Family name every figure asks for.
pub(crate) const FONT: &str = "sans-serif";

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
    crate::support::fsutil::write_atomic_unsynced(&svg_path, svg.as_bytes())?;
    written.push(svg_path);

    // Drawn under a temporary name and renamed: a plot killed while drawing once left a
    // zero-byte PNG under the figure's own name.
    let png_path = out.join(format!("{stem}.png"));
    crate::support::fsutil::write_through_temp(&png_path, |temp| {
        let root = BitMapBackend::new(temp, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        figure
            .draw(&root)
            .with_context(|| format!("drawing {}", png_path.display()))?;
        root.present()
            .map_err(draw_err)
            .with_context(|| format!("writing {}", png_path.display()))
    })?;
    written.push(png_path);
    Ok(())
}

impl Group<'_> {
    /// The cell as a subtitle: each key that some variant of the figure does not use says which
    /// variants it applies to (`t = 100 (improved only)`), so that no value reads as if it held
    /// for a constant-β curve.
    pub fn title(&self) -> String {
        let pairs = cell_pairs(&self.cell);
        if pairs.is_empty() {
            return cell_title(&self.cell);
        }
        pairs
            .iter()
            .map(|p| {
                let text = cell_title(p);
                let users: Vec<&str> = self
                    .variants
                    .iter()
                    .filter(|(_, own, _)| cell_pairs(own).contains(p))
                    .map(|(v, _, _)| v.as_str())
                    .collect();
                if users.len() == self.variants.len() {
                    text
                } else {
                    format!("{text} ({} only)", users.join(", "))
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// One figure group: a scenario, a maximal cell and the variant cells it shows.
pub(crate) struct Group<'a> {
    pub scenario: &'a Scenario,
    /// The scenario under the length objective, when its own objective is another (time).
    pub twin: Option<&'a Scenario>,
    pub cell: String,
    /// (variant, the variant's own cell, index in the sweep's variant order), in sweep order.
    pub variants: Vec<(String, String, usize)>,
    /// The style of each variant of the sweep, by that index ([`variant_styles`]).
    pub styles: &'a [VariantStyle],
    pub stem: String,
}

impl Group<'_> {
    /// The colour of the variant at `index` of the sweep's order.
    pub fn colour(&self, index: usize) -> RGBColor {
        self.styles
            .get(index)
            .map_or(PALETTE[index % PALETTE.len()], |s| s.colour)
    }
}

/// Per-cell figures are drawn by default only when no scenario has more maximal cells than this.
pub const PER_CELL_DEFAULT_MAX: usize = 4;

/// What `acs3d plot` draws.
#[derive(Debug, Clone, Copy, Default)]
pub struct PlotOptions {
    /// Draw the convergence and path figures of every cell, however many cells there are.
    pub per_cell: bool,
}

/// What [`plot`] wrote.
#[derive(Debug, Clone)]
pub struct PlotReport {
    /// Every file written (SVG and PNG of each figure, then the index), in order.
    pub files: Vec<PathBuf>,
    /// Number of figures (each written as SVG and PNG).
    pub figures: usize,
    /// The index page linking every figure.
    pub index: PathBuf,
    /// Why per-cell figures were not drawn, if they were not.
    pub per_cell_skipped: Option<String>,
}

impl PlotReport {
    /// The one line `acs3d plot` prints.
    pub fn summary(&self) -> String {
        let mut line = format!(
            "plot: {} ({}) -> {}",
            crate::support::progress::plural(self.figures, "figure"),
            crate::support::progress::plural(self.files.len(), "file"),
            self.index.display()
        );
        if let Some(why) = &self.per_cell_skipped {
            line.push_str(&format!("; {why}"));
        }
        line
    }
}

/// Cells of one scenario: the (variant, cell) pairs in sweep order and the maximal cells.
struct ScenarioCells {
    pairs: Vec<(String, String)>,
    maximal: Vec<String>,
}

fn scenario_cells<'r>(listed: impl Iterator<Item = (&'r String, &'r String)>) -> ScenarioCells {
    let mut pairs: Vec<(String, String)> = Vec::new();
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
    let maximal = cells
        .iter()
        .filter(|c| {
            !cells
                .iter()
                .any(|o| o != *c && cell_subset(c, o) && !cell_subset(o, c))
        })
        .map(|c| (*c).clone())
        .collect();
    ScenarioCells { pairs, maximal }
}

/// A resolved scenario and its length twin (`None` unless it minimises another objective).
pub type Resolved = (Scenario, Option<Scenario>);

/// Builds the figures of a sweep folder into `DIR/figures/` (see the module documentation for
/// the file names) and an index page `DIR/figures/index.md` linking every one.
///
/// `scenarios` resolves a `scenario` field of the tables (a built-in name or a scenario file) to
/// the built scenario and, for a scenario with another objective than length (time through
/// currents), its length twin ([`acs3d_engine::ScenarioSpec::length_twin`]), whose optimum the
/// path figures draw beside the scenario's own; each name is resolved once, and only when
/// per-cell figures are drawn.
pub fn plot(
    dir: &Path,
    scenarios: &dyn Fn(&str) -> Result<Resolved>,
    options: &PlotOptions,
) -> Result<PlotReport> {
    plot_cells(dir, &|name: &str, _cell: &str| scenarios(name), options)
}

/// As [`plot`], with the scenario resolved for each cell (`scenarios(name, cell)`): a sweep with
/// a departure axis has one scenario per departure (`departure=…` in the cell key), each with
/// its own exact optimum and currents. Resolved once per scenario and departure.
pub fn plot_cells(
    dir: &Path,
    scenarios: &dyn Fn(&str, &str) -> Result<Resolved>,
    options: &PlotOptions,
) -> Result<PlotReport> {
    ensure_font()?;
    let summary_path = dir.join("convergence_summary.csv");
    let paths_path = dir.join("paths.csv");
    let mut required = vec![dir.join("runs.csv")];
    if options.per_cell {
        required.extend([summary_path.clone(), paths_path.clone()]);
    }
    if let Some(missing) = required.iter().find(|p| !p.is_file()) {
        return Err(crate::support::error::input(format!(
            "{} not found: a sweep folder must hold it (see docs/tables.md)",
            missing.display()
        )));
    }
    let runs = read_runs(dir.join("runs.csv"))?;
    let comparison_path = dir.join("comparison.csv");
    let comparison = if comparison_path.is_file() {
        read::read_comparison(comparison_path)?
    } else {
        Vec::new()
    };

    // Scenario order: runs.csv (convergence_summary.csv lists the same scenarios).
    let mut scenario_order: Vec<String> = Vec::new();
    for r in &runs {
        if !scenario_order.contains(&r.scenario) {
            scenario_order.push(r.scenario.clone());
        }
    }
    let most_cells = scenario_order
        .iter()
        .map(|name| {
            scenario_cells(
                runs.iter()
                    .filter(|r| &r.scenario == name)
                    .map(|r| (&r.variant, &r.cell)),
            )
            .maximal
            .len()
        })
        .max()
        .unwrap_or(0);

    // Per-cell figures need the convergence summary and the paths, which a committed sweep may
    // lack; asked for explicitly, their absence is an error (above), by default a note.
    let mut per_cell_skipped = None;
    let per_cell = if options.per_cell {
        true
    } else if most_cells > PER_CELL_DEFAULT_MAX {
        per_cell_skipped = Some(format!(
            "per-cell figures of {} not drawn (--per-cell draws them)",
            plural(most_cells, "cell")
        ));
        false
    } else if let Some(missing) = [&summary_path, &paths_path]
        .into_iter()
        .find(|p| !p.is_file())
    {
        per_cell_skipped = Some(format!(
            "per-cell figures not drawn: no {}",
            missing
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        ));
        false
    } else {
        true
    };
    let (summary, paths) = if per_cell {
        (read_summary(summary_path)?, read_paths(paths_path)?)
    } else {
        (Vec::new(), Paths::new())
    };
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
    for (s, _) in &summary {
        if !scenario_order.contains(s) {
            scenario_order.push(s.clone());
        }
    }

    let styles = variant_styles(&variant_order);
    let mut cache: HashMap<(String, Option<String>), Resolved> = HashMap::new();
    let mut used_stems: Vec<String> = Vec::new();
    let mut written = Vec::new();
    let mut sections = Vec::new();
    let no_rows = Vec::new();
    for name in &scenario_order {
        let rows = summary
            .iter()
            .find(|(s, _)| s == name)
            .map_or(&no_rows, |(_, r)| r);
        let scenario_runs: Vec<&RunRow> = runs.iter().filter(|r| &r.scenario == name).collect();
        let cells = scenario_cells(
            scenario_runs
                .iter()
                .map(|r| (&r.variant, &r.cell))
                .chain(rows.iter().map(|r| (&r.variant, &r.cell))),
        );
        let mut section = index::Section {
            scenario: name.clone(),
            heatmaps: sweep::write_heatmaps(
                &out,
                name,
                &scenario_slug(name),
                &cells.maximal,
                &variant_order,
                &scenario_runs,
                &comparison,
                &mut written,
            )?,
            cells: Vec::new(),
        };
        if !per_cell {
            sections.push(section);
            continue;
        }
        for cell in &cells.maximal {
            let at = (
                name.clone(),
                crate::input::sweep_source::cell_departure(cell),
            );
            if !cache.contains_key(&at) {
                let built = scenarios(name, cell)
                    .with_context(|| format!("resolving scenario '{name}'"))?;
                cache.insert(at.clone(), built);
            }
            let (scenario, twin) = &cache[&at];
            let mut variants: Vec<(String, String, usize)> = cells
                .pairs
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
                twin: twin.as_ref(),
                cell: cell.clone(),
                variants,
                styles: &styles,
                stem,
            };
            let optimum = scenario
                .optimum()
                .map(|p| p.cost)
                .or_else(|| scenario_runs.iter().find_map(|r| r.optimum));
            let first = written.len();
            convergence::write(&out, &group, rows, optimum, &mut written)?;
            paths::write(&out, &group, &scenario_runs, &paths, &mut written)?;
            section
                .cells
                .push((cell_title(cell), index::svgs(&written[first..])));
        }
        sections.push(section);
    }
    let figures = written.len() / 2;
    if figures == 0 {
        // An index of no figures is no output: it was once left, untracked, in committed folders
        // (the folder goes too if this left it empty).
        let _ = std::fs::remove_dir(&out);
        let why = per_cell_skipped
            .as_deref()
            .unwrap_or("no figure applies to its tables");
        return Err(crate::support::error::input(format!(
            "{}: nothing to draw ({why}); no figures written",
            dir.display()
        )));
    }
    let index = out.join("index.md");
    let page = index::render(dir, &sections, figures, per_cell_skipped.as_deref());
    crate::support::fsutil::write_atomic_unsynced(&index, page.as_bytes())?;
    written.push(index.clone());
    Ok(PlotReport {
        files: written,
        figures,
        index,
        per_cell_skipped,
    })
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

    #[test]
    fn a_key_some_variants_lack_names_the_variants_it_applies_to() {
        let scenario = acs3d_engine::builtin("paper-spheres")
            .unwrap()
            .build()
            .unwrap();
        let group = Group {
            scenario: &scenario,
            twin: None,
            cell: "q0=0.9;critical_t=50".into(),
            variants: vec![
                ("basic".into(), "q0=0.9".into(), 0),
                ("improved".into(), "q0=0.9;critical_t=50".into(), 1),
            ],
            styles: &[],
            stem: String::new(),
        };
        assert_eq!(group.title(), "q₀ = 0.9, t = 50 (improved only)");
        let default = Group {
            cell: "default".into(),
            ..group
        };
        assert_eq!(default.title(), "default parameters");
    }
}
