//! The paper's claims, reproduced: Eq. 12 is exact for deterministic tasks after dim θ + 1
//! rollouts; the natural step is invariant to reparameterisation (Sec. 3.1); NAC with the right
//! learning rate is Bradtke's greedy policy improvement on the LQR (Sec. 3.2); NAC learns the
//! cart-pole's optimal gain fast (Fig. 3); eNAC solves the motor-primitive toy in under 10³
//! episodes (Fig. 4).

use nac_sim::experiment::cartpole::CartPoleExperiment;
use nac_sim::experiment::run_and_summarize;
use nac_sim::experiment::toy::ToyExperiment;
use nac_sim::learn::analytic_lqr::{DeterministicLq, ScalarLqr};
use nac_sim::learn::enac::Enac;
use nac_sim::learn::gpomdp::Gpomdp;
use nac_sim::learn::lstdq::LstdQ;
use nac_sim::learn::{Algorithm, Learner, StepRule, angle_deg};
use nac_sim::policy::{Exploration, Policy, Sigma};
use nac_sim::rng::Purpose;
use nac_sim::rollout::Trajectory;
use nac_sim::tasks::lqr::{Lqr, LqrConfig};
use nac_sim::train::{Streams, rollouts, thread_pool};
use nalgebra::{DMatrix, DVector};

fn trajectories<T: nac_sim::tasks::Task>(
    task: &T,
    policy: &Policy,
    seed: u64,
    n: usize,
) -> Vec<Trajectory> {
    let pool = thread_pool(1).unwrap();
    rollouts(
        task,
        policy,
        &pool,
        Streams {
            seed,
            purpose: Purpose::Fixture,
            prefix: &[],
        },
        n,
        true,
    )
    .unwrap()
    .into_iter()
    .map(|r| r.trajectory)
    .collect()
}

/// Conditions: deterministic dynamics and start state, exploration in parameter space
/// (Θ̃ ~ N(Θ, Σ), anisotropic Σ so that the natural gradient Σ∇J differs from ∇J), exploration
/// small enough that the return is linear in Θ̃ to double precision over the draws.
#[test]
fn eq12_enac_is_exact_after_dim_theta_plus_one_rollouts_on_a_deterministic_lqr() {
    let config = LqrConfig {
        states: 2,
        actions: 1,
        a: vec![1.0, 0.1, 0.0, 1.0],
        b: vec![0.005, 0.1],
        q: vec![1.0, 0.0, 0.0, 0.1],
        r: vec![0.01],
        start_mean: vec![1.0, 0.5],
        start_std: vec![0.0, 0.0],
        horizon: 60,
        discount: 0.98,
    };
    let task = Lqr::new(config.clone()).unwrap();
    let gain = [-2.0, -1.5];
    let sigma = [2e-7, 1e-6];
    let policy = Policy::new(
        1,
        2,
        gain.to_vec(),
        Exploration::Parameter {
            sigma: sigma.to_vec(),
        },
        0.0,
    )
    .unwrap();
    let batch = trajectories(&task, &policy, 3, policy.dim() + 1);
    let rows: Vec<_> = batch
        .iter()
        .map(|t| (t.discounted_score(0.98), t.discounted_return(0.98), 1.0))
        .collect();
    let w = Enac::solve(&rows).unwrap().w;

    let lq = DeterministicLq {
        a: DMatrix::from_row_slice(2, 2, &config.a),
        b: DMatrix::from_row_slice(2, 1, &config.b),
        q: DMatrix::from_row_slice(2, 2, &config.q),
        r: DMatrix::from_row_slice(1, 1, &config.r),
        x0: DVector::from_row_slice(&config.start_mean),
        horizon: 60,
        gamma: 0.98,
    };
    let (_, grad) = lq.return_and_gradient(&DMatrix::from_row_slice(1, 2, &gain));
    // The Fisher matrix of N(Θ, Σ) is Σ⁻¹, so the natural gradient is Σ ∇J.
    let natural = DVector::from_fn(2, |i, _| sigma[i] * sigma[i] * grad[i]);
    let angle = angle_deg(&w, &natural);
    assert!(
        angle < 1e-3,
        "angle between eNAC and the analytic natural gradient: {angle}°"
    );
    assert!((w.norm() / natural.norm() - 1.0).abs() < 1e-4);
    assert!(
        angle_deg(&natural, &grad) > 10.0,
        "natural and vanilla differ here"
    );
}

/// Sec. 3.1, linear reparameterisation: θ' = (10k, 10σ) with the action scaled by 10 (B/10,
/// R/100) is the same policy on the same system. From the same rollouts, eNAC's step maps back to
/// the same change of policy; the vanilla step does not (it shrinks by 10² here).
#[test]
fn natural_step_is_invariant_to_scaling_the_parameters_and_vanilla_is_not() {
    let base = LqrConfig::default();
    let scaled = LqrConfig {
        b: vec![0.1],
        r: vec![0.001],
        ..base.clone()
    };
    let (k, s) = (-0.5, 0.4);
    let p1 = Policy::new(
        1,
        1,
        vec![k],
        Exploration::Action {
            sigma: Sigma::Direct { floor: 0.01 },
        },
        s,
    )
    .unwrap();
    let p2 = Policy::new(
        1,
        1,
        vec![10.0 * k],
        Exploration::Action {
            sigma: Sigma::Direct { floor: 0.1 },
        },
        10.0 * s,
    )
    .unwrap();
    let t1 = trajectories(&Lqr::new(base).unwrap(), &p1, 9, 200);
    let t2 = trajectories(&Lqr::new(scaled).unwrap(), &p2, 9, 200);
    let r1: Vec<&Trajectory> = t1.iter().collect();
    let r2: Vec<&Trajectory> = t2.iter().collect();
    for (a, b) in t1.iter().zip(&t2) {
        assert!(
            (a.discounted_return(1.0) - b.discounted_return(1.0)).abs() < 1e-9,
            "the same rollouts"
        );
    }
    let step = StepRule::Fixed { alpha: 0.1 };
    let w1 = Enac::new(step, None, 1, 0.0)
        .update(&r1, 1.0)
        .unwrap()
        .gradient;
    let w2 = Enac::new(step, None, 1, 0.0)
        .update(&r2, 1.0)
        .unwrap()
        .gradient;
    // Natural: w' = S w, so the step in θ maps back (S⁻¹ w') to the same change.
    for i in 0..2 {
        assert!(
            (w2[i] / 10.0 - w1[i]).abs() < 1e-6 * w1.norm(),
            "natural component {i}: {} vs {}",
            w2[i] / 10.0,
            w1[i]
        );
    }
    let g1 = Gpomdp::gradient(&r1, 1.0);
    let g2 = Gpomdp::gradient(&r2, 1.0);
    // Vanilla: g' = S⁻ᵀ g, so the change it makes in θ is S⁻¹ S⁻ᵀ g = g / 100.
    for i in 0..2 {
        assert!(
            (g2[i] / 10.0 - g1[i] / 100.0).abs() < 1e-6 * g1.norm(),
            "vanilla component {i}"
        );
    }
}

/// Sec. 3.1, nonlinear reparameterisation: σ directly versus η with σ = 0.1 + 1/(1 + e^η). To first
/// order the natural step changes σ by the same amount in both; the vanilla step does not.
#[test]
fn natural_step_is_invariant_to_sigma_versus_eta() {
    let task = Lqr::new(LqrConfig::default()).unwrap();
    let (k, s) = (-0.5, 0.4);
    let direct = Policy::new(
        1,
        1,
        vec![k],
        Exploration::Action {
            sigma: Sigma::Direct { floor: 0.01 },
        },
        s,
    )
    .unwrap();
    let logistic = Policy::new(
        1,
        1,
        vec![k],
        Exploration::Action {
            sigma: Sigma::Logistic { floor: 0.1 },
        },
        s,
    )
    .unwrap();
    let (_, dsigma_deta) = logistic.sigma().unwrap();
    let t1 = trajectories(&task, &direct, 4, 300);
    let t2 = trajectories(&task, &logistic, 4, 300);
    let r1: Vec<&Trajectory> = t1.iter().collect();
    let r2: Vec<&Trajectory> = t2.iter().collect();
    let step = StepRule::Fixed { alpha: 0.1 };
    let w1 = Enac::new(step, None, 1, 0.0)
        .update(&r1, 1.0)
        .unwrap()
        .gradient;
    let w2 = Enac::new(step, None, 1, 0.0)
        .update(&r2, 1.0)
        .unwrap()
        .gradient;
    assert!(
        (w1[0] - w2[0]).abs() < 1e-6 * w1.norm(),
        "k: {} vs {}",
        w1[0],
        w2[0]
    );
    // Δσ ≈ (dσ/dη) Δη.
    assert!(
        (w2[1] * dsigma_deta - w1[1]).abs() < 1e-6 * w1.norm(),
        "σ: {} vs {}",
        w2[1] * dsigma_deta,
        w1[1]
    );
    let g1 = Gpomdp::gradient(&r1, 1.0);
    let g2 = Gpomdp::gradient(&r2, 1.0);
    // Vanilla: Δσ = α g_η dσ/dη = α g_σ (dσ/dη)², a factor (dσ/dη)² ≈ 0.06 off here.
    assert!((g2[1] - g1[1] * dsigma_deta).abs() < 1e-6 * g1.norm());
    assert!(dsigma_deta.powi(2) < 0.1);
}

/// Sec. 3.2. Conditions: the infinite-horizon discounted LQR, a Gaussian policy with fixed σ, the
/// compatible critic fitted exactly (analytically, or LSTD-Q in the limit of data), and the step
/// taken on the gain. Then one natural step with α = 1/(2σ²(r + γ P b²)) — one over 2σ² times the
/// curvature −½∂²Q/∂u² — lands on Bradtke's greedy gain.
#[test]
fn sec32_nac_with_the_greedy_learning_rate_is_bradtkes_policy_improvement() {
    let lqr = ScalarLqr {
        horizon: None,
        gamma: 0.9,
        ..ScalarLqr::paper()
    };
    for (k, sigma) in [(-0.3, 0.2), (-0.6, 0.5), (-1.4, 0.3)] {
        let natural = lqr.analyse(k, sigma).unwrap().natural_gradient()[0];
        let alpha = lqr.greedy_learning_rate(k, sigma);
        let greedy = lqr.greedy_gain(k);
        assert!(
            (k + alpha * natural - greedy).abs() < 1e-9,
            "k = {k}: {} vs {greedy}",
            k + alpha * natural
        );
    }
    // The same from data: LSTD-Q's w from one long trajectory (σ fixed, 200 000 steps).
    let (k, sigma) = (-0.3, 0.3);
    let task = Lqr::new(LqrConfig {
        horizon: 200_000,
        discount: 0.9,
        ..LqrConfig::default()
    })
    .unwrap();
    let policy = Policy::new(
        1,
        1,
        vec![k],
        Exploration::Action {
            sigma: Sigma::Fixed { sigma },
        },
        0.0,
    )
    .unwrap();
    let batch = trajectories(&task, &policy, 8, 1);
    let refs: Vec<&Trajectory> = batch.iter().collect();
    let w = LstdQ::new(StepRule::Fixed { alpha: 1.0 }, 1.0, 0.0, 0.0)
        .update(&refs, 0.9)
        .unwrap()
        .gradient;
    let improved = k + lqr.greedy_learning_rate(k, sigma) * w[0];
    let greedy = lqr.greedy_gain(k);
    assert!(
        (improved - greedy).abs() < 0.02 * greedy.abs(),
        "LSTD-Q step to {improved}, greedy {greedy}"
    );
}

#[test]
fn fig3_nac_learns_the_cartpole_optimum_within_minutes_and_vanilla_does_not() {
    let pool = thread_pool(2).unwrap();
    let nac = run_and_summarize(&CartPoleExperiment::preset(Algorithm::Lstdq), &pool).unwrap();
    let error = nac.extra.final_gain_error;
    assert!(
        error < 0.05,
        "NAC's gain is {:.1} % from the Riccati optimum",
        100.0 * error
    );
    let k = &nac.final_parameters;
    let optimum = nac.extra.optimal_gain;
    for i in 0..4 {
        assert!(
            (k[i] - optimum[i]).abs() < 0.05 * optimum[i].abs(),
            "K[{i}] = {} vs {}",
            k[i],
            optimum[i]
        );
    }
    let minutes = nac.extra.converged_at_simulated_s.unwrap() / 60.0;
    assert!(
        minutes < 10.0,
        "NAC converged after {minutes} simulated minutes"
    );

    let mut vanilla = CartPoleExperiment::preset(Algorithm::Gpomdp);
    vanilla.train.episodes = 360; // 36 updates × 10 rollouts × 10 s = one simulated hour
    let v = run_and_summarize(&vanilla, &pool).unwrap();
    assert!(
        v.extra.converged_at_simulated_s.is_none(),
        "vanilla PG converged within an hour: {:?}",
        v.extra
    );
    assert!(v.extra.final_gain_error > 0.1);
}

#[test]
fn fig4_enac_solves_the_motor_primitive_in_under_a_thousand_episodes() {
    let pool = thread_pool(2).unwrap();
    let enac = run_and_summarize(&ToyExperiment::preset(Algorithm::Enac), &pool).unwrap();
    let episodes = enac
        .extra
        .episodes_to_threshold
        .expect("eNAC reaches the threshold");
    assert!(episodes < 1000, "eNAC needed {episodes} episodes");
    let mut gpomdp = ToyExperiment::preset(Algorithm::Gpomdp);
    gpomdp.train.episodes = 1000; // the same 10³ episodes
    let g = run_and_summarize(&gpomdp, &pool).unwrap();
    assert!(
        g.extra.episodes_to_threshold.is_none(),
        "GPOMDP reached the threshold within 10³ episodes: {:?}",
        g.extra
    );
}
