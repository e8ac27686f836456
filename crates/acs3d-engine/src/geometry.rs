//! Exact obstacle tests for one segment: spheres (closest point) and a bilinear seabed (per-cell quadratic).

use nalgebra::Vector3;

use crate::terrain::Terrain;

/// A spherical obstacle (paper §2, Fig. 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub centre: Vector3<f64>,
    pub radius: f64,
}

impl Sphere {
    pub fn new(centre: [f64; 3], radius: f64) -> Self {
        Sphere {
            centre: Vector3::new(centre[0], centre[1], centre[2]),
            radius,
        }
    }
}

/// Closest distance from point `p` to the segment `a`–`b`.
pub fn segment_point_distance(a: &Vector3<f64>, b: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    (a + ab * t - p).norm()
}

/// Definition 1 for spheres: the segment is blocked iff its closest distance to the centre is
/// below the radius plus `margin`; a tangent segment is allowed.
pub fn segment_clears_sphere(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    sphere: &Sphere,
    margin: f64,
) -> bool {
    segment_point_distance(a, b, &sphere.centre) >= sphere.radius + margin
}

/// A point in terrain-table coordinates: continuous 0-based row and column, and height in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TablePoint {
    pub row: f64,
    pub col: f64,
    pub height: f64,
}

/// Heights within this distance of the surface count as touching it at an exempt endpoint
/// (the paper's start and goal sit exactly on the seabed).
const TOUCH_TOLERANCE: f64 = 1e-9;

/// Definition 1 for a seabed: true iff the segment `a`–`b` stays strictly more than `clearance`
/// metres above the bilinear interpolation of `terrain` at every point.
///
/// An endpoint flagged exempt (the start or the goal) may touch the surface, provided the segment
/// leaves it upwards. The test is exact: over each table cell the segment crosses, surface minus
/// segment height is a quadratic in the segment parameter, whose maximum is checked in closed form.
pub fn segment_clears_terrain(
    terrain: &Terrain,
    a: TablePoint,
    b: TablePoint,
    clearance: f64,
    exempt_a: bool,
    exempt_b: bool,
) -> bool {
    // Above every table value in the cells the segment can touch: clear without the per-cell
    // test (the bilinear surface never exceeds its cell corners).
    let lowest = a.height.min(b.height) - clearance;
    if lowest > terrain.max_height() || lowest > local_max(terrain, a, b) {
        return true;
    }
    let max_row = (terrain.rows() - 1) as f64;
    let max_col = (terrain.cols() - 1) as f64;
    let (d_row, d_col, d_z) = (b.row - a.row, b.col - a.col, b.height - a.height);
    let mut breaks: [f64; 64] = [0.0; 64];
    let mut n_breaks = 0;
    let push = |s: f64, breaks: &mut [f64; 64], n: &mut usize| {
        if s > 0.0 && s < 1.0 && *n < breaks.len() {
            breaks[*n] = s;
            *n += 1;
        }
    };
    for (start, delta) in [(a.row, d_row), (a.col, d_col)] {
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
    // Long segments (over 60 grid lines) fall back to the general path below, split evenly.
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
        let r0 = ((a.row + d_row * mid).clamp(0.0, max_row).floor()).min((max_row - 1.0).max(0.0));
        let c0 = ((a.col + d_col * mid).clamp(0.0, max_col).floor()).min((max_col - 1.0).max(0.0));
        let (ri, ci) = (r0 as usize, c0 as usize);
        let ri1 = (ri + 1).min(terrain.rows() - 1);
        let ci1 = (ci + 1).min(terrain.cols() - 1);
        let h00 = terrain.height(ri, ci);
        let coef_r = terrain.height(ri1, ci) - h00;
        let coef_c = terrain.height(ri, ci1) - h00;
        let coef_rc =
            terrain.height(ri1, ci1) - terrain.height(ri1, ci) - terrain.height(ri, ci1) + h00;
        let (ar, ac) = (a.row - r0, a.col - c0);
        // f(s) = surface(s) + clearance − z(s) = q2·s² + q1·s + q0 within this cell.
        let q2 = coef_rc * d_row * d_col;
        let q1 = coef_r * d_row + coef_c * d_col + coef_rc * (ar * d_col + ac * d_row) - d_z;
        let q0 = h00 + coef_r * ar + coef_c * ac + coef_rc * ar * ac - a.height + clearance;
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
            // Touching at an exempt endpoint: the segment must rise away from the surface.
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
        previous = next;
    }
    true
}

/// Largest table value over the cells spanned by the segment's bounding box.
fn local_max(terrain: &Terrain, a: TablePoint, b: TablePoint) -> f64 {
    let clamp_row = |v: f64| v.clamp(0.0, (terrain.rows() - 1) as f64);
    let clamp_col = |v: f64| v.clamp(0.0, (terrain.cols() - 1) as f64);
    let r0 = clamp_row(a.row.min(b.row).floor()) as usize;
    let r1 = clamp_row(a.row.max(b.row).ceil()) as usize;
    let c0 = clamp_col(a.col.min(b.col).floor()) as usize;
    let c1 = clamp_col(a.col.max(b.col).ceil()) as usize;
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
    use crate::terrain::parse_csv_matrix;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn definition_1_sphere_blocks_below_radius_and_allows_tangent() {
        let s = Sphere {
            centre: v(0.0, 0.0, 0.0),
            radius: 1.0,
        };
        assert!(!segment_clears_sphere(
            &v(-2.0, 0.5, 0.0),
            &v(2.0, 0.5, 0.0),
            &s,
            0.0
        ));
        assert!(
            segment_clears_sphere(&v(-2.0, 1.0, 0.0), &v(2.0, 1.0, 0.0), &s, 0.0),
            "tangent is allowed"
        );
        assert!(
            !segment_clears_sphere(&v(-2.0, 1.0, 0.0), &v(2.0, 1.0, 0.0), &s, 0.1),
            "margin widens it"
        );
        // The closest point is an endpoint when the segment points away.
        assert!(segment_clears_sphere(
            &v(1.5, 0.0, 0.0),
            &v(3.0, 0.0, 0.0),
            &s,
            0.0
        ));
        assert_eq!(
            segment_point_distance(&v(1.5, 0.0, 0.0), &v(3.0, 0.0, 0.0), &v(0.0, 0.0, 0.0)),
            1.5
        );
    }

    fn sampled_clear(t: &Terrain, a: TablePoint, b: TablePoint, samples: usize) -> bool {
        (1..samples).all(|i| {
            let s = i as f64 / samples as f64;
            let z = a.height + (b.height - a.height) * s;
            z > t.bilinear(a.row + (b.row - a.row) * s, a.col + (b.col - a.col) * s)
        })
    }

    #[test]
    fn definition_1_seabed_exact_test_catches_a_ridge_between_nodes() {
        // A ridge in the middle row: both end nodes are above ground but the straight line is not.
        let t = parse_csv_matrix("0,0,0\n0,900,0\n0,0,0\n").unwrap();
        let a = TablePoint {
            row: 0.0,
            col: 1.0,
            height: 500.0,
        };
        let b = TablePoint {
            row: 2.0,
            col: 1.0,
            height: 500.0,
        };
        assert!(!segment_clears_terrain(&t, a, b, 0.0, false, false));
        let high = TablePoint { height: 950.0, ..a };
        assert!(segment_clears_terrain(
            &t,
            high,
            TablePoint { height: 950.0, ..b },
            0.0,
            false,
            false
        ));
        assert!(!segment_clears_terrain(
            &t,
            high,
            TablePoint { height: 950.0, ..b },
            100.0,
            false,
            false
        ));
        // A diagonal crossing a saddle: the bilinear surface is curved along it.
        let diag_a = TablePoint {
            row: 0.0,
            col: 0.0,
            height: 230.0,
        };
        let diag_b = TablePoint {
            row: 2.0,
            col: 2.0,
            height: 230.0,
        };
        assert_eq!(
            segment_clears_terrain(&t, diag_a, diag_b, 0.0, false, false),
            sampled_clear(&t, diag_a, diag_b, 100_000)
        );
    }

    #[test]
    fn exempt_endpoint_on_the_surface_must_leave_upwards() {
        let t = parse_csv_matrix("800,800,800\n800,800,800\n800,800,0\n").unwrap(); // min 0 keeps 800
        let start = TablePoint {
            row: 0.0,
            col: 0.0,
            height: 800.0,
        };
        let up = TablePoint {
            row: 1.0,
            col: 1.0,
            height: 1000.0,
        };
        let flat = TablePoint {
            row: 1.0,
            col: 1.0,
            height: 800.0,
        };
        assert!(segment_clears_terrain(&t, start, up, 0.0, true, false));
        assert!(
            !segment_clears_terrain(&t, start, up, 0.0, false, false),
            "not exempt: touching is blocked"
        );
        assert!(
            !segment_clears_terrain(&t, start, flat, 0.0, true, true),
            "running along the surface is blocked"
        );
        assert!(
            segment_clears_terrain(&t, up, start, 0.0, false, true),
            "arriving at an exempt goal from above"
        );
    }
}
