//! Bats: the bat an arm holds, made to measure from its length, mass, barrel radius and balance
//! point ([`BatSpec`], with sourced presets [`BatPreset`]) or modelled by the robot's own URDF
//! ([`BatName::EndLink`]); and the bat as the impact sees it ([`BatModel`]): the bat link's own
//! mass properties (the hands play no part in the ~1 ms collision) and its long axis from knob to
//! tip.
//!
//! A made-to-measure bat is a handle and a barrel, two capsules along +X of its grip frame, in
//! the standard wood bat's proportions (handle from the knob over 0.47/0.84 of the length, barrel
//! over the last 0.39/0.84); its mass, balance point and moments of inertia are its own, not the
//! capsules' (a real bat is denser in the barrel).

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};
use crate::sim::convert::to_pose;
use crate::sim::robot::shape_for;
use crate::sim::urdf::{Geometry, Inertial, Link, Shape, VisualShape};

/// The fraction of a made-to-measure bat's length its handle capsule spans from the knob, and
/// its barrel capsule spans to the tip: the standard bat's 0.47 and 0.39 of 0.84 m.
const HANDLE_SPAN: f64 = 0.47 / 0.84;
const BARREL_SPAN: f64 = 0.39 / 0.84;
/// The standard bat's transverse radius of gyration about its centre of mass as a fraction of its
/// length, and its roll radius of gyration as a fraction of its barrel radius: what a bat of
/// unknown moments is given.
const TRANSVERSE_GYRATION: f64 = 0.238_933_708_815_572_6;
const ROLL_GYRATION: f64 = 0.639_442_607_495_612_2;
/// Wood's colour (linear RGBA).
const WOOD: [f32; 4] = [0.80, 0.62, 0.38, 1.0];

/// A bat made to measure. Lengths in m from the knob, mass in kg.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatSpec {
    /// Knob to tip (m).
    pub length: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Radius of the barrel (m).
    pub barrel_radius: f64,
    /// Distance of the centre of mass from the knob (m).
    pub balance_point: f64,
    /// Radius of the handle (m). Default: the standard bat's proportion, 0.015/0.033 of the
    /// barrel's.
    #[serde(default)]
    pub handle_radius: Option<f64>,
    /// Where the grip (the holding link's frame at `scene.grip`) is, from the knob (m). Default:
    /// the standard bat's proportion, 0.05/0.84 of the length.
    #[serde(default)]
    pub grip_from_knob: Option<f64>,
    /// Moment of inertia about a transverse axis through the centre of mass (kg·m²). Default: the
    /// standard bat's radius of gyration, 0.2389 of the length.
    #[serde(default)]
    pub transverse_moi: Option<f64>,
    /// Moment of inertia about the long axis (kg·m²). Default: the standard bat's radius of
    /// gyration, 0.6395 of the barrel radius.
    #[serde(default)]
    pub roll_moi: Option<f64>,
}

/// Bats with sources, lightest last.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum BatPreset {
    /// An adult wood bat, 33 in (0.84 m) and 32 oz (0.9 kg), balance point 0.561 m from the
    /// knob, barrel radius 0.033 m (2.6 in), 0.187 kg·m² about the 6-in point: the light end of
    /// wood bats (sources in `urdf/arm7.urdf`'s header).
    Standard,
    /// A youth tee-ball bat under the USA Baseball (USABat) standard: 26 in (0.66 m), the longest
    /// tee-ball bat, at the common −10 drop, 16 oz (0.454 kg); barrel 2 5/8 in, the standard's
    /// largest (radius 0.0333 m); balance point in the standard bat's proportion (0.668 of the
    /// length), a shape assumption.
    YouthTeeBall,
    /// A light toy bat for tabletop arms: a blow-moulded polyethylene shell (HDPE, 950 kg/m³,
    /// 1.5 mm wall), 0.30 m long with a 0.02 m barrel and a 0.01 m handle: 0.040 kg from its
    /// surface, balance point 0.18 m (0.6 of the length, the thicker barrel's side).
    Toy,
}

impl BatPreset {
    /// Every preset, heaviest first.
    pub const ALL: [BatPreset; 3] = [BatPreset::Standard, BatPreset::YouthTeeBall, BatPreset::Toy];

    /// Its name in configurations.
    pub fn name(self) -> &'static str {
        match self {
            BatPreset::Standard => "standard",
            BatPreset::YouthTeeBall => "youth_tee_ball",
            BatPreset::Toy => "toy",
        }
    }

    /// The preset whose dimensions `spec` has, if any.
    pub fn of(spec: &BatSpec) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.spec() == *spec)
    }

    /// Its dimensions.
    pub fn spec(self) -> BatSpec {
        match self {
            BatPreset::Standard => BatSpec {
                length: 0.84,
                mass: 0.9,
                barrel_radius: 0.033,
                balance_point: 0.56085,
                handle_radius: Some(0.015),
                grip_from_knob: Some(0.05),
                transverse_moi: Some(0.036254),
                roll_moi: Some(0.00040075),
            },
            BatPreset::YouthTeeBall => BatSpec {
                length: 0.6604,
                mass: 0.4536,
                barrel_radius: 0.0333,
                balance_point: 0.6604 * 0.56085 / 0.84,
                handle_radius: None,
                grip_from_knob: None,
                transverse_moi: None,
                roll_moi: None,
            },
            BatPreset::Toy => BatSpec {
                length: 0.30,
                mass: 0.040,
                barrel_radius: 0.02,
                balance_point: 0.18,
                handle_radius: Some(0.01),
                grip_from_knob: None,
                transverse_moi: None,
                roll_moi: None,
            },
        }
    }
}

/// Which bat the arm swings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BatChoice {
    /// A preset (`"standard"`, `"youth_tee_ball"`, `"toy"`), `"auto"` or `"end_link"`.
    Named(BatName),
    /// A bat made to measure.
    Custom(BatSpec),
}

/// The names `scene.bat` takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BatName {
    /// The heaviest preset the arm holds at rest that suits its size (see
    /// [`crate::sim::holding`]).
    Auto,
    /// [`BatPreset::Standard`].
    Standard,
    /// [`BatPreset::YouthTeeBall`].
    YouthTeeBall,
    /// [`BatPreset::Toy`].
    Toy,
    /// The end link itself is the bat: the URDF models it (its inertial and collision shapes).
    EndLink,
}

impl Default for BatChoice {
    fn default() -> Self {
        BatChoice::Named(BatName::Auto)
    }
}

impl BatChoice {
    /// The bat to attach, or `None` when the end link is the bat or the bat is chosen
    /// automatically.
    pub fn spec(&self) -> Option<BatSpec> {
        match self {
            BatChoice::Named(BatName::Auto) => None,
            BatChoice::Named(BatName::Standard) => Some(BatPreset::Standard.spec()),
            BatChoice::Named(BatName::YouthTeeBall) => Some(BatPreset::YouthTeeBall.spec()),
            BatChoice::Named(BatName::Toy) => Some(BatPreset::Toy.spec()),
            BatChoice::Named(BatName::EndLink) => None,
            BatChoice::Custom(spec) => Some(spec.clone()),
        }
    }

    /// Checks a made-to-measure bat's numbers, naming the bad one relative to the bat.
    pub fn validate(&self) -> Result<()> {
        match self {
            BatChoice::Custom(spec) => spec.validate(),
            BatChoice::Named(_) => Ok(()),
        }
    }

    /// How it reads in reports: its preset's name, `the end link`, or its dimensions.
    pub fn describe(&self) -> String {
        match self {
            BatChoice::Named(BatName::EndLink) => "the end link (the URDF's own bat)".into(),
            BatChoice::Named(BatName::Auto) => "automatic bat".into(),
            BatChoice::Named(name) => {
                let preset = match name {
                    BatName::YouthTeeBall => BatPreset::YouthTeeBall,
                    BatName::Toy => BatPreset::Toy,
                    _ => BatPreset::Standard,
                };
                let s = preset.spec();
                format!("{} ({:.2} m, {:.3} kg)", preset.name(), s.length, s.mass)
            }
            BatChoice::Custom(s) => {
                format!("made to measure ({:.2} m, {:.3} kg)", s.length, s.mass)
            }
        }
    }
}

impl BatSpec {
    /// Checks the numbers, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        check_range("length", self.length, 0.05, 2.0)?;
        check_range("mass", self.mass, 1e-3, 5.0)?;
        check_range("barrel_radius", self.barrel_radius, 1e-3, 0.1 * self.length)?;
        check_range("balance_point", self.balance_point, 0.0, self.length)?;
        if let Some(r) = self.handle_radius {
            check_range("handle_radius", r, 1e-3, self.barrel_radius)?;
        }
        if let Some(g) = self.grip_from_knob {
            check_range("grip_from_knob", g, 0.0, self.length)?;
        }
        if let Some(i) = self.transverse_moi {
            check_range("transverse_moi", i, 1e-9, 10.0)?;
        }
        if let Some(i) = self.roll_moi {
            check_range("roll_moi", i, 1e-12, 10.0)?;
        }
        Ok(())
    }

    /// The handle's radius (m).
    pub fn handle_radius(&self) -> f64 {
        self.handle_radius
            .unwrap_or(self.barrel_radius * 0.015 / 0.033)
    }

    /// Where the grip is from the knob (m).
    pub fn grip_from_knob(&self) -> f64 {
        self.grip_from_knob.unwrap_or(self.length * 0.05 / 0.84)
    }

    /// The bat as a link called `name` in its grip frame (the bat along +X, the knob behind the
    /// origin): its inertial, and the handle and barrel capsules as collisions and visuals.
    pub fn link(&self, name: &str) -> Link {
        let knob = -self.grip_from_knob();
        let along_x = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0);
        let capsule = |from: f64, span: f64, radius: f64| Shape {
            origin: Isometry3::from_parts(Translation3::new(from + span / 2.0, 0.0, 0.0), along_x),
            geometry: Geometry::Capsule {
                radius,
                length: span - 2.0 * radius,
            },
        };
        let handle = capsule(knob, HANDLE_SPAN * self.length, self.handle_radius());
        let barrel_span = BARREL_SPAN * self.length;
        let barrel = capsule(
            knob + self.length - barrel_span,
            barrel_span,
            self.barrel_radius,
        );
        let transverse = self
            .transverse_moi
            .unwrap_or(self.mass * (TRANSVERSE_GYRATION * self.length).powi(2));
        let roll = self
            .roll_moi
            .unwrap_or(self.mass * (ROLL_GYRATION * self.barrel_radius).powi(2));
        Link {
            name: name.into(),
            impossible_inertial: None,
            impossible_tensor: None,
            inertial: Some(Inertial {
                origin: Isometry3::translation(knob + self.balance_point, 0.0, 0.0),
                mass: self.mass,
                inertia: Matrix3::from_diagonal(&Vector3::new(roll, transverse, transverse)),
            }),
            visuals: [&handle, &barrel]
                .into_iter()
                .map(|s| VisualShape {
                    shape: s.clone(),
                    rgba: WOOD,
                })
                .collect(),
            collisions: vec![handle, barrel],
        }
    }
}

/// A bat's mass properties and long axis, in the frame of the link (or body) that carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct BatModel {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass (kg·m², frame axes).
    pub inertia: Matrix3<f64>,
    /// The knob end of the long axis (m).
    pub knob: Vector3<f64>,
    /// The tip end of the long axis (m).
    pub tip: Vector3<f64>,
}

impl BatModel {
    /// The bat that `link` is: its inertial, and the longest extent of its collision shapes as its
    /// axis, the end nearer the link's origin (the grip) as the knob. The message names what is
    /// missing.
    pub fn of(link: &Link) -> std::result::Result<Self, String> {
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
            let (pose, shape) = shape_for(shape, &Isometry3::identity());
            let aabb = shape.compute_aabb(&to_pose(&pose));
            let (mins, maxs) = (aabb.mins, aabb.maxs);
            lo = lo.inf(&Vector3::new(mins.x as f64, mins.y as f64, mins.z as f64));
            hi = hi.sup(&Vector3::new(maxs.x as f64, maxs.y as f64, maxs.z as f64));
        }
        let axis = (hi - lo).imax();
        let centre = (lo + hi) / 2.0;
        let (mut knob, mut tip) = (centre, centre);
        knob[axis] = lo[axis];
        tip[axis] = hi[axis];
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

    /// The same bat in a frame in which its own frame has pose `pose`.
    pub fn placed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        let place = |p: &Vector3<f64>| (pose * Point3::from(*p)).coords;
        Self {
            mass: self.mass,
            com: place(&self.com),
            inertia: r * self.inertia * r.transpose(),
            knob: place(&self.knob),
            tip: place(&self.tip),
        }
    }

    /// The bat's length along its axis (m).
    pub fn length(&self) -> f64 {
        (self.tip - self.knob).norm()
    }

    /// The unit vector from the knob to the tip.
    pub fn axis(&self) -> Vector3<f64> {
        (self.tip - self.knob).normalize()
    }

    /// The point on the axis `from_tip` metres from the tip (the sweet spot, say).
    pub fn point_from_tip(&self, from_tip: f64) -> Vector3<f64> {
        self.tip - self.axis() * from_tip
    }
}
