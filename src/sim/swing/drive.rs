//! The swing's drive: each physics step, every joint's command from its actuator (the PD law
//! within the torque–speed cap, [`crate::sim::actuator`]) set on the multibody as implicit
//! springs or as motor rows (a step that strikes a stop), the counterbalance springs' torques,
//! the solver's substeps for the step, and what the step asked of each joint.

use super::{LIMIT_STRIKE_SPEED, STRIKE_SUBSTEPS, SwingSim};
use crate::sim::actuator::Drive;

impl SwingSim {
    /// Sets every joint's drive for the next physics step toward `q_des` (rad) and `qd_des`
    /// (rad/s), and the step's solver substeps.
    pub(super) fn drive(&mut self, q_des: &[f64], qd_des: &[f64]) {
        self.commands.clear();
        self.drives.clear();
        for (k, a) in self.model.actuators.iter().enumerate() {
            // The speed half-way through the step, from the last step's change (`qd0` still holds
            // the last step's start speed here).
            let mid = self.qd[k] + 0.5 * (self.qd[k] - self.qd0[k]);
            let c = a.command(
                &self.model.actuation,
                q_des[k],
                qd_des[k],
                self.q[k],
                self.qd[k],
                mid,
                self.model.dt,
            );
            self.torque0[k] = c.capped_torque(self.q[k], self.qd[k]);
            if self.model.actuation.drive == Drive::ImplicitPd {
                self.drives.push(c.implicit(
                    self.q[k] + 0.5 * self.model.dt * self.qd[k],
                    mid,
                    self.model.actuation.saturation_band,
                ));
            }
            self.commands.push(c);
        }
        self.qd0.copy_from_slice(&self.qd);
        let substeps = self.model.substeps;
        let implicit = self.model.actuation.drive == Drive::ImplicitPd;
        let strike = implicit && self.strikes_a_limit();
        if implicit && !strike {
            self.model.scene.robot.set_implicit_drives(
                &mut self.world,
                &self.drives,
                &self.q,
                &self.qd,
                self.model.dt,
            );
        } else {
            self.model
                .scene
                .robot
                .set_motors(&mut self.world, &self.commands);
        }
        if self.model.scene.model.is_counterbalanced() {
            let springs = self
                .model
                .scene
                .model
                .spring_torques(&self.q, &self.model.scene.mount.rotation);
            self.model
                .scene
                .robot
                .add_joint_torques(&mut self.world, &springs);
        }
        self.world.integration_parameters.num_solver_iterations = if strike {
            substeps.max(STRIKE_SUBSTEPS)
        } else {
            substeps
        };
    }

    /// Whether a joint reaches a position limit within this step at more than
    /// [`LIMIT_STRIKE_SPEED`]: an impulsive stop, which the implicit PD would resist in every
    /// other joint with its springs and damping uncapped for the length of the impulse. Such a
    /// step is driven by motor rows instead, whose impulses keep to each joint's cap.
    pub(super) fn strikes_a_limit(&self) -> bool {
        let robot = &self.model.scene.robot;
        (0..self.q.len()).any(|k| {
            let (lower, upper) = robot.limits[k];
            let (q, qd) = (self.q[k], self.qd[k]);
            let ahead = q + qd * self.model.dt;
            qd.abs() > LIMIT_STRIKE_SPEED
                && ((qd > 0.0 && ahead >= upper) || (qd < 0.0 && ahead <= lower))
        })
    }

    /// Accumulates what this step asked of the joints: the actuator's torque and power at the
    /// step's start (the state its cap is set from), the speed and limits at its end.
    pub(super) fn record_joints(&mut self) {
        let robot = &self.model.scene.robot;
        for (k, a) in self.model.actuators.iter().enumerate() {
            let tau = self.torque0[k];
            self.on_limit[k] = self.joints[k].record(
                a,
                self.qd0[k],
                self.q[k],
                self.qd[k],
                tau,
                robot.limits[k],
                self.on_limit[k],
            );
        }
    }
}
