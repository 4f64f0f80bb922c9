//! The learners against exact answers: eNAC's solve is least squares, and the Monte-Carlo
//! estimates of eNAC, GPOMDP and REINFORCE agree with the analytic LQR gradients.

use nac_sim::learn::analytic_lqr::ScalarLqr;
use nac_sim::learn::enac::{Enac, EnacStatistics};
use nac_sim::learn::gpomdp::Gpomdp;
use nac_sim::learn::reinforce::Reinforce;
use nac_sim::learn::{Learner, StepRule, angle_deg};
use nac_sim::policy::{Exploration, Policy, Sigma};
use nac_sim::rng::{Purpose, standard_normal, stream};
use nac_sim::rollout::Trajectory;
use nac_sim::tasks::lqr::{Lqr, LqrConfig};
use nac_sim::train::{Streams, rollouts, thread_pool};
use nalgebra::{DMatrix, DVector, Vector2};

#[test]
fn enac_solve_equals_a_plain_least_squares_fit() {
    let mut rng = stream(5, Purpose::Fixture, &[]);
    let d = 6;
    let rows: Vec<(DVector<f64>, f64, f64)> = (0..40)
        .map(|_| {
            let psi = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
            let r = standard_normal(&mut rng) * 3.0 + 1.0;
            (psi, r, 1.0)
        })
        .collect();
    let sol = Enac::solve(&rows).unwrap();
    // Normal equations XᵀX β = Xᵀy, solved independently.
    let x = DMatrix::from_fn(
        rows.len(),
        d + 1,
        |i, k| if k < d { rows[i].0[k] } else { 1.0 },
    );
    let y = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.1));
    let beta = (x.transpose() * &x)
        .cholesky()
        .unwrap()
        .solve(&(x.transpose() * y));
    for k in 0..d {
        assert!(
            (sol.w[k] - beta[k]).abs() < 1e-10,
            "w{k}: {} vs {}",
            sol.w[k],
            beta[k]
        );
    }
    assert!((sol.j - beta[d]).abs() < 1e-10);
}

/// Weighted regression rows (ψ, R, c).
type Rows = Vec<(DVector<f64>, f64, f64)>;

/// Rows (ψ, R = ψ·w_true + 2 + noise·ν) of `n` random scores in `d` dimensions, and w_true.
fn linear_rows(n: usize, d: usize, noise: f64, seed: u64) -> (Rows, DVector<f64>) {
    let mut rng = stream(seed, Purpose::Fixture, &[]);
    let w_true = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
    let rows = (0..n)
        .map(|_| {
            let psi = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
            let r = psi.dot(&w_true) + 2.0 + noise * standard_normal(&mut rng);
            (psi, r, 1.0)
        })
        .collect();
    (rows, w_true)
}

fn statistics_of(rows: &[(DVector<f64>, f64, f64)]) -> EnacStatistics {
    let mut s = EnacStatistics::default();
    for (psi, r, c) in rows {
        s.add_weighted(psi, *r, *c);
    }
    s
}

#[test]
fn enac_ridge_keeps_an_exact_fit_and_estimates_from_fewer_rows_than_unknowns() {
    // A deterministic (noiseless) regression with rows to spare: cross-validation picks no
    // penalty, and the estimate is the paper's, exact.
    let (rows, w_true) = linear_rows(30, 8, 0.0, 11);
    let ridge = Enac::solve_ridge(&statistics_of(&rows)).unwrap();
    assert_eq!(ridge.lambda, 0.0);
    let plain = Enac::solve(&rows).unwrap();
    assert!((&ridge.solution.w - &plain.w).norm() < 1e-9 * w_true.norm());
    assert!((&ridge.solution.w - &w_true).norm() < 1e-9 * w_true.norm());
    assert!((ridge.solution.j - 2.0).abs() < 1e-9);

    // 105 unknowns (the human body's primitive), 60 noisy rows: the plain solve refuses, the
    // ridge one points uphill, and a penalty was needed.
    let d = 105;
    let (rows, w_true) = linear_rows(60, d, 5.0, 12);
    assert!(Enac::solve(&rows).is_err());
    let ridge = Enac::solve_ridge(&statistics_of(&rows)).unwrap();
    assert!(ridge.lambda > 0.0, "λ = {}", ridge.lambda);
    let cos = ridge.solution.w.dot(&w_true) / (ridge.solution.w.norm() * w_true.norm());
    // A random direction in 105 dimensions has |cos| ≈ 0.1; the rows' span holds ≈ √(60/105)
    // = 0.76 of w_true.
    assert!(cos > 0.5, "cos = {cos}");

    // More rows, better direction; still two rows are enough to answer, one is not.
    let (more, _) = linear_rows(200, d, 5.0, 12);
    let more = Enac::solve_ridge(&statistics_of(&more)).unwrap();
    let cos_more = more.solution.w.dot(&w_true) / (more.solution.w.norm() * w_true.norm());
    assert!(cos_more > cos && cos_more > 0.85, "cos {cos} → {cos_more}");
    assert!(Enac::solve_ridge(&statistics_of(&rows[..2])).is_ok());
    let err = Enac::solve_ridge(&statistics_of(&rows[..1]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("two rollouts"), "{err}");
}

/// A one-step trajectory of dim `score.len()` whose step score is `score` and return `reward`.
fn one_step(score: &DVector<f64>, reward: f64, penalised: bool) -> Trajectory {
    let d = score.len();
    Trajectory {
        dim: d,
        features: Vec::new(),
        actions: Vec::new(),
        rewards: vec![reward],
        step_scores: score.as_slice().to_vec(),
        episode_score: DVector::zeros(d),
        perturbation: DVector::zeros(d),
        critic_features: Vec::new(),
        critic_dim: 0,
        terminated: false,
        penalised,
    }
}

/// `learner.ridge`: eNAC steps from its first batch instead of waiting for dim θ + 1 rows, its
/// step uphill; the other learners refuse the option, naming it.
#[test]
fn enac_with_ridge_steps_before_it_has_dim_theta_plus_one_rows() {
    use nac_sim::learn::{Algorithm, LearnerConfig};
    let mut rng = stream(21, Purpose::Fixture, &[]);
    let d = 30;
    let w_true = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
    let batch: Vec<Trajectory> = (0..10)
        .map(|_| {
            let score = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
            one_step(&score, score.dot(&w_true), false)
        })
        .collect();
    let refs: Vec<&Trajectory> = batch.iter().collect();
    let config = |ridge| LearnerConfig {
        step: StepRule::Fixed { alpha: 1.0 },
        forgetting: 0.9,
        ridge,
        ..LearnerConfig::default()
    };
    let plain = config(None).build().unwrap().update(&refs, 1.0).unwrap();
    assert!(plain.step.is_none());
    let ridge = config(Some(true))
        .build()
        .unwrap()
        .update(&refs, 1.0)
        .unwrap();
    let step = ridge.step.expect("a ridge estimate from 10 rows");
    assert!(step.dot(&w_true) > 0.0);
    let err = LearnerConfig {
        algorithm: Algorithm::Gpomdp,
        ridge: Some(true),
        ..LearnerConfig::default()
    }
    .build()
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("ridge"), "{err}");
}

/// eNAC with the ridge and penalised rows left out: two rows, then batches whose every rollout is
/// penalised. Each step forgets the two rows by β; once their weight leaves cross-validation no
/// degree of freedom, eNAC waits for new rows (no step) instead of failing the run (a 3000-swing
/// baseball run did, with updates of 4), and steps again once they come.
#[test]
fn enac_with_ridge_waits_for_rows_when_forgetting_has_left_too_little_weight() {
    use nac_sim::learn::LearnerConfig;
    let mut rng = stream(22, Purpose::Fixture, &[]);
    let d = 12;
    let mut trajectory = |penalised: bool| {
        let score = DVector::from_fn(d, |_, _| standard_normal(&mut rng));
        one_step(&score, score[0] + 1.0, penalised)
    };
    let fresh: Vec<Trajectory> = (0..2).map(|_| trajectory(false)).collect();
    let struck: Vec<Trajectory> = (0..4).map(|_| trajectory(true)).collect();
    let mut enac = LearnerConfig {
        step: StepRule::Normalized { epsilon: 1.0 },
        forgetting: 0.5,
        ridge: Some(true),
        exclude_penalised: true,
        ..LearnerConfig::default()
    }
    .build()
    .unwrap();
    fn refs(b: &[Trajectory]) -> Vec<&Trajectory> {
        b.iter().collect()
    }
    assert!(enac.update(&refs(&fresh), 1.0).unwrap().step.is_some());
    let mut waited = 0;
    for _ in 0..6 {
        let update = enac.update(&refs(&struck), 1.0).unwrap();
        if update.step.is_none() {
            waited += 1;
        } else {
            assert_eq!(waited, 0, "it stepped again without new rows");
        }
    }
    assert!(waited > 0, "still stepping on rows of weight 2·0.5⁶");
    let more: Vec<Trajectory> = (0..2).map(|_| trajectory(false)).collect();
    assert!(enac.update(&refs(&more), 1.0).unwrap().step.is_some());
}

#[test]
fn enac_rejects_too_few_rollouts_and_rank_deficiency() {
    let rows: Vec<(DVector<f64>, f64, f64)> = (0..3)
        .map(|i| (DVector::from_element(3, i as f64), 1.0, 1.0))
        .collect();
    let err = Enac::solve(&rows).unwrap_err().to_string();
    assert!(err.contains("dim θ + 1 = 4"), "{err}");
    let flat: Vec<(DVector<f64>, f64, f64)> = (0..10)
        .map(|i| {
            (
                DVector::from_row_slice(&[i as f64, 2.0 * i as f64]),
                i as f64,
                1.0,
            )
        })
        .collect();
    let err = Enac::solve(&flat).unwrap_err().to_string();
    assert!(err.contains("rank-deficient"), "{err}");
}

/// The scalar LQR task and a policy u ~ N(k x, σ²) with θ = (k, σ).
fn lqr_setup(k: f64, sigma: f64) -> (Lqr, Policy, ScalarLqr) {
    let task = Lqr::new(LqrConfig::default()).unwrap();
    let policy = Policy::new(
        1,
        1,
        vec![k],
        Exploration::Action {
            sigma: Sigma::Direct { floor: 0.01 },
        },
        sigma,
    )
    .unwrap();
    (task, policy, ScalarLqr::paper())
}

/// Mean and standard error of the mean of estimates (rows) per component.
fn mean_and_error(estimates: &[DVector<f64>]) -> (DVector<f64>, DVector<f64>) {
    let n = estimates.len() as f64;
    let mean = estimates
        .iter()
        .fold(DVector::zeros(estimates[0].len()), |a, e| a + e)
        / n;
    let var = estimates.iter().fold(DVector::zeros(mean.len()), |a, e| {
        a + (e - &mean).component_mul(&(e - &mean))
    }) / (n - 1.0);
    (mean, var.map(|v| (v / n).sqrt()))
}

/// Estimates of `learner` from `batches` independent batches of `size` rollouts.
fn estimates(
    learner: &mut dyn Learner,
    task: &Lqr,
    policy: &Policy,
    batches: usize,
    size: usize,
) -> Vec<DVector<f64>> {
    let pool = thread_pool(2).unwrap();
    (0..batches)
        .map(|b| {
            let batch = rollouts(
                task,
                policy,
                &pool,
                Streams {
                    seed: 21,
                    purpose: Purpose::Fixture,
                    prefix: &[b as u64],
                },
                size,
                true,
            )
            .unwrap();
            let trajectories: Vec<&Trajectory> = batch.iter().map(|r| &r.trajectory).collect();
            learner.update(&trajectories, 1.0).unwrap().gradient
        })
        .collect()
}

/// Asserts that independent estimates agree with `exact` within 4 standard errors, and that the
/// standard errors are small enough (< 5 % of |exact|) for the test to mean something.
fn assert_within_monte_carlo_error(name: &str, estimates: &[DVector<f64>], exact: Vector2<f64>) {
    let (mean, se) = mean_and_error(estimates);
    for i in 0..2 {
        assert!(
            se[i] < 0.05 * exact[i].abs(),
            "{name}[{i}]: standard error {} too large for exact {}",
            se[i],
            exact[i]
        );
        assert!(
            (mean[i] - exact[i]).abs() < 4.0 * se[i],
            "{name}[{i}]: {} ± {} vs exact {}",
            mean[i],
            se[i],
            exact[i]
        );
    }
}

#[test]
fn vanilla_estimates_match_the_analytic_gradient_within_monte_carlo_error() {
    let (task, policy, lqr) = lqr_setup(-0.5, 0.4);
    let exact = lqr.analyse(-0.5, 0.4).unwrap().gradient;
    let step = StepRule::Fixed { alpha: 1.0 };
    let g = estimates(&mut Gpomdp::new(step), &task, &policy, 40, 500);
    assert_within_monte_carlo_error("gpomdp", &g, exact);
    let r = estimates(&mut Reinforce::new(step), &task, &policy, 40, 500);
    assert_within_monte_carlo_error("reinforce", &r, exact);
}

#[test]
fn enac_estimates_the_analytic_natural_gradient_within_monte_carlo_error() {
    let (task, policy, lqr) = lqr_setup(-0.5, 0.4);
    let analysis = lqr.analyse(-0.5, 0.4).unwrap();
    let natural = analysis.natural_gradient();
    // The natural gradient is G⁻¹∇J.
    let direct = analysis.fisher.try_inverse().unwrap() * analysis.gradient;
    assert!((natural - direct).norm() < 1e-12 * natural.norm());
    let w = estimates(
        &mut Enac::new(StepRule::Fixed { alpha: 1.0 }, None, 1, 0.0),
        &task,
        &policy,
        40,
        500,
    );
    assert_within_monte_carlo_error("enac", &w, natural);
    // It is not the vanilla direction: the two differ by tens of degrees here.
    let v = DVector::from_row_slice(analysis.gradient.as_slice());
    let n = DVector::from_row_slice(natural.as_slice());
    assert!(
        angle_deg(&v, &n) > 20.0,
        "natural and vanilla differ: {}°",
        angle_deg(&v, &n)
    );
}

/// PoWER and CMA-ES on the paper's motor-primitive toy (parameter exploration, σ = 1 on each
/// weight): both lower the cost from the same start within 900 episodes, CMA-ES by more than
/// half; CMA-ES adapts the exploration it hands back.
#[test]
fn power_and_cmaes_lower_the_toy_cost() {
    use nac_sim::experiment::toy::ToyExperiment;
    use nac_sim::experiment::{RunOptions, run};
    use nac_sim::learn::Algorithm;
    use nac_sim::train::Observers;
    let pool = thread_pool(1).unwrap();
    for (algorithm, fraction) in [(Algorithm::Cmaes, 0.5), (Algorithm::Power, 0.9)] {
        let mut toy = ToyExperiment::preset(algorithm);
        toy.train.episodes = 900;
        let finished = run(&toy, &pool, RunOptions::default(), Observers::new()).unwrap();
        let curve = &finished.run.curve;
        let (first, last) = (
            -curve[0].evaluation_return,
            -curve.last().unwrap().evaluation_return,
        );
        assert!(
            last < fraction * first,
            "{}: cost {first} → {last}",
            algorithm.name()
        );
        if algorithm == Algorithm::Cmaes {
            let Exploration::Parameter { sigma } = &finished.run.policy.exploration else {
                panic!("CMA-ES left parameter exploration");
            };
            assert_eq!(sigma.len(), finished.run.policy.dim());
            assert!(sigma.iter().any(|s| (s - 1.0).abs() > 0.05), "{sigma:?}");
        }
    }
}
