//! Fig. 6: median best-so-far cost per iteration with its IQR band, per variant, and the optimum.

use std::path::{Path, PathBuf};

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{Entry, Swatch, draw_legend};
use super::{FONT, Figure, Group, SummaryRow, draw_err, padded, tick_format, variant_colour};

/// One variant's curve: (iteration, median, q1, q3), the quartiles possibly missing.
struct Curve {
    label: String,
    detail: String,
    colour: RGBColor,
    points: Vec<(f64, f64, Option<f64>, Option<f64>)>,
}

struct Convergence {
    title: String,
    subtitle: String,
    unit: String,
    curves: Vec<Curve>,
    optimum: Option<f64>,
}

/// Writes `convergence_<stem>.{svg,png}` for one scenario × cell.
pub(super) fn write(
    out: &Path,
    group: &Group<'_>,
    rows: &[SummaryRow],
    optimum: Option<f64>,
    written: &mut Vec<PathBuf>,
) -> Result<()> {
    let mut curves = Vec::new();
    for (variant, cell, colour) in &group.variants {
        let mut points = Vec::new();
        let mut seeds = 0;
        for r in rows
            .iter()
            .filter(|r| &r.variant == variant && &r.cell == cell)
        {
            seeds = seeds.max(r.n);
            if let Some(m) = r.median {
                points.push((r.iteration, m, r.q1, r.q3));
            }
        }
        if points.is_empty() {
            continue;
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let final_median = points.last().map_or(f64::NAN, |p| p.1);
        curves.push(Curve {
            label: variant.clone(),
            detail: match optimum.filter(|o| *o > 0.0) {
                Some(o) => format!(
                    "final median {} (+{:.1} %) · n = {seeds}",
                    short(final_median, group.scenario.unit()),
                    (final_median / o - 1.0) * 100.0
                ),
                None => format!(
                    "final median {} · n = {seeds}",
                    short(final_median, group.scenario.unit())
                ),
            },
            colour: variant_colour(*colour),
            points,
        });
    }
    if curves.is_empty() {
        return Ok(());
    }
    let figure = Convergence {
        title: format!("{} — convergence", group.scenario.name()),
        subtitle: format!(
            "{} · median best-so-far over the seeds, band = inter-quartile range (q1–q3)",
            group.title()
        ),
        unit: group.scenario.unit().to_string(),
        curves,
        optimum,
    };
    super::write_figure(
        out,
        &format!("convergence_{}", group.stem),
        &figure,
        written,
    )
}

/// A cost with 4 significant digits and its unit.
pub(super) fn short(value: f64, unit: &str) -> String {
    if !value.is_finite() {
        return "–".into();
    }
    let magnitude = value.abs().max(1e-12).log10().floor() as i32;
    let decimals = (3 - magnitude).clamp(0, 6) as usize;
    format!("{value:.decimals$} {unit}")
}

impl Figure for Convergence {
    fn size(&self) -> (u32, u32) {
        (1640, 820)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = super::header(root, &self.title, &self.subtitle)?;
        let (plot_area, legend_area) = area.split_horizontally(1160);

        let x_lo = self
            .curves
            .iter()
            .filter_map(|c| c.points.first().map(|p| p.0))
            .fold(f64::INFINITY, f64::min);
        let x_hi = self
            .curves
            .iter()
            .filter_map(|c| c.points.last().map(|p| p.0))
            .fold(f64::NEG_INFINITY, f64::max);
        let x_hi = if x_hi > x_lo { x_hi } else { x_lo + 1.0 };
        let mut y_lo = f64::INFINITY;
        let mut y_hi = f64::NEG_INFINITY;
        for c in &self.curves {
            for &(_, m, q1, q3) in &c.points {
                y_lo = y_lo.min(q1.unwrap_or(m)).min(m);
                y_hi = y_hi.max(q3.unwrap_or(m)).max(m);
            }
        }
        if let Some(o) = self.optimum {
            y_lo = y_lo.min(o);
            y_hi = y_hi.max(o);
        }
        let (y_lo, y_hi) = padded(y_lo, y_hi, 0.05);

        let mut builder = ChartBuilder::on(&plot_area);
        builder
            .margin_top(15)
            .margin_left(10)
            .margin_right(10)
            .margin_bottom(10)
            .x_label_area_size(70)
            .y_label_area_size(95);
        let gap = self.optimum.filter(|o| *o > 0.0);
        if gap.is_some() {
            builder.right_y_label_area_size(85);
        }
        let (g_lo, g_hi) = match gap {
            Some(o) => ((y_lo / o - 1.0) * 100.0, (y_hi / o - 1.0) * 100.0),
            None => (0.0, 1.0),
        };
        let mut chart = builder
            .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
            .map_err(draw_err)?
            .set_secondary_coord(x_lo..x_hi, g_lo..g_hi);
        let y_fmt = tick_format(y_hi - y_lo);
        let g_fmt = tick_format(g_hi - g_lo);
        let x_fmt = |v: &f64| format!("{v:.0}");
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc(format!("best-so-far cost ({})", self.unit))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_labels(10)
            .y_labels(10)
            .label_style((FONT, 20))
            .axis_desc_style((FONT, 23))
            .bold_line_style(RGBColor(0, 0, 0).mix(0.12))
            .light_line_style(RGBColor(0, 0, 0).mix(0.04))
            .axis_style(RGBColor(60, 60, 60))
            .draw()
            .map_err(draw_err)?;
        if gap.is_some() {
            chart
                .configure_secondary_axes()
                .y_desc("gap to the optimum (%)")
                .y_label_formatter(&g_fmt)
                .label_style((FONT, 20))
                .axis_desc_style((FONT, 23))
                .axis_style(RGBColor(60, 60, 60))
                .draw()
                .map_err(draw_err)?;
        }

        // Bands first, so that every median line lies above every band.
        for c in &self.curves {
            for run in contiguous_quartiles(&c.points) {
                let mut polygon: Vec<(f64, f64)> = run.iter().map(|p| (p.0, p.2)).collect();
                polygon.extend(run.iter().rev().map(|p| (p.0, p.1)));
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        polygon,
                        c.colour.mix(0.2).filled(),
                    )))
                    .map_err(draw_err)?;
            }
        }
        if let Some(o) = self.optimum {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x_lo, o), (x_hi, o)],
                    12,
                    7,
                    BLACK.stroke_width(2),
                ))
                .map_err(draw_err)?;
        }
        for c in &self.curves {
            chart
                .draw_series(LineSeries::new(
                    c.points.iter().map(|p| (p.0, p.1)),
                    c.colour.stroke_width(3),
                ))
                .map_err(draw_err)?;
        }

        let mut entries: Vec<Entry> = self
            .curves
            .iter()
            .map(|c| Entry {
                label: c.label.clone(),
                detail: Some(c.detail.clone()),
                swatch: Swatch::LineBand(c.colour),
            })
            .collect();
        if let Some(o) = self.optimum {
            entries.push(Entry {
                label: "exact optimum".into(),
                detail: Some(format!("(dynamic programme) {}", short(o, &self.unit))),
                swatch: Swatch::Dashed(BLACK),
            });
        }
        draw_legend(&legend_area, &entries, 25)
    }
}

/// Maximal runs of consecutive points whose quartiles are both present, as (x, q1, q3).
fn contiguous_quartiles(
    points: &[(f64, f64, Option<f64>, Option<f64>)],
) -> Vec<Vec<(f64, f64, f64)>> {
    let mut runs = Vec::new();
    let mut current = Vec::new();
    for &(x, _, q1, q3) in points {
        match (q1, q3) {
            (Some(a), Some(b)) => current.push((x, a, b)),
            _ => {
                if current.len() > 1 {
                    runs.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        runs.push(current);
    }
    runs
}
