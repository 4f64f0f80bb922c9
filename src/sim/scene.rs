//! The T-ball scene: ground, tee, a regulation baseball resting on the tee, and the arm mounted at
//! shoulder height beside it. World frame: Z up, gravity (0, 0, −9.81) m/s², the tee at the origin,
//! the field along +X.
//!
//! The tee is a flexible rubber post: it holds the ball (ball–tee contact is simulated) but bends
//! out of the bat's way, so it has no contact with the robot. The ground touches everything.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::sim::flight::{AirDrag, Field, GRAVITY, Projectile};
use crate::sim::robot::{Robot, RobotMaterial};
use crate::sim::urdf::RobotModel;

/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_2;
/// Collision group of the tee.
pub const TEE_GROUP: Group = Group::GROUP_3;
/// Collision group of the ball.
pub const BALL_GROUP: Group = Group::GROUP_4;

/// Everything physical about the scene. Lengths in m, masses in kg, times in s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneConfig {
    /// The robot's URDF file. Default `urdf/arm7_bat.urdf` (relative paths are looked up in the
    /// working directory, then in the nac-sim source tree).
    pub urdf: PathBuf,
    /// The link that holds the bat (gets CCD; its contacts with the ball count as hits). Default `bat`.
    pub end_link: String,
    /// World position of the robot's root link (the shoulder), m. Default [0, 1.05, 1.40].
    pub mount_position: [f64; 3],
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
    /// Ball–bat coefficient of restitution. Default 0.5.
    pub bat_restitution: f64,
    /// Ball–ground coefficient of restitution. Default 0.4 (infield dirt and grass).
    pub ground_restitution: f64,
    /// Ball–tee restitution (rubber). Default 0.3.
    pub tee_restitution: f64,
    /// Friction coefficient of the ground. Default 0.6.
    pub ground_friction: f64,
    /// Friction coefficient of the ball (ball–bat, ball–tee; combined by averaging). Default 0.5.
    pub ball_friction: f64,
    /// Physics time step (s). Default 0.001.
    pub dt: f64,
    /// Solver iterations per step. Default 4.
    pub solver_iterations: usize,
    /// Air drag on the ball.
    pub drag: AirDrag,
}

impl Default for SceneConfig {
    fn default() -> Self {
        Self {
            urdf: PathBuf::from("urdf/arm7_bat.urdf"),
            end_link: "bat".into(),
            mount_position: [0.0, 1.05, 1.40],
            mount_yaw_deg: -90.0,
            tee_height: 0.70,
            tee_radius: 0.02,
            ball_mass: 0.145,
            ball_radius: 0.0366,
            bat_restitution: 0.5,
            ground_restitution: 0.4,
            tee_restitution: 0.3,
            ground_friction: 0.6,
            ball_friction: 0.5,
            dt: 0.001,
            solver_iterations: 4,
            drag: AirDrag::default(),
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
        check_range("scene.tee_height", self.tee_height, 0.05, 3.0)?;
        check_range(
            "scene.tee_radius",
            self.tee_radius,
            0.001,
            self.ball_radius.max(0.001),
        )?;
        check_range("scene.ball_mass", self.ball_mass, 1e-3, 10.0)?;
        check_range("scene.ball_radius", self.ball_radius, 1e-3, 1.0)?;
        check_range("scene.bat_restitution", self.bat_restitution, 0.0, 1.0)?;
        check_range(
            "scene.ground_restitution",
            self.ground_restitution,
            0.0,
            1.0,
        )?;
        check_range("scene.tee_restitution", self.tee_restitution, 0.0, 1.0)?;
        check_range("scene.ground_friction", self.ground_friction, 0.0, 2.0)?;
        check_range("scene.ball_friction", self.ball_friction, 0.0, 2.0)?;
        check_range("scene.dt", self.dt, 1e-5, 0.01)?;
        if !(1..=100).contains(&self.solver_iterations) {
            return Err(Error::invalid(
                "scene.solver_iterations",
                format!("must be in [1, 100], got {}", self.solver_iterations),
            ));
        }
        if self.end_link.is_empty() {
            return Err(Error::invalid("scene.end_link", "must name a link"));
        }
        self.drag.validate("scene.drag")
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

    /// The ball's free-flight constants.
    pub fn projectile(&self) -> Projectile {
        Projectile {
            mass: self.ball_mass,
            radius: self.ball_radius,
            drag_k: self.drag.k(self.ball_radius),
        }
    }

    /// The field: home plate at the tee, centre field along +X.
    pub fn field(&self) -> Field {
        Field::new(Vector2::zeros(), Vector2::x())
    }

    /// Loads the robot named by [`Self::urdf`] and finds [`Self::end_link`] in it.
    pub fn load_robot(&self) -> Result<LoadedRobot> {
        let path = self.resolved_urdf();
        let model = RobotModel::load(&path)?;
        let end_link = model
            .link_index(&self.end_link)
            .ok_or_else(|| Error::Urdf {
                path: path.clone(),
                message: format!(
                    "has no link '{}' (the configured bat/end link, scene.end_link)",
                    self.end_link
                ),
            })?;
        if model.dof() == 0 {
            return Err(Error::Urdf {
                path,
                message: "has no revolute or continuous joint to actuate".into(),
            });
        }
        Ok(LoadedRobot {
            model: Arc::new(model),
            end_link,
        })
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

/// A robot model with its end (bat) link located.
#[derive(Clone, Debug)]
pub struct LoadedRobot {
    /// The validated model.
    pub model: Arc<RobotModel>,
    /// Index of the end (bat) link in the model.
    pub end_link: usize,
}

/// The scene in a Rapier world, ready to step.
pub struct Scene {
    /// The physics world.
    pub world: PhysicsWorld,
    /// The arm.
    pub robot: Robot,
    /// The ball's body.
    pub ball: RigidBodyHandle,
    /// The ball's collider.
    pub ball_collider: ColliderHandle,
    /// The ground's collider.
    pub ground_collider: ColliderHandle,
    /// Centre of the sphere outside which the ball can touch nothing but the ground (the mount).
    pub reach_center: Vector3<f64>,
    /// Radius of that sphere (m): the robot's reach plus the ball radius, plus 5 cm.
    pub reach_radius: f64,
}

impl Scene {
    /// Builds the scene with the arm at rest in joint configuration `q0` (rad).
    pub fn build(config: &SceneConfig, robot: &LoadedRobot, q0: &[f64]) -> Result<Scene> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY as f32);
        world.integration_parameters.dt = config.dt as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;

        let ground_body = world.insert_body(RigidBodyBuilder::fixed());
        let ground_collider = world.insert_collider(
            ColliderBuilder::cuboid(50.0, 50.0, 0.5)
                .translation(Vector::new(0.0, 0.0, -0.5))
                .friction(config.ground_friction as f32)
                .restitution(config.ground_restitution as f32)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    GROUND_GROUP,
                    Group::ALL,
                    InteractionTestMode::And,
                )),
            Some(ground_body),
        );
        let tee_body = world.insert_body(RigidBodyBuilder::fixed());
        let half = config.tee_height / 2.0;
        world.insert_collider(
            ColliderBuilder::cylinder(half as f32, config.tee_radius as f32)
                .position(Pose::from_parts(
                    Vector::new(0.0, 0.0, half as f32),
                    Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2),
                ))
                .friction(config.ball_friction as f32)
                .restitution(config.tee_restitution as f32)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    TEE_GROUP,
                    BALL_GROUP,
                    InteractionTestMode::And,
                )),
            Some(tee_body),
        );

        let rest = config.ball_rest();
        let ball = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(rest.x as f32, rest.y as f32, rest.z as f32))
                .ccd_enabled(true)
                .allow_fast_rotation(true)
                .can_sleep(false),
        );
        let ball_collider = world.insert_collider(
            ColliderBuilder::ball(config.ball_radius as f32)
                .mass(config.ball_mass as f32)
                .friction(config.ball_friction as f32)
                .restitution(1.0)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .collision_groups(InteractionGroups::new(
                    BALL_GROUP,
                    Group::ALL,
                    InteractionTestMode::And,
                )),
            Some(ball),
        );

        let mount = config.mount();
        let robot_in_world = Robot::insert(
            &mut world,
            &robot.model,
            &mount,
            q0,
            robot.end_link,
            RobotMaterial {
                end_restitution: config.bat_restitution as f32,
                friction: config.ball_friction as f32,
            },
        )?;
        let reach_center = mount.translation.vector;
        let reach_radius = robot_reach(&robot.model) + config.ball_radius + 0.05;
        Ok(Scene {
            world,
            robot: robot_in_world,
            ball,
            ball_collider,
            ground_collider,
            reach_center,
            reach_radius,
        })
    }

    /// Ball centre (m) and velocity (m/s).
    pub fn ball_state(&self) -> (Vector3<f64>, Vector3<f64>) {
        let body = &self.world.bodies[self.ball];
        let p = body.translation();
        let v = body.linvel();
        (
            Vector3::new(p.x as f64, p.y as f64, p.z as f64),
            Vector3::new(v.x as f64, v.y as f64, v.z as f64),
        )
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
