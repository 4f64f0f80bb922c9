//! Why plain eNAC stalls on the baseball task: the diagnosis, kept so that anyone can rerun it
//! (`cargo run --release --example enac_stall`, about 2 minutes on 2 cores; its figures are in
//! docs/notes/2026-12-23-enac-on-the-baseball-task.md), and the options it led to (tested in
//! tests/it/enac_stall.rs). It prints what it measures and asserts nothing: a diagnosis, not a
//! test.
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
//!
//! Run by hand like a test, it stops at the first failure with its message (`unwrap`).
#![allow(clippy::unwrap_used)]

use std::sync::Arc;

use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::experiment::{RunOptions, run};
use nac_sim::learn::enac::{Enac, EnacStatistics};
use nac_sim::policy::Policy;
use nac_sim::rng::{Purpose, stream};
use nac_sim::rollout::{Rollout, run_episode};
use nac_sim::tasks::baseball::{Baseball, SwingResult};
use nac_sim::train::{Observers, Streams, rollouts, thread_pool};
use nalgebra::DVector;
use rayon::prelude::*;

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
        let rollouts = explore(task, pool, &best, 200);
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
            let noisy = explore(task, pool, &p, 60);
            let expected = noisy.iter().map(|r| r.trajectory.discounted_return(1.0)).sum::<f64>() / 60.0;
            let tee = noisy.iter().filter(|r| r.outcome.outcome.tee_strike).count();
            let dist_noisy = noisy.iter().map(|r| r.outcome.outcome.flight_distance_m).sum::<f64>() / 60.0;
            println!(
                "   s {s:+.4}: mean swing {r:.3} ({dist:.3} m), expected {expected:.3} ({dist_noisy:.3} m, {tee}/60 tee)"
            );
        }
        let base = explore(task, pool, &best, 60);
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

fn main() {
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
