//! The default physics settings against a converged reference: eight swings (the imitation and
//! seven around it) at Rapier's default 4 solver substeps per 1 ms step and at 64. The stated
//! tolerances are about twice the errors measured when this test was written (`bench accuracy`:
//! joint 0.029 rad, bat speed 0.13 m/s, exit speed 0.51 m/s, launch 1.7°, backspin 62 rpm,
//! distance 0.69 m); more substeps must come closer (the error falls about linearly).

use crate::common;

use nac_sim::sim::actuator::Drive;
use nac_sim::tasks::baseball::accuracy::{swing_errors, swing_set};
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};

fn with_substeps(n: usize) -> std::sync::Arc<SwingSetup> {
    let mut config = SwingConfig::default();
    config.scene.solver_iterations = n;
    SwingSetup::load(config).unwrap()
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

/// The implicit PD drive at one substep is at least as close to the converged swing as the
/// default (measured: joint 0.009 rad, bat speed 0.057 m/s, exit speed 0.26 m/s, launch 1.1°,
/// backspin 53 rpm, distance 0.30 m; tolerances about twice that), and four substeps halve it.
#[test]
fn the_implicit_pd_drive_at_one_substep_is_within_the_default_tolerances() {
    let implicit = |n: usize| {
        let mut config = SwingConfig::default();
        config.scene.actuators.drive = Drive::ImplicitPd;
        config.scene.solver_iterations = n;
        SwingSetup::load(config).unwrap()
    };
    let reference = with_substeps(64);
    assert_converging(
        &implicit(1),
        &implicit(4),
        &reference,
        [0.02, 0.12, 0.55, 2.2, 110.0, 0.6],
    );
}

#[test]
fn the_default_swing_is_within_its_stated_tolerances_of_a_converged_one() {
    let default = common::default_setup();
    assert_eq!(default.config.scene.solver_iterations, 4);
    // Four times the substeps: at most half the error.
    assert_converging(
        &default,
        &with_substeps(16),
        &with_substeps(64),
        [0.05, 0.25, 1.0, 3.0, 120.0, 1.2],
    );
}

/// The follow-through too: after the imitation swing's wrist strikes its stop and rests on it,
/// the implicit PD drive at one substep stays at least as close to the converged swing as the
/// default over the whole recorded swing (measured: 0.28 rad against the default's 0.37; without
/// the stop rule, 2.2 rad).
#[test]
fn the_implicit_pd_drive_follows_through_a_stop_strike_as_well_as_the_default() {
    let mut config = SwingConfig::default();
    config.scene.actuators.drive = Drive::ImplicitPd;
    config.scene.solver_iterations = 1;
    let implicit = SwingSetup::load(config).unwrap();
    let default = common::default_setup();
    let reference = with_substeps(64);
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
        ours <= theirs,
        "implicit PD {ours} rad, default {theirs} rad"
    );
}
