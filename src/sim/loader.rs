//! Loading a robot for the scene: its URDF (meshes through package paths) into a
//! [`RobotSpec`], compiled into a [`RobotModel`] driving the chain to the end link (or the joints
//! named), with the standard bat grafted onto an end link that has no collision shapes of its own,
//! its [`BatModel`], and the link pairs not checked for self-collision (an SRDF's and those
//! touching at rest).
//!
//! Errors name the file, or the field of [`RobotSource`] at fault (`end_link`, `joints`), which
//! callers prefix with where the source sits in their configuration.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::assets::resolve_asset;
use crate::error::{Error, Result};
use crate::sim::bat::BatModel;
use crate::sim::ik::LinkPoints;
use crate::sim::mesh::PackagePaths;
use crate::sim::model::{Attachment, Drive, ModelError, RobotModel};
use crate::sim::srdf::{Unchecked, UncheckedPair, srdf_pairs, touching_at_rest};
use crate::sim::strikes::LinkAdjacency;
use crate::sim::urdf::RobotSpec;

/// The shipped arm, whose `bat` link is the standard bat (0.9 kg, 0.84 m).
const STANDARD_BAT_URDF: &str = "urdf/arm7_bat.urdf";
/// The link of [`STANDARD_BAT_URDF`] that is the bat.
const STANDARD_BAT_LINK: &str = "bat";

/// Which robot to load and how to compile it.
#[derive(Clone, Copy, Debug)]
pub struct RobotSource<'a> {
    /// The URDF file (relative paths: the working directory, then the nac-sim source tree).
    pub urdf: &'a Path,
    /// Folders of ROS packages for `package://` mesh URIs.
    pub package_paths: &'a PackagePaths,
    /// The link that is the bat, or holds it.
    pub end_link: &'a str,
    /// The joints to drive; empty: the chain from the root to the end link.
    pub joints: &'a [String],
    /// Where the standard bat is gripped on an end link without collision shapes: [x, y, z] (m),
    /// then [roll, pitch, yaw] (rad), the bat's axis along the grip's +X.
    pub grip: [f64; 6],
    /// A MoveIt SRDF whose `<disable_collisions>` pairs are not checked.
    pub srdf: Option<&'a Path>,
}

/// A compiled robot with its bat located.
#[derive(Clone, Debug)]
pub struct LoadedRobot {
    /// The compiled model.
    pub model: Arc<RobotModel>,
    /// Index of the bat link in the model.
    pub end_link: usize,
    /// The bat's mass properties and axis, in the bat link's frame.
    pub bat: BatModel,
    /// Link pairs not checked for self-collision: the SRDF's and those touching at rest.
    pub unchecked_pairs: Vec<UncheckedPair>,
}

/// Loads the robot `source` names.
pub fn load(source: &RobotSource<'_>) -> Result<LoadedRobot> {
    let path = resolve_asset(source.urdf);
    let urdf_error = |message: String| Error::Urdf {
        path: path.clone(),
        message,
    };
    let spec = RobotSpec::load(&path, source.package_paths)?;
    let end = spec
        .links()
        .iter()
        .position(|l| l.name == source.end_link)
        .ok_or_else(|| {
            Error::invalid(
                "end_link",
                format!(
                    "URDF {} has no link '{}' (the bat, or the link that holds it)",
                    path.display(),
                    source.end_link
                ),
            )
        })?;
    let drive = if source.joints.is_empty() {
        Drive::ChainTo(end)
    } else {
        Drive::Named(source.joints)
    };
    let attach = if spec.links()[end].collisions.is_empty() {
        Some(standard_bat(end, source.grip)?)
    } else {
        None
    };
    let model = RobotModel::compile(&spec, drive, attach).map_err(|e| match e {
        ModelError::UnknownJoint(_) | ModelError::NotDrivable(_) => {
            Error::invalid("joints", format!("URDF {}: {e}", path.display()))
        }
        ModelError::Massless { .. } => urdf_error(e.to_string()),
    })?;
    if model.dof() == 0 {
        return Err(urdf_error(format!(
            "has no revolute or continuous joint between its root and '{}' to drive",
            source.end_link
        )));
    }
    let end_link = model.attached().unwrap_or(end);
    let bat = BatModel::of(&model.links()[end_link]).map_err(urdf_error)?;
    let unchecked_pairs = unchecked_pairs(&model, source.srdf)?;
    Ok(LoadedRobot {
        model: Arc::new(model),
        end_link,
        bat,
        unchecked_pairs,
    })
}

/// The standard bat, to be held by link `holder` at `grip`.
fn standard_bat(holder: usize, grip: [f64; 6]) -> Result<Attachment> {
    let source = resolve_asset(Path::new(STANDARD_BAT_URDF));
    let spec = RobotSpec::load(&source, &PackagePaths::default())?;
    let link = spec
        .links()
        .iter()
        .find(|l| l.name == STANDARD_BAT_LINK)
        .cloned()
        .ok_or_else(|| Error::Urdf {
            path: source.clone(),
            message: format!("has no link '{STANDARD_BAT_LINK}' (the standard bat)"),
        })?;
    let [x, y, z, roll, pitch, yaw] = grip;
    Ok(Attachment {
        parent: holder,
        link,
        origin: Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        ),
        joint_name: "standard_bat_grip".into(),
    })
}

/// The SRDF's pairs (if any), then the pairs touching at rest that it does not list.
fn unchecked_pairs(model: &RobotModel, srdf: Option<&Path>) -> Result<Vec<UncheckedPair>> {
    let mut pairs = match srdf {
        Some(srdf) => srdf_pairs(&resolve_asset(srdf), model)?,
        None => Vec::new(),
    };
    for pair in touching_at_rest(model) {
        if !pairs.iter().any(|p| (p.a, p.b) == (pair.a, pair.b)) {
            pairs.push(pair);
        }
    }
    Ok(pairs)
}

impl LoadedRobot {
    /// The link pairs not checked for self-collision that would otherwise be (not
    /// [`LinkAdjacency::adjacent`]), as `a–b (why)`, comma-separated; `None` if there are none.
    pub fn unchecked_report(&self) -> Option<String> {
        let model = &self.model;
        let links = model.links();
        let adjacency = LinkAdjacency::of(model);
        let listed: Vec<String> = self
            .unchecked_pairs
            .iter()
            .filter(|p| !adjacency.adjacent(model, p.a, p.b))
            .map(|p| {
                let why = match p.reason {
                    Unchecked::Srdf => "SRDF",
                    Unchecked::TouchingAtRest => "touching at rest",
                };
                format!("{}–{} ({why})", links[p.a].name, links[p.b].name)
            })
            .collect();
        (!listed.is_empty()).then(|| listed.join(", "))
    }

    /// An upper bound of the distance from the root to the bat's point `from_tip` m from its tip
    /// (m): the joint offsets along the chain to the bat plus that point's offset in the bat link.
    pub fn reach(&self, from_tip: f64) -> f64 {
        let model = &self.model;
        let chain: f64 = model
            .chain_to(self.end_link)
            .iter()
            .rev()
            .map(|&j| model.joints()[j].origin.translation.vector.norm())
            .sum();
        chain + self.bat.point_from_tip(from_tip).norm()
    }

    /// The bat's point `from_tip` m from its tip and its tip, on the bat link of the robot
    /// mounted at `mount`, for inverse kinematics.
    pub fn bat_points(&self, mount: &Isometry3<f64>, from_tip: f64) -> LinkPoints<'_> {
        LinkPoints {
            model: &self.model,
            mount: *mount,
            link: self.end_link,
            points: vec![self.bat.point_from_tip(from_tip), self.bat.tip],
        }
    }
}
