//! The bat as the impact sees it: the bat link's own mass properties (the hands play no part in
//! the ~1 ms collision) and its long axis from knob to tip.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::sim::convert::to_pose;
use crate::sim::robot::shape_for;
use crate::sim::urdf::Link;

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
