//! Why plain eNAC stalls on the baseball task: the diagnosis, kept so that anyone can rerun it
//! (`cargo test --release -- --ignored enac_stall --nocapture`, about 2 minutes on 2 cores; its
//! figures are in docs/notes/2026-12-23-enac-on-the-baseball-task.md), and the options it led to.
//!
//! It runs the default `baseball` experiment with a given learner configuration, takes the best
//! policy θ* it reached, and there measures
//! - the eNAC estimate w from fresh rollouts at θ* (no forgetting), and its Fisher estimate F;
//!   and the same estimate without the rollouts scored with the tee's penalty;
//! - the finite-difference gradient g of the *mean* swing's return (central, h = 0.5 forcing
//!   units on each weight), and whether w ascends it (gᵀw > 0);
//! - the mean swing's return and the *expected* return under the exploration noise (the same
//!   noise draws at every point) along the natural step θ* + s·w/√(wᵀFw), s the step length in
//!   the Fisher metric;
//! - what the noisy rollouts at θ* return: how many strike the tee, what the effort term costs.

use std::sync::Arc;

use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::experiment::{RunOptions, run};
use nac_sim::learn::enac::{Enac, EnacStatistics};
use nac_sim::policy::Policy;
use nac_sim::rng::{Purpose, stream};
use nac_sim::rollout::{Rollout, run_episode};
use nac_sim::tasks::baseball::{Baseball, SwingResult};
use nac_sim::train::{Observers, thread_pool};
use nalgebra::DVector;
use rayon::prelude::*;

/// `n` exploring rollouts of `policy` with noise streams `0..n` of seed 77.
fn explore(task: &Baseball, policy: &Policy, n: u64) -> Vec<Rollout<SwingResult>> {
    (0..n)
        .into_par_iter()
        .map(|k| {
            let mut rng = stream(77, Purpose::Rollout, &[k]);
            run_episode(task, policy, &mut rng, true).unwrap()
        })
        .collect()
}

/// The mean swing's return of `policy`.
fn mean_return(task: &Baseball, policy: &Policy) -> (f64, f64) {
    let mut rng = stream(0, Purpose::Evaluation, &[0]);
    let r = run_episode(task, policy, &mut rng, false).unwrap();
    (
        r.trajectory.discounted_return(1.0),
        r.outcome.outcome.flight_distance_m,
    )
}

fn with_theta(policy: &Policy, theta: &DVector<f64>) -> Policy {
    let mut p = policy.clone();
    p.theta.copy_from_slice(theta.as_slice());
    p
}

/// The diagnosis at the stall of the experiment `exp`.
fn diagnose(label: &str, exp: &BaseballExperiment, task: &Baseball) {
    let pool = thread_pool(2).unwrap();
    let finished = run(exp, &pool, RunOptions::default(), Observers::new()).unwrap();
    let (best, best_r) = finished.run.best.clone().unwrap();
    let rejected = finished.run.curve.iter().filter(|p| !p.applied).count();
    println!(
        "== {label}: best return {best_r:.3} after {} updates, {rejected} rejected",
        finished.run.update
    );
    for sigma in [10.0, 4.0, 2.0, 1.0] {
        let mut at = best.clone();
        at.theta.truncate(at.gain_dim());
        at.exploration = nac_sim::policy::Exploration::Action {
            sigma: nac_sim::policy::Sigma::Fixed { sigma },
        };
        println!("-- action σ {sigma}");
        probe(exp, task, &pool, &at, sigma == 10.0);
    }
}

/// The measurements at `best`.
fn probe(
    exp: &BaseballExperiment,
    task: &Baseball,
    pool: &rayon::ThreadPool,
    best: &Policy,
    lines: bool,
) {
    let best = best.clone();
    let theta = DVector::from_column_slice(&best.theta);
    let d = theta.len();
    pool.install(|| {
        let rollouts = explore(task, &best, 200);
        let mut stats = EnacStatistics::default();
        for r in &rollouts {
            stats.add(&r.trajectory.discounted_score(1.0), r.trajectory.discounted_return(1.0));
        }
        let solution = Enac::solve_statistics(&stats).unwrap();
        let w = solution.w;
        let fisher = stats.fisher();
        let unit = &w / (w.transpose() * &fisher * &w)[0].sqrt();
        let returns: Vec<f64> = rollouts.iter().map(|r| r.trajectory.discounted_return(1.0)).collect();
        let tee = rollouts.iter().filter(|r| r.outcome.outcome.tee_strike).count();
        let missed = rollouts.iter().filter(|r| !r.outcome.outcome.contact).count();
        let effort: f64 = rollouts.iter().map(|r| r.outcome.effort).sum::<f64>() / 200.0;
        let mean_noisy = returns.iter().sum::<f64>() / 200.0;
        let (r0, dist0) = mean_return(task, &best);
        println!(
            "   at θ*: mean swing return {r0:.3} ({dist0:.3} m); 200 noisy rollouts: mean return {mean_noisy:.3}, J {:.3}, {tee} tee strikes, {missed} without contact, effort {effort:.0} (×cost {:.3})",
            solution.j,
            effort * exp.swing.effort_cost
        );
        // The mean swing's gradient by central differences.
        let h = 0.5;
        let g: Vec<f64> = (0..d)
            .into_par_iter()
            .map(|k| {
                let mut up = theta.clone();
                up[k] += h;
                let mut down = theta.clone();
                down[k] -= h;
                (mean_return(task, &with_theta(&best, &up)).0
                    - mean_return(task, &with_theta(&best, &down)).0)
                    / (2.0 * h)
            })
            .collect();
        let g = DVector::from_vec(g);
        let cos = g.dot(&w) / (g.norm() * w.norm());
        // The same regression without the penalised rows (`learner.exclude_penalised`).
        let mut kept = EnacStatistics::default();
        for r in rollouts.iter().filter(|r| !r.trajectory.penalised) {
            kept.add(&r.trajectory.discounted_score(1.0), r.trajectory.discounted_return(1.0));
        }
        let wk = Enac::solve_statistics(&kept).unwrap().w;
        let kunit = &wk / (wk.transpose() * &kept.fisher() * &wk)[0].sqrt();
        println!(
            "   without the {} penalised rows: cos(g, w) {:.3}; gᵀ(natural step of 1) {:.4}",
            rollouts.len() - kept.rows,
            g.dot(&wk) / (g.norm() * wk.norm()),
            g.dot(&kunit)
        );
        println!(
            "   mean-swing gradient |g| {:.4}; gᵀw {:.4e} (cos {cos:.3}); gᵀ(natural step of 1) {:.4}",
            g.norm(),
            g.dot(&w),
            g.dot(&unit)
        );
        if !lines {
            return;
        }
        // Along the natural step: mean swing, and expected return with common noise draws.
        for s in [-1.0, -0.25, -0.0625, 0.0625, 0.25, 0.5, 1.0] {
            let at = &theta + &unit * s;
            let p = with_theta(&best, &at);
            let (r, dist) = mean_return(task, &p);
            let noisy = explore(task, &p, 60);
            let expected = noisy.iter().map(|r| r.trajectory.discounted_return(1.0)).sum::<f64>() / 60.0;
            let tee = noisy.iter().filter(|r| r.outcome.outcome.tee_strike).count();
            let dist_noisy = noisy.iter().map(|r| r.outcome.outcome.flight_distance_m).sum::<f64>() / 60.0;
            println!(
                "   s {s:+.4}: mean swing {r:.3} ({dist:.3} m), expected {expected:.3} ({dist_noisy:.3} m, {tee}/60 tee)"
            );
        }
        let base = explore(task, &best, 60);
        let expected0 = base.iter().map(|r| r.trajectory.discounted_return(1.0)).sum::<f64>() / 60.0;
        println!("   s 0: expected {expected0:.3}");
        // And along the mean-swing gradient itself, in the same metric.
        let gunit = &g / (g.transpose() * &fisher * &g)[0].sqrt();
        for s in [0.0625, 0.25, 1.0] {
            let (r, dist) = mean_return(task, &with_theta(&best, &(&theta + &gunit * s)));
            println!("   along g, s {s:+.4}: mean swing {r:.3} ({dist:.3} m)");
        }
    });
}

#[test]
#[ignore = "the stall's diagnosis: about 2 minutes; run with --ignored --nocapture"]
fn enac_stall() {
    // Plain eNAC: σ 10 fixed, updates of 10, the weights alone, every row in the plain
    // regression, step halving without a search.
    let mut exp = BaseballExperiment {
        learn_sigma: false,
        sigma: 10.0,
        learn_duration: false,
        arm_line_search: false,
        ..BaseballExperiment::default()
    };
    exp.train.rollouts = 10;
    exp.learner.exclude_penalised = false;
    exp.learner.ridge = Some(false);
    let built = nac_sim::experiment::build(&exp).unwrap();
    let task = Arc::new(built.task);
    diagnose("default eNAC", &exp, &task);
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
    let rollouts = pool.install(|| explore(&task, &policy, 90));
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
