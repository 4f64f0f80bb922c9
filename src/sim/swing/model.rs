//! The compiled swing: everything about a swing that does not change while it runs, built once
//! per run and shared (read-only, behind an `Arc`) by every episode and thread, after MuJoCo's
//! `mjModel` and Pinocchio's `Model`. What changes lives in [`SwingSim`](super::SwingSim), the
//! data, which starts from this model and is reset to it in place.

use nalgebra::Vector3;
use rapier3d::prelude::PhysicsWorld;

use crate::error::Result;
use crate::sim::actuator::{Actuator, ActuatorConfig};
use crate::sim::flight::{Field, Projectile};
use crate::sim::impact::ImpactConfig;
use crate::sim::loader::LoadedRobot;
use crate::sim::scene::{Scene, SceneConfig};

use super::ControlConfig;

/// One swing's fixed part: the scene at the start pose (its Rapier world never stepped: the
/// template each episode's world is copied from), the ball and the field, the actuators and the
/// integration settings.
pub struct SwingModel {
    /// The scene at the episode's start: robot, bat, tee, strike pairs and mount. Its world is
    /// the template of every episode's and is never stepped.
    pub(super) scene: Scene,
    /// The ball in its air.
    pub(super) projectile: Projectile,
    /// The bat–ball collision model.
    pub(super) impact: ImpactConfig,
    /// The field the landing is measured on.
    pub(super) field: Field,
    /// Physics time step (s).
    pub(super) dt: f64,
    /// Physics steps per control period.
    pub(super) steps_per_period: usize,
    /// Rapier's solver substeps per physics step, as configured.
    pub(super) substeps: usize,
    /// The actuators' torque–speed model.
    pub(super) actuation: ActuatorConfig,
    /// Each driven joint's actuator (limits and PD gains).
    pub(super) actuators: Vec<Actuator>,
    /// Per shape of [`crate::sim::robot::Robot::end_shapes`]: its bounding sphere's centre (end
    /// body's frame, m) and radius (m).
    pub(super) bat_spheres: Vec<(Vector3<f64>, f64)>,
    /// The farthest bat point from the bat's centre of mass (m).
    pub(super) bat_reach: f64,
    /// What it was compiled from ([`Self::compile`]): the scene's and controller's
    /// configurations and the start angles (rad); `None` for a model of a given scene.
    source: Option<(SceneConfig, ControlConfig, Vec<f64>)>,
}

impl std::fmt::Debug for SwingModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwingModel")
            .field("dt", &self.dt)
            .field("steps_per_period", &self.steps_per_period)
            .field("joints", &self.actuators.len())
            .finish_non_exhaustive()
    }
}

impl SwingModel {
    /// Compiles the swing of `robot` in the scene of `config`, the arm at rest at `start` (rad,
    /// one angle per driven joint), under the controller `control`.
    pub fn compile(
        config: &SceneConfig,
        control: &ControlConfig,
        robot: &LoadedRobot,
        start: &[f64],
    ) -> Result<Self> {
        let scene = Scene::build(config, robot, start)?;
        let mut model = Self::new(scene, config, control);
        model.source = Some((config.clone(), control.clone(), start.to_vec()));
        Ok(model)
    }

    /// Whether this model is the one [`Self::compile`] gives for these inputs: a swing set up
    /// otherwise compiles its own.
    pub fn compiled_from(
        &self,
        config: &SceneConfig,
        control: &ControlConfig,
        robot: &LoadedRobot,
        start: &[f64],
    ) -> bool {
        std::sync::Arc::ptr_eq(&self.scene.model, &robot.model)
            && self
                .source
                .as_ref()
                .is_some_and(|(c, k, q)| c == config && k == control && q.as_slice() == start)
    }

    /// Compiles the swing of `scene` (built from `config`, not stepped) under the controller
    /// `control`.
    pub fn new(scene: Scene, config: &SceneConfig, control: &ControlConfig) -> Self {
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
        let bat_spheres: Vec<(Vector3<f64>, f64)> = robot
            .end_shapes
            .iter()
            .map(|&i| {
                let s = &robot.shapes[i];
                let sphere = s.shape.compute_local_bounding_sphere();
                let c = sphere.center;
                let centre = s.in_body * nalgebra::Point3::new(c.x as f64, c.y as f64, c.z as f64);
                (centre.coords, sphere.radius as f64)
            })
            .collect();
        let bat_reach = bat_spheres
            .iter()
            .map(|(centre, radius)| (centre - scene.bat.com).norm() + radius)
            .fold(0.0, f64::max);
        Self {
            projectile: config.projectile(),
            impact: config.impact,
            field: config.field(),
            dt: config.dt,
            steps_per_period: control.physics_steps_per_period(config.dt),
            substeps: config.solver_iterations,
            actuation: config.actuators.for_model(&scene.model),
            actuators,
            bat_spheres,
            bat_reach,
            scene,
            source: None,
        }
    }

    /// The scene at the start pose (its world as every episode starts).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Physics time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.dt * self.steps_per_period as f64
    }

    /// A new episode's Rapier world: a copy of the template.
    pub(super) fn fresh_world(&self) -> PhysicsWorld {
        self.scene.world.clone_unstepped()
    }
}
