//! The batted ball: its flight from the impact to the ground, integrated at once when it is hit
//! ([`crate::sim::flight`]), and its place along that flight for a recorded trace.

use nalgebra::Vector3;

use super::{Ball, FLIGHT_SAMPLE_INTERVAL, Hit, MAX_FLIGHT_TIME, SwingSim};
use crate::sim::flight::{FlightSample, FlightState, Landing, Launch, fly_adaptive};
use crate::sim::impact::{self, BallState};

impl SwingSim {
    /// Launches the resting ball with `velocity` (m/s) and `spin` (rad/s) at the current time, as
    /// if the bat had hit it there: its flight is integrated at once. For tests of the flight.
    pub fn launch_ball(&mut self, velocity: Vector3<f64>, spin: Vector3<f64>) {
        let start = FlightState {
            position: self.model.scene.ball_rest,
            velocity,
            spin,
        };
        let landing = self.fly(start);
        let result = impact::ImpactResult {
            ball: BallState {
                position: start.position,
                velocity,
                spin,
            },
            impulse: velocity * self.model.projectile.mass,
            cor: 0.0,
            approach_speed: 0.0,
            bat_speed: 0.0,
            collision_efficiency: 0.0,
            bat_effective_mass: 0.0,
            sliding: false,
        };
        self.set_hit(Hit {
            time: self.time(),
            launch: Launch::of(&velocity, &spin),
            result,
            from_knob: 0.0,
            landing,
            speed_bound: 0.0,
        });
    }

    pub(super) fn set_hit(&mut self, hit: Hit) {
        if let Some(trace) = &mut self.trace {
            trace.flight = hit
                .landing
                .path
                .iter()
                .map(|p| FlightSample {
                    time: hit.time + p.time,
                    ..*p
                })
                .collect();
        }
        self.ball = Ball::Hit(Box::new(hit));
    }

    /// The batted ball's flight from `start` to the ground (integrated at once).
    pub(super) fn fly(&self, start: FlightState) -> Landing {
        fly_adaptive(
            &self.model.projectile,
            start,
            MAX_FLIGHT_TIME,
            FLIGHT_SAMPLE_INTERVAL,
        )
    }
}

/// The point at time `t` along a sampled path (linear between samples; the ends beyond).
pub(super) fn position_along(path: &[FlightSample], t: f64) -> Vector3<f64> {
    match path.iter().position(|s| s.time >= t) {
        None => path.last().map_or_else(Vector3::zeros, |p| p.position),
        Some(0) => path[0].position,
        Some(i) => {
            let (a, b) = (&path[i - 1], &path[i]);
            a.position + (b.position - a.position) * ((t - a.time) / (b.time - a.time))
        }
    }
}
