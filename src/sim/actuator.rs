//! The joints' actuators: how much torque each can give at its current speed, and what a swing
//! asked of them.
//!
//! Every joint has the URDF's `effort` τ₀ (its maximum isometric torque, N·m) and `velocity`
//! ω_max (its unloaded speed, rad/s). Torque that drives a joint faster in its direction of motion
//! (concentric work) is limited by Hill's force–velocity hyperbola (A. V. Hill 1938, Proc. R. Soc.
//! B 126:136), applied at the joint as in joint-level models of human strength:
//!
//! ```text
//! τ ≤ τ₀ (ω_max − |ω|) / (ω_max + |ω|/κ)      κ = a/F₀ = 0.25 (Hill's value)
//! ```
//!
//! which is τ₀ at rest and 0 at ω_max. That is the shipped arm's law: its efforts are the
//! isometric strengths of human joints (`urdf/arm7.urdf` names the studies). Any other URDF's
//! `effort` and `velocity` are a robot's peak joint torque and speed, two independent limits as
//! the URDF specification defines them (wiki.ros.org/urdf/XML/joint: "|applied effort| <
//! |effort|", "maximum joint velocity") and as MuJoCo, Gazebo and Pinocchio read them; by
//! default ([`TorqueVelocity::Auto`]) such an arm gives its full effort at any speed below the
//! limit. A Hill law on a motor's limits would leave a robot 12 % of its torque at 60 % of its
//! speed. Torque that opposes the motion (braking, eccentric work) or
//! holds still is limited by `braking_factor · τ₀` (default 1: real muscle gives up to ~1.5 τ₀
//! eccentrically; 1 is the conservative choice). `linear` derating, τ₀ (1 − |ω|/ω_max), the usual
//! model of an electric motor, and `constant` (τ₀ at any speed) are also available.
//!
//! The cap is set every physics step from the state at the step's start and the sign of the
//! torque the PD law asks for. The PD law reaches the multibody by one of two [`Drive`]s: by
//! default inside the mass matrix (a joint spring and damping, backward Euler in the step, the
//! cap as an explicit torque on a step predicted to saturate at its midpoint), or as Rapier's
//! motor constraint rows, which cap their impulse symmetrically in every substep.
//!
//! The URDF's velocity limit is enforced as a constraint, like its position limits: the whip of
//! the arm can drive a joint faster than its own muscles ever could (an elbow reaches 2500 °/s in
//! pitching), so braking torque alone would not keep it. After every physics step a joint faster
//! than ω_max has its velocity clamped to ω_max (an inelastic velocity stop, as PhysX's maximum
//! joint velocity does), see [`crate::sim::robot::Robot::clamp_joint_speeds`]. The torque and
//! power a joint reports are the actuator's at each step's start, the state its cap is set from:
//! the PD law clamped to the cap, times the speed there (the implicit motor's own impulse is not
//! written back by Rapier for multibodies).

use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};

/// How the torque a joint can give falls with its speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TorqueVelocity {
    /// Hill's hyperbola (κ = 0.25) for the shipped arm, whose efforts are human strengths;
    /// [`Self::Constant`] for any other robot, whose URDF limits are a motor's
    /// ([`ActuatorConfig::for_model`]).
    Auto,
    /// Hill's hyperbola with curvature κ = a/F₀.
    Hill {
        /// κ = a/F₀ (dimensionless). Default 0.25.
        curvature: f64,
    },
    /// τ₀ (1 − |ω|/ω_max).
    Linear,
    /// τ₀ at any speed below ω_max (the limit is still enforced).
    Constant,
}

/// Hill's curvature κ = a/F₀ = 0.25 (A. V. Hill 1938), the shipped arm's law under
/// [`TorqueVelocity::Auto`].
pub const HILL_CURVATURE: f64 = 0.25;

impl std::fmt::Display for TorqueVelocity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Auto => write!(f, "auto"),
            Self::Hill { curvature } => write!(f, "Hill's hyperbola, κ = {curvature}"),
            Self::Linear => write!(f, "linear, τ₀ (1 − |ω|/ω_max)"),
            Self::Constant => write!(f, "constant, τ₀ up to the speed limit"),
        }
    }
}

/// How the PD law's torque reaches the multibody.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Drive {
    /// Rapier's implicit motor: one constraint row per joint, solved with an LU solve in every
    /// solver substep, capped symmetrically at the step's cap; it needs 4 substeps for the
    /// implicit drive's accuracy, 64 to follow Pinocchio's continuous law to 0.003 rad.
    MotorRows,
    /// The PD law in the multibody's mass matrix: stiffness kp as a joint spring about the
    /// target shifted by (kd/kp)·q̇_des, damping kd added to the joint's own (backward Euler in
    /// the step, as MuJoCo's `implicitfast` integrates a PD actuator); a joint whose PD torque at
    /// the step's start exceeds its cap is driven by the cap as a torque instead. No constraint
    /// row, and limit rows only near a limit ([`crate::sim::robot::Robot::set_implicit_drives`]).
    /// Whether the step saturates is decided at its predicted midpoint, blended over
    /// [`ActuatorConfig::saturation_band`] so that the step is continuous in the state; a step
    /// in which a joint strikes its stop is driven by motor rows at 16 substeps; limit rows are
    /// speculative ([`crate::sim::robot::Robot::set_speculative_limits`]), so a step resting on a
    /// stop needs no more than the one substep of a free step. At 1 substep it is closer to the
    /// converged swing than motor rows at 4, three times faster (`bench accuracy`).
    #[default]
    ImplicitPd,
}

/// [`ActuatorConfig::saturation_band`]'s default.
pub const DEFAULT_SATURATION_BAND: f64 = 0.05;

/// The actuator model of every joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorConfig {
    /// Torque–velocity relation of concentric work. Default `auto`: Hill's, κ = 0.25, for the
    /// shipped arm, constant for any other URDF.
    pub torque_velocity: TorqueVelocity,
    /// Braking (eccentric) and holding torque as a multiple of τ₀. Default 1.
    pub braking_factor: f64,
    /// How the PD law is integrated. Default `implicit_pd`.
    pub drive: Drive,
    /// Under [`Drive::ImplicitPd`]: the half-width, as a fraction of the cap, of the band of the
    /// midpoint PD torque over which a joint's drive is blended from the PD law (within the
    /// mass matrix) to the capped torque, linearly (see [`MotorCommand::implicit`]). 0: a hard
    /// switch at the cap, under which a step's torque jumps by about kp·q̇·dt/2 when the
    /// midpoint crosses the cap, and the swing's outcome is not a continuous function of the
    /// policy. Default 0.05: the narrowest of 0.02, 0.05, 0.1 and 0.2 whose outcome is
    /// continuous over a scan of the learned swing's duration, at the accuracy of the hard
    /// switch (`bench accuracy`). Range [0, 0.5].
    pub saturation_band: f64,
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        Self {
            torque_velocity: TorqueVelocity::Auto,
            braking_factor: 1.0,
            drive: Drive::default(),
            saturation_band: DEFAULT_SATURATION_BAND,
        }
    }
}

impl ActuatorConfig {
    /// Checks the fields, naming the bad one relative to this struct.
    pub fn validate(&self) -> Result<()> {
        if let TorqueVelocity::Hill { curvature } = self.torque_velocity {
            check_range("torque_velocity.curvature", curvature, 0.01, 100.0)?;
        }
        check_range("braking_factor", self.braking_factor, 0.1, 10.0)?;
        check_range("saturation_band", self.saturation_band, 0.0, 0.5)
    }

    /// These settings for the arm of `model`, [`TorqueVelocity::Auto`] resolved: Hill's hyperbola
    /// for the shipped arm, constant for any other.
    pub fn for_model(&self, model: &crate::sim::model::RobotModel) -> Self {
        let mut resolved = *self;
        if self.torque_velocity == TorqueVelocity::Auto {
            resolved.torque_velocity = if model.is_shipped_arm() {
                TorqueVelocity::Hill {
                    curvature: HILL_CURVATURE,
                }
            } else {
                TorqueVelocity::Constant
            };
        }
        resolved
    }

    /// The largest torque (N·m) a joint of isometric torque `effort` and unloaded speed `speed`
    /// can give in the direction of its motion at angular velocity magnitude `omega` (rad/s).
    pub fn concentric_limit(&self, effort: f64, speed: f64, omega: f64) -> f64 {
        let w = omega.abs();
        if w >= speed {
            return 0.0;
        }
        match self.torque_velocity {
            TorqueVelocity::Hill { curvature } => effort * (speed - w) / (speed + w / curvature),
            TorqueVelocity::Linear => effort * (1.0 - w / speed),
            // Unresolved (see `for_model`), the URDF's limits as given.
            TorqueVelocity::Constant | TorqueVelocity::Auto => effort,
        }
    }
}

/// What one physics step asks of one joint's motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorCommand {
    /// Target angle (rad).
    pub target_pos: f64,
    /// Target velocity (rad/s).
    pub target_vel: f64,
    /// Stiffness (N·m/rad).
    pub stiffness: f64,
    /// Damping (N·m·s/rad).
    pub damping: f64,
    /// Torque cap (N·m).
    pub max_torque: f64,
}

/// One physics step's drive of one joint under [`Drive::ImplicitPd`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImplicitDrive {
    /// The PD law inside the mass matrix: a joint spring of `stiffness` (N·m/rad) about `rest`
    /// (rad) and `damping` (N·m·s/rad) added to the joint's own, plus a constant `torque`
    /// (N·m): within the saturation band the law's gains are scaled by 1 − w and w times the
    /// cap is applied as a torque.
    Spring {
        /// kp (N·m/rad).
        stiffness: f64,
        /// The target angle shifted by (kd/kp)·target speed (rad): kp·(rest − q) − kd·q̇ is
        /// kp·(q_des − q) + kd·(q̇_des − q̇).
        rest: f64,
        /// kd (N·m·s/rad).
        damping: f64,
        /// The capped torque's share, w times the cap (N·m); 0 below the band.
        torque: f64,
    },
    /// The cap as a torque (N·m), signed as the PD law asks.
    Torque(f64),
}

impl MotorCommand {
    /// The PD torque (N·m) this command asks for at (`q`, `qd`), before its cap.
    pub fn pd_torque(&self, q: f64, qd: f64) -> f64 {
        self.stiffness * (self.target_pos - q) + self.damping * (self.target_vel - qd)
    }

    /// The PD torque at (`q`, `qd`) clamped to the cap (N·m).
    pub fn capped_torque(&self, q: f64, qd: f64) -> f64 {
        self.pd_torque(q, qd)
            .clamp(-self.max_torque, self.max_torque)
    }

    /// This command as an [`ImplicitDrive`] for a step whose state half-way through is predicted
    /// at (`q_mid`, `qd_mid`) (the midpoint rule for the step's saturation), with PD torque τ
    /// there: the implicit PD while |τ| ≤ (1 − `band`)·cap, the cap as a torque beyond
    /// (1 + `band`)·cap, and in between the PD law's gains times 1 − w plus w times the cap, w
    /// rising linearly from 0 to 1 across the band, so that the step's torque is continuous in
    /// the state. `band` 0: a hard switch at the cap.
    pub fn implicit(&self, q_mid: f64, qd_mid: f64, band: f64) -> ImplicitDrive {
        let tau = self.pd_torque(q_mid, qd_mid);
        let (low, high) = (
            (1.0 - band) * self.max_torque,
            (1.0 + band) * self.max_torque,
        );
        let w = if tau.abs() <= low {
            0.0
        } else if tau.abs() >= high {
            1.0
        } else {
            (tau.abs() - low) / (high - low)
        };
        let cap = self.max_torque.copysign(tau);
        if w < 1.0 && self.stiffness > 0.0 {
            ImplicitDrive::Spring {
                stiffness: (1.0 - w) * self.stiffness,
                rest: self.target_pos + self.damping / self.stiffness * self.target_vel,
                damping: (1.0 - w) * self.damping,
                torque: w * cap,
            }
        } else {
            ImplicitDrive::Torque(cap)
        }
    }
}

/// One joint's actuator: its limits and the PD gains that drive it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    /// Isometric torque τ₀ (N·m).
    pub effort: f64,
    /// Unloaded speed ω_max (rad/s).
    pub speed: f64,
    /// PD stiffness (N·m/rad).
    pub kp: f64,
    /// PD damping (N·m·s/rad).
    pub kd: f64,
}

impl Actuator {
    /// The PD torque (N·m) toward (`q_des`, `qd_des`) at (`q`, `qd`).
    pub fn pd_torque(&self, q_des: f64, qd_des: f64, q: f64, qd: f64) -> f64 {
        self.kp * (q_des - q) + self.kd * (qd_des - qd)
    }

    /// The motor command of a physics step of `dt` seconds that starts at (`q`, `qd`), with the
    /// speed expected half-way through the step `qd_mid`, and tracks (`q_des`, `qd_des`). The
    /// concentric cap is that at the larger of the two speeds (the arm's other joints can
    /// accelerate a joint within a step); the braking cap is granted only when the PD torque
    /// opposes the motion by more than one step's drift of the joint can change it (kp·|q̇|·dt),
    /// so that an implicit step whose torque turns concentric stays within the hyperbola.
    #[allow(clippy::too_many_arguments)]
    pub fn command(
        &self,
        model: &ActuatorConfig,
        q_des: f64,
        qd_des: f64,
        q: f64,
        qd: f64,
        qd_mid: f64,
        dt: f64,
    ) -> MotorCommand {
        let braking = model.braking_factor * self.effort;
        // A desired speed beyond the limit is no command a real joint can follow.
        let target_vel = qd_des.clamp(-self.speed, self.speed);
        let tau = self.pd_torque(q_des, target_vel, q, qd);
        let drift = self.kp * qd.abs() * dt;
        let max_torque = if tau * qd < 0.0 && tau.abs() > drift {
            braking
        } else {
            model.concentric_limit(self.effort, self.speed, qd.abs().max(qd_mid.abs()))
        };
        MotorCommand {
            target_pos: q_des,
            target_vel,
            stiffness: self.kp,
            damping: self.kd,
            max_torque,
        }
    }
}

/// What a swing asked of one joint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointUse {
    /// Largest |q̇|/ω_max over the swing.
    pub max_speed_ratio: f64,
    /// Largest |τ|/τ₀ over the swing.
    pub max_torque_ratio: f64,
    /// Largest mechanical power delivered, τ·q̇ at the speed the actuator works at (a step's
    /// start, where its cap is set) (W).
    pub peak_power_w: f64,
    /// Times the joint ran into a position limit.
    pub limit_hits: usize,
}

/// Distance from a position limit (rad) within which a joint counts as on it.
pub const LIMIT_TOLERANCE: f64 = 1e-3;
/// Distance from its limits (rad) a joint must reach to have left them: a joint pressed into its
/// (soft) stop chatters about it, which is one hit, not many.
pub const LIMIT_RELEASE: f64 = 1e-2;

impl JointUse {
    /// Records one physics step that started at speed `qd0` and ended at angle `q` (rad) and
    /// speed `qd` (rad/s) with applied torque `tau` (N·m), against the limits [`lower`, `upper`];
    /// `was_on_limit` says whether the previous step ended on a limit, and the result whether this
    /// one does.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        actuator: &Actuator,
        qd0: f64,
        q: f64,
        qd: f64,
        tau: f64,
        (lower, upper): (f64, f64),
        was_on_limit: bool,
    ) -> bool {
        self.max_speed_ratio = self.max_speed_ratio.max(qd.abs() / actuator.speed);
        self.max_torque_ratio = self.max_torque_ratio.max(tau.abs() / actuator.effort);
        self.peak_power_w = self.peak_power_w.max(tau * qd0);
        let on = q <= lower + LIMIT_TOLERANCE || q >= upper - LIMIT_TOLERANCE;
        if on && !was_on_limit {
            self.limit_hits += 1;
        }
        let near = q <= lower + LIMIT_RELEASE || q >= upper - LIMIT_RELEASE;
        on || (was_on_limit && near)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped arm's law.
    fn hill() -> ActuatorConfig {
        ActuatorConfig {
            torque_velocity: TorqueVelocity::Hill {
                curvature: HILL_CURVATURE,
            },
            ..ActuatorConfig::default()
        }
    }

    #[test]
    fn an_unresolved_auto_law_reads_the_limits_as_given() {
        let m = ActuatorConfig::default();
        assert_eq!(m.torque_velocity, TorqueVelocity::Auto);
        assert_eq!(m.concentric_limit(33.0, 3.0, 0.0), 33.0);
        assert_eq!(m.concentric_limit(33.0, 3.0, 2.9), 33.0);
        assert_eq!(m.concentric_limit(33.0, 3.0, 3.0), 0.0);
    }

    #[test]
    fn hill_limit_falls_from_isometric_to_zero_at_the_unloaded_speed() {
        let m = hill();
        assert_eq!(m.concentric_limit(90.0, 16.4, 0.0), 90.0);
        assert_eq!(m.concentric_limit(90.0, 16.4, 16.4), 0.0);
        // Hill's hyperbola with κ = 0.25: at 10 % of ω_max, 0.9 / 1.4 of τ₀.
        let tau = m.concentric_limit(90.0, 16.4, 1.64);
        assert!((tau - 90.0 * 0.9 / 1.4).abs() < 1e-9, "{tau}");
        // Power τω peaks near 0.31 ω_max at about 0.095 τ₀ ω_max.
        let peak = (1..1000)
            .map(|i| {
                let w = 16.4 * i as f64 / 1000.0;
                w * m.concentric_limit(90.0, 16.4, w)
            })
            .fold(0.0, f64::max);
        assert!((peak / (90.0 * 16.4) - 0.0955).abs() < 2e-3, "{peak}");
    }

    #[test]
    fn braking_keeps_the_full_torque_and_nothing_accelerates_past_the_limit() {
        let m = hill();
        let a = Actuator {
            effort: 10.0,
            speed: 20.0,
            kp: 400.0,
            kd: 4.0,
        };
        let dt = 1e-3;
        // Accelerating at 10 rad/s: derated.
        let c = a.command(&m, 1.0, 10.0, 0.0, 10.0, 10.0, dt);
        assert!(c.max_torque < 10.0 * 0.5, "{c:?}");
        // Braking hard at 10 rad/s: full torque.
        let c = a.command(&m, -1.0, 0.0, 0.0, 10.0, 10.0, dt);
        assert_eq!(c.max_torque, 10.0);
        // Braking so gently that the torque may turn within the step: derated.
        let c = a.command(&m, 0.0, 9.5, 0.0, 10.0, 10.0, dt);
        assert!(c.max_torque < 5.0, "{c:?}");
        // At the limit nothing drives it faster.
        let c = a.command(&m, 5.0, 50.0, 0.0, 20.0, 20.0, dt);
        assert_eq!(c.max_torque, 0.0);
        // A desired speed beyond the limit is clamped.
        let c = a.command(&m, 0.0, 50.0, 0.0, 0.0, 0.0, dt);
        assert_eq!(c.target_vel, 20.0);
    }

    /// One implicit step of a single joint of inertia `m` (kg·m²) from (`q0`, `v0`) under
    /// `drive`: the torque it applied (N·m), m·Δv/dt.
    fn applied_torque(drive: ImplicitDrive, m: f64, q0: f64, v0: f64, dt: f64) -> f64 {
        let v1 = match drive {
            ImplicitDrive::Spring {
                stiffness,
                rest,
                damping,
                torque,
            } => {
                (m * v0 + dt * (stiffness * (rest - q0) + torque))
                    / (m + dt * damping + dt * dt * stiffness)
            }
            ImplicitDrive::Torque(torque) => v0 + dt * torque / m,
        };
        m * (v1 - v0) / dt
    }

    #[test]
    fn the_implicit_drive_is_continuous_across_the_cap_with_a_band_and_jumps_without() {
        // A wrist-like joint: 0.05 kg·m², cap 10 N·m, kp = 40 per N·m of cap, kd = 0.01 s·kp,
        // turning at 10 rad/s; the target swept so that the midpoint torque crosses the cap.
        let (m, dt, v0) = (0.05, 1e-3, 10.0);
        let command = |target_pos: f64| MotorCommand {
            target_pos,
            target_vel: v0,
            stiffness: 400.0,
            damping: 4.0,
            max_torque: 10.0,
        };
        let sweep = |band: f64| -> Vec<(f64, f64)> {
            (0..=4000)
                .map(|i| {
                    let c = command(0.02 + 0.02 * f64::from(i) / 4000.0);
                    let q_mid = 0.5 * dt * v0;
                    let tau_mid = c.pd_torque(q_mid, v0);
                    (
                        tau_mid,
                        applied_torque(c.implicit(q_mid, v0, band), m, 0.0, v0, dt),
                    )
                })
                .collect()
        };
        let largest_jump = |s: &[(f64, f64)]| {
            s.windows(2)
                .map(|w| (w[1].1 - w[0].1).abs())
                .fold(0.0, f64::max)
        };
        let switched = sweep(0.0);
        let blended = sweep(DEFAULT_SATURATION_BAND);
        assert!(switched.first().unwrap().0 < 8.0 && switched.last().unwrap().0 > 12.0);
        // A sample moves the midpoint torque by 0.002 N·m: across the band the applied torque
        // follows in steps under 0.01 N·m (0.0075 measured), while the switch jumps by 2.6 N·m,
        // a quarter of the cap (kp·q̇·dt/2 = 2 N·m, and the damping's share).
        assert!(largest_jump(&blended) < 0.01, "{}", largest_jump(&blended));
        assert!(largest_jump(&switched) > 0.5, "{}", largest_jump(&switched));
        for ((tau, hard), (_, soft)) in switched.iter().zip(&blended) {
            if tau.abs() <= 9.5 || tau.abs() >= 10.5 {
                // Outside the band the two agree: the implicit PD law, or the cap.
                assert_eq!(hard.to_bits(), soft.to_bits(), "at {tau}");
            }
        }
        assert!((blended.last().unwrap().1 - 10.0).abs() < 1e-9);
    }
}
