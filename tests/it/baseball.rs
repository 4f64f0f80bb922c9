//! Learning the swing: a short fixed-seed run improves the flight distance and matches its
//! golden value; thread count does not change the result; the saved policy replays exactly;
//! bad options and bad policy files get clear errors.

use crate::common;

use std::fs;
use std::path::Path;

/// A short run: 200 swings of the defaults (updates of 4 exploring swings and a line search of 3
/// along each step, the searched swings counted in the budget), seed 1.
const SHORT_RUN: [&str; 4] = ["--episodes", "200", "--seed", "1"];
/// Its swings.
const SHORT_EPISODES: u64 = 200;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

fn learn(dir: &Path, threads: &str, summary: &str, policy: &str) -> serde_json::Value {
    let mut args = vec![
        "baseball",
        "--no-rrd",
        "--threads",
        threads,
        "--summary",
        summary,
        "--policy-out",
        policy,
    ];
    args.extend_from_slice(&SHORT_RUN);
    let out = common::nac_sim(dir, &args);
    assert!(out.status.success(), "{}", common::stderr(&out));
    // Not a terminal: plain progress lines, one per update and the final evaluation.
    let summary = json(&dir.join(summary));
    assert_eq!(
        common::stderr(&out)
            .lines()
            .filter(|l| l.starts_with("update "))
            .count(),
        summary["curve"].as_array().unwrap().len()
    );
    summary
}

/// Final distance of the short run (m): the default configuration, 202 swings in 31 updates,
/// seed 1 (eNAC's ridge regression carried with β = 0.9 over updates of 4, σ 20, the line search
/// at factors 32, 8 and 2, the learned duration, the implicit drive's saturation blended over
/// ±5 % of the cap). Change it only deliberately, saying why in the commit and in CHANGELOG.md.
const GOLDEN_FINAL_DISTANCE_M: f64 = 20.5210;
/// The distance plain eNAC (30 updates × 100 rollouts, afresh each update, the weights alone)
/// reaches after 3000 episodes (m); the default must get there within 600, as the paper's few
/// hundred episodes.
const PLAIN_ENAC_AT_3000_M: f64 = 16.73;
/// Tolerance (m). A learning run chains contact physics in f32, regressions and steps, and a
/// strike is a cliff in an exploring swing's return (−10 m instead of its distance): scaling the
/// demonstration by 1 ± 1e-14 … 1e-8 moves the result by at most 0.002 m in eight trials (the
/// line search keeps only better swings), and without the line search by up to 0.33 m. 0.5 m
/// stays above that spread, while a change of the learner, the noise or the physics moves the
/// result by metres.
const TOLERANCE_M: f64 = 0.5;
/// The short run must reach at least this far (m), and this many times the imitation's distance.
const FLOOR_M: f64 = 13.0;
const RATIO: f64 = 2.0;

#[test]
fn short_run_improves_the_swing_deterministically_and_replays_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let one = learn(dir.path(), "1", "one.json", "one_policy.json");
    let two = learn(dir.path(), "2", "two.json", "two_policy.json");

    // Thread count changes nothing but the wall time.
    let strip = |mut v: serde_json::Value| {
        let o = v.as_object_mut().unwrap();
        o.remove("wall_s");
        o.remove("threads");
        v
    };
    assert_eq!(strip(one.clone()), strip(two.clone()));
    assert_eq!(
        fs::read(dir.path().join("one_policy.json")).unwrap(),
        fs::read(dir.path().join("two_policy.json")).unwrap()
    );

    for key in [
        "task",
        "algorithm",
        "seed",
        "threads",
        "episodes",
        "initial_distance_m",
        "final_distance_m",
        "best_distance_m",
        "wall_s",
        "curve",
    ] {
        assert!(one.get(key).is_some(), "summary lacks {key}");
    }
    // The budget, spent in whole updates: at most one update's 7 swings beyond it.
    let episodes = one["episodes"].as_u64().unwrap();
    assert!(
        (SHORT_EPISODES..SHORT_EPISODES + 7).contains(&episodes),
        "{episodes} swings"
    );
    let curve = one["curve"].as_array().unwrap();
    let updates = curve.len() - 1;
    for key in ["update", "episodes", "distance_m", "return"] {
        assert!(curve[0].get(key).is_some(), "curve point lacks {key}");
    }
    let initial = one["initial_distance_m"].as_f64().unwrap();
    let last = one["final_distance_m"].as_f64().unwrap();
    assert!(
        (initial - 6.8191).abs() < 1e-2,
        "starts from the imitation swing: {initial}"
    );
    assert!(
        last > FLOOR_M && last > RATIO * initial,
        "{updates} updates improve the distance: {initial} → {last} m"
    );
    assert!(
        (last - GOLDEN_FINAL_DISTANCE_M).abs() < TOLERANCE_M,
        "final {last} m, golden {GOLDEN_FINAL_DISTANCE_M} m"
    );

    // The short run is the start of the default run (same seed and streams): it reaches plain
    // eNAC's 3000-episode distance within 600 episodes.
    let reached = curve
        .iter()
        .find(|p| p["distance_m"].as_f64().unwrap() >= PLAIN_ENAC_AT_3000_M)
        .map(|p| p["episodes"].as_u64().unwrap());
    assert!(reached.is_some_and(|e| e <= 600), "reached at {reached:?}");
    // The line search, as it claims: the curve holds the best policy (its return never falls); a
    // step no factor made better shows as the held policy evaluated again (the same return, bit
    // for bit, since the swing is deterministic) while every accepted step moved the return; the
    // summary counts the rejections. It acted in this run, and not on every step.
    let returns: Vec<f64> = curve
        .iter()
        .map(|p| p["return"].as_f64().unwrap())
        .collect();
    for w in returns.windows(2) {
        assert!(
            w[1] >= w[0],
            "the held return fell from {} to {}",
            w[0],
            w[1]
        );
    }
    let stepped: Vec<bool> = curve
        .iter()
        .map(|p| p["step_norm"].as_f64().unwrap() > 0.0)
        .collect();
    let held_again = (1..returns.len())
        .filter(|&i| stepped[i - 1] && returns[i].to_bits() == returns[i - 1].to_bits())
        .count();
    let rejected = one["rejected_policies"].as_u64().unwrap() as usize;
    assert_eq!(held_again, rejected, "returns {returns:?}");
    assert!(
        rejected > 0 && rejected < updates,
        "{rejected} of {updates} steps rejected"
    );

    // The saved policy replays the final distance exactly.
    let out = common::nac_sim(
        dir.path(),
        &[
            "swing",
            "--policy",
            "one_policy.json",
            "--no-rrd",
            "--summary",
            "replay.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let replay = json(&dir.path().join("replay.json"));
    assert_eq!(
        replay["flight_distance_m"].as_f64().unwrap().to_bits(),
        last.to_bits()
    );
    // The file says which episodic parameters it has; one written before it did (no
    // "episodic") replays alike, its layout inferred from their count.
    let mut policy = json(&dir.path().join("one_policy.json"));
    assert_eq!(
        policy["episodic"],
        serde_json::json!({"log_duration": true, "goal_offsets": false})
    );
    policy.as_object_mut().unwrap().remove("episodic");
    fs::write(dir.path().join("old_policy.json"), policy.to_string()).unwrap();
    let out = common::nac_sim(
        dir.path(),
        &[
            "swing",
            "--policy",
            "old_policy.json",
            "--no-rrd",
            "--summary",
            "old.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let old = json(&dir.path().join("old.json"));
    assert_eq!(
        old["flight_distance_m"].as_f64().unwrap().to_bits(),
        last.to_bits()
    );
}

#[test]
fn bad_options_get_clear_errors_and_leave_outputs_alone() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    fs::write(p.join("baseball.rrd"), b"old recording").unwrap();
    fs::write(p.join("baseball_policy.json"), b"old policy").unwrap();
    fs::write(p.join("neg.json"), r#"{"sigma": -3}"#).unwrap();
    fs::write(
        p.join("fresh.json"),
        r#"{"learner": {"forgetting": 0, "ridge": false}}"#,
    )
    .unwrap();
    fs::write(
        p.join("goal0.json"),
        r#"{"learn_goal": true, "goal_sigma": 0}"#,
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["baseball", "--rollouts", "0"], "--rollouts"),
        (
            vec!["baseball", "--rollouts", "20", "--config", "fresh.json"],
            "at least 58",
        ),
        (
            vec!["baseball", "--algo", "cmaes", "--exploration", "action"],
            "exploration",
        ),
        (vec!["baseball", "--episodes", "0"], "--episodes"),
        (vec!["baseball", "--algo", "ppo"], "--algo"),
        (vec!["baseball", "--algo", "lstdq"], "lstdq"),
        (vec!["baseball", "--seed", "NaN"], "--seed"),
        (vec!["baseball", "--config", "neg.json"], "sigma"),
        (vec!["baseball", "--config", "goal0.json"], "goal_sigma"),
    ];
    for (args, culprit) in cases {
        let out = common::nac_sim(p, &args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            common::stderr(&out)
        );
        let err = common::stderr(&out);
        assert!(
            err.contains(culprit),
            "{args:?} should name {culprit}: {err}"
        );
    }
    assert_eq!(fs::read(p.join("baseball.rrd")).unwrap(), b"old recording");
    assert_eq!(
        fs::read(p.join("baseball_policy.json")).unwrap(),
        b"old policy"
    );
}

#[test]
fn policy_files_of_the_wrong_size_or_another_arm_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let mut args = vec![
        "baseball",
        "--no-rrd",
        "--policy-out",
        "policy.json",
        "--episodes",
        "60",
        "--rollouts",
        "60",
    ];
    args.push("--threads");
    args.push("2");
    let out = common::nac_sim(p, &args);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let policy = json(&p.join("policy.json"));

    let mut short = policy.clone();
    short["policy"]["theta"].as_array_mut().unwrap().pop();
    fs::write(p.join("short.json"), serde_json::to_vec(&short).unwrap()).unwrap();
    let out = common::nac_sim(p, &["swing", "--policy", "short.json", "--no-rrd"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        common::stderr(&out).contains("short.json") && common::stderr(&out).contains("parameters"),
        "{}",
        common::stderr(&out)
    );

    let good = fs::read_to_string(common::arm_urdf()).unwrap();
    fs::write(
        p.join("other.urdf"),
        good.replace(r#"name="elbow""#, r#"name="knee""#),
    )
    .unwrap();
    let out = common::nac_sim(
        p,
        &[
            "swing",
            "--policy",
            "policy.json",
            "--urdf",
            "other.urdf",
            "--no-rrd",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = common::stderr(&out);
    assert!(err.contains("policy.json") && err.contains("knee"), "{err}");

    fs::write(p.join("garbage.json"), b"{\"format\": 3}").unwrap();
    let out = common::nac_sim(p, &["swing", "--policy", "garbage.json", "--no-rrd"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("garbage.json"));
}

/// A goal offset moves that joint's desired path towards the moved goal and leaves the others'
/// untouched (each joint's primitive is its own); a policy with an episodic layout no swing
/// takes is refused, naming it.
#[test]
fn a_learned_goal_offset_moves_where_that_joint_ends() {
    use nac_sim::tasks::baseball::{ThetaLayout, mean_swing, weights_policy};
    let setup = common::default_setup();
    let (plain, goal) = (
        ThetaLayout::new(&setup, false, false),
        ThetaLayout::new(&setup, false, true),
    );
    let dof = setup.dof();
    let params = setup.dmp.param_vector();
    let base = weights_policy(&setup, &params).unwrap();
    let mut offsets = vec![0.0; dof];
    offsets[1] = 0.1;
    let moved = weights_policy(&setup, &params)
        .unwrap()
        .with_episodic(offsets, vec![0.02; dof])
        .unwrap();
    let a = mean_swing(&setup, &plain, &base, true)
        .unwrap()
        .trace
        .unwrap();
    let b = mean_swing(&setup, &goal, &moved, true)
        .unwrap()
        .trace
        .unwrap();
    let (qa, qb) = (a.q_des.last().unwrap(), b.q_des.last().unwrap());
    let shift = qb[1] - qa[1];
    assert!(
        (0.08..=0.1 + 1e-9).contains(&shift),
        "joint 1's desired end moved by {shift} rad towards a goal 0.1 rad on"
    );
    for j in (0..dof).filter(|&j| j != 1) {
        for (ra, rb) in a.q_des.iter().zip(&b.q_des) {
            assert_eq!(ra[j].to_bits(), rb[j].to_bits(), "joint {j} moved");
        }
    }

    let odd = weights_policy(&setup, &params)
        .unwrap()
        .with_episodic(vec![0.0; 3], vec![0.1; 3])
        .unwrap();
    let err = mean_swing(&setup, &goal, &odd, false)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("3 episodic parameters"), "{err}");
    // A file that does not say which episodic parameters it has: inferred from their count,
    // refused where the count does not fit.
    let err = ThetaLayout::inferred(&setup, 3).err().unwrap().to_string();
    assert!(err.contains("3 episodic parameters"), "{err}");
    assert_eq!(
        ThetaLayout::inferred(&setup, 1).unwrap(),
        ThetaLayout::new(&setup, true, false)
    );
    assert_eq!(ThetaLayout::inferred(&setup, dof).unwrap(), goal);
}

/// Learning the goal with the duration (the ridge regression, so that eNAC steps within a few
/// batches): the summary reports both, the policy carries 1 + dof episodic parameters, and the
/// saved policy replays the final distance exactly.
#[test]
fn a_run_that_learns_the_goal_reports_it_and_replays_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    fs::write(
        p.join("goal.json"),
        r#"{"learn_goal": true, "learn_duration": true, "learner": {"ridge": true}}"#,
    )
    .unwrap();
    let out = common::nac_sim(
        p,
        &[
            "baseball",
            "--config",
            "goal.json",
            "--episodes",
            "60",
            "--no-rrd",
            "--summary",
            "s.json",
            "--policy-out",
            "pol.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("goal              learned, offsets ["),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let s = json(&p.join("s.json"));
    let offsets: Vec<f64> = s["goal_offset_rad"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g.as_f64().unwrap())
        .collect();
    assert_eq!(offsets.len(), 7);
    assert!(offsets.iter().all(|g| g.abs() <= 0.5), "{offsets:?}");
    assert!(offsets.iter().any(|g| *g != 0.0), "the goal never moved");
    assert!(s["duration_scale"].as_f64().is_some());
    let policy = json(&p.join("pol.json"));
    let theta = policy["policy"]["theta"].as_array().unwrap().len();
    assert_eq!(theta, 7 * 8 + 1 + 7, "weights, log-duration, goal offsets");

    let out = common::nac_sim(
        p,
        &[
            "swing",
            "--policy",
            "pol.json",
            "--no-rrd",
            "--summary",
            "r.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_eq!(
        json(&p.join("r.json"))["flight_distance_m"]
            .as_f64()
            .unwrap()
            .to_bits(),
        s["final_distance_m"].as_f64().unwrap().to_bits()
    );
}
