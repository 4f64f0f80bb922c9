//! Ball flight through air and where it lands.
//!
//! Drag is quadratic: `F = -½ ρ C_d A |v| v` with `A = π r²` (no Magnus lift, no wind). Once the
//! ball can touch nothing but the ground, its flight is the ODE `ẍ = g + F/m`, integrated here by
//! classical RK4 at a fixed step until the ball's lowest point reaches the ground plane z = 0; the
//! landing point is interpolated within the last step.
//!
//! Scoring ([`Field`]): the field direction is a horizontal unit vector from the tee (home plate).
//! The flight distance is the landing point's displacement from the tee projected on the field
//! direction, floored at 0 m. A ball is fair when it lands within ±45° of the field direction; a
//! foul ball still scores its projection (which shrinks as cos of its spray angle), so the score is
//! continuous in the swing. A miss (no bat contact) scores 0.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, check_positive};

/// Standard gravity (m/s²), along −Z.
pub const GRAVITY: f64 = 9.81;

/// Quadratic air drag on the ball.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirDrag {
    /// Whether drag acts at all. Default true.
    pub enabled: bool,
    /// Air density ρ (kg/m³). Default 1.2.
    pub air_density: f64,
    /// Drag coefficient C_d of the ball (dimensionless). Default 0.35.
    pub drag_coefficient: f64,
}

impl Default for AirDrag {
    fn default() -> Self {
        Self {
            enabled: true,
            air_density: 1.2,
            drag_coefficient: 0.35,
        }
    }
}

impl AirDrag {
    /// Checks the fields, naming the bad one under `prefix`.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        check_positive(&format!("{prefix}.air_density"), self.air_density)?;
        check_positive(&format!("{prefix}.drag_coefficient"), self.drag_coefficient)
    }

    /// `k` in `F = -k |v| v` (kg/m) for a ball of `radius` (m); 0 when drag is off.
    pub fn k(&self, radius: f64) -> f64 {
        if self.enabled {
            0.5 * self.air_density * self.drag_coefficient * std::f64::consts::PI * radius * radius
        } else {
            0.0
        }
    }
}

/// The ball's state and constants for free flight.
#[derive(Clone, Copy, Debug)]
pub struct Projectile {
    /// Mass (kg).
    pub mass: f64,
    /// Radius (m).
    pub radius: f64,
    /// Drag constant `k` (kg/m), see [`AirDrag::k`].
    pub drag_k: f64,
}

impl Projectile {
    /// Acceleration (m/s²) at velocity `v` (m/s).
    pub fn acceleration(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -GRAVITY) - v * (self.drag_k / self.mass * v.norm())
    }
}

/// Where and when a free flight ended.
#[derive(Clone, Debug)]
pub struct Landing {
    /// Ball centre when its lowest point touches z = 0 (m); `z` equals the radius.
    pub point: Vector3<f64>,
    /// Velocity at landing (m/s).
    pub velocity: Vector3<f64>,
    /// Flight time from the start of the integration (s).
    pub time: f64,
    /// (time since the start of the integration (s), ball centre (m)) along the way, one every
    /// `sample_every` steps, ending at the landing point.
    pub path: Vec<(f64, Vector3<f64>)>,
}

/// Integrates a free flight from position `p` (m) and velocity `v` (m/s) with RK4 steps of `dt`
/// seconds until the ball touches the ground, or for at most `max_time` seconds (then the last
/// state is returned as the landing). Every `sample_every`-th state goes into [`Landing::path`].
pub fn fly_to_ground(
    ball: &Projectile,
    mut p: Vector3<f64>,
    mut v: Vector3<f64>,
    dt: f64,
    max_time: f64,
    sample_every: usize,
) -> Landing {
    let sample_every = sample_every.max(1);
    let mut path = vec![(0.0, p)];
    let mut t = 0.0;
    let mut step = 0usize;
    if p.z <= ball.radius {
        return Landing {
            point: p,
            velocity: v,
            time: 0.0,
            path,
        };
    }
    while t < max_time {
        let (p1, v1) = rk4_step(ball, &p, &v, dt);
        step += 1;
        if p1.z <= ball.radius {
            // Linear interpolation of the crossing within the step (error ~ a·dt²/8).
            let s = (p.z - ball.radius) / (p.z - p1.z);
            let point = p + (p1 - p) * s;
            let velocity = v + (v1 - v) * s;
            path.push((t + s * dt, point));
            return Landing {
                point: Vector3::new(point.x, point.y, ball.radius),
                velocity,
                time: t + s * dt,
                path,
            };
        }
        p = p1;
        v = v1;
        t += dt;
        if step.is_multiple_of(sample_every) {
            path.push((t, p));
        }
    }
    path.push((t, p));
    Landing {
        point: p,
        velocity: v,
        time: t,
        path,
    }
}

fn rk4_step(
    ball: &Projectile,
    p: &Vector3<f64>,
    v: &Vector3<f64>,
    dt: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let a1 = ball.acceleration(v);
    let v2 = v + a1 * (dt / 2.0);
    let a2 = ball.acceleration(&v2);
    let v3 = v + a2 * (dt / 2.0);
    let a3 = ball.acceleration(&v3);
    let v4 = v + a3 * dt;
    let a4 = ball.acceleration(&v4);
    let p_next = p + (v + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
    let v_next = v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
    (p_next, v_next)
}

/// The field: where home plate (the tee) is and which way the ball should go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// The tee's ground position (m).
    pub home: Vector2<f64>,
    /// Unit horizontal vector from home plate to centre field.
    pub direction: Vector2<f64>,
    /// Half-angle of fair territory about `direction` (rad); 45° in baseball.
    pub fair_half_angle: f64,
}

impl Field {
    /// A field with home at `home` facing `direction` (normalised; +X when zero).
    pub fn new(home: Vector2<f64>, direction: Vector2<f64>) -> Self {
        let direction = if direction.norm() > 0.0 {
            direction.normalize()
        } else {
            Vector2::x()
        };
        Self {
            home,
            direction,
            fair_half_angle: std::f64::consts::FRAC_PI_4,
        }
    }

    /// Flight distance (m) of a ball that lands at `point`: its displacement from home projected
    /// on the field direction, floored at 0.
    pub fn distance(&self, point: &Vector2<f64>) -> f64 {
        (point - self.home).dot(&self.direction).max(0.0)
    }

    /// Angle (deg) of `point` from the field direction, positive to the left (counter-clockwise).
    pub fn spray_angle_deg(&self, point: &Vector2<f64>) -> f64 {
        let d = point - self.home;
        let along = d.dot(&self.direction);
        let left = self.direction.x * d.y - self.direction.y * d.x;
        left.atan2(along).to_degrees()
    }

    /// Whether a ball landing at `point` is fair.
    pub fn is_fair(&self, point: &Vector2<f64>) -> bool {
        (point - self.home).norm() > 0.0
            && self.spray_angle_deg(point).abs().to_radians() <= self.fair_half_angle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vacuum_flight_matches_closed_form() {
        let ball = Projectile {
            mass: 0.145,
            radius: 0.0366,
            drag_k: 0.0,
        };
        let (h, v, angle) = (1.0, 30.0, 30f64.to_radians());
        let landing = fly_to_ground(
            &ball,
            Vector3::new(0.0, 0.0, h + ball.radius),
            Vector3::new(v * angle.cos(), 0.0, v * angle.sin()),
            1e-3,
            20.0,
            10,
        );
        let (vx, vz) = (v * angle.cos(), v * angle.sin());
        let t = (vz + (vz * vz + 2.0 * GRAVITY * h).sqrt()) / GRAVITY;
        // RK4 is exact for constant acceleration; only the linear interpolation of the crossing
        // errs: a·dt²/8 = 1.2 µm in height, i.e. ~0.1 µs over the descent at ~16 m/s, ~2 µm in x.
        assert!(
            (landing.point.x - vx * t).abs() < 1e-5,
            "{} vs {}",
            landing.point.x,
            vx * t
        );
        assert!((landing.time - t).abs() < 1e-6);
    }

    #[test]
    fn field_scores_projection_and_fairness() {
        let f = Field::new(Vector2::zeros(), Vector2::x());
        assert_eq!(f.distance(&Vector2::new(30.0, 40.0)), 30.0);
        assert!(!f.is_fair(&Vector2::new(30.0, 40.0)));
        assert!(f.is_fair(&Vector2::new(40.0, -30.0)));
        assert_eq!(f.distance(&Vector2::new(-5.0, 1.0)), 0.0);
        assert!((f.spray_angle_deg(&Vector2::new(1.0, 1.0)) - 45.0).abs() < 1e-12);
    }
}
