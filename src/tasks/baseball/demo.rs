//! A demonstration for any arm: the bat's sweet spot (the impact model's, 0.15 m from the tip by
//! default) and tip follow a batter's arc, a horizontal circle at the ball's height about the point below the arm's root,
//! the bat held radially, through the ball at the arc's fastest point, moving towards centre
//! field; inverse kinematics (damped least squares on the two points, joint limits enforced)
//! turns the path into joint trajectories at 500 Hz.
//!
//! The arc sweeps 100° of wind-up and 60° of follow-through with a minimum-jerk profile over
//! 0.8 s, slowed down uniformly for an arm whose joints that would drive past half their speed
//! limits ([`DEMO_MAX_SPEED_RATIO`]). Candidate arcs a little inside and outside the ball (radius offsets of 0, ±2, ±4 cm)
//! are simulated and the first that makes contact is kept.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::dmp::{Demonstration, fit_weights};
use crate::error::{Error, Result, Within};
use crate::sim::ik::ik_seed;
use crate::sim::loader::LoadedRobot;
use crate::sim::model::RobotModel;
use crate::tasks::baseball::mount::{
    self, CONTACT_ITERATIONS, CONTACT_RESTARTS, MAX_CONTACT_ERROR,
};
use crate::tasks::baseball::run_swing;
use crate::tasks::baseball::swing::{SwingConfig, SwingSetup};

/// The swing's duration (s).
pub const DEMO_DURATION_S: f64 = 0.8;
/// Samples per second.
pub const DEMO_RATE_HZ: f64 = 500.0;
/// Wind-up and follow-through of the arc (rad).
const WIND_UP: f64 = 100.0 * PI / 180.0;
const FOLLOW_THROUGH: f64 = 60.0 * PI / 180.0;

/// A generated demonstration and what its check found.
#[derive(Clone, Debug)]
pub struct GeneratedDemo {
    /// The demonstration.
    pub demo: Demonstration,
    /// Radius offset of the chosen arc from the ball (m).
    pub offset_m: f64,
    /// Largest IK error of the sweet spot and tip at contact (m).
    pub contact_error_m: f64,
    /// Its duration (s): [`DEMO_DURATION_S`], or longer for joints too slow for it.
    pub duration_s: f64,
    /// Whether its swing hits the ball.
    pub contact: bool,
    /// Its swing's flight distance (m).
    pub distance_m: f64,
    /// Where the arm's root was mounted for it (m).
    pub mount_position: [f64; 3],
    /// Whether [`Self::mount_position`] was placed automatically
    /// ([`crate::sim::scene::SceneConfig::auto_mount`]).
    pub auto_mount: bool,
    /// The arm's reach bound (m), [`LoadedRobot::reach`].
    pub reach_m: f64,
}

/// The largest fraction of any joint's speed limit a generated demonstration asks for: the
/// shipped arm's hand-made demonstration peaks at 0.44, and under Hill's curve a joint at half its
/// limit still has a sixth of its torque. A faster path is slowed down uniformly to it.
pub const DEMO_MAX_SPEED_RATIO: f64 = 0.5;

/// The largest |q̇|/q̇_max of joint positions sampled at [`DEMO_RATE_HZ`] (finite differences).
fn peak_speed_ratio(model: &RobotModel, positions: &[Vec<f64>]) -> f64 {
    let limits: Vec<f64> = model
        .actuated_joints()
        .iter()
        .map(|&j| model.joints()[j].velocity)
        .collect();
    positions
        .windows(2)
        .flat_map(|w| {
            w[0].iter()
                .zip(&w[1])
                .zip(&limits)
                .map(|((a, b), limit)| (b - a).abs() * DEMO_RATE_HZ / limit)
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// Minimum-jerk progress 10u³ − 15u⁴ + 6u⁵.
fn min_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

/// The joint trajectory of an arc `offset` m outside the ball (negative: inside), and the IK
/// error at contact.
fn arc_trajectory(
    scene: &crate::sim::scene::SceneConfig,
    robot: &LoadedRobot,
    joint_names: &[String],
    offset: f64,
) -> Result<(Demonstration, f64)> {
    let model = &robot.model;
    let mount = scene.mount();
    let sweet_spot = scene.impact.sweet_spot_from_tip;
    let bat = robot.bat_points(&mount, sweet_spot);
    let ball = scene.ball_rest();
    let root = mount.translation.vector;
    let centre = Vector3::new(root.x, root.y, ball.z);
    let to_ball = ball - centre;
    let radius = to_ball.xy().norm() + offset;
    if radius < 0.1 {
        return Err(Error::invalid(
            "scene.mount_position",
            "puts the arm's root above the ball: nothing to swing around",
        ));
    }
    let phi_ball = to_ball.y.atan2(to_ball.x);
    // Towards centre field (+X) at contact.
    let tangent = Vector3::new(-phi_ball.sin(), phi_ball.cos(), 0.0);
    let sign = if tangent.x >= 0.0 { 1.0 } else { -1.0 };
    // The progress at which the arc passes the ball.
    let total = WIND_UP + FOLLOW_THROUGH;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if min_jerk(mid) * total < WIND_UP {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let u_contact = 0.5 * (lo + hi);
    let samples = (DEMO_DURATION_S * DEMO_RATE_HZ).round() as usize + 1;
    let at = |phi: f64, r: f64| centre + Vector3::new(r * phi.cos(), r * phi.sin(), 0.0);
    let mut q = ik_seed(model);
    let contact_sample = (u_contact * (samples - 1) as f64).round() as usize;
    let targets: Vec<[Vector3<f64>; 2]> = (0..samples)
        .map(|i| {
            let u = i as f64 / (samples - 1) as f64;
            let phi = phi_ball + sign * (min_jerk(u) * total - WIND_UP);
            [at(phi, radius), at(phi, radius + sweet_spot)]
        })
        .collect();
    // Contact first (the bat in front of the arm, where the pose is unambiguous), then outwards
    // to the wind-up and the follow-through, each sample warm-started from its neighbour.
    let mut positions = vec![Vec::new(); samples];
    let contact_error = bat.solve_with_restarts(
        &mut q,
        &targets[contact_sample],
        CONTACT_ITERATIONS,
        CONTACT_RESTARTS,
        MAX_CONTACT_ERROR,
    );
    positions[contact_sample] = q.clone();
    for i in (0..contact_sample).rev() {
        let mut qi = positions[i + 1].clone();
        bat.solve(&mut qi, &targets[i], 30);
        positions[i] = qi;
    }
    for i in contact_sample + 1..samples {
        let mut qi = positions[i - 1].clone();
        bat.solve(&mut qi, &targets[i], 30);
        positions[i] = qi;
    }
    // A slow arm (an industrial arm's joints turn at 2–3 rad/s) gets the same path, slower.
    let stretch = (peak_speed_ratio(model, &positions) / DEMO_MAX_SPEED_RATIO).max(1.0);
    let duration = DEMO_DURATION_S * stretch;
    let time_s: Vec<f64> = (0..samples)
        .map(|i| i as f64 / DEMO_RATE_HZ * stretch)
        .collect();
    Ok((
        Demonstration {
            description: format!(
                "Generated by `nac-sim demo` for {}: the sweet spot on a horizontal arc of radius {radius:.3} m about the point below the root at the ball's height, bat radial, minimum-jerk over {duration:.3} s (100° wind-up, 60° follow-through), damped-least-squares IK, {:.1} Hz.",
                model.name(),
                DEMO_RATE_HZ / stretch
            ),
            joint_names: joint_names.to_vec(),
            time_s,
            positions_rad: positions,
        },
        contact_error,
    ))
}

/// Loads the arm of `config` (once), places its mount and [`generate`]s its demonstration.
pub fn load_and_generate(config: &SwingConfig) -> Result<GeneratedDemo> {
    config.validate()?;
    let robot = config.scene.load_robot().within("scene")?;
    let mut config = config.clone();
    config.scene = mount::placed_for(&config.scene, &robot);
    generate(&config, &robot)
}

/// Generates a demonstration for `robot` mounted as `config` says and checks it in simulation:
/// the first of the candidate arcs whose swing hits the ball, else the one that came closest
/// (contact false).
pub fn generate(config: &SwingConfig, robot: &LoadedRobot) -> Result<GeneratedDemo> {
    let auto_mount = mount::mounts_automatically(&config.scene, robot);
    let joint_names = robot.model.actuated_joint_names();
    let mut best: Option<GeneratedDemo> = None;
    for offset in [0.0, -0.02, 0.02, -0.04, 0.04] {
        let (demo, contact_error) = arc_trajectory(&config.scene, robot, &joint_names, offset)?;
        if contact_error > MAX_CONTACT_ERROR {
            continue;
        }
        let dmp = fit_weights(&demo, config.dmp.clone())?;
        let setup = SwingSetup::with_dmp(config.clone(), robot.clone(), joint_names.clone(), dmp)?;
        let result = run_swing(&setup, &setup.dmp.param_vector(), false)?;
        let candidate = GeneratedDemo {
            duration_s: demo.time_s.last().copied().unwrap_or(0.0),
            demo,
            offset_m: offset,
            contact_error_m: contact_error,
            contact: result.outcome.contact,
            distance_m: result.outcome.flight_distance_m,
            mount_position: config.scene.mount_position,
            auto_mount,
            reach_m: robot.reach(config.scene.impact.sweet_spot_from_tip),
        };
        if candidate.contact {
            return Ok(candidate);
        }
        if best.is_none() {
            best = Some(candidate);
        }
    }
    best.ok_or_else(|| {
        Error::invalid(
            "scene.mount_position",
            format!(
                "the ball at {:?} m is out of the arm's reach (no arc within {MAX_CONTACT_ERROR} m): move the mount",
                config.scene.ball_rest().as_slice()
            ),
        )
    })
}
