//! Figs. 7–8: each variant's median-cost path and the exact optimum, in 3-D, from above and from
//! the side.
//!
//! [`select`] chooses the run each variant shows (data logic); this module lays out the three
//! views and draws the paths; the scenario's environment, as the plain-data layers of
//! [`Scenario::layers`], is drawn by one module per layer kind ([`seabed`] for a surface,
//! [`spheres`]), each owning its bounds, legend entries and drawing in every view, so a new
//! layer kind adds one module and one [`Layer`] arm.

mod seabed;
mod select;
mod spheres;

use std::path::{Path, PathBuf};

use acs3d_engine::Layer as EnvLayer;
use acs3d_engine::Scenario;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::convergence::short;
use super::legend::{Entry, Swatch, draw_legend};
use super::{FONT, Figure, Group, Paths, RunRow, draw_err, padded, tick_format, variant_colour};
use seabed::Seabed;
use spheres::Spheres;

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];
/// Width of the chart part of every path figure; the rest is the legend panel.
const CHART_W: u32 = 1160;
const LEGEND_W: u32 = 470;

/// The 3-D chart's coordinates: (travel, vertical, lateral).
type Cartesian3dF64 =
    plotters::coord::ranged3d::Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>;

/// A polyline to draw: a variant's chosen path or the optimum.
struct Line {
    label: String,
    detail: String,
    colour: RGBColor,
    width: u32,
    points: Vec<[f64; 3]>,
}

/// What a scenario's environment contributes to the figures besides the paths.
enum Layer {
    Seabed(Seabed),
    Spheres(Spheres),
}

impl Layer {
    /// The environment's drawing layers ([`Scenario::layers`]) in the figure's units: `frame`.
    /// A layer kind this module cannot draw yet is left out.
    fn of(scenario: &Scenario, frame: &Frame) -> Vec<Layer> {
        scenario
            .layers()
            .into_iter()
            .filter_map(|layer| match layer {
                EnvLayer::Surface {
                    travel,
                    lateral,
                    heights,
                    ..
                } => Seabed::new(&travel, &lateral, &heights, frame.scale, frame.unit)
                    .map(Layer::Seabed),
                EnvLayer::Spheres(spheres) => Some(Layer::Spheres(Spheres { spheres })),
            })
            .collect()
    }
}

/// The figure's length unit and the factors from the scenario's coordinates to it, per model
/// axis (travel, lateral, vertical).
struct Frame {
    unit: &'static str,
    scale: [f64; 3],
}

impl Frame {
    /// Km for a seabed costed in km, the scenario's own unit otherwise. A seabed costed in grid
    /// units (the book's fitness) is drawn in its grid numbers, so that its axes and costs
    /// share one unit.
    fn of(scenario: &Scenario, on_seabed: bool) -> Frame {
        let unit = scenario.unit();
        let km = Frame {
            unit: if on_seabed { "km" } else { unit },
            scale: [1.0; 3],
        };
        if !on_seabed || unit == "km" {
            return km;
        }
        let map = scenario.axes();
        let axes = [map.travel, map.lateral, map.vertical];
        let slot =
            |i: usize, k: usize| (0..scenario.slots()).find(|&s| scenario.grid_index(s) == (i, k));
        let (Some(origin), Some(side), Some(up)) = (slot(0, 0), slot(1, 0), slot(0, 1)) else {
            return km;
        };
        if scenario.planes() < 4 {
            return km;
        }
        let nodes = [(2, origin), (1, side), (1, up)];
        let mut scale = [1.0; 3];
        for (m, &(plane, other)) in nodes.iter().enumerate() {
            let (p0, p1) = (
                scenario.position(1, origin),
                scenario.position(plane, other),
            );
            let (l0, l1) = (scenario.labels(1, origin), scenario.labels(plane, other));
            scale[m] = (l1[m] - l0[m]) / (p1[axes[m]] - p0[axes[m]]);
            // Grid numbers must be proportional to the coordinates, with one horizontal scale.
            let offset = l0[m] - scale[m] * p0[axes[m]];
            if !scale[m].is_finite() || scale[m] <= 0.0 || offset.abs() > 1e-6 {
                return km;
            }
        }
        if (scale[0] - scale[1]).abs() > 1e-9 * scale[0] {
            return km;
        }
        Frame { unit, scale }
    }

    /// A point of the scenario's (physical) coordinates in the figure's units.
    fn apply(&self, axes: [usize; 3], p: [f64; 3]) -> [f64; 3] {
        let mut out = p;
        for (m, &a) in axes.iter().enumerate() {
            out[a] = p[a] * self.scale[m];
        }
        out
    }
}

/// Everything the three views share.
struct Scene {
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
    layers: Vec<Layer>,
}

#[derive(Clone, Copy, PartialEq)]
enum View {
    ThreeD,
    Top,
    Side,
}

struct PathFigure<'s> {
    scene: &'s Scene,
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
        let Some(chosen) = select::median_run(runs, paths, variant, cell) else {
            continue;
        };
        let Some(points) = paths.get(&chosen.run.run_id) else {
            continue;
        };
        lines.push(Line {
            label: variant.clone(),
            detail: format!(
                "cost {} · seed {} (median of {})",
                short(chosen.cost, unit),
                chosen.run.seed_index,
                chosen.of
            ),
            colour: variant_colour(*colour),
            width: (3 + 2 * (n - 1 - index) as u32).min(11),
            points: points.clone(),
        });
    }
    let mut optimum = scenario.optimum().map(|p| Line {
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
    // Equal paths overlap exactly: say so, or a reader takes the hidden one for missing.
    let names: Vec<String> = lines.iter().map(|l| l.label.clone()).collect();
    for index in 0..lines.len() {
        let same = |other: &Line| same_path(&lines[index].points, &other.points);
        let twin = if optimum.as_ref().is_some_and(same) {
            Some("exact optimum".to_string())
        } else {
            (0..index)
                .find(|&o| same(&lines[o]))
                .map(|o| names[o].clone())
        };
        if let Some(twin) = twin {
            lines[index].label.push_str(&format!(" (path = {twin})"));
        }
    }
    let map = scenario.axes();
    let axes = [map.travel, map.lateral, map.vertical];
    let on_seabed = scenario
        .layers()
        .iter()
        .any(|l| matches!(l, EnvLayer::Surface { .. }));
    let frame = Frame::of(scenario, on_seabed);
    let layers = Layer::of(scenario, &frame);
    let coord_unit = frame.unit.to_string();
    for line in lines.iter_mut().chain(optimum.iter_mut()) {
        for p in &mut line.points {
            *p = frame.apply(axes, *p);
        }
    }

    // Bounds: the node grid, the environment's layers and every drawn point.
    let lo = frame.apply(axes, scenario.position(0, 0));
    let hi = frame.apply(
        axes,
        scenario.position(scenario.planes() - 1, scenario.slots() - 1),
    );
    let mut bounds = [(0.0, 0.0); 3];
    for (m, &a) in axes.iter().enumerate() {
        bounds[m] = (lo[a].min(hi[a]), lo[a].max(hi[a]));
    }
    let grid_lateral = bounds[1];
    for layer in &layers {
        match layer {
            Layer::Seabed(sb) => sb.extend_bounds(&mut bounds),
            Layer::Spheres(sp) => sp.extend_bounds(&mut bounds),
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
        title: scenario.name().to_string(),
        cell: group.title(),
        lines,
        optimum,
        coord_unit,
        axes,
        bounds,
        grid_lateral,
        layers,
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

/// Whether two polylines visit the same points (to a nanometre of the model unit).
fn same_path(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| p.iter().zip(q).all(|(x, y)| (x - y).abs() <= 1e-9))
}

impl Scene {
    fn seabed(&self) -> Option<&Seabed> {
        self.layers.iter().find_map(|l| match l {
            Layer::Seabed(sb) => Some(sb),
            Layer::Spheres(_) => None,
        })
    }

    fn axis_label(&self, model_axis: usize) -> String {
        let name = AXIS_NAMES[self.axes[model_axis]];
        let role = match (model_axis, self.seabed()) {
            (0, _) => "travel",
            (1, _) => "lateral",
            (2, Some(sb)) => sb.vertical_role(),
            (2, None) => "vertical",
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
        for layer in &self.layers {
            match layer {
                Layer::Seabed(sb) => sb.legend_entries(self, view, &mut entries),
                Layer::Spheres(sp) => sp.legend_entries(view, &mut entries),
            }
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

impl Figure for PathFigure<'_> {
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
        if let (Some(seabed), false) = (s.seabed(), self.view == View::Side) {
            seabed.draw_colour_scale(&legend_area, legend_h)?;
        }
        let note = match self.view {
            View::ThreeD => {
                if s.seabed().is_some() {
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

/// Draws the top (`vertical` = 1) or side (`vertical` = 2) view; returns the vertical
/// exaggeration (pixels per unit up over pixels per unit across).
fn draw_2d<DB: DrawingBackend>(
    s: &Scene,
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
    let flatten_ok = !(s.seabed().is_some() && vertical == 2);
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

    for layer in &s.layers {
        match layer {
            Layer::Seabed(sb) if vertical == 1 => {
                sb.draw_top(&mut chart, (h_lo, h_hi), (v_lo, v_hi))?
            }
            Layer::Seabed(sb) => sb.draw_side(s, &mut chart, v_lo)?,
            Layer::Spheres(sp) => sp.draw_2d(&mut chart, vertical)?,
        }
    }

    let project = |p: &[f64; 3]| {
        let m = s.model(p);
        (m[0], m[vertical])
    };
    // Every halo before any line: a narrower line's halo drawn over a wider line would hide it
    // wherever the two paths coincide.
    for l in &s.lines {
        let pts: Vec<(f64, f64)> = l.points.iter().map(project).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts,
                WHITE.stroke_width(l.width + 4),
            )))
            .map_err(draw_err)?;
    }
    for l in &s.lines {
        let pts: Vec<(f64, f64)> = l.points.iter().map(project).collect();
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

fn draw_3d<DB: DrawingBackend>(s: &Scene, area: &DrawingArea<DB, Shift>) -> Result<()> {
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
    // The lateral and travel axes meet at the front corner (travel high, lateral high): the
    // lateral label nearest it would run into the travel axis's last label.
    let l_plain = tick_format(l_hi - l_lo);
    let corner_gap = 0.06 * (l_hi - l_lo);
    let l_fmt = move |v: &f64| {
        if (l_hi - v).abs() < corner_gap {
            String::new()
        } else {
            l_plain(v)
        }
    };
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

    for layer in &s.layers {
        match layer {
            Layer::Seabed(sb) => sb.draw_3d(&mut chart)?,
            Layer::Spheres(sp) => sp.draw_3d(&mut chart)?,
        }
    }
    let to3 = |p: &[f64; 3]| {
        let m = s.model(p);
        (m[0], m[2], m[1])
    };
    if s.seabed().is_none() {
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
            .draw_series([PathElement::new(pts, WHITE.stroke_width(line.width + 3))])
            .map_err(draw_err)?;
    }
    for line in &s.lines {
        let pts: Vec<(f64, f64, f64)> = line.points.iter().map(to3).collect();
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

    /// A sea at sea-level datum as the engine's surface layer gives it (km): a channel of water
    /// between land on one side and NODATA on the other, the path along the channel.
    fn sea_scene() -> Scene {
        let travel: Vec<f64> = (0..8).map(|t| t as f64).collect();
        let lateral: Vec<f64> = (0..6).map(|l| l as f64).collect();
        let mut heights = Vec::new();
        for t in 0..8 {
            for l in 0..6 {
                heights.push(match l {
                    0 => f64::NAN,
                    5 => 0.05,
                    _ => -0.1 - 0.02 * t as f64 - 0.01 * l as f64,
                });
            }
        }
        let seabed = Seabed::new(&travel, &lateral, &heights, [1.0; 3], "km").unwrap();
        let path =
            |depth: f64| -> Vec<[f64; 3]> { (0..8).map(|t| [t as f64, 2.5, -depth]).collect() };
        let mut bounds = [(0.0, 7.0), (1.0, 4.0), (-0.1, -0.02)];
        seabed.extend_bounds(&mut bounds);
        Scene {
            title: "sea".into(),
            cell: "default parameters".into(),
            lines: vec![Line {
                label: "improved".into(),
                detail: "cost 7.0 km".into(),
                colour: variant_colour(0),
                width: 3,
                points: path(0.05),
            }],
            optimum: Some(Line {
                label: "exact optimum".into(),
                detail: "cost 7.0 km".into(),
                colour: BLACK,
                width: 2,
                points: path(0.06),
            }),
            coord_unit: "km".into(),
            axes: [0, 1, 2],
            bounds,
            grid_lateral: (1.0, 4.0),
            layers: vec![Layer::Seabed(seabed)],
        }
    }

    fn svg_of(scene: &Scene, view: View) -> String {
        crate::plot::ensure_font().unwrap();
        let figure = PathFigure { scene, view };
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, figure.size()).into_drawing_area();
            figure.draw(&root).unwrap();
            root.present().unwrap();
        }
        svg
    }

    #[test]
    fn a_sea_is_drawn_as_land_and_water_by_depth_with_the_seabed_along_the_route() {
        let scene = sea_scene();
        let (lo, hi) = scene.bounds[2];
        assert!(
            lo <= -0.1 - 0.02 * 7.0 - 0.04 + 1e-12 && hi >= 0.0,
            "depths and the surface fit"
        );
        let land = "#D9C8A0";
        let top = svg_of(&scene, View::Top);
        for text in ["water", "land or no data", "water depth (km)"] {
            assert!(top.contains(text), "top view lacks '{text}'");
        }
        assert!(top.contains(land), "land is drawn as land");
        // Water shaded by depth: many blues between the shallow and the deep end.
        let Layer::Seabed(sb) = &scene.layers[0] else {
            unreachable!()
        };
        let mut fills: Vec<&str> = top
            .split("fill=\"#")
            .skip(1)
            .map(|f| &f[..6])
            .filter(|f| *f != &land[1..])
            .collect();
        fills.sort_unstable();
        fills.dedup();
        assert!(fills.len() >= 8, "only {} fill colours", fills.len());
        let deep = sb.colour(-sb.max_depth());
        assert_ne!(deep, sb.colour(-0.01));
        let side = svg_of(&scene, View::Side);
        for text in [
            "sea surface",
            "seabed beneath the optimum",
            "z, elevation, sea level = 0 (km)",
        ] {
            assert!(side.contains(text), "side view lacks '{text}'");
        }
        assert!(
            !side.contains("highest point across"),
            "no land silhouette over a sea"
        );
        // ACS3D_PLOT_OUT keeps the three views as PNG for a look.
        if let Some(dir) = std::env::var_os("ACS3D_PLOT_OUT") {
            let dir = std::path::PathBuf::from(dir);
            let mut written = Vec::new();
            for (view, name) in [
                (View::Top, "top"),
                (View::Side, "side"),
                (View::ThreeD, "3d"),
            ] {
                let figure = PathFigure {
                    scene: &scene,
                    view,
                };
                crate::plot::write_figure(&dir, &format!("sea_{name}"), &figure, &mut written)
                    .unwrap();
            }
        }
        let three_d = svg_of(&scene, View::ThreeD);
        assert!(three_d.contains("water depth (km)"));
        assert!(!three_d.contains("NaN"), "NODATA quads are left out");
        assert!(!top.contains("NaN") && !side.contains("NaN"));
    }

    #[test]
    fn sea_colours_grade_with_depth_and_land_is_land() {
        let scene = sea_scene();
        let Layer::Seabed(sb) = &scene.layers[0] else {
            unreachable!()
        };
        assert_eq!(
            sb.colour(0.05),
            sb.colour(f64::NAN),
            "land and NODATA alike"
        );
        let (shallow, deep) = (sb.colour(-0.01), sb.colour(-sb.max_depth()));
        let brightness = |c: RGBColor| c.0 as u32 + c.1 as u32 + c.2 as u32;
        assert!(
            brightness(shallow) > brightness(deep),
            "deeper water is darker"
        );
    }
}
