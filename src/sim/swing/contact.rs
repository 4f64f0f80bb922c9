//! The swing's events with the ball on the tee: the bat's first contact at its exact time in the
//! step (parry3d's nonlinear time of impact on the interpolated bat motion), the impulse there
//! ([`crate::sim::impact`]), strikes of the body, the ground and the tee before it
//! ([`crate::sim::strikes`]), and the closest approach of a miss.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::query::{self, NonlinearRigidMotion};
use parry3d::shape::{Ball as Sphere, Shape};

use super::{Ball, CAST_SKIP_MARGIN, Hit, SwingSim};
use crate::sim::convert::{to_pose, to_vec};
use crate::sim::flight::{FlightState, Launch};
use crate::sim::impact::{self, BallState, BatState, ContactGeometry};
use crate::sim::motion::{Interpolated, segment_distance};

impl SwingSim {
    /// The bat's centre-of-mass velocity and angular velocity now (m/s, rad/s).
    pub(super) fn bat_velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        let robot = &self.model.scene.robot;
        let body = &self.world.bodies[robot.bodies[robot.end_body]];
        let com = self.after[robot.end_body] * Point3::from(self.model.scene.bat.com);
        let v = body.velocity_at_point(to_vec(&com.coords));
        let w = body.angvel();
        (
            Vector3::new(v.x as f64, v.y as f64, v.z as f64),
            Vector3::new(w.x as f64, w.y as f64, w.z as f64),
        )
    }

    /// After a step with the ball on the tee: the impact (at its exact time in the step), or a
    /// strike, or the closest approach so far.
    pub(super) fn meet_the_ball(&mut self) {
        let e = self.model.scene.robot.end_body;
        let bat_motion = Interpolated::between(
            &self.before[e],
            &self.after[e],
            self.model.scene.bat.com,
            self.model.dt,
        );
        // Every bat point stays within `bat_reach` of its centre of mass, which moves along a
        // segment over the step: beyond that the ball cannot be touched, and the closest gap can
        // only shrink where this bound is below it.
        let (c0, c1) = bat_motion.center_path(self.model.dt);
        let bound = segment_distance(&self.model.scene.ball_rest, &c0, &c1)
            - self.model.bat_reach
            - self.model.projectile.radius;
        let first = if bound <= 0.0 {
            self.first_contact(&bat_motion)
        } else {
            None
        };
        let (robot, model) = (&self.model.scene.robot, &self.model.scene.model);
        let Some((tau, shape_index)) = first else {
            if let Some(strike) = self
                .model
                .scene
                .strikes
                .check(model, &robot.shapes, &self.after)
            {
                self.ball = Ball::Struck(strike);
            } else if bound < self.closest_gap {
                self.closest_gap = self.closest_gap.min(self.bat_gap());
            }
            return;
        };
        // Every body where it was at the impact: a strike earlier in the step comes first.
        let at_impact: Vec<Isometry3<f64>> = self
            .before
            .iter()
            .zip(&self.after)
            .map(|(p0, p1)| Interpolated::between(p0, p1, Vector3::zeros(), self.model.dt).at(tau))
            .collect();
        if let Some(strike) = self
            .model
            .scene
            .strikes
            .check(model, &robot.shapes, &at_impact)
        {
            self.ball = Ball::Struck(strike);
            return;
        }
        let Some((result, from_knob)) = self.impact(&bat_motion, tau, shape_index) else {
            // Touching but not approaching (a graze moving apart): no impulse.
            return;
        };
        let landing = self.fly(FlightState {
            position: self.model.scene.ball_rest,
            velocity: result.ball.velocity,
            spin: result.ball.spin,
        });
        let scene = &self.model.scene;
        let speed_bound = scene.model.point_speed_bound(
            &self.q,
            &scene.mount,
            scene.robot.end_link,
            &scene.ball_rest,
        );
        self.set_hit(Hit {
            time: self.time() - self.model.dt + tau,
            launch: Launch::of(&result.ball.velocity, &result.ball.spin),
            result,
            from_knob,
            landing,
            speed_bound,
        });
    }

    /// The earliest time in the step (s from its start) at which a bat shape moving by
    /// `bat_motion` touches the resting ball, and that shape's index.
    pub(super) fn first_contact(&self, bat_motion: &Interpolated) -> Option<(f64, usize)> {
        let robot = &self.model.scene.robot;
        let ball_shape = Sphere::new(self.model.projectile.radius as f32);
        let ball_pose = Isometry3::translation(
            self.model.scene.ball_rest.x,
            self.model.scene.ball_rest.y,
            self.model.scene.ball_rest.z,
        );
        let ball_motion = NonlinearRigidMotion::constant_position(to_pose(&ball_pose));
        let mut first: Option<(f64, usize)> = None;
        for (&i, (centre, radius)) in robot.end_shapes.iter().zip(&self.model.bat_spheres) {
            // The shape's bounding sphere stays within `stray` of the segment its centre's ends
            // span: when that keeps it clear of the ball, the cast cannot meet it.
            if let Some((a, b, stray)) = bat_motion.point_path(centre, self.model.dt) {
                let clearance = segment_distance(&self.model.scene.ball_rest, &a, &b)
                    - stray
                    - radius
                    - self.model.projectile.radius;
                if clearance > CAST_SKIP_MARGIN {
                    continue;
                }
            }
            let shape = &robot.shapes[i];
            let hit = query::cast_shapes_nonlinear(
                &bat_motion.parry(&shape.in_body),
                shape.shape.as_ref(),
                &ball_motion,
                &ball_shape,
                0.0,
                self.model.dt as f32,
                true,
            );
            if let Ok(Some(hit)) = hit {
                let t = (hit.time_of_impact as f64).clamp(0.0, self.model.dt);
                if first.is_none_or(|(best, _)| t < best) {
                    first = Some((t, i));
                }
            }
        }
        first
    }

    /// The impulse of bat shape `shape_index` meeting the resting ball `tau` s into the step,
    /// with the bat's velocities interpolated linearly between the step's two states (so that
    /// they are continuous across step boundaries), and the impact point's distance from the
    /// knob (m); `None` for a touch that is not approaching.
    pub(super) fn impact(
        &self,
        bat_motion: &Interpolated,
        tau: f64,
        shape_index: usize,
    ) -> Option<(impact::ImpactResult, f64)> {
        let pose = bat_motion.at(tau);
        let shape = &self.model.scene.robot.shapes[shape_index];
        let centre = self.model.scene.ball_rest;
        let projected =
            shape
                .shape
                .project_point(&to_pose(&(pose * shape.in_body)), to_vec(&centre), true);
        let point = Vector3::new(
            projected.point.x as f64,
            projected.point.y as f64,
            projected.point.z as f64,
        );
        let normal = (centre - point)
            .try_normalize(1e-9)
            .unwrap_or_else(|| bat_motion.linvel.normalize());
        let bat = &self.model.scene.bat;
        let knob = (pose * Point3::from(bat.knob)).coords;
        let tip = (pose * Point3::from(bat.tip)).coords;
        let axis = tip - knob;
        let from_knob = (point - knob).dot(&axis) / axis.norm();
        let r = pose.rotation.to_rotation_matrix();
        let f = tau / self.model.dt;
        let (v0, w0) = self.bat_velocity_before;
        let (v1, w1) = self.bat_velocity_after;
        let bat_state = BatState {
            mass: bat.mass,
            com: (pose * Point3::from(bat.com)).coords,
            inertia: r * bat.inertia * r.transpose(),
            velocity: v0 + (v1 - v0) * f,
            angular_velocity: w0 + (w1 - w0) * f,
        };
        let ball = BallState {
            position: centre,
            velocity: Vector3::zeros(),
            spin: Vector3::zeros(),
        };
        let contact = ContactGeometry {
            point,
            normal,
            from_tip: axis.norm() - from_knob,
        };
        impact::resolve(
            &self.model.impact,
            self.model.projectile.mass,
            self.model.projectile.radius,
            &ball,
            &bat_state,
            &contact,
        )
        .map(|result| (result, from_knob))
    }

    /// Distance between the ball's surface and the nearest bat shape (m).
    pub(super) fn bat_gap(&self) -> f64 {
        let robot = &self.model.scene.robot;
        let ball = Sphere::new(self.model.projectile.radius as f32);
        let c = self.model.scene.ball_rest;
        let ball_pose = to_pose(&Isometry3::translation(c.x, c.y, c.z));
        robot
            .end_shapes
            .iter()
            .filter_map(|&i| {
                let s = &robot.shapes[i];
                let pose = to_pose(&(self.after[s.body] * s.in_body));
                query::distance(&ball_pose, &ball as &dyn Shape, &pose, s.shape.as_ref())
                    .ok()
                    .map(|d| d.distance)
            })
            .fold(f64::INFINITY, |m, d| m.min(d as f64))
    }
}
