//! A demonstration for any arm: the bat's sweet spot (0.15 m from the tip) and tip follow a
//! batter's arc, a horizontal circle at the ball's height about the point below the arm's root,
//! the bat held radially, through the ball at the arc's fastest point, moving towards centre
//! field; inverse kinematics (damped least squares on the two points, joint limits enforced)
//! turns the path into joint trajectories at 500 Hz.
//!
//! The arc sweeps 100° of wind-up and 60° of follow-through with a minimum-jerk profile over
//! 0.8 s. Candidate arcs a little inside and outside the ball (radius offsets of 0, ±2, ±4 cm)
//! are simulated and the first that makes contact is kept.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector, Point3, Vector3};

use crate::dmp::{Demonstration, fit_weights};
use crate::error::{Error, Result};
use crate::sim::scene::LoadedRobot;
use crate::sim::urdf::RobotModel;
use crate::tasks::baseball::run_swing;
use crate::tasks::baseball::swing::{SwingConfig, SwingSetup};

/// The swing's duration (s).
pub const DEMO_DURATION_S: f64 = 0.8;
/// Samples per second.
pub const DEMO_RATE_HZ: f64 = 500.0;
/// Wind-up and follow-through of the arc (rad).
const WIND_UP: f64 = 100.0 * PI / 180.0;
const FOLLOW_THROUGH: f64 = 60.0 * PI / 180.0;
/// The sweet spot's distance from the tip (m).
const SWEET_SPOT_FROM_TIP: f64 = 0.15;
/// Largest tracking error of the two points at the contact sample (m).
const MAX_CONTACT_ERROR: f64 = 0.02;

/// A generated demonstration and what its check found.
#[derive(Clone, Debug)]
pub struct GeneratedDemo {
    /// The demonstration.
    pub demo: Demonstration,
    /// Radius offset of the chosen arc from the ball (m).
    pub offset_m: f64,
    /// Largest IK error of the sweet spot and tip at contact (m).
    pub contact_error_m: f64,
    /// Whether its swing hits the ball.
    pub contact: bool,
    /// Its swing's flight distance (m).
    pub distance_m: f64,
}

/// Minimum-jerk progress 10u³ − 15u⁴ + 6u⁵.
fn min_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

/// Sweet spot and tip of the bat (world) for joint angles `q` of the driven joints.
fn bat_points(
    model: &RobotModel,
    robot: &LoadedRobot,
    mount: &nalgebra::Isometry3<f64>,
    q: &[f64],
) -> (Vector3<f64>, Vector3<f64>) {
    let pose = mount * model.link_poses(q)[robot.end_link];
    let (knob, tip) = (robot.bat.knob, robot.bat.tip);
    let axis = (tip - knob).normalize();
    let sweet = tip - axis * SWEET_SPOT_FROM_TIP;
    (
        (pose * Point3::from(sweet)).coords,
        (pose * Point3::from(tip)).coords,
    )
}

/// Damped-least-squares IK for both points from `q`, within the joint limits.
fn solve_ik(
    model: &RobotModel,
    robot: &LoadedRobot,
    mount: &nalgebra::Isometry3<f64>,
    limits: &[(f64, f64)],
    q: &mut [f64],
    targets: (Vector3<f64>, Vector3<f64>),
    iterations: usize,
) -> f64 {
    let n = q.len();
    let lambda2 = 0.03f64.powi(2);
    let mut error = f64::INFINITY;
    for _ in 0..iterations {
        let (s, t) = bat_points(model, robot, mount, q);
        let e = DVector::from_iterator(
            6,
            (targets.0 - s)
                .iter()
                .chain((targets.1 - t).iter())
                .copied(),
        );
        error = (targets.0 - s).norm().max((targets.1 - t).norm());
        if error < 1e-5 {
            break;
        }
        let mut jac = DMatrix::zeros(6, n);
        let h = 1e-6;
        for k in 0..n {
            let saved = q[k];
            q[k] = saved + h;
            let (s2, t2) = bat_points(model, robot, mount, q);
            q[k] = saved;
            for r in 0..3 {
                jac[(r, k)] = (s2[r] - s[r]) / h;
                jac[(r + 3, k)] = (t2[r] - t[r]) / h;
            }
        }
        let jjt = &jac * jac.transpose() + DMatrix::identity(6, 6) * lambda2;
        let Some(inv) = jjt.try_inverse() else {
            break;
        };
        let dq = jac.transpose() * inv * e;
        let scale = (0.2 / dq.amax()).min(1.0);
        for k in 0..n {
            q[k] = (q[k] + scale * dq[k]).clamp(limits[k].0, limits[k].1);
        }
    }
    error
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
    let joints = model.actuated_joints();
    let limits: Vec<(f64, f64)> = joints
        .iter()
        .map(|&j| (model.joints[j].lower, model.joints[j].upper))
        .collect();
    let samples = (DEMO_DURATION_S * DEMO_RATE_HZ).round() as usize + 1;
    let at = |phi: f64, r: f64| centre + Vector3::new(r * phi.cos(), r * phi.sin(), 0.0);
    let mut q: Vec<f64> = limits.iter().map(|(l, u)| 0.0f64.clamp(*l, *u)).collect();
    let contact_sample = (u_contact * (samples - 1) as f64).round() as usize;
    let targets: Vec<(Vector3<f64>, Vector3<f64>)> = (0..samples)
        .map(|i| {
            let u = i as f64 / (samples - 1) as f64;
            let phi = phi_ball + sign * (min_jerk(u) * total - WIND_UP);
            (at(phi, radius), at(phi, radius + SWEET_SPOT_FROM_TIP))
        })
        .collect();
    // Contact first (the bat in front of the arm, where the pose is unambiguous), then outwards
    // to the wind-up and the follow-through, each sample warm-started from its neighbour.
    let mut positions = vec![Vec::new(); samples];
    let contact_error = solve_ik(
        model,
        robot,
        &mount,
        &limits,
        &mut q,
        targets[contact_sample],
        600,
    );
    positions[contact_sample] = q.clone();
    for i in (0..contact_sample).rev() {
        let mut qi = positions[i + 1].clone();
        solve_ik(model, robot, &mount, &limits, &mut qi, targets[i], 30);
        positions[i] = qi;
    }
    for i in contact_sample + 1..samples {
        let mut qi = positions[i - 1].clone();
        solve_ik(model, robot, &mount, &limits, &mut qi, targets[i], 30);
        positions[i] = qi;
    }
    let time_s: Vec<f64> = (0..samples).map(|i| i as f64 / DEMO_RATE_HZ).collect();
    Ok((
        Demonstration {
            description: format!(
                "Generated by `nac-sim demo` for {}: the sweet spot on a horizontal arc of radius {radius:.3} m about the point below the root at the ball's height, bat radial, minimum-jerk over {DEMO_DURATION_S} s (100° wind-up, 60° follow-through), damped-least-squares IK, {DEMO_RATE_HZ} Hz.",
                model.name
            ),
            joint_names: joint_names.to_vec(),
            time_s,
            positions_rad: positions,
        },
        contact_error,
    ))
}

/// Generates a demonstration for the arm of `config` and checks it in simulation: the first of
/// the candidate arcs whose swing hits the ball, else the one that came closest (contact false).
pub fn generate(config: &SwingConfig) -> Result<GeneratedDemo> {
    let robot = config.scene.load_robot()?;
    let mut config = config.clone();
    config.scene = config.scene.with_mount_for(&robot);
    let config = &config;
    let joint_names = robot.model.actuated_joint_names();
    let mut best: Option<GeneratedDemo> = None;
    for offset in [0.0, -0.02, 0.02, -0.04, 0.04] {
        let (demo, contact_error) = arc_trajectory(&config.scene, &robot, &joint_names, offset)?;
        if contact_error > MAX_CONTACT_ERROR {
            continue;
        }
        let dmp = fit_weights(&demo, config.dmp.clone())?;
        let setup = SwingSetup::with_dmp(config.clone(), robot.clone(), joint_names.clone(), dmp)?;
        let result = run_swing(&setup, &setup.dmp.param_vector(), false)?;
        let candidate = GeneratedDemo {
            demo,
            offset_m: offset,
            contact_error_m: contact_error,
            contact: result.outcome.contact,
            distance_m: result.outcome.flight_distance_m,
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
