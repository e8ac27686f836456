//! Scenarios shared by the integration tests: sea-level seabeds, and the tiny seabeds and sphere
//! grids whose paths can all be enumerated. Each test file uses some of them.
#![allow(dead_code)]

use acs3d_engine::geometry::Sphere;
use acs3d_engine::sea::{CellUnits, FrameSpec, SeaPoint};
use acs3d_engine::terrain::{GeoGrid, GridPlacement, Terrain};
use acs3d_engine::{
    Objective, Scenario, ScenarioError, ScenarioSpec, SeaSpec, SeabedSpec, SphereSpec,
    TableOrientation, VehicleLimits,
};
use nalgebra::Vector3;
use proptest::prelude::*;

/// The paper's cell size (km), for a tiny seabed with square cells.
pub fn paper_cell_km() -> f64 {
    SeabedSpec::paper(TableOrientation::RowIsTravel).cell_km
}

/// A 5-plane seabed of 4 × 5 nodes; `cell_km` against 100 m levels makes the cells non-square.
pub fn tiny_seabed(
    heights: Vec<f64>,
    cell_km: f64,
    limits: VehicleLimits,
) -> Result<Scenario, ScenarioError> {
    let spec = SeabedSpec {
        name: "tiny-seabed".into(),
        terrain: Terrain::from_elevations(5, 4, heights)?,
        lateral_range: (1, 4),
        level_range: (1, 5),
        start: (1, 2, 4),
        goal: (5, 3, 4),
        objective: Objective::Length,
        cell_km,
        limits,
        ..SeabedSpec::paper(TableOrientation::RowIsTravel)
    };
    ScenarioSpec::Seabed(spec).build()
}

/// A 4-segment sphere cube of 4 × 4 nodes (square cells).
pub fn tiny_spheres(
    spheres: Vec<(f64, f64, f64, f64)>,
    limits: VehicleLimits,
) -> Result<Scenario, ScenarioError> {
    let spec = SphereSpec {
        name: "tiny".into(),
        half_width: 2.0,
        divisions: 3,
        length: 4.0,
        segments: 4,
        spheres: spheres
            .into_iter()
            .map(|(x, y, z, r)| Sphere {
                centre: Vector3::new(x, y, z),
                radius: r,
            })
            .collect(),
        margin: 0.0,
        start: (1, 1),
        goal: (2, 1),
        step_limit: None,
        limits,
    };
    ScenarioSpec::Spheres(spec).build()
}

/// An 8 × 5-cell metre grid, cells `dx` × `dy`, with a ridge 30 m below the surface at column 4
/// and a land cell (+5 m) and a NODATA cell off the line.
pub fn ridge_geo(dx: f64, dy: f64) -> GeoGrid {
    let mut values = Vec::new();
    for file_row in 0..5 {
        for c in 0..8 {
            let v = match (file_row, c) {
                (0, 6) => None,
                (4, 2) => Some(5.0),
                (_, 4) => Some(-30.0),
                _ => Some(-120.0 - 5.0 * c as f64),
            };
            values.push(v);
        }
    }
    let placement = GridPlacement {
        west: 0.0,
        south: 0.0,
        dx,
        dy,
    };
    GeoGrid::new(5, 8, values, placement).expect("valid grid")
}

pub fn ridge_spec(dx: f64, dy: f64, limits: VehicleLimits) -> SeaSpec {
    SeaSpec {
        name: "ridge".into(),
        grid: ridge_geo(dx, dy),
        cell_units: CellUnits::Metres,
        frame: FrameSpec {
            start: SeaPoint {
                east: 0.5 * dx,
                north: 2.0 * dy,
                depth_m: 60.0,
            },
            goal: SeaPoint {
                east: 6.5 * dx,
                north: 2.1 * dy,
                depth_m: 80.0,
            },
            depth_m: [10.0, 100.0],
            level_m: 30.0,
            plane_spacing_m: Some(1.5 * dx),
            lateral_spacing_m: 0.4 * dy,
            corridor_m: 0.8 * dy,
            clearance_m: 3.0,
        },
        limits,
        currents: None,
    }
}

/// The best cost over every path by enumeration over whole next planes with the direct segment
/// test, paying each segment's start → goal cost.
pub fn brute_force(sc: &Scenario, plane: usize, slot: usize) -> Option<f64> {
    let env = sc.environment();
    if plane == sc.segments() {
        return (slot == sc.goal_slot()).then_some(0.0);
    }
    let from = sc.grid_index(slot);
    (0..sc.slots())
        .filter(|&to| {
            let (i, k) = sc.grid_index(to);
            let active = if plane + 1 == sc.segments() {
                to == sc.goal_slot()
            } else {
                env.node_free(plane + 1, i, k)
            };
            active && env.segment_allowed(plane, from, (i, k))
        })
        .filter_map(|to| {
            let cost = env.edge_cost(plane, from, sc.grid_index(to));
            brute_force(sc, plane + 1, to).map(|rest| rest + cost)
        })
        .min_by(f64::total_cmp)
}

/// Random heading, pitch and turn limits (each possibly absent), for the tiny scenarios.
pub fn turn_limits_strategy() -> impl Strategy<Value = VehicleLimits> {
    (
        prop::option::of(5.0..90.0f64),
        prop::option::of(5.0..90.0f64),
        prop::option::of(5.0..180.0f64),
    )
        .prop_map(|(h, p, t)| VehicleLimits {
            max_heading_deg: h,
            max_pitch_deg: p,
            max_turn_deg: t,
        })
}
