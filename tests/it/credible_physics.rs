//! Credible physics: joints keep their speed limits and Hill's torque–velocity bound, position
//! limits are counted, strikes of the body, the ground and the tee are reported and scored, the
//! bat–ball impact is continuous in sub-step timing and agrees with a ten times finer step, and
//! the flight model reproduces measured batted balls.

use crate::common;

use std::sync::Arc;

use nac_sim::rng::{Purpose, standard_normal, stream};
use nac_sim::sim::flight::{FOOT, Launch, fly_adaptive};
use nac_sim::sim::scene::{Scene, SceneConfig};
use nac_sim::sim::swing::{
    ControlConfig, FLIGHT_SAMPLE_INTERVAL, MAX_FLIGHT_TIME, SwingOutcome, SwingSim,
};
use nac_sim::tasks::baseball::{SwingConfig, SwingEpisode, SwingSetup, run_swing};

/// A wind-up pose with the wrist straight (a cocked wrist held while the rest of the arm is
/// driven about sags into its forearm).
const START: [f64; 7] = [-1.58, 0.73, 0.0, -0.68, 0.0, 0.0, 0.0];

/// The swing of the primitive's weights `params`, started `delay` seconds late.
fn shifted_swing(setup: &Arc<SwingSetup>, params: &[f64], delay: f64) -> SwingOutcome {
    let mut episode = SwingEpisode::shifted(setup.clone(), false, delay).unwrap();
    let nb = setup.basis_count();
    let mut phi = vec![0.0; nb];
    let mut forcing = vec![0.0; setup.dof()];
    while !episode.done() {
        episode.features(&mut phi);
        for (j, f) in forcing.iter_mut().enumerate() {
            *f = (0..nb).map(|i| params[j * nb + i] * phi[i]).sum();
        }
        episode.step(&forcing).unwrap();
    }
    episode.finish().outcome
}

/// Random weights around the imitation's, `scale` times the typical exploration.
fn wild_params(setup: &SwingSetup, seed: u64, scale: f64) -> Vec<f64> {
    let mut rng = stream(seed, Purpose::Fixture, &[]);
    setup
        .dmp
        .param_vector()
        .iter()
        .map(|w| w + scale * standard_normal(&mut rng))
        .collect()
}

/// Checks `count` swings with weights `scale` away from the imitation's: every joint keeps its
/// speed limit (≤ 1.02), its torque (≤ τ₀) and, within `power_slack`, the peak positive power of
/// Hill's hyperbola, 0.0955 τ₀ ω_max (the power at the speed the actuator works at, a step's
/// start). Returns the fastest joint's speed ratio.
fn check_limits(scale: f64, count: u64, power_slack: f64) -> f64 {
    let setup = common::default_setup();
    let model =
        nac_sim::sim::model::RobotModel::load(&common::arm_urdf(), &Default::default()).unwrap();
    let limits: Vec<(f64, f64)> = model
        .joints()
        .iter()
        .filter(|j| j.is_actuated())
        .map(|j| (j.effort, j.velocity))
        .collect();
    let mut fastest: f64 = 0.0;
    for seed in 0..count {
        let params = wild_params(&setup, seed, scale);
        let o = run_swing(&setup, &params, false).unwrap().outcome;
        assert!(!o.diverged);
        fastest = fastest.max(o.max_joint_speed_ratio);
        assert!(o.max_joint_speed_ratio <= 1.02, "seed {seed}: {o:?}");
        for (k, (use_, (effort, speed))) in o.joints.iter().zip(&limits).enumerate() {
            assert!(
                use_.peak_power_w <= (1.0 + power_slack) * 0.0955 * effort * speed,
                "scale {scale}, seed {seed}, joint {k}: {use_:?}"
            );
            assert!(use_.max_torque_ratio <= 1.0 + 1e-6, "seed {seed}: {use_:?}");
        }
    }
    fastest
}

#[test]
fn joints_keep_their_speed_limit_and_hills_power_bound_whatever_is_asked() {
    // Weights perturbed about as the learner's exploration does, then 3000 away: far more than
    // the arm can do, which whips its wrists into their limits. Power stays under the hyperbola
    // (to rounding), speeds within their limits.
    check_limits(300.0, 12, 1e-6);
    let fastest = check_limits(3000.0, 12, 1e-6);
    // The wild swings do drive some joint to its limit (the test is not vacuous).
    assert!(fastest > 0.9, "fastest joint at {fastest} of its limit");
}

#[test]
fn position_limits_are_hit_and_counted() {
    let config = SceneConfig::default();
    let robot = config.load_robot().unwrap();
    let scene = Scene::build(&config, &robot, &START).unwrap();
    let mut sim = SwingSim::new(scene, &config, &ControlConfig::default(), false);
    // Ramp the elbow's target past its upper limit (0.05 rad), back, and past it again, gently
    // enough that the weak wrist keeps the hand clear of the forearm: the elbow stops twice.
    let mut target = START;
    let mut angle = START[3];
    for goal in [0.3, -0.6, 0.3] {
        for _ in 0..600 {
            angle += (goal - angle).clamp(-0.004, 0.004);
            target[3] = angle;
            sim.control_step(&target, &[0.0; 7]).unwrap();
        }
    }
    let (o, _) = sim.finish();
    assert!(o.strike.is_none(), "{:?}", o.strike);
    assert_eq!(o.joints[3].limit_hits, 2, "{:?}", o.joints[3]);
    // The elbow's sudden stops fling the bat about the weak wrist, whose yaw meets its stop too;
    // the total counts every joint's hits.
    let total: usize = o.joints.iter().map(|j| j.limit_hits).sum();
    assert_eq!(o.joint_limit_hits, total);
    assert!(total >= 2);
}

/// Holds `target` from the start pose for a second; returns the outcome.
fn drive_to(target: [f64; 7]) -> SwingOutcome {
    let config = SceneConfig::default();
    let robot = config.load_robot().unwrap();
    let scene = Scene::build(&config, &robot, &START).unwrap();
    let mut sim = SwingSim::new(scene, &config, &ControlConfig::default(), false);
    for _ in 0..1000 {
        sim.control_step(&target, &[0.0; 7]).unwrap();
    }
    sim.finish().0
}

#[test]
fn strikes_of_the_body_the_ground_and_the_tee_are_reported() {
    // The follow-through carried on into the trunk.
    let o = drive_to([1.4, 0.3, 0.0, -0.3, 0.0, 0.0, 0.0]);
    assert!(o.self_collision && !o.contact, "{:?}", o.strike);
    assert!(o.strike.unwrap().between.contains(&"torso".to_string()));
    // The arm straight down, away from the tee: the bat into the ground.
    let o = drive_to([-1.4, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(o.ground_strike && !o.contact, "{:?}", o.strike);
    // The swing's arc under the ball: the bat into the tee's post.
    let o = drive_to([0.1, 0.95, 0.0, -0.3, 0.0, 0.0, -0.2]);
    assert!(o.tee_strike && !o.contact, "{:?}", o.strike);
    assert_eq!(
        o.strike.unwrap().between,
        ["bat".to_string(), "tee".to_string()]
    );
}

#[test]
fn a_learning_run_counts_its_strikes_and_scores_them_below_any_miss() {
    let dir = tempfile::tempdir().unwrap();
    // Wide exploration makes many swings strike something.
    std::fs::write(dir.path().join("wide.json"), r#"{"sigma": 400}"#).unwrap();
    let out = common::nac_sim(
        dir.path(),
        &[
            "baseball",
            "--config",
            "wide.json",
            "--episodes",
            "60",
            "--rollouts",
            "60",
            "--no-rrd",
            "--summary",
            "s.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("s.json")).unwrap()).unwrap();
    let total = |key: &str| s[key].as_u64().unwrap();
    let strikes = total("self_collisions") + total("ground_strikes") + total("tee_strikes");
    assert!(strikes > 0, "{s}");
    let point = &s["curve"][0];
    assert_eq!(
        point["batch_self_collisions"].as_u64().unwrap()
            + point["batch_ground_strikes"].as_u64().unwrap()
            + point["batch_tee_strikes"].as_u64().unwrap(),
        strikes
    );
    assert!(s["max_joint_speed_ratio"].as_f64().unwrap() <= 1.02);
}

/// The bound the continuity test proves, per 0.1 ms of timing shift (a tenth of a physics step):
/// exit speed 0.02 m/s, launch and spray angle 0.1°, spin 20 rpm, distance 0.05 m.
const BOUNDS: [(&str, f64); 6] = [
    ("exit_speed_mps", 0.02),
    ("launch_angle_deg", 0.1),
    ("spray_angle_deg", 0.1),
    ("backspin_rpm", 20.0),
    ("sidespin_rpm", 20.0),
    ("flight_distance_m", 0.05),
];

fn figure(o: &SwingOutcome, name: &str) -> f64 {
    match name {
        "exit_speed_mps" => o.exit_speed_mps,
        "launch_angle_deg" => o.launch_angle_deg,
        "spray_angle_deg" => o.spray_angle_deg,
        "backspin_rpm" => o.backspin_rpm,
        "sidespin_rpm" => o.sidespin_rpm,
        "flight_distance_m" => o.flight_distance_m,
        "bat_speed_mps" => o.bat_speed_mps,
        _ => unreachable!(),
    }
}

#[test]
fn the_impact_varies_smoothly_with_sub_step_timing() {
    let setup = common::default_setup();
    let params = setup.dmp.param_vector();
    // Shift the whole swing by 0, 0.1, …, 1.0 ms: eleven swings across one physics step.
    let outcomes: Vec<SwingOutcome> = (0..=10)
        .map(|k| shifted_swing(&setup, &params, k as f64 * 1e-4))
        .collect();
    assert!(outcomes.iter().all(|o| o.contact && o.fair));
    for (name, bound) in BOUNDS {
        let values: Vec<f64> = outcomes.iter().map(|o| figure(o, name)).collect();
        let steps: Vec<f64> = values.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        let worst = steps.iter().copied().fold(0.0, f64::max);
        assert!(worst <= bound, "{name}: {values:?}");
    }
    // The impact time follows the shift: 1 ms of delay, 1 ms later (within 0.1 ms).
    let t0 = outcomes[0].contact_time_s.unwrap();
    let t10 = outcomes[10].contact_time_s.unwrap();
    assert!((t10 - t0 - 1e-3).abs() < 1e-4, "{t0} → {t10}");
}

#[test]
fn the_swing_agrees_with_a_ten_times_finer_physics_step() {
    let coarse = common::default_setup();
    let mut config = SwingConfig::default();
    config.scene.dt = 1e-4; // ten physics steps per 1 ms control period
    let fine = SwingSetup::load(config).unwrap();
    let params = coarse.dmp.param_vector();
    let a = run_swing(&coarse, &params, false).unwrap().outcome;
    let b = run_swing(&fine, &params, false).unwrap().outcome;
    assert!(a.contact && b.contact);
    // Tolerances: the implicit PD motors' response depends a little on the step (their impulse
    // is integrated per step), so the bat arrives slightly differently.
    for (name, tol) in [
        ("bat_speed_mps", 0.2),
        ("exit_speed_mps", 0.3),
        ("launch_angle_deg", 1.5),
        ("spray_angle_deg", 1.5),
        ("backspin_rpm", 150.0),
        ("flight_distance_m", 0.5),
    ] {
        let (x, y) = (figure(&a, name), figure(&b, name));
        assert!((x - y).abs() <= tol, "{name}: 1 ms {x}, 0.1 ms {y}");
    }
}

/// Carry (ft) of a launch from the tee in `air` (a scene configuration's JSON), with the
/// backspin of Nathan's trajectory calculator's default for its launch angle (rpm = −763 + 120·θ,
/// a fit to TrackMan batted balls).
fn carry_ft(mph: f64, angle: f64, scene: &SceneConfig) -> f64 {
    let launch = Launch {
        speed_mps: mph * 0.44704,
        launch_angle_deg: angle,
        spray_angle_deg: 0.0,
        backspin_rpm: -763.0 + 120.0 * angle,
        sidespin_rpm: 0.0,
    };
    let landing = fly_adaptive(
        &scene.projectile(),
        launch.state(scene.ball_rest()),
        MAX_FLIGHT_TIME,
        FLIGHT_SAMPLE_INTERVAL,
    );
    landing.point.x.hypot(landing.point.y) / FOOT
}

#[test]
fn the_flight_model_reproduces_measured_batted_balls() {
    let standard = SceneConfig::default();
    // David Ortiz, 1 May 2006: 120.7 mph at 37.7°, 460 ft in standard conditions (70 °F, no
    // wind), Hit Tracker (G. Rybarczyk), as quoted by the Boston Globe on 2 May 2006.
    let ortiz = carry_ft(120.7, 37.7, &standard);
    assert!(
        (ortiz / 460.0 - 1.0).abs() < 0.05,
        "Ortiz: {ortiz:.0} ft vs 460 ft"
    );
    // Nolan Arenado at Coors Field (1580 m), 17 Sep 2016: 103.9 mph at 35°, 444 ft (Statcast's
    // projected distance, MLB.com "Statcast of the Day").
    let mut coors = standard.clone();
    coors.air.atmosphere.elevation_m = 1580.0;
    let arenado = carry_ft(103.9, 35.0, &coors);
    assert!(
        (arenado / 444.0 - 1.0).abs() < 0.05,
        "Arenado: {arenado:.0} ft vs 444 ft"
    );
    // The trajectory calculator's own extreme: 122.4 mph (the hardest home run Hit Tracker
    // recorded) at its best angle, 75 °F at sea level, "a bit less than 515 ft".
    let mut warm = standard.clone();
    warm.air.atmosphere.temperature_c = 23.9;
    warm.air.atmosphere.elevation_m = 0.0;
    let best = (20..=35)
        .map(|a| carry_ft(122.4, a as f64, &warm))
        .fold(0.0, f64::max);
    assert!((best / 515.0 - 1.0).abs() < 0.02, "122.4 mph: {best:.0} ft");
    // Backspin's lift: a 100 mph fly ball at 28° with 2600 rpm carries a fifth farther than
    // without lift.
    let mut no_lift = standard.clone();
    no_lift.air.lift = false;
    let ratio = carry_ft(100.0, 28.0, &standard) / carry_ft(100.0, 28.0, &no_lift);
    assert!((1.15..1.4).contains(&ratio), "lift ratio {ratio}");
}

#[test]
fn the_flight_command_reports_carry_hang_time_apex_and_landing() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::nac_sim(
        dir.path(),
        &[
            "flight",
            "--speed",
            "44.7",
            "--launch-angle",
            "28",
            "--backspin-rpm",
            "2600",
            "--sidespin-rpm",
            "-500",
            "--summary",
            "f.json",
            "--rrd",
            "f.rrd",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for word in ["carry", "hang time", "apex", "landing point"] {
        assert!(stdout.contains(word), "{stdout}");
    }
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("f.json")).unwrap()).unwrap();
    let carry = s["carry_m"].as_f64().unwrap();
    assert!(carry > 110.0 && carry < 135.0, "{s}");
    assert!(s["hang_time_s"].as_f64().unwrap() > 4.0);
    assert!(s["apex_m"].as_f64().unwrap() > 20.0);
    // Negative sidespin curves the ball to the right (−Y).
    assert!(s["landing_point_m"][1].as_f64().unwrap() < -1.0, "{s}");
    assert!(std::fs::metadata(dir.path().join("f.rrd")).unwrap().len() > 1000);
    for (args, culprit) in [
        (
            vec!["flight", "--speed", "NaN", "--launch-angle", "20"],
            "--speed",
        ),
        (
            vec!["flight", "--speed", "40", "--launch-angle", "95"],
            "--launch-angle",
        ),
        (vec!["flight", "--launch-angle", "20"], "--speed"),
    ] {
        common::assert_refused(dir.path(), &args, culprit);
    }
}

/// `flight --bat-speed`: the impact model's square blow on the tee ball sends it off at
/// (1 + q) times the bat's speed, q the collision efficiency, near the 1.2 of Nathan's field
/// rule for wood bats (Nathan 2003, Am. J. Phys. 71:134: q ≈ 0.2); a lighter bat gives less (a
/// smaller effective mass), and the ball's flight starts at that exit speed. A bat that is a
/// robot's end link, or both speeds at once, is refused.
#[test]
fn a_bat_speed_sends_the_tee_ball_off_as_the_impact_model_says() {
    let dir = tempfile::tempdir().unwrap();
    let fly = |config: Option<&str>, bat_speed: &str| {
        let mut args = vec![
            "flight",
            "--bat-speed",
            bat_speed,
            "--launch-angle",
            "28",
            "--summary",
            "f.json",
        ];
        if let Some(text) = config {
            std::fs::write(dir.path().join("scene.json"), text).unwrap();
            args.extend(["--config", "scene.json"]);
        }
        let out = common::nac_sim(dir.path(), &args);
        assert!(out.status.success(), "{}", common::stderr(&out));
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("f.json")).unwrap()).unwrap();
        s
    };
    let wood = fly(None, "31");
    let q = wood["impact"]["collision_efficiency"].as_f64().unwrap();
    let exit = wood["impact"]["exit_speed_mps"].as_f64().unwrap();
    assert!((exit - (1.0 + q) * 31.0).abs() < 1e-9, "{wood}");
    assert!((exit / 31.0 / 1.2 - 1.0).abs() < 0.08, "exit {exit} m/s");
    assert_eq!(wood["launch"]["speed_mps"].as_f64().unwrap(), exit);
    assert!(
        wood["impact"]["bat"]
            .as_str()
            .unwrap()
            .starts_with("standard")
    );
    assert!(wood["carry_m"].as_f64().unwrap() > 80.0, "{wood}");
    let youth = fly(Some(r#"{"bat": "youth_tee_ball"}"#), "31");
    let q_youth = youth["impact"]["collision_efficiency"].as_f64().unwrap();
    assert!(q_youth < q, "youth {q_youth}, standard {q}");
    for (args, culprit) in [
        (
            vec![
                "flight",
                "--bat-speed",
                "31",
                "--speed",
                "40",
                "--launch-angle",
                "20",
            ],
            "--speed",
        ),
        (
            vec!["flight", "--bat-speed", "NaN", "--launch-angle", "20"],
            "--bat-speed",
        ),
    ] {
        common::assert_refused(dir.path(), &args, culprit);
    }
    std::fs::write(dir.path().join("own.json"), r#"{"bat": "end_link"}"#).unwrap();
    let out = common::nac_sim(
        dir.path(),
        &[
            "flight",
            "--bat-speed",
            "31",
            "--launch-angle",
            "20",
            "--config",
            "own.json",
        ],
    );
    assert!(!out.status.success());
    assert!(
        common::stderr(&out).contains("--bat-speed") && common::stderr(&out).contains("end_link"),
        "{}",
        common::stderr(&out)
    );
}

/// The actuators' default law (`auto`): Hill's hyperbola for the shipped arm, whose efforts are
/// human joint strengths; for any other URDF its limits as a motor's, the full effort up to the
/// speed limit (here the shipped arm under other joint names, as another vendor would name
/// them). The law reaches the swing: the renamed arm swings differently under its default and
/// under Hill's hyperbola set by hand.
#[test]
fn a_robots_urdf_limits_are_a_motors_and_the_shipped_arms_a_humans() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let text = std::fs::read_to_string(common::arm_urdf()).unwrap();
    std::fs::write(
        p.join("renamed.urdf"),
        text.replace(r#"<joint name=""#, r#"<joint name="other_"#),
    )
    .unwrap();
    std::fs::write(
        p.join("hill.json"),
        r#"{"scene": {"actuators": {"torque_velocity": {"kind": "hill", "curvature": 0.25}}}}"#,
    )
    .unwrap();
    let swing = |summary: &str, extra: &[&str]| {
        let mut args = vec!["swing", "--no-rrd", "--summary", summary];
        args.extend_from_slice(extra);
        let out = common::nac_sim(p, &args);
        assert!(out.status.success(), "{}", common::stderr(&out));
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(p.join(summary)).unwrap()).unwrap();
        (String::from_utf8_lossy(&out.stdout).to_string(), s)
    };
    let (shipped, _) = swing("shipped.json", &[]);
    assert!(
        shipped.contains("torque–speed     Hill's hyperbola, κ = 0.25 (human joint strengths)"),
        "{shipped}"
    );
    let (robot, motor) = swing("motor.json", &["--urdf", "renamed.urdf"]);
    assert!(
        robot.contains("torque–speed     constant, τ₀ up to the speed limit (the URDF's limits)"),
        "{robot}"
    );
    let (set, hill) = swing(
        "hill_set.json",
        &["--urdf", "renamed.urdf", "--config", "hill.json"],
    );
    assert!(
        set.contains("torque–speed     Hill's hyperbola, κ = 0.25\n"),
        "{set}"
    );
    assert_eq!(motor["contact"], true, "{motor}");
    assert_ne!(
        motor["flight_distance_m"], hill["flight_distance_m"],
        "the law did not reach the swing"
    );
}
