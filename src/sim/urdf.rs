//! Loading and validating a URDF robot into a [`RobotModel`].
//!
//! urdf-rs parses the XML; this module checks what a simulation needs and keeps what Rapier's own
//! URDF importer drops: joint limits, effort and velocity limits, `<dynamics>` damping and friction.
//! Every problem is reported as [`Error::Urdf`] naming the file and the culprit link or joint.
//!
//! Supported: `revolute`, `continuous` and `fixed` joints in a tree with one root; box, cylinder,
//! capsule and sphere geometry (URDF cylinders and capsules lie along their local Z axis); STL, OBJ
//! and COLLADA meshes ([`crate::sim::mesh`]: `package://`, `file://` or relative URIs, `scale`),
//! colliding as their convex hulls and drawn as triangles. Prismatic joints are simulated within
//! their limits and held at zero by their motors; joints with `<mimic>` are locked at zero (fixed);
//! both are listed in [`RobotModel::held`] (a gripper's fingers do not take part in a swing).
//! Floating and planar joints are refused. Tags that do not concern the simulation (`<gazebo>`,
//! `<transmission>`) are ignored. Units are SI: metres, kilograms, radians, N·m, N·m·s/rad.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::sim::mesh::{self, MeshData, PackagePaths};

/// A primitive shape, in the frame of its `<origin>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box with these half extents along x, y, z (m).
    Cuboid {
        /// Half extents (m).
        half_extents: Vector3<f64>,
    },
    /// A cylinder along local Z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Full length (m).
        length: f64,
    },
    /// A capsule along local Z: a cylinder of `length` capped by two hemispheres.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part, without the caps (m).
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A triangle mesh read from a file; it collides as its convex hull.
    Mesh {
        /// The mesh, shared by every copy of the model.
        mesh: std::sync::Arc<MeshData>,
    },
}

impl Geometry {
    /// The radius of the smallest sphere about the shape's origin that holds the shape (m).
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Geometry::Cuboid { half_extents } => half_extents.norm(),
            Geometry::Cylinder { radius, length } => radius.hypot(length / 2.0),
            Geometry::Capsule { radius, length } => radius + length / 2.0,
            Geometry::Sphere { radius } => *radius,
            Geometry::Mesh { mesh } => mesh.bounding_radius(),
        }
    }
}

/// A shape placed in its link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The primitive.
    pub geometry: Geometry,
}

/// A visual shape with its colour.
#[derive(Clone, Debug, PartialEq)]
pub struct VisualShape {
    /// The shape.
    pub shape: Shape,
    /// Linear RGBA in [0, 1]; grey when the URDF names no colour.
    pub rgba: [f32; 4],
}

/// Mass properties of a link, as in URDF's `<inertial>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// Pose of the centre of mass (and of the inertia axes) in the link frame.
    pub origin: Isometry3<f64>,
    /// Mass (kg), > 0.
    pub mass: f64,
    /// Inertia tensor about the centre of mass, in the `origin` axes (kg·m²), positive definite.
    pub inertia: Matrix3<f64>,
}

/// One link.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// Mass properties; `None` when the URDF gives none (allowed only for links that no joint moves).
    pub inertial: Option<Inertial>,
    /// Collision shapes.
    pub collisions: Vec<Shape>,
    /// Visual shapes (meshes skipped).
    pub visuals: Vec<VisualShape>,
}

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// A hinge with position limits.
    Revolute,
    /// A hinge without position limits.
    Continuous,
    /// A rigid attachment.
    Fixed,
    /// A slider with position limits (m), simulated and held at zero by its motor (a gripper's
    /// finger); not driven by the swing.
    Prismatic,
}

/// One joint. The child link's frame is `parent frame · origin · rotation(axis, q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// Revolute, continuous or fixed.
    pub kind: JointKind,
    /// Index of the parent link in [`RobotModel::links`].
    pub parent: usize,
    /// Index of the child link in [`RobotModel::links`].
    pub child: usize,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Rotation axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Position limits (rad); infinite for continuous joints.
    pub lower: f64,
    /// Upper position limit (rad).
    pub upper: f64,
    /// Largest torque the joint's actuator gives (N·m); infinite when the URDF says 0 for a fixed joint.
    pub effort: f64,
    /// Largest speed (rad/s).
    pub velocity: f64,
    /// Viscous damping (N·m·s/rad).
    pub damping: f64,
    /// Dry (Coulomb) friction (N·m).
    pub friction: f64,
}

impl Joint {
    /// Whether the swing can drive it: a revolute or continuous joint.
    pub fn is_actuated(&self) -> bool {
        matches!(self.kind, JointKind::Revolute | JointKind::Continuous)
    }
}

/// A validated robot: a tree of links joined by revolute, continuous and fixed joints.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The robot's name.
    pub name: String,
    /// Where the model was read from.
    pub source: PathBuf,
    /// Links; index 0 is the root.
    pub links: Vec<Link>,
    /// Joints in topological order: each joint's parent link is the root or the child of an
    /// earlier joint.
    pub joints: Vec<Joint>,
    /// Joints the URDF moves but the swing does not drive, as "name (reason)": prismatic joints
    /// (simulated within their limits, held at zero by a motor capped at their effort), and
    /// joints locked at zero (`<mimic>`, or off the driven chain).
    pub held: Vec<String>,
}

impl RobotModel {
    /// Reads and validates the URDF file at `path` (packages only through `ROS_PACKAGE_PATH`).
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_with(path, &PackagePaths::default())
    }

    /// Reads and validates the URDF file at `path`, resolving `package://` mesh URIs through
    /// `packages` (then `ROS_PACKAGE_PATH`).
    pub fn load_with(path: &Path, packages: &PackagePaths) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_urdf_str_with(&text, path, packages)
    }

    /// Parses and validates URDF `text`; `source` names it in errors and its folder anchors
    /// relative mesh paths.
    pub fn from_urdf_str(text: &str, source: &Path) -> Result<Self> {
        Self::from_urdf_str_with(text, source, &PackagePaths::default())
    }

    /// [`Self::from_urdf_str`] with package paths for `package://` meshes.
    pub fn from_urdf_str_with(text: &str, source: &Path, packages: &PackagePaths) -> Result<Self> {
        let fail = |message: String| Error::Urdf {
            path: source.to_path_buf(),
            message,
        };
        let robot = urdf_rs::read_from_string(text)
            .map_err(|e| fail(format!("malformed URDF: {}", first_line(&e.to_string()))))?;
        let meshes = MeshContext {
            dir: source.parent().unwrap_or(Path::new(".")).to_path_buf(),
            packages,
        };
        build_model(&robot, source, &meshes).map_err(fail)
    }

    /// Holds every movable joint but those named in `driven` (empty: those on the chain from the
    /// root to link `end`) at zero, listing them in [`Self::held`]. The message names a joint in
    /// `driven` that does not exist or cannot move.
    pub fn drive_only(&mut self, driven: &[String], end: usize) -> std::result::Result<(), String> {
        for name in driven {
            match self.joints.iter().find(|j| &j.name == name) {
                None => return Err(format!("has no joint '{name}' (scene.joints)")),
                Some(j) if !j.is_actuated() => {
                    return Err(format!(
                        "joint '{name}' (scene.joints) is fixed or held and cannot be driven"
                    ));
                }
                Some(_) => {}
            }
        }
        let mut chain = Vec::new();
        let mut link = end;
        while let Some(j) = self.parent_joint(link) {
            chain.push(j);
            link = self.joints[j].parent;
        }
        for (k, joint) in self.joints.iter_mut().enumerate() {
            let keep = if driven.is_empty() {
                chain.contains(&k)
            } else {
                driven.contains(&joint.name)
            };
            if joint.is_actuated() && !keep {
                self.held.push(format!(
                    "{} ({})",
                    joint.name,
                    if driven.is_empty() {
                        "off the chain to the end link"
                    } else {
                        "not in scene.joints"
                    }
                ));
                joint.kind = JointKind::Fixed;
            }
        }
        Ok(())
    }

    /// Adds `link` to the tree, fixed to link `parent` at pose `origin` by a joint called
    /// `joint_name` (a link name already taken gets a suffix); returns the new link's index.
    pub fn attach_fixed(
        &mut self,
        parent: usize,
        mut link: Link,
        origin: Isometry3<f64>,
        joint_name: &str,
    ) -> usize {
        while self.link_index(&link.name).is_some() {
            link.name.push('_');
        }
        self.links.push(link);
        let child = self.links.len() - 1;
        self.joints.push(Joint {
            name: joint_name.to_string(),
            kind: JointKind::Fixed,
            parent,
            child,
            origin,
            axis: Unit::new_normalize(Vector3::x()),
            lower: 0.0,
            upper: 0.0,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
            damping: 0.0,
            friction: 0.0,
        });
        child
    }

    /// Indices into [`Self::joints`] of the joints with a degree of freedom, in order.
    pub fn actuated_joints(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&j| self.joints[j].is_actuated())
            .collect()
    }

    /// The names of the actuated joints, in [`Self::actuated_joints`]' order.
    pub fn actuated_joint_names(&self) -> Vec<String> {
        self.actuated_joints()
            .into_iter()
            .map(|j| self.joints[j].name.clone())
            .collect()
    }

    /// The (lower, upper) limits of the actuated joints (rad), in [`Self::actuated_joints`]'
    /// order.
    pub fn actuated_limits(&self) -> Vec<(f64, f64)> {
        self.actuated_joints()
            .into_iter()
            .map(|j| (self.joints[j].lower, self.joints[j].upper))
            .collect()
    }

    /// Number of degrees of freedom.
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

    /// Poses of all links in the root frame for joint angles `q` (one per actuated joint, rad),
    /// by the chain product of joint origins and axis rotations.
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

/// Largest distance from a frame's origin that a pose may have (m).
const MAX_OFFSET: f64 = 1e3;
/// Range of shape sizes (m).
const SIZE_RANGE: [f64; 2] = [1e-6, 1e3];
/// Range of link masses (kg).
const MASS_RANGE: [f64; 2] = [1e-6, 1e6];
/// Range of principal moments of inertia (kg·m²).
const INERTIA_RANGE: [f64; 2] = [1e-12, 1e6];
/// Largest joint limit, effort, velocity, damping or friction magnitude accepted.
const MAX_JOINT_VALUE: f64 = 1e7;

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

fn pose_of(p: &urdf_rs::Pose, what: &str) -> std::result::Result<Isometry3<f64>, String> {
    let [x, y, z] = p.xyz.0;
    let [roll, pitch, yaw] = p.rpy.0;
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return Err(format!("{what}: <origin> has a non-finite number"));
    }
    if let Some(v) = [x, y, z].iter().find(|v| v.abs() > MAX_OFFSET) {
        return Err(format!(
            "{what}: <origin> offset {v} m is outside ±{MAX_OFFSET} m"
        ));
    }
    if let Some(v) = [roll, pitch, yaw].iter().find(|v| v.abs() > MAX_OFFSET) {
        return Err(format!(
            "{what}: <origin> angle {v} rad is outside ±{MAX_OFFSET} rad"
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    ))
}

/// Where mesh URIs are resolved: the URDF's folder and the package paths.
struct MeshContext<'a> {
    dir: PathBuf,
    packages: &'a PackagePaths,
}

fn geometry_of(
    g: &urdf_rs::Geometry,
    what: &str,
    meshes: &MeshContext<'_>,
) -> std::result::Result<Geometry, String> {
    let positive = |name: &str, v: f64| {
        if v.is_finite() && (SIZE_RANGE[0]..=SIZE_RANGE[1]).contains(&v) {
            Ok(v)
        } else {
            Err(format!(
                "{what}: {name} must be in [{}, {}] m, got {v}",
                SIZE_RANGE[0], SIZE_RANGE[1]
            ))
        }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => Geometry::Cuboid {
            half_extents: Vector3::new(
                positive("box size x", size[0])? / 2.0,
                positive("box size y", size[1])? / 2.0,
                positive("box size z", size[2])? / 2.0,
            ),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: positive("cylinder radius", *radius)?,
            length: positive("cylinder length", *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: positive("capsule radius", *radius)?,
            length: {
                if !(length.is_finite() && *length >= 0.0 && *length <= SIZE_RANGE[1]) {
                    return Err(format!(
                        "{what}: capsule length must be in [0, {}] m, got {length}",
                        SIZE_RANGE[1]
                    ));
                }
                *length
            },
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere {
            radius: positive("sphere radius", *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = mesh::resolve(filename, &meshes.dir, meshes.packages)
                .map_err(|e| format!("{what}: {e}"))?;
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            Geometry::Mesh {
                mesh: std::sync::Arc::new(
                    mesh::load(&path, scale).map_err(|e| format!("{what}: {e}"))?,
                ),
            }
        }
    })
}

fn inertial_of(link: &urdf_rs::Link) -> std::result::Result<Option<Inertial>, String> {
    let i = &link.inertial;
    let name = &link.name;
    let m = i.mass.value;
    let t = &i.inertia;
    let values = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    if m == 0.0 && values.iter().all(|v| *v == 0.0) {
        return Ok(None);
    }
    if !m.is_finite() || m <= 0.0 {
        return Err(format!("link '{name}' has mass {m} (must be > 0 kg)"));
    }
    if !(MASS_RANGE[0]..=MASS_RANGE[1]).contains(&m) {
        return Err(format!(
            "link '{name}' has mass {m} kg, outside [{}, {}] kg",
            MASS_RANGE[0], MASS_RANGE[1]
        ));
    }
    if !values.iter().all(|v| v.is_finite()) {
        return Err(format!("link '{name}' has a non-finite inertia entry"));
    }
    let inertia = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let mut eig: Vec<f64> = SymmetricEigen::new(inertia)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    eig.sort_by(f64::total_cmp);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a <= 0.0 || b <= 0.0 || c <= 0.0 {
        return Err(format!(
            "link '{name}' has an inertia tensor that is not positive definite (eigenvalues {a:.3e}, {b:.3e}, {c:.3e} kg·m²)"
        ));
    }
    if a < INERTIA_RANGE[0] || c > INERTIA_RANGE[1] {
        return Err(format!(
            "link '{name}' has principal moments {a:.3e} … {c:.3e} kg·m², outside [{:e}, {:e}] kg·m²",
            INERTIA_RANGE[0], INERTIA_RANGE[1]
        ));
    }
    // A rigid body's principal moments obey the triangle inequality; allow rounding in the file.
    let slack = 1e-6 * (a + b + c);
    if a + b + slack < c || a + c + slack < b || b + c + slack < a {
        return Err(format!(
            "link '{name}' has principal moments {a:.3e}, {b:.3e}, {c:.3e} kg·m² that violate the triangle inequality, so no rigid body has them"
        ));
    }
    Ok(Some(Inertial {
        origin: pose_of(&i.origin, &format!("link '{name}' inertial"))?,
        mass: m,
        inertia,
    }))
}

fn build_model(
    robot: &urdf_rs::Robot,
    source: &Path,
    meshes: &MeshContext<'_>,
) -> std::result::Result<RobotModel, String> {
    if robot.links.is_empty() {
        return Err("the robot has no links".into());
    }
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if index.insert(l.name.as_str(), i).is_some() {
            return Err(format!("link '{}' is defined twice", l.name));
        }
    }
    let mut joint_names = HashMap::new();
    let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        if joint_names.insert(joint.name.as_str(), j).is_some() {
            return Err(format!("joint '{}' is defined twice", joint.name));
        }
        let find = |role: &str, name: &str| {
            index.get(name).copied().ok_or_else(|| {
                format!(
                    "joint '{}' names {role} link '{name}', which is not defined",
                    joint.name
                )
            })
        };
        let parent = find("parent", &joint.parent.link)?;
        let child = find("child", &joint.child.link)?;
        if parent == child {
            return Err(format!(
                "joint '{}' joins link '{}' to itself",
                joint.name, joint.child.link
            ));
        }
        if let Some(other) = parent_of[child] {
            return Err(format!(
                "link '{}' is the child of two joints ('{}' and '{}')",
                joint.child.link, robot.joints[other].name, joint.name
            ));
        }
        parent_of[child] = Some(j);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_of[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => {
            return Err(format!(
                "the joints form a cycle through link '{}'",
                robot.links[0].name
            ));
        }
        [r] => *r,
        many => {
            let names: Vec<&str> = many.iter().map(|&l| robot.links[l].name.as_str()).collect();
            return Err(format!(
                "the links do not form one tree: {} links have no parent ({})",
                names.len(),
                names.join(", ")
            ));
        }
    };

    // Breadth-first from the root gives a topological order and detects cycles off the root.
    let mut order = vec![root];
    let mut joint_order = Vec::new();
    let mut head = 0;
    while head < order.len() {
        let link = order[head];
        head += 1;
        for (j, joint) in robot.joints.iter().enumerate() {
            if index[joint.parent.link.as_str()] == link {
                joint_order.push(j);
                order.push(index[joint.child.link.as_str()]);
            }
        }
    }
    if order.len() != robot.links.len() {
        let stray = (0..robot.links.len())
            .find(|l| !order.contains(l))
            .map(|l| robot.links[l].name.clone())
            .unwrap_or_default();
        return Err(format!("the joints form a cycle through link '{stray}'"));
    }
    let new_index: HashMap<usize, usize> = order.iter().enumerate().map(|(n, &o)| (o, n)).collect();

    let mut links = Vec::with_capacity(order.len());
    for &o in &order {
        let l = &robot.links[o];
        let mut collisions = Vec::new();
        for (k, c) in l.collision.iter().enumerate() {
            let what = format!("link '{}' collision {k}", l.name);
            let geometry = geometry_of(&c.geometry, &what, meshes)?;
            if let Geometry::Mesh { mesh } = &geometry
                && mesh.hull.is_empty()
            {
                return Err(format!(
                    "{what}: mesh {} spans no volume (convex hull under {} m³) and cannot collide",
                    mesh.source.display(),
                    mesh::MIN_HULL_VOLUME
                ));
            }
            collisions.push(Shape {
                origin: pose_of(&c.origin, &what)?,
                geometry,
            });
        }
        let mut visuals = Vec::new();
        for (k, v) in l.visual.iter().enumerate() {
            let what = format!("link '{}' visual {k}", l.name);
            {
                let geometry = geometry_of(&v.geometry, &what, meshes)?;
                let rgba = material_color(v.material.as_ref(), &robot.materials);
                visuals.push(VisualShape {
                    shape: Shape {
                        origin: pose_of(&v.origin, &what)?,
                        geometry,
                    },
                    rgba,
                });
            }
        }
        links.push(Link {
            name: l.name.clone(),
            inertial: inertial_of(l)?,
            collisions,
            visuals,
        });
    }

    let mut joints = Vec::with_capacity(joint_order.len());
    let mut held = Vec::new();
    for &j in &joint_order {
        let joint = &robot.joints[j];
        let name = &joint.name;
        let kind = match joint.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(format!(
                    "joint '{name}' has type '{}', but nac-sim supports only revolute, continuous and fixed joints",
                    format!("{other:?}").to_lowercase()
                ));
            }
        };
        let prismatic = matches!(joint.joint_type, urdf_rs::JointType::Prismatic);
        let kind = match &joint.mimic {
            Some(m) if kind != JointKind::Fixed || prismatic => {
                held.push(format!("{name} (mimics {})", m.joint));
                JointKind::Fixed
            }
            _ if prismatic => {
                held.push(format!("{name} (prismatic)"));
                JointKind::Prismatic
            }
            _ => kind,
        };
        let origin = pose_of(&joint.origin, &format!("joint '{name}'"))?;
        let axis_v = Vector3::from(joint.axis.xyz.0);
        let axis = if kind == JointKind::Fixed {
            Unit::new_normalize(Vector3::x())
        } else {
            if !axis_v.iter().all(|v| v.is_finite()) || axis_v.norm() < 1e-9 {
                return Err(format!(
                    "joint '{name}' has axis {axis_v:?}, which is not a direction"
                ));
            }
            Unit::new_normalize(axis_v)
        };
        let limit = &joint.limit;
        let (lower, upper) = match kind {
            JointKind::Revolute => {
                if !(limit.lower.is_finite() && limit.upper.is_finite())
                    || limit.lower >= limit.upper
                {
                    return Err(format!(
                        "joint '{name}' has limits [{}, {}] rad; a revolute joint needs finite lower < upper",
                        limit.lower, limit.upper
                    ));
                }
                (limit.lower, limit.upper)
            }
            JointKind::Prismatic => {
                if !(limit.lower.is_finite() && limit.upper.is_finite())
                    || limit.lower > limit.upper
                    || limit.lower > 0.0
                    || limit.upper < 0.0
                {
                    return Err(format!(
                        "joint '{name}' has limits [{}, {}] m; a prismatic joint (held at 0) needs finite lower ≤ 0 ≤ upper",
                        limit.lower, limit.upper
                    ));
                }
                (limit.lower, limit.upper)
            }
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        let (effort, velocity) = if kind == JointKind::Fixed {
            (f64::INFINITY, f64::INFINITY)
        } else {
            if !(limit.effort.is_finite() && limit.effort > 0.0) {
                return Err(format!(
                    "joint '{name}' has effort limit {} N·m (must be > 0)",
                    limit.effort
                ));
            }
            if !(limit.velocity.is_finite() && limit.velocity > 0.0) {
                return Err(format!(
                    "joint '{name}' has velocity limit {} rad/s (must be > 0)",
                    limit.velocity
                ));
            }
            (limit.effort, limit.velocity)
        };
        for (what, v) in [
            ("limit lower", lower),
            ("limit upper", upper),
            ("effort limit", effort),
            ("velocity limit", velocity),
        ] {
            if v.is_finite() && v.abs() > MAX_JOINT_VALUE {
                return Err(format!(
                    "joint '{name}' has {what} {v}, beyond ±{MAX_JOINT_VALUE:e}"
                ));
            }
        }
        let (damping, friction) = joint
            .dynamics
            .as_ref()
            .map_or((0.0, 0.0), |d| (d.damping, d.friction));
        if damping > MAX_JOINT_VALUE || friction > MAX_JOINT_VALUE {
            return Err(format!(
                "joint '{name}' has damping {damping} or friction {friction} beyond {MAX_JOINT_VALUE:e}"
            ));
        }
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(format!(
                "joint '{name}' has damping {damping} (must be >= 0 N·m·s/rad)"
            ));
        }
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(format!(
                "joint '{name}' has friction {friction} (must be >= 0 N·m)"
            ));
        }
        let child = new_index[&index[joint.child.link.as_str()]];
        if kind != JointKind::Fixed && links[child].inertial.is_none() {
            return Err(format!(
                "link '{}' is moved by joint '{name}' but has no <inertial> (mass must be > 0 kg)",
                links[child].name
            ));
        }
        joints.push(Joint {
            name: name.clone(),
            kind,
            parent: new_index[&index[joint.parent.link.as_str()]],
            child,
            origin,
            axis,
            lower,
            upper,
            effort,
            velocity,
            damping,
            friction,
        });
    }
    Ok(RobotModel {
        name: robot.name.clone(),
        source: source.to_path_buf(),
        links,
        joints,
        held,
    })
}

fn material_color(material: Option<&urdf_rs::Material>, named: &[urdf_rs::Material]) -> [f32; 4] {
    const GREY: [f32; 4] = [0.6, 0.6, 0.6, 1.0];
    let Some(m) = material else { return GREY };
    let color = m.color.as_ref().or_else(|| {
        named
            .iter()
            .find(|n| n.name == m.name)
            .and_then(|n| n.color.as_ref())
    });
    color.map_or(GREY, |c| {
        let v = c.rgba.0;
        let clamp = |x: f64| {
            if x.is_finite() {
                x.clamp(0.0, 1.0) as f32
            } else {
                0.6
            }
        };
        [clamp(v[0]), clamp(v[1]), clamp(v[2]), clamp(v[3])]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_LINK: &str = r#"<robot name="r">
      <link name="a"/>
      <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/>
        <limit lower="-1" upper="1" effort="10" velocity="3"/><dynamics damping="0.2"/></joint>
    </robot>"#;

    #[test]
    fn reads_limits_and_normalises_axis() {
        let m = RobotModel::from_urdf_str(TWO_LINK, Path::new("t.urdf")).unwrap();
        assert_eq!(m.dof(), 1);
        let j = &m.joints[0];
        assert_eq!(
            (j.lower, j.upper, j.effort, j.velocity, j.damping),
            (-1.0, 1.0, 10.0, 3.0, 0.2)
        );
        assert!((j.axis.z - 1.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_inertia() {
        let bad = TWO_LINK.replace(r#"ixx="1""#, r#"ixx="5""#);
        let err = RobotModel::from_urdf_str(&bad, Path::new("t.urdf"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("triangle inequality") && err.contains("'b'"),
            "{err}"
        );
        let neg = TWO_LINK.replace(r#"izz="1""#, r#"izz="-1""#);
        let err = RobotModel::from_urdf_str(&neg, Path::new("t.urdf"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("not positive definite"), "{err}");
    }

    #[test]
    fn rejects_cycles_and_unsupported_types() {
        let cyc = TWO_LINK.replace(
            "</robot>",
            r#"<joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#,
        );
        let err = RobotModel::from_urdf_str(&cyc, Path::new("t.urdf"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("cycle"), "{err}");
        let floating = TWO_LINK.replace(r#"type="revolute""#, r#"type="floating""#);
        let err = RobotModel::from_urdf_str(&floating, Path::new("t.urdf"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("'j'") && err.contains("floating"), "{err}");
        // A prismatic joint is held at zero (a fixed joint), and said so.
        let pri = TWO_LINK.replace(r#"type="revolute""#, r#"type="prismatic""#);
        let model = RobotModel::from_urdf_str(&pri, Path::new("t.urdf")).unwrap();
        assert_eq!(model.dof(), 0);
        assert_eq!(model.held, ["j (prismatic)"]);
    }
}
