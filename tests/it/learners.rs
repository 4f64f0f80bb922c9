//! The learners against exact answers: eNAC's solve is least squares, and the Monte-Carlo
//! estimates of eNAC, GPOMDP and REINFORCE agree with the analytic LQR gradients.

use nac_sim::learn::analytic_lqr::ScalarLqr;
use nac_sim::learn::enac::Enac;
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
