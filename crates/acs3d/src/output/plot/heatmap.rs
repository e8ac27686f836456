//! A sweep's heat maps: one value per grid point over two grid axes, one panel per combination
//! of the remaining axes, with a colour scale (A12 of a variant against the baseline, median gap).

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::grid::{Layout, Point};
use super::{FONT, Figure, draw_err, symbol};

const PANEL_W: u32 = 560;
const PANEL_H: u32 = 430;
const SCALE_W: u32 = 230;
const MISSING: RGBColor = RGBColor(225, 225, 225);

/// How values map to colours.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Scale {
    /// A12: vermillion (0, the variant worse) through white (0.5) to blue (1, the variant better).
    Diverging,
    /// White (0) to dark blue (`max`).
    Sequential { max: f64 },
}

const BETTER: RGBColor = RGBColor(0x00, 0x72, 0xB2);
const WORSE: RGBColor = RGBColor(0xD5, 0x5E, 0x00);

fn mix(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let m = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

impl Scale {
    pub fn colour(self, v: f64) -> RGBColor {
        match self {
            Scale::Diverging if v >= 0.5 => mix(WHITE, BETTER, (v - 0.5) * 2.0),
            Scale::Diverging => mix(WHITE, WORSE, (0.5 - v) * 2.0),
            Scale::Sequential { max } => mix(
                WHITE,
                RGBColor(0x08, 0x30, 0x6B),
                if max > 0.0 { v / max } else { 0.0 },
            ),
        }
    }

    fn range(self) -> (f64, f64) {
        match self {
            Scale::Diverging => (0.0, 1.0),
            Scale::Sequential { max } => (0.0, if max > 0.0 { max } else { 1.0 }),
        }
    }
}

/// One panel: a facet's label and, per (row, column), the value and its annotation.
pub(crate) struct Panel {
    pub label: String,
    pub cells: Vec<Vec<Option<(f64, String)>>>,
}

/// A heat map figure over a [`Layout`].
pub(crate) struct Heatmap<'l> {
    pub title: String,
    pub subtitle: String,
    pub layout: &'l Layout,
    pub panels: Vec<Panel>,
    pub scale: Scale,
    pub scale_label: String,
}

impl<'l> Heatmap<'l> {
    /// Fills one panel per facet point with `value(point)` and its annotation.
    pub fn panels(layout: &Layout, value: impl Fn(&Point) -> Option<(f64, String)>) -> Vec<Panel> {
        layout
            .facet_points()
            .into_iter()
            .map(|facet| Panel {
                label: facet_label(&facet),
                cells: (0..layout.rows())
                    .map(|yi| {
                        (0..layout.x.values.len())
                            .map(|xi| value(&layout.point(&facet, xi, yi)))
                            .collect()
                    })
                    .collect(),
            })
            .collect()
    }

    fn grid(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        let cols = (n as f64).sqrt().ceil() as u32;
        (cols, n.div_ceil(cols))
    }
}

fn facet_label(facet: &Point) -> String {
    facet
        .iter()
        .map(|(k, v)| format!("{} = {v}", symbol(k)))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Figure for Heatmap<'_> {
    fn size(&self) -> (u32, u32) {
        let (cols, rows) = self.grid();
        let panels = cols * PANEL_W + SCALE_W;
        (
            panels.max(super::layout::header_width(&self.title, &self.subtitle)),
            92 + rows * PANEL_H + 10,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = super::header(root, &self.title, &self.subtitle)?;
        let (w, _) = body.dim_in_pixel();
        let (maps, scale_area) = body.split_horizontally(w - SCALE_W);
        let (cols, rows) = self.grid();
        let areas = maps.split_evenly((rows as usize, cols as usize));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            self.draw_panel(panel, area)?;
        }
        self.draw_scale(&scale_area)
    }
}

/// A cell's value as an axis tick: a departure (`2015-11-16T06:00:00Z`, 20 characters that
/// overlapped their neighbours) as `11-16 06:00` (UTC, said in the axis title), every other
/// value as written.
fn tick(key: &str, value: &str) -> String {
    let short = (key == crate::input::registry::DEPARTURE_AXIS && value.len() >= 16)
        .then(|| value.get(5..16))
        .flatten();
    short.map_or_else(|| value.to_string(), |s| s.replacen('T', " ", 1))
}

/// The axis title of a key: its symbol (a departure's ticks are in UTC).
fn axis_title(key: &str) -> String {
    if key == crate::input::registry::DEPARTURE_AXIS {
        format!("{key} (UTC)")
    } else {
        symbol(key).to_string()
    }
}

impl Heatmap<'_> {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &Panel,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<()> {
        let l = self.layout;
        let (nx, ny) = (l.x.values.len(), l.rows());
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(12)
            .x_label_area_size(62)
            .y_label_area_size(if l.y.is_some() { 78 } else { 20 });
        if !panel.label.is_empty() {
            builder.caption(&panel.label, (FONT, 21));
        }
        let mut chart = builder
            .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
            .map_err(draw_err)?;
        let x_values: Vec<String> = l.x.values.iter().map(|v| tick(&l.x.key, v)).collect();
        let y_values: Vec<String> = l.y.as_ref().map_or_else(Vec::new, |y| {
            y.values.iter().map(|v| tick(&y.key, v)).collect()
        });
        // Ticks at the centres of the cells: the label of the cell a tick falls in, only there.
        let centre_label = |values: &[String], v: f64| {
            let i = v.floor();
            if (v - i - 0.5).abs() < 1e-9 && i >= 0.0 {
                values.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let x_fmt = |v: &f64| centre_label(&x_values, *v);
        let y_fmt = |v: &f64| centre_label(&y_values, *v);
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .x_labels(nx * 2 + 1)
            .y_labels(ny * 2 + 1)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_desc(axis_title(&l.x.key))
            .label_style((FONT, 19))
            .axis_desc_style((FONT, 21));
        if let Some(y) = &l.y {
            mesh.y_desc(axis_title(&y.key));
        }
        mesh.draw().map_err(draw_err)?;
        let centre = Pos::new(HPos::Center, VPos::Center);
        for (yi, row) in panel.cells.iter().enumerate() {
            for (xi, cell) in row.iter().enumerate() {
                let (x0, y0) = (xi as f64, yi as f64);
                let fill = cell
                    .as_ref()
                    .map_or(MISSING, |(v, _)| self.scale.colour(*v));
                chart
                    .draw_series([Rectangle::new(
                        [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                        fill.filled(),
                    )])
                    .map_err(draw_err)?;
                chart
                    .draw_series([Rectangle::new(
                        [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                        WHITE.stroke_width(2),
                    )])
                    .map_err(draw_err)?;
                let text = cell
                    .as_ref()
                    .map_or("no data".to_string(), |(_, t)| t.clone());
                let dark = cell.as_ref().is_some_and(|(v, _)| {
                    let c = self.scale.colour(*v);
                    (c.0 as u32 + c.1 as u32 + c.2 as u32) < 360
                });
                let colour = if dark { WHITE } else { BLACK };
                for (n, line) in text.lines().enumerate() {
                    let dy = (n as f64 - (text.lines().count() as f64 - 1.0) / 2.0) * 24.0;
                    chart
                        .plotting_area()
                        .draw(
                            &(EmptyElement::at((x0 + 0.5, y0 + 0.5))
                                + Text::new(
                                    line.to_string(),
                                    (0, dy as i32),
                                    (FONT, 19).into_font().color(&colour).pos(centre),
                                )),
                        )
                        .map_err(draw_err)?;
                }
            }
        }
        Ok(())
    }

    fn draw_scale<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let (_, h) = area.dim_in_pixel();
        let height = (h as i32 - 40).clamp(120, 380) as u32;
        let sub = area.margin(30, h.saturating_sub(30 + height), 20, 40);
        let (lo, hi) = self.scale.range();
        let mut chart = ChartBuilder::on(&sub)
            .margin(8)
            .y_label_area_size(70)
            .caption(&self.scale_label, (FONT, 18))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_err)?;
        let fmt = super::tick_format(hi - lo);
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .disable_x_axis()
            .y_labels(6)
            .y_label_formatter(&fmt)
            .label_style((FONT, 17))
            .draw()
            .map_err(draw_err)?;
        let steps = 60;
        chart
            .draw_series((0..steps).map(|k| {
                let a = lo + (hi - lo) * k as f64 / steps as f64;
                let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
                Rectangle::new(
                    [(0.0, a), (1.0, b)],
                    self.scale.colour((a + b) / 2.0).filled(),
                )
            }))
            .map_err(draw_err)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_one_axis_map_is_as_wide_as_its_title_and_subtitle() {
        // results/suite: one axis (dead_ends) of two values, once 790 px wide and cropped.
        crate::output::plot::ensure_font().unwrap();
        let layout = Layout::from_cells(["dead_ends=die", "dead_ends=prune"]).unwrap();
        let title = "book-case — A12 of improved-node against basic, final cost".to_string();
        let subtitle = "A12 > 0.5: improved-node reaches lower costs more often · \
                        Holm-corrected verdict under each value · across: dead ends"
            .to_string();
        let figure = Heatmap {
            panels: Heatmap::panels(&layout, |_| Some((0.5, "0.50".into()))),
            title: title.clone(),
            subtitle: subtitle.clone(),
            layout: &layout,
            scale: Scale::Diverging,
            scale_label: "A12".into(),
        };
        let (w, _) = figure.size();
        for (text, size) in [(&title, 31.0), (&subtitle, 20.0)] {
            let (tw, _) = (FONT, size).into_font().box_size(text).unwrap();
            assert!(w >= tw + 40, "{w} px for a {tw} px text: '{text}'");
            assert_eq!(super::super::layout::fitting_size(text, size, w), size);
        }
    }

    #[test]
    fn a12_colours_are_white_at_one_half_and_saturate_at_the_ends() {
        assert_eq!(Scale::Diverging.colour(0.5), WHITE);
        assert_eq!(Scale::Diverging.colour(1.0), BETTER);
        assert_eq!(Scale::Diverging.colour(0.0), WORSE);
        let s = Scale::Sequential { max: 4.0 };
        assert_eq!(s.colour(0.0), WHITE);
        assert_eq!(s.colour(9.0), s.colour(4.0), "clamped above max");
    }
}
