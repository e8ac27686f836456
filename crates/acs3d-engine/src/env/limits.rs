//! Vehicle limits: the largest heading off the travel axis and the largest pitch of a segment,
//! and the largest turn between consecutive segments.

use super::EnvError;

/// Relative tolerance of the limit test, so that a segment exactly at a limit is allowed.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// `max_heading_deg` and `max_pitch_deg` of a scenario; `None` is unlimited.
///
/// A segment with forward step dx, lateral step dy and vertical step dz is allowed iff
/// |dy| ≤ dx·tan(max_heading) and |dz| ≤ √(dx² + dy²)·tan(max_pitch), each with relative
/// tolerance [`LIMIT_TOLERANCE`]. `max_turn_deg` bounds the angle between consecutive segments
/// ([`TurnLimit`]); it is a property of pairs of segments, so the allowed sets ignore it and the
/// colonies and the optimum apply it along a path.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleLimits {
    pub max_heading_deg: Option<f64>,
    pub max_pitch_deg: Option<f64>,
    pub max_turn_deg: Option<f64>,
}

impl VehicleLimits {
    pub const NONE: VehicleLimits = VehicleLimits {
        max_heading_deg: None,
        max_pitch_deg: None,
        max_turn_deg: None,
    };

    /// Refuses a limit outside 0 < v ≤ 90 degrees, naming the key.
    pub fn validate(&self) -> Result<(), EnvError> {
        for (field, value) in [
            ("max_heading_deg", self.max_heading_deg),
            ("max_pitch_deg", self.max_pitch_deg),
        ] {
            if let Some(v) = value
                && !(v > 0.0 && v <= 90.0)
            {
                return Err(EnvError::InvalidScenario {
                    field: field.into(),
                    message: format!("{v} must lie in (0, 90] degrees"),
                });
            }
        }
        if let Some(v) = self.max_turn_deg
            && !(v > 0.0 && v <= 180.0)
        {
            return Err(EnvError::InvalidScenario {
                field: "max_turn_deg".into(),
                message: format!("{v} must lie in (0, 180] degrees"),
            });
        }
        Ok(())
    }

    /// The turn limit, if one is set. `max_turn_deg = 180` allows every turn, so it is no limit:
    /// the scenario keeps the node programme and its tables (no turning columns) as without it.
    pub fn turn(&self) -> Option<TurnLimit> {
        self.max_turn_deg.filter(|&v| v < 180.0).map(TurnLimit::new)
    }

    /// tan of a limit, `None` when the limit is absent or 90° (no bound).
    fn tan_of(limit: Option<f64>) -> Option<f64> {
        limit
            .filter(|&deg| deg < 90.0)
            .map(|deg| deg.to_radians().tan())
    }

    /// The largest |dy| allowed over a forward step dx (tolerance included), if bounded.
    pub fn max_lateral(&self, dx: f64) -> Option<f64> {
        Self::tan_of(self.max_heading_deg).map(|t| dx.abs() * t * (1.0 + LIMIT_TOLERANCE))
    }

    /// The largest |dz| allowed over a forward step dx and any of the lateral steps `dys`
    /// (tolerance included), if bounded.
    pub fn max_vertical(&self, dx: f64, dys: impl Iterator<Item = f64>) -> Option<f64> {
        let t = Self::tan_of(self.max_pitch_deg)?;
        let widest = dys.fold(0.0f64, |m, dy| m.max(dy.abs()));
        Some((dx * dx + widest * widest).sqrt() * t * (1.0 + LIMIT_TOLERANCE))
    }

    /// The limit test of one segment.
    #[inline]
    pub fn allows(&self, dx: f64, dy: f64, dz: f64) -> bool {
        self.prepared().allows(dx, dy, dz)
    }

    /// The limits with their tangents computed once, for testing many segments.
    pub fn prepared(&self) -> PreparedLimits {
        PreparedLimits {
            tan_heading: Self::tan_of(self.max_heading_deg),
            tan_pitch: Self::tan_of(self.max_pitch_deg),
        }
    }

    /// Whether heading and pitch are unlimited (the segment test; a turn limit is not one).
    pub fn is_unlimited(&self) -> bool {
        self.max_heading_deg.is_none() && self.max_pitch_deg.is_none()
    }

    /// Refuses a goal that no path can reach under the limits: `travel` is the start-to-goal
    /// distance along the planes, `sideways` and `climb` the goal's lateral and vertical offset,
    /// `planes` the number of segments, `unit` the length unit for the message.
    pub fn check_reachable(
        &self,
        travel: f64,
        sideways: f64,
        climb: f64,
        segments: usize,
        unit: &str,
    ) -> Result<(), EnvError> {
        if let Some(max_dy) = self.max_lateral(travel)
            && sideways.abs() > max_dy
        {
            return Err(EnvError::InvalidScenario {
                field: "max_heading_deg".into(),
                message: format!(
                    "the goal is {:.1} {unit} sideways of the start over {segments} planes; max_heading {}° allows {:.1} {unit}",
                    sideways.abs(),
                    self.max_heading_deg.unwrap_or(90.0),
                    max_dy / (1.0 + LIMIT_TOLERANCE)
                ),
            });
        }
        // The longest horizontal run: every segment as far sideways as the heading allows.
        let horizontal = match self.max_lateral(travel) {
            Some(max_dy) => (travel * travel + max_dy * max_dy).sqrt(),
            None => f64::INFINITY,
        };
        if let Some(t) = Self::tan_of(self.max_pitch_deg)
            && climb.abs() > horizontal * t * (1.0 + LIMIT_TOLERANCE)
        {
            return Err(EnvError::InvalidScenario {
                field: "max_pitch_deg".into(),
                message: format!(
                    "the goal is {:.3} {unit} above or below the start over {:.1} {unit} of travel in {segments} planes; max_pitch {}° allows {:.3} {unit}",
                    climb.abs(),
                    travel,
                    self.max_pitch_deg.unwrap_or(90.0),
                    horizontal * t
                ),
            });
        }
        Ok(())
    }
}

/// [`VehicleLimits`] with tan(max_heading) and tan(max_pitch) at hand.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PreparedLimits {
    tan_heading: Option<f64>,
    tan_pitch: Option<f64>,
}

impl PreparedLimits {
    /// |dy| ≤ dx·tan(max_heading) and |dz| ≤ √(dx² + dy²)·tan(max_pitch), relative tolerance 1e-9.
    #[inline]
    pub fn allows(&self, dx: f64, dy: f64, dz: f64) -> bool {
        if let Some(t) = self.tan_heading
            && dy.abs() > dx.abs() * t * (1.0 + LIMIT_TOLERANCE)
        {
            return false;
        }
        if let Some(t) = self.tan_pitch
            && dz.abs() > (dx * dx + dy * dy).sqrt() * t * (1.0 + LIMIT_TOLERANCE)
        {
            return false;
        }
        true
    }

    pub fn is_unlimited(&self) -> bool {
        self.tan_heading.is_none() && self.tan_pitch.is_none()
    }

    /// The largest |dy| allowed over a forward step dx (tolerance included), if bounded.
    #[inline]
    pub fn max_lateral(&self, dx: f64) -> Option<f64> {
        self.tan_heading
            .map(|t| dx.abs() * t * (1.0 + LIMIT_TOLERANCE))
    }

    /// The largest |dz| allowed over a forward step dx and any of the lateral steps `dys`
    /// (tolerance included), if bounded.
    #[inline]
    pub fn max_vertical(&self, dx: f64, dys: impl Iterator<Item = f64>) -> Option<f64> {
        let t = self.tan_pitch?;
        let widest = dys.fold(0.0f64, |m, dy| m.max(dy.abs()));
        Some((dx * dx + widest * widest).sqrt() * t * (1.0 + LIMIT_TOLERANCE))
    }
}

/// Absolute tolerance on the cosine of a turn, so that a turn exactly at the limit is allowed.
pub const TURN_TOLERANCE: f64 = 1e-9;

/// `max_turn_deg`: at every interior node the angle between the incoming segment u and the
/// outgoing segment v (3-D vectors in the scenario's length unit) must not exceed the limit:
/// u·v ≥ |u|·|v|·(cos(max_turn) − [`TURN_TOLERANCE`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnLimit {
    pub max_turn_deg: f64,
    /// cos(max_turn) − tolerance, computed once.
    cos_min: f64,
}

impl TurnLimit {
    pub fn new(max_turn_deg: f64) -> TurnLimit {
        TurnLimit {
            max_turn_deg,
            cos_min: max_turn_deg.to_radians().cos() - TURN_TOLERANCE,
        }
    }

    /// The turn test of the node between segments `u` and `v`.
    #[inline]
    pub fn allows(&self, u: [f64; 3], v: [f64; 3]) -> bool {
        self.allows_normed(u, norm(u), v, norm(v))
    }

    /// [`TurnLimit::allows`] with |u| and |v| given, for a caller that tests one segment against
    /// many: the same expression, so the same verdict bit for bit.
    #[inline(always)]
    pub fn allows_normed(&self, u: [f64; 3], norm_u: f64, v: [f64; 3], norm_v: f64) -> bool {
        let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        dot >= norm_u * norm_v * self.cos_min
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The angle between segments `u` and `v` in degrees (0 for a zero-length segment).
pub fn turn_angle_deg(u: [f64; 3], v: [f64; 3]) -> f64 {
    let lengths = norm(u) * norm(v);
    if lengths == 0.0 {
        return 0.0;
    }
    let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    (dot / lengths).clamp(-1.0, 1.0).acos().to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vehicle_limit_rule_heading_and_pitch_with_relative_tolerance() {
        let limits = VehicleLimits {
            max_heading_deg: Some(45.0),
            max_pitch_deg: Some(30.0),
            max_turn_deg: None,
        };
        // |dy| ≤ dx·tan 45° = dx, at the limit allowed.
        assert!(limits.allows(1.0, 1.0, 0.0));
        assert!(limits.allows(1.0, -(1.0 + 0.5e-9), 0.0));
        assert!(!limits.allows(1.0, 1.0 + 1e-6, 0.0));
        // |dz| ≤ √(dx² + dy²)·tan 30°.
        let t = 30f64.to_radians().tan();
        assert!(limits.allows(1.0, 1.0, 2f64.sqrt() * t));
        assert!(!limits.allows(1.0, 1.0, 2f64.sqrt() * t * (1.0 + 1e-6)));
        assert!(!limits.allows(1.0, 0.0, 2f64.sqrt() * t));
        assert!(VehicleLimits::NONE.allows(1.0, 1e9, -1e9));
    }

    #[test]
    fn limits_out_of_range_are_refused_by_key() {
        for (h, p, key) in [
            (Some(0.0), None, "max_heading_deg"),
            (Some(90.5), None, "max_heading_deg"),
            (None, Some(-3.0), "max_pitch_deg"),
            (None, Some(f64::NAN), "max_pitch_deg"),
        ] {
            let err = VehicleLimits {
                max_heading_deg: h,
                max_pitch_deg: p,
                max_turn_deg: None,
            }
            .validate()
            .unwrap_err();
            assert!(
                matches!(&err, EnvError::InvalidScenario { field, .. } if field == key),
                "{err}"
            );
        }
        assert!(
            VehicleLimits {
                max_heading_deg: Some(90.0),
                max_pitch_deg: Some(0.1),
                max_turn_deg: None,
            }
            .validate()
            .is_ok()
        );
    }

    #[test]
    fn turn_rule_angle_between_segments_at_most_the_limit() {
        let limit = TurnLimit::new(45.0);
        // A 45° turn in the horizontal plane is allowed, a little more is not.
        assert!(limit.allows([1.0, 0.0, 0.0], [1.0, 1.0, 0.0]));
        assert!(!limit.allows([1.0, 0.0, 0.0], [1.0, 1.0 + 1e-6, 0.0]));
        // The angle is between 3-D vectors: a 45° climb after a level segment is a 45° turn.
        assert!(limit.allows([2.0, 0.0, 0.0], [3.0, 0.0, 3.0]));
        assert!((turn_angle_deg([1.0, 0.0, 0.0], [1.0, 1.0, 0.0]) - 45.0).abs() < 1e-12);
        assert!((turn_angle_deg([1.0, 1.0, 0.0], [1.0, -1.0, 0.0]) - 90.0).abs() < 1e-12);
        assert!(TurnLimit::new(180.0).allows([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]));
        for bad in [0.0, -1.0, 180.5, f64::NAN] {
            let limits = VehicleLimits {
                max_turn_deg: Some(bad),
                ..VehicleLimits::NONE
            };
            assert!(
                limits
                    .validate()
                    .unwrap_err()
                    .to_string()
                    .contains("max_turn_deg")
            );
        }
    }

    #[test]
    fn unreachable_goal_names_the_limit_and_the_shortfall() {
        let limits = VehicleLimits {
            max_heading_deg: Some(10.0),
            max_pitch_deg: None,
            max_turn_deg: None,
        };
        let err = limits
            .check_reachable(20.0, 6.0, 0.0, 20, "km")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("6.0 km sideways") && err.contains("max_heading 10° allows 3.5 km"),
            "{err}"
        );
        assert!(limits.check_reachable(20.0, 3.0, 5.0, 20, "km").is_ok());
    }
}
