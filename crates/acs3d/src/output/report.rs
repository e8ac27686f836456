//! The reports of `optimum` and `run` on stdout: one per output format (text, JSON) behind [`Reporter`].

use std::io::{self, Write};

use serde::Serialize;

use crate::tables::one_run::Node;

/// The exact optimum of a scenario.
#[derive(Debug, Clone, Serialize)]
pub struct OptimumReport {
    pub scenario: String,
    pub unit: String,
    pub optimum: f64,
    #[serde(flatten)]
    pub measures: MeasuresReport,
    pub path: Vec<Node>,
    /// Currents that change with time: the departure, arrival and FIFO check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clock: Option<ClockReport>,
}

/// The clock of an optimum through currents that change with time (docs/currents.md).
#[derive(Debug, Clone, Serialize)]
pub struct ClockReport {
    /// ISO 8601 UTC instants.
    pub departure: String,
    pub arrival: String,
    pub travel_s: f64,
    /// Whether no FIFO probe contradicted the earliest-arrival labels.
    pub fifo_guaranteed: bool,
    pub fifo_moves_checked: u64,
    pub fifo_earlier_arrivals: u64,
    pub fifo_worst_gain_s: f64,
    pub fifo_passable_later: u64,
}

/// What a path measures besides its cost ([`acs3d_engine::path_measures`]): its length in km
/// (scenarios in km), and with a vehicle speed model its time (s), its energy (Wh, with a power
/// model) and each segment's speed (m/s); JSON fields of these names, each absent where the
/// scenario does not give it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MeasuresReport {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub travel_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_wh: Option<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speeds_mps: Vec<f64>,
}

impl MeasuresReport {
    /// The measures of the path `slots` of `scenario` ([`crate::tables::one_run::measures`], as
    /// the tables give them).
    pub fn of(scenario: &acs3d_engine::Scenario, slots: &[u32]) -> MeasuresReport {
        let m = crate::tables::one_run::measures(scenario, slots);
        MeasuresReport {
            length_km: m.length_km,
            travel_s: m.travel_s,
            energy_wh: m.energy_wh,
            speeds_mps: m.speeds_mps,
        }
    }

    /// The text report's lines of what is known: "length 26.705 km, time 17034.372 s, …".
    fn text(&self) -> Option<String> {
        let parts: Vec<String> = [
            self.length_km.map(|v| format!("length {v:.3} km")),
            self.travel_s.map(|v| format!("time {v:.3} s")),
            self.energy_wh.map(|v| format!("energy {v:.3} Wh")),
        ]
        .into_iter()
        .flatten()
        .collect();
        (!parts.is_empty()).then(|| parts.join(", "))
    }
}

/// The outcome of one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    pub scenario: String,
    pub variant: String,
    pub unit: String,
    pub seed: u64,
    pub ants: usize,
    pub iterations: usize,
    pub status: String,
    pub best: Option<f64>,
    pub best_iteration: Option<usize>,
    pub optimum: Option<f64>,
    pub gap: Option<f64>,
    pub dead_ants: u64,
    pub wall_seconds: f64,
    #[serde(flatten)]
    pub measures: MeasuresReport,
    pub path: Vec<Node>,
    /// The best path's turning (JSON only), absent without a path.
    pub turning: Option<TurningReport>,
}

/// A path's turning ([`acs3d_engine::Turning`]): total and largest angle at its interior nodes
/// (degrees) and the number of turns over 1°.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TurningReport {
    pub total_deg: f64,
    pub max_deg: f64,
    pub turns_over_1deg: usize,
}

impl From<acs3d_engine::Turning> for TurningReport {
    fn from(t: acs3d_engine::Turning) -> Self {
        TurningReport {
            total_deg: t.total_deg,
            max_deg: t.max_deg,
            turns_over_1deg: t.turns_over_1deg,
        }
    }
}

/// Writes a report in one format.
pub trait Reporter {
    fn optimum(&self, report: &OptimumReport, out: &mut dyn Write) -> io::Result<()>;
    fn run(&self, report: &RunReport, out: &mut dyn Write) -> io::Result<()>;
}

/// Human-readable text.
pub struct Text;

/// One JSON object per report.
pub struct Json;

fn show(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.6}"))
}

fn path_table(path: &[Node], out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "{:>5} {:>4} {:>4} {:>12} {:>12} {:>12}",
        "plane", "i", "k", "x", "y", "z"
    )?;
    for n in path {
        writeln!(
            out,
            "{:>5} {:>4} {:>4} {:>12.6} {:>12.6} {:>12.6}",
            n.plane, n.i, n.k, n.x, n.y, n.z
        )?;
    }
    Ok(())
}

impl Reporter for Text {
    fn optimum(&self, r: &OptimumReport, out: &mut dyn Write) -> io::Result<()> {
        writeln!(out, "scenario  {}", r.scenario)?;
        writeln!(
            out,
            "optimum   {:.6} {} over {} planes",
            r.optimum,
            r.unit,
            r.path.len()
        )?;
        if let Some(line) = r.measures.text() {
            writeln!(out, "path      {line}")?;
        }
        if let Some(c) = &r.clock {
            writeln!(out, "departure {}", c.departure)?;
            writeln!(out, "arrival   {}", c.arrival)?;
            writeln!(
                out,
                "travel    {:.3} s ({:.3} h)",
                c.travel_s,
                c.travel_s / 3600.0
            )?;
            if c.fifo_guaranteed {
                writeln!(
                    out,
                    "FIFO      held on all {} moves probed: the earliest arrival is exact",
                    c.fifo_moves_checked
                )?;
            } else {
                writeln!(
                    out,
                    "FIFO      NOT guaranteed: {} probes of {} moves arrived earlier by starting later (by up to {:.3} s), {} moves passable only later; the optimum is the best under earliest-arrival labels, not proven optimal",
                    c.fifo_earlier_arrivals,
                    c.fifo_moves_checked,
                    c.fifo_worst_gain_s,
                    c.fifo_passable_later
                )?;
            }
        }
        path_table(&r.path, out)
    }

    fn run(&self, r: &RunReport, out: &mut dyn Write) -> io::Result<()> {
        writeln!(out, "scenario    {}", r.scenario)?;
        writeln!(
            out,
            "variant     {} ({} ants × {} iterations, seed {})",
            r.variant, r.ants, r.iterations, r.seed
        )?;
        match r.best_iteration {
            Some(it) => writeln!(
                out,
                "best        {} {} (iteration {it})",
                show(r.best),
                r.unit
            )?,
            None => writeln!(out, "best        - (no ant finished: {})", r.status)?,
        }
        writeln!(out, "optimum     {} {}", show(r.optimum), r.unit)?;
        writeln!(
            out,
            "gap         {}",
            r.gap
                .map_or_else(|| "-".into(), |g| format!("{:.4} %", 100.0 * g))
        )?;
        if let Some(line) = r.measures.text() {
            writeln!(out, "best path   {line}")?;
        }
        writeln!(out, "dead ants   {}", r.dead_ants)?;
        writeln!(out, "wall time   {:.3} s", r.wall_seconds)
    }
}

impl Reporter for Json {
    fn optimum(&self, r: &OptimumReport, out: &mut dyn Write) -> io::Result<()> {
        serde_json::to_writer(&mut *out, r)?;
        writeln!(out)
    }

    fn run(&self, r: &RunReport, out: &mut dyn Write) -> io::Result<()> {
        serde_json::to_writer(&mut *out, r)?;
        writeln!(out)
    }
}

/// The reporter for `--json` or text.
pub fn reporter(json: bool) -> Box<dyn Reporter> {
    if json { Box::new(Json) } else { Box::new(Text) }
}
