//! Tests of the sea environment through the engine's public API: optimum against brute force,
//! fast allowed sets against the direct test, map coordinates against the original grid, bad
//! input, and colonies on the real example.

use acs3d_engine::terrain::GeoGrid;
use acs3d_engine::{ScenarioSpec, SeaSpec, VehicleLimits};

mod common;

use common::{brute_force, ridge_geo, ridge_spec};

fn limits(heading: Option<f64>, pitch: Option<f64>) -> VehicleLimits {
    VehicleLimits {
        max_heading_deg: heading,
        max_pitch_deg: pitch,
        max_turn_deg: None,
    }
}

#[test]
fn sea_optimum_equals_brute_force_on_square_and_non_square_cells() {
    let mut feasible = 0;
    for (dx, dy) in [(1000.0, 1000.0), (1000.0, 600.0), (700.0, 1300.0)] {
        for lim in [
            limits(None, None),
            limits(Some(40.0), Some(4.0)),
            limits(Some(20.0), Some(1.5)),
            limits(Some(60.0), None),
        ] {
            let sc = ScenarioSpec::Sea(ridge_spec(dx, dy, lim))
                .build()
                .expect("builds");
            assert!(sc.planes() >= 4, "{}", sc.planes());
            let brute = brute_force(&sc, 0, sc.start_slot());
            let found = sc.optimum();
            assert_eq!(found.is_some(), brute.is_some(), "{dx} × {dy} {lim:?}");
            if let (Some(path), Some(brute)) = (found, brute) {
                feasible += 1;
                assert!((path.cost - brute).abs() < 1e-9, "{} vs {brute}", path.cost);
                assert_eq!(sc.path_cost(&path.slots), Some(path.cost));
            }
        }
    }
    assert!(feasible >= 6, "only {feasible} feasible cases");
}

#[test]
fn sea_allowed_sets_match_the_direct_test_of_every_target() {
    for (dx, dy, lim) in [
        (1000.0, 1000.0, limits(None, None)),
        (1000.0, 600.0, limits(Some(30.0), Some(10.0))),
    ] {
        let sc = ScenarioSpec::Sea(ridge_spec(dx, dy, lim)).build().unwrap();
        let env = sc.environment();
        for a in 0..sc.segments() {
            for from in (0..sc.slots()).filter(|&s| sc.is_active(a, s)) {
                for to in 0..sc.slots() {
                    let direct = sc.is_active(a + 1, to)
                        && env.segment_allowed(a, sc.grid_index(from), sc.grid_index(to));
                    assert_eq!(sc.allowed(a, from, to), direct, "plane {a} {from} → {to}");
                }
            }
        }
    }
}

#[test]
fn sea_nodes_are_never_on_land_nodata_or_above_the_surface() {
    let sc = ScenarioSpec::Sea(ridge_spec(1000.0, 1000.0, limits(None, None)))
        .build()
        .unwrap();
    let geo = ridge_geo(1000.0, 1000.0);
    let (mut active, mut inactive) = (0, 0);
    for plane in 1..sc.segments() {
        for slot in 0..sc.slots() {
            let [east, north, elevation] = sc.map_position(plane, slot);
            let seabed = file_elevation_or_none(&geo, east, north);
            let free = seabed.is_some_and(|s| elevation < 0.0 && elevation - s >= 3.0);
            assert_eq!(
                sc.is_active(plane, slot),
                free,
                "{east} {north} {elevation}"
            );
            if free {
                active += 1;
            } else {
                inactive += 1;
            }
        }
    }
    assert!(active > 0 && inactive > 0);
}

/// As [`file_elevation`], `None` outside the grid or with a NODATA corner.
fn file_elevation_or_none(geo: &GeoGrid, east: f64, north: f64) -> Option<f64> {
    let p = geo.placement;
    let (u, v) = ((east - p.west) / p.dx, (north - p.south) / p.dy);
    let (max_u, max_v) = ((geo.cols() - 1) as f64, (geo.rows() - 1) as f64);
    if !(0.0..=max_u).contains(&u) || !(0.0..=max_v).contains(&v) {
        return None;
    }
    let (i, j) = (
        (u.floor() as usize).min(geo.cols() - 2),
        (v.floor() as usize).min(geo.rows() - 2),
    );
    let at = |c: usize, row_from_south: usize| geo.value(geo.rows() - 1 - row_from_south, c);
    let (fu, fv) = (u - i as f64, v - j as f64);
    let south = at(i, j)? * (1.0 - fu) + at(i + 1, j)? * fu;
    let north = at(i, j + 1)? * (1.0 - fu) + at(i + 1, j + 1)? * fu;
    Some(south * (1.0 - fv) + north * fv)
}

/// Bilinear elevation straight from the file's values, with the documented degree→metre scale.
fn file_elevation(geo: &GeoGrid, east: f64, north: f64) -> f64 {
    let p = geo.placement;
    let (u, v) = ((east - p.west) / p.dx, (north - p.south) / p.dy);
    let (i, j) = (
        (u.floor() as usize).min(geo.cols() - 2),
        (v.floor() as usize).min(geo.rows() - 2),
    );
    let at = |c: usize, row_from_south: usize| {
        geo.value(geo.rows() - 1 - row_from_south, c)
            .expect("no NODATA in the shipped grid")
    };
    let (fu, fv) = (u - i as f64, v - j as f64);
    let south = at(i, j) * (1.0 - fu) + at(i + 1, j) * fu;
    let north = at(i, j + 1) * (1.0 - fu) + at(i + 1, j + 1) * fu;
    south * (1.0 - fv) + north * fv
}

/// The optimum in map coordinates keeps clearance_m from the original grid's bilinear surface,
/// by dense sampling computed from the file's values, and never passes over land. Pinned: the
/// environment finds the same optimum as the sea module's own layered search (149 838.745 m).
#[test]
fn salish_sea_optimum_in_map_coordinates_keeps_clearance_from_the_original_grid() {
    let spec = SeaSpec::salish_sea();
    let geo = spec.grid.clone();
    let sc = ScenarioSpec::Sea(spec).build().unwrap();
    let best = sc.optimum().expect("a route through the strait");
    assert_eq!(best.slots.len(), 62);
    assert!(
        (best.cost - 149.838_745).abs() < 1e-6,
        "optimum {:.9} km",
        best.cost
    );
    // Degrees to metres at the centre latitude, as documented (equirectangular).
    let p = geo.placement;
    let centre = p.south + 0.5 * (geo.rows() - 1) as f64 * p.dy;
    let per_degree = acs3d_engine::sea::EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let (mx, my) = (per_degree * centre.to_radians().cos(), per_degree);
    let points: Vec<[f64; 3]> = best
        .slots
        .iter()
        .enumerate()
        .map(|(plane, &slot)| sc.map_position(plane, slot as usize))
        .collect();
    let mut length_m = 0.0;
    for w in points.windows(2) {
        let d = [
            (w[1][0] - w[0][0]) * mx,
            (w[1][1] - w[0][1]) * my,
            w[1][2] - w[0][2],
        ];
        length_m += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        for s in 0..=400 {
            let t = s as f64 / 400.0;
            let q: Vec<f64> = (0..3).map(|d| w[0][d] + (w[1][d] - w[0][d]) * t).collect();
            let seabed = file_elevation(&geo, q[0], q[1]);
            assert!(
                seabed < 0.0 && q[2] < 0.0,
                "over land or above the surface at {q:?}"
            );
            assert!(
                q[2] - seabed >= 2.0 - 1e-9,
                "clearance lost at {q:?}: {seabed}"
            );
        }
    }
    assert!((length_m / 1000.0 - best.cost).abs() < 1e-6, "{length_m} m");
}

#[test]
fn sea_bad_input_names_what_is_wrong() {
    let base = || ridge_spec(1000.0, 1000.0, limits(None, None));
    let cases: Vec<(SeaSpec, &str)> = vec![
        (
            SeaSpec {
                limits: limits(Some(95.0), None),
                ..base()
            },
            "max_heading_deg",
        ),
        (
            {
                let mut s = base();
                s.frame.start.east = -5000.0;
                s
            },
            "outside the grid",
        ),
        (
            {
                let mut s = base();
                s.frame.goal.east = 2000.0;
                s.frame.goal.north = 0.0;
                s
            },
            "on land",
        ),
        (
            {
                let mut s = base();
                s.frame.depth_m = [200.0, 300.0];
                s
            },
            "depth_m",
        ),
        (
            {
                let mut s = base();
                s.frame.start.depth_m = 121.0;
                s
            },
            "not in the water column",
        ),
        (
            SeaSpec {
                limits: limits(None, Some(0.1)),
                ..base()
            },
            "max_pitch 0.1° allows",
        ),
    ];
    for (spec, needle) in cases {
        let err = ScenarioSpec::Sea(spec)
            .build()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_else(|| format!("{needle}: built"));
        assert!(err.contains(needle), "{needle}: {err}");
        assert!(!err.contains('\n'), "{err}");
    }
}

/// Every colony path on a limited sea scenario is feasible (allowed segment by segment under the
/// limits and the exact seabed test) and no shorter than the exact optimum.
#[test]
fn colony_paths_on_the_real_example_are_feasible_and_no_shorter_than_the_optimum() {
    use acs3d_engine::{Algorithm, ColonyParams, run};
    let sc = ScenarioSpec::Sea(SeaSpec::salish_sea()).build().unwrap();
    let optimum = sc.optimum().expect("feasible").cost;
    let env = sc.environment();
    let params = ColonyParams {
        ants: 10,
        iterations: 30,
        ..ColonyParams::default()
    };
    let mut checked = 0;
    for variant in ["basic", "improved"] {
        for seed in [3, 4] {
            let record = run(&sc, &Algorithm::preset(variant).unwrap(), &params, seed).unwrap();
            let Some(best) = record.best else { continue };
            checked += 1;
            assert_eq!(sc.path_cost(&best.slots), Some(best.cost));
            assert!(
                best.cost >= optimum - 1e-9,
                "{variant} {seed}: {}",
                best.cost
            );
            for (a, w) in best.slots.windows(2).enumerate() {
                let (from, to) = (sc.grid_index(w[0] as usize), sc.grid_index(w[1] as usize));
                assert!(
                    env.segment_allowed(a, from, to),
                    "{variant} {seed} plane {a}"
                );
            }
        }
    }
    assert!(checked >= 2, "only {checked} runs found a path");
}
