//! Tests of the sea graph: limit formulas, windows against brute force, the layered optimum.

use super::*;
use crate::sea::{CellUnits, FrameSpec, SeaPoint};
use crate::terrain::{GeoGrid, GridPlacement, SALISH_SEA_ASC, parse_esri_ascii_georeferenced};

#[test]
fn limits_allow_steps_exactly_at_the_heading_and_pitch_limits() {
    let limits = VehicleLimits::new(Some(45.0), Some(30.0)).unwrap();
    let tan30 = 30f64.to_radians().tan();
    assert!(limits.allows(1000.0, 1000.0, 0.0));
    assert!(!limits.allows(1000.0, 1000.1, 0.0));
    // |dz| ≤ √(dx² + dy²)·tan(pitch): the sideways step lengthens the allowed climb.
    let reach = 1000f64.hypot(600.0) * tan30;
    assert!(limits.allows(1000.0, 600.0, -reach));
    assert!(!limits.allows(1000.0, 600.0, -reach * (1.0 + 1e-6)));
    let unlimited = VehicleLimits::new(Some(90.0), None).unwrap();
    assert!(unlimited.allows(1.0, 1e9, 1e12));
    for bad in [0.0, -5.0, 90.5, f64::NAN] {
        let e = VehicleLimits::new(None, Some(bad)).unwrap_err();
        assert!(e.to_string().contains("max_pitch_deg"), "{e}");
    }
}

/// A 7 × 5 km metre grid with a ridge rising to 30 m below the surface across the middle.
fn ridge_grid() -> SeaGrid {
    let rows: Vec<Option<f64>> = (0..5)
        .flat_map(|_| {
            (0..8).map(|c| {
                Some(if c == 4 {
                    -30.0
                } else {
                    -120.0 - 5.0 * c as f64
                })
            })
        })
        .collect();
    let placement = GridPlacement {
        west: 0.0,
        south: 0.0,
        dx: 1000.0,
        dy: 1000.0,
    };
    SeaGrid::new(
        &GeoGrid::new(5, 8, rows, placement).unwrap(),
        CellUnits::Metres,
    )
    .unwrap()
}

fn ridge_frame(grid: &SeaGrid, spacing: f64) -> SeaFrame {
    let spec = FrameSpec {
        start: SeaPoint {
            east: 500.0,
            north: 2000.0,
            depth_m: 60.0,
        },
        goal: SeaPoint {
            east: 6500.0,
            north: 2100.0,
            depth_m: 80.0,
        },
        depth_m: [10.0, 100.0],
        level_m: 30.0,
        plane_spacing_m: Some(spacing),
        lateral_spacing_m: 400.0,
        corridor_m: 800.0,
        clearance_m: 3.0,
    };
    SeaFrame::new(grid, &spec).unwrap()
}

fn all_next_plane_nodes(graph: &SeaGraph, from: Slot) -> Vec<Slot> {
    let next = graph.plane_of(from) + 1;
    if next == graph.frame.planes() - 1 {
        return [Slot::Goal]
            .into_iter()
            .filter(|&to| graph.edge_allowed(from, to))
            .collect();
    }
    let mut out = Vec::new();
    for lateral in 0..graph.frame.laterals() {
        for level in 0..graph.frame.levels() {
            let to = Slot::Node {
                plane: next,
                lateral,
                level,
            };
            if graph.frame.node_free(graph.grid, next, lateral, level)
                && graph.edge_allowed(from, to)
            {
                out.push(to);
            }
        }
    }
    out
}

#[test]
fn windowed_candidates_equal_brute_force_over_the_whole_next_plane() {
    let grid = ridge_grid();
    let frame = ridge_frame(&grid, 1000.0);
    for (heading, pitch) in [
        (None, None),
        (Some(30.0), Some(10.0)),
        (Some(60.0), Some(3.0)),
        (Some(5.0), Some(45.0)),
    ] {
        let graph = SeaGraph {
            grid: &grid,
            frame: &frame,
            limits: VehicleLimits::new(heading, pitch).unwrap(),
        };
        let mut sources = vec![Slot::Start];
        for plane in 1..frame.planes() - 1 {
            for lateral in 0..frame.laterals() {
                for level in 0..frame.levels() {
                    sources.push(Slot::Node {
                        plane,
                        lateral,
                        level,
                    });
                }
            }
        }
        let mut total = 0;
        for from in sources {
            let windowed = graph.candidates(from);
            assert_eq!(
                windowed,
                all_next_plane_nodes(&graph, from),
                "{heading:?} {pitch:?} from {from:?}"
            );
            total += windowed.len();
        }
        assert!(total > 0);
    }
}

/// Every start→goal path by enumeration, for the optimum to be checked against.
fn brute_force_best(graph: &SeaGraph, from: Slot) -> Option<f64> {
    if from == Slot::Goal {
        return Some(0.0);
    }
    all_next_plane_nodes(graph, from)
        .into_iter()
        .filter_map(|to| {
            brute_force_best(graph, to)
                .map(|rest| rest + edge_length(graph.position(from), graph.position(to)))
        })
        .min_by(f64::total_cmp)
}

#[test]
fn layered_shortest_path_equals_brute_force_and_keeps_every_rule() {
    let grid = ridge_grid();
    let frame = ridge_frame(&grid, 2000.0);
    assert_eq!(frame.planes(), 5);
    for (heading, pitch) in [
        (None, None),
        (Some(40.0), Some(4.0)),
        (Some(20.0), Some(1.0)),
    ] {
        let graph = SeaGraph {
            grid: &grid,
            frame: &frame,
            limits: VehicleLimits::new(heading, pitch).unwrap(),
        };
        let brute = brute_force_best(&graph, Slot::Start);
        let found = graph.shortest_path();
        assert_eq!(found.is_some(), brute.is_some(), "{heading:?} {pitch:?}");
        if let (Some((cost, path)), Some(brute)) = (found, brute) {
            assert!((cost - brute).abs() < 1e-9, "{cost} vs {brute}");
            assert_eq!(path.first(), Some(&Slot::Start));
            assert_eq!(path.last(), Some(&Slot::Goal));
            let length: f64 = path
                .windows(2)
                .map(|w| edge_length(graph.position(w[0]), graph.position(w[1])))
                .sum();
            assert!((length - cost).abs() < 1e-9);
            assert!(path.windows(2).all(|w| graph.edge_allowed(w[0], w[1])));
        }
    }
    // 1° of pitch cannot climb the 20 m from 60 m to 80 m over 6 km? It can (105 m); 0.1° cannot.
    let steep = VehicleLimits::new(None, Some(0.1)).unwrap();
    let e = steep.check_reachable(&frame).unwrap_err();
    assert!(
        e.to_string().contains("max_pitch_deg") && e.to_string().contains("allows 10.5 m"),
        "{e}"
    );
    assert!(
        VehicleLimits::new(None, Some(1.0))
            .unwrap()
            .check_reachable(&frame)
            .is_ok()
    );
}

/// Bilinear elevation straight from the file's values (degrees → metres as documented).
fn file_seabed(geo: &GeoGrid, grid: &SeaGrid, x: f64, y: f64) -> f64 {
    let (dx, dy) = grid.spacing_m();
    let (u, v) = (x / dx, y / dy);
    let (i, j) = (
        (u.floor() as usize).min(geo.cols() - 2),
        (v.floor() as usize).min(geo.rows() - 2),
    );
    let at =
        |c: usize, row_from_south: usize| geo.value(geo.rows() - 1 - row_from_south, c).unwrap();
    let (fu, fv) = (u - i as f64, v - j as f64);
    let south = at(i, j) * (1.0 - fu) + at(i + 1, j) * fu;
    let north = at(i, j + 1) * (1.0 - fu) + at(i + 1, j + 1) * fu;
    south * (1.0 - fv) + north * fv
}

/// The real example: from the Pacific off Vancouver Island into the Strait of Juan de Fuca and
/// along it to its east end, under 45° heading and 30° pitch limits. The straight line crosses
/// the island's south coast; the optimum threads the strait, keeps clearance from the original
/// grid (dense independent sampling) and never passes over land.
#[test]
fn salish_sea_optimum_threads_the_straits_and_keeps_clearance() {
    let geo = parse_esri_ascii_georeferenced(SALISH_SEA_ASC).unwrap();
    let p = geo.placement;
    let grid = SeaGrid::new(&geo, CellUnits::Degrees).unwrap();
    let at = |col: f64, row: f64, depth_m: f64| SeaPoint {
        east: p.west + col * p.dx,
        north: p.south + row * p.dy,
        depth_m,
    };
    let spec = FrameSpec {
        start: at(2.0, 19.0, 20.0),
        goal: at(62.0, 12.0, 20.0),
        depth_m: [5.0, 65.0],
        level_m: 20.0,
        plane_spacing_m: None,
        lateral_spacing_m: 1000.0,
        corridor_m: 30_000.0,
        clearance_m: 2.0,
    };
    let frame = SeaFrame::new(&grid, &spec).unwrap();
    let graph = SeaGraph {
        grid: &grid,
        frame: &frame,
        limits: VehicleLimits::new(Some(45.0), Some(30.0)).unwrap(),
    };
    assert!(!frame.segment_clear(&grid, frame.start(), frame.goal()));
    let (cost, path) = graph.shortest_path().expect("a route into the strait");
    let straight = edge_length(frame.start(), frame.goal());
    assert!(cost > straight, "{cost} vs straight {straight}");
    let points: Vec<[f64; 3]> = path.iter().map(|&s| graph.position(s)).collect();
    for w in points.windows(2) {
        for k in 0..=200 {
            let t = k as f64 / 200.0;
            let q: Vec<f64> = (0..3).map(|d| w[0][d] + (w[1][d] - w[0][d]) * t).collect();
            let seabed = file_seabed(&geo, &grid, q[0], q[1]);
            assert!(seabed < 0.0, "over land at {q:?}");
            assert!(
                q[2] - seabed >= 2.0 - 1e-9,
                "clearance lost at {q:?}: seabed {seabed}"
            );
        }
    }
    // Pinned so that a change in the geometry shows: the optimum's length in metres.
    assert_eq!(path.len(), 62);
    assert!(
        (cost - 149_838.745).abs() < 1e-3,
        "optimum {cost:.6} m, straight {straight:.6} m"
    );
}
