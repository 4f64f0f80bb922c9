//! The physics settings against a converged reference (motor rows at 64 solver substeps per 1 ms
//! step): eight swings, the imitation and seven around it, under the default (the implicit PD
//! drive at one substep) and the motor-row drive at four. The stated tolerances are about twice
//! the errors measured when each test was written (`bench accuracy`); more substeps must come
//! closer.

use crate::common;

use nac_sim::sim::actuator::Drive;
use nac_sim::sim::actuator::LIMIT_RELEASE;
use nac_sim::sim::swing::{LIMIT_STRIKE_SPEED, STRIKE_SUBSTEPS};
use nac_sim::tasks::baseball::accuracy::{swing_errors, swing_set};
use nac_sim::tasks::baseball::{SwingConfig, SwingEpisode, SwingSetup, run_swing};

fn with(drive: Drive, substeps: usize) -> std::sync::Arc<SwingSetup> {
    let mut config = SwingConfig::default();
    config.scene.actuators.drive = drive;
    config.scene.solver_iterations = substeps;
    SwingSetup::load(config).unwrap()
}

/// The converged swing: motor rows at 64 substeps (within 0.003 rad of Pinocchio's continuous
/// law, `tests/it/driven_dynamics.rs`).
fn reference() -> std::sync::Arc<SwingSetup> {
    with(Drive::MotorRows, 64)
}

/// Asserts that `setup` is within `tolerances` (joint rad, bat speed m/s, exit speed m/s, launch
/// deg, backspin rpm, distance m) of `reference` over the swing set, and that `finer` (four times
/// the substeps) has at most half its error in joint angle, exit speed, launch and distance.
fn assert_converging(
    setup: &std::sync::Arc<SwingSetup>,
    finer: &std::sync::Arc<SwingSetup>,
    reference: &std::sync::Arc<SwingSetup>,
    tolerances: [f64; 6],
) {
    let swings = swing_set(reference, 8, 10.0, 7);
    let e = swing_errors(setup, reference, &swings).unwrap();
    assert_eq!(e.contact_mismatches, 0, "{e:?}");
    let names = [
        "joint angle (rad)",
        "bat speed (m/s)",
        "exit speed (m/s)",
        "launch angle (deg)",
        "backspin (rpm)",
        "distance (m)",
    ];
    let values = [
        e.joint_rad,
        e.bat_speed_mps,
        e.exit_speed_mps,
        e.launch_angle_deg,
        e.backspin_rpm,
        e.distance_m,
    ];
    for ((name, value), tolerance) in names.iter().zip(values).zip(tolerances) {
        assert!(value <= tolerance, "{name}: {value} > {tolerance}; {e:?}");
    }
    let f = swing_errors(finer, reference, &swings).unwrap();
    for (coarse, fine) in [
        (e.joint_rad, f.joint_rad),
        (e.exit_speed_mps, f.exit_speed_mps),
        (e.launch_angle_deg, f.launch_angle_deg),
        (e.distance_m, f.distance_m),
    ] {
        assert!(fine <= coarse / 2.0, "{e:?}\n{f:?}");
    }
}

/// The default, the implicit PD drive at one substep with its Coriolis matrix re-formed every
/// 4th step (measured: joint 0.009 rad, bat speed 0.057 m/s, exit speed 0.27 m/s, launch 1.1°,
/// backspin 54 rpm, distance 0.31 m; tolerances about twice that), and four substeps halve its
/// error.
#[test]
fn the_default_swing_is_within_its_stated_tolerances_of_a_converged_one() {
    let default = common::default_setup();
    assert_eq!(default.config.scene.actuators.drive, Drive::ImplicitPd);
    assert_eq!(default.config.scene.solver_iterations, 1);
    assert_converging(
        &default,
        &with(Drive::ImplicitPd, 4),
        &reference(),
        [0.02, 0.12, 0.55, 2.2, 110.0, 0.6],
    );
}

/// The motor-row drive at four substeps (`bench accuracy` measures its errors: docs/benchmarks.md),
/// and sixteen substeps halve its error.
#[test]
fn the_motor_row_drive_at_four_substeps_is_within_its_stated_tolerances() {
    assert_converging(
        &with(Drive::MotorRows, 4),
        &with(Drive::MotorRows, 16),
        &reference(),
        [0.05, 0.25, 1.0, 3.0, 120.0, 1.2],
    );
}

/// The follow-through too: after the imitation swing's wrist strikes its stop and rests on it,
/// the default implicit PD drive stays about as close to the converged swing as motor rows at
/// four substeps over the whole recorded swing, within 5 % (measured when written: 0.328 rad
/// against 0.374; with Rapier's own limit rows at one substep, which act only past the limit, the
/// wrist chatters off its stop and departs by 2.2 rad).
#[test]
fn the_implicit_pd_drive_follows_through_a_stop_strike_as_well_as_motor_rows() {
    let implicit = common::default_setup();
    let default = with(Drive::MotorRows, 4);
    let reference = reference();
    let params = default.dmp.param_vector();
    let q = |setup: &std::sync::Arc<SwingSetup>| {
        run_swing(setup, &params, true).unwrap().trace.unwrap().q
    };
    let (fine, ours, theirs) = (q(&reference), q(&implicit), q(&default));
    let worst = |a: &[Vec<f64>]| {
        a.iter()
            .zip(&fine)
            .flat_map(|(x, y)| x.iter().zip(y).map(|(u, v)| (u - v).abs()))
            .fold(0.0f64, f64::max)
    };
    let (ours, theirs) = (worst(&ours), worst(&theirs));
    assert!(
        ours <= 1.05 * theirs,
        "implicit PD {ours} rad, motor rows at 4 substeps {theirs} rad"
    );
}

/// A joint resting on its stop costs what a free step does and stays on it. The imitation
/// swing's wrist strikes its stop in the follow-through and rests there for the rest of the
/// recorded swing. The speculative limit rows (Rapier patch 11) hold it at one substep per
/// step: only the steps that strike a stop take more (measured when written: 920 steps, 236 of
/// them with `wrist_yaw` on its stop, 20 strikes, 1220 substeps; with Rapier's own rows at one
/// substep the wrists leave and strike their stops again 89 times). Each wrist enters its stop
/// at most twice, as in the converged swing (once each).
#[test]
fn a_joint_resting_on_its_stop_costs_a_free_step_and_stays_on_it() {
    let setup = common::default_setup();
    let mut episode = SwingEpisode::new(setup.clone(), true).unwrap();
    let forcing = vec![0.0; setup.joint_names.len()];
    while !episode.done() {
        episode.step(&forcing).unwrap();
    }
    let (steps, substeps) = (
        episode.sim().physics_steps(),
        episode.sim().solver_substeps(),
    );
    let trace = episode.finish().trace.unwrap();
    let limits = &setup.model.scene().robot.limits;
    let dt = setup.config.scene.dt;
    let on_stop =
        |q: f64, (lower, upper): (f64, f64)| q - lower < LIMIT_RELEASE || upper - q < LIMIT_RELEASE;
    // The steps starting on a stop and the entries onto one, per joint; the steps that strike a
    // stop (the drive's rule, from each step's starting state).
    let mut resting = vec![0usize; limits.len()];
    let mut entries = vec![0usize; limits.len()];
    let mut strikes = 0;
    for i in 0..steps {
        let (q, qd) = (&trace.q[i], &trace.qd[i]);
        for (k, &range) in limits.iter().enumerate() {
            if on_stop(q[k], range) {
                resting[k] += 1;
                if i == 0 || !on_stop(trace.q[i - 1][k], range) {
                    entries[k] += 1;
                }
            }
        }
        strikes += usize::from(limits.iter().enumerate().any(|(k, &(lower, upper))| {
            let ahead = q[k] + qd[k] * dt;
            qd[k].abs() > LIMIT_STRIKE_SPEED
                && ((qd[k] > 0.0 && ahead >= upper) || (qd[k] < 0.0 && ahead <= lower))
        }));
    }
    let (k, &rested) = resting.iter().enumerate().max_by_key(|(_, n)| **n).unwrap();
    assert!(
        rested >= 200,
        "{} rests {rested} steps",
        setup.joint_names[k]
    );
    assert_eq!(
        substeps,
        steps + (STRIKE_SUBSTEPS - 1) * strikes,
        "{steps} steps, {strikes} of them striking a stop, {rested} on one"
    );
    assert!(strikes <= 30, "{strikes} strikes");
    assert!(
        entries.iter().all(|&n| n <= 2),
        "entries onto a stop: {entries:?}"
    );
}

/// Reusing the semi-implicit Coriolis matrix over 4 steps (the implicit PD drive's default)
/// keeps the swing as close to the converged one as forming it every step, within 5 % on every
/// figure (measured, every step / every 4th: joint 0.00916 / 0.00913 rad, bat speed 0.0572 /
/// 0.0566 m/s, exit speed 0.264 / 0.271 m/s, launch 1.109 / 1.122°, backspin 53.3 / 53.8 rpm,
/// distance 0.302 / 0.312 m); the motor-row drive keeps Rapier's every-step forming.
#[test]
fn reusing_the_coriolis_matrix_keeps_the_default_accuracy() {
    let default = common::default_setup();
    assert_eq!(default.config.scene.coriolis_refresh, None);
    assert_eq!(default.config.scene.effective_coriolis_refresh(), 4);
    assert_eq!(reference().config.scene.effective_coriolis_refresh(), 1);
    let mut config = SwingConfig::default();
    config.scene.coriolis_refresh = Some(1);
    let every_step = SwingSetup::load(config).unwrap();
    let reference = reference();
    let swings = swing_set(&reference, 8, 10.0, 7);
    let reused = swing_errors(&default, &reference, &swings).unwrap();
    let formed = swing_errors(&every_step, &reference, &swings).unwrap();
    assert_eq!(reused.contact_mismatches, 0, "{reused:?}");
    for (name, a, b) in [
        ("joint angle", reused.joint_rad, formed.joint_rad),
        ("bat speed", reused.bat_speed_mps, formed.bat_speed_mps),
        ("exit speed", reused.exit_speed_mps, formed.exit_speed_mps),
        ("launch", reused.launch_angle_deg, formed.launch_angle_deg),
        ("backspin", reused.backspin_rpm, formed.backspin_rpm),
        ("distance", reused.distance_m, formed.distance_m),
    ] {
        assert!(a <= 1.05 * b, "{name}: reused {a}, every step {b}");
    }
    // It is a different integration, not the same one relabelled.
    let params = default.dmp.param_vector();
    let d = |s: &std::sync::Arc<SwingSetup>| {
        run_swing(s, &params, false)
            .unwrap()
            .outcome
            .flight_distance_m
    };
    assert_ne!(d(&default).to_bits(), d(&every_step).to_bits());
}
