//! Tests of colony/eta.rs: goal-heuristic η^β rows against `powf(eta, β)` on three scenarios.

use super::super::powers::EXPONENT_ROW_ERROR;
use super::*;
use crate::colony::UnitRng;
use crate::scenario::ScenarioSpec;

/// How the rows under test were filled.
#[derive(Clone, Copy, PartialEq)]
enum Filling {
    /// β steady from the start: rows of η^β from the costs.
    Steady,
    /// β on the schedule: rows of exponents, raised to β into the recent rows.
    Schedule,
    /// Rows of exponents (a first pass on the schedule) turned into η^β once β is steady.
    ScheduleThenSteady,
}

/// η^β of the goal heuristic's rows (docs/algorithm.md, reading 17) against `powf(eta, β)`
/// rounded to f32, over random sources of both directions and random β in [0, 12] (the
/// schedule (3.4) reaches 2β), as the weighing loop reads them: 0 off the mask, and
/// on it within one f32 unit in the last place for rows of η^β from costs, within
/// EXPONENT_ROW_ERROR·(1 + x) for rows from exponents, x = log2 of the row's largest η^β over
/// this one's. Returns the largest error seen (relative, divided by 1 + x for exponents).
fn goal_rows_match_powf_of_eta(sc: &Scenario, seed: u64, filling: Filling) -> f64 {
    let shared = SharedExponents::default();
    let mut cache = EtaCache::new(sc, &shared, Heuristic::Goal);
    let (segments, slots, nk) = (sc.segments(), sc.slots(), sc.grid().1);
    let (mut checked, mut worst) = (0, 0.0f64);
    let passes: &[bool] = match filling {
        Filling::Steady => &[true],
        Filling::Schedule => &[false],
        Filling::ScheduleThenSteady => &[false, true],
    };
    for &steady in passes {
        let mut rng = UnitRng::new(seed);
        let mut rows = 0;
        for _ in 0..20_000 {
            if rows == 150 {
                break;
            }
            let forward = rng.unit() < 0.5;
            let a = ((rng.unit() * segments as f64) as usize).min(segments - 1);
            let from = ((rng.unit() * slots as f64) as usize).min(slots - 1);
            let (window, mask) = if forward {
                (sc.forward_window(a, from), sc.forward_mask(a, from))
            } else {
                (sc.backward_window(a, from), sc.backward_mask(a, from))
            };
            if window.is_empty() {
                continue;
            }
            rows += 1;
            // β = 0 once in a while: η^0 = 1 on the mask, even for infinite costs.
            let beta = if rows % 25 == 0 {
                0.0
            } else {
                12.0 * rng.unit()
            };
            // The second pass raises each row to a β of its own, as a steady β would.
            let beta = if steady && filling == Filling::ScheduleThenSteady {
                beta * 0.5
            } else {
                beta
            };
            cache.refresh(sc, beta, steady);
            let mv = Move {
                forward,
                a,
                from,
                window,
                mask,
            };
            let row = cache.source_row(sc, &mv, beta);
            assert_eq!(
                matches!(row, EtaRow::Recent(..)),
                !steady,
                "η^β comes from the recent rows exactly while β is not steady"
            );
            let len = window.area();
            let weights = cache.row_entries(row, 0, len).to_vec();
            assert_eq!(
                cache.source_row(sc, &mv, beta),
                row,
                "a second visit with the same β reads the same row"
            );
            assert_eq!(cache.row_entries(row, 0, len), &weights[..]);
            let mut expected = vec![0.0; len];
            for_each_in_window(window, nk, |position, to| {
                if mask[position] != 0 {
                    expected[position] =
                        pow(eta(sc, Heuristic::Goal, forward, a, from, to), beta) as Weight;
                }
            });
            let largest = expected.iter().copied().fold(0.0, Weight::max);
            for position in 0..len {
                let (got, expected) = (weights[position], expected[position]);
                let at = format!("{forward} {a} {from} @{position}, β {beta}");
                assert!(!got.is_nan(), "{at}");
                if expected == 0.0 || !expected.is_normal() {
                    assert_eq!(got, expected, "{at}");
                    continue;
                }
                let error = (f64::from(got) / f64::from(expected) - 1.0).abs();
                if filling == Filling::Steady {
                    assert!(error <= f64::from(Weight::EPSILON), "{at}: {error:e}");
                    worst = worst.max(error);
                } else {
                    let x = (f64::from(largest) / f64::from(expected)).log2();
                    let error = error / (1.0 + x);
                    assert!(error <= EXPONENT_ROW_ERROR, "{at}: {error:e}, x {x}");
                    worst = worst.max(error);
                }
                checked += 1;
            }
        }
        assert_eq!(rows, 150);
    }
    assert!(checked > 1000, "{checked} entries");
    worst
}

fn goal_rows_match_powf_in_every_filling(sc: &Scenario, seed: u64, name: &str) {
    for filling in [
        Filling::Steady,
        Filling::Schedule,
        Filling::ScheduleThenSteady,
    ] {
        let worst = goal_rows_match_powf_of_eta(sc, seed, filling);
        eprintln!("{name}: largest error {worst:e}");
    }
}

#[test]
fn goal_eta_power_rows_match_powf_on_the_uniform_grids() {
    for name in ["paper-spheres", "paper-seabed"] {
        let sc = crate::builtin(name).unwrap().build().unwrap();
        goal_rows_match_powf_in_every_filling(&sc, 17, name);
    }
}

#[test]
fn goal_eta_power_rows_match_powf_on_a_sea_grid_without_offset_table() {
    let sc = ScenarioSpec::Sea(crate::env::sea::SeaSpec::salish_sea())
        .build()
        .unwrap();
    assert!(sc.offset_lengths().is_none(), "the general path is tested");
    goal_rows_match_powf_in_every_filling(&sc, 18, "salish");
}

#[test]
fn the_memory_estimate_counts_a_shared_exponent_cell_at_its_size() {
    assert!(
        std::mem::size_of::<std::sync::OnceLock<super::super::exponents::ExponentRow>>() as u64
            <= crate::budget::SHARED_EXPONENT_CELL
    );
}
