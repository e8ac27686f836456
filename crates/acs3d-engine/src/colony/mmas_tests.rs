//! Tests of Ant System's and MAX–MIN Ant System's rules: each update by hand on a 3-plane graph,
//! the trail limits after every iteration, and the re-initialisation on a stagnating colony.

use super::*;
use crate::colony::ant_system::as_update;
use crate::colony::proportional::{deposit_rule, evaporation_rule};
use crate::{ScenarioSpec, SphereSpec, VehicleLimits};
use proptest::prelude::*;

/// Three planes (start, one interior plane of 3 × 3 nodes, goal), no obstacle.
fn three_planes() -> Scenario {
    ScenarioSpec::Spheres(SphereSpec {
        name: "three-planes".into(),
        half_width: 1.0,
        divisions: 2,
        length: 2.0,
        segments: 2,
        spheres: vec![],
        margin: 0.0,
        start: (1, 1),
        goal: (1, 1),
        step_limit: None,
        limits: VehicleLimits::NONE,
    })
    .build()
    .expect("a 3-plane scenario")
}

fn caches() -> &'static ColonyCaches {
    Box::leak(Box::default())
}

/// τ of every allowed edge, with the edge's (segment, from, to).
fn allowed_edges(sc: &Scenario, taus: &[f64]) -> Vec<((usize, usize, usize), f64)> {
    let mut out = Vec::new();
    for a in 0..sc.segments() {
        for from in 0..sc.slots() {
            let mask = sc.forward_mask(a, from);
            for_each_in_window(sc.forward_window(a, from), sc.grid().1, |position, to| {
                if mask[position] == 1 {
                    let tau = taus[sc.forward_offset(a, from) + position];
                    out.push(((a, from, to), tau));
                }
            });
        }
    }
    out
}

fn on(slots: &[u32], (a, from, to): (usize, usize, usize)) -> bool {
    slots[a] as usize == from && slots[a + 1] as usize == to
}

#[test]
fn mmas_tau_max_is_1_over_rho_l_best() {
    // Stützle & Hoos 2000 eq. (9) / ACOTSP trail_max: ρ = 0.1, L = 20 → 0.5.
    assert!((tau_max_rule(0.1, 20.0) - 0.5).abs() < 1e-15);
}

#[test]
fn mmas_tau_min_is_tau_max_times_1_minus_p_x_over_p_x_a() {
    // p_x = 0.9^(1/2) with n = 2 decisions, a = 2.
    let p_x = 0.9f64.sqrt();
    let expected = 0.5 * (1.0 - p_x) / (p_x * 2.0);
    assert!(expected < 0.5);
    assert!((tau_min_rule(0.5, 0.9, 2, 2.0) - expected).abs() < 1e-15);
    // A p_best so small that the formula passes τmax is capped at τmax.
    assert_eq!(tau_min_rule(0.5, 1e-12, 1, 1.0), 0.5);
}

#[test]
fn mmas_u_gb_schedule_is_acotsps_25_5_3_2_1() {
    let at = |i| u_gb_schedule(i);
    assert_eq!((at(0), at(24), at(25), at(74), at(75)), (25, 25, 5, 5, 3));
    assert_eq!(
        (at(124), at(125), at(249), at(250), at(10_000)),
        (3, 2, 2, 1, 1)
    );
}

#[test]
fn mmas_restart_needs_low_branching_and_a_long_wait() {
    assert!(stagnates(1.0, 1.00001, 251, 250));
    assert!(
        !stagnates(1.0, 1.00001, 250, 250),
        "the wait is strict (> 250)"
    );
    assert!(!stagnates(1.5, 1.00001, 1_000, 250), "branching still high");
}

#[test]
fn as_update_on_three_planes_is_evaporation_then_1_over_l_of_every_ant() {
    let sc = three_planes();
    let p = ColonyParams {
        ants: 5,
        rho: 0.3,
        ..ColonyParams::default()
    };
    let tau0 = 0.125;
    let mut colony = Proportional::new(&sc, caches(), &p, tau0);
    let mut rng = UnitRng::new(3);
    colony.construct(&mut rng);
    as_update(&mut colony, p.rho);
    let edges = allowed_edges(&sc, &colony.effective());
    assert_eq!(edges.len(), 9 + 9, "start → 9 nodes → goal");
    for (edge, tau) in edges {
        // τ = (1 − ρ)·τ0 + Σ_k 1/L_k over the ants k through the edge.
        let mut expected = evaporation_rule(tau0, p.rho);
        for ant in colony.ants.iter().filter(|ant| on(&ant.slots, edge)) {
            expected = deposit_rule(expected, ant.cost);
        }
        assert!(
            (tau - expected).abs() < 1e-6 * expected,
            "{edge:?}: {tau} vs {expected}"
        );
    }
}

#[test]
fn mmas_update_on_three_planes_deposits_the_iteration_best_and_clamps() {
    let sc = three_planes();
    let p = ColonyParams {
        ants: 4,
        rho: 0.2,
        p_best: 0.9,
        ..ColonyParams::default()
    };
    // A long greedy path, so that τ starts low and the deposit stays below τmax.
    let greedy = 20.0;
    let mut state = MmasState::new(&sc, &p, greedy);
    let tau_init = state.tau_max;
    assert!((tau_init - 1.0 / (0.2 * greedy)).abs() < 1e-12);
    let mut colony = Proportional::new(&sc, caches(), &p, tau_init);
    colony.floor = state.tau_min;
    let mut rng = UnitRng::new(5);
    let summary = colony.construct(&mut rng);
    let ib = colony.improves(&summary, None).expect("an ant finished");
    state.update(&sc, &mut colony, 0, Some(ib.clone()));
    // Iteration 1 is not a multiple of u_gb = 25: the iteration-best deposits. The best-so-far
    // is that ant, so τmax = 1/(ρ·L_ib) and τmin from p_best with n = 2 and a = half the mean
    // candidates per decision, (9 + 1) / 2 / 2.
    let tau_max = 1.0 / (0.2 * ib.cost);
    let tau_min = tau_min_rule(tau_max, 0.9, 2, 2.5);
    assert_eq!(half_mean_candidates(&sc), 2.5);
    assert!(
        tau_min < evaporation_rule(tau_init, 0.2),
        "no edge is clamped up: a real test"
    );
    assert!((state.tau_max - tau_max).abs() < 1e-12 && (state.tau_min - tau_min).abs() < 1e-12);
    for (edge, tau) in allowed_edges(&sc, &colony.effective()) {
        let mut expected = evaporation_rule(tau_init, 0.2);
        if on(&ib.slots, edge) {
            expected = deposit_rule(expected, ib.cost);
        }
        let expected = expected.clamp(tau_min, tau_max);
        assert!(
            (tau - expected).abs() < 1e-6 * expected,
            "{edge:?}: {tau} vs {expected}"
        );
    }
}

/// A fixed path through the middle of the 3-plane graph.
fn middle_path(sc: &Scenario) -> Vec<u32> {
    let middle = sc.start_slot() as u32;
    vec![middle, middle, sc.goal_slot() as u32]
}

fn drive(improving: bool) -> usize {
    let sc = three_planes();
    let p = ColonyParams {
        ants: 1,
        rho: 0.5,
        // With 2 decisions the default p_best 0.05 puts τmin at τmax: no trail could converge.
        p_best: 0.9,
        restart_wait: 20,
        ..ColonyParams::default()
    };
    let mut state = MmasState::new(&sc, &p, 2.0);
    let mut colony = Proportional::new(&sc, caches(), &p, state.tau_max);
    let slots = middle_path(&sc);
    for it in 0..3 * BRANCHING_EVERY {
        // The same path every iteration: the trails converge on it. An improving colony finds
        // it ever shorter (the rule reads only the cost), a stagnating one never again.
        let cost = if improving {
            2.0 - it as f64 * 1e-4
        } else {
            2.0
        };
        let path = Path {
            slots: slots.clone(),
            cost,
        };
        state.update(&sc, &mut colony, it, Some(path));
    }
    state.restarts
}

#[test]
fn mmas_reinitialises_a_stagnating_colony_and_not_an_improving_one() {
    // Converged on one path: λ-branching 1 < 1.00001 at every check (iterations 100, 200, 300);
    // the stagnating colony waited more than 20 iterations each time, the improving one never.
    assert_eq!(drive(false), 3);
    assert_eq!(drive(true), 0);
}

#[test]
fn mmas_restart_sets_every_trail_to_tau_max() {
    let sc = three_planes();
    let p = ColonyParams {
        ants: 1,
        rho: 0.5,
        // With 2 decisions the default p_best 0.05 puts τmin at τmax: no trail could converge.
        p_best: 0.9,
        restart_wait: 20,
        ..ColonyParams::default()
    };
    let mut state = MmasState::new(&sc, &p, 2.0);
    let mut colony = Proportional::new(&sc, caches(), &p, state.tau_max);
    let path = Path {
        slots: middle_path(&sc),
        cost: 2.0,
    };
    for it in 0..BRANCHING_EVERY {
        state.update(&sc, &mut colony, it, Some(path.clone()));
    }
    assert_eq!(state.restarts, 1);
    let tau_max = f64::from(state.tau_max as f32);
    assert!(colony.effective().iter().all(|&t| t == tau_max));
}

/// paper-spheres, built once for all the property tests of this file.
fn paper_spheres() -> &'static Scenario {
    static SPHERES: std::sync::OnceLock<Scenario> = std::sync::OnceLock::new();
    SPHERES.get_or_init(|| crate::builtin("paper-spheres").unwrap().build().unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn mmas_trails_stay_within_the_limits_after_every_iteration(
        seed in any::<u64>(),
        rho in 0.01..1.0f64,
        p_best in 0.001..0.9f64,
        alpha in 0.0..3.0f64,
        goal in any::<bool>(),
    ) {
        let sc = paper_spheres();
        let p = ColonyParams {
            ants: 5,
            rho,
            p_best,
            alpha,
            heuristic: if goal { crate::Heuristic::Goal } else { crate::Heuristic::Segment },
            ..ColonyParams::default()
        };
        let optimum = sc.optimum().unwrap().cost;
        let mut state = MmasState::new(sc, &p, greedy_length(sc, &p, optimum));
        let mut colony = Proportional::new(sc, caches(), &p, state.tau_max);
        colony.floor = state.tau_min;
        let mut rng = UnitRng::new(seed);
        for it in 0..15 {
            let summary = colony.construct(&mut rng);
            let ib = colony.improves(&summary, None);
            state.update(sc, &mut colony, it, ib);
            let (lo, hi) = (state.tau_min, state.tau_max);
            prop_assert!(lo <= hi);
            // f32 storage: within one f32 rounding of the limits.
            for tau in colony.effective() {
                prop_assert!(tau >= lo && tau <= hi * (1.0 + 1e-6), "τ = {} outside [{}, {}]", tau, lo, hi);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, .. ProptestConfig::default() })]

    /// The kept windows, powers and block sums change no draw: AS and MMAS build the same paths
    /// as a colony that weighs every move with one `powf` per candidate, through deposits,
    /// folds of the scale (large ρ), the clamp of a falling τmax and a restart.
    #[test]
    fn kept_windows_draw_what_weighing_every_move_draws(
        seed in any::<u64>(),
        rho in prop_oneof![0.01..0.2f64, 0.8..1.0f64],
        p_best in 0.001..0.9f64,
        alpha in prop_oneof![Just(1.0f64), 0.0..3.0f64],
        goal in any::<bool>(),
        mmas in any::<bool>(),
    ) {
        let sc = paper_spheres();
        let p = ColonyParams {
            ants: 6,
            rho,
            p_best,
            alpha,
            heuristic: if goal { crate::Heuristic::Goal } else { crate::Heuristic::Segment },
            ..ColonyParams::default()
        };
        let optimum = sc.optimum().unwrap().cost;
        let greedy = greedy_length(sc, &p, optimum);
        let mut states = [MmasState::new(sc, &p, greedy), MmasState::new(sc, &p, greedy)];
        let tau_init = if mmas { states[0].tau_max } else { 1.0 / (p.rho * greedy) };
        let mut kept = Proportional::new(sc, caches(), &p, tau_init);
        let mut reference = Proportional::new(sc, caches(), &p, tau_init);
        reference.weigh_every_move();
        let mut rngs = [UnitRng::new(seed), UnitRng::new(seed)];
        for it in 0..20 {
            for (k, colony) in [&mut kept, &mut reference].into_iter().enumerate() {
                if mmas && it == 0 {
                    colony.floor = states[k].tau_min;
                }
                let summary = colony.construct(&mut rngs[k]);
                if mmas {
                    let ib = colony.improves(&summary, None);
                    states[k].update(sc, colony, it, ib);
                    if it == 12 {
                        states[k].restart(colony, it + 1);
                    }
                } else {
                    as_update(colony, p.rho);
                }
            }
            for (a, b) in kept.ants.iter().zip(&reference.ants) {
                prop_assert_eq!(&a.slots, &b.slots, "iteration {}", it);
                prop_assert_eq!(a.cost.to_bits(), b.cost.to_bits());
                prop_assert_eq!(a.alive, b.alive);
            }
        }
    }
}
