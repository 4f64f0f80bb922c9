//! Regression on the imitation swing's flight distance, and determinism.

use crate::common;

use nac_sim::tasks::baseball::run_swing;

/// The imitation-initialised swing's flight distance (m), measured when this test was written
/// (arm7.urdf with the standard bat, assets/demo_swing.json, default configuration; 6.5329 m
/// under the motor-row drive at 4 substeps, before issue 21's implicit PD drive became the
/// default; 6.8180 m before the implicit PD drive reused its Coriolis matrix over 4 steps; the
/// converged swing scores 6.52 m). Change it only deliberately, saying why in the
/// commit.
const GOLDEN_DISTANCE_M: f64 = 6.8273;
/// Tolerance (m). Rapier works in f32: perturbing the primitive's weights by 1e-11 … 1e-8
/// (relative) flips the rounding of some f32 motor target and moves the distance by up to 1.4 mm,
/// whatever the size of the perturbation (see `tolerance_is_five_times_the_rounding_sensitivity`);
/// 1 cm absorbs such differences between machines, while a change of the physics or the
/// controller moves the distance by decimetres.
const TOLERANCE_M: f64 = 0.01;

#[test]
fn imitation_swing_distance_matches_the_golden_value() {
    let setup = common::default_setup();
    let result = run_swing(&setup, &setup.dmp.param_vector(), false).unwrap();
    let o = &result.outcome;
    assert!(o.contact && o.fair, "{o:?}");
    assert!(
        (o.flight_distance_m - GOLDEN_DISTANCE_M).abs() < TOLERANCE_M,
        "distance {} m, golden {GOLDEN_DISTANCE_M} m",
        o.flight_distance_m
    );
    // The imitated swing is poor, as in the paper: it tops the ball (topspin), a low liner far
    // short of what the arm can do.
    assert!(
        o.launch_angle_deg.abs() < 15.0 && o.exit_speed_mps < 20.0 && o.backspin_rpm < -300.0,
        "{o:?}"
    );
}

#[test]
fn tolerance_is_five_times_the_rounding_sensitivity() {
    let setup = common::default_setup();
    let base = run_swing(&setup, &setup.dmp.param_vector(), false)
        .unwrap()
        .outcome
        .flight_distance_m;
    for (k, eps) in (0..8).zip([1e-11, 1e-9].into_iter().cycle()) {
        let mut w = setup.dmp.param_vector();
        for (i, v) in w.iter_mut().enumerate() {
            *v *= 1.0 + eps * (((i * 7 + k * 13) % 11) as f64 - 5.0);
        }
        let d = run_swing(&setup, &w, false)
            .unwrap()
            .outcome
            .flight_distance_m;
        assert!(
            (d - base).abs() < TOLERANCE_M / 5.0,
            "perturbation {k}: {d} vs {base}"
        );
    }
}

#[test]
fn the_same_swing_twice_is_bit_identical() {
    let setup = common::default_setup();
    let a = run_swing(&setup, &setup.dmp.param_vector(), true).unwrap();
    let b = run_swing(&setup, &setup.dmp.param_vector(), true).unwrap();
    assert_eq!(
        a.outcome.flight_distance_m.to_bits(),
        b.outcome.flight_distance_m.to_bits()
    );
    assert_eq!(
        a.outcome.exit_speed_mps.to_bits(),
        b.outcome.exit_speed_mps.to_bits()
    );
    assert_eq!(
        a.outcome.landing_point_m[1].to_bits(),
        b.outcome.landing_point_m[1].to_bits()
    );
    assert_eq!(a.effort.to_bits(), b.effort.to_bits());
    let (ta, tb) = (a.trace.unwrap(), b.trace.unwrap());
    assert_eq!(ta.ball, tb.ball);
    assert_eq!(ta.q, tb.q);
}
