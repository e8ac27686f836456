//! `acs3d optimum` when currents change with time: the departure, arrival and travel time of
//! the exact optimum and what it found about FIFO; `--departures START..END/STEP`, the
//! optimum per departure as CSV on stdout and the best named (docs/currents.md, "When to leave").

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use acs3d_engine::currents::TimeObjective;
use acs3d_engine::{FifoReport, Scenario, ScenarioSpec};
use anyhow::Result;

use super::super::build;
use crate::cli::OptimumArgs;
use crate::input::currents_file::{format_iso8601, parse_iso8601};
use crate::input::scenario_file::{self, Clock, LoadedScenario};
use crate::output::plot::departures::{DepartureRow, Departures, MapRoute};
use crate::output::report::ClockReport;
use crate::support::error::input;

/// The clock lines of a time-varying optimum.
pub fn clock_report(clock: &Clock, scenario: &Scenario, travel_s: f64) -> Option<ClockReport> {
    let fifo = scenario.fifo()?;
    Some(ClockReport {
        departure: format_iso8601(clock.departure_s),
        arrival: format_iso8601(clock.departure_s + travel_s),
        travel_s,
        fifo_guaranteed: fifo.guaranteed(),
        fifo_moves_checked: fifo.moves_checked,
        fifo_earlier_arrivals: fifo.earlier_arrivals,
        fifo_worst_gain_s: fifo.worst_gain_s,
        fifo_passable_later: fifo.passable_later,
    })
}

/// The one line for a time-varying scenario without a route that arrives in time.
pub fn no_arrival_message(loaded: &LoadedScenario, clock: &Clock) -> String {
    format!(
        "scenario {}: no route leaving at {} arrives before the last time step of {} ({}; the file's times {} … {})",
        loaded.spec.name(),
        format_iso8601(clock.departure_s),
        clock.file.display(),
        format_iso8601(clock.last_read_s),
        format_iso8601(clock.file_first_s),
        format_iso8601(clock.file_last_s),
    )
}

/// `START..END/STEP`: ISO 8601 instants and a step in s, min or h (`1h`, `30min`, `900s`, `900`).
pub fn parse_departures(text: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| {
        input(format!(
            "--departures {text}: {why} (expected START..END/STEP, e.g. 2015-11-16T00:00Z..2015-11-17T00:00Z/1h)"
        ))
    };
    let (range, step) = text.rsplit_once('/').ok_or_else(|| bad("no /STEP"))?;
    let (start, end) = range.split_once("..").ok_or_else(|| bad("no START..END"))?;
    let start = parse_iso8601(start).map_err(|e| bad(&e))?;
    let end = parse_iso8601(end).map_err(|e| bad(&e))?;
    let step = step.trim();
    let (number, unit) = match step.find(|c: char| c.is_ascii_alphabetic()) {
        Some(at) => (&step[..at], &step[at..]),
        None => (step, "s"),
    };
    let per = match unit {
        "s" => 1.0,
        "min" | "m" => 60.0,
        "h" => 3600.0,
        _ => return Err(bad("the step's unit must be s, min or h")),
    };
    let step_s = number
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|s| s.is_finite() && *s > 0.0)
        .ok_or_else(|| bad("the step must be a positive number"))?
        * per;
    if end < start {
        return Err(bad("END is before START"));
    }
    let count = ((end - start) / step_s + 1e-9).floor() as usize + 1;
    if count > 10_000 {
        return Err(bad("more than 10 000 departures"));
    }
    Ok((0..count).map(|k| start + k as f64 * step_s).collect())
}

/// The frozen-field plan of a time-varying scenario: the same spec with the field frozen at
/// the departure (eq. (C3) there), solved as today.
fn frozen_twin(spec: &ScenarioSpec) -> Option<ScenarioSpec> {
    let ScenarioSpec::Sea(sea) = spec else {
        return None;
    };
    let t = sea.currents.as_ref()?;
    let series = t.clock.as_ref()?;
    let mut twin = sea.clone();
    twin.currents = Some(TimeObjective::frozen(series.field_at(0.0)?, t.cost));
    Some(ScenarioSpec::Sea(twin))
}

struct Row {
    departure_s: f64,
    travel_s: Option<f64>,
    fifo: Option<FifoReport>,
    frozen_plan_s: Option<f64>,
    frozen_route_s: Option<f64>,
    route: Vec<(f64, f64)>,
}

fn cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v}"))
}

/// `acs3d optimum --departures`: one build and exact optimum per departure.
pub fn departures(args: &OptimumArgs, range: &str) -> Result<ExitCode> {
    let when = parse_departures(range)?;
    let mut rows = Vec::with_capacity(when.len());
    let mut land = Vec::new();
    let mut cell_m = (0.0, 0.0);
    let mut name = args.scenario.scenario.clone();
    for &departure_s in &when {
        let loaded = scenario_file::load_departure(
            &args.scenario.scenario,
            Path::new(""),
            args.scenario.max_memory.0,
            departure_s,
        )?;
        let scenario = build(&loaded, &args.scenario)?;
        name = scenario.name().to_string();
        if land.is_empty()
            && let ScenarioSpec::Sea(sea) = &loaded.spec
            && let Some(t) = &sea.currents
        {
            let f = &t.field;
            cell_m = (f.x()[1] - f.x()[0], f.y()[1] - f.y()[0]);
            for j in 0..f.y().len() {
                for i in 0..f.x().len() {
                    if f.value(i, j, 0).is_none() {
                        land.push((f.x()[i], f.y()[j]));
                    }
                }
            }
        }
        let best = scenario.optimum();
        let route = best.map_or_else(Vec::new, |b| {
            (0..scenario.planes())
                .map(|p| {
                    let m = scenario.map_position(p, b.slots[p] as usize);
                    (m[0], m[1])
                })
                .collect()
        });
        let (frozen_plan_s, frozen_route_s) = if args.frozen {
            let twin = frozen_twin(&loaded.spec).ok_or_else(|| {
                input(format!(
                    "scenario {}: --frozen needs currents that change with time (departure)",
                    loaded.spec.name()
                ))
            })?;
            let frozen = twin.build().map_err(|e| {
                input(format!(
                    "scenario {} frozen at {}: {e}",
                    loaded.spec.name(),
                    format_iso8601(departure_s)
                ))
            })?;
            match frozen.optimum() {
                Some(plan) => (Some(plan.cost), scenario.path_cost(&plan.slots)),
                None => (None, None),
            }
        } else {
            (None, None)
        };
        rows.push(Row {
            departure_s,
            travel_s: best.map(|b| b.cost),
            fifo: scenario.fifo().copied(),
            frozen_plan_s,
            frozen_route_s,
            route,
        });
    }
    let mut out = std::io::stdout().lock();
    let mut header = String::from("departure,arrival,travel_s,fifo");
    if args.frozen {
        header.push_str(",frozen_plan_s,frozen_route_s,frozen_plan_error");
    }
    writeln!(out, "{header}")?;
    for r in &rows {
        let fifo = match &r.fifo {
            Some(f) if f.guaranteed() => "guaranteed",
            Some(_) => "not-guaranteed",
            None => "",
        };
        let arrival = r
            .travel_s
            .map_or_else(String::new, |t| format_iso8601(r.departure_s + t));
        let mut line = format!(
            "{},{arrival},{},{fifo}",
            format_iso8601(r.departure_s),
            cell(r.travel_s)
        );
        if args.frozen {
            let error = match (r.frozen_plan_s, r.travel_s) {
                (Some(p), Some(t)) => Some((p - t) / t),
                _ => None,
            };
            line.push_str(&format!(
                ",{},{},{}",
                cell(r.frozen_plan_s),
                cell(r.frozen_route_s),
                cell(error)
            ));
        }
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    let arrived: Vec<&Row> = rows.iter().filter(|r| r.travel_s.is_some()).collect();
    let by_time = |a: &&&Row, b: &&&Row| {
        a.travel_s
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.travel_s.unwrap_or(f64::INFINITY))
    };
    let (Some(best), Some(worst)) = (
        arrived.iter().min_by(by_time),
        arrived.iter().max_by(by_time),
    ) else {
        return Err(input(format!(
            "scenario {}: no departure of {range} arrives before the currents' last step",
            args.scenario.scenario
        )));
    };
    let hours = |s: f64| s / 3600.0;
    eprintln!(
        "best departure {}: arrives {}, {:.1} s ({:.2} h); worst {}: {:.1} s ({:.2} h)",
        format_iso8601(best.departure_s),
        format_iso8601(best.departure_s + best.travel_s.unwrap_or(0.0)),
        best.travel_s.unwrap_or(0.0),
        hours(best.travel_s.unwrap_or(0.0)),
        format_iso8601(worst.departure_s),
        worst.travel_s.unwrap_or(0.0),
        hours(worst.travel_s.unwrap_or(0.0)),
    );
    if rows.iter().any(|r| r.fifo.is_some_and(|f| !f.guaranteed())) {
        eprintln!(
            "FIFO was not guaranteed at some departures (column fifo): those optima are the best under earliest-arrival labels, not proven optimal"
        );
    }
    if let Some(dir) = &args.figure {
        let first = when[0];
        let figure = Departures {
            title: format!("{name}: exact optimum by departure"),
            x_label: format!("departure (h after {})", format_iso8601(first)),
            rows: rows
                .iter()
                .filter_map(|r| {
                    Some(DepartureRow {
                        hour: (r.departure_s - first) / 3600.0,
                        travel_h: hours(r.travel_s?),
                        frozen_claim_h: r.frozen_plan_s.map(hours),
                        frozen_real_h: r.frozen_route_s.map(hours),
                    })
                })
                .collect(),
            land,
            cell_m,
            routes: [(best, "best"), (worst, "worst")]
                .iter()
                .map(|(r, which)| MapRoute {
                    label: format!(
                        "{which}: leave {} ({:.2} h)",
                        format_iso8601(r.departure_s),
                        hours(r.travel_s.unwrap_or(0.0))
                    ),
                    points: r.route.clone(),
                })
                .collect(),
        };
        std::fs::create_dir_all(dir)
            .map_err(|e| input(format!("--figure {}: {e}", dir.display())))?;
        crate::output::plot::departures::write(dir, "departures", &figure)?;
    }
    Ok(ExitCode::SUCCESS)
}
