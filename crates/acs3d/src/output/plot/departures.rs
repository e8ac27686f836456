//! When to leave (docs/currents.md, issue #26): the exact optimum's travel time against the
//! departure (and the frozen-field plan's claim and its real time, when given), and the
//! routes at the best and the worst departure over the field's land on the map.

use std::path::{Path, PathBuf};

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT, Figure, draw_err, ensure_font, house_mesh, line_chart, padded, write_figure};

/// One departure: hours after the first departure, the exact optimum's travel time and, when
/// compared, the frozen plan's own time and its route's time in the changing field (hours).
pub struct DepartureRow {
    pub hour: f64,
    pub travel_h: f64,
    pub frozen_claim_h: Option<f64>,
    pub frozen_real_h: Option<f64>,
}

/// A route on the map (map metres) with its label.
pub struct MapRoute {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

pub struct Departures {
    pub title: String,
    pub x_label: String,
    pub rows: Vec<DepartureRow>,
    /// Land cells (centre east, north) and the cell size, and the best and worst routes.
    pub land: Vec<(f64, f64)>,
    pub cell_m: (f64, f64),
    pub routes: Vec<MapRoute>,
}

const COLOURS: [RGBColor; 3] = [
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x72, 0xB2),
];

impl Figure for Departures {
    fn size(&self) -> (u32, u32) {
        (1800, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (left, right) = root.split_horizontally(1000);
        self.draw_times(&left)?;
        self.draw_map(&right)
    }
}

impl Departures {
    fn draw_times<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let ys = self.rows.iter().flat_map(|r| {
            [Some(r.travel_h), r.frozen_claim_h, r.frozen_real_h]
                .into_iter()
                .flatten()
        });
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let (lo, hi) = padded(lo, hi, 0.08);
        let last = self.rows.last().map_or(1.0, |r| r.hour.max(1.0));
        let mut chart = line_chart(area, 30)
            .caption(&self.title, (FONT, 26))
            .build_cartesian_2d(0.0..last, lo..hi)
            .map_err(draw_err)?;
        house_mesh(&mut chart.configure_mesh())
            .x_desc(&self.x_label)
            .y_desc("travel time (h)")
            .draw()
            .map_err(draw_err)?;
        let series = [
            (
                "exact optimum (time-aware)",
                0,
                self.rows
                    .iter()
                    .map(|r| Some((r.hour, r.travel_h)))
                    .collect::<Vec<_>>(),
            ),
            (
                "frozen-field plan: its own estimate",
                1,
                self.rows
                    .iter()
                    .map(|r| r.frozen_claim_h.map(|h| (r.hour, h)))
                    .collect(),
            ),
            (
                "frozen-field plan: flown in the real field",
                2,
                self.rows
                    .iter()
                    .map(|r| r.frozen_real_h.map(|h| (r.hour, h)))
                    .collect(),
            ),
        ];
        for (label, colour, points) in series {
            let points: Vec<(f64, f64)> = points.into_iter().flatten().collect();
            if points.is_empty() {
                continue;
            }
            let style = COLOURS[colour].stroke_width(3);
            chart
                .draw_series(LineSeries::new(points.clone(), style))
                .map_err(draw_err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], COLOURS[colour].stroke_width(3))
                });
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Circle::new(p, 4, COLOURS[colour].filled())),
                )
                .map_err(draw_err)?;
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 18))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }

    fn draw_map<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let points = self.routes.iter().flat_map(|r| r.points.iter().copied());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in points {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        let margin = 0.25 * (x1 - x0).max(1.0);
        let (x0, x1) = (x0 / 1000.0 - margin / 4000.0, x1 / 1000.0 + margin / 4000.0);
        let (y0, y1) = (y0 / 1000.0 - margin / 1000.0, y1 / 1000.0 + margin / 1000.0);
        let mut chart = line_chart(area, 20)
            .caption("routes at the best and the worst departure", (FONT, 24))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        house_mesh(&mut chart.configure_mesh())
            .x_desc("grid X (km)")
            .y_desc("grid Y (km)")
            .draw()
            .map_err(draw_err)?;
        let (hx, hy) = (self.cell_m.0 / 2000.0, self.cell_m.1 / 2000.0);
        chart
            .draw_series(self.land.iter().filter_map(|&(x, y)| {
                let (x, y) = (x / 1000.0, y / 1000.0);
                (x + hx >= x0 && x - hx <= x1 && y + hy >= y0 && y - hy <= y1).then(|| {
                    Rectangle::new(
                        [(x - hx, y - hy), (x + hx, y + hy)],
                        RGBColor(0xC8, 0xB8, 0x90).filled(),
                    )
                })
            }))
            .map_err(draw_err)?;
        for (n, route) in self.routes.iter().enumerate() {
            let colour = COLOURS[(n + 1) % COLOURS.len()];
            let points: Vec<(f64, f64)> = route
                .points
                .iter()
                .map(|&(x, y)| (x / 1000.0, y / 1000.0))
                .collect();
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(3)))
                .map_err(draw_err)?
                .label(route.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], colour.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 18))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

/// Writes `stem.svg` and `stem.png` into `out`.
pub fn write(out: &Path, stem: &str, figure: &Departures) -> Result<Vec<PathBuf>> {
    ensure_font()?;
    let mut written = Vec::new();
    write_figure(out, stem, figure, &mut written)?;
    Ok(written)
}
