//! The full-body batter (`urdf/batter.urdf`): its segments are de Leva's (1996, Table 4, males)
//! as the URDF's header cites them, its shoulders stand where Winter's (2009, Fig. 4.1) put them,
//! its joint ranges are the AAOS's normal values, the generator writes the shipped files, and
//! it holds a bat and meets the ball with its lead arm and trunk.

use crate::common;

use nac_sim::sim::ids::LinkId;
use nac_sim::sim::model::RobotModel;
use nac_sim::sim::second_hand::SecondHandConfig;
use nac_sim::sim::urdf::RobotSpec;
use nac_sim::tasks::baseball::SwingConfig;
use nac_sim::tasks::baseball::demo::load_and_generate;

/// De Leva's reference male: stature (m) and mass (kg).
const STATURE: f64 = 1.741;
const MASS: f64 = 73.0;

/// De Leva (1996), Table 4, males, typed here from the paper independently of the generator:
/// link, length (m), mass share, centre of mass share of the length from the first endpoint,
/// radii of gyration (shares of the length) about the sagittal, transverse and longitudinal axes,
/// and whether the link is a limb segment (length along its X, anterior side along its Z) or a
/// trunk segment (longitudinal along Z, the first endpoint at the top).
struct Segment(&'static str, f64, f64, f64, [f64; 3], bool);

const SEGMENTS: [Segment; 9] = [
    Segment("head", 0.2429, 0.0694, 0.5002, [0.303, 0.315, 0.261], false),
    Segment(
        "upper_trunk",
        0.2421,
        0.1596,
        0.5066,
        [0.505, 0.320, 0.465],
        false,
    ),
    Segment(
        "middle_trunk",
        0.2155,
        0.1633,
        0.4502,
        [0.482, 0.383, 0.468],
        false,
    ),
    Segment(
        "pelvis",
        0.1457,
        0.1117,
        0.6115,
        [0.615, 0.551, 0.587],
        false,
    ),
    Segment(
        "lead_upper_arm",
        0.2817,
        0.0271,
        0.5772,
        [0.285, 0.269, 0.158],
        true,
    ),
    Segment(
        "lead_forearm",
        0.2689,
        0.0162,
        0.4574,
        [0.276, 0.265, 0.121],
        true,
    ),
    Segment(
        "lead_hand",
        0.0862,
        0.0061,
        0.7900,
        [0.628, 0.513, 0.401],
        true,
    ),
    Segment(
        "trail_upper_arm",
        0.2817,
        0.0271,
        0.5772,
        [0.285, 0.269, 0.158],
        true,
    ),
    Segment(
        "trail_forearm",
        0.2689,
        0.0162,
        0.4574,
        [0.276, 0.265, 0.121],
        true,
    ),
];

fn batter() -> RobotSpec {
    RobotSpec::load(
        &common::root().join("urdf/batter.urdf"),
        &Default::default(),
    )
    .unwrap()
}

/// Every segment's mass, centre of mass and principal moments are de Leva's for 73 kg, to the
/// URDF's printed precision (6 significant digits: a relative 1e-5); the whole body weighs
/// 73 kg plus the ten 10 g joint housings.
#[test]
fn every_segment_is_de_levas_male() {
    let spec = batter();
    for Segment(name, length, share, cm, radii, limb) in SEGMENTS {
        let link = &spec.links()[spec.link_id(name).unwrap()];
        let inertial = link.inertial.as_ref().unwrap();
        let mass = share * MASS;
        assert!(
            (inertial.mass - mass).abs() < 1e-5 * mass,
            "{name}: {} kg",
            inertial.mass
        );
        let at = inertial.origin.translation.vector;
        let expected = if limb {
            nalgebra::Vector3::new(cm * length, 0.0, 0.0)
        } else {
            // A trunk segment's frame is at its lower end; its centre of mass is measured from
            // its upper end.
            nalgebra::Vector3::new(0.0, 0.0, (1.0 - cm) * length)
        };
        assert!(
            (at - expected).norm() < 1e-6,
            "{name}: centre of mass at {at:?}"
        );
        let moment = |r: f64| mass * (r * length).powi(2);
        let [sag, trans, long] = radii.map(moment);
        let diagonal = if limb {
            [long, trans, sag]
        } else {
            [sag, trans, long]
        };
        for (axis, want) in diagonal.iter().enumerate() {
            let got = inertial.inertia[(axis, axis)];
            assert!(
                (got - want).abs() < 1e-5 * want,
                "{name}: I[{axis}] {got} vs {want}"
            );
        }
    }
    let total: f64 = spec
        .links()
        .iter()
        .filter_map(|l| l.inertial.as_ref())
        .map(|i| i.mass)
        .sum();
    assert!((total - (MASS + 10.0 * 0.01)).abs() < 1e-3, "{total} kg");
}

/// Upright at q = 0, the landmarks sit at the heights de Leva's lengths stack to from the
/// vertex (CERV 0.2429 m below it, MIDH 0.6033 m below CERV), and the shoulder joint centres
/// at Winter's 0.818 H, 0.1295 H either side.
#[test]
fn standing_the_batter_has_de_levas_stature_and_winters_shoulders() {
    let model = RobotModel::of(&batter()).unwrap();
    let poses = model.link_poses(&vec![0.0; model.dof()]);
    let at = |name: &str| poses[model.link_index(name).unwrap()].translation.vector;
    assert!((at("head").z - (STATURE - 0.2429)).abs() < 1e-9);
    assert!((at("pelvis").z - (STATURE - 0.2429 - 0.6033)).abs() < 1e-9);
    for (side, y) in [("lead", 1.0), ("trail", -1.0)] {
        let shoulder = at(&format!("{side}_upper_arm"));
        assert!(
            (shoulder.z - 0.818 * STATURE).abs() < 1e-9,
            "{side}: {shoulder:?}"
        );
        // The URDF prints lengths to the micrometre.
        assert!((shoulder.y - y * 0.259 * STATURE / 2.0).abs() < 1e-6);
        // The arm hangs: the wrist is the arm's length straight below the shoulder.
        let wrist = at(&format!("{side}_hand"));
        assert!(
            (shoulder - wrist - nalgebra::Vector3::new(0.0, 0.0, 0.2817 + 0.2689)).norm() < 1e-9
        );
    }
}

/// Each driven joint's range is the AAOS's normal one, in the direction its name gives: from
/// q = 0, flexing the shoulder raises the hand forward, abducting it raises the hand out to its
/// own side, flexing the elbow brings the hand forward.
#[test]
fn joint_directions_follow_their_names() {
    let model = RobotModel::of(&batter()).unwrap();
    let names = model.actuated_joint_names();
    let hand_after = |joint: &str, angle: f64, hand: &str| {
        let mut q = vec![0.0; model.dof()];
        q[names.iter().position(|n| n == joint).unwrap()] = angle;
        model.link_poses(&q)[model.link_index(hand).unwrap()]
            .translation
            .vector
    };
    for (side, out) in [("lead", 1.0), ("trail", -1.0)] {
        let hand = format!("{side}_hand");
        let rest = hand_after("pelvis_rotation", 0.0, &hand);
        let flexed = hand_after(&format!("{side}_shoulder_flexion"), 1.0, &hand);
        assert!(
            flexed.x > rest.x + 0.3,
            "{side}: shoulder flexion {flexed:?}"
        );
        let abducted = hand_after(&format!("{side}_shoulder_abduction"), 1.0, &hand);
        assert!(
            out * (abducted.y - rest.y) > 0.3,
            "{side}: abduction {abducted:?}"
        );
        let elbow = hand_after(&format!("{side}_elbow"), 1.0, &hand);
        assert!(elbow.x > rest.x + 0.15, "{side}: elbow flexion {elbow:?}");
    }
    // Turning the pelvis and the trunk positively swings the lead hand toward the field (+Y of
    // the stance turns toward -X: counter-clockwise seen from above).
    let rest = hand_after("pelvis_rotation", 0.0, "lead_hand");
    for joint in ["pelvis_rotation", "trunk_rotation"] {
        let turned = hand_after(joint, 0.5, "lead_hand");
        assert!(turned.x < rest.x - 0.05, "{joint}: {turned:?}");
    }
    let lower = |name: &str| {
        let j = model.joints().iter().find(|j| j.name == name).unwrap();
        (j.lower.to_degrees(), j.upper.to_degrees())
    };
    for (name, lo, hi) in [
        ("trunk_rotation", -45.0, 45.0),
        ("lead_elbow", -3.0, 150.0),
        ("trail_wrist_deviation", -30.0, 20.0),
        ("lead_shoulder_flexion", -60.0, 180.0),
    ] {
        let (l, h) = lower(name);
        assert!(
            (l - lo).abs() < 1e-4 && (h - hi).abs() < 1e-4,
            "{name}: [{l}, {h}]"
        );
    }
}

/// `scripts/batter_urdf.py` writes the shipped URDF and SRDF byte for byte: the files are the
/// tables' and nobody's hand edit.
#[test]
fn the_generator_writes_the_shipped_files() {
    let dir = tempfile::tempdir().unwrap();
    let (urdf, srdf) = (dir.path().join("b.urdf"), dir.path().join("b.srdf"));
    let out = std::process::Command::new("python3")
        .arg(common::root().join("scripts/batter_urdf.py"))
        .args([&urdf, &srdf])
        .output()
        .expect("python3 runs");
    assert!(out.status.success(), "{}", common::stderr(&out));
    for (written, shipped) in [(urdf, "urdf/batter.urdf"), (srdf, "urdf/batter.srdf")] {
        assert!(
            std::fs::read(&written).unwrap()
                == std::fs::read(common::root().join(shipped)).unwrap(),
            "{shipped} differs from what scripts/batter_urdf.py writes"
        );
    }
}

/// The batter with its SRDF, standing 0.85 m from the tee, the bat in its lead hand alone.
fn one_handed() -> SwingConfig {
    let mut config = SwingConfig::default();
    config.scene.urdf = "urdf/batter.urdf".into();
    config.scene.srdf = Some("urdf/batter.srdf".into());
    config.scene.end_link = "lead_hand".into();
    config.scene.auto_mount = Some(false);
    config.scene.mount_position = [0.0, 0.85, 0.0];
    config
}

/// Standing beside the tee with its SRDF, the batter holds the standard bat in its lead hand
/// and the demonstration generated for its lead arm and trunk (11 joints; the trail arm held)
/// meets the ball.
#[test]
fn the_batter_holds_a_bat_and_meets_the_ball_with_its_lead_arm() {
    let config = one_handed();
    let robot = config.scene.load_robot().unwrap();
    assert_eq!(robot.model.dof(), 11);
    let held = robot.held.as_ref().expect("a bat in the lead hand");
    assert_eq!(held.spec.length, 0.84, "{held}");
    assert!(robot.end_link > LinkId::new(0));
    let generated = load_and_generate(&config).unwrap();
    assert!(generated.outcome.contact, "{:?}", generated.outcome.strike);
    assert!(generated.outcome.flight_distance_m > 0.0);
}

/// The two-handed grip: the bat in the lead hand across the palm, the trail hand on the handle
/// one hand's breadth (the hand box's 0.08 m) above it, the bottom hand against the knob as in
/// the normal grip of Escamilla et al. (2009, J. Appl. Biomech. 25:203).
fn two_handed() -> SwingConfig {
    let mut config = one_handed();
    config.scene.grip = Some([0.065, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    config.scene.second_hand = Some(SecondHandConfig {
        link: "trail_hand".into(),
        grip: [0.065, 0.0, 0.0],
        from_knob: 0.13,
    });
    config
}

/// Both hands hold the bat through the swing: both arms are driven (18 joints), the generated
/// demonstration puts the trail hand on the handle at every sample, and in the simulated swing
/// the ball joint keeps the hand on the bat within 1 mm (Rapier's solver closing the loop each
/// step) while the swing meets the ball; the grip force it reports is a hand's, between the
/// bat's weight share and a strong grip (500 N, about the strongest men's hand-grip
/// dynamometer readings).
#[test]
fn both_hands_hold_the_bat_through_the_swing() {
    let config = two_handed();
    let robot = config.scene.load_robot().unwrap();
    assert_eq!(robot.model.dof(), 18);
    let hand = robot.second_hand.as_ref().expect("a second hand");
    assert!((hand.on_bat - robot.bat.knob).norm() > 0.12);
    let generated = load_and_generate(&config).unwrap();
    let outcome = &generated.outcome;
    assert!(outcome.contact, "{:?}", outcome.strike);
    let grip = outcome.second_hand.expect("the grip is reported");
    assert!(grip.largest_gap_m < 1e-3, "{grip:?}");
    assert!(
        grip.peak_force_n > 1.0 && grip.peak_force_n < 500.0,
        "{grip:?}"
    );
    // The one-handed batter reports no grip.
    let mut one = two_handed();
    one.scene.second_hand = None;
    let generated = load_and_generate(&one).unwrap();
    assert!(generated.outcome.second_hand.is_none());
}

/// A second hand the URDF lacks, or one holding past the bat's tip, is refused naming the field.
#[test]
fn a_bad_second_hand_is_refused_by_name() {
    let mut config = two_handed();
    if let Some(hand) = &mut config.scene.second_hand {
        hand.link = "third_hand".into();
    }
    let e = config.scene.load_robot().unwrap_err().to_string();
    assert!(
        e.contains("second_hand.link") && e.contains("third_hand"),
        "{e}"
    );
    let mut config = two_handed();
    if let Some(hand) = &mut config.scene.second_hand {
        hand.from_knob = 2.0;
    }
    let e = config.scene.load_robot().unwrap_err().to_string();
    assert!(e.contains("second_hand.from_knob"), "{e}");
}

/// `--batter human` swings the shipped full-body batter from any folder: both hands on the bat,
/// 18 joints, the kinematic sequence of pelvis, trunk, lead arm and bat reported, each peak
/// within the swing up to the impact.
#[test]
fn the_human_batter_swings_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args([
            "swing",
            "--batter",
            "human",
            "--no-rrd",
            "--summary",
            "s.json",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("(18 joints)"), "{text}");
    assert!(
        text.contains("second hand") && text.contains("sequence"),
        "{text}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("s.json")).unwrap()).unwrap();
    let contact = summary["contact_time_s"].as_f64().expect("it hits");
    let links: Vec<&str> = summary["sequence"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let (speed, at) = (
                p["peak_speed_radps"].as_f64().unwrap(),
                p["time_s"].as_f64().unwrap(),
            );
            assert!(speed > 1.0 && speed < 200.0, "{p}");
            // Up to the end of the physics step (1 ms) in which the bat meets the ball.
            assert!(at > 0.0 && at <= contact + 1e-3 + 1e-9, "{p}");
            p["link"].as_str().unwrap()
        })
        .collect();
    assert_eq!(links, ["pelvis", "upper_trunk", "lead_upper_arm", "bat"]);
    assert!(summary["second_hand"]["largest_gap_m"].as_f64().unwrap() < 1e-3);
}

/// A sequence segment the robot lacks is refused naming its place in the list.
#[test]
fn an_unknown_sequence_link_is_refused_by_name() {
    let mut config = two_handed();
    config.scene.sequence = vec!["pelvis".into(), "tail".into()];
    let e = load_and_generate(&config).unwrap_err().to_string();
    assert!(e.contains("sequence[1]") && e.contains("tail"), "{e}");
}

/// The two-handed batter learns with the same learner, and its run is the same on one thread as
/// on two (the closed chain's solve is as deterministic as the tree's); a few updates already
/// carry the ball farther than the imitation swing.
#[test]
fn the_human_batter_learns_the_same_on_one_thread_as_on_two() {
    let dir = tempfile::tempdir().unwrap();
    let run = |threads: &str| {
        let summary = format!("{threads}.json");
        let out = common::nac_sim(
            dir.path(),
            &[
                "baseball",
                "--batter",
                "human",
                "--episodes",
                "40",
                "--seed",
                "3",
                "--no-rrd",
                "--threads",
                threads,
                "--summary",
                &summary,
                "--policy-out",
                &format!("{threads}_policy.json"),
                "--run-dir",
                &format!("{threads}_run"),
            ],
        );
        assert!(out.status.success(), "{}", common::stderr(&out));
        let mut v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join(&summary)).unwrap()).unwrap();
        let o = v.as_object_mut().unwrap();
        o.remove("wall_s");
        o.remove("threads");
        v
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one, two);
    let final_m = one["final_distance_m"].as_f64().unwrap();
    let imitation_m = one["initial_distance_m"].as_f64().unwrap();
    assert!(final_m > imitation_m, "{imitation_m} → {final_m} m");
}

/// The recording's kinematic-sequence plot (each segment's speed from its successive poses)
/// agrees with the outcome's peaks (Rapier's angular speeds at the end of each step): its
/// largest value up to the impact is within 5 % of the reported peak. (Their times need not
/// agree: a pose difference averages over a step, and the end-of-step speed can depart from
/// that average for a step, by 12 % for the pelvis of the imitation swing.)
#[test]
fn the_recorded_segment_speeds_peak_as_the_outcome_reports() {
    let mut config = SwingConfig::default();
    config.scene = config.scene.with_human_batter();
    let setup = std::sync::Arc::new(nac_sim::tasks::baseball::SwingSetup::load(config).unwrap());
    let result =
        nac_sim::tasks::baseball::run_swing(&setup, &setup.dmp.param_vector(), true).unwrap();
    let trace = result.trace.as_ref().unwrap();
    let contact = result.outcome.contact_time_s.expect("it hits");
    let bodies = &setup.model.scene().sequence;
    assert_eq!(bodies.len(), result.outcome.sequence.len());
    for ((link, body), peak) in bodies.iter().zip(&result.outcome.sequence) {
        let speeds = trace.angular_speeds(*body);
        let largest = speeds
            .iter()
            .filter(|(t, _)| *t <= contact + 1e-3)
            .fold(0.0f64, |m, (_, w)| m.max(*w));
        let near = |w: f64| (w - peak.peak_speed_radps).abs() < 0.05 * peak.peak_speed_radps;
        assert!(
            near(largest),
            "{link}: recorded {largest} rad/s, reported {peak:?}"
        );
    }
}

/// The batter's demonstration is a hitter's: the pelvis and trunk turn on their own schedules
/// (`scene.demo_turns`), the arms placed around them, and the imitation swing that comes of it
/// peaks in the order of Welch et al. (1995): pelvis, then upper trunk, then the lead arm, then
/// the bat, each faster than the one before, and meets the ball.
#[test]
fn the_batters_demonstration_turns_the_hips_then_the_trunk_then_the_bat() {
    let mut config = SwingConfig::default();
    config.scene = config.scene.with_human_batter();
    assert_eq!(config.scene.demo_turns.len(), 2);
    let generated = load_and_generate(&config).unwrap();
    let outcome = &generated.outcome;
    assert!(outcome.contact, "{:?}", outcome.strike);
    let peaks = &outcome.sequence;
    let links: Vec<&str> = peaks.iter().map(|p| p.link.as_str()).collect();
    assert_eq!(links, ["pelvis", "upper_trunk", "lead_upper_arm", "bat"]);
    for pair in peaks.windows(2) {
        assert!(pair[0].time_s < pair[1].time_s, "{peaks:?}");
        assert!(
            pair[0].peak_speed_radps < pair[1].peak_speed_radps,
            "{peaks:?}"
        );
    }
}

/// A turn of a joint the batter does not drive, or one past its joint's range, is refused,
/// naming the field and the joint.
#[test]
fn a_turn_of_an_unknown_joint_or_past_its_range_is_refused_by_name() {
    let mut config = SwingConfig::default();
    config.scene = config.scene.with_human_batter();
    config.scene.demo_turns[1].joint = "tail_wag".into();
    let e = load_and_generate(&config).unwrap_err().to_string();
    assert!(
        e.contains("demo_turns[1].joint") && e.contains("tail_wag"),
        "{e}"
    );
    let mut config = SwingConfig::default();
    config.scene = config.scene.with_human_batter();
    // The pelvis turns ±90° on the stance.
    config.scene.demo_turns[0].to_deg = 120.0;
    let e = load_and_generate(&config).unwrap_err().to_string();
    assert!(
        e.contains("demo_turns[0].to_deg") && e.contains("pelvis_rotation"),
        "{e}"
    );
}
