//! The figures of a tuning, into `DIR/figures/` as SVG and PNG: the race (configurations alive
//! per instance step, iterations one after another, per variant) and the elites' parameter values
//! placed on each parameter's range.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::VariantOutcome;
use super::space::Domain;
use crate::plot::{Figure, draw_err, ensure_font, header, variant_colour, write_figure};

/// Writes `race.{svg,png}` and `elites.{svg,png}`; returns the files written.
pub fn write(dir: &Path, outcomes: &[VariantOutcome]) -> Result<Vec<PathBuf>> {
    ensure_font()?;
    let out = dir.join("figures");
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut written = Vec::new();
    write_figure(&out, "race", &Race { outcomes }, &mut written)?;
    write_figure(&out, "elites", &Elites { outcomes }, &mut written)?;
    Ok(written)
}

struct Race<'a> {
    outcomes: &'a [VariantOutcome],
}

impl Figure for Race<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = header(
            root,
            "Iterated racing — configurations alive",
            "per instance step, the races of successive iterations one after another",
        )?;
        let series: Vec<(String, Vec<(usize, usize)>)> = self
            .outcomes
            .iter()
            .map(|(name, _, _, o)| {
                let mut x = 0;
                let mut points = Vec::new();
                for t in &o.traces {
                    for &alive in &t.alive_per_step {
                        x += 1;
                        points.push((x, alive));
                    }
                }
                (name.clone(), points)
            })
            .collect();
        let x_max = series.iter().map(|s| s.1.len()).max().unwrap_or(1).max(1);
        let y_max = series
            .iter()
            .flat_map(|s| s.1.iter().map(|p| p.1))
            .max()
            .unwrap_or(1)
            .max(1);
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0..x_max + 1, 0..y_max + 1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("instance steps (all races)")
            .y_desc("configurations alive")
            .draw()
            .map_err(draw_err)?;
        for (i, (name, points)) in series.iter().enumerate() {
            let colour = variant_colour(i);
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(draw_err)?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

struct Elites<'a> {
    outcomes: &'a [VariantOutcome],
}

/// Position of a value on its range, 0 … 1 (log ranges on a log scale; categoricals by index).
fn position(domain: &Domain, v: f64) -> f64 {
    match *domain {
        Domain::Real { min, max, log } => {
            if log {
                (v.ln() - min.ln()) / (max.ln() - min.ln())
            } else {
                (v - min) / (max - min)
            }
        }
        Domain::Integer { min, max, log } => {
            let (min, max) = (min as f64, max as f64);
            if log {
                (v.ln() - min.ln()) / (max.ln() - min.ln())
            } else {
                (v - min) / (max - min)
            }
        }
        Domain::Categorical(ref values) => v / (values.len().max(2) - 1) as f64,
    }
}

impl Figure for Elites<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = header(
            root,
            "Elites over the parameter ranges",
            "each parameter's range scaled to 0 … 1 (log ranges on a log scale); large dot = best elite",
        )?;
        let mut names: Vec<String> = Vec::new();
        for (_, _, space, _) in self.outcomes {
            for p in space {
                if !names.contains(&p.name) {
                    names.push(p.name.clone());
                }
            }
        }
        let n = names.len().max(1);
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-0.5f64..n as f64 - 0.5, -0.05f64..1.05)
            .map_err(draw_err)?;
        let labels = names.clone();
        chart
            .configure_mesh()
            .x_labels(n)
            .x_label_formatter(&move |x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    labels.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc("position in range")
            .draw()
            .map_err(draw_err)?;
        let k = self.outcomes.len().max(1) as f64;
        for (vi, (name, _, space, outcome)) in self.outcomes.iter().enumerate() {
            let colour = variant_colour(vi);
            let offset = (vi as f64 - (k - 1.0) / 2.0) * 0.12;
            let mut points = Vec::new();
            for (rank, &e) in outcome.elites.iter().enumerate() {
                let c = &outcome.configurations[e];
                for (p, &v) in space.iter().zip(&c.values) {
                    let x = names.iter().position(|q| *q == p.name).unwrap_or(0) as f64 + offset;
                    points.push((x, position(&p.domain, v), if rank == 0 { 7 } else { 3 }));
                }
            }
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&(x, y, r)| Circle::new((x, y), r, colour.filled())),
                )
                .map_err(draw_err)?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}
