//! Currents that change with time (docs/currents.md, eqs. (C3)–(C6)): the series, the
//! predictor–corrector piece rule, the earliest-arrival optimum against enumeration, FIFO
//! reports, and colonies that keep a clock.

mod common;

use acs3d_engine::currents::{
    CurrentField, CurrentSeries, Impassable, Missing, TimeCost, TimeObjective,
};
use acs3d_engine::{
    Algorithm, ColonyParams, DeadEnds, Heuristic, PathTimer, Scenario, ScenarioSpec, SeaSpec,
    VehicleLimits, run,
};
use common::ridge_spec;
use proptest::prelude::*;

/// A field on the ridge grid (x 0 … 7 km, y 0 … 4 km, 0 … 200 m) from a function of (x, y).
fn field(f: impl Fn(f64, f64) -> [f64; 2]) -> CurrentField {
    let (xs, ys) = (
        (0..8).map(|i| i as f64 * 1000.0).collect::<Vec<_>>(),
        (0..5).map(|j| j as f64 * 1000.0).collect::<Vec<_>>(),
    );
    let (mut u, mut v) = (Vec::new(), Vec::new());
    for _k in 0..2 {
        for &y in &ys {
            for &x in &xs {
                let c = f(x, y);
                u.push(c[0]);
                v.push(c[1]);
            }
        }
    }
    CurrentField::new(xs, ys, vec![0.0, 200.0], u, v).expect("valid field")
}

/// A tidal-like series: a mean current along x plus a part that turns with period
/// `period_s`, steps every `step_s` from −`step_s` to `end_s`.
fn tide(mean: f64, amplitude: f64, period_s: f64, step_s: f64, end_s: f64) -> CurrentSeries {
    let mut times = Vec::new();
    let mut t = -step_s;
    while t <= end_s {
        times.push(t);
        t += step_s;
    }
    let steps = times
        .iter()
        .map(|&t| {
            let phase = 2.0 * std::f64::consts::PI * t / period_s;
            field(|x, y| {
                let w = 1.0 + 0.3 * (x / 7000.0) - 0.2 * (y / 4000.0);
                [
                    w * (mean + amplitude * phase.cos()),
                    0.5 * amplitude * (phase + x / 3000.0).sin(),
                ]
            })
        })
        .collect();
    CurrentSeries::new(times, steps).expect("valid series")
}

fn ridge(currents: TimeObjective, limits: VehicleLimits) -> SeaSpec {
    SeaSpec {
        currents: Some(currents),
        ..ridge_spec(1000.0, 1000.0, limits)
    }
}

fn build(spec: SeaSpec) -> Scenario {
    ScenarioSpec::Sea(spec).build().expect("builds")
}

fn cost(speed: f64) -> TimeCost {
    TimeCost::new(speed, 4).expect("valid cost")
}

/// Calls `visit` with every path through allowed moves, start to goal, in slot order.
fn for_each_path(sc: &Scenario, visit: &mut impl FnMut(&[u32])) {
    fn walk(sc: &Scenario, slots: &mut Vec<u32>, visit: &mut impl FnMut(&[u32])) {
        let a = slots.len() - 1;
        if a == sc.segments() {
            visit(slots);
            return;
        }
        let from = slots[a] as usize;
        for to in 0..sc.slots() {
            if sc.allowed(a, from, to) {
                slots.push(to as u32);
                walk(sc, slots, visit);
                slots.pop();
            }
        }
    }
    walk(sc, &mut vec![sc.start_slot() as u32], visit);
}

/// The best forward-timed cost over every path through allowed moves (turn limit included:
/// [`Scenario::path_cost`] checks it and times the path from the departure).
fn enumerate(sc: &Scenario) -> Option<f64> {
    let mut best: Option<f64> = None;
    for_each_path(sc, &mut |slots| {
        if let Some(c) = sc.path_cost(slots) {
            best = Some(best.map_or(c, |b| b.min(c)));
        }
    });
    best
}

#[test]
fn eq_c3_the_current_is_linear_in_time_between_steps() {
    let a = field(|_, _| [0.2, -0.1]);
    let b = field(|_, _| [0.6, 0.3]);
    let series = CurrentSeries::new(vec![-100.0, 300.0], vec![a, b]).expect("valid");
    let p = [1500.0, 2500.0, -20.0];
    // f = (t − t_i)/(t_{i+1} − t_i) = 100/400 = 0.25: c = 0.2 + 0.25·0.4, −0.1 + 0.25·0.4.
    let c = series.at(p, 0.0).expect("inside");
    assert!(
        (c[0] - 0.3).abs() < 1e-15 && (c[1] - 0.0).abs() < 1e-15,
        "{c:?}"
    );
    assert_eq!(series.at(p, -100.0), Ok([0.2, -0.1]));
    assert_eq!(series.at(p, 300.0), Ok([0.6, 0.3]));
    assert_eq!(series.at(p, -100.5), Err(Missing::OutsideTime));
    assert_eq!(series.at(p, 300.5), Err(Missing::OutsideTime));
    assert_eq!(series.at([9000.0, 0.0, 0.0], 0.0), Err(Missing::NoData));
}

#[test]
fn eq_c3_the_field_at_a_time_is_the_series_at_every_point() {
    let series = tide(0.2, 0.4, 5000.0, 900.0, 9000.0);
    let frozen = series.field_at(1234.5).expect("inside");
    for p in [
        [500.0, 800.0, -10.0],
        [3333.0, 2500.0, -50.0],
        [6900.0, 100.0, 0.0],
    ] {
        let c = series.at(p, 1234.5).expect("a current");
        let f = frozen.at(p[0], p[1], -p[2]).expect("a current");
        assert!(
            (c[0] - f[0]).abs() < 1e-15 && (c[1] - f[1]).abs() < 1e-15,
            "{c:?} {f:?}"
        );
    }
    assert_eq!(series.field_at(0.0).as_ref(), Some(&series.steps()[1]));
    assert!(series.field_at(-1e6).is_none());
}

#[test]
fn eq_c3_a_missing_value_in_a_step_with_weight_zero_is_not_needed() {
    let a = field(|_, _| [0.2, 0.0]);
    let b = field(|x, _| {
        if x >= 3000.0 {
            [f64::NAN; 2]
        } else {
            [0.4, 0.0]
        }
    });
    let series = CurrentSeries::new(vec![0.0, 100.0], vec![a, b]).expect("valid");
    let p = [3500.0, 1000.0, -10.0];
    assert_eq!(series.at(p, 0.0), Ok([0.2, 0.0]));
    assert_eq!(series.at(p, 50.0), Err(Missing::NoData));
}

#[test]
fn eq_c4_c5_one_piece_by_hand() {
    // One piece of l = 1000 m along x at V = 1 m/s; u = 0.2 m/s at t = 0 rising to 0.6 m/s
    // at t = 1000 s (0.0004 m/s per s), v = 0.
    let series = CurrentSeries::new(
        vec![0.0, 1000.0],
        vec![field(|_, _| [0.2, 0.0]), field(|_, _| [0.6, 0.0])],
    )
    .expect("valid");
    let c = TimeCost::new(1.0, 1).expect("valid");
    let (a, b) = ([1000.0, 1000.0, -10.0], [2000.0, 1000.0, -10.0]);
    // Entered at t = 100 s: s1 = 1 + 0.24 = 1.24, τ1 = 806.4516… s; at t + τ1/2 = 503.2258… s
    // the current is 0.2 + 0.0004·503.2258… = 0.4012903…, s2 = 1.4012903…, τ = l/s2.
    let tau1: f64 = 1000.0 / 1.24;
    let s2 = 1.0 + 0.2 + 0.0004 * (100.0 + tau1 / 2.0);
    let [t] = c.segment_times_varying(&series, a, b, [100.0]);
    let t = t.expect("passable");
    assert!((t - 1000.0 / s2).abs() < 1e-9, "{t} vs {}", 1000.0 / s2);
    assert!((t - 713.6276).abs() < 1e-3, "{t}");
}

#[test]
fn eq_c4_c5_the_rule_is_second_order_in_time() {
    // A uniform current along the line, u(t) = u0 + k·t: the exact crossing time T of L solves
    // L = (V + u0)·T + k·T²/2 (ground speed V + u(t)). The rule's error falls as n⁻².
    let (u0, k, v, l) = (0.1, 0.0002, 1.0, 5000.0);
    let series = CurrentSeries::new(
        vec![0.0, 20_000.0],
        vec![
            field(|_, _| [u0, 0.0]),
            field(|_, _| [u0 + k * 20_000.0, 0.0]),
        ],
    )
    .expect("valid");
    let exact = (-(v + u0) + ((v + u0).powi(2) + 2.0 * k * l).sqrt()) / k;
    let error = |n: usize| {
        let c = TimeCost::new(v, n).expect("valid");
        let [t] =
            c.segment_times_varying(&series, [500.0, 2000.0, 0.0], [5500.0, 2000.0, 0.0], [0.0]);
        (t.expect("passable") - exact).abs()
    };
    let (e1, e2, e4) = (error(1), error(2), error(4));
    let e8 = error(8);
    assert!(e1 > 0.0 && e8 < 5.0, "{e1} {e8}");
    // Halving the pieces divides the error by about 4 (n⁻²).
    for (coarse, fine) in [(e2, e4), (e4, e8)] {
        assert!((coarse / fine - 4.0).abs() < 0.5, "{e1} {e2} {e4} {e8}");
    }
}

#[test]
fn eq_c4_a_piece_outside_the_steps_is_refused_and_names_the_piece() {
    let series = CurrentSeries::new(
        vec![0.0, 2500.0],
        vec![field(|_, _| [0.0, 0.0]), field(|_, _| [0.0, 0.0])],
    )
    .expect("valid");
    let c = TimeCost::new(1.0, 4).expect("valid");
    let (a, b) = ([1000.0, 1000.0, -10.0], [3000.0, 1000.0, -10.0]);
    // 2000 m at 1 m/s: pieces of 500 s; entered at 1600 s the third piece starts at 2600 s.
    let [early, late, before] = c.segment_times_varying(&series, a, b, [0.0, 1600.0, -1.0]);
    assert!((early.expect("inside") - 2000.0).abs() < 1e-9);
    assert_eq!(late, Err(Impassable::OutsideTime { piece: 2 }));
    assert_eq!(before, Err(Impassable::OutsideTime { piece: 0 }));
    // The corrector step too: entered at 2300 s, t + τ1/2 = 2550 s.
    let one = TimeCost::new(1.0, 1).expect("valid");
    let [t] = one.segment_times_varying(
        &series,
        [1000.0, 1000.0, -10.0],
        [1500.0, 1000.0, -10.0],
        [2300.0],
    );
    assert_eq!(t, Err(Impassable::OutsideTime { piece: 0 }));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn eq_c6_a_series_constant_in_time_gives_c2_bit_for_bit(
        u in -0.8..0.8f64, v in -0.8..0.8f64, gx in -0.0001..0.0001f64,
        ax in 0.0..7000.0f64, ay in 0.0..4000.0f64, bx in 0.0..7000.0f64, by in 0.0..4000.0f64,
        clock in 0.0..5000.0f64, n in 1usize..7,
    ) {
        let f = field(|x, y| [u + gx * x, v - gx * y]);
        let series = CurrentSeries::new(vec![-10.0, 1e6], vec![f.clone(), f.clone()]).expect("valid");
        let c = TimeCost::new(1.0, n).expect("valid");
        let (a, b) = ([ax, ay, -15.0], [bx, by, -40.0]);
        let frozen = c.segment_time(&f, a, b);
        let [timed] = c.segment_times_varying(&series, a, b, [clock]);
        prop_assert_eq!(frozen, timed);
    }
}

#[test]
fn the_earliest_arrival_is_the_best_of_every_path_timed_forward() {
    for limits in [
        VehicleLimits::NONE,
        VehicleLimits {
            max_heading_deg: Some(50.0),
            max_pitch_deg: Some(30.0),
            max_turn_deg: Some(40.0),
        },
    ] {
        for (mean, amplitude, period) in [
            (0.3, 0.4, 7200.0),
            (-0.2, 0.3, 9000.0),
            (0.0, 0.6, 20_000.0),
        ] {
            let series = tide(mean, amplitude, period, 900.0, 40_000.0);
            let sc = build(ridge(TimeObjective::varying(series, cost(1.0)), limits));
            assert!(sc.is_time_varying());
            let optimum = sc.optimum().expect("feasible");
            let fifo = sc.fifo().expect("a report");
            assert!(
                fifo.guaranteed(),
                "{mean} {amplitude} {period} {limits:?}: {fifo:?}"
            );
            assert!(fifo.moves_checked > 0);
            let brute = enumerate(&sc).expect("a path");
            assert!(
                (optimum.cost - brute).abs() <= 1e-9 * brute,
                "{limits:?} {} vs {brute}",
                optimum.cost
            );
            assert_eq!(sc.path_cost(&optimum.slots), Some(optimum.cost));
        }
    }
}

/// The same field frozen and as a series of two equal steps.
fn frozen_and_constant(limits: VehicleLimits) -> (Scenario, Scenario) {
    let f = field(|x, y| [0.35 - 0.00002 * x, 0.1 + 0.00003 * y]);
    let frozen = build(ridge(TimeObjective::frozen(f.clone(), cost(1.0)), limits));
    let series = CurrentSeries::new(vec![-600.0, 1e6], vec![f.clone(), f]).expect("valid");
    let timed = build(ridge(TimeObjective::varying(series, cost(1.0)), limits));
    (frozen, timed)
}

#[test]
fn a_series_constant_in_time_gives_the_frozen_optimum_and_runs_exactly() {
    for limits in [
        VehicleLimits::NONE,
        VehicleLimits {
            max_heading_deg: Some(60.0),
            max_pitch_deg: None,
            max_turn_deg: Some(45.0),
        },
    ] {
        let (frozen, timed) = frozen_and_constant(limits);
        assert!(timed.is_time_varying() && !frozen.is_time_varying());
        assert_eq!(frozen.optimum(), timed.optimum(), "{limits:?}");
        assert!(timed.fifo().expect("a report").guaranteed());
        for variant in ["basic", "improved", "as", "mmas"] {
            for dead_ends in [DeadEnds::Die, DeadEnds::Prune] {
                for heuristic in [Heuristic::Segment, Heuristic::Goal] {
                    let params = ColonyParams {
                        ants: 8,
                        iterations: 15,
                        dead_ends,
                        heuristic,
                        ..ColonyParams::default()
                    };
                    let algorithm = Algorithm::preset(variant).expect("preset");
                    let a = run(&frozen, &algorithm, &params, 3).expect("runs");
                    let b = run(&timed, &algorithm, &params, 3).expect("runs");
                    assert_eq!(a, b, "{variant} {dead_ends:?} {heuristic:?} {limits:?}");
                }
            }
        }
    }
}

#[test]
fn colonies_with_a_clock_report_forward_times_and_never_beat_the_earliest_arrival() {
    let series = tide(0.25, 0.5, 6000.0, 600.0, 40_000.0);
    for limits in [
        VehicleLimits::NONE,
        VehicleLimits {
            max_heading_deg: None,
            max_pitch_deg: None,
            max_turn_deg: Some(50.0),
        },
    ] {
        let sc = build(ridge(
            TimeObjective::varying(series.clone(), cost(1.0)),
            limits,
        ));
        let optimum = sc.optimum().expect("feasible").cost;
        assert!(sc.fifo().expect("a report").guaranteed());
        for variant in ["basic", "improved", "improved-literal", "as", "mmas"] {
            for dead_ends in [DeadEnds::Die, DeadEnds::Prune] {
                let params = ColonyParams {
                    ants: 10,
                    iterations: 20,
                    dead_ends,
                    ..ColonyParams::default()
                };
                let algorithm = Algorithm::preset(variant).expect("preset");
                for seed in [1, 2, 3] {
                    let record = run(&sc, &algorithm, &params, seed).expect("runs");
                    let best = record.best.as_ref().expect("a path");
                    // The reported cost is the path's time flown forward from the departure.
                    assert_eq!(sc.path_cost(&best.slots), Some(best.cost), "{variant}");
                    assert!(best.cost >= optimum, "{variant}: {} < {optimum}", best.cost);
                    for it in &record.iterations {
                        if let (Some(b), Some(i)) = (it.best_so_far, it.iteration_best) {
                            assert!(b >= optimum && i >= b);
                        }
                    }
                    let again = run(&sc, &algorithm, &params, seed).expect("runs");
                    assert_eq!(record, again, "{variant} deterministic");
                }
            }
        }
    }
}

#[test]
fn ants_that_would_run_past_the_last_step_die_and_are_counted() {
    // Steps end at 5 500 s; the straight route takes about 6 000 s at 1 m/s in still water, so
    // only paths the current carries fast enough arrive in time.
    let series = tide(0.3, 0.3, 4000.0, 500.0, 5500.0);
    let sc = build(ridge(
        TimeObjective::varying(series, cost(1.0)),
        VehicleLimits::NONE,
    ));
    let optimum = sc
        .optimum()
        .expect("a path arrives before the last step")
        .cost;
    assert!(optimum <= 5500.0);
    let mut dead = 0;
    for dead_ends in [DeadEnds::Die, DeadEnds::Prune] {
        let params = ColonyParams {
            ants: 10,
            iterations: 10,
            dead_ends,
            ..ColonyParams::default()
        };
        for variant in ["basic", "improved", "mmas"] {
            let record = run(
                &sc,
                &Algorithm::preset(variant).expect("preset"),
                &params,
                5,
            )
            .expect("runs");
            dead += record.dead_ants;
            let finished: u64 = record
                .iterations
                .iter()
                .map(|i| u64::from(i.ants_finished))
                .sum();
            assert!(
                finished + record.dead_ants <= 100,
                "{variant}: {finished} + {}",
                record.dead_ants
            );
            if let Some(best) = &record.best {
                assert!(best.cost >= optimum && best.cost <= 5500.0);
            }
        }
    }
    assert!(dead > 0, "some ants run past the last step");
    // Steps that end before any path can arrive: no optimum.
    let short = tide(0.0, 0.0, 4000.0, 500.0, 2000.0);
    let sc = build(ridge(
        TimeObjective::varying(short, cost(1.0)),
        VehicleLimits::NONE,
    ));
    assert!(sc.optimum().is_none());
}

#[test]
fn a_current_that_turns_within_minutes_is_reported_as_not_fifo() {
    // A strong current along the line that reverses every 600 s: a later start can catch the
    // following current and arrive earlier, so the labels are not guaranteed.
    let series = tide(0.0, 0.9, 1200.0, 150.0, 20_000.0);
    let sc = build(ridge(
        TimeObjective::varying(series, cost(1.0)),
        VehicleLimits::NONE,
    ));
    let fifo = sc.fifo().expect("a report");
    assert!(!fifo.guaranteed(), "{fifo:?}");
    assert!(
        fifo.earlier_arrivals > 0 && fifo.worst_gain_s > 0.0,
        "{fifo:?}"
    );
    // A frozen field has no report.
    let (frozen, _) = frozen_and_constant(VehicleLimits::NONE);
    assert!(frozen.fifo().is_none());
}

/// A [`PathTimer`] starts each trail where it parts from the last one timed: over every path of
/// a small scenario (neighbours share prefixes of every length, some run out of steps and are
/// impassable) its times are [`Scenario::path_time`]'s bit for bit.
#[test]
fn a_path_timer_reusing_shared_prefixes_times_as_path_time_does() {
    // Steps end early enough that the slowest paths run past the last one (None).
    let series = tide(0.3, 0.5, 7200.0, 900.0, 6_600.0);
    let sc = build(ridge(
        TimeObjective::varying(series, cost(1.0)),
        VehicleLimits::NONE,
    ));
    let mut all = Vec::new();
    for_each_path(&sc, &mut |slots| all.push(slots.to_vec()));
    assert!(all.len() > 100, "{} paths", all.len());
    let mut timer = PathTimer::default();
    let (mut timed, mut impassable) = (0, 0);
    // Forward, then in reverse and interleaved, so that prefixes part at every plane.
    let order: Vec<usize> = (0..all.len())
        .chain((0..all.len()).rev())
        .chain((0..all.len()).step_by(7))
        .collect();
    for k in order {
        let expected = sc.path_time(&all[k]);
        let got = sc.path_time_with(&mut timer, &all[k]);
        assert_eq!(
            expected.map(f64::to_bits),
            got.map(f64::to_bits),
            "{:?}",
            all[k]
        );
        match expected {
            Some(_) => timed += 1,
            None => impassable += 1,
        }
    }
    assert!(
        timed > 0 && impassable > 0,
        "{timed} timed, {impassable} impassable"
    );
}
