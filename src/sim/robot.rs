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

use nalgebra::{Isometry3, SymmetricEigen, UnitQuaternion, Vector3};
use parry3d::shape::SharedShape;
use rapier3d::prelude::*;

use crate::error::{Error, Result};
use crate::sim::actuator::{ImplicitDrive, MotorCommand};
use crate::sim::convert::{from_pose, to_pose, to_vec};
use crate::sim::ids::{DrivenId, LinkId};
use crate::sim::model::{self, BodyGroups, RobotModel};
use crate::sim::urdf::{Geometry, Joint, JointKind, Shape};

/// One collision shape of the robot, placed in its body.
#[derive(Clone)]
pub struct RobotShape {
    /// The URDF link it belongs to.
    pub link: LinkId,
    /// Index into [`Robot::bodies`] of the body that carries it.
    pub body: usize,
    /// Its pose in that body's frame.
    pub in_body: Isometry3<f64>,
    /// The shape (parry3d, centred on its pose).
    pub shape: SharedShape,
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
    /// URDF viscous damping of each actuated joint (N·m·s/rad).
    pub damping: Vec<f64>,
    /// The multibody.
    pub multibody: MultibodyIndex,
    /// The joints that follow a driven joint (`<mimic>`), by their multibody link ids.
    pub followers: Vec<FollowerLink>,
    /// Every collision shape of the robot.
    pub shapes: Vec<RobotShape>,
    /// Indices into `shapes` of the end (bat) link's shapes.
    pub end_shapes: Vec<usize>,
    /// Index into `bodies` of the body that holds the bat (end) link.
    pub end_body: usize,
    /// The bat (end) link.
    pub end_link: LinkId,
}

/// A follower ([`model::Follower`]) as it lives in the multibody.
#[derive(Clone, Copy, Debug)]
pub struct FollowerLink {
    /// Multibody link id of the body it moves.
    pub link: usize,
    /// Its leader among the driven joints.
    pub leader: DrivenId,
    /// Follower per unit of leader (rad/rad).
    pub multiplier: f64,
    /// Its angle with the leader at 0 (rad).
    pub offset: f64,
    /// Its URDF viscous damping (N·m·s/rad).
    pub damping: f64,
}

/// Natural frequency (rad/s) of the motor that holds a follower on its leader: 2π·400 Hz, an
/// acceleration-based motor critically damped (its gains scale with the follower's effective
/// inertia, so it is as stiff for a fingertip as for a forearm); at a 1 kHz step it keeps a
/// follower within 2 mrad of its place through a fast swing (tested below).
const FOLLOWER_OMEGA: f64 = 2.0 * std::f64::consts::PI * 400.0;

/// Distance from a position limit (rad) within which a joint driven by
/// [`Robot::set_implicit_drives`] keeps its limit row, before the step's own travel is added.
pub const LIMIT_ROW_MARGIN: f64 = 0.05;

impl Robot {
    /// Inserts `model` into `world` with its root link at `mount` (world frame), joint angles `q0`
    /// (rad, one per actuated joint) at rest. `end_link` is the link (e.g. the bat) whose shapes
    /// are reported as [`Robot::end_shapes`].
    pub fn insert(
        world: &mut PhysicsWorld,
        model: &RobotModel,
        mount: &Isometry3<f64>,
        q0: &[f64],
        end_link: LinkId,
    ) -> Result<Robot> {
        if q0.len() != model.dof() {
            return Err(Error::Internal(format!(
                "a start pose of {} angles for a robot of {} joints",
                q0.len(),
                model.dof()
            )));
        }
        let groups = BodyGroups::of(model);
        let bodies = insert_bodies(world, model, &groups, mount, q0);
        let (shapes, end_shapes) = collision_shapes(model, &groups, end_link);
        // The hinges first, then the sliders, then the followers (their order sets the
        // multibody's coordinates).
        let hinges = model.joints().iter().filter(|j| j.is_actuated());
        let of_kind = |kind| model.joints().iter().filter(move |j| j.kind == kind);
        for joint in hinges
            .chain(of_kind(JointKind::Prismatic))
            .chain(of_kind(JointKind::Follower))
        {
            let (parent_body, parent_in_body) = groups.link_in_body[joint.parent];
            let child_body = groups.link_in_body[joint.child].0;
            let frame = parent_in_body * joint.origin;
            world
                .insert_multibody_joint(
                    bodies[parent_body],
                    bodies[child_body],
                    joint_for(joint, &frame).build(),
                )
                .ok_or_else(|| {
                    Error::Internal(format!("joint '{}' could not be inserted", joint.name))
                })?;
        }
        let (multibody, joint_links) = locate_joints(world, model, &bodies, &groups)?;
        let followers = model
            .followers()
            .iter()
            .map(|f| {
                let body = bodies[groups.link_in_body[model.joints()[f.joint].child].0];
                let link = world
                    .multibody_joints
                    .rigid_body_link(body)
                    .map(|id| id.id)
                    .ok_or_else(|| Error::Internal("a follower lost".into()))?;
                Ok(FollowerLink {
                    link,
                    leader: f.leader,
                    multiplier: f.multiplier,
                    offset: f.offset,
                    damping: model.joints()[f.joint].damping,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let actuated: Vec<&Joint> = model.joints().iter().filter(|j| j.is_actuated()).collect();
        set_start_state(world, multibody, &joint_links, &actuated, &followers, q0)?;
        Ok(Robot {
            base: bodies[0],
            end_body: groups.link_in_body[end_link].0,
            end_link,
            bodies,
            link_in_body: groups.link_in_body,
            joint_links,
            effort: actuated.iter().map(|j| j.effort).collect(),
            velocity: actuated.iter().map(|j| j.velocity).collect(),
            limits: actuated.iter().map(|j| (j.lower, j.upper)).collect(),
            damping: actuated.iter().map(|j| j.damping).collect(),
            multibody,
            followers,
            shapes,
            end_shapes,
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

    /// The robot's multibody and the world's rigid bodies, borrowed together.
    fn multibody_and_bodies<'w>(
        &self,
        world: &'w mut PhysicsWorld,
    ) -> Option<(&'w mut Multibody, &'w mut RigidBodySet)> {
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = world;
        let mb = multibody_joints.get_multibody_mut(self.multibody)?;
        Some((mb, bodies))
    }

    /// Sets each joint's motor to its command for the next physics step (a motor constraint row
    /// per joint, its limit row whenever it has limits), undoing what
    /// [`Self::set_implicit_drives`] set: no joint spring, the URDF damping, no joint torque.
    pub fn set_motors(&self, world: &mut PhysicsWorld, commands: &[MotorCommand]) {
        let Some((mb, bodies)) = self.multibody_and_bodies(world) else {
            return;
        };
        clear_torques(mb, bodies);
        for (k, (&id, c)) in self.joint_links.iter().zip(commands).enumerate() {
            let Some(a) = mb.link(id).map(|l| l.assembly_id()) else {
                continue;
            };
            mb.damping_mut()[a] = self.damping[k] as f32;
            if let Some(link) = mb.link_mut(id) {
                link.joint.set_spring(3, 0.0, 0.0);
                let (lower, upper) = self.limits[k];
                if lower.is_finite() && upper.is_finite() {
                    link.joint.data.limit_axes.insert(JointAxesMask::ANG_X);
                }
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
        self.drive_followers(mb);
    }

    /// Sets each follower's motor to its leader's angle and speed now, times its multiplier,
    /// plus its offset.
    fn drive_followers(&self, mb: &mut Multibody) {
        for f in &self.followers {
            let Some(leader) = mb.link(self.joint_links[f.leader.index()]) else {
                continue;
            };
            let q = leader.joint().coords()[3] as f64;
            let qd = mb.joint_velocity(leader)[0] as f64;
            if let Some(link) = mb.link_mut(f.link) {
                link.joint.data.set_motor(
                    JointAxis::AngX,
                    (f.multiplier * q + f.offset) as f32,
                    (f.multiplier * qd) as f32,
                    (FOLLOWER_OMEGA * FOLLOWER_OMEGA) as f32,
                    (2.0 * FOLLOWER_OMEGA) as f32,
                );
            }
        }
    }

    /// Drives each joint for the next physics step of `dt` seconds by its [`ImplicitDrive`], with
    /// no motor constraint row: a PD law becomes a joint spring and extra damping in the
    /// multibody's mass matrix (implicit in the step, as MuJoCo's `implicitfast` integrates a PD
    /// actuator), a saturated joint gets its cap as a torque applied between its body and its
    /// parent's. A joint's limit row exists only while the joint, at angle `q[k]` (rad) and speed
    /// `qd[k]` (rad/s), is within [`LIMIT_ROW_MARGIN`] + 4·|q̇|·dt of a limit: Rapier builds and
    /// solves a limit row every substep whenever the limit is set, active or not.
    pub fn set_implicit_drives(
        &self,
        world: &mut PhysicsWorld,
        drives: &[ImplicitDrive],
        q: &[f64],
        qd: &[f64],
        dt: f64,
    ) {
        let Some((mb, bodies)) = self.multibody_and_bodies(world) else {
            return;
        };
        clear_torques(mb, bodies);
        for k in 0..self.joint_links.len() {
            let Some(link) = mb.link(self.joint_links[k]) else {
                continue;
            };
            let a = link.assembly_id();
            let (lower, upper) = self.limits[k];
            let margin = LIMIT_ROW_MARGIN + 4.0 * qd[k].abs() * dt;
            let near_limit = q[k] - lower < margin || upper - q[k] < margin;
            let (stiffness, rest, damping, torque) = match drives[k] {
                ImplicitDrive::Spring {
                    stiffness,
                    rest,
                    damping,
                    torque,
                } => (stiffness, rest, damping, torque),
                ImplicitDrive::Torque(torque) => (0.0, 0.0, 0.0, torque),
            };
            mb.damping_mut()[a] = (self.damping[k] + damping) as f32;
            let Some(link) = mb.link_mut(self.joint_links[k]) else {
                continue;
            };
            let data = &mut link.joint.data;
            data.motor_axes.remove(JointAxesMask::ANG_X);
            if near_limit {
                data.limit_axes.insert(JointAxesMask::ANG_X);
            } else {
                data.limit_axes.remove(JointAxesMask::ANG_X);
            }
            link.joint.set_spring(3, stiffness as f32, rest as f32);
            add_joint_torque(mb, bodies, self.joint_links[k], torque);
        }
        self.drive_followers(mb);
    }

    /// Adds `torques` (N·m, one per actuated joint, along its axis) to what the next physics step
    /// applies: each acts on its joint's body and, reversed, on the parent's (a counterbalance
    /// spring's, [`RobotModel::spring_torques`]). Call it after [`Self::set_motors`] or
    /// [`Self::set_implicit_drives`], which clear the torques of the step before.
    pub fn add_joint_torques(&self, world: &mut PhysicsWorld, torques: &[f64]) {
        let Some((mb, bodies)) = self.multibody_and_bodies(world) else {
            return;
        };
        for (&id, &torque) in self.joint_links.iter().zip(torques) {
            add_joint_torque(mb, bodies, id, torque);
        }
    }

    /// Sets how many physics steps the arm's multibody reuses its semi-implicit Coriolis matrix
    /// ([`crate::sim::scene::SceneConfig::coriolis_refresh`]; 1: every step, as Rapier does).
    pub fn set_coriolis_refresh(&self, world: &mut PhysicsWorld, steps: usize) {
        if let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) {
            mb.set_coriolis_refresh(u32::try_from(steps).unwrap_or(u32::MAX));
        }
    }

    /// Sets whether the arm's limit rows act before a limit is crossed, letting a joint travel
    /// exactly its gap to the stop within the step and holding it there
    /// (`Multibody::set_speculative_limits`, nac-sim's Rapier patch 11): on for
    /// [`Drive::ImplicitPd`](crate::sim::actuator::Drive::ImplicitPd), whose steps resting on a
    /// stop then need no more substeps than a free step; off (Rapier's rows, on only past the
    /// limit) for the motor-row drive and its converged reference.
    pub fn set_speculative_limits(&self, world: &mut PhysicsWorld, on: bool) {
        if let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) {
            mb.set_speculative_limits(on);
        }
    }

    /// Clamps every joint's velocity to its URDF speed limit (an inelastic velocity stop, applied
    /// after a physics step); the next step starts from the clamped velocities.
    pub fn clamp_joint_speeds(&self, world: &mut PhysicsWorld) {
        let Some(mb) = world.multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        for (&id, &limit) in self.joint_links.iter().zip(&self.velocity) {
            let Some(a) = mb.link(id).map(|l| l.assembly_id()) else {
                continue;
            };
            let mut v = mb.generalized_velocity_mut();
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
    pub fn link_pose(&self, world: &PhysicsWorld, link: LinkId) -> Isometry3<f64> {
        let (b, in_body) = self.link_in_body[link];
        from_pose(world.bodies[self.bodies[b]].position()) * in_body
    }

    /// Linear velocity (m/s) of the world point `point` attached to URDF link `link`.
    pub fn point_velocity(
        &self,
        world: &PhysicsWorld,
        link: LinkId,
        point: Vector3<f64>,
    ) -> Vector3<f64> {
        let body = &world.bodies[self.bodies[self.link_in_body[link].0]];
        let v = body.velocity_at_point(to_vec(&point));
        Vector3::new(v.x as f64, v.y as f64, v.z as f64)
    }
}

/// One rigid body per link group at its pose for joint angles `q0`: the base fixed, the others
/// dynamic with the summed mass properties of their links; body 0 is the base.
fn insert_bodies(
    world: &mut PhysicsWorld,
    model: &RobotModel,
    groups: &BodyGroups,
    mount: &Isometry3<f64>,
    q0: &[f64],
) -> Vec<RigidBodyHandle> {
    let world_poses: Vec<Isometry3<f64>> = model.link_poses(q0).iter().map(|p| mount * p).collect();
    groups
        .body_links
        .iter()
        .enumerate()
        .map(|(b, links)| {
            let pose = to_pose(&world_poses[links[0]]);
            let builder = if b == 0 {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
                    .additional_mass_properties(body_mass(model, groups, links))
                    .can_sleep(false)
            };
            world.insert_body(builder.pose(pose))
        })
        .collect()
}

/// Adds `torque` (N·m) about the joint of multibody link `id`: on its body and, reversed, on its
/// parent's, together a generalized force on that joint's coordinate only. Nothing for 0.
fn add_joint_torque(mb: &Multibody, bodies: &mut RigidBodySet, id: usize, torque: f64) {
    let Some(link) = mb.link(id) else { return };
    if torque == 0.0 {
        return;
    }
    let axis = link.local_to_world().rotation * (link.joint.data.local_frame2.rotation * Vector::X);
    if let Some(rb) = bodies.get_mut(link.rigid_body_handle()) {
        rb.add_torque(axis * torque as f32, false);
    }
    let parent = link.parent_id().and_then(|p| mb.link(p));
    if let Some(rb) = parent.and_then(|p| bodies.get_mut(p.rigid_body_handle())) {
        rb.add_torque(-axis * torque as f32, false);
    }
}

/// Clears the joint torques [`Robot::set_implicit_drives`] left on the bodies of `mb`; only
/// bodies that carry one are touched (a mutable borrow marks a body modified).
fn clear_torques(mb: &Multibody, bodies: &mut RigidBodySet) {
    for link in mb.links() {
        let handle = link.rigid_body_handle();
        if bodies
            .get(handle)
            .is_some_and(|rb| rb.user_torque() != Vector::ZERO)
            && let Some(rb) = bodies.get_mut(handle)
        {
            rb.reset_torques(false);
        }
    }
}

/// The mass properties of the links `links` (of one body), in the body's frame: summed in f64
/// (parallel-axis theorem about the body's centre of mass) and handed to Rapier by their
/// principal axes, found in f64 too. Not `MassProperties::with_inertia_matrix` nor its `+`:
/// their f32 eigen-solver (glamx 0.3.1) returns wrong axes for tensors of a few 1e-6 kg·m², a
/// small gripper jaw's, which then tumbles the wrist (found against Pinocchio, see
/// `tests/it/passive_dynamics.rs`).
fn body_mass(model: &RobotModel, groups: &BodyGroups, links: &[LinkId]) -> MassProperties {
    let (mass, com, tensor) = model::body_mass(model.links(), groups, links);
    if mass <= 0.0 {
        return MassProperties::default();
    }
    let eigen = SymmetricEigen::new(0.5 * (tensor + tensor.transpose()));
    let mut axes = eigen.eigenvectors;
    let mut moments = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let frame = UnitQuaternion::from_matrix(&axes);
    let principal = to_vec(&moments.map(|m| m.max(0.0)));
    MassProperties::with_principal_inertia_frame(
        to_vec(&com),
        mass as f32,
        principal,
        to_pose(&Isometry3::from_parts(Vector3::zeros().into(), frame)).rotation,
    )
}

/// Every collision shape placed in its body, and the indices of those of link `end_link`.
fn collision_shapes(
    model: &RobotModel,
    groups: &BodyGroups,
    end_link: LinkId,
) -> (Vec<RobotShape>, Vec<usize>) {
    let mut shapes = Vec::new();
    let mut end_shapes = Vec::new();
    for (l, link) in LinkId::all(model.links().len()).zip(model.links()) {
        let (b, in_body) = groups.link_in_body[l];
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
    (shapes, end_shapes)
}

/// The multibody joint of a moving URDF joint whose frame in its parent body is `frame`: a hinge
/// (within its limits if revolute) with a force-based motor capped at its effort, or a slider
/// within its limits held at zero by a stiff motor capped at its effort (N; 1 mm of deflection
/// asks for the full effort: a gripper's finger).
fn joint_for(joint: &Joint, frame: &Isometry3<f64>) -> GenericJointBuilder {
    let align = axis_frame(&joint.axis);
    let (lower, upper) = (joint.lower as f32, joint.upper as f32);
    let builder = |axes| {
        GenericJointBuilder::new(axes)
            .local_frame1(to_pose(&(frame * align)))
            .local_frame2(to_pose(&align))
            .contacts_enabled(false)
    };
    if joint.kind == JointKind::Follower {
        return builder(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .motor_model(JointAxis::AngX, MotorModel::AccelerationBased);
    }
    if joint.kind == JointKind::Prismatic {
        let stiffness = (joint.effort / 1e-3) as f32;
        let slider = builder(JointAxesMask::LOCKED_PRISMATIC_AXES);
        let slider = if lower.is_finite() && upper.is_finite() {
            slider.limits(JointAxis::LinX, [lower, upper])
        } else {
            slider
        };
        return slider
            .motor_model(JointAxis::LinX, MotorModel::ForceBased)
            .motor_position(JointAxis::LinX, 0.0, stiffness, (stiffness * 0.05).sqrt())
            .motor_max_force(JointAxis::LinX, joint.effort as f32);
    }
    let hinge = builder(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .motor_model(JointAxis::AngX, MotorModel::ForceBased)
        .motor_max_force(JointAxis::AngX, joint.effort as f32);
    if joint.kind == JointKind::Revolute {
        hinge.limits(JointAxis::AngX, [lower, upper])
    } else {
        hinge
    }
}

/// The multibody of the robot and, per actuated joint, the multibody link id of the body it moves.
fn locate_joints(
    world: &PhysicsWorld,
    model: &RobotModel,
    bodies: &[RigidBodyHandle],
    groups: &BodyGroups,
) -> Result<(MultibodyIndex, Vec<usize>)> {
    let link_id = |h: RigidBodyHandle| world.multibody_joints.rigid_body_link(h).copied();
    let root = link_id(bodies[0])
        .ok_or_else(|| Error::Internal("the robot has no moving joint".into()))?;
    let joint_links = model
        .joints()
        .iter()
        .filter(|j| j.is_actuated())
        .map(|joint| {
            link_id(bodies[groups.link_in_body[joint.child].0])
                .map(|id| id.id)
                .ok_or_else(|| Error::Internal(format!("joint '{}' lost", joint.name)))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((root.multibody, joint_links))
}

/// The start pose `q0` (rad) and each actuated joint's URDF damping and friction. Forward
/// kinematics runs first: before it, a fresh multibody still counts six free root coordinates
/// (its root is fixed only then), so displacements indexed by assembly id would land on the wrong
/// coordinates (Rapier 0.36 panics on them).
fn set_start_state(
    world: &mut PhysicsWorld,
    multibody: MultibodyIndex,
    joint_links: &[usize],
    actuated: &[&Joint],
    followers: &[FollowerLink],
    q0: &[f64],
) -> Result<()> {
    let PhysicsWorld {
        bodies: rb_set,
        multibody_joints,
        ..
    } = world;
    let mb = multibody_joints
        .get_multibody_mut(multibody)
        .ok_or_else(|| Error::Internal("multibody missing after insertion".into()))?;
    mb.set_self_contacts_enabled(false);
    mb.forward_kinematics(rb_set, true);
    let mut disp = vec![0.0f32; mb.ndofs()];
    for (k, &link) in joint_links.iter().enumerate() {
        let Some(l) = mb.link(link) else { continue };
        let a = l.assembly_id();
        disp[a] = q0[k] as f32;
        mb.damping_mut()[a] = actuated[k].damping as f32;
        mb.frictions_mut()[a] = actuated[k].friction as f32;
    }
    for f in followers {
        let Some(l) = mb.link(f.link) else { continue };
        let a = l.assembly_id();
        disp[a] = (f.multiplier * q0[f.leader.index()] + f.offset) as f32;
        mb.damping_mut()[a] = f.damping as f32;
    }
    mb.apply_displacements(&disp);
    mb.forward_kinematics(rb_set, true);
    mb.update_rigid_bodies(rb_set, true);
    Ok(())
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
        // Its hull (or, concave, a convex decomposition), made once per mesh.
        Geometry::Mesh { mesh } => (pose, mesh.collision_shape()),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mesh::PackagePaths;
    use std::path::Path;

    /// A small gripper jaw's tensor (SO-101, kg·m²): Rapier's own f32 eigen-solver swaps two of
    /// its axes; the body's mass properties must keep it as written.
    #[test]
    fn small_inertia_tensors_keep_their_axes() {
        let text = r#"<robot name="r">
          <link name="base"/>
          <link name="jaw"><inertial><origin xyz="0.01 0 0" rpy="0.3 0 0"/><mass value="0.012"/>
            <inertia ixx="6.61427e-06" ixy="-3.19807e-07" ixz="-5.90717e-09" iyy="1.89032e-06"
                     iyz="-1.09945e-07" izz="5.28738e-06"/></inertial></link>
          <joint name="j" type="revolute"><parent link="base"/><child link="jaw"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        </robot>"#;
        let model = RobotModel::parse(text, Path::new("t.urdf"), &PackagePaths::default()).unwrap();
        let groups = BodyGroups::of(&model);
        let props = body_mass(&model, &groups, &groups.body_links[1]);
        let got = props.reconstruct_inertia_matrix();
        let r = nalgebra::Rotation3::from_euler_angles(0.3, 0.0, 0.0);
        let i = model.links()[1].inertial.as_ref().unwrap().inertia;
        let want = r.matrix() * i * r.matrix().transpose();
        for (row, col) in (0..3).flat_map(|r| (0..3).map(move |c| (r, c))) {
            let g = got.col(col)[row] as f64;
            assert!(
                (g - want[(row, col)]).abs() < 1e-9,
                "entry ({row}, {col}): {g} against {}",
                want[(row, col)]
            );
        }
        assert!((props.local_com.x - 0.01).abs() < 1e-7);
    }

    /// A forearm `h` swung through a full second by its motor, a finger `m` that mimics it
    /// (−0.5·h + 0.2) with a heavy tip off its axis: the finger stays on its leader while the
    /// arm accelerates, at 1 kHz with 4 substeps (the swing's settings).
    #[test]
    fn a_follower_stays_on_its_leader_through_a_swing() {
        let text = r#"<robot name="r">
          <link name="base"/>
          <link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
            <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
          <link name="finger"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.3"/>
            <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
          <joint name="h" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="200" velocity="20"/></joint>
          <joint name="m" type="revolute"><origin xyz="0.4 0 0"/><parent link="arm"/>
            <child link="finger"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
            <mimic joint="h" multiplier="-0.5" offset="0.2"/></joint>
        </robot>"#;
        let model = RobotModel::parse(text, Path::new("t.urdf"), &PackagePaths::default()).unwrap();
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = 1e-3;
        world.integration_parameters.num_solver_iterations = 4;
        let robot = Robot::insert(
            &mut world,
            &model,
            &Isometry3::identity(),
            &[0.3],
            LinkId::new(1),
        )
        .unwrap();
        assert_eq!(robot.followers.len(), 1);
        let finger = |world: &PhysicsWorld| {
            let mb = world
                .multibody_joints
                .get_multibody(robot.multibody)
                .unwrap();
            mb.link(robot.followers[0].link).unwrap().joint().coords()[3] as f64
        };
        assert!((finger(&world) - (-0.5 * 0.3 + 0.2)).abs() < 1e-6);
        let (mut q, mut qd) = ([0.0], [0.0]);
        let mut worst: f64 = 0.0;
        let mut travel: f64 = 0.0;
        for step in 0..1000 {
            let t = step as f64 * 1e-3;
            let command = MotorCommand {
                target_pos: 0.3 + 1.5 * (std::f64::consts::PI * t).sin(),
                target_vel: 1.5 * std::f64::consts::PI * (std::f64::consts::PI * t).cos(),
                stiffness: 2000.0,
                damping: 60.0,
                max_torque: 200.0,
            };
            robot.set_motors(&mut world, &[command]);
            world.step();
            robot.joint_state(&world, &mut q, &mut qd);
            travel = travel.max((q[0] - 0.3).abs());
            worst = worst.max((finger(&world) - (-0.5 * q[0] + 0.2)).abs());
        }
        assert!(travel > 1.0, "the arm swung {travel} rad");
        assert!(
            worst < 2e-3,
            "the finger left its leader's multiple by {worst} rad"
        );
    }

    /// A two-link arm held out horizontally with its motors off (no torque): alone it falls; with
    /// counterbalance springs of its whole weight on both joints it floats where it was left.
    #[test]
    fn a_full_counterbalance_holds_the_arm_in_any_pose_without_its_motors() {
        let text = r#"<robot name="r">
          <link name="base"/>
          <link name="upper"><inertial><origin xyz="0.15 0 0"/><mass value="2"/>
            <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
          <link name="fore"><inertial><origin xyz="0.12 0.01 0"/><mass value="1"/>
            <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/></inertial></link>
          <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
            <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="5"/></joint>
          <joint name="elbow" type="revolute"><origin xyz="0.3 0 0"/><parent link="upper"/>
            <child link="fore"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="5"/></joint>
        </robot>"#;
        let model = RobotModel::parse(text, Path::new("t.urdf"), &PackagePaths::default()).unwrap();
        let balanced = model
            .clone()
            .with_counterbalance(&[("shoulder".into(), 1.0), ("elbow".into(), 1.0)].into())
            .unwrap();
        let root = UnitQuaternion::identity();
        let drift = |model: &RobotModel| {
            let mut world = PhysicsWorld::new();
            world.gravity = Vector::new(0.0, 0.0, -9.81);
            world.integration_parameters.dt = 1e-3;
            world.integration_parameters.num_solver_iterations = 4;
            let q0 = [0.2, -0.7];
            let robot = Robot::insert(
                &mut world,
                model,
                &Isometry3::identity(),
                &q0,
                LinkId::new(2),
            )
            .unwrap();
            let off = MotorCommand {
                target_pos: 0.0,
                target_vel: 0.0,
                stiffness: 0.0,
                damping: 0.0,
                max_torque: 0.0,
            };
            let (mut q, mut qd) = (q0, [0.0; 2]);
            for _ in 0..1000 {
                robot.set_motors(&mut world, &[off, off]);
                robot.add_joint_torques(&mut world, &model.spring_torques(&q, &root));
                world.step();
                robot.joint_state(&world, &mut q, &mut qd);
            }
            (q[0] - q0[0]).abs().max((q[1] - q0[1]).abs())
        };
        let falls = drift(&model);
        let floats = drift(&balanced);
        assert!(falls > 0.5, "without springs the arm moved {falls} rad");
        assert!(floats < 1e-3, "with springs the arm moved {floats} rad");
        // What the actuators must hold is what the springs leave.
        let q = [0.4, 0.3];
        let half = model
            .clone()
            .with_counterbalance(&[("shoulder".into(), 0.5)].into())
            .unwrap();
        let all = model.holding_torques(&q, &root, None, &[]);
        let left = half.actuator_holding_torques(&q, &root, None, &[]);
        assert!((left[0] - 0.5 * all[0]).abs() < 1e-12 && (left[1] - all[1]).abs() < 1e-12);
        assert!(
            model
                .clone()
                .with_counterbalance(&[("nope".into(), 1.0)].into())
                .is_err()
        );
    }
}
