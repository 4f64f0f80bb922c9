//! The scene's physics: the arm holds still and tracks its primitive within its actuators'
//! limits; a launched ball flies as projectile theory (in vacuum) and as an independent
//! integrator of the aerodynamic model say.

use crate::common;

use nac_sim::sim::flight::{Aerodynamics, GRAVITY, Launch, RPM};
use nac_sim::sim::scene::{Scene, SceneConfig};
use nac_sim::sim::swing::{ControlConfig, SwingSim};
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};
use nalgebra::Vector3;

const START: [f64; 7] = [-1.58, 0.73, 0.0, -0.68, 0.0, 0.0, -0.89];

fn sim(config: &SceneConfig) -> SwingSim {
    let robot = config.load_robot().unwrap();
    let scene = Scene::build(config, &robot, &START).unwrap();
    SwingSim::new(scene, config, &ControlConfig::default(), false)
}

#[test]
fn the_arm_holds_its_start_pose_against_gravity_without_striking_anything() {
    let config = SceneConfig::default();
    let mut sim = sim(&config);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        sim.control_step(&START, &[0.0; 7]).unwrap();
        let drift = sim
            .q()
            .iter()
            .zip(&START)
            .map(|(q, s)| (q - s).abs())
            .fold(0.0, f64::max);
        worst = worst.max(drift);
    }
    assert!((sim.time() - 2.0).abs() < 1e-9);
    // The weakest joint, the wrist (9.7 N·m), holds the bat's ~4 N·m of weight with a PD error of
    // about τ/kp = 4/388 rad.
    assert!(worst < 0.03, "the arm sagged {worst} rad from its start");
    assert!(!sim.ball_resolved(), "nothing struck, the ball untouched");
}

/// Launches the ball from the tee at `speed` (m/s), `angle` (deg) along +X with backspin
/// `backspin` (rpm); returns the landing point's x and the landing time.
fn launch(config: &SceneConfig, speed: f64, angle: f64, backspin: f64) -> (f64, f64) {
    let mut sim = sim(config);
    let state = Launch {
        speed_mps: speed,
        launch_angle_deg: angle,
        spray_angle_deg: 0.0,
        backspin_rpm: backspin,
        sidespin_rpm: 0.0,
    }
    .state(Vector3::zeros());
    sim.launch_ball(state.velocity, state.spin);
    assert!(sim.ball_resolved());
    let (outcome, _) = sim.finish();
    (outcome.landing_point_m[0], outcome.landing_time_s)
}

/// An independent integrator of the aerodynamic model (Nathan's trajectory calculator, see
/// `sim::flight`): explicit midpoint steps of 20 µs in the vertical plane, spin along −Y.
fn reference_distance(air: &Aerodynamics, tee: f64, speed: f64, angle: f64, backspin: f64) -> f64 {
    let (m, r) = (0.145, 0.0366);
    let k = 0.5 * air.atmosphere.density() * std::f64::consts::PI * r * r / m;
    let derivative = |v: [f64; 2], w: f64| {
        let s = v[0].hypot(v[1]);
        let cd = if air.drag {
            air.cd0 + air.cd_spin * w / (1000.0 * RPM)
        } else {
            0.0
        };
        let spin = r * w / s;
        let cl = if air.lift {
            air.cl2 * spin / (air.cl0 + air.cl1 * spin)
        } else {
            0.0
        };
        // Backspin about −Y: ω × v = w (−ŷ) × (vx, 0, vz) = w (−vz, 0, vx).
        let a = [
            -k * cd * s * v[0] - k * cl * s * v[1],
            -GRAVITY - k * cd * s * v[1] + k * cl * s * v[0],
        ];
        (a, -w * s / (air.spin_decay_time * air.spin_decay_speed))
    };
    let a = angle.to_radians();
    let (mut x, mut z) = (0.0, tee + r);
    let mut v = [speed * a.cos(), speed * a.sin()];
    let mut w = backspin * RPM;
    let h = 2e-5;
    loop {
        let (a1, dw1) = derivative(v, w);
        let vm = [v[0] + a1[0] * h / 2.0, v[1] + a1[1] * h / 2.0];
        let (a2, dw2) = derivative(vm, w + dw1 * h / 2.0);
        let nx = x + vm[0] * h;
        let nz = z + vm[1] * h;
        v = [v[0] + a2[0] * h, v[1] + a2[1] * h];
        w += dw2 * h;
        if nz <= r {
            return x + (nx - x) * (z - r) / (z - nz);
        }
        x = nx;
        z = nz;
    }
}

#[test]
fn without_air_the_ball_lands_where_projectile_theory_says() {
    let mut config = SceneConfig::default();
    config.air.drag = false;
    config.air.lift = false;
    for (speed, angle) in [(25.0, 35.0), (35.0, 20.0), (15.0, 50.0)] {
        let (x, t) = launch(&config, speed, angle, 2000.0);
        let a: f64 = f64::to_radians(angle);
        let (vx, vz) = (speed * a.cos(), speed * a.sin());
        let h = config.tee_height; // the ball's lowest point starts at the tee's top
        let t_exact = (vz + (vz * vz + 2.0 * GRAVITY * h).sqrt()) / GRAVITY;
        let x_exact = vx * t_exact;
        // RK4 is exact for constant acceleration: only the crossing's interpolation errs (µm).
        assert!(
            (x - x_exact).abs() < 1e-4,
            "{speed} m/s at {angle}°: {x} vs {x_exact}"
        );
        assert!((t - t_exact).abs() < 1e-6, "flight time {t} vs {t_exact}");
    }
}

#[test]
fn in_air_the_ball_flies_as_an_independent_integrator_of_the_model_says() {
    let config = SceneConfig::default();
    let mut drag_only = config.clone();
    drag_only.air.lift = false;
    for (speed, angle, backspin) in [
        (25.0, 35.0, 1500.0),
        (40.0, 28.0, 2500.0),
        (45.0, 15.0, 0.0),
    ] {
        let (x, _) = launch(&config, speed, angle, backspin);
        let (x_drag, _) = launch(&drag_only, speed, angle, backspin);
        let reference = reference_distance(&config.air, config.tee_height, speed, angle, backspin);
        // Two integrators of one ODE (RK4 at 1 ms; midpoint at 20 µs) agree to 0.1 %.
        let err = (x - reference).abs() / reference;
        assert!(
            err < 1e-3,
            "{speed} m/s at {angle}°, {backspin} rpm: {x:.3} m vs {reference:.3} m"
        );
        if backspin > 0.0 {
            assert!(
                x > 1.05 * x_drag,
                "backspin carries the ball: {x} vs {x_drag}"
            );
        }
    }
}

/// Maximum and RMS tracking error (rad) of each joint over a recorded swing, up to the impact.
fn tracking_errors(setup: &std::sync::Arc<SwingSetup>) -> Vec<(f64, f64)> {
    let result = run_swing(setup, &setup.dmp.param_vector(), true).unwrap();
    let contact = result.outcome.contact_time_s.unwrap_or(f64::INFINITY);
    let trace = result.trace.unwrap();
    (0..7)
        .map(|j| {
            let errors: Vec<f64> = trace
                .time
                .iter()
                .zip(trace.q.iter().zip(&trace.q_des))
                .filter(|(t, (_, d))| **t <= contact && d[j].is_finite())
                .map(|(_, (q, d))| (q[j] - d[j]).abs())
                .collect();
            let max = errors.iter().copied().fold(0.0, f64::max);
            let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
            (max, rms)
        })
        .collect()
}

/// The default setup with its primitive `slower` times slower (a DMP keeps its path when only τ
/// changes).
fn slowed(rate: f64, slower: f64) -> std::sync::Arc<SwingSetup> {
    let mut config = SwingConfig::default();
    config.control.rate_hz = rate;
    let setup = SwingSetup::load(config.clone()).unwrap();
    let mut dmp = setup.dmp.clone();
    dmp.tau *= slower;
    SwingSetup::with_dmp(config, setup.robot.clone(), setup.joint_names.clone(), dmp).unwrap()
}

#[test]
fn the_arm_tracks_a_swing_within_its_strength_at_the_control_rate() {
    // Three times slower than the demonstration, the swing asks less than the joints can give:
    // PD without feed-forward lags by about I·q̈/kp, measured at most 0.016 rad (wrist_yaw).
    for rate in [1000.0, 250.0] {
        for (j, (max, rms)) in tracking_errors(&slowed(rate, 3.0)).iter().enumerate() {
            assert!(*max < 0.03, "{rate} Hz, joint {j}: max error {max} rad");
            assert!(*rms < 0.015, "{rate} Hz, joint {j}: RMS error {rms} rad");
        }
    }
}

#[test]
fn the_demonstrated_swing_is_faster_than_the_arm_and_lags_at_full_strength() {
    let setup = common::default_setup();
    let errors = tracking_errors(&setup);
    let outcome = run_swing(&setup, &setup.dmp.param_vector(), false)
        .unwrap()
        .outcome;
    // The shoulder gives all the power Hill's hyperbola allows, 0.0955 τ₀ ω_max = 141 W for
    // 90 N·m and 16.4 rad/s, and the wrist's cock its full torque; both lag their targets
    // (measured 0.18 rad at the shoulder, 0.42 rad at the wrist).
    let shoulder = &outcome.joints[0];
    assert!(
        shoulder.peak_power_w > 0.95 * 0.0955 * 90.0 * 16.4,
        "{shoulder:?}"
    );
    assert!(
        outcome.joints[6].max_torque_ratio > 0.99,
        "{:?}",
        outcome.joints[6]
    );
    for joint in [0, 6] {
        assert!(errors[joint].0 > 0.1 && errors[joint].0 < 0.5, "{errors:?}");
    }
    assert!(outcome.max_joint_speed_ratio < 1.0);
}

#[test]
fn a_control_period_that_is_not_a_whole_number_of_steps_is_rejected() {
    let mut config = SwingConfig::default();
    config.control.rate_hz = 300.0;
    let err = SwingSetup::load(config).unwrap_err().to_string();
    assert!(
        err.contains("control.rate_hz") && err.contains("scene.dt"),
        "{err}"
    );
}
