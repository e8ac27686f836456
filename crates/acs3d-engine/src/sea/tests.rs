//! Tests of the sea-level seabed: exact tests against dense sampling, the frame, bad input.

use proptest::prelude::*;

use super::*;
use crate::terrain::{GeoGrid, GridPlacement, SALISH_SEA_ASC, parse_esri_ascii_georeferenced};

/// A metre grid from south-first rows (`rows_from_south[j][i]`), NaN = NODATA.
fn metre_grid(rows_from_south: &[Vec<f64>], dx: f64, dy: f64) -> SeaGrid {
    let rows = rows_from_south.len();
    let cols = rows_from_south[0].len();
    let values = rows_from_south
        .iter()
        .rev()
        .flat_map(|row| row.iter().map(|&v| (!v.is_nan()).then_some(v)))
        .collect();
    let placement = GridPlacement {
        west: 1000.0,
        south: -500.0,
        dx,
        dy,
    };
    let geo = GeoGrid::new(rows, cols, values, placement).expect("valid grid");
    SeaGrid::new(&geo, CellUnits::Metres).expect("valid sea grid")
}

/// Bilinear value computed independently of `SeaGrid::seabed` (straight from the corner values).
fn reference_seabed(rows: &[Vec<f64>], dx: f64, dy: f64, x: f64, y: f64) -> f64 {
    let (u, v) = (x / dx, y / dy);
    let i = (u.floor() as usize).min(rows[0].len() - 2);
    let j = (v.floor() as usize).min(rows.len() - 2);
    let (fu, fv) = (u - i as f64, v - j as f64);
    let lower = rows[j][i] + (rows[j][i + 1] - rows[j][i]) * fu;
    let upper = rows[j + 1][i] + (rows[j + 1][i + 1] - rows[j + 1][i]) * fu;
    lower + (upper - lower) * fv
}

fn grid_strategy() -> impl Strategy<Value = (Vec<Vec<f64>>, f64, f64)> {
    (2usize..6, 2usize..6, prop_oneof![Just(false), Just(true)]).prop_flat_map(
        |(cols, rows, square)| {
            (
                prop::collection::vec(prop::collection::vec(-120.0f64..15.0, cols), rows),
                100.0f64..3000.0,
                if square {
                    Just(None).boxed()
                } else {
                    (0.3f64..3.0).prop_map(Some).boxed()
                },
            )
                .prop_map(|(values, dx, ratio)| (values, dx, ratio.map_or(dx, |r| dx * r)))
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// The exact segment test agrees with dense independent sampling of the bilinear seabed,
    /// within the sampling resolution bound (square and non-square cells).
    #[test]
    fn exact_segment_test_matches_dense_sampling(
        (rows, dx, dy) in grid_strategy(),
        ends in prop::array::uniform6(0.0f64..1.0),
        clearance in 0.0f64..20.0,
    ) {
        let grid = metre_grid(&rows, dx, dy);
        let (w, h) = grid.extent_m();
        let a = [ends[0] * w, ends[1] * h, -0.5 - ends[2] * 130.0];
        let b = [ends[3] * w, ends[4] * h, -0.5 - ends[5] * 130.0];
        let samples = 4000;
        let margin = |t: f64| {
            let (x, y, z) = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t);
            z - reference_seabed(&rows, dx, dy, x, y) - clearance
        };
        let sampled_min = (0..=samples).map(|k| margin(k as f64 / samples as f64)).fold(f64::INFINITY, f64::min);
        // |d margin / dt| ≤ |dz| + (steepest cell slope) · horizontal length.
        let steepest = rows.iter().flatten().fold(0.0f64, |m, &v| m.max(v.abs())) * 2.0 * (1.0 / dx + 1.0 / dy);
        let horizontal = (b[0] - a[0]).hypot(b[1] - a[1]);
        let bound = ((b[2] - a[2]).abs() + steepest * horizontal) / (2.0 * samples as f64) + 1e-9;
        if grid.segment_clear(a, b, clearance) {
            prop_assert!(sampled_min >= -1e-9, "clear, yet a sample has margin {sampled_min}");
        } else {
            prop_assert!(sampled_min < bound, "blocked, yet every sample keeps {sampled_min} > {bound}");
        }
        // A point is free exactly when its own margin is non-negative (up to rounding).
        let own = margin(0.0);
        if own.abs() > 1e-9 {
            prop_assert_eq!(grid.point_free(a, clearance), own > 0.0);
        }
    }
}

#[test]
fn nodata_cells_are_never_entered() {
    let nan = f64::NAN;
    let rows = vec![
        vec![-100.0, -100.0, -100.0, -100.0],
        vec![-100.0, -100.0, -100.0, -100.0],
        vec![-100.0, -100.0, nan, -100.0],
    ];
    let grid = metre_grid(&rows, 1000.0, 1000.0);
    // Row 0 stays in cells whose corners are all data.
    assert!(grid.segment_clear([0.0, 200.0, -10.0], [3000.0, 200.0, -10.0], 5.0));
    // y = 1500 m crosses the two cells whose corner (2, 2) is NODATA.
    assert!(!grid.segment_clear([0.0, 1500.0, -10.0], [3000.0, 1500.0, -10.0], 5.0));
    assert!(!grid.point_free([2500.0, 1500.0, -10.0], 0.0));
    assert_eq!(grid.seabed(2500.0, 1500.0), None);
    assert!(grid.point_free([2500.0, 500.0, -10.0], 0.0));
}

#[test]
fn land_and_the_surface_are_never_entered() {
    let rows = vec![vec![-50.0, 30.0], vec![-50.0, 30.0]];
    let grid = metre_grid(&rows, 1000.0, 1000.0);
    // The coastline (bilinear zero) runs at x = 625 m; the seabed is −10 m at x = 500 m.
    assert!(grid.point_free([100.0, 500.0, -5.0], 0.0));
    assert!(!grid.point_free([700.0, 500.0, -5.0], 0.0));
    assert!(!grid.segment_clear([100.0, 500.0, -5.0], [700.0, 500.0, -5.0], 0.0));
    assert!(
        !grid.point_free([100.0, 500.0, 0.0], 0.0),
        "the surface itself is not water"
    );
    assert!(!grid.segment_clear([100.0, 500.0, 0.0], [100.0, 600.0, -5.0], 0.0));
}

#[test]
fn degrees_become_metres_equirectangularly_at_the_centre_latitude() {
    let placement = GridPlacement {
        west: -124.0,
        south: 48.0,
        dx: 0.05,
        dy: 0.02,
    };
    let geo = GeoGrid::new(3, 2, vec![Some(-10.0); 6], placement).unwrap();
    let grid = SeaGrid::new(&geo, CellUnits::Degrees).unwrap();
    let per_degree = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let (dx_m, dy_m) = grid.spacing_m();
    // Rows at 48.00, 48.02, 48.04: the centre latitude is 48.02°.
    assert!((dx_m - 0.05 * per_degree * 48.02f64.to_radians().cos()).abs() < 1e-9);
    assert!((dy_m - 0.02 * per_degree).abs() < 1e-9);
    let (x, y) = grid.to_metres(-123.95, 48.04);
    assert!((x - dx_m).abs() < 1e-6 && (y - 2.0 * dy_m).abs() < 1e-6);
    let (east, north) = grid.to_map(x, y);
    assert!((east + 123.95).abs() < 1e-12 && (north - 48.04).abs() < 1e-12);
}

fn basin() -> SeaGrid {
    metre_grid(&vec![vec![-200.0; 6]; 5], 1000.0, 1000.0)
}

fn basin_spec() -> FrameSpec {
    FrameSpec {
        // Map coordinates: the grid's south-west cell centre is at (1000, −500).
        start: SeaPoint {
            east: 1500.0,
            north: 0.0,
            depth_m: 10.0,
        },
        goal: SeaPoint {
            east: 5500.0,
            north: 3000.0,
            depth_m: 20.0,
        },
        depth_m: [5.0, 100.0],
        level_m: 10.0,
        plane_spacing_m: None,
        lateral_spacing_m: 250.0,
        corridor_m: 1000.0,
        clearance_m: 5.0,
    }
}

#[test]
fn frame_planes_laterals_and_levels_follow_the_line() {
    let grid = basin();
    let frame = SeaFrame::new(&grid, &basin_spec()).unwrap();
    // Line length 5000 m, mean cell size 1000 m: 5 intervals of 1000 m.
    assert_eq!(frame.planes(), 6);
    assert!((frame.plane_spacing_m() - 1000.0).abs() < 1e-9);
    assert_eq!(frame.laterals(), 9);
    assert_eq!(frame.levels(), 10);
    assert_eq!(frame.depth_of_level(9), 95.0);
    let centre = 4;
    let first = frame.node_position(0, centre, 0);
    let last = frame.node_position(5, centre, 0);
    assert!(
        (first[0] - frame.start()[0]).abs() < 1e-9 && (first[1] - frame.start()[1]).abs() < 1e-9
    );
    assert!((last[0] - frame.goal()[0]).abs() < 1e-9 && (last[1] - frame.goal()[1]).abs() < 1e-9);
    // Round trip: a node's map coordinates locate back to its plane distance and offset.
    for (plane, lateral) in [(1, 0), (3, 8), (4, 5)] {
        let [x, y, z] = frame.node_position(plane, lateral, 3);
        assert_eq!(z, -35.0);
        let (east, north) = grid.to_map(x, y);
        let (along, offset) = frame.locate(&grid, east, north).unwrap();
        assert!((along - plane as f64 * 1000.0).abs() < 1e-6);
        assert!((offset - frame.offset_of_lateral(lateral)).abs() < 1e-6);
    }
    // Offsets are perpendicular to the line: lateral 0 and 8 of a plane are 2 km apart.
    let (l, r) = (frame.node_position(2, 0, 0), frame.node_position(2, 8, 0));
    assert!((edge_length(l, r) - 2000.0).abs() < 1e-6);
    assert!(frame.node_free(&grid, 2, 4, 9));
    // Plane 0, offset +1000 m lies at x = −100 m, west of the grid.
    assert!(
        !frame.node_free(&grid, 0, 8, 0),
        "this node lies outside the grid"
    );
    assert!(frame.segment_clear(&grid, frame.start(), frame.goal()));
}

#[test]
fn frame_bad_input_names_the_field_and_value() {
    let grid = basin();
    let error = |edit: fn(&mut FrameSpec)| {
        let mut spec = basin_spec();
        edit(&mut spec);
        SeaFrame::new(&grid, &spec).unwrap_err()
    };
    let shallow = error(|s| s.depth_m[0] = 0.2);
    assert!(
        shallow.to_string().contains("depth_m[0] = 0.2"),
        "{shallow}"
    );
    let outside = error(|s| s.goal.east = 9000.0);
    assert!(
        matches!(outside, SeaError::OutsideGrid { field: "goal", .. }),
        "{outside}"
    );
    let same = error(|s| s.goal = s.start);
    assert!(same.to_string().contains("goal"), "{same}");
    let too_deep = error(|s| s.start.depth_m = 198.0);
    assert!(
        matches!(too_deep, SeaError::NotInWater { field: "start", .. }),
        "{too_deep}"
    );
    let band = error(|s| s.depth_m = [196.0, 300.0]);
    assert!(
        matches!(band, SeaError::DepthBandOutsideWater { .. }),
        "{band}"
    );
    assert!(band.to_string().contains("depth_m = [196, 300]"), "{band}");
    let frame = SeaFrame::new(&grid, &basin_spec()).unwrap();
    let far = frame.locate(&grid, 1500.0, 2500.0).unwrap_err();
    assert!(matches!(far, SeaError::OutsideCorridor { .. }), "{far}");
    assert!(far.to_string().contains("corridor_m 1000"), "{far}");
}

#[test]
fn start_on_land_is_refused() {
    let rows = vec![vec![-50.0, 30.0, 30.0], vec![-50.0, 30.0, 30.0]];
    let grid = metre_grid(&rows, 1000.0, 1000.0);
    let mut spec = basin_spec();
    spec.start = SeaPoint {
        east: 2800.0,
        north: 0.0,
        depth_m: 5.0,
    };
    let e = SeaFrame::new(&grid, &spec).unwrap_err();
    assert!(matches!(e, SeaError::OnLand { field: "start", .. }), "{e}");
    assert!(e.to_string().contains("not below sea level"), "{e}");
}

/// The Salish Sea crop: from the Pacific off Vancouver Island to the east end of the Strait of
/// Juan de Fuca the straight line crosses the island's south coast, so a route has to thread
/// the strait.
#[test]
fn salish_sea_straight_line_crosses_land_but_both_ends_are_at_sea() {
    let geo = parse_esri_ascii_georeferenced(SALISH_SEA_ASC).unwrap();
    let p = geo.placement;
    let grid = SeaGrid::new(&geo, CellUnits::Degrees).unwrap();
    let (dx_m, dy_m) = grid.spacing_m();
    assert!(
        (2400.0..2500.0).contains(&dx_m) && (2400.0..2500.0).contains(&dy_m),
        "{dx_m} {dy_m}"
    );
    let at = |col: f64, row: f64, depth_m: f64| SeaPoint {
        east: p.west + col * p.dx,
        north: p.south + row * p.dy,
        depth_m,
    };
    let spec = FrameSpec {
        start: at(2.0, 19.0, 20.0),
        goal: at(62.0, 12.0, 20.0),
        depth_m: [5.0, 150.0],
        level_m: 5.0,
        plane_spacing_m: None,
        lateral_spacing_m: 2500.0,
        corridor_m: 30_000.0,
        clearance_m: 2.0,
    };
    let frame = SeaFrame::new(&grid, &spec).unwrap();
    assert!(!frame.segment_clear(&grid, frame.start(), frame.goal()));
    let free = (1..frame.planes() - 1)
        .flat_map(|k| (0..frame.laterals()).map(move |l| (k, l)))
        .filter(|&(k, l)| frame.node_free(&grid, k, l, 0))
        .count();
    assert!(
        free > 0 && free < (frame.planes() - 2) * frame.laterals(),
        "{free}"
    );
}
