//! The T-ball scene: the arm mounted at shoulder height beside a tee that holds a regulation
//! baseball, on flat ground. World frame: Z up, gravity (0, 0, −9.81) m/s², the tee at the origin,
//! the field along +X.
//!
//! Rapier simulates the arm only. The ball rests on the tee until the bat strikes it (the tee's
//! contact force balances its weight, so there is nothing to simulate); the impact is resolved
//! exactly at its time between physics steps ([`crate::sim::impact`]) and the ball's flight is
//! the aerodynamic ODE of [`crate::sim::flight`], until its first contact with the ground. The
//! ground and the tee's post are obstacles the swing must not strike before the ball
//! ([`crate::sim::strikes`]).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};
use parry3d::shape::SharedShape;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, Within, check_range};
use crate::sim::actuator::{ActuatorConfig, Drive};
use crate::sim::bat::{BatChoice, BatModel};
use crate::sim::flight::{Aerodynamics, Field, GRAVITY, Projectile};
use crate::sim::impact::ImpactConfig;
use crate::sim::loader::{self, LoadedRobot, RobotSource};
use crate::sim::mesh::PackagePaths;
use crate::sim::model::BodyGroups;
use crate::sim::model::RobotModel;
use crate::sim::robot::Robot;
use crate::sim::second_hand::{HeldBySecondHand, SecondHandConfig};
use crate::sim::strikes::{Obstacle, Strike, StrikeDetector, StrikeKind};
use crate::sim::turns::BodyTurn;
use crate::sim::urdf::ActuatorLimit;

/// [`SceneConfig::coriolis_refresh`] under the implicit PD drive (physics steps). Over the eight
/// swings of `bench accuracy` the joint angles and bat speed stay as close to the converged swing
/// as when the matrix is formed every step, exit speed, launch, spin and distance within 3 % of
/// that error, for 17 % fewer instructions per swing (docs/benchmarks.md, "The drive").
pub const DEFAULT_CORIOLIS_REFRESH: usize = 4;

/// Which axis of a robot's root frame points up ([`SceneConfig::up_axis`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    /// +X up.
    X,
    /// +Y up.
    Y,
    /// +Z up (URDF's convention).
    #[default]
    Z,
}

impl UpAxis {
    /// Whether it is the default, +Z.
    pub fn is_z(&self) -> bool {
        *self == UpAxis::Z
    }

    /// The rotation that turns this axis of the root frame to world +Z (a quarter turn about the
    /// root's X axis for +Y, about its Y axis for +X).
    pub fn upright(&self) -> UnitQuaternion<f64> {
        let quarter = std::f64::consts::FRAC_PI_2;
        match self {
            UpAxis::X => UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -quarter),
            UpAxis::Y => UnitQuaternion::from_axis_angle(&Vector3::x_axis(), quarter),
            UpAxis::Z => UnitQuaternion::identity(),
        }
    }
}

/// Everything physical about the scene. Lengths in m, masses in kg, times in s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneConfig {
    /// The robot's URDF file. Default `urdf/arm7.urdf`, the shipped human arm (compiled into
    /// nac-sim; a file of that name in the working directory takes precedence, see
    /// [`crate::assets`]).
    pub urdf: PathBuf,
    /// The link that holds the bat (or is the bat, with `bat: "end_link"`); its chain from the
    /// root is what the swing drives. Default `hand`.
    pub end_link: String,
    /// The bat: a preset (`"standard"`, `"youth_tee_ball"`, `"toy"`), one made to measure
    /// (`{"length": m, "mass": kg, "barrel_radius": m, "balance_point": m from the knob, …}`),
    /// attached to the end link at `grip`; or `"end_link"`: the end link is the bat, as its URDF
    /// models it. Default `"auto"`: the heaviest preset the arm holds at rest that is at most 1.5
    /// times its reach (the shipped arm's: `"standard"`, the 0.84 m, 0.9 kg wood bat).
    pub bat: BatChoice,
    /// The joints the swing drives, by name; the URDF's other movable joints are held at zero.
    /// Default (empty): the revolute and continuous joints on the chain from the root to the end
    /// link.
    pub joints: Vec<String>,
    /// Where the bat is gripped: the pose of its grip point in the end link's frame, [x, y, z]
    /// (m) then [roll, pitch, yaw] (rad), the bat's axis along the grip's +X. Default (null):
    /// automatic, 0.07 m out from the end link along the first direction in which the bat clears
    /// the arm at rest, the way the chain or the end link's geometry points first
    /// ([`crate::sim::holding`]); for the shipped arm 0.07 m past the wrist, along the hand.
    pub grip: Option<[f64; 6]>,
    /// Folders of ROS packages for `package://NAME/…` mesh URIs: NAME → folder (searched before
    /// `ROS_PACKAGE_PATH`). Default none.
    pub package_paths: PackagePaths,
    /// Actuator limits by joint name, replacing the URDF's (`{"elbow": {"effort": N·m,
    /// "velocity": rad/s}}`): for a description that gives a joint none, which is otherwise held
    /// on the chain and refused when named in `joints`. Default none.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub joint_limits: BTreeMap<String, ActuatorLimit>,
    /// Counterbalance springs the URDF leaves out, by driven joint: the share (0–1) of the
    /// gravity torque of the arm's own links (not the bat) that an ideal spring gives at every
    /// pose (`{"r_shoulder_lift_joint": 1.0}`; [`RobotModel::with_counterbalance`]): for an arm
    /// such as PR2's or Baxter's, whose motors are sized for a spring-balanced arm. Opt-in;
    /// default none.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub counterbalance: BTreeMap<String, f64>,
    /// A MoveIt SRDF whose `<disable_collisions>` link pairs are not checked for self-collision
    /// (pairs touching in the rest pose never are). Default none.
    pub srdf: Option<PathBuf>,
    /// World position of the robot's root link (the shoulder), m. Default [0, 1.05, 1.40].
    pub mount_position: [f64; 3],
    /// Place the root automatically instead (for an arm brought along): beside the tee on the +Y
    /// side, at 80 % of the arm's reach (the chain's joint offsets plus the bat to its sweet spot)
    /// from the ball, 30° above it, so the ball is within reach where a batter would stand; it
    /// replaces `mount_position`. Default (null): automatic for an arm whose driven joints are not
    /// the shipped arm's.
    pub auto_mount: Option<bool>,
    /// Rotation of the root link about world Z (deg). Default −90: the arm's zero pose points at
    /// the tee.
    pub mount_yaw_deg: f64,
    /// The axis of the root link's frame that points up: `"z"` (default; URDF's and ROS's
    /// convention, REP 103), `"y"` (models exported Y-up, as from many graphics tools) or `"x"`.
    /// The root is turned so that this axis points along world +Z, then by `mount_yaw_deg`. A URDF
    /// says nothing of its up axis, so it is not guessed.
    #[serde(skip_serializing_if = "UpAxis::is_z")]
    pub up_axis: UpAxis,
    /// A second hand on the bat (a batter's two-handed grip, [`crate::sim::second_hand`]):
    /// `{"link": …, "grip": [x, y, z] m in the hand's frame, "from_knob": m}`; its chain from
    /// the root is driven with the end link's. Default none: the end link alone holds the bat.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub second_hand: Option<SecondHandConfig>,
    /// Links whose bodies' peak angular speeds the swing reports, up to the impact, in the order
    /// a kinematic sequence peaks (the batter's: `["pelvis", "upper_trunk", "lead_upper_arm",
    /// "bat"]`). Default none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sequence: Vec<String>,
    /// Joints a generated demonstration turns on schedules of their own (a hitter's pelvis and
    /// trunk, [`crate::sim::turns`]); inverse kinematics places the others. Default none: the
    /// generator places every joint.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub demo_turns: Vec<BodyTurn>,
    /// Height of the tee's top above the ground (m). Default 0.70.
    pub tee_height: f64,
    /// Radius of the tee's post (m). Default 0.02.
    pub tee_radius: f64,
    /// Ball mass (kg). Default 0.145 (regulation 0.142–0.149).
    pub ball_mass: f64,
    /// Ball radius (m). Default 0.0366 (regulation circumference 0.229–0.235 m).
    pub ball_radius: f64,
    /// Physics time step (s). Default 0.001.
    pub dt: f64,
    /// Rapier's solver substeps per physics step. Default 1: the default implicit PD drive is
    /// closer to the converged swing at 1 than the motor-row drive at 4 (`bench accuracy`).
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps within each solver iteration. Default 1.
    pub pgs_iterations: usize,
    /// Physics steps the arm reuses its semi-implicit Coriolis matrix (`dt` times the velocity
    /// derivative of the Coriolis, centrifugal and gyroscopic forces, which Rapier adds to the
    /// mass matrix the free accelerations are solved with) before forming it again (at once
    /// when the step length changed). 1 forms it every step, as Rapier does. Default null: 4
    /// under the `implicit_pd` drive, 1 under `motor_rows` (so the 64-substep reference of
    /// `bench accuracy` stays Rapier's own integration).
    pub coriolis_refresh: Option<usize>,
    /// The joints' actuator model (torque–velocity relation, braking).
    pub actuators: ActuatorConfig,
    /// The bat–ball collision model.
    pub impact: ImpactConfig,
    /// The ball's aerodynamics and the air.
    pub air: Aerodynamics,
}

impl Default for SceneConfig {
    fn default() -> Self {
        Self {
            urdf: PathBuf::from(crate::assets::ARM_URDF),
            end_link: "hand".into(),
            bat: BatChoice::default(),
            joints: Vec::new(),
            grip: None,
            package_paths: PackagePaths::default(),
            joint_limits: BTreeMap::new(),
            counterbalance: BTreeMap::new(),
            srdf: None,
            mount_position: [0.0, 1.05, 1.40],
            auto_mount: None,
            mount_yaw_deg: -90.0,
            up_axis: UpAxis::Z,
            second_hand: None,
            sequence: Vec::new(),
            demo_turns: Vec::new(),
            tee_height: 0.70,
            tee_radius: 0.02,
            ball_mass: 0.145,
            ball_radius: 0.0366,
            dt: 0.001,
            solver_iterations: 1,
            pgs_iterations: 1,
            coriolis_refresh: None,
            actuators: ActuatorConfig::default(),
            impact: ImpactConfig::default(),
            air: Aerodynamics::default(),
        }
    }
}

/// The full-body batter's demonstration turns: the pelvis from 45° closed to 45° open, then the
/// trunk uncoiling from 30° behind the pelvis to 15° ahead of it, each by a minimum-jerk turn
/// whose fastest moment comes before the next segment's and before contact (0.45 s into the
/// 0.8 s demonstration), the order of Welch et al. 1995 (hips, then shoulders, then the bat).
/// The angles are chosen within the joints' ranges, not fitted to a hitter's curves.
fn hitter_turns() -> Vec<BodyTurn> {
    let turn = |joint: &str, from_deg, to_deg, start_s, end_s| BodyTurn {
        joint: joint.into(),
        from_deg,
        to_deg,
        start_s,
        end_s,
    };
    vec![
        turn("pelvis_rotation", -45.0, 45.0, 0.08, 0.48),
        turn("trunk_rotation", -30.0, 15.0, 0.16, 0.52),
    ]
}

impl SceneConfig {
    /// Checks every field, naming the bad one (relative to the scene: `tee_height`).
    pub fn validate(&self) -> Result<()> {
        for (i, v) in self.mount_position.iter().enumerate() {
            check_range(&format!("mount_position[{i}]"), *v, -100.0, 100.0)?;
        }
        check_range("mount_yaw_deg", self.mount_yaw_deg, -360.0, 360.0)?;
        for (i, v) in self.grip.iter().flatten().enumerate() {
            check_range(&format!("grip[{i}]"), *v, -10.0, 10.0)?;
        }
        check_range("tee_height", self.tee_height, 0.05, 3.0)?;
        check_range(
            "tee_radius",
            self.tee_radius,
            0.001,
            self.ball_radius.max(0.001),
        )?;
        check_range("ball_mass", self.ball_mass, 1e-3, 10.0)?;
        check_range("ball_radius", self.ball_radius, 1e-3, 1.0)?;
        check_range("dt", self.dt, 1e-5, 0.01)?;
        check_count("solver_iterations", self.solver_iterations, 1, 100)?;
        check_count("pgs_iterations", self.pgs_iterations, 1, 100)?;
        if let Some(steps) = self.coriolis_refresh {
            check_count("coriolis_refresh", steps, 1, 1000)?;
        }
        if self.end_link.is_empty() {
            return Err(Error::invalid("end_link", "must name a link"));
        }
        for (joint, limit) in &self.joint_limits {
            limit.validate().within(&format!("joint_limits.{joint}"))?;
        }
        for (joint, &share) in &self.counterbalance {
            check_range(&format!("counterbalance.{joint}"), share, 0.0, 1.0)?;
        }
        self.bat.validate().within("bat")?;
        if let Some(hand) = &self.second_hand {
            hand.validate().within("second_hand")?;
        }
        for (i, turn) in self.demo_turns.iter().enumerate() {
            turn.validate().within(&format!("demo_turns[{i}]"))?;
        }
        self.actuators.validate().within("actuators")?;
        self.impact.validate().within("impact")?;
        self.air.validate().within("air")
    }

    /// [`Self::coriolis_refresh`] as it applies: the setting, or its default for the drive.
    pub fn effective_coriolis_refresh(&self) -> usize {
        self.coriolis_refresh.unwrap_or(match self.actuators.drive {
            Drive::ImplicitPd => DEFAULT_CORIOLIS_REFRESH,
            Drive::MotorRows => 1,
        })
    }

    /// This scene with the robot of `urdf` holding (or being) the bat at link `end_link`.
    pub fn with_robot(self, urdf: impl Into<PathBuf>, end_link: &str) -> Self {
        Self {
            urdf: urdf.into(),
            end_link: end_link.into(),
            ..self
        }
    }

    /// This scene with the ROS package `name` found in the folder `dir` (for `package://name/…`
    /// mesh URIs).
    pub fn with_package(mut self, name: &str, dir: impl Into<PathBuf>) -> Self {
        self.package_paths.0.insert(name.into(), dir.into());
        self
    }

    /// This scene with the shipped full-body batter ([`crate::assets::BATTER_URDF`], its SRDF)
    /// in it: the bat in the lead hand across the palm, its knob against the hand's little-finger
    /// side (the normal grip of Escamilla et al. 2009, J. Appl. Biomech. 25:203: the bottom hand
    /// at the knob), the trail hand on the handle one hand's breadth (the hand's 0.08 m) above
    /// it, standing 0.85 m from the tee, his strengths under Hill's law (κ = 0.25, as the
    /// shipped arm's), the kinematic sequence of pelvis, trunk, lead arm and bat reported.
    pub fn with_human_batter(self) -> Self {
        let fist = 0.065;
        let mut actuators = self.actuators;
        actuators.torque_velocity = crate::sim::actuator::TorqueVelocity::Hill {
            curvature: crate::sim::actuator::HILL_CURVATURE,
        };
        Self {
            urdf: PathBuf::from(crate::assets::BATTER_URDF),
            srdf: Some(PathBuf::from(crate::assets::BATTER_SRDF)),
            end_link: "lead_hand".into(),
            joints: Vec::new(),
            auto_mount: Some(false),
            mount_position: [0.0, 0.85, 0.0],
            mount_yaw_deg: -90.0,
            grip: Some([fist, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2]),
            second_hand: Some(SecondHandConfig {
                link: "trail_hand".into(),
                grip: [fist, 0.0, 0.0],
                from_knob: crate::sim::bat::BatPreset::Standard.spec().grip_from_knob() + 0.08,
            }),
            sequence: ["pelvis", "upper_trunk", "lead_upper_arm", "bat"]
                .map(String::from)
                .to_vec(),
            demo_turns: hitter_turns(),
            bat: BatChoice::Named(crate::sim::bat::BatName::Standard),
            actuators,
            ..self
        }
    }

    /// This scene with the shipped batter named `name` (`--batter`): `arm`, the one-arm batter
    /// (the scene as it is), or `human`, the full-body batter ([`Self::with_human_batter`]); any
    /// other name is an error that names `batter`.
    pub fn with_batter(self, name: &str) -> Result<Self> {
        match name {
            "arm" => Ok(self),
            "human" => Ok(self.with_human_batter()),
            other => Err(Error::invalid(
                "batter",
                format!("unknown batter '{other}' (arm or human)"),
            )),
        }
    }

    /// Where the robot comes from and how it is compiled.
    pub fn robot_source(&self) -> RobotSource<'_> {
        RobotSource {
            urdf: &self.urdf,
            package_paths: &self.package_paths,
            joint_limits: &self.joint_limits,
            counterbalance: &self.counterbalance,
            end_link: &self.end_link,
            joints: &self.joints,
            bat: &self.bat,
            grip: self.grip,
            srdf: self.srdf.as_deref(),
            root: self.mount().rotation,
            second_hand: self.second_hand.as_ref(),
        }
    }

    /// Loads the robot named by [`Self::urdf`] with its bat ([`crate::sim::loader`]), checking
    /// that the arm holds the bat still at rest.
    pub fn load_robot(&self) -> Result<LoadedRobot> {
        loader::load(&self.robot_source())
    }

    /// Pose of the robot's root link in the world.
    pub fn mount(&self) -> Isometry3<f64> {
        let [x, y, z] = self.mount_position;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.mount_yaw_deg.to_radians())
                * self.up_axis.upright(),
        )
    }

    /// Where the ball's centre rests on the tee (m).
    pub fn ball_rest(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.tee_height + self.ball_radius)
    }

    /// The ball in its air.
    pub fn projectile(&self) -> Projectile {
        Projectile::new(self.ball_mass, self.ball_radius, self.air)
    }

    /// The field: home plate at the tee, centre field along +X.
    pub fn field(&self) -> Field {
        Field::new(Vector2::zeros(), Vector2::x())
    }

    /// The obstacles a swing must not strike: the ground (the half-space z ≤ 0) and the tee's
    /// post.
    pub fn obstacles(&self) -> Vec<Obstacle> {
        let half = self.tee_height / 2.0;
        vec![
            Obstacle {
                name: "ground",
                kind: StrikeKind::GroundStrike,
                // The half-space z ≤ 0: exact, where parry3d's (f32) GJK test of a capsule against
                // a 200 m ground box reported contact at up to 2.4 cm clearance.
                pose: Isometry3::identity(),
                shape: SharedShape::halfspace(rapier3d::math::Vector::Z),
            },
            Obstacle {
                name: "tee",
                kind: StrikeKind::TeeStrike,
                // parry's cylinders lie along Y: a quarter turn about X stands it up.
                pose: Isometry3::from_parts(
                    Translation3::new(0.0, 0.0, half),
                    UnitQuaternion::from_axis_angle(
                        &Vector3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    ),
                ),
                // The ball sits on the post's top: keep the post clear of it by a millimetre.
                shape: SharedShape::cylinder((half - 1e-3) as f32, self.tee_radius as f32),
            },
        ]
    }
}

/// Checks that a count `value` is within `[min, max]`, naming `field` otherwise.
fn check_count(field: &str, value: usize, min: usize, max: usize) -> Result<()> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be in [{min}, {max}], got {value}"),
        ))
    }
}

/// The scene in a Rapier world, ready to step.
pub struct Scene {
    /// The physics world (the arm).
    pub world: PhysicsWorld,
    /// The arm.
    pub robot: Robot,
    /// The robot's model.
    pub model: Arc<RobotModel>,
    /// The bat, placed in the end body's frame (mass properties and axis).
    pub bat: BatModel,
    /// Where the ball's centre rests on the tee (m).
    pub ball_rest: Vector3<f64>,
    /// Tests for strikes of the body, the ground and the tee.
    pub strikes: StrikeDetector,
    /// The pose of the robot's root in the world.
    pub mount: Isometry3<f64>,
    /// The second hand and the ball joint that holds it on the bat, if one does.
    pub second_hand: Option<HeldBySecondHand>,
    /// The links of [`SceneConfig::sequence`] and their bodies (indices into the robot's).
    pub sequence: Vec<(String, usize)>,
}

impl Scene {
    /// What the arm, mounted at `mount` and posed at driven angles `q` (rad), strikes: its own
    /// body, the ground or the tee (a kinematic check of a planned pose; the swing's own checks
    /// run on the simulated poses).
    pub fn strike_at(&self, mount: &Isometry3<f64>, q: &[f64]) -> Option<Strike> {
        let poses = self.model.link_poses(q);
        let bodies: Vec<Isometry3<f64>> = BodyGroups::of(&self.model)
            .body_links
            .iter()
            .map(|links| mount * poses[links[0]])
            .collect();
        self.strikes.check(&self.model, &self.robot.shapes, &bodies)
    }

    /// Builds the scene with the arm at rest in joint configuration `q0` (rad).
    pub fn build(config: &SceneConfig, robot: &LoadedRobot, q0: &[f64]) -> Result<Scene> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY as f32);
        world.integration_parameters.dt = config.dt as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        world.integration_parameters.num_internal_pgs_iterations = config.pgs_iterations;
        // No collider is in Rapier's world (strikes and the impact are nac-sim's own exact-time
        // queries), so its continuous collision detection has nothing to sweep: off, it does not
        // walk the bodies for fast movers every step.
        world.integration_parameters.max_ccd_substeps = 0;
        let robot_in_world = Robot::insert(
            &mut world,
            &robot.model,
            &config.mount(),
            q0,
            robot.end_link,
        )?;
        robot_in_world.set_coriolis_refresh(&mut world, config.effective_coriolis_refresh());
        robot_in_world
            .set_speculative_limits(&mut world, config.actuators.drive == Drive::ImplicitPd);
        let strikes = StrikeDetector::new(
            &robot.model,
            &robot_in_world.shapes,
            config.obstacles(),
            &robot.unchecked_pairs,
        );
        let in_body = robot_in_world.link_in_body[robot.end_link].1;
        let second_hand = robot
            .second_hand
            .as_ref()
            .map(|hand| {
                Ok::<_, Error>(HeldBySecondHand {
                    hand: hand.clone(),
                    joint: hand.attach(&mut world, &robot_in_world, robot.end_link)?,
                })
            })
            .transpose()?;
        let sequence = config
            .sequence
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let link = robot.model.link_index(name).ok_or_else(|| {
                    Error::invalid(
                        format!("sequence[{i}]"),
                        format!("the robot has no link '{name}'"),
                    )
                })?;
                Ok((name.clone(), robot_in_world.link_in_body[link].0))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Scene {
            world,
            robot: robot_in_world,
            model: robot.model.clone(),
            bat: robot.bat.placed(&in_body),
            ball_rest: config.ball_rest(),
            strikes,
            mount: config.mount(),
            second_hand,
            sequence,
        })
    }
}
