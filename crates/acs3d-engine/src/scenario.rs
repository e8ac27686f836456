//! Scenario specifications (spheres, seabed) and the built-in `paper-spheres`, `paper-seabed`, `book-case`.

use nalgebra::Vector3;

use crate::error::EngineError;
use crate::geometry::{Sphere, TablePoint, segment_clears_sphere, segment_clears_terrain};
use crate::model::{AxisMap, Objective, Obstacles, Scenario, ScenarioParts, TableOrientation};
use crate::terrain::{Terrain, book_terrain};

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
    /// The book's last jump to the goal is neither limited nor checked.
    pub final_jump_unchecked: bool,
}

impl SphereSpec {
    /// The paper's §2 cube with our three spheres (`paper-reading.md`).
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
        }
    }

    /// The teaching program's own rules (`paper-reading.md`, `book-case.md`).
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

fn invalid(field: &str, message: String) -> EngineError {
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
        }
    }

    /// Validates the spec and builds the scenario: nodes, allowed sets and the exact optimum.
    pub fn build(&self) -> Result<Scenario, EngineError> {
        match self {
            ScenarioSpec::Spheres(spec) => build_spheres(spec),
            ScenarioSpec::Seabed(spec) => build_seabed(spec),
        }
    }
}

fn build_spheres(spec: &SphereSpec) -> Result<Scenario, EngineError> {
    if !(spec.half_width.is_finite() && spec.half_width > 0.0) {
        return Err(invalid(
            "half_width",
            format!("{} must be positive", spec.half_width),
        ));
    }
    if spec.divisions == 0 || spec.divisions > 400 {
        return Err(invalid(
            "divisions",
            format!("{} must be in 1 … 400", spec.divisions),
        ));
    }
    if !(spec.length.is_finite() && spec.length > 0.0) {
        return Err(invalid(
            "length",
            format!("{} must be positive", spec.length),
        ));
    }
    if spec.segments < 2 || spec.segments > 1000 {
        return Err(invalid(
            "segments",
            format!("{} must be in 2 … 1000", spec.segments),
        ));
    }
    if !(spec.margin.is_finite() && spec.margin >= 0.0) {
        return Err(invalid("margin", format!("{} must be ≥ 0", spec.margin)));
    }
    for (n, s) in spec.spheres.iter().enumerate() {
        if !(s.radius.is_finite() && s.radius > 0.0 && s.centre.iter().all(|c| c.is_finite())) {
            return Err(invalid(
                &format!("spheres[{n}]"),
                "centre must be finite and radius positive".into(),
            ));
        }
    }
    let m = spec.divisions;
    for (field, (i, k)) in [("start", spec.start), ("goal", spec.goal)] {
        if i > m || k > m {
            return Err(invalid(
                field,
                format!("grid index ({i}, {k}) is off the grid 0 … {m}"),
            ));
        }
    }
    // Eq. (2.1): x = −l + 2l·i/m, z = −l + 2l·k/m; planes y_j = j·h/N (paper-reading §1).
    let l = spec.half_width;
    let coord: Vec<f64> = (0..=m)
        .map(|i| -l + 2.0 * l * i as f64 / m as f64)
        .collect();
    let travel: Vec<f64> = (0..=spec.segments)
        .map(|j| j as f64 * spec.length / spec.segments as f64)
        .collect();
    let point = |plane: usize, i: usize, k: usize| Vector3::new(coord[i], travel[plane], coord[k]);
    let start_point = point(0, spec.start.0, spec.start.1);
    let goal_point = point(spec.segments, spec.goal.0, spec.goal.1);
    for (field, p) in [("start", start_point), ("goal", goal_point)] {
        if spec
            .spheres
            .iter()
            .any(|s| (p - s.centre).norm() < s.radius + spec.margin)
        {
            return Err(invalid(
                field,
                format!("({}, {}, {}) lies inside an obstacle", p.x, p.y, p.z),
            ));
        }
    }
    let node_free = |plane: usize, i: usize, k: usize| {
        let p = point(plane, i, k);
        spec.spheres
            .iter()
            .all(|s| (p - s.centre).norm() >= s.radius + spec.margin)
    };
    let segment_clear = |a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)| {
        let p = point(a, fi, fk);
        let q = point(a + 1, ti, tk);
        spec.spheres
            .iter()
            .all(|s| segment_clears_sphere(&p, &q, s, spec.margin))
    };
    let labels: Vec<f64> = (0..=m).map(|i| i as f64).collect();
    Scenario::assemble(ScenarioParts {
        name: spec.name.clone(),
        description: format!(
            "{} spheres in a {}-wide cube of length {}, {} × {} nodes per plane, {} segments",
            spec.spheres.len(),
            2.0 * l,
            spec.length,
            m + 1,
            m + 1,
            spec.segments
        ),
        unit: "units",
        axes: AxisMap {
            travel: 1,
            lateral: 0,
            vertical: 2,
        },
        travel: travel.clone(),
        lateral: coord.clone(),
        vertical: coord.clone(),
        plane_labels: (0..=spec.segments).map(|j| j as f64).collect(),
        lateral_labels: labels.clone(),
        vertical_labels: labels,
        start: spec.start,
        goal: spec.goal,
        step_limit: spec.step_limit,
        final_jump_unchecked: false,
        objective: Objective::Length,
        obstacles: Obstacles::Spheres {
            spheres: spec.spheres.clone(),
            margin: spec.margin,
        },
        node_free: &node_free,
        segment_clear: &segment_clear,
    })
}

fn build_seabed(spec: &SeabedSpec) -> Result<Scenario, EngineError> {
    let (travel_len, lateral_len) = match spec.orientation {
        TableOrientation::RowIsTravel => (spec.terrain.rows(), spec.terrain.cols()),
        TableOrientation::RowIsLateral => (spec.terrain.cols(), spec.terrain.rows()),
    };
    if travel_len < 2 {
        return Err(invalid(
            "terrain",
            format!("needs at least 2 cells along the travel axis, has {travel_len}"),
        ));
    }
    if !(spec.cell_km.is_finite() && spec.cell_km > 0.0) {
        return Err(invalid(
            "cell_km",
            format!("{} must be positive", spec.cell_km),
        ));
    }
    if !(spec.level_m.is_finite() && spec.level_m > 0.0) {
        return Err(invalid(
            "level_m",
            format!("{} must be positive", spec.level_m),
        ));
    }
    if !(spec.clearance_m.is_finite() && spec.clearance_m >= 0.0) {
        return Err(invalid(
            "clearance_m",
            format!("{} must be ≥ 0", spec.clearance_m),
        ));
    }
    let (y_lo, y_hi) = spec.lateral_range;
    if y_lo == 0 || y_lo > y_hi || y_hi > lateral_len {
        return Err(invalid(
            "lateral_range",
            format!("[{y_lo}, {y_hi}] must lie within 1 … {lateral_len}"),
        ));
    }
    let (h_lo, h_hi) = spec.level_range;
    if h_lo == 0 || h_lo > h_hi || h_hi > 10_000 {
        return Err(invalid(
            "level_range",
            format!("[{h_lo}, {h_hi}] must be 1-based and ascending"),
        ));
    }
    for (field, (x, y, h), plane_x) in [("start", spec.start, 1), ("goal", spec.goal, travel_len)] {
        if x != plane_x {
            return Err(invalid(
                field,
                format!(
                    "x = {x} must be the {} travel plane, {plane_x}",
                    if plane_x == 1 { "first" } else { "last" }
                ),
            ));
        }
        if y < y_lo || y > y_hi || h < h_lo || h > h_hi {
            return Err(invalid(
                field,
                format!("({x}, {y}, {h}) is off the grid y ∈ {y_lo} … {y_hi}, h ∈ {h_lo} … {h_hi}"),
            ));
        }
    }
    let terrain = &spec.terrain;
    // Table height under grid numbers (x, y), 1-based, in the chosen orientation.
    let table_point = |x: f64, y: f64, height: f64| match spec.orientation {
        TableOrientation::RowIsTravel => TablePoint {
            row: x - 1.0,
            col: y - 1.0,
            height,
        },
        TableOrientation::RowIsLateral => TablePoint {
            row: y - 1.0,
            col: x - 1.0,
            height,
        },
    };
    let height_at = |x: usize, y: usize| {
        let p = table_point(x as f64, y as f64, 0.0);
        terrain.height(p.row as usize, p.col as usize)
    };
    for (field, (x, y, h)) in [("start", spec.start), ("goal", spec.goal)] {
        let ground = height_at(x, y);
        if (h as f64) * spec.level_m < ground {
            return Err(invalid(
                field,
                format!(
                    "({x}, {y}, {h}) at {} m lies inside the seabed ({ground} m)",
                    h as f64 * spec.level_m
                ),
            ));
        }
    }
    let planes = travel_len;
    let lateral_numbers: Vec<usize> = (y_lo..=y_hi).collect();
    let level_numbers: Vec<usize> = (h_lo..=h_hi).collect();
    let node_free = |plane: usize, i: usize, k: usize| {
        let level = level_numbers[k] as f64 * spec.level_m;
        level > height_at(plane + 1, lateral_numbers[i]) + spec.clearance_m
    };
    let point = |plane: usize, i: usize, k: usize| {
        table_point(
            (plane + 1) as f64,
            lateral_numbers[i] as f64,
            level_numbers[k] as f64 * spec.level_m,
        )
    };
    let segment_clear = |a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)| {
        if !spec.segment_test {
            return true;
        }
        segment_clears_terrain(
            terrain,
            point(a, fi, fk),
            point(a + 1, ti, tk),
            spec.clearance_m,
            a == 0,
            a + 2 == planes,
        )
    };
    let index_of = |numbers: &[usize], n: usize| numbers.iter().position(|&v| v == n).unwrap_or(0);
    let km_per_level = spec.level_m / 1000.0;
    Scenario::assemble(ScenarioParts {
        name: spec.name.clone(),
        description: format!(
            "seabed {} × {} cells of {} km, levels of {} m, table read as {}",
            terrain.rows(),
            terrain.cols(),
            spec.cell_km,
            spec.level_m,
            match spec.orientation {
                TableOrientation::RowIsTravel => "H(x, y)",
                TableOrientation::RowIsLateral => "H(y, x)",
            }
        ),
        unit: match spec.objective {
            Objective::Length => "km",
            Objective::BookFitness => "grid units",
        },
        axes: AxisMap {
            travel: 0,
            lateral: 1,
            vertical: 2,
        },
        travel: (1..=planes).map(|x| x as f64 * spec.cell_km).collect(),
        lateral: lateral_numbers
            .iter()
            .map(|&y| y as f64 * spec.cell_km)
            .collect(),
        vertical: level_numbers
            .iter()
            .map(|&h| h as f64 * km_per_level)
            .collect(),
        plane_labels: (1..=planes).map(|x| x as f64).collect(),
        lateral_labels: lateral_numbers.iter().map(|&y| y as f64).collect(),
        vertical_labels: level_numbers.iter().map(|&h| h as f64).collect(),
        start: (
            index_of(&lateral_numbers, spec.start.1),
            index_of(&level_numbers, spec.start.2),
        ),
        goal: (
            index_of(&lateral_numbers, spec.goal.1),
            index_of(&level_numbers, spec.goal.2),
        ),
        step_limit: spec.step_limit,
        final_jump_unchecked: spec.final_jump_unchecked,
        objective: spec.objective,
        obstacles: Obstacles::Seabed {
            terrain: terrain.clone(),
            orientation: spec.orientation,
            cell_km: spec.cell_km,
            clearance_m: spec.clearance_m,
        },
        node_free: &node_free,
        segment_clear: &segment_clear,
    })
}
