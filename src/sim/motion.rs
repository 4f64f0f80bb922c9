//! A body's motion within one physics step, as the exact-time queries see it, and the bounds
//! that let them skip steps where nothing can touch.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d::query::NonlinearRigidMotion;

use crate::sim::convert::{to_pose, to_vec};

/// A rigid motion between two poses over `dt`: constant velocity of the point `center` (body
/// frame) and constant angular velocity, as parry3d's nonlinear shape casts take it.
pub struct Interpolated {
    start: Isometry3<f64>,
    center: Vector3<f64>,
    /// Velocity of the centre (m/s).
    pub linvel: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angvel: Vector3<f64>,
}

impl Interpolated {
    /// The path of `center` over the motion: from its start to its end position (m, world).
    pub fn center_path(&self, dt: f64) -> (Vector3<f64>, Vector3<f64>) {
        let c0 = (self.start * Point3::from(self.center)).coords;
        (c0, c0 + self.linvel * dt)
    }

    /// The path of the body point `point` (body frame) over the motion, as the straight segment
    /// from its start to its end position (m, world) and a bound on how far the true path, an arc
    /// about the centre's path, strays from that segment (m); `None` when the motion turns by more
    /// than a radian, where the bound is not kept.
    pub fn point_path(
        &self,
        point: &Vector3<f64>,
        dt: f64,
    ) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
        let turn = self.angvel.norm() * dt;
        // (A NaN turn is not within a radian either.)
        if turn.is_nan() || turn > 1.0 {
            return None;
        }
        let (c0, c1) = self.center_path(dt);
        let arm = self.start.rotation * (point - self.center);
        let end_arm = UnitQuaternion::from_scaled_axis(self.angvel * dt) * arm;
        // An arc of angle θ ≤ 1 rad and radius r strays from its chord by at most r·θ²/8 at equal
        // fractions of the motion; twice that is kept for rounding.
        Some((c0 + arm, c1 + end_arm, arm.norm() * turn * turn / 4.0))
    }

    /// The motion from `p0` to `p1` over `dt` seconds about the body point `center`.
    pub fn between(
        p0: &Isometry3<f64>,
        p1: &Isometry3<f64>,
        center: Vector3<f64>,
        dt: f64,
    ) -> Self {
        let c0 = p0 * Point3::from(center);
        let c1 = p1 * Point3::from(center);
        let turn: UnitQuaternion<f64> = p1.rotation * p0.rotation.inverse();
        Self {
            start: *p0,
            center,
            linvel: (c1 - c0) / dt,
            angvel: turn.scaled_axis() / dt,
        }
    }

    /// The pose at time `t` into the motion.
    pub fn at(&self, t: f64) -> Isometry3<f64> {
        let c0 = (self.start * Point3::from(self.center)).coords;
        let turn = UnitQuaternion::from_scaled_axis(self.angvel * t);
        let rotation = turn * self.start.rotation;
        let c = c0 + self.linvel * t;
        let origin = c - rotation * self.center;
        Isometry3::from_parts(origin.into(), rotation)
    }

    /// The parry3d motion of a shape placed at `in_body` on this body.
    pub fn parry(&self, in_body: &Isometry3<f64>) -> NonlinearRigidMotion {
        let local_center = in_body.inverse() * Point3::from(self.center);
        NonlinearRigidMotion::new(
            to_pose(&(self.start * in_body)),
            to_vec(&local_center.coords),
            to_vec(&self.linvel),
            to_vec(&self.angvel),
        )
    }
}

/// Distance from `p` to the segment from `a` to `b` (m).
pub fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_clamps_to_the_ends() {
        let (a, b) = (Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(segment_distance(&Vector3::new(0.5, 2.0, 0.0), &a, &b), 2.0);
        assert_eq!(segment_distance(&Vector3::new(-3.0, 4.0, 0.0), &a, &b), 5.0);
        assert_eq!(segment_distance(&Vector3::new(2.0, 0.0, 0.0), &a, &a), 2.0);
    }

    #[test]
    fn every_point_of_the_body_stays_near_the_centre_path() {
        let p0 = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.2, -0.4, 0.9));
        let p1 = Isometry3::new(Vector3::new(0.6, -0.1, 0.5), Vector3::new(1.1, 0.3, -0.2));
        let centre = Vector3::new(0.05, 0.0, 0.4);
        let m = Interpolated::between(&p0, &p1, centre, 0.001);
        let (c0, c1) = m.center_path(0.001);
        let point = Point3::new(0.3, -0.2, 0.7);
        let reach = (point.coords - centre).norm();
        for k in 0..=20 {
            let x = m.at(0.001 * k as f64 / 20.0) * point;
            assert!(segment_distance(&x.coords, &c0, &c1) <= reach + 1e-9);
        }
        assert!((m.at(0.001).translation.vector - p1.translation.vector).norm() < 1e-9);
    }

    #[test]
    fn a_body_point_strays_from_its_chord_by_less_than_the_bound() {
        let p0 = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.2, -0.4, 0.9));
        let centre = Vector3::new(0.05, 0.0, 0.4);
        let point = Vector3::new(0.3, -0.2, 0.9);
        // Turns of 0.02 rad (a bat at 20 rad/s over 1 ms) to a full radian, and a larger one.
        for turn in [0.02, 0.3, 1.0] {
            let rotation =
                UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.8).normalize() * turn);
            let p1 =
                Isometry3::from_parts(Vector3::new(0.2, 0.1, 0.35).into(), rotation * p0.rotation);
            let m = Interpolated::between(&p0, &p1, centre, 0.001);
            let (a, b, stray) = m.point_path(&point, 0.001).expect("turn within a radian");
            assert!((a - (p0 * Point3::from(point)).coords).norm() < 1e-12);
            assert!((b - (p1 * Point3::from(point)).coords).norm() < 1e-12);
            let worst = (0..=200)
                .map(|k| {
                    let x = m.at(0.001 * k as f64 / 200.0) * Point3::from(point);
                    segment_distance(&x.coords, &a, &b)
                })
                .fold(0.0, f64::max);
            assert!(
                worst <= stray,
                "turn {turn}: strays {worst} > bound {stray}"
            );
            // At a bat's turn per 1 ms step the bound is far below the cast's 1 mm margin, so
            // it does not keep the skip from acting.
            if turn <= 0.02 {
                assert!(stray < 1e-4, "turn {turn}: bound {stray} m");
            }
        }
        let spin = Isometry3::from_parts(
            p0.translation,
            UnitQuaternion::from_scaled_axis(Vector3::z() * 1.5) * p0.rotation,
        );
        assert!(
            Interpolated::between(&p0, &spin, centre, 0.001)
                .point_path(&point, 0.001)
                .is_none()
        );
    }
}
