//! A [`RobotModel`] inserted into a Rapier world as one fixed-base multibody (reduced coordinates).
//!
//! Each link moved by a revolute, continuous or prismatic joint becomes a dynamic rigid body; links attached by
//! fixed joints are merged into their parent's body (their mass properties added, their shapes
//! attached). The joint frames follow URDF: `local_frame1 = origin · R`, `local_frame2 = R`, where
//! `R` turns Rapier's X axis onto the URDF axis, so the joint's angular X coordinate is the URDF
//! angle. Limits become joint limits, `effort` the motor's force cap, `<dynamics damping>` the
//! multibody's implicit viscous damping (N·m·s/rad) and `friction` its dry joint friction (N·m).
//!
//! The collision shapes do not enter Rapier's contact solver: they are kept as [`RobotShape`]s
//! for exact geometric queries (the bat's time of impact with the ball, strikes of the body, the
//! ground and the tee, [`crate::sim::strikes`]).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::shape::SharedShape;
use rapier3d::prelude::*;

use crate::error::{Error, Result};
use crate::sim::actuator::MotorCommand;
use crate::sim::convert::{from_pose, to_pose, to_vec};
use crate::sim::urdf::{Geometry, JointKind, RobotModel, Shape};

/// One collision shape of the robot, placed in its body.
#[derive(Clone)]
pub struct RobotShape {
    /// The URDF link it belongs to.
    pub link: usize,
    /// Index into [`Robot::bodies`] of the body that carries it.
    pub body: usize,
    /// Its pose in that body's frame.
    pub in_body: Isometry3<f64>,
    /// The shape (parry3d, centred on its pose).
    pub shape: SharedShape,
}

/// How the links of a model are grouped into rigid bodies: a link fixed to its parent lives in
/// the parent's body.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyGroups {
    /// For each link: its body index and its pose in that body's frame.
    pub link_in_body: Vec<(usize, Isometry3<f64>)>,
    /// For each body: its links, the reference link (whose frame is the body frame) first.
    pub body_links: Vec<Vec<usize>>,
}

impl BodyGroups {
    /// The grouping of `model`'s links; body 0 holds the root.
    pub fn of(model: &RobotModel) -> Self {
        let mut link_in_body = vec![(0usize, Isometry3::identity()); model.links.len()];
        let mut body_links: Vec<Vec<usize>> = vec![vec![0]];
        for joint in &model.joints {
            let (parent_body, parent_pose) = link_in_body[joint.parent];
            if joint.kind == JointKind::Fixed {
                link_in_body[joint.child] = (parent_body, parent_pose * joint.origin);
                body_links[parent_body].push(joint.child);
            } else {
                link_in_body[joint.child] = (body_links.len(), Isometry3::identity());
                body_links.push(vec![joint.child]);
            }
        }
        Self {
            link_in_body,
            body_links,
        }
    }
}

/// The robot as it lives in a [`PhysicsWorld`].
#[derive(Clone)]
pub struct Robot {
    /// The fixed base body (the root link and links fixed to it).
    pub base: RigidBodyHandle,
    /// One body per link group; index 0 is the base.
    pub bodies: Vec<RigidBodyHandle>,
    /// For each URDF link: its body index and its pose in that body's frame.
    pub link_in_body: Vec<(usize, Isometry3<f64>)>,
    /// For each actuated joint: the multibody link id of the body it moves.
    pub joint_links: Vec<usize>,
    /// Effort limit of each actuated joint (N·m).
    pub effort: Vec<f64>,
    /// Speed limit of each actuated joint (rad/s).
    pub velocity: Vec<f64>,
    /// Position limits of each actuated joint (rad; infinite for continuous joints).
    pub limits: Vec<(f64, f64)>,
    /// The multibody.
    pub multibody: MultibodyIndex,
    /// Every collision shape of the robot.
    pub shapes: Vec<RobotShape>,
    /// Indices into `shapes` of the end (bat) link's shapes.
    pub end_shapes: Vec<usize>,
    /// Index into `bodies` of the body that holds the bat (end) link.
    pub end_body: usize,
}

impl Robot {
    /// Inserts `model` into `world` with its root link at `mount` (world frame), joint angles `q0`
    /// (rad, one per actuated joint) at rest. `end_link` is the link (e.g. the bat) whose shapes
    /// are reported as [`Robot::end_shapes`].
    pub fn insert(
        world: &mut PhysicsWorld,
        model: &RobotModel,
        mount: &Isometry3<f64>,
        q0: &[f64],
        end_link: usize,
    ) -> Result<Robot> {
        let dof = model.dof();
        if q0.len() != dof {
            return Err(Error::invalid(
                "start pose",
                format!("has {} angles but the robot has {dof} joints", q0.len()),
            ));
        }
        let BodyGroups {
            link_in_body,
            body_links,
        } = BodyGroups::of(model);
        let world_poses: Vec<Isometry3<f64>> =
            model.link_poses(q0).iter().map(|p| mount * p).collect();
        let end_body = link_in_body[end_link].0;

        let mut bodies = Vec::with_capacity(body_links.len());
        for (b, links) in body_links.iter().enumerate() {
            let reference = links[0];
            let mut mprops = MassProperties::default();
            for &l in links {
                if let Some(inertial) = &model.links[l].inertial {
                    let frame = link_in_body[l].1 * inertial.origin;
                    let m = &inertial.inertia;
                    let inertia = rapier3d::math::Matrix::from_cols_array(&[
                        m[(0, 0)] as f32,
                        m[(1, 0)] as f32,
                        m[(2, 0)] as f32,
                        m[(0, 1)] as f32,
                        m[(1, 1)] as f32,
                        m[(2, 1)] as f32,
                        m[(0, 2)] as f32,
                        m[(1, 2)] as f32,
                        m[(2, 2)] as f32,
                    ]);
                    let local = MassProperties::with_inertia_matrix(
                        Vector::ZERO,
                        inertial.mass as f32,
                        inertia,
                    );
                    mprops += local.transform_by(&to_pose(&frame));
                }
            }
            let pose = to_pose(&world_poses[reference]);
            let builder = if b == 0 {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
                    .additional_mass_properties(mprops)
                    .can_sleep(false)
            };
            let handle = world.insert_body(builder.pose(pose));
            bodies.push(handle);
        }

        let mut shapes = Vec::new();
        let mut end_shapes = Vec::new();
        for (l, link) in model.links.iter().enumerate() {
            let (b, in_body) = link_in_body[l];
            for shape in &link.collisions {
                if l == end_link {
                    end_shapes.push(shapes.len());
                }
                let (pose, shape) = shape_for(shape, &in_body);
                shapes.push(RobotShape {
                    link: l,
                    body: b,
                    in_body: pose,
                    shape,
                });
            }
        }

        let mut effort = Vec::with_capacity(dof);
        let mut velocity = Vec::with_capacity(dof);
        let mut limits = Vec::with_capacity(dof);
        for joint in model.joints.iter().filter(|j| j.is_actuated()) {
            let (parent_body, parent_in_body) = link_in_body[joint.parent];
            let child_body = link_in_body[joint.child].0;
            let align = axis_frame(&joint.axis);
            let mut builder = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(to_pose(&(parent_in_body * joint.origin * align)))
                .local_frame2(to_pose(&align))
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .motor_max_force(JointAxis::AngX, joint.effort as f32)
                .contacts_enabled(false);
            if joint.kind == JointKind::Revolute {
                builder = builder.limits(JointAxis::AngX, [joint.lower as f32, joint.upper as f32]);
            }
            let inserted = world.insert_multibody_joint(
                bodies[parent_body],
                bodies[child_body],
                builder.build(),
            );
            inserted.ok_or_else(|| not_inserted(&joint.name))?;
            effort.push(joint.effort);
            velocity.push(joint.velocity);
            limits.push((joint.lower, joint.upper));
        }

        // Prismatic joints (a gripper's fingers): sliders within their limits, held at zero by a
        // stiff motor capped at their effort (N). 1 mm of deflection asks for the full effort.
        for joint in model
            .joints
            .iter()
            .filter(|j| j.kind == JointKind::Prismatic)
        {
            let (parent_body, parent_in_body) = link_in_body[joint.parent];
            let child_body = link_in_body[joint.child].0;
            let align = axis_frame(&joint.axis);
            let stiffness = (joint.effort / 1e-3) as f32;
            let builder = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
                .local_frame1(to_pose(&(parent_in_body * joint.origin * align)))
                .local_frame2(to_pose(&align))
                .limits(JointAxis::LinX, [joint.lower as f32, joint.upper as f32])
                .motor_model(JointAxis::LinX, MotorModel::ForceBased)
                .motor_position(JointAxis::LinX, 0.0, stiffness, (stiffness * 0.05).sqrt())
                .motor_max_force(JointAxis::LinX, joint.effort as f32)
                .contacts_enabled(false);
            let inserted = world.insert_multibody_joint(
                bodies[parent_body],
                bodies[child_body],
                builder.build(),
            );
            inserted.ok_or_else(|| not_inserted(&joint.name))?;
        }

        let link_id = |h: RigidBodyHandle| world.multibody_joints.rigid_body_link(h).copied();
        let Some(root_link) = link_id(bodies[0]) else {
            return Err(Error::invalid("robot", "the robot has no moving joint"));
        };
        let mut joint_links = Vec::with_capacity(dof);
        for joint in model.joints.iter().filter(|j| j.is_actuated()) {
            let body = bodies[link_in_body[joint.child].0];
            let id = link_id(body)
                .ok_or_else(|| Error::invalid("robot", format!("joint '{}' lost", joint.name)))?;
            joint_links.push(id.id);
        }
        let multibody = root_link.multibody;

        // Start pose, damping and friction. The root must be fixed before generalized coordinates
        // are addressed (see TECH_NOTES: a fresh multibody still counts six root DoFs).
        let PhysicsWorld {
            bodies: rb_set,
            multibody_joints,
            ..
        } = world;
        let mb = multibody_joints
            .get_multibody_mut(multibody)
            .ok_or_else(|| Error::invalid("robot", "multibody missing after insertion"))?;
        mb.set_self_contacts_enabled(false);
        mb.forward_kinematics(rb_set, true);
        let ndofs = mb.ndofs();
        let mut disp = vec![0.0f32; ndofs];
        let actuated: Vec<_> = model.joints.iter().filter(|j| j.is_actuated()).collect();
        for (k, &link) in joint_links.iter().enumerate() {
            let Some(l) = mb.link(link) else { continue };
            let a = l.assembly_id();
            disp[a] = q0[k] as f32;
            mb.damping_mut()[a] = actuated[k].damping as f32;
            mb.frictions_mut()[a] = actuated[k].friction as f32;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(rb_set, true);
        mb.update_rigid_bodies(rb_set, true);

        Ok(Robot {
            base: bodies[0],
            bodies,
            link_in_body,
            joint_links,
            effort,
            velocity,
            limits,
            multibody,
            shapes,
            end_shapes,
            end_body,
        })
    }

    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.joint_links.len()
    }

    /// Joint angles (rad) and velocities (rad/s) into `q` and `qd`.
    pub fn joint_state(&self, world: &PhysicsWorld, q: &mut [f64], qd: &mut [f64]) {
        let Some(mb) = world.multibody_joints.get_multibody(self.multibody) else {
            return;
        };
        for (k, &id) in self.joint_links.iter().enumerate() {
            if let Some(link) = mb.link(id) {
                q[k] = link.joint().coords()[3] as f64;
                qd[k] = mb.joint_velocity(link)[0] as f64;
            }
        }
    }

    /// Sets each joint's motor to its command for the next physics step.
    pub fn set_motors(&self, world: &mut PhysicsWorld, commands: &[MotorCommand]) {
        let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        for (&id, c) in self.joint_links.iter().zip(commands) {
            if let Some(link) = mb.link_mut(id) {
                link.joint
                    .data
                    .set_motor(
                        JointAxis::AngX,
                        c.target_pos as f32,
                        c.target_vel as f32,
                        c.stiffness as f32,
                        c.damping as f32,
                    )
                    .set_motor_max_force(JointAxis::AngX, c.max_torque as f32);
            }
        }
    }

    /// Clamps every joint's velocity to its URDF speed limit (an inelastic velocity stop, applied
    /// after a physics step); the next step starts from the clamped velocities.
    pub fn clamp_joint_speeds(&self, world: &mut PhysicsWorld) {
        let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        let ids: Vec<usize> = self
            .joint_links
            .iter()
            .filter_map(|&id| mb.link(id).map(|l| l.assembly_id()))
            .collect();
        let mut v = mb.generalized_velocity_mut();
        for (&a, &limit) in ids.iter().zip(&self.velocity) {
            let limit = limit as f32;
            if v[a].abs() > limit {
                v[a] = limit.copysign(v[a]);
            }
        }
    }

    /// World poses of all bodies into `out` (one per [`Robot::bodies`]).
    pub fn body_poses(&self, world: &PhysicsWorld, out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        out.extend(
            self.bodies
                .iter()
                .map(|&h| from_pose(world.bodies[h].position())),
        );
    }

    /// World pose of URDF link `link`.
    pub fn link_pose(&self, world: &PhysicsWorld, link: usize) -> Isometry3<f64> {
        let (b, in_body) = self.link_in_body[link];
        from_pose(world.bodies[self.bodies[b]].position()) * in_body
    }

    /// Linear velocity (m/s) of the world point `point` attached to URDF link `link`.
    pub fn point_velocity(
        &self,
        world: &PhysicsWorld,
        link: usize,
        point: Vector3<f64>,
    ) -> Vector3<f64> {
        let body = &world.bodies[self.bodies[self.link_in_body[link].0]];
        let v = body.velocity_at_point(to_vec(&point));
        Vector3::new(v.x as f64, v.y as f64, v.z as f64)
    }
}

/// The rotation that turns Rapier's joint X axis onto the URDF joint `axis` (a half turn about Z
/// for −X).
fn axis_frame(axis: &nalgebra::Unit<Vector3<f64>>) -> Isometry3<f64> {
    let align = UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    });
    Isometry3::from_parts(Default::default(), align)
}

/// The pose in the body (whose frame is `in_body` relative to the link frame) and parry3d shape
/// of a URDF collision `shape`. URDF cylinders lie along Z, parry's along Y: they are turned by a
/// quarter turn about X.
pub fn shape_for(shape: &Shape, in_body: &Isometry3<f64>) -> (Isometry3<f64>, SharedShape) {
    let pose = in_body * shape.origin;
    match &shape.geometry {
        Geometry::Cuboid { half_extents } => (
            pose,
            SharedShape::cuboid(
                half_extents.x as f32,
                half_extents.y as f32,
                half_extents.z as f32,
            ),
        ),
        Geometry::Sphere { radius } => (pose, SharedShape::ball(*radius as f32)),
        Geometry::Capsule { radius, length } => (
            pose,
            SharedShape::capsule_z((*length / 2.0) as f32, *radius as f32),
        ),
        Geometry::Cylinder { radius, length } => {
            let z_to_y = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
            (
                pose * z_to_y,
                SharedShape::cylinder((*length / 2.0) as f32, *radius as f32),
            )
        }
        // The hull was checked when the URDF was loaded; a ball of the mesh's reach stands in
        // should parry still refuse it.
        Geometry::Mesh { mesh } => (
            pose,
            SharedShape::convex_hull(&mesh.hull_points())
                .unwrap_or_else(|| SharedShape::ball(mesh.bounding_radius() as f32)),
        ),
    }
}

/// A collider for `shape` in a body whose frame is `in_body` relative to the link frame.
/// URDF cylinders lie along Z, Rapier's along Y: they are turned by a quarter turn about X.
pub fn collider_for(shape: &Shape, in_body: &Isometry3<f64>) -> ColliderBuilder {
    let pose = in_body * shape.origin;
    match &shape.geometry {
        Geometry::Cuboid { half_extents } => ColliderBuilder::cuboid(
            half_extents.x as f32,
            half_extents.y as f32,
            half_extents.z as f32,
        )
        .position(to_pose(&pose)),
        Geometry::Sphere { radius } => {
            ColliderBuilder::ball(*radius as f32).position(to_pose(&pose))
        }
        Geometry::Capsule { radius, length } => {
            ColliderBuilder::capsule_z((*length / 2.0) as f32, *radius as f32)
                .position(to_pose(&pose))
        }
        Geometry::Cylinder { radius, length } => {
            let z_to_y = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
            ColliderBuilder::cylinder((*length / 2.0) as f32, *radius as f32)
                .position(to_pose(&(pose * z_to_y)))
        }
        Geometry::Mesh { mesh } => ColliderBuilder::convex_hull(&mesh.hull_points())
            .unwrap_or_else(|| ColliderBuilder::ball(mesh.bounding_radius() as f32))
            .position(to_pose(&pose)),
    }
}

/// The error of a joint Rapier would not insert (it would close a loop).
fn not_inserted(joint: &str) -> Error {
    Error::invalid("robot", format!("joint '{joint}' could not be inserted"))
}
