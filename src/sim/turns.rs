//! A joint turned on a schedule of its own in a generated demonstration: a hitter's pelvis and
//! trunk rotations, which lead the arms and the bat (the kinematic sequence of Welch et al. 1995,
//! J. Orthop. Sports Phys. Ther. 22:193), while inverse kinematics places the other joints
//! around them.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};

/// One joint's turn: from `from_deg` to `to_deg` along a minimum-jerk profile between
/// `start_s` and `end_s` of the demonstration's time (its fastest moment half-way), at rest
/// before and after.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyTurn {
    /// The driven joint it turns.
    pub joint: String,
    /// Its angle before the turn (deg).
    pub from_deg: f64,
    /// Its angle after the turn (deg).
    pub to_deg: f64,
    /// When the turn starts (s from the demonstration's start).
    pub start_s: f64,
    /// When it ends (s).
    pub end_s: f64,
}

impl BodyTurn {
    /// Checks the numbers, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        if self.joint.is_empty() {
            return Err(Error::invalid("joint", "must name a driven joint"));
        }
        check_range("from_deg", self.from_deg, -360.0, 360.0)?;
        check_range("to_deg", self.to_deg, -360.0, 360.0)?;
        check_range("start_s", self.start_s, 0.0, 10.0)?;
        check_range("end_s", self.end_s, self.start_s + 1e-3, 10.0)
    }

    /// The joint's angle at `t` s of the demonstration (rad).
    pub fn angle_at(&self, t: f64) -> f64 {
        let u = (t - self.start_s) / (self.end_s - self.start_s);
        (self.from_deg + (self.to_deg - self.from_deg) * min_jerk(u)).to_radians()
    }
}

/// The minimum-jerk profile 10u³ − 15u⁴ + 6u⁵ (Flash & Hogan 1985, J. Neurosci. 5:1688) at
/// progress `u`, clamped into [0, 1]: 0 → 1 with zero speed and acceleration at both ends,
/// fastest at `u` = ½.
pub fn min_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_rests_before_and_after_and_is_fastest_half_way() {
        let turn = BodyTurn {
            joint: "pelvis_rotation".into(),
            from_deg: -40.0,
            to_deg: 50.0,
            start_s: 0.1,
            end_s: 0.5,
        };
        assert!((turn.angle_at(0.0) - (-40f64).to_radians()).abs() < 1e-12);
        assert!((turn.angle_at(0.9) - 50f64.to_radians()).abs() < 1e-12);
        assert!((turn.angle_at(0.3) - 5f64.to_radians()).abs() < 1e-12);
        let speed = |t: f64| (turn.angle_at(t + 1e-6) - turn.angle_at(t - 1e-6)) / 2e-6;
        assert!(speed(0.3) > speed(0.2) && speed(0.3) > speed(0.4));
        // Minimum jerk peaks at 1.875 times the mean speed.
        let mean = 90f64.to_radians() / 0.4;
        assert!((speed(0.3) / mean - 1.875).abs() < 1e-6);
        assert!(turn.validate().is_ok());
        let backwards = BodyTurn {
            end_s: 0.05,
            ..turn
        };
        assert!(
            backwards
                .validate()
                .unwrap_err()
                .to_string()
                .contains("end_s")
        );
    }
}
