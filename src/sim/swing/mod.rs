//! One swing in the T-ball scene: joint-space PD tracking within the actuators' limits, the
//! bat–ball impact at its exact time, strikes, and the ball's flight to its first ground contact.
//!
//! Control: every control period (an integer number of physics steps) the desired angles and
//! velocities are held as the joints' targets; every physics step each joint's implicit PD motor,
//! torque = kp·(q_des − q) + kd·(q̇_des − q̇), is capped by what the actuator can give at its
//! current speed ([`crate::sim::actuator`]). No feed-forward.
//!
//! Impact: after every physics step the bat's motion over the step is interpolated between its
//! two poses (constant linear velocity of its centre of mass and constant angular velocity), and
//! parry3d's nonlinear time of impact finds the first instant in the step at which a bat shape
//! touches the ball at rest on the tee. The bat's velocities there are interpolated linearly
//! between those Rapier reports at the step's start and end, so that they do not jump where the
//! impact time crosses a step boundary. The impulse there ([`crate::sim::impact`]) gives the
//! ball's exit velocity and spin. The ball then flies by the aerodynamic ODE of
//! [`crate::sim::flight`] to its first ground contact: its fate is fixed at the impact, so physics
//! stops there unless a trace is recorded (then the arm swings on for the picture, and the swing's
//! statistics stay those up to the impact). The bat's recoil is not applied to the arm: it cannot
//! change the ball's flight, and its tangential part (the ball's grip spins the bat about its
//! long axis, 0.0004 kg·m²) overwhelms the simulated wrist's 15 N·m in one step, which the
//! multibody does not survive; the recorded follow-through is that of an unloaded swing.
//!
//! Strikes: before the impact every step's poses are tested for self-collision and contact with
//! the ground and the tee ([`crate::sim::strikes`]); a strike ends the swing, the ball unhit.
//!
//! This module is the orchestrator ([`SwingSim`]: a physics step, then the events); its stages
//! have one file each: `drive` (the joints' commands and the step's substeps), `contact` (the
//! bat meeting the ball, strikes, the closest approach), `ball_flight` (the batted ball's
//! flight), `measure` (the kinematic sequence and the second hand's grip) and `outcome` (what a
//! swing gives back). Reports of an outcome are
//! [`crate::record`]'s.

mod ball_flight;
use ball_flight::position_along;
mod contact;
mod drive;
mod measure;
mod model;
mod outcome;

pub use model::SwingModel;
pub use outcome::{GripUse, SegmentPeak, SwingOutcome, SwingTrace};

use std::sync::Arc;

use rapier3d::prelude::PhysicsWorld;

use nalgebra::{Isometry3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::sim::actuator::{ImplicitDrive, JointUse, MotorCommand};
use crate::sim::flight::{Landing, Launch};
use crate::sim::impact;
use crate::sim::scene::{Scene, SceneConfig};
use crate::sim::strikes::{Strike, StrikeKind};

/// Joint-space PD control.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlConfig {
    /// Control rate (Hz): how often new targets reach the motors. The control period must be a
    /// whole number of physics steps. Default 1000.
    pub rate_hz: f64,
    /// Stiffness per N·m of effort limit (1/rad): kp = this · effort, so the motor gives its full
    /// torque at an error of 1/this rad. Default 40 (full torque at 0.025 rad ≈ 1.4°).
    pub stiffness_per_effort: f64,
    /// Damping time (s): kd = this · kp. Default 0.01.
    pub damping_time: f64,
}

impl Default for ControlConfig {
    fn default() -> Self {
        Self {
            rate_hz: 1000.0,
            stiffness_per_effort: 40.0,
            damping_time: 0.01,
        }
    }
}

impl ControlConfig {
    /// Checks the fields and that the control period is a whole number of physics steps of `dt`.
    pub fn validate(&self, dt: f64) -> Result<()> {
        check_range("rate_hz", self.rate_hz, 1.0, 100_000.0)?;
        check_range("stiffness_per_effort", self.stiffness_per_effort, 1e-3, 1e6)?;
        check_range("damping_time", self.damping_time, 0.0, 10.0)?;
        let ratio = 1.0 / (self.rate_hz * dt);
        if ratio < 0.999 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(Error::invalid(
                "rate_hz",
                format!(
                    "the control period 1/{} s must be a whole multiple of the physics step scene.dt = {dt} s",
                    self.rate_hz
                ),
            ));
        }
        Ok(())
    }

    /// Physics steps per control period (each of `dt` s).
    pub fn physics_steps_per_period(&self, dt: f64) -> usize {
        (1.0 / (self.rate_hz * dt)).round().max(1.0) as usize
    }
}

/// The impact that hit the ball.
#[derive(Clone, Debug)]
struct Hit {
    time: f64,
    launch: Launch,
    result: impact::ImpactResult,
    from_knob: f64,
    landing: Landing,
    /// [`SwingOutcome::bat_speed_bound_mps`].
    speed_bound: f64,
}

/// Where the ball is in its story.
#[derive(Clone, Debug)]
enum Ball {
    /// At rest on the tee.
    OnTee,
    /// Hit: its flight is known.
    Hit(Box<Hit>),
    /// The swing struck something first; the ball stays on the tee.
    Struck(Strike),
}

/// Speed (rad/s) above which a joint reaching its limit within a step is a strike of the stop
/// ([`Drive::ImplicitPd`](crate::sim::actuator::Drive::ImplicitPd) drives such steps by motor rows,
/// at [`STRIKE_SUBSTEPS`] at least).
pub const LIMIT_STRIKE_SPEED: f64 = 0.5;
/// Solver substeps of a step in which a joint strikes its stop under
/// [`Drive::ImplicitPd`](crate::sim::actuator::Drive::ImplicitPd).
pub const STRIKE_SUBSTEPS: usize = 16;

/// Largest joint speed (rad/s) that is not taken as a diverged simulation.
const DIVERGENCE_SPEED: f64 = 1000.0;
/// The free flight's step with fixed-step RK4 ([`crate::sim::flight::fly_to_ground`], the check
/// on the adaptive integration) (s).
pub const FLIGHT_DT: f64 = 1e-3;
/// How far (m) a bat shape's swept bounding sphere must stay clear of the ball for the step's
/// exact-time cast against it to be skipped: far above parry3d's f32 rounding at these sizes.
const CAST_SKIP_MARGIN: f64 = 1e-3;
/// Longest free flight integrated (s).
pub const MAX_FLIGHT_TIME: f64 = 30.0;
/// Every how many RK4 steps the fixed-step free flight's path is sampled for recordings.
pub const FLIGHT_SAMPLE_EVERY: usize = 10;
/// How often the free flight's path is sampled for recordings (s).
pub const FLIGHT_SAMPLE_INTERVAL: f64 = FLIGHT_DT * FLIGHT_SAMPLE_EVERY as f64;

/// A swing being simulated: the data of one episode, started from a [`SwingModel`] and reset to
/// it in place.
pub struct SwingSim {
    model: Arc<SwingModel>,
    /// The episode's Rapier world, copied from the model's template at the start.
    world: PhysicsWorld,
    commands: Vec<MotorCommand>,
    /// This step's drives under [`Drive::ImplicitPd`](crate::sim::actuator::Drive::ImplicitPd).
    drives: Vec<ImplicitDrive>,
    joints: Vec<JointUse>,
    on_limit: Vec<bool>,
    steps: usize,
    /// Rapier's solver substeps over the steps so far.
    substeps: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// The joint speeds at the current step's start.
    qd0: Vec<f64>,
    /// The actuators' torques at the current step's start (N·m).
    torque0: Vec<f64>,
    ball: Ball,
    closest_gap: f64,
    before: Vec<Isometry3<f64>>,
    after: Vec<Isometry3<f64>>,
    /// The bat's velocity (of its centre of mass) and angular velocity at the step's start.
    bat_velocity_before: (Vector3<f64>, Vector3<f64>),
    /// The same at the step's end.
    bat_velocity_after: (Vector3<f64>, Vector3<f64>),
    /// How the second hand has held the bat so far, if one holds it.
    grip: Option<GripUse>,
    /// The kinematic sequence so far (`scene.sequence`'s segments).
    sequence: Vec<SegmentPeak>,
    trace: Option<SwingTrace>,
}

impl SwingSim {
    /// Starts a swing in `scene` (built from `config`, not stepped) with the controller
    /// `control`; `record` keeps a [`SwingTrace`]. A model compiled for this one swing: many
    /// swings of one scene share one [`SwingModel`] ([`Self::start`]).
    pub fn new(scene: Scene, config: &SceneConfig, control: &ControlConfig, record: bool) -> Self {
        Self::start(Arc::new(SwingModel::new(scene, config, control)), record)
    }

    /// Starts a swing of `model` with the arm at rest at the model's start; `record` keeps a
    /// [`SwingTrace`].
    pub fn start(model: Arc<SwingModel>, record: bool) -> Self {
        let dof = model.scene.robot.dof();
        let mut sim = SwingSim {
            world: model.fresh_world(),
            model,
            commands: Vec::with_capacity(dof),
            drives: Vec::with_capacity(dof),
            joints: Vec::new(),
            on_limit: Vec::new(),
            steps: 0,
            substeps: 0,
            q: Vec::new(),
            qd: Vec::new(),
            qd0: Vec::new(),
            torque0: Vec::new(),
            ball: Ball::OnTee,
            closest_gap: f64::INFINITY,
            before: Vec::new(),
            after: Vec::new(),
            bat_velocity_before: (Vector3::zeros(), Vector3::zeros()),
            bat_velocity_after: (Vector3::zeros(), Vector3::zeros()),
            grip: None,
            sequence: Vec::new(),
            trace: None,
        };
        sim.begin(record);
        sim
    }

    /// Puts the swing back to its model's start, in place (its storage kept): the same, bit for
    /// bit, as [`Self::start`] of the same model.
    pub fn reset(&mut self, record: bool) {
        self.world = self.model.fresh_world();
        self.begin(record);
    }

    /// The episode's state at the start, with `world` just copied from the model.
    fn begin(&mut self, record: bool) {
        let dof = self.model.scene.robot.dof();
        self.commands.clear();
        self.drives.clear();
        self.joints.clear();
        self.joints.resize(dof, JointUse::default());
        self.on_limit.clear();
        self.on_limit.resize(dof, false);
        self.steps = 0;
        self.substeps = 0;
        for v in [&mut self.q, &mut self.qd, &mut self.qd0, &mut self.torque0] {
            v.clear();
            v.resize(dof, 0.0);
        }
        self.ball = Ball::OnTee;
        self.closest_gap = f64::INFINITY;
        self.before.clear();
        self.bat_velocity_before = (Vector3::zeros(), Vector3::zeros());
        self.grip = self
            .model
            .scene
            .second_hand
            .as_ref()
            .map(|_| GripUse::default());
        self.sequence.clear();
        self.sequence.extend(
            self.model
                .scene
                .sequence
                .iter()
                .map(|(link, _)| SegmentPeak {
                    link: link.clone(),
                    ..SegmentPeak::default()
                }),
        );
        self.trace = record.then(SwingTrace::default);
        let robot = &self.model.scene.robot;
        robot.joint_state(&self.world, &mut self.q, &mut self.qd);
        robot.body_poses(&self.world, &mut self.after);
        self.bat_velocity_after = self.bat_velocity();
        let unset = vec![f64::NAN; dof];
        self.snapshot(&unset, &unset);
    }

    /// The compiled swing this one runs.
    pub fn model(&self) -> &Arc<SwingModel> {
        &self.model
    }

    /// The episode's Rapier world as it is now.
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.model.control_period()
    }

    /// Physics steps so far.
    pub fn physics_steps(&self) -> usize {
        self.steps
    }

    /// Rapier's solver substeps over the physics steps so far: one per step at the default
    /// drive, more in a step that strikes a stop ([`STRIKE_SUBSTEPS`]).
    pub fn solver_substeps(&self) -> usize {
        self.substeps
    }

    /// Simulated time so far (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.model.dt
    }

    /// Measured joint angles (rad).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Measured joint velocities (rad/s).
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }

    /// Whether the ball's fate is fixed: hit (its flight known) or the swing struck something.
    pub fn ball_resolved(&self) -> bool {
        !matches!(self.ball, Ball::OnTee)
    }

    /// The scene being simulated, as it starts (its world is the model's template; the
    /// episode's is [`Self::world`]).
    pub fn scene(&self) -> &Scene {
        &self.model.scene
    }

    /// Simulates one control period tracking `q_des` (rad) and `qd_des` (rad/s). Once the ball's
    /// fate is fixed nothing is simulated, unless a trace is recorded.
    pub fn control_step(&mut self, q_des: &[f64], qd_des: &[f64]) -> Result<()> {
        if self.ball_resolved() && self.trace.is_none() {
            return Ok(());
        }
        for _ in 0..self.model.steps_per_period {
            self.physics_step(q_des, qd_des)?;
            self.snapshot(q_des, qd_des);
        }
        Ok(())
    }

    fn physics_step(&mut self, q_des: &[f64], qd_des: &[f64]) -> Result<()> {
        self.drive(q_des, qd_des);
        std::mem::swap(&mut self.before, &mut self.after);
        self.world.step();
        self.steps += 1;
        self.substeps += self.world.integration_parameters.num_solver_iterations;
        let robot = &self.model.scene.robot;
        robot.clamp_joint_speeds(&mut self.world);
        robot.body_poses(&self.world, &mut self.after);
        robot.joint_state(&self.world, &mut self.q, &mut self.qd);
        self.bat_velocity_before = self.bat_velocity_after;
        self.bat_velocity_after = self.bat_velocity();
        if !self.q.iter().chain(&self.qd).all(|x| x.is_finite()) {
            return Err(Error::Divergence(format!(
                "non-finite joint state after {} physics steps",
                self.steps
            )));
        }
        let fastest = self.qd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if fastest > DIVERGENCE_SPEED {
            return Err(Error::Divergence(format!(
                "joint speed {fastest:.0} rad/s exceeds {DIVERGENCE_SPEED} after {} physics steps",
                self.steps
            )));
        }
        if matches!(self.ball, Ball::OnTee) {
            self.record_joints();
            self.record_grip();
            self.record_sequence();
            self.meet_the_ball();
        }
        Ok(())
    }

    fn snapshot(&mut self, q_des: &[f64], qd_des: &[f64]) {
        let Some(trace) = &mut self.trace else { return };
        let t = self.steps as f64 * self.model.dt;
        trace.time.push(t);
        trace.bodies.push(self.after.clone());
        let ball = match &self.ball {
            Ball::Hit(hit) if t >= hit.time => position_along(&trace.flight, t),
            _ => self.model.scene.ball_rest,
        };
        trace.ball.push(ball);
        trace.q.push(self.q.clone());
        trace.q_des.push(q_des.to_vec());
        trace.qd.push(self.qd.clone());
        trace.qd_des.push(qd_des.to_vec());
    }

    /// Ends the swing and scores it.
    pub fn finish(mut self) -> (SwingOutcome, Option<SwingTrace>) {
        self.take_outcome()
    }

    /// Scores the swing and hands over its trace, leaving the data to [`Self::reset`].
    pub fn take_outcome(&mut self) -> (SwingOutcome, Option<SwingTrace>) {
        let mut o = SwingOutcome::unhit(self.steps);
        o.max_joint_speed_ratio = self
            .joints
            .iter()
            .map(|j| j.max_speed_ratio)
            .fold(0.0, f64::max);
        o.joint_limit_hits = self.joints.iter().map(|j| j.limit_hits).sum();
        o.joints = std::mem::take(&mut self.joints);
        o.second_hand = self.grip.take();
        o.sequence = std::mem::take(&mut self.sequence);
        let field = &self.model.field;
        match std::mem::replace(&mut self.ball, Ball::OnTee) {
            Ball::OnTee => o.closest_gap_m = self.closest_gap,
            Ball::Struck(strike) => {
                o.closest_gap_m = self.closest_gap;
                o.self_collision = strike.kind == StrikeKind::SelfCollision;
                o.ground_strike = strike.kind == StrikeKind::GroundStrike;
                o.tee_strike = strike.kind == StrikeKind::TeeStrike;
                o.strike = Some(strike);
            }
            Ball::Hit(hit) => {
                let point = Vector2::new(hit.landing.point.x, hit.landing.point.y);
                o.contact = true;
                o.fair = field.is_fair(&point);
                o.flight_distance_m = field.distance(&point);
                o.exit_speed_mps = hit.launch.speed_mps;
                o.launch_angle_deg = hit.launch.launch_angle_deg;
                o.spray_angle_deg = hit.launch.spray_angle_deg;
                o.backspin_rpm = hit.launch.backspin_rpm;
                o.sidespin_rpm = hit.launch.sidespin_rpm;
                o.landing_spray_angle_deg = field.spray_angle_deg(&point);
                o.landing_point_m = [point.x, point.y];
                o.landing_time_s = hit.time + hit.landing.time;
                o.hang_time_s = hit.landing.time;
                o.apex_m = hit.landing.apex;
                o.contact_time_s = Some(hit.time);
                o.bat_speed_mps = hit.result.bat_speed;
                o.bat_speed_bound_mps = hit.speed_bound;
                o.impact_from_knob_m = hit.from_knob;
                o.collision_efficiency = hit.result.collision_efficiency;
                o.cor = hit.result.cor;
            }
        }
        (o, self.trace.take())
    }
}
