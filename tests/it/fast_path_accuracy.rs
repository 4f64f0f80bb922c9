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
    let swings = swing_set(&reference, 8, 10.0, 7);
    let e = swing_errors(&implicit(1), &reference, &swings).unwrap();
    assert_eq!(e.contact_mismatches, 0, "{e:?}");
    for (name, value, tolerance) in [
        ("joint angle (rad)", e.joint_rad, 0.02),
        ("bat speed (m/s)", e.bat_speed_mps, 0.12),
        ("exit speed (m/s)", e.exit_speed_mps, 0.55),
        ("launch angle (deg)", e.launch_angle_deg, 2.2),
        ("backspin (rpm)", e.backspin_rpm, 110.0),
        ("distance (m)", e.distance_m, 0.6),
    ] {
        assert!(value <= tolerance, "{name}: {value} > {tolerance}; {e:?}");
    }
    let finer = swing_errors(&implicit(4), &reference, &swings).unwrap();
    for (coarse, fine) in [
        (e.joint_rad, finer.joint_rad),
        (e.exit_speed_mps, finer.exit_speed_mps),
        (e.launch_angle_deg, finer.launch_angle_deg),
        (e.distance_m, finer.distance_m),
    ] {
        assert!(fine <= coarse / 2.0, "{e:?}\n{finer:?}");
    }
}

#[test]
fn the_default_swing_is_within_its_stated_tolerances_of_a_converged_one() {
    let default = common::default_setup();
    assert_eq!(default.config.scene.solver_iterations, 4);
    let reference = with_substeps(64);
    let swings = swing_set(&default, 8, 10.0, 7);
    let e = swing_errors(&default, &reference, &swings).unwrap();
    assert_eq!(e.contact_mismatches, 0, "{e:?}");
    for (name, value, tolerance) in [
        ("joint angle (rad)", e.joint_rad, 0.05),
        ("bat speed (m/s)", e.bat_speed_mps, 0.25),
        ("exit speed (m/s)", e.exit_speed_mps, 1.0),
        ("launch angle (deg)", e.launch_angle_deg, 3.0),
        ("backspin (rpm)", e.backspin_rpm, 120.0),
        ("distance (m)", e.distance_m, 1.2),
    ] {
        assert!(value <= tolerance, "{name}: {value} > {tolerance}; {e:?}");
    }
    // Four times the substeps: at most half the error in every figure.
    let finer = swing_errors(&with_substeps(16), &reference, &swings).unwrap();
    for (coarse, fine) in [
        (e.joint_rad, finer.joint_rad),
        (e.exit_speed_mps, finer.exit_speed_mps),
        (e.launch_angle_deg, finer.launch_angle_deg),
        (e.distance_m, finer.distance_m),
    ] {
        assert!(fine <= coarse / 2.0, "{e:?}\n{finer:?}");
    }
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
