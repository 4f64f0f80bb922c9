//! The driven swing against two independent references with nac-sim's whole control law (the
//! PD law, the Hill cap, braking and the speed limit) at a 40× finer step, on the same URDF, the
//! bat's mass properties and the same desired trajectories: Pinocchio's articulated-body
//! dynamics, the law evaluated continuously, RK4 (`scripts/driven_reference.py`), and MuJoCo's
//! own URDF import and dynamics, semi-implicit Euler (`scripts/mujoco_driven_reference.py`).
//! Each drive model at its default substeps must follow them to the impact within the stated
//! tolerances; `--nocapture` prints the tables.

use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::Arc;

use crate::common::{self, mujoco, pinocchio};

use nac_sim::sim::actuator::Drive;
use nac_sim::sim::model::BodyGroups;
use nac_sim::tasks::baseball::accuracy::swing_set;
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};
use serde_json::json;

/// A reference's joint angles and speeds (rad, rad/s) at every physics step of a swing.
struct Reference {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
}

/// The largest entry-wise difference between two runs of rows.
fn worst(ours: &[Vec<f64>], theirs: &[Vec<f64>]) -> f64 {
    ours.iter()
        .zip(theirs)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max)
}

impl Reference {
    /// How far `other` is from this run: the largest joint angle difference (rad) over the whole
    /// run, and the largest joint speed difference (rad/s) at its last step.
    fn distance(&self, other: &Reference) -> (f64, f64) {
        let last = self.q.len() - 1;
        (
            worst(&self.q, &other.q),
            worst(&self.qd[last..], &other.qd[last..]),
        )
    }
}

/// A swing of `setup` with weights `params`, its trace's joint angles and speeds up to the impact
/// (or 0.45 s for a miss), and what the reference `script` (run by `python`) makes of the same
/// law and desired trajectories.
fn with_reference(
    setup: &Arc<SwingSetup>,
    params: &[f64],
    python: &str,
    script: &str,
) -> (Reference, Reference) {
    let swing = run_swing(setup, params, true).unwrap();
    let trace = swing.trace.unwrap();
    let model = &setup.robot.model;
    let joints: Vec<_> = model.joints().iter().filter(|j| j.is_actuated()).collect();
    let control = &setup.config.control;
    let kp: Vec<f64> = joints
        .iter()
        .map(|j| control.stiffness_per_effort * j.effort)
        .collect();
    let groups = BodyGroups::of(model);
    let body = groups.link_in_body[setup.robot.end_link].0;
    let (mass, com, inertia) = groups.mass_properties(model, body);
    let reference_link = &model.links()[groups.body_links[body][0]].name;
    let horizon_s = swing.outcome.contact_time_s.unwrap_or(0.45);
    let dt = setup.config.scene.dt;
    let rows = ((horizon_s / dt).floor() as usize).min(trace.q.len() - 1);
    let spec = json!({
        "urdf": setup.urdf_path(),
        "joints": setup.joint_names,
        "q0": trace.q[0],
        "dt": dt,
        "kp": kp,
        "kd": kp.iter().map(|k| control.damping_time * k).collect::<Vec<_>>(),
        "tau0": joints.iter().map(|j| j.effort).collect::<Vec<_>>(),
        "w_max": joints.iter().map(|j| j.velocity).collect::<Vec<_>>(),
        "torque_velocity": setup.config.scene.actuators.for_model(&setup.robot.model).torque_velocity,
        "braking_factor": setup.config.scene.actuators.braking_factor,
        "q_des": trace.q_des[1..=rows],
        "qd_des": trace.qd_des[1..=rows],
        "body": {
            "link": reference_link,
            "mass": mass,
            "com": [com.x, com.y, com.z],
            "inertia": inertia.row_iter().map(|r| [r[0], r[1], r[2]]).collect::<Vec<_>>(),
        },
    });
    let mut child = Command::new(python)
        .arg(common::root().join(script))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(spec.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    // (urdfdom's complaints about the capsule visuals, which it does not know, are not failures.)
    assert!(
        out.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows_of =
        |key: &str| -> Vec<Vec<f64>> { serde_json::from_value(reference[key].clone()).unwrap() };
    let theirs = Reference {
        q: rows_of("q"),
        qd: rows_of("qd"),
    };
    assert_eq!(
        theirs.q.len(),
        rows + 1,
        "{script}: one row per physics step"
    );
    let ours = Reference {
        q: trace.q[..=rows].to_vec(),
        qd: trace.qd[..=rows].to_vec(),
    };
    (ours, theirs)
}

/// How far a swing of `setup` with weights `params` is from the reference `script`: the largest
/// joint angle difference (rad) up to the impact (or 0.45 s for a miss), and the largest joint
/// speed difference (rad/s) there.
fn against_reference(
    setup: &Arc<SwingSetup>,
    params: &[f64],
    python: &str,
    script: &str,
) -> (f64, f64) {
    let (ours, theirs) = with_reference(setup, params, python, script);
    ours.distance(&theirs)
}

fn setup_with(drive: Drive, substeps: usize) -> Arc<SwingSetup> {
    let mut config = SwingConfig::default();
    config.scene.actuators.drive = drive;
    config.scene.solver_iterations = substeps;
    SwingSetup::load(config).unwrap()
}

#[test]
fn the_drive_models_follow_a_pinocchio_reference_to_the_impact() {
    let Some(python) = pinocchio() else { return };
    let base = common::default_setup();
    let swings = swing_set(&base, 4, 10.0, 7);
    // Tolerances: about twice the largest errors measured when this test was written (joint
    // angle to the impact, rad; joint speed at the impact, rad/s): motor rows at 4 substeps
    // 0.026 / 0.76, at 64 0.0026 / 0.13; implicit PD at 1 substep 0.0074 / 0.52.
    for (label, drive, substeps, angle_tol, speed_tol) in [
        ("motor rows, 4 substeps", Drive::MotorRows, 4, 0.05, 1.5),
        ("motor rows, 64 substeps", Drive::MotorRows, 64, 0.005, 0.25),
        ("implicit PD, 1 substep", Drive::ImplicitPd, 1, 0.015, 1.0),
    ] {
        let setup = setup_with(drive, substeps);
        let errors: Vec<(f64, f64)> = swings
            .iter()
            .map(|p| against_reference(&setup, p, &python, "scripts/driven_reference.py"))
            .collect();
        let q = errors.iter().map(|e| e.0).fold(0.0, f64::max);
        let qd = errors.iter().map(|e| e.1).fold(0.0, f64::max);
        println!("{label:26} joint angle ≤ {q:.4} rad, joint speed at impact ≤ {qd:.3} rad/s");
        assert!(q <= angle_tol, "{label}: joint angle {q} > {angle_tol} rad");
        assert!(
            qd <= speed_tol,
            "{label}: joint speed {qd} > {speed_tol} rad/s"
        );
    }
}

#[test]
fn the_implicit_pd_follows_a_mujoco_reference_that_agrees_with_pinocchio() {
    let Some(python) = pinocchio() else { return };
    let Some(python_mj) = mujoco() else { return };
    let base = common::default_setup();
    let swings = swing_set(&base, 4, 10.0, 7);
    let setup = setup_with(Drive::ImplicitPd, 1);
    let (mut ours_q, mut ours_qd, mut refs_q, mut refs_qd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for p in &swings {
        let (ours, mj) =
            with_reference(&setup, p, &python_mj, "scripts/mujoco_driven_reference.py");
        let (_, pin) = with_reference(&setup, p, &python, "scripts/driven_reference.py");
        let (q, qd) = ours.distance(&mj);
        let (ref_q, ref_qd) = pin.distance(&mj);
        ours_q = ours_q.max(q);
        ours_qd = ours_qd.max(qd);
        refs_q = refs_q.max(ref_q);
        refs_qd = refs_qd.max(ref_qd);
    }
    println!(
        "implicit PD, 1 substep, against MuJoCo: joint angle ≤ {ours_q:.4} rad, joint speed at impact ≤ {ours_qd:.3} rad/s"
    );
    println!(
        "MuJoCo against Pinocchio:                joint angle ≤ {refs_q:.5} rad, joint speed at impact ≤ {refs_qd:.4} rad/s"
    );
    // Tolerances: the Pinocchio test's for the implicit PD; the two references, each at 25 µs
    // with its own URDF import, integrator and dynamics code, must agree ten times closer than
    // nac-sim's 1 ms step follows either.
    assert!(ours_q <= 0.015, "joint angle {ours_q} > 0.015 rad");
    assert!(ours_qd <= 1.0, "joint speed {ours_qd} > 1 rad/s");
    assert!(
        refs_q <= 0.1 * ours_q,
        "the references differ by {refs_q} rad"
    );
    assert!(
        refs_qd <= 0.1 * ours_qd,
        "the references differ by {refs_qd} rad/s"
    );
}
