//! The seabed under one horizontal segment, prepared once and tested for many end heights.
//!
//! [`segment_clears_terrain`](crate::geometry::segment_clears_terrain) spends most of its time on
//! what depends only on the horizontal line (the cells crossed, their bilinear coefficients, the
//! local maximum). Between two table columns every pair of levels shares that line, so a
//! [`SegmentProfile`] computes it once; [`SegmentProfile::clears`] then evaluates the same
//! quadratics with the same arithmetic, giving the same verdict bit for bit.

use crate::terrain::Terrain;

/// Heights within this distance of the surface count as touching it at an exempt endpoint.
const TOUCH_TOLERANCE: f64 = 1e-9;

/// One cell piece [previous, next] of the segment parameter with its surface quadratic parts.
#[derive(Debug, Clone, Copy)]
struct Piece {
    previous: f64,
    next: f64,
    q2: f64,
    /// q1 without the −Δz term.
    p1: f64,
    /// q0 without the −z_a + clearance terms.
    p0: f64,
}

/// The horizontal part of the seabed test between (row, col) `a` and `b`.
#[derive(Debug, Clone, Default)]
pub struct SegmentProfile {
    max_height: f64,
    local_max: f64,
    pieces: Vec<Piece>,
}

impl SegmentProfile {
    /// Prepares the segment from table point (`a_row`, `a_col`) to (`b_row`, `b_col`).
    pub fn new(terrain: &Terrain, a: (f64, f64), b: (f64, f64)) -> Self {
        let mut profile = SegmentProfile::default();
        profile.reset(terrain, a, b);
        profile
    }

    /// As [`SegmentProfile::new`], reusing the allocation.
    pub fn reset(
        &mut self,
        terrain: &Terrain,
        (a_row, a_col): (f64, f64),
        (b_row, b_col): (f64, f64),
    ) {
        self.pieces.clear();
        self.max_height = terrain.max_height();
        self.local_max = local_max(terrain, a_row, a_col, b_row, b_col);
        let max_row = (terrain.rows() - 1) as f64;
        let max_col = (terrain.cols() - 1) as f64;
        let (d_row, d_col) = (b_row - a_row, b_col - a_col);
        let mut breaks: [f64; 64] = [0.0; 64];
        let mut n_breaks = 0;
        let push = |s: f64, breaks: &mut [f64; 64], n: &mut usize| {
            if s > 0.0 && s < 1.0 && *n < breaks.len() {
                breaks[*n] = s;
                *n += 1;
            }
        };
        for (start, delta) in [(a_row, d_row), (a_col, d_col)] {
            if delta != 0.0 {
                let (lo, hi) = if delta > 0.0 {
                    (start, start + delta)
                } else {
                    (start + delta, start)
                };
                let mut grid_line = lo.floor() + 1.0;
                while grid_line < hi {
                    push((grid_line - start) / delta, &mut breaks, &mut n_breaks);
                    grid_line += 1.0;
                }
            }
        }
        let mut cuts: Vec<f64> = Vec::new();
        let cut_slice: &mut [f64] = if n_breaks < breaks.len() {
            breaks[..n_breaks].sort_by(f64::total_cmp);
            &mut breaks[..n_breaks]
        } else {
            let lines = (d_row.abs() + d_col.abs()).ceil() as usize + 2;
            cuts.extend((1..lines).map(|i| i as f64 / lines as f64));
            &mut cuts[..]
        };
        let mut previous = 0.0;
        for index in 0..=cut_slice.len() {
            let next = if index < cut_slice.len() {
                cut_slice[index]
            } else {
                1.0
            };
            if next <= previous {
                continue;
            }
            let mid = 0.5 * (previous + next);
            let r0 =
                ((a_row + d_row * mid).clamp(0.0, max_row).floor()).min((max_row - 1.0).max(0.0));
            let c0 =
                ((a_col + d_col * mid).clamp(0.0, max_col).floor()).min((max_col - 1.0).max(0.0));
            let (ri, ci) = (r0 as usize, c0 as usize);
            let ri1 = (ri + 1).min(terrain.rows() - 1);
            let ci1 = (ci + 1).min(terrain.cols() - 1);
            let h00 = terrain.height(ri, ci);
            let coef_r = terrain.height(ri1, ci) - h00;
            let coef_c = terrain.height(ri, ci1) - h00;
            let coef_rc =
                terrain.height(ri1, ci1) - terrain.height(ri1, ci) - terrain.height(ri, ci1) + h00;
            let (ar, ac) = (a_row - r0, a_col - c0);
            self.pieces.push(Piece {
                previous,
                next,
                q2: coef_rc * d_row * d_col,
                p1: coef_r * d_row + coef_c * d_col + coef_rc * (ar * d_col + ac * d_row),
                p0: h00 + coef_r * ar + coef_c * ac + coef_rc * ar * ac,
            });
            previous = next;
        }
    }

    /// Whether the segment from height `za` to `zb` stays strictly more than `clearance` above
    /// the surface; exempt endpoints may touch it if the segment leaves them upwards.
    pub fn clears(&self, za: f64, zb: f64, clearance: f64, exempt_a: bool, exempt_b: bool) -> bool {
        let lowest = za.min(zb) - clearance;
        if lowest > self.max_height || lowest > self.local_max {
            return true;
        }
        let d_z = zb - za;
        for piece in &self.pieces {
            let (previous, next) = (piece.previous, piece.next);
            let q2 = piece.q2;
            let q1 = piece.p1 - d_z;
            let q0 = piece.p0 - za + clearance;
            let f = |s: f64| (q2 * s + q1) * s + q0;
            let slope = |s: f64| 2.0 * q2 * s + q1;
            let end_ok = |s: f64, exempt: bool, leaving_sign: f64| {
                let value = f(s);
                if value < -TOUCH_TOLERANCE || (!exempt && value < 0.0) {
                    return true;
                }
                if !exempt || value > TOUCH_TOLERANCE {
                    return false;
                }
                let d = slope(s) * leaving_sign;
                d < 0.0 || (d == 0.0 && q2 < 0.0)
            };
            if !end_ok(previous, previous == 0.0 && exempt_a, 1.0)
                || !end_ok(next, next == 1.0 && exempt_b, -1.0)
            {
                return false;
            }
            if q2 < 0.0 {
                let vertex = -q1 / (2.0 * q2);
                if vertex > previous && vertex < next && f(vertex) >= 0.0 {
                    return false;
                }
            }
        }
        true
    }
}

/// Largest table value over the cells spanned by the segment's bounding box.
fn local_max(terrain: &Terrain, a_row: f64, a_col: f64, b_row: f64, b_col: f64) -> f64 {
    let clamp_row = |v: f64| v.clamp(0.0, (terrain.rows() - 1) as f64);
    let clamp_col = |v: f64| v.clamp(0.0, (terrain.cols() - 1) as f64);
    let r0 = clamp_row(a_row.min(b_row).floor()) as usize;
    let r1 = clamp_row(a_row.max(b_row).ceil()) as usize;
    let c0 = clamp_col(a_col.min(b_col).floor()) as usize;
    let c1 = clamp_col(a_col.max(b_col).ceil()) as usize;
    let mut max = f64::NEG_INFINITY;
    for r in r0..=r1 {
        for c in c0..=c1 {
            max = max.max(terrain.height(r, c));
        }
    }
    max
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{TablePoint, segment_clears_terrain};
    use crate::terrain::book_terrain;

    #[test]
    fn definition_1_profile_gives_the_verdicts_of_the_direct_seabed_test() {
        let terrain = book_terrain();
        let mut checked = 0;
        for (a, b) in [
            ((0.0, 9.0), (1.0, 3.0)),
            ((4.0, 4.0), (5.0, 18.0)),
            ((7.0, 2.5), (8.0, 2.5)),
            ((19.0, 0.0), (20.0, 20.0)),
        ] {
            let profile = SegmentProfile::new(&terrain, a, b);
            for za in (0..30).map(|h| h as f64 * 100.0) {
                for zb in (0..30).map(|h| h as f64 * 100.0) {
                    for (clearance, ea, eb) in
                        [(0.0, false, false), (50.0, true, false), (0.0, false, true)]
                    {
                        let pa = TablePoint {
                            row: a.0,
                            col: a.1,
                            height: za,
                        };
                        let pb = TablePoint {
                            row: b.0,
                            col: b.1,
                            height: zb,
                        };
                        assert_eq!(
                            profile.clears(za, zb, clearance, ea, eb),
                            segment_clears_terrain(&terrain, pa, pb, clearance, ea, eb),
                            "{a:?} at {za} to {b:?} at {zb}, clearance {clearance}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 4 * 900 * 3);
    }
}
