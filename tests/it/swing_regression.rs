//! Regression on the imitation swing's flight distance, and determinism.

use crate::common;

use nac_sim::tasks::baseball::run_swing;

/// The imitation-initialised swing's flight distance (m): arm7.urdf with the standard bat,
/// assets/demo_swing.json, the default configuration (the converged swing, motor rows at 64
/// substeps, scores 6.52 m). Change it only deliberately, saying why in the commit and in
/// CHANGELOG.md.
const GOLDEN_DISTANCE_M: f64 = 6.8191;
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

/// The swing's flight distance (m) as a function of its duration, scaled by 1 + k/1000 for k in
/// −30..=30 around the imitation swing (whose wrist joints 6 and 7 run into their torque caps),
/// under the implicit drive's saturation band `band`: how many of its 59 second differences
/// exceed 1 cm. A smooth outcome's are a few millimetres at this spacing (its slope is 2.5 cm per
/// step); a jump of the outcome shows as two of them as large as the jump.
fn kinks(band: f64) -> usize {
    let mut config = nac_sim::tasks::baseball::SwingConfig::default();
    config.scene.actuators.saturation_band = band;
    let setup = nac_sim::tasks::baseball::SwingSetup::load(config).unwrap();
    let distances: Vec<f64> = (-30..=30)
        .map(|k| {
            let mut scaled = (*setup).clone();
            scaled.dmp.tau *= 1.0 + f64::from(k) / 1000.0;
            let scaled = std::sync::Arc::new(scaled);
            let o = run_swing(&scaled, &scaled.dmp.param_vector(), false)
                .unwrap()
                .outcome;
            assert!(o.contact, "scale {k}: {o:?}");
            o.flight_distance_m
        })
        .collect();
    distances
        .windows(3)
        .filter(|w| (w[2] - 2.0 * w[1] + w[0]).abs() > 0.01)
        .count()
}

/// Under the hard switch between the PD law and the capped torque (band 0) the distance is a
/// staircase in the duration: each time a joint's saturation moves to another step its torque
/// in that step jumps by about kp·q̇·dt/2, and the distance by 1–4 cm. The default band blends
/// the two across ±5 % of the cap, and the staircase goes: 27 second differences beyond 1 cm
/// under the switch, 3 under the band, where one isolated jump of 2.5 cm remains at a scale of
/// 1.008 (another discrete switch, not found).
#[test]
fn the_swing_is_continuous_in_its_duration_where_joints_saturate() {
    let smooth = kinks(nac_sim::sim::actuator::DEFAULT_SATURATION_BAND);
    let switched = kinks(0.0);
    assert!(
        smooth <= 3 && switched >= 5 * smooth.max(3),
        "second differences beyond 1 cm: {smooth} with the band, {switched} with the switch"
    );
}
