//! The simulated robot: a [`RobotSpec`] compiled for a swing. Compiling decides which joints
//! the swing drives (the chain from the root to the end link, or the joints named), holds every
//! other movable joint with a typed reason ([`HeldJoint`]), attaches what the arm holds (the
//! standard bat, [`Attachment`]) and checks that every moving link has mass. The result is
//! read-only: its invariants hold by construction.
//!
//! Joint kinds after compiling: revolute and continuous joints that are driven keep their kind;
//! prismatic joints stay prismatic (simulated within their limits and held at zero by their
//! motor, [`crate::sim::robot`]); mimic joints and movable joints that are not driven become fixed.

use std::path::Path;

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};

use crate::error::Error;
use crate::sim::mesh::PackagePaths;
use crate::sim::urdf::{Joint, JointKind, Link, RobotSpec};

/// Why a movable joint of the URDF is not driven by the swing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HeldReason {
    /// It `<mimic>`s another joint: locked at zero.
    Mimics(String),
    /// A prismatic joint (a gripper's finger): simulated within its limits, held at zero by a
    /// motor capped at its effort.
    Prismatic,
    /// Not on the chain from the root to the end link (driven by default): locked at zero.
    OffChain,
    /// Not among the joints named to be driven: locked at zero.
    NotNamed,
}

/// A movable joint the swing does not drive, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HeldJoint {
    /// The joint's URDF name.
    pub name: String,
    /// Why it is held.
    pub reason: HeldReason,
}

impl std::fmt::Display for HeldJoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let why = match &self.reason {
            HeldReason::Mimics(of) => format!("mimics {of}"),
            HeldReason::Prismatic => "prismatic".into(),
            HeldReason::OffChain => "off the chain to the end link".into(),
            HeldReason::NotNamed => "not among the driven joints".into(),
        };
        write!(f, "{} ({why})", self.name)
    }
}

/// Which joints the swing drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drive<'a> {
    /// Every revolute and continuous joint that mimics none.
    All,
    /// Those on the chain from the root to the link with this index.
    ChainTo(usize),
    /// Those named (each must exist and be revolute or continuous).
    Named(&'a [String]),
}

/// A link fixed rigidly to a link of the robot (the bat in the hand).
#[derive(Clone, Debug, PartialEq)]
pub struct Attachment {
    /// Index of the link that holds it.
    pub parent: usize,
    /// The attached link (renamed with a `_` suffix while its name is taken).
    pub link: Link,
    /// Its pose in the parent link's frame.
    pub origin: Isometry3<f64>,
    /// The name of the fixed joint that attaches it.
    pub joint_name: String,
}

/// Why a spec cannot be compiled as asked.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    /// A joint named to be driven does not exist.
    #[error("has no joint '{0}'")]
    UnknownJoint(String),
    /// A joint named to be driven cannot move (fixed, prismatic or mimic).
    #[error("joint '{0}' is fixed or held and cannot be driven")]
    NotDrivable(String),
    /// A link that a joint moves has no mass.
    #[error(
        "link '{link}' is moved by joint '{joint}' but has no <inertial> (mass must be > 0 kg)"
    )]
    Massless {
        /// The link.
        link: String,
        /// The joint that moves it.
        joint: String,
    },
}

/// A robot ready to simulate: its links and joints as compiled, the joints it holds and why.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    spec: RobotSpec,
    links: Vec<Link>,
    joints: Vec<Joint>,
    held: Vec<HeldJoint>,
    attached: Option<usize>,
}

impl RobotModel {
    /// Compiles `spec`: the joints `drive` names are driven, every other movable joint is held
    /// (see [`HeldReason`]), and `attach`, if any, is fixed to its parent link.
    pub fn compile(
        spec: &RobotSpec,
        drive: Drive<'_>,
        attach: Option<Attachment>,
    ) -> Result<Self, ModelError> {
        let driven = driven_joints(spec, drive)?;
        let mut joints = spec.joints().to_vec();
        let mut held = Vec::new();
        for (k, joint) in joints.iter_mut().enumerate() {
            let reason = match (&joint.mimic, joint.kind) {
                (_, JointKind::Fixed) => continue,
                (Some(of), _) => HeldReason::Mimics(of.clone()),
                (None, JointKind::Prismatic) => HeldReason::Prismatic,
                (None, _) if driven.contains(&k) => continue,
                (None, _) if matches!(drive, Drive::Named(_)) => HeldReason::NotNamed,
                (None, _) => HeldReason::OffChain,
            };
            if reason != HeldReason::Prismatic {
                joint.kind = JointKind::Fixed;
            }
            held.push(HeldJoint {
                name: joint.name.clone(),
                reason,
            });
        }
        let mut links = spec.links().to_vec();
        let attached = attach.map(|a| attach_fixed(&mut links, &mut joints, a));
        let model = Self {
            spec: spec.clone(),
            links,
            joints,
            held,
            attached,
        };
        model.check_masses()?;
        Ok(model)
    }

    /// Compiles `spec` driving every revolute and continuous joint, attaching nothing.
    pub fn of(spec: &RobotSpec) -> Result<Self, ModelError> {
        Self::compile(spec, Drive::All, None)
    }

    /// Reads the URDF file at `path` (meshes through `packages`) and compiles it with
    /// [`Self::of`]; every error names the file.
    pub fn load(path: &Path, packages: &PackagePaths) -> crate::Result<Self> {
        Self::of_spec(RobotSpec::load(path, packages)?)
    }

    /// Parses URDF `text` (named `source`, its folder anchoring relative meshes) and compiles it
    /// with [`Self::of`].
    pub fn parse(text: &str, source: &Path, packages: &PackagePaths) -> crate::Result<Self> {
        Self::of_spec(RobotSpec::parse(text, source, packages)?)
    }

    fn of_spec(spec: RobotSpec) -> crate::Result<Self> {
        Self::of(&spec).map_err(|e| Error::Urdf {
            path: spec.source().to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Every link a moving joint carries must have mass.
    fn check_masses(&self) -> Result<(), ModelError> {
        for joint in self.joints.iter().filter(|j| j.kind != JointKind::Fixed) {
            if self.links[joint.child].inertial.is_none() {
                return Err(ModelError::Massless {
                    link: self.links[joint.child].name.clone(),
                    joint: joint.name.clone(),
                });
            }
        }
        Ok(())
    }

    /// The spec it was compiled from.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        self.spec.name()
    }

    /// Where the robot was read from.
    pub fn source(&self) -> &Path {
        self.spec.source()
    }

    /// The links; index 0 is the root (an attached link comes last).
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The joints in topological order, as compiled (held joints fixed, but prismatic ones).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The movable joints of the URDF that the swing does not drive.
    pub fn held(&self) -> &[HeldJoint] {
        &self.held
    }

    /// Index of the attached link, if one was attached.
    pub fn attached(&self) -> Option<usize> {
        self.attached
    }

    /// Indices into [`Self::joints`] of the driven joints, in order.
    pub fn actuated_joints(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&j| self.joints[j].is_actuated())
            .collect()
    }

    /// The names of the driven joints, in [`Self::actuated_joints`]' order.
    pub fn actuated_joint_names(&self) -> Vec<String> {
        self.actuated_joints()
            .into_iter()
            .map(|j| self.joints[j].name.clone())
            .collect()
    }

    /// The (lower, upper) limits of the driven joints (rad), in [`Self::actuated_joints`]' order.
    pub fn actuated_limits(&self) -> Vec<(f64, f64)> {
        self.actuated_joints()
            .into_iter()
            .map(|j| (self.joints[j].lower, self.joints[j].upper))
            .collect()
    }

    /// Number of driven degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.iter().filter(|j| j.is_actuated()).count()
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The joint whose child is `link`, if any (none for the root).
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == link)
    }

    /// The joints from the root to `link`, root first.
    pub fn chain_to(&self, link: usize) -> Vec<usize> {
        chain(&self.joints, link)
    }

    /// Poses of all links in the root frame for joint angles `q` (one per driven joint, rad), by
    /// the chain product of joint origins and axis rotations.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        let mut dof = 0;
        for joint in &self.joints {
            let angle = if joint.is_actuated() {
                dof += 1;
                q.get(dof - 1).copied().unwrap_or(0.0)
            } else {
                0.0
            };
            let motion = UnitQuaternion::from_axis_angle(&joint.axis, angle);
            poses[joint.child] = poses[joint.parent] * joint.origin * motion;
        }
        poses
    }
}

/// The joints from the root to `link`, root first.
fn chain(joints: &[Joint], link: usize) -> Vec<usize> {
    let mut chain = Vec::new();
    let mut at = link;
    while let Some(j) = joints.iter().position(|j| j.child == at) {
        chain.push(j);
        at = joints[j].parent;
    }
    chain.reverse();
    chain
}

/// Indices of the joints of `spec` that `drive` selects; named joints must exist and move.
fn driven_joints(spec: &RobotSpec, drive: Drive<'_>) -> Result<Vec<usize>, ModelError> {
    let joints = spec.joints();
    let drivable = |j: &Joint| j.is_actuated() && j.mimic.is_none();
    Ok(match drive {
        Drive::All => (0..joints.len())
            .filter(|&j| drivable(&joints[j]))
            .collect(),
        Drive::ChainTo(link) => chain(joints, link)
            .into_iter()
            .filter(|&j| drivable(&joints[j]))
            .collect(),
        Drive::Named(names) => {
            let mut driven = Vec::new();
            for name in names {
                let j = joints
                    .iter()
                    .position(|j| &j.name == name)
                    .ok_or_else(|| ModelError::UnknownJoint(name.clone()))?;
                if !drivable(&joints[j]) {
                    return Err(ModelError::NotDrivable(name.clone()));
                }
                driven.push(j);
            }
            driven
        }
    })
}

/// Adds the attached link to `links`, fixed by a new joint; returns its index.
fn attach_fixed(links: &mut Vec<Link>, joints: &mut Vec<Joint>, attachment: Attachment) -> usize {
    let mut link = attachment.link;
    while links.iter().any(|l| l.name == link.name) {
        link.name.push('_');
    }
    links.push(link);
    let child = links.len() - 1;
    joints.push(Joint {
        name: attachment.joint_name,
        kind: JointKind::Fixed,
        mimic: None,
        parent: attachment.parent,
        child,
        origin: attachment.origin,
        axis: Unit::new_normalize(Vector3::x()),
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        effort: f64::INFINITY,
        velocity: f64::INFINITY,
        damping: 0.0,
        friction: 0.0,
    });
    child
}

#[cfg(test)]
mod tests {
    use super::*;

    const THREE_LINK: &str = r#"<robot name="r">
      <link name="a"/>
      <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <link name="c"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <link name="d"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="10" velocity="3"/></joint>
      <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
        <limit effort="10" velocity="3"/></joint>
      <joint name="side" type="prismatic"><parent link="a"/><child link="d"/><axis xyz="1 0 0"/>
        <limit lower="0" upper="0.1" effort="10" velocity="3"/></joint>
    </robot>"#;

    fn spec(text: &str) -> RobotSpec {
        RobotSpec::parse(text, Path::new("t.urdf"), &PackagePaths::default()).unwrap()
    }

    #[test]
    fn drives_the_chain_and_holds_the_rest_with_reasons() {
        let spec = spec(THREE_LINK);
        let all = RobotModel::of(&spec).unwrap();
        assert_eq!(all.actuated_joint_names(), ["j1", "j2"]);
        assert_eq!(
            all.held(),
            [HeldJoint {
                name: "side".into(),
                reason: HeldReason::Prismatic
            }]
        );
        let b = all.link_index("b").unwrap();
        let to_b = RobotModel::compile(&spec, Drive::ChainTo(b), None).unwrap();
        assert_eq!(to_b.actuated_joint_names(), ["j1"]);
        // Held in joint order (breadth-first: j1 and side from the root, then j2).
        let held: Vec<String> = to_b.held().iter().map(ToString::to_string).collect();
        assert_eq!(
            held,
            ["side (prismatic)", "j2 (off the chain to the end link)"]
        );
        let named = ["j2".to_string()];
        let only = RobotModel::compile(&spec, Drive::Named(&named), None).unwrap();
        assert_eq!(only.actuated_joint_names(), ["j2"]);
        assert_eq!(only.held()[0].reason, HeldReason::NotNamed);
    }

    #[test]
    fn names_joints_that_cannot_be_driven() {
        let spec = spec(THREE_LINK);
        let unknown = ["nope".to_string()];
        assert_eq!(
            RobotModel::compile(&spec, Drive::Named(&unknown), None),
            Err(ModelError::UnknownJoint("nope".into()))
        );
        let fixed = ["side".to_string()];
        assert_eq!(
            RobotModel::compile(&spec, Drive::Named(&fixed), None),
            Err(ModelError::NotDrivable("side".into()))
        );
    }

    #[test]
    fn attaches_a_link_under_a_free_name_and_needs_moving_links_to_have_mass() {
        let spec = self::spec(THREE_LINK);
        let c = spec.links().iter().position(|l| l.name == "c").unwrap();
        let link = spec.links()[c].clone();
        let model = RobotModel::compile(
            &spec,
            Drive::All,
            Some(Attachment {
                parent: c,
                link,
                origin: Isometry3::translation(0.1, 0.0, 0.0),
                joint_name: "grip".into(),
            }),
        )
        .unwrap();
        let a = model.attached().unwrap();
        assert_eq!(model.links()[a].name, "c_");
        assert_eq!(model.chain_to(a).len(), 3);
        let massless = THREE_LINK.replace(
            r#"<link name="c"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
            r#"<link name="c"/>"#,
        );
        assert!(matches!(
            RobotModel::of(&self::spec(&massless)),
            Err(ModelError::Massless { .. })
        ));
    }
}
