//! Strikes: a swing that hits its own body, the ground or the tee before the ball.
//!
//! Every physics step before the impact, the robot's collision shapes are tested against each
//! other and against the ground and the tee (parry3d intersection tests at the bodies' poses):
//! - **self**: every pair of links not joined directly by a joint (the bat counts as a link; the
//!   torso and head are the root link's shapes), except the pairs an SRDF disables and those
//!   touching in the rest pose ([`crate::sim::srdf`]);
//! - **ground**: any moving link against the ground plane z = 0;
//! - **tee**: any moving link against the tee's post.
//!
//! Each pair is tested exactly only when the two shapes' axis-aligned bounding boxes overlap.
//!
//! The robot's shapes take no part in Rapier's contact solver: a strike ends the swing as a
//! failure (the ball is not hit), so what would happen after it is never simulated.

use nalgebra::Isometry3;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::query;
use parry3d::shape::SharedShape;
use serde::{Deserialize, Serialize};

use crate::sim::convert::to_pose;
use crate::sim::model::RobotModel;
use crate::sim::robot::{BodyGroups, RobotShape};
use crate::sim::srdf::UncheckedPair;
use crate::sim::urdf::JointKind;

/// What a swing struck before the ball.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrikeKind {
    /// Two non-adjacent links of the robot (or the bat and the body).
    SelfCollision,
    /// A link and the ground.
    GroundStrike,
    /// A link and the tee.
    TeeStrike,
}

impl StrikeKind {
    /// Its name in summaries, e.g. `tee_strike`.
    pub fn name(self) -> &'static str {
        match self {
            StrikeKind::SelfCollision => "self_collision",
            StrikeKind::GroundStrike => "ground_strike",
            StrikeKind::TeeStrike => "tee_strike",
        }
    }
}

/// A strike: what and which links.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Strike {
    /// What was struck.
    pub kind: StrikeKind,
    /// The links involved, e.g. `bat` and `torso`, or `bat` and `ground`.
    pub between: [String; 2],
}

/// A fixed obstacle of the scene.
#[derive(Clone)]
pub struct Obstacle {
    /// Its name in reports.
    pub name: &'static str,
    /// What striking it is.
    pub kind: StrikeKind,
    /// World pose.
    pub pose: Isometry3<f64>,
    /// Shape.
    pub shape: SharedShape,
}

/// Which links are never tested against each other for self-contact: a link and itself, links
/// joined directly by a joint, links with shapes on one rigid body; a link on a prismatic joint (a finger)
/// counts as part of its parent, since fingers touch what the hand holds by design.
pub struct LinkAdjacency {
    /// Per link: the link it counts as (itself, or the nearest ancestor not on a prismatic joint).
    group: Vec<usize>,
    /// Per link with collision shapes: its rigid body.
    body: Vec<Option<usize>>,
}

impl LinkAdjacency {
    /// The adjacency of `model`'s links.
    pub fn of(model: &RobotModel) -> Self {
        let group = (0..model.links().len())
            .map(|mut l| {
                while let Some(j) = model.parent_joint(l) {
                    if model.joints()[j].kind != JointKind::Prismatic {
                        break;
                    }
                    l = model.joints()[j].parent;
                }
                l
            })
            .collect();
        let body = BodyGroups::of(model)
            .link_in_body
            .iter()
            .zip(model.links())
            .map(|((b, _), link)| (!link.collisions.is_empty()).then_some(*b))
            .collect();
        Self { group, body }
    }

    /// Whether links `a` and `b` of `model` are never tested against each other.
    pub fn adjacent(&self, model: &RobotModel, a: usize, b: usize) -> bool {
        let (a, b) = (self.group[a], self.group[b]);
        a == b
            || (self.body[a].is_some() && self.body[a] == self.body[b])
            || model
                .joints()
                .iter()
                .any(|j| (j.parent == a && j.child == b) || (j.parent == b && j.child == a))
    }
}

/// Tests a robot's shapes against each other and the scene's obstacles.
#[derive(Clone)]
pub struct StrikeDetector {
    /// Pairs of indices into the robot's shapes that must not touch.
    self_pairs: Vec<(usize, usize)>,
    /// Indices of the shapes of moving links (tested against the obstacles).
    moving: Vec<usize>,
    obstacles: Vec<Obstacle>,
    /// Each obstacle's bounding box (world).
    obstacle_boxes: Vec<Aabb>,
}

impl StrikeDetector {
    /// The detector for `shapes` of `model` (one per collision shape, with its link and body)
    /// and the scene's `obstacles`; the link pairs `unchecked` are not tested against each other.
    pub fn new(
        model: &RobotModel,
        shapes: &[RobotShape],
        obstacles: Vec<Obstacle>,
        unchecked: &[UncheckedPair],
    ) -> Self {
        let adjacency = LinkAdjacency::of(model);
        let mut self_pairs = Vec::new();
        for i in 0..shapes.len() {
            for k in (i + 1)..shapes.len() {
                let (a, b) = (&shapes[i], &shapes[k]);
                let (la, lb) = (a.link.min(b.link), a.link.max(b.link));
                let skipped = unchecked.iter().any(|p| p.a == la && p.b == lb);
                if a.body != b.body && !adjacency.adjacent(model, a.link, b.link) && !skipped {
                    self_pairs.push((i, k));
                }
            }
        }
        let moving = (0..shapes.len()).filter(|&i| shapes[i].body != 0).collect();
        let obstacle_boxes = obstacles
            .iter()
            .map(|o| o.shape.compute_aabb(&to_pose(&o.pose)))
            .collect();
        Self {
            self_pairs,
            moving,
            obstacles,
            obstacle_boxes,
        }
    }

    /// Number of shape pairs tested per check.
    pub fn pair_count(&self) -> usize {
        self.self_pairs.len() + self.moving.len() * self.obstacles.len()
    }

    /// The first strike among `shapes` whose bodies are at `body_poses` (world), if any.
    pub fn check(
        &self,
        model: &RobotModel,
        shapes: &[RobotShape],
        body_poses: &[Isometry3<f64>],
    ) -> Option<Strike> {
        let placed: Vec<_> = shapes
            .iter()
            .map(|s| to_pose(&(body_poses[s.body] * s.in_body)))
            .collect();
        let boxes: Vec<Aabb> = shapes
            .iter()
            .zip(&placed)
            .map(|(s, p)| s.shape.compute_aabb(p))
            .collect();
        let touching = |p1, s1: &SharedShape, p2, s2: &SharedShape| {
            query::intersection_test(&p1, s1.as_ref(), &p2, s2.as_ref())
                .map(|i| i.intersecting)
                .unwrap_or(false)
        };
        let name = |i: usize| model.links()[shapes[i].link].name.clone();
        for &(i, k) in &self.self_pairs {
            if boxes[i].intersects(&boxes[k])
                && touching(placed[i], &shapes[i].shape, placed[k], &shapes[k].shape)
            {
                return Some(Strike {
                    kind: StrikeKind::SelfCollision,
                    between: [name(i), name(k)],
                });
            }
        }
        for (obstacle, bounds) in self.obstacles.iter().zip(&self.obstacle_boxes) {
            let pose = to_pose(&obstacle.pose);
            for &i in &self.moving {
                if boxes[i].intersects(bounds)
                    && touching(placed[i], &shapes[i].shape, pose, &obstacle.shape)
                {
                    return Some(Strike {
                        kind: obstacle.kind,
                        between: [name(i), obstacle.name.to_string()],
                    });
                }
            }
        }
        None
    }
}
