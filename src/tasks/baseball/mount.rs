//! Where the batter stands: the shipped arm at its measured mount, any other arm placed
//! automatically beside the tee where inverse kinematics can put the bat's sweet spot
//! ([`crate::sim::impact::ImpactConfig::sweet_spot_from_tip`]) on the ball with the bat pointing
//! away from the root, as a batter's does at contact.
//!
//! The search tries stances in order of preference, the first that works winning: the root's yaw
//! (the arm's zero pose towards the tee first, then turned by 30° steps either way), its height
//! above the ball (30° of elevation first, as the shipped arm stands, then 15°, 45°, 0°, 60°,
//! −15°) and its distance (from 80 % of the arm's reach inwards). When none works, [`Stance::Failed`]
//! says why: the ball out of reach, the joint limits, or the bat.

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::sim::ik::{LinkPoints, ik_seed};
use crate::sim::loader::LoadedRobot;
use crate::sim::scene::SceneConfig;

/// The largest fraction of the arm's reach at which the automatic mount places the ball, the
/// step by which it comes closer, and the nearest it tries: the shipped arm's own mount is at
/// 0.88 of its reach and 32° up. The reach is an upper bound (joint offsets laid end to end), so
/// a real arm's ball is often nearer.
const AUTO_MOUNT_REACH: f64 = 0.8;
const AUTO_MOUNT_REACH_STEP: f64 = 0.05;
const AUTO_MOUNT_NEAREST: f64 = 0.2;
/// Elevations of the root above the ball tried (deg), in order.
const ELEVATIONS_DEG: [f64; 6] = [30.0, 15.0, 45.0, 0.0, 60.0, -15.0];
/// Turns of the root's yaw from the configured one tried (deg), in order.
const YAW_TURNS_DEG: [f64; 12] = [
    0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 120.0, -120.0, 150.0, -150.0, 180.0,
];

/// Largest distance of the bat's sweet spot or tip from its place at contact for the pose to
/// count as reached (m).
pub const MAX_CONTACT_ERROR: f64 = 0.02;
/// Inverse-kinematics iterations for the contact pose, and restarts from other poses where they
/// stall farther than [`MAX_CONTACT_ERROR`] from it (a pose within it is kept, not polished).
pub const CONTACT_ITERATIONS: usize = 600;
/// See [`CONTACT_ITERATIONS`].
pub const CONTACT_RESTARTS: usize = 20;
/// Restarts per stance while searching (the chosen stance is solved again with
/// [`CONTACT_RESTARTS`] by the demonstration).
const SEARCH_RESTARTS: usize = 4;

/// Whether [`SceneConfig::auto_mount`] applies to `robot`: as set, or by default when the robot's
/// driven joints are not the shipped arm's (whose measured mount `mount_position` is, and whose
/// demonstration the arm could not use anyway).
pub fn mounts_automatically(scene: &SceneConfig, robot: &LoadedRobot) -> bool {
    scene
        .auto_mount
        .unwrap_or_else(|| !robot.model.is_shipped_arm())
}

/// What the stance search found.
#[derive(Clone, Debug, PartialEq)]
pub enum Stance {
    /// The configured mount (the arm does not mount automatically).
    Configured,
    /// A stance where the bat reaches the ball.
    Found {
        /// The root's position (m).
        position: [f64; 3],
        /// The root's yaw (deg).
        yaw_deg: f64,
        /// The IK error at contact (m).
        error_m: f64,
        /// Stances tried.
        tried: usize,
        /// Where a search for another stance goes on ([`search_from`]): the first stance of the
        /// next root yaw and elevation (nearer stances at this one fail alike).
        next: usize,
    },
    /// None of the stances tried: why, and what to change.
    Failed(String),
}

/// One stance of the search: the root's yaw, elevation and distance.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    yaw_deg: f64,
    elevation_deg: f64,
    fraction: f64,
}

impl Candidate {
    /// `scene` with the root placed at this stance: beside the tee on the +Y side (turned with
    /// the yaw), `fraction` of `reach` from the ball, `elevation` above it.
    fn scene(&self, scene: &SceneConfig, base_yaw_deg: f64, reach: f64) -> SceneConfig {
        let ball = scene.ball_rest();
        let d = self.fraction * reach;
        let e = self.elevation_deg.to_radians();
        // The side of the tee the root stands on turns with the yaw (the default, −90°, puts it
        // on +Y, its zero pose pointing at the tee).
        let side = (self.yaw_deg - base_yaw_deg).to_radians();
        let mut placed = scene.clone();
        placed.mount_position = [
            ball.x - d * e.cos() * side.sin(),
            ball.y + d * e.cos() * side.cos(),
            ball.z + d * e.sin(),
        ];
        placed.mount_yaw_deg = self.yaw_deg;
        placed
    }
}

/// The IK error (m) of the contact pose of `robot` mounted as `scene` says: the sweet spot on the
/// ball, the tip radially outwards from the root; `limits` false solves without joint limits.
fn contact_error(scene: &SceneConfig, robot: &LoadedRobot, restarts: usize, limits: bool) -> f64 {
    let sweet_spot = scene.impact.sweet_spot_from_tip;
    let ball = scene.ball_rest();
    let mount = scene.mount();
    let root = mount.translation.vector;
    let outwards = Vector3::new(ball.x - root.x, ball.y - root.y, 0.0)
        .try_normalize(1e-9)
        .unwrap_or_else(Vector3::x);
    let targets = [ball, ball + outwards * sweet_spot];
    let points = robot.bat_points(&mount, sweet_spot);
    let free;
    let points: &LinkPoints<'_> = if limits {
        &points
    } else {
        free = points.without_limits();
        &free
    };
    let mut q = ik_seed(&robot.model);
    points.solve_with_restarts(
        &mut q,
        &targets,
        CONTACT_ITERATIONS,
        restarts,
        MAX_CONTACT_ERROR,
    )
}

/// Searches a stance for `robot` (see the module's documentation); [`Stance::Configured`] when it
/// does not mount automatically.
pub fn search(scene: &SceneConfig, robot: &LoadedRobot) -> Stance {
    search_from(scene, robot, 0)
}

/// [`search`] from the `skip`-th stance of the order of preference on (a [`Stance::Found`]'s
/// `next`), for another stance when the one found yields no swing.
pub fn search_from(scene: &SceneConfig, robot: &LoadedRobot, skip: usize) -> Stance {
    if !mounts_automatically(scene, robot) {
        return Stance::Configured;
    }
    let reach = robot.reach(scene.impact.sweet_spot_from_tip);
    let steps = ((AUTO_MOUNT_REACH - AUTO_MOUNT_NEAREST) / AUTO_MOUNT_REACH_STEP).round() as usize;
    let candidates: Vec<Candidate> = YAW_TURNS_DEG
        .iter()
        .flat_map(|turn| {
            ELEVATIONS_DEG.iter().flat_map(move |&elevation_deg| {
                (0..=steps).map(move |k| Candidate {
                    yaw_deg: scene.mount_yaw_deg + turn,
                    elevation_deg,
                    fraction: AUTO_MOUNT_REACH - k as f64 * AUTO_MOUNT_REACH_STEP,
                })
            })
        })
        .collect();
    // In parallel, a batch at a time; the first success in the order of preference wins, so
    // the result does not depend on the thread count.
    let batch = 2 * rayon::current_num_threads().max(1);
    let per_group = steps + 1;
    let mut best = f64::INFINITY;
    let rest = candidates.get(skip..).unwrap_or_default();
    for (b, chunk) in rest.chunks(batch).enumerate() {
        let errors: Vec<f64> = chunk
            .par_iter()
            .map(|c| {
                contact_error(
                    &c.scene(scene, scene.mount_yaw_deg, reach),
                    robot,
                    SEARCH_RESTARTS,
                    true,
                )
            })
            .collect();
        for (k, (c, &error)) in chunk.iter().zip(&errors).enumerate() {
            best = best.min(error);
            if error <= MAX_CONTACT_ERROR {
                let placed = c.scene(scene, scene.mount_yaw_deg, reach);
                let index = skip + b * batch + k;
                return Stance::Found {
                    position: placed.mount_position,
                    yaw_deg: placed.mount_yaw_deg,
                    error_m: error,
                    tried: b * batch + k + 1,
                    next: (index / per_group + 1) * per_group,
                };
            }
        }
    }
    Stance::Failed(why_no_stance(scene, robot, reach, best, rest.len()))
}

/// Why no stance worked: tried again at the preferred stance without joint limits, and with the
/// bat's tip free (the sweet spot alone on the ball).
fn why_no_stance(
    scene: &SceneConfig,
    robot: &LoadedRobot,
    reach: f64,
    best: f64,
    tried: usize,
) -> String {
    let preferred = Candidate {
        yaw_deg: scene.mount_yaw_deg,
        elevation_deg: ELEVATIONS_DEG[0],
        fraction: AUTO_MOUNT_NEAREST,
    }
    .scene(scene, scene.mount_yaw_deg, reach);
    let unlimited = contact_error(&preferred, robot, SEARCH_RESTARTS, false);
    let tried = format!(
        "{tried} stances (the root at 0.2–0.8 of the arm's {reach:.2} m reach from the ball, 15° below to 60° above it, 12 yaws) left the bat's sweet spot at best {best:.3} m from the ball"
    );
    if unlimited <= MAX_CONTACT_ERROR {
        return format!(
            "{tried}; without joint limits it reaches it ({unlimited:.3} m): the limits forbid the contact pose (widen them, or set scene.mount_position and scene.auto_mount false)"
        );
    }
    format!(
        "{tried}, {unlimited:.3} m even without joint limits: the arm cannot hold the bat's {:.2} m along the ball's radius from its root (choose another end link with --end-link, a shorter bat with scene.bat, or a mount of your own with scene.mount_position)",
        robot.bat.length()
    )
}

/// `scene` with the mount of `stance` (unchanged unless one was found).
pub fn placed(scene: &SceneConfig, stance: &Stance) -> SceneConfig {
    let mut placed = scene.clone();
    if let Stance::Found {
        position, yaw_deg, ..
    } = stance
    {
        placed.mount_position = *position;
        placed.mount_yaw_deg = *yaw_deg;
    }
    placed
}

/// `scene` with `robot` mounted: as configured, or at the stance [`search`] finds; an error
/// naming `mount_position` with the reason when there is none.
pub fn stand(scene: &SceneConfig, robot: &LoadedRobot) -> Result<SceneConfig> {
    match search(scene, robot) {
        Stance::Failed(why) => Err(Error::invalid(
            "mount_position",
            format!("no stance puts the bat on the ball: {why}"),
        )),
        stance => Ok(placed(scene, &stance)),
    }
}
