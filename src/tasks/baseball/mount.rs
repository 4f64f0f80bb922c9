//! Where the batter stands: the shipped arm at its measured mount, any other arm placed
//! automatically beside the tee where inverse kinematics can put the bat's sweet spot
//! ([`crate::sim::impact::ImpactConfig::sweet_spot_from_tip`]) on the ball.

use nalgebra::Vector3;

use crate::sim::ik::ik_seed;
use crate::sim::loader::LoadedRobot;
use crate::sim::scene::SceneConfig;

/// The driven joints of the shipped arm (`urdf/arm7_bat.urdf`), root to bat: the arm whose
/// measured mount and demonstration are the defaults.
pub const SHIPPED_ARM_JOINTS: [&str; 7] = [
    "shoulder_yaw",
    "shoulder_pitch",
    "shoulder_roll",
    "elbow",
    "wrist_roll",
    "wrist_pitch",
    "wrist_yaw",
];

/// The largest fraction of the arm's reach at which the automatic mount places the ball, the
/// step by which it comes closer until the bat can be placed on the ball, the nearest it tries,
/// and the elevation of the root above the ball (rad): the shipped arm's own mount is at 0.88 of
/// its reach and 32° up. The reach is an upper bound (joint offsets laid end to end), so a real
/// arm's ball is often nearer.
const AUTO_MOUNT_REACH: f64 = 0.8;
const AUTO_MOUNT_REACH_STEP: f64 = 0.05;
const AUTO_MOUNT_NEAREST: f64 = 0.2;
const AUTO_MOUNT_ELEVATION: f64 = std::f64::consts::PI / 6.0;

/// Largest distance of the bat's sweet spot or tip from its place at contact for the pose to
/// count as reached (m).
pub const MAX_CONTACT_ERROR: f64 = 0.02;
/// Inverse-kinematics iterations for the contact pose, and restarts from other poses where they
/// stall farther than [`MAX_CONTACT_ERROR`] from it (a pose within it is kept, not polished).
pub const CONTACT_ITERATIONS: usize = 600;
/// See [`CONTACT_ITERATIONS`].
pub const CONTACT_RESTARTS: usize = 20;

/// Whether [`SceneConfig::auto_mount`] applies to `robot`: as set, or by default when the robot's
/// driven joints are not the shipped arm's (whose measured mount `mount_position` is, and whose
/// demonstration the arm could not use anyway).
pub fn mounts_automatically(scene: &SceneConfig, robot: &LoadedRobot) -> bool {
    scene
        .auto_mount
        .unwrap_or_else(|| robot.model.actuated_joint_names() != SHIPPED_ARM_JOINTS)
}

/// `scene` with `mount_position` placed for `robot` when it mounts automatically (unchanged
/// otherwise): beside the tee on the +Y side, 30° above the ball, from 80 % of the arm's reach
/// inwards in 5 % steps to the first stance where the sweet spot can be put on the ball with the
/// bat pointing away from the root (the demonstration's contact pose); the farthest if none can.
pub fn placed_for(scene: &SceneConfig, robot: &LoadedRobot) -> SceneConfig {
    let mut placed = scene.clone();
    if !mounts_automatically(scene, robot) {
        return placed;
    }
    let sweet_spot = scene.impact.sweet_spot_from_tip;
    let reach = robot.reach(sweet_spot);
    let ball = scene.ball_rest();
    let place = |fraction: f64| {
        let d = fraction * reach;
        [
            ball.x,
            ball.y + d * AUTO_MOUNT_ELEVATION.cos(),
            ball.z + d * AUTO_MOUNT_ELEVATION.sin(),
        ]
    };
    let steps = ((AUTO_MOUNT_REACH - AUTO_MOUNT_NEAREST) / AUTO_MOUNT_REACH_STEP).round() as usize;
    placed.mount_position = (0..=steps)
        .map(|k| place(AUTO_MOUNT_REACH - k as f64 * AUTO_MOUNT_REACH_STEP))
        .find(|&position| {
            let mut trial = scene.clone();
            trial.mount_position = position;
            let mount = trial.mount();
            let root = mount.translation.vector;
            let outwards = Vector3::new(ball.x - root.x, ball.y - root.y, 0.0).normalize();
            let targets = [ball, ball + outwards * sweet_spot];
            let mut q = ik_seed(&robot.model);
            let error = robot.bat_points(&mount, sweet_spot).solve_with_restarts(
                &mut q,
                &targets,
                CONTACT_ITERATIONS,
                CONTACT_RESTARTS,
                MAX_CONTACT_ERROR,
            );
            error <= MAX_CONTACT_ERROR
        })
        .unwrap_or_else(|| place(AUTO_MOUNT_REACH));
    placed
}
