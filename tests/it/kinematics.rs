//! The Rapier multibody built from the URDF puts every link where an independent chain product of
//! the URDF's origins and axes says it should be.

use crate::common;

use nac_sim::rng::{Purpose, stream, uniform};
use nac_sim::sim::robot::Robot;
use nac_sim::sim::scene::{Scene, SceneConfig};
use nac_sim::sim::swing::{ControlConfig, SwingSim};
use nalgebra::{Matrix3, Matrix4, Vector3};
use rapier3d::prelude::PhysicsWorld;

/// Homogeneous transform of a URDF `<origin>`: translation, then R = Rz(yaw) Ry(pitch) Rx(roll).
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> Matrix4<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(rz * ry * rx));
    m[(0, 3)] = xyz[0];
    m[(1, 3)] = xyz[1];
    m[(2, 3)] = xyz[2];
    m
}

/// Rodrigues' rotation by `angle` about unit `axis`, as a homogeneous transform.
fn rotation(axis: Vector3<f64>, angle: f64) -> Matrix4<f64> {
    let k = axis.normalize();
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    let r = Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos());
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m
}

/// World transforms of every link by name, straight from urdf-rs, for actuated angles `q`.
fn chain_product(q: &[f64], mount: Matrix4<f64>) -> Vec<(String, Matrix4<f64>)> {
    let robot = urdf_rs::read_file(common::arm_urdf()).unwrap();
    let mut poses = vec![(robot.links[0].name.clone(), mount)];
    let mut k = 0;
    // The shipped arm lists joints parent-first, so one pass suffices.
    for joint in &robot.joints {
        let parent = poses
            .iter()
            .find(|(n, _)| *n == joint.parent.link)
            .unwrap()
            .1;
        let angle = if matches!(joint.joint_type, urdf_rs::JointType::Fixed) {
            0.0
        } else {
            k += 1;
            q[k - 1]
        };
        let t = parent
            * origin(joint.origin.xyz.0, joint.origin.rpy.0)
            * rotation(Vector3::from(joint.axis.xyz.0), angle);
        poses.push((joint.child.link.clone(), t));
    }
    poses
}

fn mount_matrix(config: &SceneConfig) -> Matrix4<f64> {
    origin(
        config.mount_position,
        [0.0, 0.0, config.mount_yaw_deg.to_radians()],
    )
}

fn assert_matches(
    robot: &Robot,
    world: &PhysicsWorld,
    q: &[f64],
    config: &SceneConfig,
    tolerance: f64,
) {
    let model =
        nac_sim::sim::model::RobotModel::load(&common::arm_urdf(), &Default::default()).unwrap();
    for (name, expected) in chain_product(q, mount_matrix(config)) {
        let link = model.link_index(&name).unwrap();
        let pose = robot.link_pose(world, link).to_homogeneous();
        let position_error =
            (pose.fixed_view::<3, 1>(0, 3) - expected.fixed_view::<3, 1>(0, 3)).norm();
        // Orientation as the displacement of a point 1 m along each axis.
        let rotation_error = (pose.fixed_view::<3, 3>(0, 0) - expected.fixed_view::<3, 3>(0, 0))
            .abs()
            .max();
        assert!(
            position_error < tolerance,
            "{name} at q = {q:?}: position off by {position_error} m"
        );
        assert!(
            rotation_error < tolerance,
            "{name} at q = {q:?}: axes off by {rotation_error} m per m"
        );
    }
}

fn configurations() -> Vec<Vec<f64>> {
    let model =
        nac_sim::sim::model::RobotModel::load(&common::arm_urdf(), &Default::default()).unwrap();
    let limits: Vec<(f64, f64)> = model
        .joints()
        .iter()
        .filter(|j| j.is_actuated())
        .map(|j| (j.lower, j.upper))
        .collect();
    let mut rng = stream(11, Purpose::Fixture, &[]);
    let mut qs = vec![vec![0.0; 7], vec![-1.58, 0.73, 0.0, -0.68, 0.0, 0.0, -0.89]];
    for _ in 0..4 {
        qs.push(
            limits
                .iter()
                .map(|(lo, hi)| uniform(&mut rng, *lo, *hi))
                .collect(),
        );
    }
    qs
}

#[test]
fn start_poses_match_the_chain_product() {
    let config = SceneConfig::default();
    let robot = config.load_robot().unwrap();
    for q in configurations() {
        let scene = Scene::build(&config, &robot, &q).unwrap();
        // f32 physics: 1e-4 m leaves room for single-precision rounding over a 2 m chain.
        assert_matches(&scene.robot, &scene.world, &q, &config, 1e-4);
    }
}

#[test]
fn measured_angles_after_motion_match_the_chain_product() {
    let config = SceneConfig::default();
    let robot = config.load_robot().unwrap();
    let control = ControlConfig::default();
    let qs = configurations();
    let scene = Scene::build(&config, &robot, &qs[1]).unwrap();
    let mut sim = SwingSim::new(scene, &config, &control, false);
    // Drive towards another configuration for 0.6 s (one that strikes nothing, or the swing
    // would end there), then compare at the measured angles.
    let target = [-0.6, 0.3, 0.4, -1.0, 0.3, -0.3, -0.2];
    for _ in 0..600 {
        sim.control_step(&target, &[0.0; 7]).unwrap();
    }
    assert!(!sim.ball_resolved(), "the motion struck nothing");
    let q = sim.q().to_vec();
    assert!((q[0] - qs[1][0]).abs() > 0.5, "the arm moved: {q:?}");
    assert_matches(&sim.scene().robot, sim.world(), &q, &config, 1e-4);
}

#[test]
fn inverse_kinematics_puts_the_bat_where_a_reachable_pose_had_it() {
    // Targets from forward kinematics of seeded poses are reachable by construction: IK (with
    // its restarts) must find a pose that puts the sweet spot and tip there (within 0.1 mm),
    // and the error it reports is the distance that remains.
    let config = SceneConfig::default();
    let robot = config.load_robot().unwrap();
    let points = robot.bat_points(&config.mount(), 0.15);
    let mut rng = stream(5, Purpose::Fixture, &[]);
    let limits = points.limits();
    for _ in 0..10 {
        let pose: Vec<f64> = limits
            .iter()
            .map(|&(lo, hi)| uniform(&mut rng, 0.7 * lo, 0.7 * hi))
            .collect();
        let targets = points.at(&pose);
        let mut q = nac_sim::sim::ik::ik_seed(&robot.model);
        let error = points.solve_with_restarts(&mut q, &targets, 600, 20, 1e-5);
        let reached = points.at(&q);
        let gap = targets
            .iter()
            .zip(&reached)
            .map(|(t, r)| (t - r).norm())
            .fold(0.0, f64::max);
        assert!(error < 1e-4, "IK left {error} m from {pose:?}");
        assert!(
            (gap - error).abs() < 1e-12,
            "reported {error}, actual {gap}"
        );
        for (k, (&x, &(lo, hi))) in q.iter().zip(&limits).enumerate() {
            assert!(lo <= x && x <= hi, "joint {k} at {x} outside [{lo}, {hi}]");
        }
    }
    // A target out of reach is reported as such.
    let far = [Vector3::new(10.0, 0.0, 1.0), Vector3::new(10.15, 0.0, 1.0)];
    let mut q = nac_sim::sim::ik::ik_seed(&robot.model);
    let error = points.solve(&mut q, &far, 200);
    assert!(error > 5.0 && (error - points.error(&q, &far)).abs() < 1e-12);
}
