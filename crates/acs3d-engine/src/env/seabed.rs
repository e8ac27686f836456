//! A seabed read from a terrain table (§4): planes along one table axis, depth levels above it.
//!
//! Allowed targets are found per source and target column by one threshold level: a segment that
//! clears the surface still clears it when its far end is raised (the segment rises at every
//! interior point), so the lowest clear level of a column, found by bisection, decides the rest.
//! Windows and limit verdicts shared by the planes are in `seabed/plane_limits.rs`. Just over 500
//! lines; the validation in `build` is the piece to move next (beside the spec, `seabed/spec.rs`).

use std::sync::{Arc, Mutex, OnceLock};

mod plane_limits;
mod spec;

use plane_limits::{Lattice, PlaneLimits};
pub use spec::SeabedSpec;

use super::{
    AxisMap, EnvError, Environment, Layer, Objective, Obstacles, ScenarioMeta, TableOrientation,
    Window, invalid, lattice_candidate_window, lattice_offset_lengths, limits::PreparedLimits,
};
use crate::geometry::{TablePoint, segment_clears_terrain};
use crate::profile::SegmentProfile;
use crate::terrain::Terrain;

/// The seabed as an environment: model axes (travel, lateral, vertical) = (x, y, z) in km.
#[derive(Debug)]
pub struct SeabedEnv {
    terrain: Terrain,
    orientation: TableOrientation,
    level_m: f64,
    clearance_m: f64,
    /// 1-based grid numbers of the planes, lateral rows and levels used.
    lateral_numbers: Vec<usize>,
    level_numbers: Vec<usize>,
    travel: Vec<f64>,
    lateral: Vec<f64>,
    vertical: Vec<f64>,
    step_limit: Option<usize>,
    limit_test: PreparedLimits,
    objective: Objective,
    segment_test: bool,
    final_jump_unchecked: bool,
    profiles: Mutex<ProfileCache>,
    /// The windows and limit verdicts of the first limited segment's forward step, for every
    /// segment with the same step (`None` inside: not kept, see [`PlaneLimits::new`]).
    plane_limits: OnceLock<Option<PlaneLimits>>,
}

/// The segment profiles of the last source column, by target column.
#[derive(Debug, Default)]
struct ProfileCache {
    key: Option<(usize, usize)>,
    ready: Vec<bool>,
    profiles: Vec<SegmentProfile>,
}

impl SeabedEnv {
    /// Table coordinates of grid numbers (x, y) at a height, in the chosen orientation.
    fn table_point(&self, x: f64, y: f64, height: f64) -> TablePoint {
        match self.orientation {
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
        }
    }

    /// Table height under grid numbers (x, y), 1-based.
    fn height_at(&self, x: usize, y: usize) -> f64 {
        let p = self.table_point(x as f64, y as f64, 0.0);
        self.terrain.height(p.row as usize, p.col as usize)
    }

    fn point(&self, plane: usize, i: usize, k: usize) -> TablePoint {
        self.table_point(
            (plane + 1) as f64,
            self.lateral_numbers[i] as f64,
            self.level_numbers[k] as f64 * self.level_m,
        )
    }

    fn unchecked(&self, a: usize) -> bool {
        self.final_jump_unchecked && a + 2 == self.travel.len()
    }

    /// The geometric part of the rules (step limit and vehicle limits), not the surface test.
    fn within_limits(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> bool {
        if !self.unchecked(a)
            && let Some(w) = self.step_limit
            && (fi.abs_diff(ti) > w || fk.abs_diff(tk) > w)
        {
            return false;
        }
        self.limit_test.is_unlimited()
            || self.limit_test.allows(
                self.travel[a + 1] - self.travel[a],
                self.lateral[ti] - self.lateral[fi],
                self.vertical[tk] - self.vertical[fk],
            )
    }

    /// Whether segment `a` has a step limit or vehicle limits to test.
    fn limited(&self, a: usize) -> bool {
        !self.limit_test.is_unlimited() || (self.step_limit.is_some() && !self.unchecked(a))
    }

    /// The shared windows and limit verdicts, if they serve segment `a` (a limited segment whose
    /// forward step has the bits of the one the table was made for).
    fn plane_limits(&self, a: usize) -> Option<&PlaneLimits> {
        if !self.limited(a) {
            return None;
        }
        let dx = self.travel[a + 1] - self.travel[a];
        let step_limit = if self.unchecked(a) {
            None
        } else {
            self.step_limit
        };
        let table = self
            .plane_limits
            .get_or_init(|| {
                let lattice = Lattice {
                    lateral: &self.lateral,
                    vertical: &self.vertical,
                    dx,
                    step_limit,
                    limits: &self.limit_test,
                };
                PlaneLimits::new(&lattice, |from, to| self.within_limits(a, from, to))
            })
            .as_ref()?;
        table.serves(dx, step_limit).then_some(table)
    }

    /// The lowest level in `k0 .. k1` of column `ti` whose segment from `from` clears the
    /// surface (`k1` if none), by bisection on the column's [`SegmentProfile`].
    fn threshold(
        &self,
        cache: &mut ProfileCache,
        a: usize,
        (fi, fk): (usize, usize),
        ti: usize,
        k0: usize,
        k1: usize,
    ) -> usize {
        if !cache.ready[ti] {
            let p = self.point(a, fi, 0);
            let q = self.point(a + 1, ti, 0);
            cache.profiles[ti].reset(&self.terrain, (p.row, p.col), (q.row, q.col));
            cache.ready[ti] = true;
        }
        let profile = &cache.profiles[ti];
        let za = self.level_numbers[fk] as f64 * self.level_m;
        let (exempt_a, exempt_b) = (a == 0, a + 2 == self.travel.len());
        let clears = |tk: usize| {
            let zb = self.level_numbers[tk] as f64 * self.level_m;
            profile.clears(za, zb, self.clearance_m, exempt_a, exempt_b)
        };
        if !clears(k1 - 1) {
            return k1;
        }
        let (mut lo, mut hi) = (k0, k1 - 1);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if clears(mid) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        lo
    }

    fn clears(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> bool {
        if !self.segment_test || self.unchecked(a) {
            return true;
        }
        segment_clears_terrain(
            &self.terrain,
            self.point(a, fi, fk),
            self.point(a + 1, ti, tk),
            self.clearance_m,
            a == 0,
            a + 2 == self.travel.len(),
        )
    }
}

impl Environment for SeabedEnv {
    fn planes(&self) -> usize {
        self.travel.len()
    }

    fn grid(&self) -> (usize, usize) {
        (self.lateral.len(), self.vertical.len())
    }

    fn position(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        [self.travel[plane], self.lateral[i], self.vertical[k]]
    }

    fn labels(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        [
            (plane + 1) as f64,
            self.lateral_numbers[i] as f64,
            self.level_numbers[k] as f64,
        ]
    }

    fn node_free(&self, plane: usize, i: usize, k: usize) -> bool {
        let level = self.level_numbers[k] as f64 * self.level_m;
        level > self.height_at(plane + 1, self.lateral_numbers[i]) + self.clearance_m
    }

    fn candidate_window(&self, a: usize, from: (usize, usize)) -> Window {
        if let Some(table) = self.plane_limits(a) {
            return table.window(from.0 * self.vertical.len() + from.1);
        }
        let step_limit = if self.unchecked(a) {
            None
        } else {
            self.step_limit
        };
        lattice_candidate_window(
            &self.lateral,
            &self.vertical,
            from,
            self.travel[a + 1] - self.travel[a],
            step_limit,
            &self.limit_test,
        )
    }

    fn segment_allowed(&self, a: usize, from: (usize, usize), to: (usize, usize)) -> bool {
        self.within_limits(a, from, to) && self.clears(a, from, to)
    }

    fn allowed_targets(
        &self,
        a: usize,
        from: (usize, usize),
        window: Window,
        target_free: &[bool],
        out: &mut Vec<u8>,
    ) {
        let nk = self.vertical.len();
        let (k0, k1) = (window.k0 as usize, window.k1 as usize);
        out.clear();
        // Profiles depend on the source's column only: sources of one column share them.
        let mut cache = match self.profiles.lock() {
            Ok(guard) => guard,
            Err(poisoned) => poisoned.into_inner(),
        };
        if cache.key != Some((a, from.0)) {
            cache.key = Some((a, from.0));
            cache.ready.clear();
            cache.ready.resize(self.lateral.len(), false);
            cache
                .profiles
                .resize_with(self.lateral.len(), SegmentProfile::default);
        }
        // Without limits every target passes `within_limits`: the test is left out of the loop.
        // With them, the shared table gives each row's allowed levels as one interval.
        let limited = self.limited(a);
        let rows = self
            .plane_limits(a)
            .filter(|table| table.window(from.0 * nk + from.1) == window)
            .map(|table| table.rows(from.0 * nk + from.1));
        for ti in window.i0 as usize..window.i1 as usize {
            // The lowest level of the column whose segment clears; every level above clears too.
            // Free targets are an upward-closed set of levels as well (level > ground + clearance).
            let threshold = if !self.segment_test || self.unchecked(a) {
                k0
            } else {
                self.threshold(&mut cache, a, from, ti, k0, k1)
            };
            let free = &target_free[ti * nk + k0..ti * nk + k1];
            if limited && rows.is_none() {
                out.extend((k0..k1).zip(free).map(|(tk, &free)| {
                    u8::from(tk >= threshold && free && self.within_limits(a, from, (ti, tk)))
                }));
                continue;
            }
            // The allowed levels of the row are one run [lo, hi): the free verdicts copied (a
            // vectorised pass), the levels outside the run cleared.
            let (lo, hi) = match rows {
                Some(rows) => {
                    let (lo, hi) = rows[ti - window.i0 as usize];
                    (threshold.max(lo as usize), hi as usize)
                }
                None => (threshold, k1),
            };
            let row_start = out.len();
            out.extend(free.iter().map(|&free| u8::from(free)));
            let row = &mut out[row_start..];
            let (lo, hi) = (lo.clamp(k0, k1) - k0, hi.clamp(k0, k1) - k0);
            row[..lo].fill(0);
            row[hi.max(lo)..].fill(0);
        }
    }

    fn edge_cost(&self, a: usize, (fi, fk): (usize, usize), (ti, tk): (usize, usize)) -> f64 {
        match self.objective {
            // `build` refuses Time and Energy (a table seabed has no currents).
            Objective::Length | Objective::Time | Objective::Energy => {
                super::euclid(self.position(a, fi, fk), self.position(a + 1, ti, tk))
            }
            Objective::BookFitness => {
                let f = self.labels(a, fi, fk);
                let t = self.labels(a + 1, ti, tk);
                (1.0 + (t[1] - f[1]).powi(2) + (t[2] - f[2]).powi(2)).sqrt() + t[2].abs()
            }
        }
    }

    /// A table seabed has no georeference: its (x, y, z) in metres, heights above the deepest cell.
    /// Computed from the grid numbers so that whole cells give whole metres.
    fn map_position(&self, plane: usize, i: usize, k: usize) -> Option<[f64; 3]> {
        let cell_m = self.travel[0] * 1000.0;
        Some([
            (plane + 1) as f64 * cell_m,
            self.lateral_numbers[i] as f64 * cell_m,
            self.level_numbers[k] as f64 * self.level_m,
        ])
    }

    fn offset_costs(&self) -> Option<Vec<f64>> {
        match self.objective {
            Objective::Length | Objective::Time | Objective::Energy => {
                lattice_offset_lengths(&self.travel, &self.lateral, &self.vertical)
            }
            Objective::BookFitness => None,
        }
    }

    fn layers(&self) -> Vec<Layer> {
        let planes = self.travel.len();
        let lateral_cells = match self.orientation {
            TableOrientation::RowIsTravel => self.terrain.cols(),
            TableOrientation::RowIsLateral => self.terrain.rows(),
        };
        let cell_km = self.travel[1] - self.travel[0];
        let mut heights = Vec::with_capacity(planes * lateral_cells);
        for x in 1..=planes {
            for y in 1..=lateral_cells {
                heights.push(self.height_at(x, y) / 1000.0);
            }
        }
        vec![Layer::Surface {
            travel: self.travel.clone(),
            lateral: (1..=lateral_cells).map(|y| y as f64 * cell_km).collect(),
            heights,
            clearance: self.clearance_m / 1000.0,
        }]
    }
}

/// Validates a seabed spec and builds its environment, for the layered graph (`scenario.rs`).
pub(crate) fn build(spec: &SeabedSpec) -> Result<(Arc<dyn Environment>, ScenarioMeta), EnvError> {
    if matches!(spec.objective, Objective::Time | Objective::Energy) {
        return Err(invalid(
            "objective",
            format!(
                "{} needs currents, which only a datum = \"sea-level\" seabed takes",
                if spec.objective == Objective::Time {
                    "time"
                } else {
                    "energy"
                }
            ),
        ));
    }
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
    for (field, spacing) in [("cell_km", spec.cell_km), ("level_m", spec.level_m)] {
        if let Some(why) = crate::magnitude::spacing_outside(spacing) {
            return Err(invalid(field, why));
        }
    }
    if let Some(why) = crate::magnitude::length_beyond(spec.clearance_m) {
        return Err(invalid("clearance_m", why));
    }
    spec.limits.validate()?;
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
    let planes = travel_len;
    let lateral_numbers: Vec<usize> = (y_lo..=y_hi).collect();
    let level_numbers: Vec<usize> = (h_lo..=h_hi).collect();
    let km_per_level = spec.level_m / 1000.0;
    let env = SeabedEnv {
        terrain: spec.terrain.clone(),
        orientation: spec.orientation,
        level_m: spec.level_m,
        clearance_m: spec.clearance_m,
        travel: (1..=planes).map(|x| x as f64 * spec.cell_km).collect(),
        lateral: lateral_numbers
            .iter()
            .map(|&y| y as f64 * spec.cell_km)
            .collect(),
        vertical: level_numbers
            .iter()
            .map(|&h| h as f64 * km_per_level)
            .collect(),
        lateral_numbers,
        level_numbers,
        step_limit: spec.step_limit,
        limit_test: spec.limits.prepared(),
        objective: spec.objective,
        segment_test: spec.segment_test,
        final_jump_unchecked: spec.final_jump_unchecked,
        profiles: Mutex::new(ProfileCache::default()),
        plane_limits: OnceLock::new(),
    };
    for (field, (x, y, h)) in [("start", spec.start), ("goal", spec.goal)] {
        let ground = env.height_at(x, y);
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
    let (sx, sy, sh) = spec.start;
    let (gx, gy, gh) = spec.goal;
    spec.limits.check_reachable(
        (gx - sx) as f64 * spec.cell_km,
        (gy as f64 - sy as f64) * spec.cell_km,
        (gh as f64 - sh as f64) * km_per_level,
        planes - 1,
        "km",
    )?;
    let index_of = |numbers: &[usize], n: usize| numbers.iter().position(|&v| v == n).unwrap_or(0);
    let meta = ScenarioMeta {
        name: spec.name.clone(),
        description: format!(
            "seabed {} × {} cells of {} km, levels of {} m, table read as {}",
            spec.terrain.rows(),
            spec.terrain.cols(),
            spec.cell_km,
            spec.level_m,
            match spec.orientation {
                TableOrientation::RowIsTravel => "H(x, y)",
                TableOrientation::RowIsLateral => "H(y, x)",
            }
        ),
        unit: match spec.objective {
            Objective::Length | Objective::Time | Objective::Energy => "km",
            Objective::BookFitness => "grid units",
        },
        axes: AxisMap {
            travel: 0,
            lateral: 1,
            vertical: 2,
        },
        start: (
            index_of(&env.lateral_numbers, spec.start.1),
            index_of(&env.level_numbers, spec.start.2),
        ),
        goal: (
            index_of(&env.lateral_numbers, spec.goal.1),
            index_of(&env.level_numbers, spec.goal.2),
        ),
        step_limit: spec.step_limit,
        final_jump_unchecked: spec.final_jump_unchecked,
        objective: spec.objective,
        obstacles: Obstacles::Seabed {
            terrain: spec.terrain.clone(),
            orientation: spec.orientation,
            cell_km: spec.cell_km,
            clearance_m: spec.clearance_m,
        },
        turn: spec.limits.turn(),
    };
    Ok((Arc::new(env), meta))
}
