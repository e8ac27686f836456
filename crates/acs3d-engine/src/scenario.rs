//! Scenario specifications (spheres, seabed) and the built-in `paper-spheres`, `paper-seabed`, `book-case`.

use nalgebra::Vector3;

use crate::env::VehicleLimits;
use crate::error::EngineError;
use crate::geometry::Sphere;
use crate::graph::BuildOptions;
use crate::model::{Objective, Scenario, TableOrientation};
use crate::sea::{CellUnits, FrameSpec};
use crate::terrain::{GeoGrid, Terrain, book_terrain};

/// The built-in scenarios: name and one-line description.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "paper-spheres",
        "paper §2: 21 × 21 nodes per plane (l = 10, m = 20), 22 planes y = 0 … 21, three spheres",
    ),
    (
        "paper-seabed",
        "paper §4: book terrain read as H(x, y), 21 planes x = 1 … 21 km, 21 × 21 levels, start (1, 10, 4), goal (21, 4, 5)",
    ),
    (
        "book-case",
        "teaching program's rules: terrain as H(y, x), y, h in 1 … 19, step ±2, book fitness, goal (21, 8, 5)",
    ),
];

/// A scenario described by data: built with [`ScenarioSpec::build`].
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioSpec {
    Spheres(SphereSpec),
    Seabed(SeabedSpec),
    /// A sea-level seabed (`datum = "sea-level"`) with planes along its start→goal line.
    Sea(SeaSpec),
}

/// A sea-level seabed: a georeferenced grid of elevations in metres (negative below the sea
/// surface), the frame along its start→goal line, and vehicle limits.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaSpec {
    pub name: String,
    pub grid: GeoGrid,
    pub cell_units: CellUnits,
    pub frame: FrameSpec,
    pub limits: VehicleLimits,
    /// Currents and the time objective; `None`: the length objective.
    pub currents: Option<crate::currents::TimeObjective>,
}

/// Spherical obstacles in the paper's cube (§2, eq. (2.1)).
#[derive(Debug, Clone, PartialEq)]
pub struct SphereSpec {
    pub name: String,
    /// Half-width l of the square plane ABCD.
    pub half_width: f64,
    /// Divisions m of each plane axis: (m + 1)² nodes per plane.
    pub divisions: usize,
    /// Length h of the cube along the travel axis.
    pub length: f64,
    /// Segments N of every path: planes y_j = j·h/N, j = 0 … N.
    pub segments: usize,
    pub spheres: Vec<Sphere>,
    /// Safety margin added to every radius.
    pub margin: f64,
    /// Grid indices (i, k) of the start on plane 0 and of the goal on plane N.
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub step_limit: Option<usize>,
    /// `max_heading_deg` and `max_pitch_deg`; unlimited by default.
    pub limits: VehicleLimits,
}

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

impl SphereSpec {
    /// The paper's §2 cube with our three spheres (docs/algorithm.md, "Equations", (2.1)).
    pub fn paper() -> Self {
        let sphere = |x: f64, y: f64, z: f64, r: f64| Sphere {
            centre: Vector3::new(x, y, z),
            radius: r,
        };
        SphereSpec {
            name: "paper-spheres".into(),
            half_width: 10.0,
            divisions: 20,
            length: 21.0,
            segments: 21,
            spheres: vec![
                sphere(1.0, 5.0, 0.5, 2.5),
                sphere(-1.5, 10.5, -0.5, 3.5),
                sphere(0.5, 16.0, 1.5, 3.0),
            ],
            margin: 0.0,
            start: (10, 10),
            goal: (10, 10),
            step_limit: None,
            limits: VehicleLimits::NONE,
        }
    }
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

/// The spec of a built-in scenario by name.
pub fn builtin(name: &str) -> Result<ScenarioSpec, EngineError> {
    match name {
        "paper-spheres" => Ok(ScenarioSpec::Spheres(SphereSpec::paper())),
        "paper-seabed" => Ok(ScenarioSpec::Seabed(SeabedSpec::paper(
            TableOrientation::RowIsTravel,
        ))),
        "book-case" => Ok(ScenarioSpec::Seabed(SeabedSpec::book_case())),
        other => Err(EngineError::UnknownScenario(other.to_string())),
    }
}

pub(crate) fn invalid(field: &str, message: String) -> EngineError {
    EngineError::InvalidScenario {
        field: field.to_string(),
        message,
    }
}

impl ScenarioSpec {
    pub fn name(&self) -> &str {
        match self {
            ScenarioSpec::Spheres(s) => &s.name,
            ScenarioSpec::Seabed(s) => &s.name,
            ScenarioSpec::Sea(s) => &s.name,
        }
    }

    /// Validates the spec and builds the scenario: nodes, allowed sets and the exact optimum.
    pub fn build(&self) -> Result<Scenario, EngineError> {
        self.build_with(&BuildOptions::default())
    }

    /// As [`ScenarioSpec::build`], with a memory limit and a progress observer.
    pub fn build_with(&self, options: &BuildOptions<'_>) -> Result<Scenario, EngineError> {
        match self {
            ScenarioSpec::Spheres(spec) => crate::env::spheres::build(spec, options),
            ScenarioSpec::Seabed(spec) => crate::env::seabed::build(spec, options),
            ScenarioSpec::Sea(spec) => crate::env::sea::build(spec, options),
        }
    }
}
