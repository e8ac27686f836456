//! Seeded synthetic relief for the synthetic seabeds: ridges across the route, each cut by one
//! canyon, and pinnacles between them, as a height grid that is a pure function of its size,
//! its height scale and its seed.
//!
//! Only +, −, ×, /, `abs`, `floor`, `min` and `max` are used (all exact or correctly rounded in
//! IEEE 754), so the grid is the same bit for bit on every platform; `sin`, `exp` and the like
//! come from libm and may differ in the last bit between versions.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The relief of a synthetic seabed (`synthetic = { size, relief, seed }` in a scenario file).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relief {
    /// The smooth seabed of the size benchmarks (`SeabedSpec::synthetic`), well below the top
    /// level everywhere.
    Smooth,
    /// Ridges across the route that rise above the top level, each passable only through one
    /// canyon on alternating sides of the start–goal line, and pinnacles ([`ridges`]).
    Ridges { seed: u64 },
}

/// One ridge every this many planes (at least [`MIN_RIDGES`], at most [`MAX_RIDGES`]): close
/// enough that the canyons' sideways offsets add up, far enough apart that a 45° heading can
/// reach the next canyon.
const PLANES_PER_RIDGE: usize = 20;
const MIN_RIDGES: usize = 2;
const MAX_RIDGES: usize = 16;
/// Crest heights as shares of the top level: mostly above it, so that a ridge is crossed in
/// its canyon; the lowest can be climbed over, which is then a choice of the optimum.
const CREST: (f64, f64) = (0.9, 1.4);
/// Canyon floors as shares of the top level: deep enough that the canyon, not the crest, is the
/// way through, shallow enough that the route has to climb from the start's low level.
const CANYON_FLOOR: (f64, f64) = (0.25, 0.5);
/// Sideways offset of a canyon from the start–goal line, as shares of the ridge spacing;
/// consecutive canyons lie on opposite sides, so the route must swing between them. Climbing
/// is cheap (a 2 km climb over 40 km adds under 1 %): the length comes from the swings.
const CANYON_OFFSET: (f64, f64) = (0.15, 0.3);
/// Half-width of a canyon at the crest, as shares of the ridge spacing (at least 1.5 cells, so
/// that the grid samples its floor): narrower than the smallest offset, so that the crest on
/// the start–goal line is the full crest.
const CANYON_HALF_WIDTH: (f64, f64) = (0.06, 0.12);
/// Half-width of a ridge's base across the route, as a share of the ridge spacing.
const RIDGE_HALF_WIDTH: f64 = 0.25;
/// Largest shift of a ridge's axis along the route per lateral cell (the ridges lean).
const LEAN: f64 = 0.15;
/// One pinnacle per this many cells, each a paraboloid of this radius (cells) and tip height
/// (share of the top level); none is put where it could close a canyon or cover an end.
const CELLS_PER_PINNACLE: usize = 600;
const PINNACLE_RADIUS: (f64, f64) = (1.5, 3.5);
const PINNACLE_TIP: (f64, f64) = (0.8, 1.4);
/// The undulating floor between the ridges stays below this share of the top level.
const FLOOR: f64 = 0.08;

/// Uniform draws from one seeded Xoshiro256++ stream (seeded through SplitMix64).
struct Draws(Xoshiro256PlusPlus);

impl Draws {
    /// A uniform draw from [0, 1) with 53 random bits (exact: an integer times 2⁻⁵³).
    fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn within(&mut self, (lo, hi): (f64, f64)) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// A ridge across the route, 0-based cell coordinates (x along the route, y lateral).
#[derive(Debug, Clone, Copy)]
struct Ridge {
    /// Its axis crosses the start–goal line at x = `centre`, then shifts by `lean` per cell.
    centre: f64,
    lean: f64,
    half_width: f64,
    crest: f64,
    canyon_y: f64,
    canyon_floor: f64,
    canyon_half_width: f64,
}

impl Ridge {
    fn axis(&self, y: f64, line_y: f64) -> f64 {
        self.centre + self.lean * (y - line_y)
    }

    /// The ridge's height at (x, y): a tent across the route whose crest line dips linearly
    /// into the canyon (a V whose floor is `canyon_floor`).
    fn height(&self, x: f64, y: f64, line_y: f64) -> f64 {
        let across = 1.0 - (x - self.axis(y, line_y)).abs() / self.half_width;
        if across <= 0.0 {
            return 0.0;
        }
        let dip = (y - self.canyon_y).abs() / self.canyon_half_width;
        let crest = self
            .crest
            .min(self.canyon_floor + (self.crest - self.canyon_floor) * dip);
        crest * across
    }

    /// Whether a disc of `radius` around (x, y) reaches into the canyon's box.
    fn canyon_near(&self, x: f64, y: f64, radius: f64, line_y: f64) -> bool {
        (x - self.axis(y, line_y)).abs() < self.half_width + radius
            && (y - self.canyon_y).abs() < self.canyon_half_width + radius
    }
}

/// A triangle wave of period 1 between 0 and 1: |2·frac(t) − 1|.
fn triangle(t: f64) -> f64 {
    (2.0 * (t - t.floor()) - 1.0).abs()
}

/// Heights (metres, row-major: `planes` rows along the route × `lateral` columns) of a rugged
/// seabed whose top node level is `top_m` above the deepest point, for start and goal on the
/// middle column (0-based `lateral / 2`) of the first and last rows.
///
/// Ridges stand across the route every [`PLANES_PER_RIDGE`] planes, crests mostly above
/// `top_m`; each is cut by one V-shaped canyon, alternately left and right of the start–goal
/// line, so that a route must swing from side to side and climb from a low start into the
/// canyons. Pinnacles are scattered between them, none over a canyon or near either end. The
/// ends of the line (first and last row, middle column) lie on the floor, below `FLOOR · top_m`.
pub fn ridges(planes: usize, lateral: usize, top_m: f64, seed: u64) -> Vec<f64> {
    let (planes, lateral) = (planes.max(1), lateral.max(1));
    let mut draws = Draws(Xoshiro256PlusPlus::seed_from_u64(seed));
    let layout = Layout::draw(planes, lateral, top_m, &mut draws);
    let mut heights = Vec::with_capacity(planes * lateral);
    for x in 0..planes {
        for y in 0..lateral {
            heights.push(layout.height(x as f64, y as f64));
        }
    }
    layout.add_pinnacles(&mut heights, &mut draws);
    heights
}

/// The ridges and the floor of one seabed, drawn before its pinnacles.
#[derive(Debug, Clone)]
struct Layout {
    planes: usize,
    lateral: usize,
    top_m: f64,
    /// The start–goal line's column (0-based).
    line_y: f64,
    ridges: Vec<Ridge>,
    period: (f64, f64),
    phase: (f64, f64),
}

impl Layout {
    fn draw(planes: usize, lateral: usize, top_m: f64, draws: &mut Draws) -> Self {
        let x_last = (planes - 1) as f64;
        let line_y = (lateral / 2) as f64;
        let y_last = (lateral - 1) as f64;
        let count = (planes / PLANES_PER_RIDGE).clamp(MIN_RIDGES, MAX_RIDGES);
        let spacing = x_last / (count + 1) as f64;
        let first_side = if draws.unit() < 0.5 { -1.0 } else { 1.0 };
        let ridges = (0..count)
            .map(|r| {
                let side = if r % 2 == 0 { first_side } else { -first_side };
                let jitter = 0.2 * spacing * (2.0 * draws.unit() - 1.0);
                let lean = LEAN * (2.0 * draws.unit() - 1.0);
                let crest = top_m * draws.within(CREST);
                let offset = spacing * draws.within(CANYON_OFFSET);
                let canyon_floor = top_m * draws.within(CANYON_FLOOR);
                let canyon_half_width = (spacing * draws.within(CANYON_HALF_WIDTH)).max(1.5);
                Ridge {
                    centre: (r + 1) as f64 * spacing + jitter,
                    lean,
                    half_width: RIDGE_HALF_WIDTH * spacing,
                    crest,
                    canyon_y: (line_y + side * offset).clamp(0.0, y_last),
                    canyon_floor,
                    canyon_half_width,
                }
            })
            .collect();
        let period = (
            spacing.max(2.0) * draws.within((0.8, 1.2)),
            draws.within((7.0, 17.0)),
        );
        let phase = (draws.unit(), draws.unit());
        Layout {
            planes,
            lateral,
            top_m,
            line_y,
            ridges,
            period,
            phase,
        }
    }

    /// The floor (two crossed triangle waves, at most `FLOOR · top_m`) or the highest ridge.
    fn height(&self, x: f64, y: f64) -> f64 {
        let floor = 0.5
            * FLOOR
            * self.top_m
            * (triangle(x / self.period.0 + self.phase.0)
                + triangle(y / self.period.1 + self.phase.1));
        self.ridges
            .iter()
            .map(|r| r.height(x, y, self.line_y))
            .fold(floor, f64::max)
    }

    /// Raises `heights` to the pinnacles. Every pinnacle's draws are taken whether or not it is
    /// placed, so that one refused pinnacle does not move the others.
    fn add_pinnacles(&self, heights: &mut [f64], draws: &mut Draws) {
        let (planes, lateral) = (self.planes, self.lateral);
        let (x_last, y_last) = ((planes - 1) as f64, (lateral - 1) as f64);
        let ends = [(0.0, self.line_y), (x_last, self.line_y)];
        for _ in 0..(planes * lateral / CELLS_PER_PINNACLE) {
            let (cx, cy) = (x_last * draws.unit(), y_last * draws.unit());
            let radius = draws.within(PINNACLE_RADIUS);
            let tip = self.top_m * draws.within(PINNACLE_TIP);
            let near_end = ends.iter().any(|&(ex, ey)| {
                let (dx, dy) = (cx - ex, cy - ey);
                dx * dx + dy * dy < (radius + 2.0) * (radius + 2.0)
            });
            let in_canyon = self
                .ridges
                .iter()
                .any(|r| r.canyon_near(cx, cy, radius, self.line_y));
            if near_end || in_canyon {
                continue;
            }
            let x0 = (cx - radius).floor().max(0.0) as usize;
            let x1 = ((cx + radius).floor() as usize).min(planes - 1);
            let y0 = (cy - radius).floor().max(0.0) as usize;
            let y1 = ((cy + radius).floor() as usize).min(lateral - 1);
            for x in x0..=x1 {
                for y in y0..=y1 {
                    let (dx, dy) = (x as f64 - cx, y as f64 - cy);
                    let shape = 1.0 - (dx * dx + dy * dy) / (radius * radius);
                    if shape > 0.0 {
                        let h = &mut heights[x * lateral + y];
                        *h = h.max(tip * shape);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
#[path = "relief_tests.rs"]
mod tests;
