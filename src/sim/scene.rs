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

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use parry3d::shape::SharedShape;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::sim::actuator::ActuatorConfig;
use crate::sim::convert::to_pose;
use crate::sim::flight::{Aerodynamics, Field, GRAVITY, Projectile};
use crate::sim::ik::{LinkPoints, ik_seed};
use crate::sim::impact::ImpactConfig;
use crate::sim::mesh::PackagePaths;
use crate::sim::robot::{BodyGroups, Robot};
use crate::sim::srdf::{UncheckedPair, srdf_pairs, touching_at_rest};
use crate::sim::strikes::{LinkAdjacency, Obstacle, StrikeDetector, StrikeKind};
use crate::sim::urdf::RobotModel;

/// The driven joints of the shipped arm (`urdf/arm7_bat.urdf`), root to bat: the arm whose
/// measured mount and demonstration are the defaults.
pub const SHIPPED_ARM_JOINTS: [&str; 7] = [
    "shoulder_yaw",
    "shoulder_pitch",
    "shoulder_roll",
    "elbow",
    "wrist_roll",
    "wrist_pitch",
    "wrist_yaw",
];

/// Everything physical about the scene. Lengths in m, masses in kg, times in s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneConfig {
    /// The robot's URDF file. Default `urdf/arm7_bat.urdf` (relative paths are looked up in the
    /// working directory, then in the nac-sim source tree).
    pub urdf: PathBuf,
    /// The link that is the bat (its shapes meet the ball). Default `bat`.
    pub end_link: String,
    /// The joints the swing drives, by name; the URDF's other movable joints are held at zero.
    /// Default (empty): the revolute and continuous joints on the chain from the root to the end
    /// link.
    pub joints: Vec<String>,
    /// Where the standard bat is gripped when the end link has no collision shapes of its own (a
    /// foreign arm without a bat): its pose in the end link's frame, [x, y, z] (m) then
    /// [roll, pitch, yaw] (rad), the bat's axis along the grip's +X. Default the shipped arm's
    /// grip, [0.07, 0, 0, 0, 0, 0].
    pub grip: [f64; 6],
    /// Folders of ROS packages for `package://NAME/…` mesh URIs: NAME → folder (searched before
    /// `ROS_PACKAGE_PATH`). Default none.
    pub package_paths: PackagePaths,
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
    /// Solver iterations per step. Default 4.
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps within each solver iteration. Default 1.
    pub pgs_iterations: usize,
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
            urdf: PathBuf::from("urdf/arm7_bat.urdf"),
            end_link: "bat".into(),
            joints: Vec::new(),
            grip: [0.07, 0.0, 0.0, 0.0, 0.0, 0.0],
            package_paths: PackagePaths::default(),
            srdf: None,
            mount_position: [0.0, 1.05, 1.40],
            auto_mount: None,
            mount_yaw_deg: -90.0,
            tee_height: 0.70,
            tee_radius: 0.02,
            ball_mass: 0.145,
            ball_radius: 0.0366,
            dt: 0.001,
            solver_iterations: 4,
            pgs_iterations: 1,
            actuators: ActuatorConfig::default(),
            impact: ImpactConfig::default(),
            air: Aerodynamics::default(),
        }
    }
}

impl SceneConfig {
    /// Checks every field, naming the bad one as `scene.<field>`.
    pub fn validate(&self) -> Result<()> {
        for (i, v) in self.mount_position.iter().enumerate() {
            check_range(&format!("scene.mount_position[{i}]"), *v, -100.0, 100.0)?;
        }
        check_range("scene.mount_yaw_deg", self.mount_yaw_deg, -360.0, 360.0)?;
        for (i, v) in self.grip.iter().enumerate() {
            check_range(&format!("scene.grip[{i}]"), *v, -10.0, 10.0)?;
        }
        check_range("scene.tee_height", self.tee_height, 0.05, 3.0)?;
        check_range(
            "scene.tee_radius",
            self.tee_radius,
            0.001,
            self.ball_radius.max(0.001),
        )?;
        check_range("scene.ball_mass", self.ball_mass, 1e-3, 10.0)?;
        check_range("scene.ball_radius", self.ball_radius, 1e-3, 1.0)?;
        check_range("scene.dt", self.dt, 1e-5, 0.01)?;
        if !(1..=100).contains(&self.solver_iterations) {
            return Err(Error::invalid(
                "scene.solver_iterations",
                format!("must be in [1, 100], got {}", self.solver_iterations),
            ));
        }
        if !(1..=100).contains(&self.pgs_iterations) {
            return Err(Error::invalid(
                "scene.pgs_iterations",
                format!("must be in [1, 100], got {}", self.pgs_iterations),
            ));
        }
        if self.end_link.is_empty() {
            return Err(Error::invalid("scene.end_link", "must name a link"));
        }
        self.actuators.validate("scene.actuators")?;
        self.impact.validate("scene.impact")?;
        self.air.validate("scene.air")
    }

    /// The URDF path to open: as given if it exists (or is absolute), else under the source tree.
    pub fn resolved_urdf(&self) -> PathBuf {
        resolve_asset(&self.urdf)
    }

    /// Pose of the robot's root link in the world.
    pub fn mount(&self) -> Isometry3<f64> {
        let [x, y, z] = self.mount_position;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.mount_yaw_deg.to_radians()),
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

    /// Loads the robot named by [`Self::urdf`] and finds [`Self::end_link`] in it.
    pub fn load_robot(&self) -> Result<LoadedRobot> {
        let path = self.resolved_urdf();
        let mut model = RobotModel::load_with(&path, &self.package_paths)?;
        let mut end_link = model
            .link_index(&self.end_link)
            .ok_or_else(|| Error::Urdf {
                path: path.clone(),
                message: format!(
                    "has no link '{}' (the configured bat/end link, scene.end_link)",
                    self.end_link
                ),
            })?;
        model
            .drive_only(&self.joints, end_link)
            .map_err(|message| Error::Urdf {
                path: path.clone(),
                message,
            })?;
        if model.dof() == 0 {
            return Err(Error::Urdf {
                path,
                message: format!(
                    "has no revolute or continuous joint between its root and '{}' to actuate",
                    self.end_link
                ),
            });
        }
        if model.links[end_link].collisions.is_empty() {
            end_link = self.attach_standard_bat(&mut model, end_link)?;
        }
        let bat = BatModel::of(&model, end_link).map_err(|message| Error::Urdf {
            path: path.clone(),
            message,
        })?;
        let mut unchecked_pairs = match &self.srdf {
            Some(srdf) => srdf_pairs(&resolve_asset(srdf), &model)?,
            None => Vec::new(),
        };
        for pair in touching_at_rest(&model) {
            if !unchecked_pairs
                .iter()
                .any(|p| (p.a, p.b) == (pair.a, pair.b))
            {
                unchecked_pairs.push(pair);
            }
        }
        Ok(LoadedRobot {
            model: Arc::new(model),
            end_link,
            bat,
            unchecked_pairs,
        })
    }
}

/// The largest fraction of the arm's reach at which [`SceneConfig::auto_mount`] places the ball,
/// the step by which it comes closer until the bat can be placed on the ball, and the elevation
/// of the root above the ball (rad): the shipped arm's own mount is at 0.88 of its reach and 32°
/// up. The reach is an upper bound (joint offsets laid end to end), so a real arm's ball is often
/// nearer.
const AUTO_MOUNT_REACH: f64 = 0.8;
const AUTO_MOUNT_REACH_STEP: f64 = 0.05;
const AUTO_MOUNT_NEAREST: f64 = 0.2;
const AUTO_MOUNT_ELEVATION: f64 = std::f64::consts::PI / 6.0;

/// The point of the bat that a demonstration and the automatic mount put on the ball: its
/// distance from the tip (m), the impact model's default sweet spot.
pub const SWEET_SPOT_FROM_TIP: f64 = 0.15;
/// Largest distance of the bat's sweet spot or tip from its place at contact for the pose to
/// count as reached (m).
pub const MAX_CONTACT_ERROR: f64 = 0.02;
/// Inverse-kinematics iterations for the contact pose, and restarts from other poses where they
/// stall farther than [`MAX_CONTACT_ERROR`] from it (a pose within it is kept, not polished).
pub const CONTACT_ITERATIONS: usize = 600;
/// See [`CONTACT_ITERATIONS`].
pub const CONTACT_RESTARTS: usize = 20;

impl SceneConfig {
    /// Whether [`Self::auto_mount`] applies to `robot`: as set, or by default when the robot's
    /// driven joints are not the shipped arm's (whose measured mount `mount_position` is, and
    /// whose demonstration the arm could not use anyway).
    pub fn mounts_automatically(&self, robot: &LoadedRobot) -> bool {
        self.auto_mount
            .unwrap_or_else(|| robot.model.actuated_joint_names() != SHIPPED_ARM_JOINTS)
    }

    /// With [`Self::auto_mount`], the configuration with `mount_position` placed for `robot`
    /// (unchanged otherwise).
    pub fn with_mount_for(&self, robot: &LoadedRobot) -> Self {
        let mut config = self.clone();
        if !self.mounts_automatically(robot) {
            return config;
        }
        let reach = robot.reach();
        let ball = self.ball_rest();
        let place = |fraction: f64| {
            let d = fraction * reach;
            [
                ball.x,
                ball.y + d * AUTO_MOUNT_ELEVATION.cos(),
                ball.z + d * AUTO_MOUNT_ELEVATION.sin(),
            ]
        };
        // From the farthest stance inwards, the first where the bat's sweet spot can be put on
        // the ball with the bat pointing away from the root (the demonstration's contact pose);
        // the farthest if none can.
        let steps =
            ((AUTO_MOUNT_REACH - AUTO_MOUNT_NEAREST) / AUTO_MOUNT_REACH_STEP).round() as usize;
        config.mount_position = (0..=steps)
            .map(|k| place(AUTO_MOUNT_REACH - k as f64 * AUTO_MOUNT_REACH_STEP))
            .find(|&position| {
                let mut trial = self.clone();
                trial.mount_position = position;
                let mount = trial.mount();
                let root = mount.translation.vector;
                let outwards = Vector3::new(ball.x - root.x, ball.y - root.y, 0.0).normalize();
                let targets = [ball, ball + outwards * SWEET_SPOT_FROM_TIP];
                let mut q = ik_seed(&robot.model);
                let error = robot
                    .bat_points(&mount, SWEET_SPOT_FROM_TIP)
                    .solve_with_restarts(
                        &mut q,
                        &targets,
                        CONTACT_ITERATIONS,
                        CONTACT_RESTARTS,
                        MAX_CONTACT_ERROR,
                    );
                error <= MAX_CONTACT_ERROR
            })
            .unwrap_or_else(|| place(AUTO_MOUNT_REACH));
        config
    }
}

impl LoadedRobot {
    /// The link pairs not checked for self-collision that would otherwise be (not
    /// [`LinkAdjacency::adjacent`]), as `a–b (why)`, comma-separated; `None` if there are none.
    pub fn unchecked_report(&self) -> Option<String> {
        let model = &self.model;
        let adjacency = LinkAdjacency::of(model);
        let listed: Vec<String> = self
            .unchecked_pairs
            .iter()
            .filter(|p| !adjacency.adjacent(model, p.a, p.b))
            .map(|p| {
                let why = match p.reason {
                    crate::sim::srdf::Unchecked::Srdf => "SRDF",
                    crate::sim::srdf::Unchecked::TouchingAtRest => "touching at rest",
                };
                format!(
                    "{}–{} ({why})",
                    model.links[p.a].name, model.links[p.b].name
                )
            })
            .collect();
        (!listed.is_empty()).then(|| listed.join(", "))
    }

    /// An upper bound of the distance from the root to the bat's sweet spot (m): the joint
    /// offsets along the chain to the end link plus the sweet spot's offset in it.
    pub fn reach(&self) -> f64 {
        let model = &self.model;
        let mut reach = 0.0;
        let mut link = self.end_link;
        while let Some(j) = model.parent_joint(link) {
            reach += model.joints[j].origin.translation.vector.norm();
            link = model.joints[j].parent;
        }
        let axis = (self.bat.tip - self.bat.knob).normalize();
        reach + (self.bat.tip - axis * SWEET_SPOT_FROM_TIP).norm()
    }

    /// The bat's point `from_tip` m from its tip (the sweet spot) and its tip, on the end link of
    /// the robot mounted at `mount`, for inverse kinematics.
    pub fn bat_points(&self, mount: &Isometry3<f64>, from_tip: f64) -> LinkPoints<'_> {
        let axis = (self.bat.tip - self.bat.knob).normalize();
        LinkPoints {
            model: &self.model,
            mount: *mount,
            link: self.end_link,
            points: vec![self.bat.tip - axis * from_tip, self.bat.tip],
        }
    }
}

/// The shipped arm, whose bat is the standard bat.
const STANDARD_BAT_URDF: &str = "urdf/arm7_bat.urdf";

impl SceneConfig {
    /// Attaches the standard bat (the shipped arm's `bat` link: 0.9 kg, 0.84 m) to link `holder`
    /// of `model` at [`Self::grip`]; returns the bat's link index.
    fn attach_standard_bat(&self, model: &mut RobotModel, holder: usize) -> Result<usize> {
        let source = resolve_asset(Path::new(STANDARD_BAT_URDF));
        let standard = RobotModel::load(&source)?;
        let bat = standard
            .link_index("bat")
            .map(|i| standard.links[i].clone())
            .ok_or_else(|| Error::Urdf {
                path: source.clone(),
                message: "has no link 'bat' (the standard bat)".into(),
            })?;
        let [x, y, z, roll, pitch, yaw] = self.grip;
        let grip = Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        Ok(model.attach_fixed(holder, bat, grip, "standard_bat_grip"))
    }
}

/// Resolves a relative asset path: the working directory first, then the nac-sim source tree.
pub fn resolve_asset(path: &Path) -> PathBuf {
    if path.is_absolute() || path.exists() {
        return path.to_path_buf();
    }
    let in_tree = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    if in_tree.exists() {
        in_tree
    } else {
        path.to_path_buf()
    }
}

/// The bat as the impact sees it: the end link's own mass properties (the hands play no part in
/// the ~1 ms collision) and its long axis, in the end link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct BatModel {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m, link frame).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass (kg·m², link axes).
    pub inertia: Matrix3<f64>,
    /// The knob end of the long axis (m, link frame).
    pub knob: Vector3<f64>,
    /// The tip end of the long axis (m, link frame).
    pub tip: Vector3<f64>,
}

impl BatModel {
    /// The bat of `model`'s link `end_link`: its inertial, and the longest extent of its collision
    /// shapes as its axis. The message names what is missing.
    pub fn of(model: &RobotModel, end_link: usize) -> std::result::Result<Self, String> {
        let link = &model.links[end_link];
        let inertial = link.inertial.as_ref().ok_or_else(|| {
            format!(
                "the bat link '{}' has no <inertial> (its mass sets the impact)",
                link.name
            )
        })?;
        if link.collisions.is_empty() {
            return Err(format!(
                "the bat link '{}' has no <collision> shape to meet the ball",
                link.name
            ));
        }
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for shape in &link.collisions {
            let (pose, shape) = crate::sim::robot::shape_for(shape, &Isometry3::identity());
            let aabb = shape.compute_aabb(&to_pose(&pose));
            let (mins, maxs) = (aabb.mins, aabb.maxs);
            lo = lo.inf(&Vector3::new(mins.x as f64, mins.y as f64, mins.z as f64));
            hi = hi.sup(&Vector3::new(maxs.x as f64, maxs.y as f64, maxs.z as f64));
        }
        let extent = hi - lo;
        let axis = extent.imax();
        let centre = (lo + hi) / 2.0;
        let (mut knob, mut tip) = (centre, centre);
        knob[axis] = lo[axis];
        tip[axis] = hi[axis];
        // The knob is the end nearer the grip (the link origin).
        if knob.norm() > tip.norm() {
            std::mem::swap(&mut knob, &mut tip);
        }
        let r = inertial.origin.rotation.to_rotation_matrix();
        Ok(Self {
            mass: inertial.mass,
            com: inertial.origin.translation.vector,
            inertia: r * inertial.inertia * r.transpose(),
            knob,
            tip,
        })
    }

    /// The bat's length along its axis (m).
    pub fn length(&self) -> f64 {
        (self.tip - self.knob).norm()
    }
}

/// A robot model with its end (bat) link located.
#[derive(Clone, Debug)]
pub struct LoadedRobot {
    /// The validated model.
    pub model: Arc<RobotModel>,
    /// Index of the end (bat) link in the model.
    pub end_link: usize,
    /// The bat's mass properties and axis.
    pub bat: BatModel,
    /// Link pairs not checked for self-collision: the SRDF's and those touching at rest.
    pub unchecked_pairs: Vec<UncheckedPair>,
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
}

impl Scene {
    /// Builds the scene with the arm at rest in joint configuration `q0` (rad).
    pub fn build(config: &SceneConfig, robot: &LoadedRobot, q0: &[f64]) -> Result<Scene> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY as f32);
        world.integration_parameters.dt = config.dt as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        world.integration_parameters.num_internal_pgs_iterations = config.pgs_iterations;
        let mount = config.mount();
        let robot_in_world = Robot::insert(&mut world, &robot.model, &mount, q0, robot.end_link)?;
        let half = config.tee_height / 2.0;
        let obstacles = vec![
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
                shape: SharedShape::cylinder((half - 1e-3) as f32, config.tee_radius as f32),
            },
        ];
        let strikes = StrikeDetector::new(
            &robot.model,
            &robot_in_world.shapes,
            obstacles,
            &robot.unchecked_pairs,
        );
        // The bat's model in its body's frame.
        let in_body = BodyGroups::of(&robot.model).link_in_body[robot.end_link].1;
        let r = in_body.rotation.to_rotation_matrix();
        let place = |p: &Vector3<f64>| (in_body * Point3::from(*p)).coords;
        let bat = BatModel {
            mass: robot.bat.mass,
            com: place(&robot.bat.com),
            inertia: r * robot.bat.inertia * r.transpose(),
            knob: place(&robot.bat.knob),
            tip: place(&robot.bat.tip),
        };
        Ok(Scene {
            world,
            robot: robot_in_world,
            model: robot.model.clone(),
            bat,
            ball_rest: config.ball_rest(),
            strikes,
        })
    }
}

/// An upper bound (m) on how far any collision shape of `model` reaches from its root link's
/// origin, whatever the joint angles: the sum of joint offsets along each chain plus the shape's
/// extent.
pub fn robot_reach(model: &RobotModel) -> f64 {
    let mut chain = vec![0.0f64; model.links.len()];
    for joint in &model.joints {
        chain[joint.child] = chain[joint.parent] + joint.origin.translation.vector.norm();
    }
    model
        .links
        .iter()
        .enumerate()
        .flat_map(|(l, link)| {
            let base = chain[l];
            link.collisions.iter().map(move |s| {
                base + s.origin.translation.vector.norm() + s.geometry.bounding_radius()
            })
        })
        .fold(0.0, f64::max)
}
