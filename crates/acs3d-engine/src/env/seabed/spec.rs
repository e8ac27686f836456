//! The spec of a seabed read from a terrain table, and the built-in seabeds of the paper, the
//! teaching program and the size benchmarks.

use crate::env::{Objective, TableOrientation, VehicleLimits};
use crate::relief::{Relief, ridges};
use crate::terrain::{Terrain, book_terrain};

/// A seabed read from a terrain table (§4): planes along one table axis, levels above it.
#[derive(Debug, Clone, PartialEq)]
pub struct SeabedSpec {
    pub name: String,
    pub terrain: Terrain,
    pub orientation: TableOrientation,
    /// Kilometres between table cells (both horizontal axes).
    pub cell_km: f64,
    /// Metres between depth levels: level h is at h·level_m above the deepest point.
    pub level_m: f64,
    /// Lateral grid numbers used (1-based, inclusive), e.g. 1 … 21.
    pub lateral_range: (usize, usize),
    /// Depth levels used (1-based, inclusive), e.g. 1 … 21.
    pub level_range: (usize, usize),
    /// Start and goal as (x, y, h) grid numbers, 1-based; x is the first and last travel plane.
    pub start: (usize, usize, usize),
    pub goal: (usize, usize, usize),
    /// Metres a node and a segment must keep above the seabed.
    pub clearance_m: f64,
    pub step_limit: Option<usize>,
    pub objective: Objective,
    /// Test segments against the bilinear surface (the paper); off tests nodes only (the book).
    pub segment_test: bool,
    /// The book's last jump to the goal is neither step-limited nor checked against the seabed.
    pub final_jump_unchecked: bool,
    /// `max_heading_deg` and `max_pitch_deg`; unlimited by default.
    pub limits: VehicleLimits,
}

impl SeabedSpec {
    /// The paper's §4 seabed: the book terrain read as H(x, y), start (1, 10, 4), goal (21, 4, 5).
    pub fn paper(orientation: TableOrientation) -> Self {
        SeabedSpec {
            name: match orientation {
                TableOrientation::RowIsTravel => "paper-seabed".into(),
                TableOrientation::RowIsLateral => "paper-seabed-book-orientation".into(),
            },
            terrain: book_terrain(),
            orientation,
            cell_km: 1.0,
            level_m: 200.0,
            lateral_range: (1, 21),
            level_range: (1, 21),
            start: (1, 10, 4),
            goal: (21, 4, 5),
            clearance_m: 0.0,
            step_limit: None,
            objective: Objective::Length,
            segment_test: true,
            final_jump_unchecked: false,
            limits: VehicleLimits::NONE,
        }
    }

    /// The teaching program's own rules (docs/algorithm.md, "The book program").
    pub fn book_case() -> Self {
        SeabedSpec {
            name: "book-case".into(),
            orientation: TableOrientation::RowIsLateral,
            lateral_range: (1, 19),
            level_range: (1, 19),
            start: (1, 10, 4),
            goal: (21, 8, 5),
            step_limit: Some(2),
            objective: Objective::BookFitness,
            segment_test: false,
            final_jump_unchecked: true,
            ..SeabedSpec::paper(TableOrientation::RowIsLateral)
        }
    }
}

impl SeabedSpec {
    /// A smooth synthetic seabed of `planes` × `lateral` cells of 1 km with levels 1 … `levels`
    /// of 100 m, start and goal on the middle row at the top level: the size benchmarks' yardstick
    /// (e.g. 201 × 201 × 51 = 2.06 million nodes).
    pub fn synthetic(planes: usize, lateral: usize, levels: usize, limits: VehicleLimits) -> Self {
        let mut heights = Vec::with_capacity(planes * lateral);
        for x in 0..planes {
            for y in 0..lateral {
                let (xf, yf) = (x as f64, y as f64);
                heights.push(1500.0 + 1200.0 * (xf / 17.0).sin() * (yf / 23.0).cos());
            }
        }
        SeabedSpec {
            name: format!("synthetic-{planes}x{lateral}x{levels}"),
            terrain: Terrain::from_elevations(planes.max(1), lateral.max(1), heights)
                .unwrap_or_else(|_| book_terrain()),
            level_m: 100.0,
            lateral_range: (1, lateral),
            level_range: (1, levels),
            start: (1, lateral / 2 + 1, levels),
            goal: (planes, lateral / 2 + 1, levels),
            limits,
            ..SeabedSpec::paper(TableOrientation::RowIsTravel)
        }
    }
}

impl SeabedSpec {
    /// A synthetic seabed of the given relief. [`Relief::Smooth`] is [`SeabedSpec::synthetic`]
    /// itself. [`Relief::Ridges`] has the same cells, levels and start–goal line, but the ends
    /// lie at level ⌈levels / 5⌉ (on the floor, deep below the crests) rather than at the top:
    /// with both ends at the top level no route would ever leave it (every column free at some
    /// level is free at the top, and a level segment keeps every pitch limit), and the ridges
    /// make the straight line impassable, so the optimum has to climb and swing into the canyons.
    pub fn synthetic_relief(
        planes: usize,
        lateral: usize,
        levels: usize,
        relief: Relief,
        limits: VehicleLimits,
    ) -> Self {
        let Relief::Ridges { seed } = relief else {
            return SeabedSpec::synthetic(planes, lateral, levels, limits);
        };
        let smooth = SeabedSpec::synthetic(planes, lateral, levels, limits);
        let top_m = levels as f64 * smooth.level_m;
        let heights = ridges(planes, lateral, top_m, seed);
        let end_level = levels.div_ceil(5).max(1);
        SeabedSpec {
            name: format!("synthetic-ridges-{planes}x{lateral}x{levels}-seed{seed}"),
            terrain: Terrain::from_elevations(planes.max(1), lateral.max(1), heights)
                .unwrap_or(smooth.terrain),
            start: (smooth.start.0, smooth.start.1, end_level),
            goal: (smooth.goal.0, smooth.goal.1, end_level),
            ..smooth
        }
    }
}
