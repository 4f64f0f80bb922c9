//! The options that the diagnosis of plain eNAC's stall on the baseball task led to
//! (`examples/enac_stall.rs`, `cargo run --release --example enac_stall`; its figures are in
//! docs/notes/2026-12-23-enac-on-the-baseball-task.md): exploration back-off, the line search,
//! the ridge regression, leaving out penalised rollouts.

use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::policy::Policy;
use nac_sim::rng::Purpose;
use nac_sim::rollout::Rollout;
use nac_sim::tasks::baseball::{Baseball, SwingResult};
use nac_sim::train::{Streams, rollouts, thread_pool};

/// `n` exploring rollouts of `policy` on `pool` with noise streams `0..n` of seed 77.
fn explore(
    task: &Baseball,
    pool: &rayon::ThreadPool,
    policy: &Policy,
    n: u64,
) -> Vec<Rollout<SwingResult>> {
    let streams = Streams {
        seed: 77,
        purpose: Purpose::Rollout,
        prefix: &[],
    };
    rollouts(task, policy, pool, streams, n as usize, true).unwrap()
}

/// `train.exploration_backoff`: each policy step halving rejects narrows the exploration by the
/// factor (σ = 10 · 0.5^rejections in the saved policy), and the run still ends on a swing that
/// hits.
#[test]
fn exploration_backoff_narrows_sigma_at_each_rejection() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(
        p.join("backoff.json"),
        // Step halving alone (no line search), which a rejection narrows: σ 10, updates of
        // 10, the weights only, the plain regression.
        r#"{"sigma": 10, "arm_line_search": false, "learn_duration": false,
            "learner": {"ridge": false}, "train": {"rollouts": 10, "exploration_backoff": 0.5}}"#,
    )
    .unwrap();
    let out = crate::common::nac_sim(
        p,
        &[
            "baseball",
            "--config",
            "backoff.json",
            "--episodes",
            "300",
            "--no-rrd",
            "--summary",
            "s.json",
            "--policy-out",
            "p.json",
        ],
    );
    assert!(out.status.success(), "{}", crate::common::stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.join("s.json")).unwrap()).unwrap();
    let policy: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.join("p.json")).unwrap()).unwrap();
    let rejected = summary["rejected_policies"].as_u64().unwrap();
    let sigma = policy["policy"]["exploration"]["sigma"]["sigma"]
        .as_f64()
        .unwrap();
    assert!(rejected >= 1, "no step was rejected in 300 episodes");
    assert!(
        (sigma - 10.0 * 0.5f64.powi(rejected as i32)).abs() < 1e-9,
        "σ {sigma} after {rejected} rejections"
    );
    assert!(summary["final_distance_m"].as_f64().unwrap() > 15.0);
}

/// `train.line_search`: every update evaluates the step at each factor and moves only to a
/// better mean swing, so the curve of held policies never falls; its evaluation swings count as
/// episodes of the run's budget; the run is deterministic.
#[test]
fn line_search_moves_only_to_better_swings_and_counts_its_swings() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(
        p.join("search.json"),
        // Updates of 10 (the count below), the weights only, the plain regression.
        r#"{"sigma": 10, "learn_duration": false, "learner": {"ridge": false},
            "train": {"rollouts": 10, "line_search": [4, 1, 0.25], "exploration_backoff": 0.5}}"#,
    )
    .unwrap();
    let run = |summary: &str| {
        let out = crate::common::nac_sim(
            p,
            &[
                "baseball",
                "--config",
                "search.json",
                "--episodes",
                "200",
                "--no-rrd",
                "--summary",
                summary,
            ],
        );
        assert!(out.status.success(), "{}", crate::common::stderr(&out));
        let text = std::fs::read_to_string(p.join(summary)).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let summary = run("a.json");
    let curve = summary["curve"].as_array().unwrap();
    let distances: Vec<f64> = curve
        .iter()
        .map(|c| c["distance_m"].as_f64().unwrap())
        .collect();
    assert!(
        distances.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "{distances:?}"
    );
    let (first, last) = (distances[0], *distances.last().unwrap());
    assert!(last > first + 5.0, "{first} → {last} m");
    // The run ends when its swings (10 exploring + 3 searched per update once eNAC steps)
    // reach the budget, which a run of 20 updates without search would spend on exploring alone.
    let episodes = summary["episodes"].as_u64().unwrap();
    let updates = curve.len() as u64 - 1;
    assert!(
        (200..213).contains(&episodes)
            && updates < 20
            && (episodes - 10 * updates).is_multiple_of(3),
        "{episodes} swings in {updates} updates"
    );
    let again = run("b.json");
    assert_eq!(summary["curve"], again["curve"]);
}

/// `arm_line_search`: an arm whose demonstration is generated (here the shipped arm under other
/// joint names, so that the shipped demonstration does not fit) searches along its steps by
/// default, as every arm does, with the factors the summary reports, and spends
/// its searched swings from the budget; `"arm_line_search": false` gives the plain step back.
#[test]
fn an_arm_with_a_generated_demonstration_searches_along_its_steps_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let text = std::fs::read_to_string(crate::common::arm_urdf()).unwrap();
    std::fs::write(
        p.join("renamed.urdf"),
        text.replace(r#"<joint name=""#, r#"<joint name="other_"#),
    )
    .unwrap();
    std::fs::write(p.join("plain.json"), r#"{"arm_line_search": false}"#).unwrap();
    let run = |summary: &str, extra: &[&str]| {
        let mut args = vec![
            "baseball",
            "--urdf",
            "renamed.urdf",
            "--episodes",
            "150",
            "--no-rrd",
            "--summary",
            summary,
        ];
        args.extend_from_slice(extra);
        let out = crate::common::nac_sim(p, &args);
        assert!(out.status.success(), "{}", crate::common::stderr(&out));
        let stdout = String::from_utf8_lossy(&out.stdout).to_string();
        let text = std::fs::read_to_string(p.join(summary)).unwrap();
        (
            serde_json::from_str::<serde_json::Value>(&text).unwrap(),
            stdout,
        )
    };
    let (searched, stdout) = run("searched.json", &[]);
    assert_eq!(searched["line_search"], serde_json::json!([32.0, 8.0, 2.0]));
    assert!(stdout.contains("line search"), "{stdout}");
    // And its eNAC regression is ridge-regularised (`learner.ridge` left null).
    assert_eq!(searched["ridge"], serde_json::json!(true));
    assert!(stdout.contains("regression        ridge"), "{stdout}");
    let (episodes, updates) = (
        searched["episodes"].as_u64().unwrap(),
        searched["updates"].as_u64().unwrap(),
    );
    assert!(
        episodes >= 150 && episodes > 4 * updates,
        "{episodes} swings in {updates} updates"
    );
    let (plain, stdout) = run("plain.json.summary", &["--config", "plain.json"]);
    assert!(plain.get("line_search").is_none(), "{plain}");
    assert!(stdout.contains("step halving"), "{stdout}");
    assert_eq!(
        plain["episodes"].as_u64(),
        Some(152),
        "150 rounded up to updates of 4"
    );
    std::fs::write(p.join("plain_lsq.json"), r#"{"learner": {"ridge": false}}"#).unwrap();
    let (lsq, stdout) = run("lsq.json", &["--config", "plain_lsq.json"]);
    assert!(lsq.get("ridge").is_none(), "{lsq}");
    assert!(!stdout.contains("regression        ridge"), "{stdout}");
}

/// `learner.exclude_penalised`: a swing that strikes the tee before the ball returns
/// the strike cost whatever the swing was like; the task flags such a rollout as penalised, and
/// eNAC with the option fits its regression to the other rollouts alone, giving exactly the
/// estimate of a regression fed only those.
#[test]
fn enac_can_leave_penalised_swings_out_of_its_regression() {
    use nac_sim::learn::LearnerConfig;
    let exp = BaseballExperiment::default();
    let built = nac_sim::experiment::build(&exp).unwrap();
    let task = built.task;
    let mut policy = built.initial.clone();
    // Wide exploration around the imitation, so that some swings clip the tee.
    policy.exploration = nac_sim::policy::Exploration::Action {
        sigma: nac_sim::policy::Sigma::Fixed { sigma: 40.0 },
    };
    let pool = thread_pool(2).unwrap();
    let rollouts = pool.install(|| explore(&task, &pool, &policy, 90));
    for r in &rollouts {
        assert_eq!(
            r.trajectory.penalised,
            r.outcome.outcome.struck() || r.outcome.outcome.diverged
        );
    }
    let penalised = rollouts.iter().filter(|r| r.trajectory.penalised).count();
    assert!(
        (5..=30).contains(&penalised),
        "{penalised} of 90 swings at σ 40 penalised"
    );
    let config = |exclude| LearnerConfig {
        exclude_penalised: exclude,
        ..exp.learner.clone()
    };
    let all: Vec<_> = rollouts.iter().map(|r| &r.trajectory).collect();
    let kept: Vec<_> = all.iter().copied().filter(|t| !t.penalised).collect();
    let w = |config: LearnerConfig, batch: &[&nac_sim::rollout::Trajectory]| {
        let mut learner = config.build().unwrap();
        learner.update(batch, 1.0).unwrap().gradient
    };
    let excluded = w(config(true), &all);
    assert_eq!(excluded, w(config(false), &kept));
    assert_ne!(excluded, w(config(false), &all));
    // eNAC's alone: the other learners refuse it, naming the field.
    let err = LearnerConfig {
        algorithm: nac_sim::learn::Algorithm::Gpomdp,
        exclude_penalised: true,
        ..LearnerConfig::default()
    }
    .build()
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("exclude_penalised"), "{err}");
}
