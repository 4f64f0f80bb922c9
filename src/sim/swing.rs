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

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use parry3d::query::{self, NonlinearRigidMotion};
use parry3d::shape::{Ball as Sphere, Shape};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::sim::actuator::{
    Actuator, ActuatorConfig, Drive, ImplicitDrive, JointUse, LIMIT_RELEASE, MotorCommand,
};
use crate::sim::convert::{to_pose, to_vec};
use crate::sim::flight::{
    Field, FlightSample, FlightState, Landing, Launch, Projectile, fly_adaptive,
};
use crate::sim::impact::{self, BallState, BatState, ContactGeometry, ImpactConfig};
use crate::sim::motion::{Interpolated, segment_distance};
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

/// What happened to the ball, and what the swing asked of the arm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SwingOutcome {
    /// Whether the bat hit the ball.
    pub contact: bool,
    /// Whether the ball landed in fair territory (±45° of the field direction).
    pub fair: bool,
    /// Flight distance along the field (m), see [`Field::distance`]; 0 for a miss.
    pub flight_distance_m: f64,
    /// Ball speed right after the impact (m/s); 0 for a miss.
    pub exit_speed_mps: f64,
    /// Elevation of the exit velocity above the horizontal (deg).
    pub launch_angle_deg: f64,
    /// Horizontal angle of the exit velocity from the field direction, left positive (deg).
    pub spray_angle_deg: f64,
    /// Backspin right after the impact (rpm), see [`crate::sim::flight::Launch`].
    pub backspin_rpm: f64,
    /// Sidespin right after the impact (rpm); positive curves the ball to the left.
    pub sidespin_rpm: f64,
    /// Horizontal angle of the landing point from the field direction, left positive (deg).
    pub landing_spray_angle_deg: f64,
    /// Where the ball first touched the ground, [x, y] (m).
    pub landing_point_m: [f64; 2],
    /// Time from the start of the swing to the landing (s).
    pub landing_time_s: f64,
    /// Time in the air from the impact to the landing (s).
    pub hang_time_s: f64,
    /// Highest height of the ball's centre in flight (m).
    pub apex_m: f64,
    /// Time of the impact from the start of the swing (s), if any.
    pub contact_time_s: Option<f64>,
    /// Speed of the bat's material point at the impact (m/s).
    pub bat_speed_mps: f64,
    /// The most the bat could move where it meets the ball (its centre), at the impact's pose,
    /// with every driven joint at its speed limit (m/s): Σ speed limit × distance from the
    /// joint's axis.
    #[serde(default)]
    pub bat_speed_bound_mps: f64,
    /// Distance of the impact point from the bat's knob along its axis (m).
    pub impact_from_knob_m: f64,
    /// Collision efficiency q = (v_out − v_bat)/(v_bat − v_in) along the impact normal.
    pub collision_efficiency: f64,
    /// The normal coefficient of restitution of the impact.
    pub cor: f64,
    /// Smallest gap between the bat's and the ball's surfaces before contact (m); 0 after a hit.
    pub closest_gap_m: f64,
    /// Physics steps simulated by Rapier.
    pub physics_steps: usize,
    /// Whether the simulation went non-finite or exploded (the swing then scores as a miss).
    pub diverged: bool,
    /// What the swing struck before the ball, if anything (the ball is then not hit).
    pub strike: Option<Strike>,
    /// Whether the swing struck its own body before the ball.
    pub self_collision: bool,
    /// Whether the swing struck the ground before the ball.
    pub ground_strike: bool,
    /// Whether the swing struck the tee before the ball.
    pub tee_strike: bool,
    /// Largest |q̇|/q̇_max of any joint up to the impact (or over the whole swing for a miss).
    pub max_joint_speed_ratio: f64,
    /// Times any joint ran into a position limit, over the same span.
    pub joint_limit_hits: usize,
    /// What the swing asked of each joint, over the same span.
    pub joints: Vec<JointUse>,
}

impl SwingOutcome {
    /// A swing without a hit (nothing measured yet).
    fn unhit(physics_steps: usize) -> Self {
        Self {
            contact: false,
            fair: false,
            flight_distance_m: 0.0,
            exit_speed_mps: 0.0,
            launch_angle_deg: 0.0,
            spray_angle_deg: 0.0,
            backspin_rpm: 0.0,
            sidespin_rpm: 0.0,
            landing_spray_angle_deg: 0.0,
            landing_point_m: [0.0, 0.0],
            landing_time_s: 0.0,
            hang_time_s: 0.0,
            apex_m: 0.0,
            contact_time_s: None,
            bat_speed_mps: 0.0,
            bat_speed_bound_mps: 0.0,
            impact_from_knob_m: 0.0,
            collision_efficiency: 0.0,
            cor: 0.0,
            closest_gap_m: 0.0,
            physics_steps,
            diverged: false,
            strike: None,
            self_collision: false,
            ground_strike: false,
            tee_strike: false,
            max_joint_speed_ratio: 0.0,
            joint_limit_hits: 0,
            joints: Vec::new(),
        }
    }

    /// The outcome of a swing whose simulation diverged after `physics_steps` steps: scored as
    /// a miss.
    pub fn diverged(physics_steps: usize) -> Self {
        Self {
            diverged: true,
            ..Self::unhit(physics_steps)
        }
    }

    /// The outcome as labelled lines for reports: what the `swing` command prints and the
    /// recording's summary shows.
    pub fn report(&self) -> Vec<(&'static str, String)> {
        let mut lines = vec![(
            "contact",
            match (&self.strike, self.contact) {
                (Some(s), _) => format!("no: struck {} first", s.between.join("–")),
                (None, true) => "yes".into(),
                (None, false) => format!("no (missed by {:.3} m)", self.closest_gap_m),
            },
        )];
        if self.contact {
            lines.extend([
                (
                    "flight distance",
                    format!(
                        "{:.2} m ({})",
                        self.flight_distance_m,
                        if self.fair { "fair" } else { "foul" }
                    ),
                ),
                ("exit speed", format!("{:.2} m/s", self.exit_speed_mps)),
                (
                    "launch",
                    format!(
                        "{:.1}° up, {:.1}° spray",
                        self.launch_angle_deg, self.spray_angle_deg
                    ),
                ),
                (
                    "spin",
                    format!(
                        "{:.0} rpm back, {:.0} rpm side",
                        self.backspin_rpm, self.sidespin_rpm
                    ),
                ),
                (
                    "bat at impact",
                    format!(
                        "{:.2} m/s, {:.3} m from the knob, collision efficiency {:.3}",
                        self.bat_speed_mps, self.impact_from_knob_m, self.collision_efficiency
                    ),
                ),
                (
                    "flight",
                    format!(
                        "hang time {:.2} s, apex {:.2} m",
                        self.hang_time_s, self.apex_m
                    ),
                ),
                (
                    "landing point",
                    format!(
                        "({:.2}, {:.2}) m",
                        self.landing_point_m[0], self.landing_point_m[1]
                    ),
                ),
            ]);
        }
        lines.push((
            "joints to impact",
            format!(
                "≤ {:.2} of their speed limits, {} limit hits",
                self.max_joint_speed_ratio, self.joint_limit_hits
            ),
        ));
        lines
    }

    /// Whether the swing struck anything before the ball.
    pub fn struck(&self) -> bool {
        self.strike.is_some()
    }
}

/// Snapshots of the swing for recording: one row per physics step.
#[derive(Clone, Debug, Default)]
pub struct SwingTrace {
    /// Simulated time of each row (s).
    pub time: Vec<f64>,
    /// World pose of each robot body per row: `bodies[row][body]`.
    pub bodies: Vec<Vec<Isometry3<f64>>>,
    /// Ball centre per row (m): on the tee, then along its flight.
    pub ball: Vec<Vector3<f64>>,
    /// Measured joint angles per row (rad).
    pub q: Vec<Vec<f64>>,
    /// Desired joint angles per row (rad).
    pub q_des: Vec<Vec<f64>>,
    /// Measured joint speeds per row (rad/s).
    pub qd: Vec<Vec<f64>>,
    /// Desired joint speeds per row (rad/s).
    pub qd_des: Vec<Vec<f64>>,
    /// The ball's flight from the impact (times those of the swing), ending at the landing.
    pub flight: Vec<FlightSample>,
}

impl SwingTrace {
    /// The desired and measured joint angles (rad) as CSV, one row per physics step: columns
    /// `time_s`, then `<joint>_des` and `<joint>` for each of `names`.
    pub fn joints_csv(&self, names: &[String]) -> String {
        let mut out = String::from("time_s");
        for name in names {
            out.push_str(&format!(",{name}_des,{name}"));
        }
        out.push('\n');
        for ((t, q_des), q) in self.time.iter().zip(&self.q_des).zip(&self.q) {
            out.push_str(&format!("{t:.6}"));
            for (d, m) in q_des.iter().zip(q) {
                out.push_str(&format!(",{d:.9},{m:.9}"));
            }
            out.push('\n');
        }
        out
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
/// ([`Drive::ImplicitPd`] drives such steps by motor rows, at [`STRIKE_SUBSTEPS`] at least).
pub const LIMIT_STRIKE_SPEED: f64 = 0.5;
/// Solver substeps of a step in which a joint strikes its stop under [`Drive::ImplicitPd`].
pub const STRIKE_SUBSTEPS: usize = 16;
/// Solver substeps of a step that starts with a joint on its stop under [`Drive::ImplicitPd`]
/// (of 2, 4, 8, 16: the imitation swing's follow-through departs from the converged one by 2.2,
/// 1.9, 0.34 and 0.28 rad; motor rows at 4 substeps: 0.37).
pub const RESTING_SUBSTEPS: usize = 8;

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

/// A swing being simulated.
pub struct SwingSim {
    scene: Scene,
    projectile: Projectile,
    impact: ImpactConfig,
    field: Field,
    dt: f64,
    /// Physics steps per control period.
    steps_per_period: usize,
    /// Rapier's solver substeps per physics step, as configured.
    substeps: usize,
    /// The actuators' torque–speed model.
    actuation: ActuatorConfig,
    actuators: Vec<Actuator>,
    commands: Vec<MotorCommand>,
    /// This step's drives under [`Drive::ImplicitPd`].
    drives: Vec<ImplicitDrive>,
    joints: Vec<JointUse>,
    on_limit: Vec<bool>,
    steps: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// The joint speeds at the current step's start.
    qd0: Vec<f64>,
    /// The actuators' torques at the current step's start (N·m).
    torque0: Vec<f64>,
    ball: Ball,
    closest_gap: f64,
    /// The farthest bat point from the bat's centre of mass (m).
    bat_reach: f64,
    /// Per shape of [`Robot::end_shapes`]: its bounding sphere's centre (end body's frame, m)
    /// and radius (m).
    bat_spheres: Vec<(Vector3<f64>, f64)>,
    before: Vec<Isometry3<f64>>,
    after: Vec<Isometry3<f64>>,
    /// The bat's velocity (of its centre of mass) and angular velocity at the step's start.
    bat_velocity_before: (Vector3<f64>, Vector3<f64>),
    /// The same at the step's end.
    bat_velocity_after: (Vector3<f64>, Vector3<f64>),
    trace: Option<SwingTrace>,
}

impl SwingSim {
    /// Starts a swing in `scene` (built from `config`) with the controller `control`; `record`
    /// keeps a [`SwingTrace`].
    pub fn new(scene: Scene, config: &SceneConfig, control: &ControlConfig, record: bool) -> Self {
        let robot = &scene.robot;
        let actuators: Vec<Actuator> = robot
            .effort
            .iter()
            .zip(&robot.velocity)
            .map(|(&effort, &speed)| {
                let kp = control.stiffness_per_effort * effort;
                Actuator {
                    effort,
                    speed,
                    kp,
                    kd: control.damping_time * kp,
                }
            })
            .collect();
        let dof = robot.dof();
        let mut sim = SwingSim {
            projectile: config.projectile(),
            impact: config.impact,
            field: config.field(),
            dt: config.dt,
            steps_per_period: control.physics_steps_per_period(config.dt),
            substeps: config.solver_iterations,
            actuation: config.actuators.for_model(&scene.model),
            commands: Vec::with_capacity(dof),
            drives: Vec::with_capacity(dof),
            joints: vec![JointUse::default(); dof],
            on_limit: vec![false; dof],
            actuators,
            steps: 0,
            q: vec![0.0; dof],
            qd: vec![0.0; dof],
            qd0: vec![0.0; dof],
            torque0: vec![0.0; dof],
            ball: Ball::OnTee,
            closest_gap: f64::INFINITY,
            bat_reach: 0.0,
            bat_spheres: Vec::new(),
            before: Vec::new(),
            after: Vec::new(),
            bat_velocity_before: (Vector3::zeros(), Vector3::zeros()),
            bat_velocity_after: (Vector3::zeros(), Vector3::zeros()),
            trace: record.then(SwingTrace::default),
            scene,
        };
        sim.scene
            .robot
            .joint_state(&sim.scene.world, &mut sim.q, &mut sim.qd);
        sim.scene.robot.body_poses(&sim.scene.world, &mut sim.after);
        sim.bat_velocity_after = sim.bat_velocity();
        sim.bat_spheres = sim.bat_spheres();
        sim.bat_reach = sim
            .bat_spheres
            .iter()
            .map(|(centre, radius)| (centre - sim.scene.bat.com).norm() + radius)
            .fold(0.0, f64::max);
        let unset = vec![f64::NAN; dof];
        sim.snapshot(&unset, &unset);
        sim
    }

    /// Each bat shape's bounding sphere: centre (end body's frame, m) and radius (m).
    fn bat_spheres(&self) -> Vec<(Vector3<f64>, f64)> {
        let robot = &self.scene.robot;
        robot
            .end_shapes
            .iter()
            .map(|&i| {
                let s = &robot.shapes[i];
                let sphere = s.shape.compute_local_bounding_sphere();
                let c = sphere.center;
                let centre = s.in_body * Point3::new(c.x as f64, c.y as f64, c.z as f64);
                (centre.coords, sphere.radius as f64)
            })
            .collect()
    }

    /// The bat's centre-of-mass velocity and angular velocity now (m/s, rad/s).
    fn bat_velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        let robot = &self.scene.robot;
        let body = &self.scene.world.bodies[robot.bodies[robot.end_body]];
        let com = self.after[robot.end_body] * Point3::from(self.scene.bat.com);
        let v = body.velocity_at_point(to_vec(&com.coords));
        let w = body.angvel();
        (
            Vector3::new(v.x as f64, v.y as f64, v.z as f64),
            Vector3::new(w.x as f64, w.y as f64, w.z as f64),
        )
    }

    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.dt * self.steps_per_period as f64
    }

    /// Physics steps so far.
    pub fn physics_steps(&self) -> usize {
        self.steps
    }

    /// Simulated time so far (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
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

    /// The scene being simulated.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Launches the resting ball with `velocity` (m/s) and `spin` (rad/s) at the current time, as
    /// if the bat had hit it there: its flight is integrated at once. For tests of the flight.
    pub fn launch_ball(&mut self, velocity: Vector3<f64>, spin: Vector3<f64>) {
        let start = FlightState {
            position: self.scene.ball_rest,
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
            impulse: velocity * self.projectile.mass,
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

    fn set_hit(&mut self, hit: Hit) {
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

    /// Simulates one control period tracking `q_des` (rad) and `qd_des` (rad/s). Once the ball's
    /// fate is fixed nothing is simulated, unless a trace is recorded.
    pub fn control_step(&mut self, q_des: &[f64], qd_des: &[f64]) -> Result<()> {
        if self.ball_resolved() && self.trace.is_none() {
            return Ok(());
        }
        for _ in 0..self.steps_per_period {
            self.physics_step(q_des, qd_des)?;
            self.snapshot(q_des, qd_des);
        }
        Ok(())
    }

    fn physics_step(&mut self, q_des: &[f64], qd_des: &[f64]) -> Result<()> {
        self.commands.clear();
        self.drives.clear();
        for (k, a) in self.actuators.iter().enumerate() {
            // The speed half-way through the step, from the last step's change (`qd0` still holds
            // the last step's start speed here).
            let mid = self.qd[k] + 0.5 * (self.qd[k] - self.qd0[k]);
            let c = a.command(
                &self.actuation,
                q_des[k],
                qd_des[k],
                self.q[k],
                self.qd[k],
                mid,
                self.dt,
            );
            self.torque0[k] = c.capped_torque(self.q[k], self.qd[k]);
            if self.actuation.drive == Drive::ImplicitPd {
                self.drives.push(c.implicit(
                    self.q[k] + 0.5 * self.dt * self.qd[k],
                    mid,
                    self.actuation.saturation_band,
                ));
            }
            self.commands.push(c);
        }
        self.qd0.copy_from_slice(&self.qd);
        let substeps = self.substeps;
        let implicit = self.actuation.drive == Drive::ImplicitPd;
        let strike = implicit && self.strikes_a_limit();
        if implicit && !strike {
            self.scene.robot.set_implicit_drives(
                &mut self.scene.world,
                &self.drives,
                &self.q,
                &self.qd,
                self.dt,
            );
        } else {
            self.scene
                .robot
                .set_motors(&mut self.scene.world, &self.commands);
        }
        if self.scene.model.is_counterbalanced() {
            let springs = self
                .scene
                .model
                .spring_torques(&self.q, &self.scene.mount.rotation);
            self.scene
                .robot
                .add_joint_torques(&mut self.scene.world, &springs);
        }
        let resting = implicit && self.rests_on_a_stop();
        let params = &mut self.scene.world.integration_parameters;
        params.num_solver_iterations = if strike {
            substeps.max(STRIKE_SUBSTEPS)
        } else if resting {
            substeps.max(RESTING_SUBSTEPS)
        } else {
            substeps
        };
        std::mem::swap(&mut self.before, &mut self.after);
        self.scene.world.step();
        self.steps += 1;
        let robot = &self.scene.robot;
        robot.clamp_joint_speeds(&mut self.scene.world);
        robot.body_poses(&self.scene.world, &mut self.after);
        robot.joint_state(&self.scene.world, &mut self.q, &mut self.qd);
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
            self.meet_the_ball();
        }
        Ok(())
    }

    /// Whether a joint reaches a position limit within this step at more than
    /// [`LIMIT_STRIKE_SPEED`]: an impulsive stop, which the implicit PD would resist in every
    /// other joint with its springs and damping uncapped for the length of the impulse. Such a
    /// step is driven by motor rows instead, whose impulses keep to each joint's cap.
    fn strikes_a_limit(&self) -> bool {
        let robot = &self.scene.robot;
        (0..self.q.len()).any(|k| {
            let (lower, upper) = robot.limits[k];
            let (q, qd) = (self.q[k], self.qd[k]);
            let ahead = q + qd * self.dt;
            qd.abs() > LIMIT_STRIKE_SPEED
                && ((qd > 0.0 && ahead >= upper) || (qd < 0.0 && ahead <= lower))
        })
    }

    /// Whether a joint starts this step within [`LIMIT_RELEASE`] of a position limit: its limit
    /// row is then solved at [`RESTING_SUBSTEPS`] under [`Drive::ImplicitPd`] (at one substep a
    /// wrist resting on its stop under the implicit springs chatters off it).
    fn rests_on_a_stop(&self) -> bool {
        let robot = &self.scene.robot;
        (0..self.q.len()).any(|k| {
            let (lower, upper) = robot.limits[k];
            self.q[k] - lower < LIMIT_RELEASE || upper - self.q[k] < LIMIT_RELEASE
        })
    }

    /// Accumulates what this step asked of the joints: the actuator's torque and power at the
    /// step's start (the state its cap is set from), the speed and limits at its end.
    fn record_joints(&mut self) {
        let robot = &self.scene.robot;
        for (k, a) in self.actuators.iter().enumerate() {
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

    /// After a step with the ball on the tee: the impact (at its exact time in the step), or a
    /// strike, or the closest approach so far.
    fn meet_the_ball(&mut self) {
        let e = self.scene.robot.end_body;
        let bat_motion =
            Interpolated::between(&self.before[e], &self.after[e], self.scene.bat.com, self.dt);
        // Every bat point stays within `bat_reach` of its centre of mass, which moves along a
        // segment over the step: beyond that the ball cannot be touched, and the closest gap can
        // only shrink where this bound is below it.
        let (c0, c1) = bat_motion.center_path(self.dt);
        let bound = segment_distance(&self.scene.ball_rest, &c0, &c1)
            - self.bat_reach
            - self.projectile.radius;
        let first = if bound <= 0.0 {
            self.first_contact(&bat_motion)
        } else {
            None
        };
        let (robot, model) = (&self.scene.robot, &self.scene.model);
        let Some((tau, shape_index)) = first else {
            if let Some(strike) = self.scene.strikes.check(model, &robot.shapes, &self.after) {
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
            .map(|(p0, p1)| Interpolated::between(p0, p1, Vector3::zeros(), self.dt).at(tau))
            .collect();
        if let Some(strike) = self.scene.strikes.check(model, &robot.shapes, &at_impact) {
            self.ball = Ball::Struck(strike);
            return;
        }
        let Some((result, from_knob)) = self.impact(&bat_motion, tau, shape_index) else {
            // Touching but not approaching (a graze moving apart): no impulse.
            return;
        };
        let landing = self.fly(FlightState {
            position: self.scene.ball_rest,
            velocity: result.ball.velocity,
            spin: result.ball.spin,
        });
        let scene = &self.scene;
        let speed_bound = scene.model.point_speed_bound(
            &self.q,
            &scene.mount,
            scene.robot.end_link,
            &scene.ball_rest,
        );
        self.set_hit(Hit {
            time: self.time() - self.dt + tau,
            launch: Launch::of(&result.ball.velocity, &result.ball.spin),
            result,
            from_knob,
            landing,
            speed_bound,
        });
    }

    /// The earliest time in the step (s from its start) at which a bat shape moving by
    /// `bat_motion` touches the resting ball, and that shape's index.
    fn first_contact(&self, bat_motion: &Interpolated) -> Option<(f64, usize)> {
        let robot = &self.scene.robot;
        let ball_shape = Sphere::new(self.projectile.radius as f32);
        let ball_pose = Isometry3::translation(
            self.scene.ball_rest.x,
            self.scene.ball_rest.y,
            self.scene.ball_rest.z,
        );
        let ball_motion = NonlinearRigidMotion::constant_position(to_pose(&ball_pose));
        let mut first: Option<(f64, usize)> = None;
        for (&i, (centre, radius)) in robot.end_shapes.iter().zip(&self.bat_spheres) {
            // The shape's bounding sphere stays within `stray` of the segment its centre's ends
            // span: when that keeps it clear of the ball, the cast cannot meet it.
            if let Some((a, b, stray)) = bat_motion.point_path(centre, self.dt) {
                let clearance = segment_distance(&self.scene.ball_rest, &a, &b)
                    - stray
                    - radius
                    - self.projectile.radius;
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
                self.dt as f32,
                true,
            );
            if let Ok(Some(hit)) = hit {
                let t = (hit.time_of_impact as f64).clamp(0.0, self.dt);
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
    fn impact(
        &self,
        bat_motion: &Interpolated,
        tau: f64,
        shape_index: usize,
    ) -> Option<(impact::ImpactResult, f64)> {
        let pose = bat_motion.at(tau);
        let shape = &self.scene.robot.shapes[shape_index];
        let centre = self.scene.ball_rest;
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
        let bat = &self.scene.bat;
        let knob = (pose * Point3::from(bat.knob)).coords;
        let tip = (pose * Point3::from(bat.tip)).coords;
        let axis = tip - knob;
        let from_knob = (point - knob).dot(&axis) / axis.norm();
        let r = pose.rotation.to_rotation_matrix();
        let f = tau / self.dt;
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
            &self.impact,
            self.projectile.mass,
            self.projectile.radius,
            &ball,
            &bat_state,
            &contact,
        )
        .map(|result| (result, from_knob))
    }

    /// The batted ball's flight from `start` to the ground (integrated at once).
    fn fly(&self, start: FlightState) -> Landing {
        fly_adaptive(
            &self.projectile,
            start,
            MAX_FLIGHT_TIME,
            FLIGHT_SAMPLE_INTERVAL,
        )
    }

    /// Distance between the ball's surface and the nearest bat shape (m).
    fn bat_gap(&self) -> f64 {
        let robot = &self.scene.robot;
        let ball = Sphere::new(self.projectile.radius as f32);
        let c = self.scene.ball_rest;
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

    fn snapshot(&mut self, q_des: &[f64], qd_des: &[f64]) {
        let Some(trace) = &mut self.trace else { return };
        let t = self.steps as f64 * self.dt;
        trace.time.push(t);
        trace.bodies.push(self.after.clone());
        let ball = match &self.ball {
            Ball::Hit(hit) if t >= hit.time => position_along(&trace.flight, t),
            _ => self.scene.ball_rest,
        };
        trace.ball.push(ball);
        trace.q.push(self.q.clone());
        trace.q_des.push(q_des.to_vec());
        trace.qd.push(self.qd.clone());
        trace.qd_des.push(qd_des.to_vec());
    }

    /// Ends the swing and scores it.
    pub fn finish(self) -> (SwingOutcome, Option<SwingTrace>) {
        let mut o = SwingOutcome::unhit(self.steps);
        o.max_joint_speed_ratio = self
            .joints
            .iter()
            .map(|j| j.max_speed_ratio)
            .fold(0.0, f64::max);
        o.joint_limit_hits = self.joints.iter().map(|j| j.limit_hits).sum();
        o.joints = self.joints;
        match self.ball {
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
                o.fair = self.field.is_fair(&point);
                o.flight_distance_m = self.field.distance(&point);
                o.exit_speed_mps = hit.launch.speed_mps;
                o.launch_angle_deg = hit.launch.launch_angle_deg;
                o.spray_angle_deg = hit.launch.spray_angle_deg;
                o.backspin_rpm = hit.launch.backspin_rpm;
                o.sidespin_rpm = hit.launch.sidespin_rpm;
                o.landing_spray_angle_deg = self.field.spray_angle_deg(&point);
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
        (o, self.trace)
    }
}

/// The point at time `t` along a sampled path (linear between samples; the ends beyond).
fn position_along(path: &[FlightSample], t: f64) -> Vector3<f64> {
    match path.iter().position(|s| s.time >= t) {
        None => path.last().map_or_else(Vector3::zeros, |p| p.position),
        Some(0) => path[0].position,
        Some(i) => {
            let (a, b) = (&path[i - 1], &path[i]);
            a.position + (b.position - a.position) * ((t - a.time) / (b.time - a.time))
        }
    }
}
