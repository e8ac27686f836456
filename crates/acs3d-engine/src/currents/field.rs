//! The gridded current field: u and v on strictly increasing x, y and depth axes, bilinear in
//! x and y, linear in depth, missing values (land, below the seabed) never interpolated across.

use super::CurrentError;

/// Horizontal currents `u` (towards +x, east) and `v` (towards +y, north) in m/s on a grid of
/// `x` × `y` (metres, map coordinates) × `depth` (metres below the surface, positive down).
///
/// Values are stored depth-major: index `(k · ny + j) · nx + i` for depth `k`, row `j`, column
/// `i`; NaN marks a missing value. A model's fill values on land and below its seabed become
/// NaN, and any interpolation that would touch one gives "no current": the point is refused
/// rather than given a current made up from water on one side and nothing on the other.
#[derive(Debug, Clone)]
pub struct CurrentField {
    x: Vec<f64>,
    y: Vec<f64>,
    depth: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl PartialEq for CurrentField {
    /// Missing values (NaN) equal each other, so that two reads of one file compare equal.
    fn eq(&self, other: &Self) -> bool {
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
        };
        self.x == other.x
            && self.y == other.y
            && self.depth == other.depth
            && same(&self.u, &other.u)
            && same(&self.v, &other.v)
    }
}

fn check_axis(axis: &'static str, values: &[f64], min_len: usize) -> Result<(), CurrentError> {
    if values.len() < min_len {
        return Err(CurrentError::InvalidAxis {
            axis,
            reason: format!("{} values, at least {min_len} needed", values.len()),
        });
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(CurrentError::InvalidAxis {
            axis,
            reason: format!("value {bad} is not finite"),
        });
    }
    if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
        return Err(CurrentError::InvalidAxis {
            axis,
            reason: format!("not strictly increasing ({} then {})", w[0], w[1]),
        });
    }
    Ok(())
}

/// Where `p` falls on an increasing axis: the lower index and the fraction towards the next
/// value, or `None` outside `[first, last]`. On a one-value axis only that value is inside.
fn locate(axis: &[f64], p: f64) -> Option<(usize, f64)> {
    let (first, last) = (axis[0], axis[axis.len() - 1]);
    if !(first..=last).contains(&p) {
        return None;
    }
    if axis.len() == 1 {
        return Some((0, 0.0));
    }
    let i = cell_of(axis, p);
    Some((i, (p - axis[i]) / (axis[i + 1] - axis[i])))
}

/// The last index whose value is ≤ `p`, kept below the end so that i + 1 exists, for `p` in
/// `[first, last]` of an increasing axis of at least 2 values: what
/// `partition_point(|a| a <= p) − 1` (capped at len − 2) gives, found from the axis's mean
/// spacing and checked against its neighbours (a binary search only when that guess is more
/// than two cells off), since on the evenly spaced grids of ocean models the search was most
/// of a segment's time.
#[inline]
pub(crate) fn cell_of(axis: &[f64], p: f64) -> usize {
    let n = axis.len();
    let span = axis[n - 1] - axis[0];
    let guess = ((p - axis[0]) / span * (n - 1) as f64) as usize;
    let mut i = guess.min(n - 2);
    for _ in 0..3 {
        if i + 2 < n && axis[i + 1] <= p {
            i += 1;
        } else if i > 0 && axis[i] > p {
            i -= 1;
        } else {
            return i;
        }
    }
    (axis.partition_point(|&a| a <= p).max(1) - 1).min(n - 2)
}

/// Where a point falls in a field's grid, found once and evaluated on any field of the same
/// axes (the steps of a [`super::CurrentSeries`]): the same corners, weights and arithmetic as
/// [`CurrentField::at`], so that a series constant in time gives that function's values bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stencil {
    cx: (usize, f64),
    cy: (usize, f64),
    levels: Levels,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Levels {
    /// One level holds (a one-level field, or a weight of 0 on the level below).
    One(usize),
    /// Linear between level k and k + 1 with weight fz on k + 1.
    Two(usize, f64),
}

impl CurrentField {
    /// Checks the axes (x and y at least 2 values for bilinear interpolation, depth at least 1;
    /// all finite and strictly increasing, depth ≥ 0) and the value counts. Values must be
    /// finite or NaN (missing).
    ///
    /// One depth level stands for the whole water column (a surface or depth-averaged field).
    pub fn new(
        x: Vec<f64>,
        y: Vec<f64>,
        depth: Vec<f64>,
        u: Vec<f64>,
        v: Vec<f64>,
    ) -> Result<Self, CurrentError> {
        check_axis("x", &x, 2)?;
        check_axis("y", &y, 2)?;
        check_axis("depth", &depth, 1)?;
        if depth[0] < 0.0 {
            return Err(CurrentError::InvalidAxis {
                axis: "depth",
                reason: format!(
                    "first level {} m is above the surface (depth is positive down)",
                    depth[0]
                ),
            });
        }
        let expected = x.len() * y.len() * depth.len();
        for (component, values) in [("u", &u), ("v", &v)] {
            if values.len() != expected {
                return Err(CurrentError::Count {
                    component,
                    expected,
                    found: values.len(),
                });
            }
            if let Some(index) = values.iter().position(|v| v.is_infinite()) {
                return Err(CurrentError::NotFinite {
                    component,
                    index,
                    value: values[index],
                });
            }
        }
        Ok(Self { x, y, depth, u, v })
    }

    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    pub fn depth(&self) -> &[f64] {
        &self.depth
    }

    /// The current at grid node (column i, row j, level k); `None` where missing.
    pub fn value(&self, i: usize, j: usize, k: usize) -> Option<[f64; 2]> {
        let index = (k * self.y.len() + j) * self.x.len() + i;
        let (u, v) = (self.u[index], self.v[index]);
        (!u.is_nan() && !v.is_nan()).then_some([u, v])
    }

    /// Refuses node depths the field does not cover: deeper than its deepest level (above the
    /// shallowest level the shallowest holds, see [`CurrentField::at`]; a one-level field
    /// covers every depth).
    pub fn check_depths(&self, min_m: f64, max_m: f64) -> Result<(), CurrentError> {
        let (first_m, last_m) = (self.depth[0], self.depth[self.depth.len() - 1]);
        let covered = |d: f64| d >= 0.0 && (self.depth.len() == 1 || d <= last_m);
        if covered(min_m) && covered(max_m) {
            Ok(())
        } else {
            Err(CurrentError::DepthsOutside {
                min_m,
                max_m,
                first_m,
                last_m,
            })
        }
    }

    /// Bytes the field holds: its three axes and two components, f64 each.
    pub fn memory_bytes(&self) -> u64 {
        let values = self.x.len() + self.y.len() + self.depth.len() + self.u.len() + self.v.len();
        (values * std::mem::size_of::<f64>() + std::mem::size_of::<Self>()) as u64
    }

    /// The largest current speed |c| at any node with data (0 for a field without data).
    pub fn max_speed(&self) -> f64 {
        self.u
            .iter()
            .zip(&self.v)
            .map(|(u, v)| u.hypot(*v))
            .filter(|s| !s.is_nan())
            .fold(0.0, f64::max)
    }

    /// Bilinear in (x, y) on level k; `None` if a corner with a non-zero weight is missing
    /// (a point exactly on a grid line next to land keeps the water value on its own line).
    fn on_level(&self, (i, fx): (usize, f64), (j, fy): (usize, f64), k: usize) -> Option<[f64; 2]> {
        let corners = [
            (i, j, (1.0 - fx) * (1.0 - fy)),
            (i + 1, j, fx * (1.0 - fy)),
            (i, j + 1, (1.0 - fx) * fy),
            (i + 1, j + 1, fx * fy),
        ];
        let mut sum = [0.0, 0.0];
        for (ci, cj, weight) in corners {
            if weight != 0.0 {
                let c = self.value(ci, cj, k)?;
                sum[0] += weight * c[0];
                sum[1] += weight * c[1];
            }
        }
        Some(sum)
    }

    /// The current at (east, north) metres and `depth` metres below the surface: bilinear in
    /// x and y, linear between the two levels around `depth`. Between the surface and the
    /// shallowest level the shallowest level holds (models put their first level at or just
    /// under the surface); a one-level field holds at every depth. `None` above the surface, outside the grid, below the deepest level,
    /// or where a value the interpolation needs is missing.
    pub fn at(&self, east: f64, north: f64, depth: f64) -> Option<[f64; 2]> {
        if depth.is_nan() || depth < 0.0 {
            return None;
        }
        let cx = locate(&self.x, east)?;
        let cy = locate(&self.y, north)?;
        if self.depth.len() == 1 {
            return self.on_level(cx, cy, 0);
        }
        let (k, fz) = locate(&self.depth, depth.max(self.depth[0]))?;
        // Linear in depth; a level with weight 0 is not needed (as for corners above).
        if fz == 0.0 {
            return self.on_level(cx, cy, k);
        }
        let lower = self.on_level(cx, cy, k + 1)?;
        if fz == 1.0 {
            return Some(lower);
        }
        let upper = self.on_level(cx, cy, k)?;
        Some([
            upper[0] + fz * (lower[0] - upper[0]),
            upper[1] + fz * (lower[1] - upper[1]),
        ])
    }
    /// The stencil of ([`CurrentField::at`]'s) point, or `None` where that function finds the
    /// point outside the axes (a missing value is found only when the stencil is evaluated).
    pub(crate) fn stencil(&self, east: f64, north: f64, depth: f64) -> Option<Stencil> {
        if depth.is_nan() || depth < 0.0 {
            return None;
        }
        let cx = locate(&self.x, east)?;
        let cy = locate(&self.y, north)?;
        let levels = if self.depth.len() == 1 {
            Levels::One(0)
        } else {
            let (k, fz) = locate(&self.depth, depth.max(self.depth[0]))?;
            if fz == 0.0 {
                Levels::One(k)
            } else if fz == 1.0 {
                Levels::One(k + 1)
            } else {
                Levels::Two(k, fz)
            }
        };
        Some(Stencil { cx, cy, levels })
    }

    /// The current at a stencil of a field with the same axes; `None` where a value it needs
    /// is missing.
    pub(crate) fn eval(&self, s: &Stencil) -> Option<[f64; 2]> {
        match s.levels {
            Levels::One(k) => self.on_level(s.cx, s.cy, k),
            Levels::Two(k, fz) => {
                let lower = self.on_level(s.cx, s.cy, k + 1)?;
                let upper = self.on_level(s.cx, s.cy, k)?;
                Some([
                    upper[0] + fz * (lower[0] - upper[0]),
                    upper[1] + fz * (lower[1] - upper[1]),
                ])
            }
        }
    }

    /// The same axes: steps of one series must share them.
    pub(crate) fn same_axes(&self, other: &CurrentField) -> bool {
        self.x == other.x && self.y == other.y && self.depth == other.depth
    }

    /// a + f·(b − a) value by value, for two fields with the same axes (eq. C3).
    pub(crate) fn lerp(a: &CurrentField, b: &CurrentField, f: f64) -> CurrentField {
        let mix = |x: &[f64], y: &[f64]| -> Vec<f64> {
            x.iter().zip(y).map(|(x, y)| x + f * (y - x)).collect()
        };
        CurrentField {
            x: a.x.clone(),
            y: a.y.clone(),
            depth: a.depth.clone(),
            u: mix(&a.u, &b.u),
            v: mix(&a.v, &b.v),
        }
    }

    /// The mean of fields with the same axes, value by value; missing where any is missing.
    pub(crate) fn mean_of(fields: &[CurrentField]) -> CurrentField {
        let first = &fields[0];
        let n = fields.len() as f64;
        let mean = |pick: fn(&CurrentField) -> &[f64]| -> Vec<f64> {
            (0..pick(first).len())
                .map(|index| fields.iter().map(|f| pick(f)[index]).sum::<f64>() / n)
                .collect()
        };
        CurrentField {
            x: first.x.clone(),
            y: first.y.clone(),
            depth: first.depth.clone(),
            u: mean(|f| &f.u),
            v: mean(|f| &f.v),
        }
    }
}
