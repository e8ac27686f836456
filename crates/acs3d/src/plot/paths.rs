//! Figs. 7–8: each variant's median-cost path and the exact optimum, in 3-D, from above and from the side.

use std::path::{Path, PathBuf};

use acs3d_engine::model::Obstacles;
use acs3d_engine::terrain::Terrain;
use acs3d_engine::{Scenario, TableOrientation};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::convergence::short;
use super::legend::{Entry, Swatch, draw_legend};
use super::{FONT, Figure, Group, Paths, RunRow, draw_err, padded, tick_format, variant_colour};

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];
/// Width of the chart part of every path figure; the rest is the legend panel.
const CHART_W: u32 = 1160;
const LEGEND_W: u32 = 470;
const TERRAIN_LOW: RGBColor = RGBColor(247, 247, 245);
const TERRAIN_HIGH: RGBColor = RGBColor(128, 126, 120);
const OBSTACLE: RGBColor = RGBColor(120, 120, 120);

/// A polyline to draw: a variant's chosen path or the optimum.
struct Line {
    label: String,
    detail: String,
    colour: RGBColor,
    width: u32,
    points: Vec<[f64; 3]>,
}

/// The seabed in (travel, lateral) kilometres.
struct Seabed<'a> {
    terrain: &'a Terrain,
    orientation: TableOrientation,
    cell_km: f64,
}

impl Seabed<'_> {
    /// Table cells along (travel, lateral).
    fn extent(&self) -> (usize, usize) {
        match self.orientation {
            TableOrientation::RowIsTravel => (self.terrain.rows(), self.terrain.cols()),
            TableOrientation::RowIsLateral => (self.terrain.cols(), self.terrain.rows()),
        }
    }

    /// Seabed height in km at (travel, lateral) km: table cell n (0-based) lies at (n + 1)·cell_km.
    fn height_km(&self, travel: f64, lateral: f64) -> f64 {
        let a = travel / self.cell_km - 1.0;
        let b = lateral / self.cell_km - 1.0;
        let (r, c) = match self.orientation {
            TableOrientation::RowIsTravel => (a, b),
            TableOrientation::RowIsLateral => (b, a),
        };
        self.terrain.bilinear(r, c) / 1000.0
    }

    /// Height in km of table node (travel index, lateral index).
    fn node_km(&self, ti: usize, li: usize) -> f64 {
        let h = match self.orientation {
            TableOrientation::RowIsTravel => self.terrain.height(ti, li),
            TableOrientation::RowIsLateral => self.terrain.height(li, ti),
        };
        h / 1000.0
    }

    fn max_km(&self) -> f64 {
        self.terrain.max_height() / 1000.0
    }
}

/// Everything the three views share.
struct Scene<'a> {
    scenario: &'a Scenario,
    title: String,
    cell: String,
    lines: Vec<Line>,
    optimum: Option<Line>,
    /// Unit of the coordinates (km on a seabed).
    coord_unit: String,
    /// Physical axis index of (travel, lateral, vertical).
    axes: [usize; 3],
    /// Bounds of (travel, lateral, vertical) in physical units.
    bounds: [(f64, f64); 3],
    /// Lateral extent of the node grid (the side view's seabed silhouette spans it).
    grid_lateral: (f64, f64),
    seabed: Option<Seabed<'a>>,
}

#[derive(Clone, Copy, PartialEq)]
enum View {
    ThreeD,
    Top,
    Side,
}

struct PathFigure<'s, 'a> {
    scene: &'s Scene<'a>,
    view: View,
}

/// Writes `paths_<stem>_{3d,top,side}.{svg,png}` for one scenario × cell.
pub(super) fn write(
    out: &Path,
    group: &Group<'_>,
    runs: &[&RunRow],
    paths: &Paths,
    written: &mut Vec<PathBuf>,
) -> Result<()> {
    let scenario = group.scenario;
    let unit = scenario.unit();
    let n = group.variants.len();
    let mut lines = Vec::new();
    for (index, (variant, cell, colour)) in group.variants.iter().enumerate() {
        let mut candidates: Vec<(&RunRow, f64)> = runs
            .iter()
            .filter(|r| &r.variant == variant && &r.cell == cell && paths.contains_key(&r.run_id))
            .filter_map(|r| r.best.map(|b| (*r, b)))
            .collect();
        if candidates.is_empty() {
            continue;
        }
        candidates.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.run_id.cmp(&b.0.run_id)));
        let (run, cost) = candidates[(candidates.len() - 1) / 2];
        let Some(points) = paths.get(&run.run_id) else {
            continue;
        };
        lines.push(Line {
            label: variant.clone(),
            detail: format!(
                "cost {} · seed {} (median of {})",
                short(cost, unit),
                run.seed_index,
                candidates.len()
            ),
            colour: variant_colour(*colour),
            width: (3 + 2 * (n - 1 - index) as u32).min(11),
            points: points.clone(),
        });
    }
    let optimum = scenario.optimum().map(|p| Line {
        label: "exact optimum".into(),
        detail: format!("(dynamic programme) cost {}", short(p.cost, unit)),
        colour: BLACK,
        width: 2,
        points: p
            .slots
            .iter()
            .enumerate()
            .map(|(plane, &slot)| scenario.position(plane, slot as usize))
            .collect(),
    });
    if lines.is_empty() && optimum.is_none() {
        return Ok(());
    }
    let map = scenario.axes();
    let axes = [map.travel, map.lateral, map.vertical];
    let seabed = match scenario.obstacles() {
        Obstacles::Seabed {
            terrain,
            orientation,
            cell_km,
            ..
        } => Some(Seabed {
            terrain,
            orientation: *orientation,
            cell_km: *cell_km,
        }),
        Obstacles::Spheres { .. } | Obstacles::Sea => None,
    };
    let coord_unit = if seabed.is_some() { "km" } else { unit }.to_string();

    // Bounds: the node grid, the terrain table, the obstacles and every drawn point.
    let lo = scenario.position(0, 0);
    let hi = scenario.position(scenario.planes() - 1, scenario.slots() - 1);
    let mut bounds = [(0.0, 0.0); 3];
    for (m, &a) in axes.iter().enumerate() {
        bounds[m] = (lo[a].min(hi[a]), lo[a].max(hi[a]));
    }
    let grid_lateral = bounds[1];
    if let Some(s) = &seabed {
        let (nt, nl) = s.extent();
        bounds[0] = (
            bounds[0].0.min(s.cell_km),
            bounds[0].1.max(nt as f64 * s.cell_km),
        );
        bounds[1] = (
            bounds[1].0.min(s.cell_km),
            bounds[1].1.max(nl as f64 * s.cell_km),
        );
        bounds[2] = (0.0_f64.min(bounds[2].0), bounds[2].1.max(s.max_km()));
    }
    if let Obstacles::Spheres { spheres, margin } = scenario.obstacles() {
        for s in spheres {
            for (m, &a) in axes.iter().enumerate() {
                let r = s.radius + margin;
                bounds[m] = (
                    bounds[m].0.min(s.centre[a] - r),
                    bounds[m].1.max(s.centre[a] + r),
                );
            }
        }
    }
    for p in lines
        .iter()
        .chain(optimum.iter())
        .flat_map(|l| l.points.iter())
    {
        for (m, &a) in axes.iter().enumerate() {
            bounds[m] = (bounds[m].0.min(p[a]), bounds[m].1.max(p[a]));
        }
    }

    let scene = Scene {
        scenario,
        title: scenario.name().to_string(),
        cell: super::cell_title(&group.cell),
        lines,
        optimum,
        coord_unit,
        axes,
        bounds,
        grid_lateral,
        seabed,
    };
    for (view, suffix) in [
        (View::ThreeD, "3d"),
        (View::Top, "top"),
        (View::Side, "side"),
    ] {
        super::write_figure(
            out,
            &format!("paths_{}_{suffix}", group.stem),
            &PathFigure {
                scene: &scene,
                view,
            },
            written,
        )?;
    }
    Ok(())
}

fn lerp(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Seabed shade of a height in km.
fn terrain_colour(h: f64, max: f64) -> RGBColor {
    lerp(
        TERRAIN_LOW,
        TERRAIN_HIGH,
        if max > 0.0 { h / max } else { 0.0 },
    )
}

/// A "nice" contour step for heights in metres: about `target` levels up to `max`.
fn contour_step(max: f64, target: f64) -> f64 {
    if max <= 0.0 {
        return 1.0;
    }
    let raw = max / target;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// Marching squares over the table in (travel, lateral) km: segments of the contour `level_km`.
fn contour_segments(s: &Seabed<'_>, level_km: f64) -> Vec<[(f64, f64); 2]> {
    let (nt, nl) = s.extent();
    let mut out = Vec::new();
    let at = |ti: usize, li: usize| ((ti + 1) as f64 * s.cell_km, (li + 1) as f64 * s.cell_km);
    for ti in 0..nt.saturating_sub(1) {
        for li in 0..nl.saturating_sub(1) {
            let corners = [(ti, li), (ti + 1, li), (ti + 1, li + 1), (ti, li + 1)];
            let mut cross = Vec::new();
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                let (ha, hb) = (s.node_km(a.0, a.1), s.node_km(b.0, b.1));
                if (ha < level_km) != (hb < level_km) {
                    let t = (level_km - ha) / (hb - ha);
                    let (pa, pb) = (at(a.0, a.1), at(b.0, b.1));
                    cross.push((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)));
                }
            }
            for pair in cross.chunks_exact(2) {
                out.push([pair[0], pair[1]]);
            }
        }
    }
    out
}

/// Points of a circle of radius `r` around (cx, cy), closed.
fn circle(cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = k as f64 / 72.0 * std::f64::consts::TAU;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

impl Scene<'_> {
    fn axis_label(&self, model_axis: usize) -> String {
        let name = AXIS_NAMES[self.axes[model_axis]];
        let role = match (model_axis, self.seabed.is_some()) {
            (0, _) => "travel",
            (1, _) => "lateral",
            (2, true) => "height above the deepest point",
            (2, false) => "vertical",
            _ => "",
        };
        format!("{name}, {role} ({})", self.coord_unit)
    }

    fn legend_entries(&self, view: View) -> Vec<Entry> {
        let mut entries: Vec<Entry> = self
            .lines
            .iter()
            .map(|l| Entry {
                label: l.label.clone(),
                detail: Some(l.detail.clone()),
                swatch: Swatch::Line(l.colour, 4),
            })
            .collect();
        if let Some(o) = &self.optimum {
            entries.push(Entry {
                label: o.label.clone(),
                detail: Some(o.detail.clone()),
                swatch: Swatch::Dashed(BLACK),
            });
        }
        entries.push(Entry {
            label: "start".into(),
            detail: None,
            swatch: Swatch::Marker(WHITE),
        });
        entries.push(Entry {
            label: "goal".into(),
            detail: None,
            swatch: Swatch::Marker(BLACK),
        });
        match (&self.seabed, view) {
            (Some(_), View::Side) => {
                let (lo, hi) = self.grid_lateral;
                entries.push(Entry {
                    label: "seabed, highest point across".into(),
                    detail: Some(format!(
                        "{} = {lo} … {hi} {}",
                        AXIS_NAMES[self.axes[1]], self.coord_unit
                    )),
                    swatch: Swatch::Fill(terrain_colour(0.35, 1.0), 1.0),
                });
                if self.optimum.is_some() {
                    entries.push(Entry {
                        label: "seabed beneath the optimum".into(),
                        detail: None,
                        swatch: Swatch::Fill(TERRAIN_HIGH, 0.75),
                    });
                }
            }
            (Some(sb), View::Top) => entries.push(Entry {
                label: "seabed".into(),
                detail: Some(format!(
                    "shade = height, contours every {} m",
                    contour_step(sb.max_km() * 1000.0, 8.0)
                )),
                swatch: Swatch::Fill(TERRAIN_HIGH, 0.6),
            }),
            (Some(_), View::ThreeD) => entries.push(Entry {
                label: "seabed".into(),
                detail: Some("shade = height, see the scale".into()),
                swatch: Swatch::Fill(TERRAIN_HIGH, 0.6),
            }),
            (None, View::ThreeD) => {
                entries.push(Entry {
                    label: "spherical obstacles".into(),
                    detail: None,
                    swatch: Swatch::Fill(OBSTACLE, 0.35),
                });
                entries.push(Entry {
                    label: "paths' shadows on the floor".into(),
                    detail: None,
                    swatch: Swatch::Line(RGBColor(170, 170, 170), 2),
                });
            }
            (None, _) => entries.push(Entry {
                label: "spherical obstacles".into(),
                detail: Some("outlines in projection".into()),
                swatch: Swatch::Fill(OBSTACLE, 0.35),
            }),
        }
        entries
    }

    /// Model coordinates (travel, lateral, vertical) of a physical point.
    fn model(&self, p: &[f64; 3]) -> [f64; 3] {
        [p[self.axes[0]], p[self.axes[1]], p[self.axes[2]]]
    }

    fn ends(&self) -> Option<([f64; 3], [f64; 3])> {
        let l = self.optimum.as_ref().or(self.lines.first())?;
        Some((self.model(l.points.first()?), self.model(l.points.last()?)))
    }
}

/// Figure height of a 2-D view: equal scales on both axes when that fits.
fn layout_2d(h_span: f64, v_span: f64) -> u32 {
    let inner_w = (CHART_W - 130) as f64;
    let ideal = inner_w * v_span / h_span.max(1e-9);
    let inner_h = ideal.clamp(420.0, 1000.0);
    (inner_h + 190.0) as u32
}

impl Figure for PathFigure<'_, '_> {
    fn size(&self) -> (u32, u32) {
        let b = &self.scene.bounds;
        match self.view {
            View::ThreeD => (CHART_W + LEGEND_W, 1050),
            View::Top => (
                CHART_W + LEGEND_W,
                layout_2d(b[0].1 - b[0].0, b[1].1 - b[1].0),
            ),
            View::Side => (
                CHART_W + LEGEND_W,
                layout_2d(b[0].1 - b[0].0, b[2].1 - b[2].0),
            ),
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let s = self.scene;
        let view_name = match self.view {
            View::ThreeD => "3-D view",
            View::Top => "seen from above",
            View::Side => "seen from the side",
        };
        let (head, body) = super::split_header(root);
        let (chart_area, legend_area) = body.split_horizontally(CHART_W);
        let entries = s.legend_entries(self.view);
        draw_legend(&legend_area, &entries, 20)?;
        let legend_h: i32 = entries
            .iter()
            .map(|e| if e.detail.is_some() { 58 } else { 38 })
            .sum::<i32>()
            + 60;
        if let (Some(seabed), false) = (&s.seabed, self.view == View::Side) {
            draw_colour_scale(&legend_area, legend_h, seabed.max_km() * 1000.0)?;
        }
        let note = match self.view {
            View::ThreeD => {
                if s.seabed.is_some() {
                    " · vertical axis stretched to fill the box".to_string()
                } else {
                    String::new()
                }
            }
            View::Top => {
                draw_2d(s, &chart_area, 1)?;
                " · equal scales on both axes".to_string()
            }
            View::Side => {
                let e = draw_2d(s, &chart_area, 2)?;
                if (e - 1.0).abs() > 0.02 {
                    format!(" · vertical scale exaggerated ×{e:.1}")
                } else {
                    " · equal scales on both axes".to_string()
                }
            }
        };
        if self.view == View::ThreeD {
            draw_3d(s, &chart_area)?;
        }
        let title = format!(
            "{} — median-cost path of each variant and the exact optimum, {view_name}",
            s.title
        );
        super::draw_header(&head, &title, &format!("{}{note}", s.cell))
    }
}

/// A vertical colour scale of the seabed height (m) in the legend panel, from `top` down.
fn draw_colour_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    max_m: f64,
) -> Result<()> {
    let (w, h) = area.dim_in_pixel();
    let bottom = (h as i32 - 20).max(top + 120);
    let height = (bottom - top).min(380);
    let sub = area.margin(
        top as u32,
        (h as i32 - top - height).max(0) as u32,
        10,
        (w as i32 - 260).max(0) as u32,
    );
    let max = if max_m > 0.0 { max_m } else { 1.0 };
    let mut chart = ChartBuilder::on(&sub)
        .margin(8)
        .y_label_area_size(90)
        .caption("seabed height (m)", (FONT, 19))
        .build_cartesian_2d(0.0..1.0, 0.0..max)
        .map_err(draw_err)?;
    let fmt = |v: &f64| format!("{v:.0}");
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
            let a = max * k as f64 / steps as f64;
            let b = max * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                terrain_colour((a + b) / 2.0, max).filled(),
            )
        }))
        .map_err(draw_err)?;
    Ok(())
}

/// Draws the top (`vertical` = 1) or side (`vertical` = 2) view; returns the vertical
/// exaggeration (pixels per unit up over pixels per unit across).
fn draw_2d<DB: DrawingBackend>(
    s: &Scene<'_>,
    area: &DrawingArea<DB, Shift>,
    vertical: usize,
) -> Result<f64> {
    let (mut h_lo, mut h_hi) = padded(s.bounds[0].0, s.bounds[0].1, 0.02);
    let (mut v_lo, mut v_hi) = padded(s.bounds[vertical].0, s.bounds[vertical].1, 0.03);
    let builder = || {
        let mut b = ChartBuilder::on(area);
        b.margin_top(10)
            .margin_left(10)
            .margin_right(30)
            .margin_bottom(10)
            .x_label_area_size(70)
            .y_label_area_size(100);
        b
    };
    // Measure the plotting area, then widen one range so that both axes share one scale, unless
    // that would flatten a seabed side view (then its exaggeration is reported).
    let (pw, ph) = builder()
        .build_cartesian_2d(h_lo..h_hi, v_lo..v_hi)
        .map_err(draw_err)?
        .plotting_area()
        .dim_in_pixel();
    let sx = pw as f64 / (h_hi - h_lo);
    let sy = ph as f64 / (v_hi - v_lo);
    let flatten_ok = !(s.seabed.is_some() && vertical == 2);
    let exaggeration = if sx > sy {
        let w = pw as f64 / sy;
        let mid = (h_lo + h_hi) / 2.0;
        (h_lo, h_hi) = (mid - w / 2.0, mid + w / 2.0);
        1.0
    } else if flatten_ok || sy / sx < 1.02 {
        let h = ph as f64 / sx;
        let mid = (v_lo + v_hi) / 2.0;
        (v_lo, v_hi) = (mid - h / 2.0, mid + h / 2.0);
        1.0
    } else {
        sy / sx
    };
    let mut chart = builder()
        .build_cartesian_2d(h_lo..h_hi, v_lo..v_hi)
        .map_err(draw_err)?;
    let x_fmt = tick_format(h_hi - h_lo);
    let y_fmt = tick_format(v_hi - v_lo);
    chart
        .configure_mesh()
        .x_desc(s.axis_label(0))
        .y_desc(s.axis_label(vertical))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 22))
        .bold_line_style(RGBColor(0, 0, 0).mix(0.1))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(draw_err)?;

    if let Some(sb) = &s.seabed {
        let max = sb.max_km();
        if vertical == 1 {
            // Heat map of the bilinear surface, then contours.
            let steps_t = ((h_hi - h_lo) / sb.cell_km * 3.0).ceil().clamp(10.0, 240.0) as usize;
            let steps_l = ((v_hi - v_lo) / sb.cell_km * 3.0).ceil().clamp(10.0, 240.0) as usize;
            let dt = (h_hi - h_lo) / steps_t as f64;
            let dl = (v_hi - v_lo) / steps_l as f64;
            let mut cells = Vec::with_capacity(steps_t * steps_l);
            for a in 0..steps_t {
                for c in 0..steps_l {
                    let (t0, l0) = (h_lo + a as f64 * dt, v_lo + c as f64 * dl);
                    let h = sb.height_km(t0 + dt / 2.0, l0 + dl / 2.0);
                    cells.push(Rectangle::new(
                        [(t0, l0), (t0 + dt, l0 + dl)],
                        terrain_colour(h, max).filled(),
                    ));
                }
            }
            chart.draw_series(cells).map_err(draw_err)?;
            let step_m = contour_step(max * 1000.0, 8.0);
            let mut level = step_m;
            while level < max * 1000.0 {
                let segs = contour_segments(sb, level / 1000.0);
                chart
                    .draw_series(segs.into_iter().map(|[a, b]| {
                        PathElement::new(vec![a, b], RGBColor(90, 90, 90).mix(0.55).stroke_width(1))
                    }))
                    .map_err(draw_err)?;
                level += step_m;
            }
        } else {
            // Side: the highest seabed across the lateral grid, and the seabed under the optimum.
            let (l_lo, l_hi) = s.grid_lateral;
            let steps = ((s.bounds[0].1 - s.bounds[0].0) / sb.cell_km * 8.0)
                .ceil()
                .max(16.0) as usize;
            let lat_steps = ((l_hi - l_lo) / sb.cell_km * 4.0).ceil().max(4.0) as usize;
            let mut top: Vec<(f64, f64)> = (0..=steps)
                .map(|k| {
                    let t =
                        s.bounds[0].0 + (s.bounds[0].1 - s.bounds[0].0) * k as f64 / steps as f64;
                    let h = (0..=lat_steps)
                        .map(|j| {
                            sb.height_km(t, l_lo + (l_hi - l_lo) * j as f64 / lat_steps as f64)
                        })
                        .fold(0.0, f64::max);
                    (t, h)
                })
                .collect();
            let silhouette_colour = terrain_colour(0.35 * max, max);
            top.push((s.bounds[0].1, v_lo));
            top.push((s.bounds[0].0, v_lo));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    top,
                    silhouette_colour.filled(),
                )))
                .map_err(draw_err)?;
            if let Some(o) = &s.optimum {
                let mut under = Vec::new();
                for w in o.points.windows(2) {
                    let (a, b) = (s.model(&w[0]), s.model(&w[1]));
                    for k in 0..8 {
                        let f = k as f64 / 8.0;
                        let t = a[0] + f * (b[0] - a[0]);
                        let l = a[1] + f * (b[1] - a[1]);
                        under.push((t, sb.height_km(t, l)));
                    }
                }
                if let Some(last) = o.points.last() {
                    let m = s.model(last);
                    under.push((m[0], sb.height_km(m[0], m[1])));
                }
                if let (Some(first), Some(last)) = (under.first().copied(), under.last().copied()) {
                    under.push((last.0, v_lo));
                    under.push((first.0, v_lo));
                }
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        under,
                        TERRAIN_HIGH.mix(0.75).filled(),
                    )))
                    .map_err(draw_err)?;
            }
        }
    }
    if let Obstacles::Spheres { spheres, margin } = s.scenario.obstacles() {
        for sp in spheres {
            let c = s.model(&[sp.centre[0], sp.centre[1], sp.centre[2]]);
            let disc = circle(c[0], c[vertical], sp.radius);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    disc.clone(),
                    OBSTACLE.mix(0.3).filled(),
                )))
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    disc,
                    OBSTACLE.stroke_width(2),
                )))
                .map_err(draw_err)?;
            if *margin > 0.0 {
                chart
                    .draw_series(DashedLineSeries::new(
                        circle(c[0], c[vertical], sp.radius + margin),
                        6,
                        5,
                        OBSTACLE.stroke_width(1),
                    ))
                    .map_err(draw_err)?;
            }
        }
    }

    let project = |p: &[f64; 3]| {
        let m = s.model(p);
        (m[0], m[vertical])
    };
    for l in &s.lines {
        let pts: Vec<(f64, f64)> = l.points.iter().map(project).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts.clone(),
                WHITE.stroke_width(l.width + 4),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts.clone(),
                l.colour.stroke_width(l.width),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, 3 + l.width / 3, l.colour.filled())),
            )
            .map_err(draw_err)?;
    }
    if let Some(o) = &s.optimum {
        chart
            .draw_series(DashedLineSeries::new(
                o.points.iter().map(project),
                10,
                6,
                BLACK.stroke_width(2),
            ))
            .map_err(draw_err)?;
    }
    if let Some((a, b)) = s.ends() {
        let pa = (a[0], a[vertical]);
        let pb = (b[0], b[vertical]);
        draw_end_markers(&chart, pa, pb)?;
    }
    Ok(exaggeration)
}

fn draw_end_markers<DB: DrawingBackend, CT: plotters::coord::CoordTranslate>(
    chart: &ChartContext<'_, DB, CT>,
    start: CT::From,
    goal: CT::From,
) -> Result<()>
where
    CT::From: Clone,
{
    let area = chart.plotting_area();
    let style = (FONT, 20)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Bottom));
    for (p, fill, text) in [(start, WHITE, "start"), (goal, BLACK, "goal")] {
        area.draw(&Circle::new(p.clone(), 9, fill.filled()))
            .map_err(draw_err)?;
        area.draw(&Circle::new(p.clone(), 9, BLACK.stroke_width(2)))
            .map_err(draw_err)?;
        // "start" above right of its marker, "goal" below left (goals sit at the right edge).
        let (offset, anchor) = if text == "goal" {
            ((-10, 12), Pos::new(HPos::Right, VPos::Top))
        } else {
            ((10, -10), Pos::new(HPos::Left, VPos::Bottom))
        };
        area.draw(&(EmptyElement::at(p) + Text::new(text, offset, style.pos(anchor))))
            .map_err(draw_err)?;
    }
    Ok(())
}

fn draw_3d<DB: DrawingBackend>(s: &Scene<'_>, area: &DrawingArea<DB, Shift>) -> Result<()> {
    let [t, l, v] = s.bounds;
    let (t_lo, t_hi) = padded(t.0, t.1, 0.0);
    let (l_lo, l_hi) = padded(l.0, l.1, 0.0);
    let (v_lo, v_hi) = padded(v.0, v.1, 0.02);
    let mut chart = ChartBuilder::on(area)
        .margin(30)
        .build_cartesian_3d(t_lo..t_hi, v_lo..v_hi, l_lo..l_hi)
        .map_err(draw_err)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.62;
        pb.pitch = 0.42;
        pb.scale = 0.82;
        pb.into_matrix()
    });
    let t_fmt = tick_format(t_hi - t_lo);
    let v_fmt = tick_format(v_hi - v_lo);
    let l_fmt = tick_format(l_hi - l_lo);
    chart
        .configure_axes()
        .label_style((FONT, 17))
        .x_formatter(&t_fmt)
        .y_formatter(&v_fmt)
        .z_formatter(&l_fmt)
        .light_grid_style(RGBColor(0, 0, 0).mix(0.04))
        .bold_grid_style(RGBColor(0, 0, 0).mix(0.12))
        .axis_panel_style(RGBColor(240, 240, 240).mix(0.5))
        .max_light_lines(1)
        .draw()
        .map_err(draw_err)?;

    if let Some(sb) = &s.seabed {
        let max = sb.max_km();
        let (nt, nl) = sb.extent();
        let mut quads = Vec::new();
        for ti in 0..nt.saturating_sub(1) {
            for li in 0..nl.saturating_sub(1) {
                let corner = |a: usize, c: usize| {
                    (
                        (a + 1) as f64 * sb.cell_km,
                        sb.node_km(a, c),
                        (c + 1) as f64 * sb.cell_km,
                    )
                };
                let pts = vec![
                    corner(ti, li),
                    corner(ti + 1, li),
                    corner(ti + 1, li + 1),
                    corner(ti, li + 1),
                ];
                let mean = pts.iter().map(|p| p.1).sum::<f64>() / 4.0;
                let centre = (
                    (ti + 1) as f64 * sb.cell_km + sb.cell_km / 2.0,
                    mean,
                    (li + 1) as f64 * sb.cell_km + sb.cell_km / 2.0,
                );
                let depth = chart
                    .as_coord_spec()
                    .projected_depth(&centre.0, &centre.1, &centre.2);
                quads.push((depth, pts, mean));
            }
        }
        // Far quads first (larger depth is farther from the viewer).
        quads.sort_by_key(|q| std::cmp::Reverse(q.0));
        for (_, pts, mean) in quads {
            let mut closed = pts.clone();
            closed.push(pts[0]);
            chart
                .draw_series([Polygon::new(pts, terrain_colour(mean, max).filled())])
                .map_err(draw_err)?;
            chart
                .draw_series([PathElement::new(
                    closed,
                    RGBColor(80, 80, 80).mix(0.45).stroke_width(1),
                )])
                .map_err(draw_err)?;
        }
    }
    if let Obstacles::Spheres { spheres, .. } = s.scenario.obstacles() {
        for sp in spheres {
            let c = s.model(&[sp.centre[0], sp.centre[1], sp.centre[2]]);
            let r = sp.radius;
            let tau = std::f64::consts::TAU;
            // Parallels and meridians, as (travel, vertical, lateral).
            let mut rings: Vec<Vec<(f64, f64, f64)>> = Vec::new();
            for k in 1..8 {
                let phi = std::f64::consts::PI * k as f64 / 8.0;
                let (rr, hv) = (r * phi.sin(), r * phi.cos());
                rings.push(
                    (0..=48)
                        .map(|j| {
                            let a = tau * j as f64 / 48.0;
                            (c[0] + rr * a.cos(), c[2] + hv, c[1] + rr * a.sin())
                        })
                        .collect(),
                );
            }
            for k in 0..12 {
                let a = tau * k as f64 / 12.0;
                rings.push(
                    (0..=24)
                        .map(|j| {
                            let phi = std::f64::consts::PI * j as f64 / 24.0;
                            (
                                c[0] + r * phi.sin() * a.cos(),
                                c[2] + r * phi.cos(),
                                c[1] + r * phi.sin() * a.sin(),
                            )
                        })
                        .collect(),
                );
            }
            chart
                .draw_series(
                    rings
                        .into_iter()
                        .map(|ring| PathElement::new(ring, OBSTACLE.mix(0.55).stroke_width(1))),
                )
                .map_err(draw_err)?;
        }
    }
    let to3 = |p: &[f64; 3]| {
        let m = s.model(p);
        (m[0], m[2], m[1])
    };
    if s.seabed.is_none() {
        // Shadows on the floor help to read depth.
        for line in s.lines.iter().chain(s.optimum.iter()) {
            let shadow: Vec<(f64, f64, f64)> = line
                .points
                .iter()
                .map(|p| {
                    let (a, _, c) = to3(p);
                    (a, v_lo, c)
                })
                .collect();
            chart
                .draw_series([PathElement::new(
                    shadow,
                    RGBColor(170, 170, 170).stroke_width(2),
                )])
                .map_err(draw_err)?;
        }
    }
    for line in &s.lines {
        let pts: Vec<(f64, f64, f64)> = line.points.iter().map(to3).collect();
        chart
            .draw_series([PathElement::new(
                pts.clone(),
                WHITE.stroke_width(line.width + 3),
            )])
            .map_err(draw_err)?;
        chart
            .draw_series([PathElement::new(
                pts.clone(),
                line.colour.stroke_width(line.width),
            )])
            .map_err(draw_err)?;
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, line.colour.filled())))
            .map_err(draw_err)?;
    }
    if let Some(o) = &s.optimum {
        chart
            .draw_series(DashedLineSeries::new(
                o.points.iter().map(to3),
                10,
                6,
                BLACK.stroke_width(2),
            ))
            .map_err(draw_err)?;
    }
    if let Some((a, b)) = s.ends() {
        draw_end_markers(&chart, (a[0], a[2], a[1]), (b[0], b[2], b[1]))?;
    }
    // Axis titles beside the three edges that carry tick labels.
    let style = (FONT, 21).into_font().color(&BLACK);
    let centre = Pos::new(HPos::Center, VPos::Center);
    let plot = chart.plotting_area();
    plot.draw(
        &(EmptyElement::at(((t_lo + t_hi) / 2.0, v_lo, l_hi))
            + Text::new(s.axis_label(0), (-40, 60), style.pos(centre))),
    )
    .map_err(draw_err)?;
    plot.draw(
        &(EmptyElement::at((t_hi, v_lo, (l_lo + l_hi) / 2.0))
            + Text::new(s.axis_label(1), (50, 60), style.pos(centre))),
    )
    .map_err(draw_err)?;
    plot.draw(
        &(EmptyElement::at((t_lo, (v_lo + v_hi) / 2.0, l_hi))
            + Text::new(
                s.axis_label(2),
                (-75, 0),
                style.transform(FontTransform::Rotate270).pos(centre),
            )),
    )
    .map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The optimum's nodes lie on or above the seabed as drawn: the table is mapped onto
    /// (travel, lateral) the way the scenario reads it, for both orientations.
    #[test]
    fn seabed_mapping_follows_the_orientation() {
        for name in ["book-case", "paper-seabed"] {
            let scenario = acs3d_engine::builtin(name).unwrap().build().unwrap();
            let Obstacles::Seabed {
                terrain,
                orientation,
                cell_km,
                ..
            } = scenario.obstacles()
            else {
                panic!("{name} is a seabed");
            };
            let sb = Seabed {
                terrain,
                orientation: *orientation,
                cell_km: *cell_km,
            };
            let axes = scenario.axes();
            let opt = scenario.optimum().unwrap();
            let mut closest = f64::INFINITY;
            for (plane, &slot) in opt.slots.iter().enumerate() {
                let p = scenario.position(plane, slot as usize);
                let ground = sb.height_km(p[axes.travel], p[axes.lateral]);
                assert!(p[axes.vertical] >= ground - 1e-9, "{name} plane {plane}");
                closest = closest.min(p[axes.vertical] - ground);
            }
            // The optimum hugs the seabed somewhere, so a transposed table would show.
            assert!(closest < 0.2, "{name}: closest {closest}");
        }
    }
}
