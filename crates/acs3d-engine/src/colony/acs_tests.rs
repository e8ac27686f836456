//! Tests of the ACS colony: joins (eq. (3.10)), the all-ants deposit (eq. (3.6)–(3.7)), η and τ0.

use super::*;
use crate::colony::{BetaMode, ColonyCaches, Heuristic};

#[test]
fn eq_3_9_local_update_moves_tau_towards_tau0() {
    assert!((local_rule(1.0, 0.1, 0.5) - 0.95).abs() < 1e-15);
    assert_eq!(local_rule(0.5, 0.3, 0.5), 0.5, "τ0 is a fixed point");
    assert_eq!(local_rule(2.0, 1.0, 0.25), 0.25, "μ = 1 resets to τ0");
}

#[test]
fn eq_3_5_global_update_evaporates_and_deposits() {
    assert!(
        (global_rule(1.0, 0.1, 0.0) - 0.9).abs() < 1e-15,
        "no deposit: evaporation only"
    );
    assert!((global_rule(1.0, 0.1, 1.0 / 20.0) - (0.9 + 0.005)).abs() < 1e-15);
}

fn colony_on<'a>(sc: &'a Scenario, sw: Switches, p: &'a ColonyParams) -> Acs<'a> {
    let optimum = sc.optimum().expect("feasible").cost;
    // Each colony gets its own caches: the tests of one colony see no other run's fills.
    let caches = Box::leak(Box::default());
    Acs::new(sc, caches, sw, p, optimum)
}

/// Cost of the moves of a trail between two planes, summed in start-to-goal order.
fn cost_between(sc: &Scenario, trail: &[u32], from_plane: usize, to_plane: usize) -> f64 {
    (from_plane..to_plane)
        .map(|a| sc.edge_cost(a, trail[a] as usize, trail[a + 1] as usize))
        .sum()
}

#[test]
fn eq_3_10_best_join_is_the_cheapest_prefix_plus_suffix_over_shared_nodes() {
    let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
    let params = ColonyParams {
        ants: 30,
        q0: 0.3,
        ..ColonyParams::default()
    };
    let mut colony = colony_on(&sc, Switches::IMPROVED, &params);
    let mut rng = UnitRng::new(11);
    let n = sc.segments();
    let mut joins_seen = 0;
    for it in 0..20 {
        colony.iterate(
            &mut rng,
            it,
            params.beta_at(BetaMode::Schedule, it as usize),
        );
        // Brute force over every forward × backward pair and every interior plane.
        let mut brute = f64::INFINITY;
        for f in colony.ants.iter().filter(|a| a.forward) {
            for b in colony.ants.iter().filter(|a| !a.forward) {
                for plane in 1..n {
                    let f_reached = plane <= f.steps;
                    let b_reached = n - plane <= b.steps;
                    if f_reached && b_reached && f.trail[plane] == b.trail[plane] {
                        let total = cost_between(&sc, &f.trail, 0, plane)
                            + cost_between(&sc, &b.trail, plane, n);
                        brute = brute.min(total);
                    }
                }
            }
        }
        let mut joined = Path {
            slots: vec![0; sc.planes()],
            cost: 0.0,
        };
        if colony.best_join(&mut joined) {
            joins_seen += 1;
            let recorded = colony
                .meetings
                .as_ref()
                .and_then(Meetings::best)
                .unwrap()
                .cost;
            assert!(
                (recorded - brute).abs() < 1e-9,
                "join {recorded} vs brute force {brute}"
            );
            assert_eq!(
                sc.path_cost(&joined.slots),
                Some(joined.cost),
                "the joined path is feasible"
            );
            assert!((joined.cost - brute).abs() < 1e-9);
        } else {
            assert!(brute.is_infinite());
        }
    }
    assert!(
        joins_seen > 10,
        "the trails meet in most iterations ({joins_seen})"
    );
}

#[test]
fn eq_3_6_3_7_all_ants_deposit_sums_1_over_l_of_each_ant_through_the_node() {
    let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
    let params = ColonyParams {
        ants: 8,
        rho: 0.2,
        ..ColonyParams::default()
    };
    let mut colony = colony_on(&sc, Switches::IMPROVED_LITERAL, &params);
    let mut rng = UnitRng::new(5);
    colony.iterate(&mut rng, 0, 4.0);
    for ant in colony.ants.iter_mut().filter(|a| a.alive) {
        ant.cost = path_cost_unchecked(&sc, &ant.trail);
    }
    let before = colony.tau.values().to_vec();
    let best = colony
        .ants
        .iter()
        .find(|a| a.alive)
        .map(|a| Path {
            slots: a.trail.clone(),
            cost: a.cost,
        })
        .unwrap();
    colony.global_update(&best);
    let slots = sc.slots();
    for plane in 1..sc.segments() {
        for slot in 0..slots {
            let deposit: f64 = colony
                .ants
                .iter()
                .filter(|a| a.alive && a.trail[plane] as usize == slot)
                .map(|a| 1.0 / a.cost)
                .sum();
            let expected = (1.0 - 0.2) * f64::from(before[plane * slots + slot]) + 0.2 * deposit;
            let got = f64::from(colony.tau.values()[plane * slots + slot]);
            // τ is stored in single precision.
            assert!(
                (got - expected).abs() <= 1e-6 * expected.max(1e-30),
                "plane {plane} slot {slot}"
            );
        }
    }
}

#[test]
fn eq_3_3_segment_heuristic_is_the_inverse_distance_and_goal_adds_the_rest() {
    let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
    let segment = ColonyParams::default();
    let colony = colony_on(&sc, Switches::BASIC, &segment);
    let (from, to) = (sc.start_slot(), sc.start_slot() + 3);
    let d = sc.distance(0, from, 1, to);
    assert!((eta(&sc, colony.p.heuristic, true, 0, from, to) - 1.0 / d).abs() < 1e-15);
    let goal = ColonyParams {
        heuristic: Heuristic::Goal,
        ..ColonyParams::default()
    };
    let colony = colony_on(&sc, Switches::BASIC, &goal);
    let rest = sc.distance(1, to, sc.segments(), sc.goal_slot());
    assert!((eta(&sc, colony.p.heuristic, true, 0, from, to) - 1.0 / (d + rest)).abs() < 1e-15);
}

#[test]
fn tau0_follows_the_acs_convention_from_a_greedy_path() {
    let sc = crate::builtin("paper-spheres").unwrap().build().unwrap();
    let p = ColonyParams::default();
    let colony = colony_on(&sc, Switches::BASIC, &p);
    // The greedy path on the sphere cube is no shorter than the optimum.
    let optimum = sc.optimum().unwrap().cost;
    let greedy_length = 1.0 / (colony.tau0 * sc.segments() as f64);
    assert!(greedy_length >= optimum - 1e-12);
    let fixed = ColonyParams {
        tau0: Some(0.125),
        ..ColonyParams::default()
    };
    assert_eq!(colony_on(&sc, Switches::BASIC, &fixed).tau0, 0.125);
}

/// The goal heuristic's exponents are shared by every run on a scenario and filled by whichever
/// run first visits a source: a run's record must be the same on a fresh scenario and on one
/// whose rows other runs (other β, t and seeds, other directions) have filled.
#[test]
fn a_goal_run_is_the_same_whatever_runs_filled_the_shared_exponents() {
    let spec = crate::builtin("paper-spheres").unwrap();
    let params = ColonyParams {
        ants: 10,
        iterations: 60,
        beta: 3.3,
        critical_t: 40,
        heuristic: Heuristic::Goal,
        ..ColonyParams::default()
    };
    let fresh = spec.build().unwrap();
    let optimum = fresh.optimum().expect("feasible").cost;
    let alone = Switches::IMPROVED.run(&fresh, &ColonyCaches::default(), &params, 5, optimum);
    let shared = ColonyCaches::default();
    for (seed, beta, critical_t) in [(1, 1.7, 60), (2, 5.2, 10)] {
        let other = ColonyParams {
            beta,
            critical_t,
            q0: 0.4,
            ..params.clone()
        };
        Switches::IMPROVED.run(&fresh, &shared, &other, seed, optimum);
    }
    assert!(shared.goal_exponents.filled_rows() > 0);
    let after_others = Switches::IMPROVED.run(&fresh, &shared, &params, 5, optimum);
    assert_eq!(alone.iterations, after_others.iterations);
    assert_eq!(alone.best, after_others.best);
}
